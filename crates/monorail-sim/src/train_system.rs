//! The coupled system: a train on its tires over a route of flexible spans, along a spatial
//! alignment with beam-surface irregularities.
//!
//! Coordinates: the train's body coordinates (5 per body, measured from static equilibrium
//! on rigid straight track; lateral and yaw relative to the alignment's tangent at the body's
//! own station, vertical, roll and pitch absolute), then the route's modal coordinates. Every
//! tire couples its bogie with the span under its contact point through one relative-motion
//! map `u_rel = R q + delta(t)`, `R = [G, -T B]` (tire point minus beam surface point, in the
//! bogie's frame): `T` rotates the beam section at the contact station (heading difference
//! and cant) into that frame and `delta` is the exact rest geometry of the contact (chord,
//! versine, elevation, cant). Radial force `F = max(0, F0 + k d + c d')` with
//! `d = -n . u_rel + r` (`r`: irregularity), side force `-K_alpha alpha` along the surface's
//! lateral `s`, aligning moment `K_m alpha` about `n`, longitudinal creep along the tangent
//! `t`. The force on the system is `R' F_vec + a' M` (action = reaction, one map both ways)
//! and the tangent is its exact derivative, so the explicit and implicit paths integrate the
//! same equations. Suspension connections act in the bogie frame rolled by the cant, from the
//! exact rest geometry between the car body's and the bogie's stations. Derivations:
//! `docs/coupled-model.md`.

// Loops over the three track axes index several arrays at once, as the equations do.
#![allow(clippy::needless_range_loop)]

use std::sync::Arc;

use monorail_beam::{ModeShapes, PointEntry, Route};
use monorail_contact::{BODY_DOF, ContactMonitor, PointJacobian, TireKind, point_jacobian};
use monorail_integrate::{SecondOrderSystem, TangentAssembler, TangentSystem};
use monorail_track::{Surface, Track};
use monorail_vehicle::{StaticEquilibrium, Train};

use crate::error::SimError;

/// One non-zero of a tire's beam map: a row of `R` or `C` (axis, value), or the aligning map.
#[derive(Debug, Clone, Copy)]
enum Entry {
    R(usize, f64),
    C(usize, f64),
    A(f64),
}

/// A tire's radial force before clipping, its slip angle and the relative velocity `R q'`.
type TireResponse = (f64, f64, [f64; 3]);

/// `Rz(heading) Rx(cant)`: section axes at a contact station into a body's frame.
#[derive(Debug, Clone, Copy)]
struct Rot {
    ch: f64,
    sh: f64,
    cp: f64,
    sp: f64,
}

impl Rot {
    fn new(heading: f64, cant: f64) -> Self {
        let (sh, ch) = heading.sin_cos();
        let (sp, cp) = cant.sin_cos();
        Self { ch, sh, cp, sp }
    }

    #[inline]
    fn apply(&self, v: [f64; 3]) -> [f64; 3] {
        let a = v[1] * self.cp - v[2] * self.sp;
        let b = v[1] * self.sp + v[2] * self.cp;
        [
            self.ch * v[0] - self.sh * a,
            self.sh * v[0] + self.ch * a,
            b,
        ]
    }

    #[inline]
    fn apply_transpose(&self, v: [f64; 3]) -> [f64; 3] {
        let w0 = self.ch * v[0] + self.sh * v[1];
        let w1 = -self.sh * v[0] + self.ch * v[1];
        [
            w0,
            self.cp * w1 + self.sp * v[2],
            -self.sp * w1 + self.cp * v[2],
        ]
    }
}

/// One tire with everything the hot loop needs, precomputed.
#[derive(Debug, Clone, Copy)]
struct TireData {
    body: usize,
    g: PointJacobian,
    /// Outward normal and lateral `n x e_x` of its surface, in section axes.
    n0: [f64; 3],
    s0: [f64; 3],
    /// Contact point at rest relative to the running-surface centreline under the bogie's
    /// centre: along, lateral, height above the running surface (m).
    rest: [f64; 3],
    surface: Surface,
    left: bool,
    /// Station of the contact point relative to the train's front at t = 0 (m).
    station_offset: f64,
    /// Station of its bogie's centre relative to the train's front at t = 0 (m).
    body_station_offset: f64,
    /// Contact point relative to the beam's shear-centre axis: lateral offset and height (m).
    beam_y: f64,
    beam_h: f64,
    static_force: f64,
    k: f64,
    c: f64,
    k_alpha: f64,
    k_m: f64,
    k_x: f64,
}

/// The alignment at one tire at one time, in its bogie's frame.
#[derive(Debug, Clone, Copy, Default)]
struct TireGeometry {
    n: [f64; 3],
    s: [f64; 3],
    /// Surface tangent.
    t: [f64; 3],
    /// Rest geometry `delta` of `u_rel` and its time rate.
    delta: [f64; 3],
    delta_rate: [f64; 3],
    /// Slip angle of the rest motion: the bogie frame's yaw rate moving the contact point.
    alpha: f64,
    /// Irregularity (outward, m) and its time rate (m/s).
    irregularity: f64,
    irregularity_rate: f64,
}

/// The alignment at one station seen from a body's station: shared by the tires of a bogie at
/// the same offset along it.
#[derive(Debug, Clone, Copy, Default)]
struct StationGeometry {
    rel: monorail_track::Relative,
    cant: f64,
    cant_rate: f64,
    elevation: f64,
    grade: f64,
    /// Curvature at the body's own station.
    body_curvature: f64,
}

/// The frame geometry of a connection at one time.
#[derive(Debug, Clone, Copy)]
struct ConnectionGeometry {
    rel: monorail_track::Relative,
    rz: Rot,
    rx: Rot,
}

/// A suspension connection (car body `a` to bogie `b`), precomputed.
#[derive(Debug, Clone, Copy)]
struct ConnectionData {
    body_a: usize,
    body_b: usize,
    /// Attachment points at rest relative to each body's frame origin (m).
    rest_a: [f64; 3],
    rest_b: [f64; 3],
    ga: PointJacobian,
    gb: PointJacobian,
    stiffness: [f64; 3],
    damping: [f64; 3],
    /// Static force on body `b` (N, frame axes on straight track).
    static_force: [f64; 3],
}

/// A connection at one time: its deflection and rate in the bogie's frame, the car body's
/// frame relative to it (`rz`, turning at `heading_rate`, rad/s) and the cant roll of the
/// spring axes.
#[derive(Debug, Clone, Copy)]
struct ConnectionState {
    deflection: [f64; 3],
    deflection_rate: [f64; 3],
    rz: Rot,
    heading_rate: f64,
    rx: Rot,
}

impl ConnectionState {
    /// `d(Rz w)/dt = h' (-sin h w_x - cos h w_y, cos h w_x - sin h w_y, 0)`.
    #[inline]
    fn turn(&self, w: [f64; 3]) -> [f64; 3] {
        let (rz, hr) = (&self.rz, self.heading_rate);
        [
            hr * (-rz.sh * w[0] - rz.ch * w[1]),
            hr * (rz.ch * w[0] - rz.sh * w[1]),
            0.0,
        ]
    }

    /// The car body's map `Ja = Rz Ga` and its rate `La = d(Ja)/dt` (the tangent's).
    fn jacobians(&self, ga: &PointJacobian) -> (PointJacobian, PointJacobian) {
        let mut ja = [[0.0; BODY_DOF]; 3];
        let mut la = [[0.0; BODY_DOF]; 3];
        for k in 0..BODY_DOF {
            let col = [ga[0][k], ga[1][k], ga[2][k]];
            let (j, l) = (self.rz.apply(col), self.turn(col));
            for d in 0..3 {
                ja[d][k] = j[d];
                la[d][k] = l[d];
            }
        }
        (ja, la)
    }
}

/// Per-tire scratch of length `5 + span dofs`: rows of `R`, `C`, the aligning map `a`.
#[derive(Debug, Clone)]
struct TireMap {
    len: usize,
    /// Global indices of the local coordinates.
    idx: Vec<usize>,
    r: [Vec<f64>; 3],
    cv: [Vec<f64>; 3],
    a: Vec<f64>,
    geometry: TireGeometry,
    /// Section axes at the contact into the bogie's frame. The body columns of `r` are in the
    /// bogie's frame, the beam columns (and `cv`) in section axes: a projection onto a frame
    /// direction `w` uses `w` for the body and `T' w` (`n0`, `s0`, `e_x` for `n`, `s`, `t`)
    /// for the beam, so no column is ever rotated.
    rot: Rot,
}

impl TireMap {
    fn new(max_len: usize) -> Self {
        let v = || vec![0.0; max_len];
        Self {
            len: 0,
            idx: vec![0; max_len],
            r: [v(), v(), v()],
            cv: [v(), v(), v()],
            a: v(),
            geometry: TireGeometry::default(),
            rot: Rot::new(0.0, 0.0),
        }
    }
}

/// Options of the coupled system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouplingOptions {
    /// Speed (m/s), > 0.
    pub speed: f64,
    /// Station of the train's front at t = 0 (m).
    pub front_station: f64,
    /// Depth of the beam's shear centre below the running surface (m), > 0.
    pub shear_centre_depth: f64,
}

/// A train coupled to a route of spans along a track.
pub struct TrainOnRoute {
    train: Train,
    route: Route,
    track: Arc<Track>,
    opts: CouplingOptions,
    n_vehicle: usize,
    mass: Vec<f64>,
    /// `(row, col, stiffness)` of the static loads' geometric stiffness.
    load_stiffness: Vec<(usize, usize, f64)>,
    connections: Vec<ConnectionData>,
    tires: Vec<TireData>,
    shapes: ModeShapes,
    /// `(span, x)` the shapes were last evaluated at.
    shapes_at: Option<(usize, f64)>,
    map: TireMap,
    /// Time-only geometry of every tire, connection and body frame, valid at `geometry_time`.
    geometry_time: f64,
    tire_geometry: Vec<(Rot, TireGeometry)>,
    connection_geometry: Vec<ConnectionGeometry>,
    /// Curvature and its rate at each body's station.
    body_frames: Vec<(f64, f64)>,
    monitor: ContactMonitor,
    radial_forces: Vec<f64>,
    local_q: Vec<f64>,
    local_v: Vec<f64>,
    dense: Vec<f64>,
    /// Per-column projections of the map for the tangent (n, s, t, C n, H' s).
    columns: [Vec<f64>; 5],
}

#[inline]
fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `G q` for the 5 coordinates of one body starting at `q[o]`.
#[inline]
fn motion(g: &PointJacobian, q: &[f64], o: usize) -> [f64; 3] {
    let mut u = [0.0; 3];
    for d in 0..3 {
        for k in 0..BODY_DOF {
            u[d] += g[d][k] * q[o + k];
        }
    }
    u
}

impl TrainOnRoute {
    pub fn new(
        train: Train,
        route: Route,
        track: Arc<Track>,
        equilibrium: &StaticEquilibrium,
        opts: CouplingOptions,
    ) -> Result<Self, SimError> {
        crate::error::positive("speed", opts.speed)?;
        crate::error::positive("shear_centre_depth", opts.shear_centre_depth)?;
        if !opts.front_station.is_finite() {
            return Err(SimError::invalid(
                "front_station",
                "finite",
                opts.front_station,
            ));
        }
        let n_vehicle = train.n_dof();
        let mass = train.mass_diagonal();
        let kg = train.static_load_stiffness(equilibrium);
        let mut load_stiffness = Vec::new();
        for i in 0..n_vehicle {
            for j in 0..n_vehicle {
                if kg[(i, j)] != 0.0 {
                    load_stiffness.push((i, j, kg[(i, j)]));
                }
            }
        }
        let bodies = train.bodies();
        let connections = train
            .connections()
            .iter()
            .zip(&equilibrium.connection_forces)
            .map(|(c, &f0)| {
                let lift = |r: [f64; 3], body: usize| [r[0], r[1], r[2] + bodies[body].cg_height];
                ConnectionData {
                    body_a: c.body_a,
                    body_b: c.body_b,
                    rest_a: lift(c.offset_a, c.body_a),
                    rest_b: lift(c.offset_b, c.body_b),
                    ga: point_jacobian(c.offset_a),
                    gb: point_jacobian(c.offset_b),
                    stiffness: c.stiffness,
                    damping: c.damping,
                    static_force: f0,
                }
            })
            .collect();
        let tires: Vec<TireData> = train
            .tires()
            .iter()
            .zip(&equilibrium.tire_forces)
            .map(|(t, &f0)| {
                let body = &bodies[t.body];
                let n = t.normal;
                let contact_height = t.offset[2] + body.cg_height;
                TireData {
                    body: t.body,
                    g: point_jacobian(t.offset),
                    n0: n,
                    // s = n x e_x
                    s0: [0.0, n[2], -n[1]],
                    rest: [t.offset[0], t.offset[1], contact_height],
                    surface: match t.kind {
                        TireKind::Running => Surface::Running,
                        TireKind::Guide => Surface::Guide,
                        TireKind::Stabilizing => Surface::Stabilizing,
                    },
                    left: t.offset[1] > 0.0,
                    station_offset: body.station_offset + t.offset[0],
                    body_station_offset: body.station_offset,
                    beam_y: t.offset[1],
                    beam_h: contact_height + opts.shear_centre_depth,
                    static_force: f0,
                    k: t.params.radial_stiffness,
                    c: t.params.radial_damping,
                    k_alpha: t.params.cornering_stiffness,
                    k_m: t.params.aligning_stiffness,
                    k_x: if t.kind == TireKind::Running {
                        t.params.longitudinal_stiffness
                    } else {
                        0.0
                    },
                }
            })
            .collect();
        let max_span = route.spans().iter().map(|s| s.n_dof()).max().unwrap_or(0);
        let max_modes = route.spans().iter().map(|s| s.n_modes()).max().unwrap_or(1);
        let len = BODY_DOF + max_span;
        let n_tires = tires.len();
        Ok(Self {
            train,
            route,
            track,
            opts,
            n_vehicle,
            mass,
            load_stiffness,
            connections,
            tires,
            shapes: ModeShapes::new(max_modes),
            shapes_at: None,
            map: TireMap::new(len.max(2 * BODY_DOF)),
            geometry_time: f64::NAN,
            tire_geometry: vec![(Rot::new(0.0, 0.0), TireGeometry::default()); n_tires],
            connection_geometry: Vec::new(),
            body_frames: Vec::new(),
            monitor: ContactMonitor::new(n_tires),
            radial_forces: vec![0.0; n_tires],
            local_q: vec![0.0; len],
            local_v: vec![0.0; len],
            dense: vec![0.0; len.max(2 * BODY_DOF).pow(2)],
            columns: std::array::from_fn(|_| vec![0.0; len.max(2 * BODY_DOF)]),
        })
    }

    pub fn train(&self) -> &Train {
        &self.train
    }
    pub fn route(&self) -> &Route {
        &self.route
    }
    pub fn track(&self) -> &Track {
        &self.track
    }
    pub fn speed(&self) -> f64 {
        self.opts.speed
    }
    /// Index of the first beam coordinate.
    pub fn beam_offset(&self) -> usize {
        self.n_vehicle
    }
    /// Radial force of every tire at the last force evaluation or
    /// [`TrainOnRoute::observe_contacts`] (N).
    pub fn radial_forces(&self) -> &[f64] {
        &self.radial_forces
    }

    /// Static radial force of every tire (N), in [`Train::tires`] order.
    pub fn static_tire_forces(&self) -> Vec<f64> {
        self.tires.iter().map(|t| t.static_force).collect()
    }

    /// Quasi-static mid-span deflection of span `span` (m, downward) under the running tires'
    /// static loads at their stations at time `t`: the reference of dynamic amplification.
    pub fn static_midspan_deflection(&self, span: usize, t: f64) -> f64 {
        let sp = &self.route.spans()[span];
        let mid = 0.5 * sp.length();
        (0..self.tires.len())
            .filter(|&i| self.tires[i].surface == Surface::Running)
            .filter_map(|i| {
                let (k, x) = self.route.locate(self.tire_station(i, t))?;
                (k == span)
                    .then(|| sp.static_vertical_deflection(x, self.tires[i].static_force, mid))
            })
            .sum()
    }

    /// Station of body `b`'s centre at time `t` (m).
    #[inline]
    pub fn body_station(&self, b: usize, t: f64) -> f64 {
        self.opts.front_station + self.opts.speed * t + self.train.bodies()[b].station_offset
    }

    /// The state in which the train starts: static equilibrium, carried by the track at each
    /// body's own station: elevation, pitch `-grade` and their rates; roll with the cant about
    /// the running surface (and its rate); the car body centred on the chord between its
    /// bogies, yawed along it. On straight level track it is exactly static equilibrium; a
    /// train starting on a curve starts close to its steady state.
    pub fn initial_state(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.n_dof();
        let (mut q, mut v) = (vec![0.0; n], vec![0.0; n]);
        let (plan, p) = (&self.track.plan, &self.track.profile);
        let vel = self.opts.speed;
        let bodies = self.train.bodies();
        for (b, body) in bodies.iter().enumerate() {
            let s = self.body_station(b, 0.0);
            let o = b * BODY_DOF;
            let ps = plan.state(s);
            let (sp, cp) = ps.cant.sin_cos();
            let h = body.cg_height;
            q[o] = -h * sp;
            q[o + 1] = p.elevation(s) + h * (cp - 1.0);
            q[o + 2] = ps.cant;
            q[o + 3] = -p.grade(s);
            v[o] = -h * cp * vel * ps.cant_rate;
            v[o + 1] = vel * p.grade(s);
            v[o + 2] = vel * ps.cant_rate;
            v[o + 3] = -vel * p.vertical_curvature(s);
            if body.kind == monorail_vehicle::BodyKind::CarBody {
                let bogies: Vec<f64> = bodies
                    .iter()
                    .enumerate()
                    .filter(|(_, x)| x.car == body.car && x.kind != body.kind)
                    .map(|(k, _)| self.body_station(k, 0.0))
                    .collect();
                if let [s1, s2] = bogies[..] {
                    let (r1, r2) = (plan.relative_motion(s, s1), plan.relative_motion(s, s2));
                    q[o] += 0.5 * (r1.offset + r2.offset);
                    q[o + 4] = (r1.offset - r2.offset) / (r1.chord - r2.chord);
                }
            }
        }
        (q, v)
    }

    /// Evaluate every tire's radial force at an accepted state `(t, q, v)`, keep them for
    /// [`TrainOnRoute::radial_forces`] and record every loss or regain of contact. Call it
    /// once per accepted step (not from inside an implicit iteration).
    pub fn observe_contacts(&mut self, t: f64, q: &[f64], v: &[f64]) {
        self.update_geometry(t);
        for i in 0..self.tires.len() {
            let radial = self.contact(i, t, q, v).0.0.max(0.0);
            self.radial_forces[i] = radial;
            self.monitor.observe(t, i, radial);
        }
    }

    /// Record contact changes from the radial forces of the last force evaluation, which an
    /// explicit integrator makes exactly at the accepted state `t`: the cheap form of
    /// [`TrainOnRoute::observe_contacts`].
    pub fn commit_contacts(&mut self, t: f64) {
        for (i, &f) in self.radial_forces.iter().enumerate() {
            self.monitor.observe(t, i, f);
        }
    }
    pub fn contact_monitor(&self) -> &ContactMonitor {
        &self.monitor
    }

    /// Force of every suspension connection on its bogie (N, in the bogie's frame rolled by
    /// the cant: x along, y lateral in the canted plane, z normal to it), without the static
    /// part: on a steady curve at balance speed the lateral component vanishes.
    pub fn connection_forces(&self, t: f64, q: &[f64], v: &[f64]) -> Vec<[f64; 3]> {
        (0..self.connections.len())
            .map(|c| {
                let (fc, _) = self.connection_force(c, t, q, v);
                fc
            })
            .collect()
    }

    /// Mechanical energy (J) without dampers and creep, on straight smooth track: kinetic
    /// energy of bodies and beam, suspension and static-load stiffness, beam strain energy,
    /// and per tire `k d^2 / 2 + F0 n . u_surface` (the static load's potential, whose gravity
    /// counterpart is in equilibrium). With every damper and creep force off, its rate equals
    /// [`TrainOnRoute::explicit_power`]: the work of the moving contacts.
    pub fn mechanical_energy(&mut self, t: f64, q: &[f64], v: &[f64]) -> f64 {
        let nv = self.n_vehicle;
        let mut e: f64 = (0..nv).map(|i| 0.5 * self.mass[i] * v[i] * v[i]).sum();
        for &(i, j, k) in &self.load_stiffness {
            e += 0.5 * q[i] * k * q[j];
        }
        for c in 0..self.connections.len() {
            let st = self.connection_state(c, t, q, v);
            let d = st.rx.apply_transpose(st.deflection);
            let k = self.connections[c].stiffness;
            e += 0.5 * (0..3).map(|x| k[x] * d[x] * d[x]).sum::<f64>();
        }
        e += self.route.energy(&q[nv..], &v[nv..]);
        for i in 0..self.tires.len() {
            self.build_map(i, t);
            self.gather(q, v);
            let tire = self.tires[i];
            let n = self.map.geometry.n;
            let rq = self.map_times(&self.map.r, &self.local_q);
            let gq = [0, 1, 2].map(|dd| Self::dot(&self.map.r[dd], &self.local_q, BODY_DOF));
            let d = -dot3(n, rq);
            // u_surface = G q_bogie - R q
            let n_surface = dot3(n, [gq[0] - rq[0], gq[1] - rq[1], gq[2] - rq[2]]);
            e += 0.5 * tire.k * d * d + tire.static_force * n_surface;
        }
        e
    }

    /// `dE/dt` at fixed coordinates: the power of the contacts moving over the deflected
    /// beam, `sum (F0 + k d) v n . (C q)` (W), for [`TrainOnRoute::mechanical_energy`].
    pub fn explicit_power(&mut self, t: f64, q: &[f64]) -> f64 {
        let mut p = 0.0;
        for i in 0..self.tires.len() {
            self.build_map(i, t);
            self.gather(q, q);
            let tire = self.tires[i];
            let n = self.map.geometry.n;
            let d = -dot3(n, self.map_times(&self.map.r, &self.local_q));
            let nc = dot3(n, self.map_times(&self.map.cv, &self.local_q));
            p += (tire.static_force + tire.k * d) * self.opts.speed * nc;
        }
        p
    }

    /// Station of tire `i`'s contact point at time `t`.
    #[inline]
    fn tire_station(&self, i: usize, t: f64) -> f64 {
        self.opts.front_station + self.opts.speed * t + self.tires[i].station_offset
    }

    /// The frame geometry of connection `c` at time `t` (time only).
    fn connection_frame(&self, c: usize, t: f64) -> ConnectionGeometry {
        let cn = &self.connections[c];
        let plan = &self.track.plan;
        let (sa, sb) = (
            self.body_station(cn.body_a, t),
            self.body_station(cn.body_b, t),
        );
        let rel = plan.relative_motion(sb, sa);
        ConnectionGeometry {
            rel,
            rz: Rot::new(rel.heading, 0.0),
            rx: Rot::new(0.0, plan.cant(sb)),
        }
    }

    /// The geometry of connection `c` at `(t, q, v)`: deflection `Delta = chord + Rz (r_a +
    /// Ga q_a) - (r_b + Gb q_b)` in the bogie's frame and its rate.
    fn connection_state(&self, c: usize, t: f64, q: &[f64], v: &[f64]) -> ConnectionState {
        let cn = &self.connections[c];
        let ConnectionGeometry { rel, rz, rx } = if self.geometry_time == t {
            self.connection_geometry[c]
        } else {
            self.connection_frame(c, t)
        };
        let vel = self.opts.speed;
        let (oa, ob) = (cn.body_a * BODY_DOF, cn.body_b * BODY_DOF);
        let ua = motion(&cn.ga, q, oa);
        let pa_local = [0, 1, 2].map(|d| cn.rest_a[d] + ua[d]);
        let pa = rz.apply(pa_local);
        let ub = motion(&cn.gb, q, ob);
        let deflection = [
            rel.chord + pa[0] - cn.rest_b[0] - ub[0],
            rel.offset + pa[1] - cn.rest_b[1] - ub[1],
            pa[2] - cn.rest_b[2] - ub[2],
        ];
        let mut st = ConnectionState {
            deflection,
            deflection_rate: [0.0; 3],
            rz,
            heading_rate: vel * rel.heading_rate,
            rx,
        };
        let va = rz.apply(motion(&cn.ga, v, oa));
        let vb = motion(&cn.gb, v, ob);
        let turn = st.turn(pa_local);
        st.deflection_rate = [
            vel * rel.chord_rate + turn[0] + va[0] - vb[0],
            vel * rel.offset_rate + turn[1] + va[1] - vb[1],
            va[2] - vb[2],
        ];
        st
    }

    /// Force of connection `c` in rolled axes (without static part) and the total force on
    /// the bogie in frame axes (with the static part rolled by the cant).
    fn connection_force(&self, c: usize, t: f64, q: &[f64], v: &[f64]) -> ([f64; 3], [f64; 3]) {
        let st = self.connection_state(c, t, q, v);
        self.connection_force_of(c, &st)
    }

    fn connection_force_of(&self, c: usize, st: &ConnectionState) -> ([f64; 3], [f64; 3]) {
        let cn = &self.connections[c];
        let d = st.rx.apply_transpose(st.deflection);
        let dr = st.rx.apply_transpose(st.deflection_rate);
        let fc = [0, 1, 2].map(|x| cn.stiffness[x] * d[x] + cn.damping[x] * dr[x]);
        let total = st.rx.apply([0, 1, 2].map(|x| fc[x] + cn.static_force[x]));
        (fc, total)
    }

    /// Fill `self.map` for tire `i` at time `t`: its bogie's columns, those of the span under
    /// it (if any), and the alignment at its station.
    /// The alignment at the station `x_offset` ahead of body `body`'s centre at time `t`.
    fn station_geometry(&self, body_offset: f64, x_offset: f64, t: f64) -> StationGeometry {
        let base = self.opts.front_station + self.opts.speed * t;
        let (s_body, s) = (base + body_offset, base + body_offset + x_offset);
        let track = &self.track;
        let ps = track.plan.state(s);
        StationGeometry {
            rel: track.plan.relative_motion(s_body, s),
            cant: ps.cant,
            cant_rate: ps.cant_rate,
            elevation: track.profile.elevation(s),
            grade: track.profile.grade(s),
            body_curvature: track.plan.curvature(s_body),
        }
    }

    /// The time-only geometry of tire `i` from the alignment at its station.
    fn tire_frame(&self, i: usize, t: f64, g: &StationGeometry) -> (Rot, TireGeometry) {
        let tire = &self.tires[i];
        let vel = self.opts.speed;
        let rel = &g.rel;
        let rot = Rot::new(rel.heading, g.cant);
        let n = rot.apply(tire.n0);
        let side = rot.apply(tire.s0);
        let tangent = [rot.ch, rot.sh, 0.0];
        // Rest surface point: (chord, offset, elevation) + T (0, eta, zeta).
        let (eta, zeta) = (tire.rest[1], tire.rest[2]);
        let a = eta * rot.cp - zeta * rot.sp;
        let b = eta * rot.sp + zeta * rot.cp;
        let tp = [-rot.sh * a, rot.ch * a, b];
        let delta = [
            tire.rest[0] - rel.chord - tp[0],
            tire.rest[1] - rel.offset - tp[1],
            tire.rest[2] - g.elevation - tp[2],
        ];
        // d(T p)/ds with a' = -cant' b, b' = cant' a.
        let (hr, da, db) = (rel.heading_rate, -g.cant_rate * b, g.cant_rate * a);
        let dtp = [
            -rot.ch * hr * a - rot.sh * da,
            -rot.sh * hr * a + rot.ch * da,
            db,
        ];
        let delta_rate = [
            -vel * (rel.chord_rate + dtp[0]),
            -vel * (rel.offset_rate + dtp[1]),
            -vel * (g.grade + dtp[2]),
        ];
        let (irr, slope) =
            self.track
                .irregularity
                .at(tire.surface, tire.left, self.tire_station(i, t));
        (
            rot,
            TireGeometry {
                n,
                s: side,
                t: tangent,
                delta,
                delta_rate,
                alpha: g.body_curvature * (-tire.rest[1] * side[0] + tire.rest[0] * side[1]),
                irregularity: irr,
                irregularity_rate: vel * slope,
            },
        )
    }

    /// Evaluate the time-only geometry of every tire, connection and body frame at `t`, once
    /// per time (an implicit step's Newton iterations reuse it). Tires of a bogie at the same
    /// offset along it (left and right) share one station geometry, and so do the
    /// connections of one bogie.
    fn update_geometry(&mut self, t: f64) {
        if self.geometry_time == t {
            return;
        }
        let mut tires = std::mem::take(&mut self.tire_geometry);
        let mut last: Option<(usize, f64, StationGeometry)> = None;
        for (i, slot) in tires.iter_mut().enumerate() {
            let tire = self.tires[i];
            let g = match last {
                Some((b, x, g)) if b == tire.body && x == tire.rest[0] => g,
                _ => self.station_geometry(tire.body_station_offset, tire.rest[0], t),
            };
            last = Some((tire.body, tire.rest[0], g));
            *slot = self.tire_frame(i, t, &g);
        }
        self.tire_geometry = tires;
        let mut conns = std::mem::take(&mut self.connection_geometry);
        conns.clear();
        for c in 0..self.connections.len() {
            let same = c > 0
                && self.connections[c - 1].body_a == self.connections[c].body_a
                && self.connections[c - 1].body_b == self.connections[c].body_b;
            let g = if same {
                conns[c - 1]
            } else {
                self.connection_frame(c, t)
            };
            conns.push(g);
        }
        self.connection_geometry = conns;
        let mut frames = std::mem::take(&mut self.body_frames);
        frames.clear();
        for b in 0..self.train.bodies().len() {
            let ps = self.track.plan.state(self.body_station(b, t));
            frames.push((ps.curvature, ps.curvature_rate));
        }
        self.body_frames = frames;
        self.geometry_time = t;
    }

    /// Fill `self.map` for tire `i` at time `t`: its bogie's columns, those of the span under
    /// it (if any), and the alignment at its station.
    fn build_map(&mut self, i: usize, t: f64) {
        self.update_geometry(t);
        let tire = self.tires[i];
        let s = self.tire_station(i, t);
        let (rot, geometry) = self.tire_geometry[i];
        let m = &mut self.map;
        m.geometry = geometry;
        m.rot = rot;
        let b0 = tire.body * BODY_DOF;
        for k in 0..BODY_DOF {
            m.idx[k] = b0 + k;
            for d in 0..3 {
                m.r[d][k] = tire.g[d][k];
                m.cv[d][k] = 0.0;
            }
            m.a[k] = 0.0;
        }
        // Relative rotation about the normal: bogie part (phi, theta, psi) . n.
        m.a[2] = geometry.n[0];
        m.a[3] = geometry.n[1];
        m.a[4] = geometry.n[2];
        m.len = BODY_DOF;
        let Some((span_index, x)) = self.route.locate(s) else {
            return;
        };
        let span = &self.route.spans()[span_index];
        let o = self.n_vehicle + self.route.dof_offset(span_index);
        let nd = span.n_dof();
        m.len = BODY_DOF + nd;
        for k in 0..nd {
            m.idx[BODY_DOF + k] = o + k;
            for d in 0..3 {
                m.r[d][BODY_DOF + k] = 0.0;
                m.cv[d][BODY_DOF + k] = 0.0;
            }
            m.a[BODY_DOF + k] = 0.0;
        }
        // Left and right tires at one offset share the shapes.
        if self.shapes_at != Some((span_index, x)) {
            self.shapes.evaluate(span.length(), x);
            self.shapes_at = Some((span_index, x));
        }
        let (r, cv, a) = (&mut m.r, &mut m.cv, &mut m.a);
        Self::for_each_beam_entry(&self.tires[i], span, &self.shapes, |k, e| match e {
            Entry::R(d, v) => r[d][BODY_DOF + k] += v,
            Entry::C(d, v) => cv[d][BODY_DOF + k] += v,
            Entry::A(v) => a[BODY_DOF + k] += v,
        });
    }

    /// Force vector on the gathered tire `i`'s point (bogie frame) and its aligning moment;
    /// keeps the radial force for [`TrainOnRoute::radial_forces`].
    fn tire_force(&mut self, i: usize) -> ([f64; 3], f64) {
        let response = self.tire_state(i);
        self.tire_force_from(i, response)
    }

    /// The force vector and aligning moment of tire `i` from its response (`tire_response`).
    fn tire_force_from(&mut self, i: usize, response: TireResponse) -> ([f64; 3], f64) {
        let (raw, alpha, rv) = response;
        let tire = self.tires[i];
        let radial = raw.max(0.0);
        self.radial_forces[i] = radial;
        let g = self.tire_geometry[i].1;
        // Radial along n; creep only while in contact.
        let (side_force, moment, fx) = if radial > 0.0 {
            (
                -tire.k_alpha * alpha,
                tire.k_m * alpha,
                -tire.k_x * dot3(g.t, rv) / self.opts.speed,
            )
        } else {
            (0.0, 0.0, 0.0)
        };
        let fvec = [0, 1, 2].map(|d| radial * g.n[d] + side_force * g.s[d] + fx * g.t[d]);
        (fvec, moment)
    }

    /// Force of every tire on its bogie (N, in the bogie's frame: x along the tangent at the
    /// bogie's station, y left, z up), total (static load included).
    pub fn tire_force_vectors(&mut self, t: f64, q: &[f64], v: &[f64]) -> Vec<[f64; 3]> {
        (0..self.tires.len())
            .map(|i| {
                self.build_map(i, t);
                self.gather(q, v);
                self.tire_force(i).0
            })
            .collect()
    }

    /// Gather the local coordinates of the current map.
    fn gather(&mut self, q: &[f64], v: &[f64]) {
        for k in 0..self.map.len {
            self.local_q[k] = q[self.map.idx[k]];
            self.local_v[k] = v[self.map.idx[k]];
        }
    }

    fn dot(row: &[f64], x: &[f64], len: usize) -> f64 {
        row[..len].iter().zip(&x[..len]).map(|(a, b)| a * b).sum()
    }

    /// `rows x` of the current map as a vector in the bogie's frame: the body columns as
    /// they are, the beam columns' sum rotated from section axes.
    fn map_times(&self, rows: &[Vec<f64>; 3], x: &[f64]) -> [f64; 3] {
        let len = self.map.len;
        let mut body = [0.0; 3];
        let mut beam = [0.0; 3];
        for d in 0..3 {
            body[d] = Self::dot(&rows[d], x, BODY_DOF);
            beam[d] = rows[d][BODY_DOF..len]
                .iter()
                .zip(&x[BODY_DOF..len])
                .map(|(a, b)| a * b)
                .sum();
        }
        let b = self.map.rot.apply(beam);
        [body[0] + b[0], body[1] + b[1], body[2] + b[2]]
    }

    /// Radial force before clipping, `alpha`, and the material relative velocity `R q'`, for
    /// the gathered tire `i`.
    fn tire_state(&self, i: usize) -> TireResponse {
        let m = &self.map;
        let rv = self.map_times(&m.r, &self.local_v);
        let rq = self.map_times(&m.r, &self.local_q);
        let cq = self.map_times(&m.cv, &self.local_q);
        self.tire_response(i, &m.geometry, rq, rv, cq, self.local_q[3], self.local_q[4])
    }

    /// The tire law from the relative motion `R q`, `R q'`, `C q` (bogie frame) and the
    /// bogie's pitch and yaw: radial force before clipping, `alpha`, and `R q'`.
    #[allow(clippy::too_many_arguments)]
    fn tire_response(
        &self,
        i: usize,
        g: &TireGeometry,
        rq: [f64; 3],
        rv: [f64; 3],
        cq: [f64; 3],
        theta: f64,
        psi: f64,
    ) -> TireResponse {
        let tire = &self.tires[i];
        let vel = self.opts.speed;
        let u = [0, 1, 2].map(|d| rq[d] + g.delta[d]);
        let ud = [0, 1, 2].map(|d| rv[d] - vel * cq[d] + g.delta_rate[d]);
        let d = -dot3(g.n, u) + g.irregularity;
        let d_dot = -dot3(g.n, ud) + g.irregularity_rate;
        let raw = tire.static_force + tire.k * d + tire.c * d_dot;
        // alpha = s . (R q') / v - s . (H q_bogie) + alpha_rest, H q_bogie = (0, psi, -theta).
        let s = g.s;
        let alpha = dot3(s, rv) / vel - (s[1] * psi - s[2] * theta) + g.alpha;
        (raw, alpha, rv)
    }

    /// Tire `i`'s response at `(t, q, v)` (`tire_response`) and the span under it, mode by
    /// mode: the fast path of the force evaluation. Needs `update_geometry(t)`.
    fn contact(
        &mut self,
        i: usize,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> (TireResponse, Option<(usize, f64)>) {
        let tire = self.tires[i];
        let (rot, g) = self.tire_geometry[i];
        let ob = tire.body * BODY_DOF;
        let (mut rq, mut rv) = (motion(&tire.g, q, ob), motion(&tire.g, v, ob));
        let mut cq = [0.0; 3];
        let located = self.route.locate(self.tire_station(i, t));
        if let Some((span, x)) = located {
            if self.shapes_at != Some((span, x)) {
                self.shapes.evaluate(self.route.spans()[span].length(), x);
                self.shapes_at = Some((span, x));
            }
            let o = self.n_vehicle + self.route.dof_offset(span);
            let nd = self.route.spans()[span].n_dof();
            let (bq, bc) = self.beam_motion(i, span, &q[o..o + nd]);
            let (bv, _) = self.beam_motion(i, span, &v[o..o + nd]);
            let (bq, bv) = (rot.apply(bq), rot.apply(bv));
            for d in 0..3 {
                rq[d] += bq[d];
                rv[d] += bv[d];
            }
            cq = rot.apply(bc);
        }
        (
            self.tire_response(i, &g, rq, rv, cq, q[ob + 3], q[ob + 4]),
            located,
        )
    }

    /// Visit the non-zero beam entries of tire `i`'s map on `span` (local column `k`): rows
    /// of `R` (`-B`: tire minus surface) and of `C` (`+B_x`) in section axes, and the
    /// aligning map `a` (the section's rotation about the normal). The surface point moves by
    /// `u_x = U sl`, `u_y = (V - h Phi) sin`, `u_z = (W + y Phi) sin`; the section rotates
    /// about z by the lateral bending rotation and about y by minus the vertical one (Euler:
    /// the slopes `k cos`). One definition for the dense map, the motion and the load; each
    /// call site is inlined with its entry kind known, so only non-zeros cost anything.
    #[inline(always)]
    fn for_each_beam_entry(
        tire: &TireData,
        span: &monorail_beam::Span,
        shapes: &ModeShapes,
        mut visit: impl FnMut(usize, Entry),
    ) {
        // The surface point's map `B` (monorail-beam): `R = -B`, `C = +B_x`, and the aligning
        // map minus the section's rotation about n (n_x = 0: the roll never enters).
        let n0 = tire.n0;
        span.for_each_point_entry(shapes, tire.beam_y, tire.beam_h, |k, e| match e {
            PointEntry::Displacement(d, v) => visit(k, Entry::R(d, -v)),
            PointEntry::Slope(d, v) => visit(k, Entry::C(d, v)),
            PointEntry::Rotation(d, v) if d > 0 => visit(k, Entry::A(-n0[d] * v)),
            PointEntry::Rotation(..) | PointEntry::Twist(_) => {}
        });
    }

    /// The beam surface's motion at tire `i` in section axes from the span's modal
    /// coordinates `x` (`q` or `q'`): `-B x` (the beam part of `R x`) and `B_x x`.
    fn beam_motion(&self, i: usize, span: usize, x: &[f64]) -> ([f64; 3], [f64; 3]) {
        let (mut u, mut c) = ([0.0; 3], [0.0; 3]);
        let sp = &self.route.spans()[span];
        Self::for_each_beam_entry(&self.tires[i], sp, &self.shapes, |k, e| match e {
            Entry::R(d, v) => u[d] += v * x[k],
            Entry::C(d, v) => c[d] += v * x[k],
            Entry::A(_) => {}
        });
        (u, c)
    }

    /// Generalized forces on span `span`'s coordinates (`f` its slice) of a force `fsec`
    /// (section axes) and an aligning moment `moment` at tire `i`: the transpose of the map.
    fn beam_load(&self, i: usize, span: usize, fsec: [f64; 3], moment: f64, f: &mut [f64]) {
        let sp = &self.route.spans()[span];
        Self::for_each_beam_entry(&self.tires[i], sp, &self.shapes, |k, e| match e {
            Entry::R(d, v) => f[k] += v * fsec[d],
            Entry::A(v) => f[k] += v * moment,
            Entry::C(..) => {}
        });
    }
}

impl SecondOrderSystem for TrainOnRoute {
    fn n_dof(&self) -> usize {
        self.n_vehicle + self.route.n_dof()
    }

    fn force(&mut self, t: f64, q: &[f64], v: &[f64], f: &mut [f64]) {
        let nv = self.n_vehicle;
        f[..nv].fill(0.0);
        for &(i, j, k) in &self.load_stiffness {
            f[i] -= k * q[j];
        }
        // Frame loads of the yawing frames: centrifugal and yaw at each body's own station.
        self.update_geometry(t);
        let v2 = self.opts.speed * self.opts.speed;
        for (b, body) in self.train.bodies().iter().enumerate() {
            let (kappa, kappa_rate) = self.body_frames[b];
            f[b * BODY_DOF] -= body.inertia.mass * v2 * kappa;
            f[b * BODY_DOF + 4] -= body.inertia.yaw_inertia * v2 * kappa_rate;
        }
        for c in 0..self.connections.len() {
            let cn = self.connections[c];
            let st = self.connection_state(c, t, q, v);
            let (_, total) = self.connection_force_of(c, &st);
            let (oa, ob) = (cn.body_a * BODY_DOF, cn.body_b * BODY_DOF);
            // Bogie: +Gb' (F - F0); car body: -(Rz Ga)' F + Ga' F0 = Ga' (F0 - Rz' F) (the
            // static parts are in equilibrium with gravity on straight track).
            let back = st.rz.apply_transpose(total);
            for k in 0..BODY_DOF {
                let mut fb = 0.0;
                let mut fa = 0.0;
                for d in 0..3 {
                    fb += cn.gb[d][k] * (total[d] - cn.static_force[d]);
                    fa += cn.ga[d][k] * (cn.static_force[d] - back[d]);
                }
                f[ob + k] += fb;
                f[oa + k] += fa;
            }
        }
        self.route.internal_force(&q[nv..], &v[nv..], &mut f[nv..]);
        // Tires, mode by mode (the dense map of `build_map` serves the tangent; the two are
        // the same sums, checked against each other by the finite-difference tangent test).
        for i in 0..self.tires.len() {
            let tire = self.tires[i];
            let (rot, g) = self.tire_geometry[i];
            let ob = tire.body * BODY_DOF;
            let (response, located) = self.contact(i, t, q, v);
            let (fvec, moment) = self.tire_force_from(i, response);
            // Bogie: G' (F - n0 F0) (the static load on straight track is in equilibrium
            // with gravity and the suspension preloads) and the moment about n.
            let f0 = tire.static_force;
            for k in 0..BODY_DOF {
                let mut x = 0.0;
                for d in 0..3 {
                    x += tire.g[d][k] * (fvec[d] - tire.n0[d] * f0);
                }
                f[ob + k] += x;
            }
            f[ob + 2] += moment * g.n[0];
            f[ob + 3] += moment * g.n[1];
            f[ob + 4] += moment * g.n[2];
            if let Some((span, _)) = located {
                let o = nv + self.route.dof_offset(span);
                let nd = self.route.spans()[span].n_dof();
                let fsec = rot.apply_transpose(fvec);
                self.beam_load(i, span, fsec, moment, &mut f[o..o + nd]);
            }
        }
    }

    fn solve_mass(&self, rhs: &mut [f64]) {
        for (r, m) in rhs[..self.n_vehicle].iter_mut().zip(&self.mass) {
            *r /= m;
        }
        self.route.solve_mass(&mut rhs[self.n_vehicle..]);
    }

    fn stiffest_modes(&self) -> Vec<(f64, f64, String)> {
        let mut out = Vec::new();
        // Each bogie on all its tires at once (rigid ground): omega^2 <= sum k |G' n|^2 / m,
        // the trace bound over its translational and rotational inertias.
        for (b, body) in self.train.bodies().iter().enumerate() {
            let mut w2 = 0.0;
            let mut c_sum = 0.0;
            let mut creep = 0.0;
            let inertia = [
                body.inertia.mass,
                body.inertia.mass,
                body.inertia.roll_inertia,
                body.inertia.pitch_inertia,
                body.inertia.yaw_inertia,
            ];
            for t in self.tires.iter().filter(|t| t.body == b) {
                for (k, m) in inertia.iter().enumerate() {
                    let gn: f64 = (0..3).map(|d| t.g[d][k] * t.n0[d]).sum();
                    w2 += t.k * gn * gn / m;
                    c_sum += t.c * gn * gn / m;
                    let gs: f64 = (0..3).map(|d| t.g[d][k] * t.s0[d]).sum();
                    creep +=
                        (t.k_alpha * gs * gs + t.k_x * t.g[0][k].powi(2)) / (m * self.opts.speed);
                }
            }
            if w2 > 0.0 {
                let w = w2.sqrt();
                out.push((
                    w,
                    (c_sum / (2.0 * w)).min(0.99),
                    format!("the tires of {}", self.train.body_name(b)),
                ));
            }
            if creep > 0.0 {
                // Creep acts as a damper of rate creep (1/s); Zhai's damped limit at xi = 1/2
                // with omega = creep is below the exact bound 1/creep.
                out.push((
                    creep,
                    0.5,
                    format!("the tire creep of {}", self.train.body_name(b)),
                ));
            }
        }
        // Beam modes, stiffened by every tire of the train at once (an over-estimate that
        // keeps the bound safe), against the deflection modes' modal mass rho A L / 2.
        let k_total: f64 = self.tires.iter().map(|t| t.k).sum();
        for (i, span) in self.route.spans().iter().enumerate() {
            let (w, xi) = span.highest_mode();
            let modal_mass = 0.5 * span.section().mass_per_length() * span.length();
            out.push((
                (w * w + k_total / modal_mass).sqrt(),
                xi,
                format!("the highest mode kept on span {}", i + 1),
            ));
        }
        out
    }

    fn dof_name(&self, dof: usize) -> String {
        if dof < self.n_vehicle {
            self.train.dof_name(dof)
        } else {
            self.route.dof_label(dof - self.n_vehicle)
        }
    }
}

impl TangentSystem for TrainOnRoute {
    fn mass_times(&self, x: &[f64], out: &mut [f64]) {
        let nv = self.n_vehicle;
        for i in 0..nv {
            out[i] = self.mass[i] * x[i];
        }
        self.route.mass_times(&x[nv..], &mut out[nv..]);
    }

    fn pattern_key(&self, t: f64) -> u64 {
        // FNV-1a over the span under every tire: changes exactly when a tire crosses a joint
        // or enters / leaves the route.
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for i in 0..self.tires.len() {
            let span = self
                .route
                .locate(self.tire_station(i, t))
                .map_or(u64::MAX, |(s, _)| s as u64);
            h = (h ^ span).wrapping_mul(0x0100_0000_01b3);
        }
        h
    }

    fn pattern(&self, t: f64, entries: &mut Vec<(usize, usize)>) {
        entries.extend(self.load_stiffness.iter().map(|&(i, j, _)| (i, j)));
        for c in &self.connections {
            let (oa, ob) = (c.body_a * BODY_DOF, c.body_b * BODY_DOF);
            for r in (oa..oa + BODY_DOF).chain(ob..ob + BODY_DOF) {
                for k in (oa..oa + BODY_DOF).chain(ob..ob + BODY_DOF) {
                    entries.push((r, k));
                }
            }
        }
        let nv = self.n_vehicle;
        self.route
            .for_each_matrix_entry(nv, 1.0, 1.0, 1.0, |i, j, _| entries.push((i, j)));
        for (i, tire) in self.tires.iter().enumerate() {
            let b0 = tire.body * BODY_DOF;
            let mut cols: Vec<usize> = (b0..b0 + BODY_DOF).collect();
            if let Some((s, _)) = self.route.locate(self.tire_station(i, t)) {
                let o = nv + self.route.dof_offset(s);
                cols.extend(o..o + self.route.spans()[s].n_dof());
            }
            for &r in &cols {
                for &c in &cols {
                    entries.push((r, c));
                }
            }
        }
    }

    fn tangent(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        cm: f64,
        cc: f64,
        ck: f64,
        out: &mut TangentAssembler<'_>,
    ) {
        let nv = self.n_vehicle;
        for i in 0..nv {
            out.add(i, i, cm * self.mass[i]);
        }
        for &(i, j, k) in &self.load_stiffness {
            out.add(i, j, ck * k);
        }
        // Connections: J' (ck (Kr J + Cr L) + cc Cr J) with J = [Ja, -Gb], L = [La, 0] and
        // Kr = Rx K Rx', Cr = Rx C Rx' (spring axes rolled by the cant).
        for c in 0..self.connections.len() {
            let cn = self.connections[c];
            let st = self.connection_state(c, t, q, v);
            let (ja, la) = st.jacobians(&cn.ga);
            let rolled = |diag: [f64; 3]| -> [[f64; 3]; 3] {
                let mut m = [[0.0; 3]; 3];
                for e in 0..3 {
                    let mut unit = [0.0; 3];
                    unit[e] = 1.0;
                    let col = st.rx.apply(unit); // Rx e_e
                    for r in 0..3 {
                        for k in 0..3 {
                            m[r][k] += col[r] * diag[e] * col[k];
                        }
                    }
                }
                m
            };
            let (kr, cr) = (rolled(cn.stiffness), rolled(cn.damping));
            let jcol = |k: usize, d: usize| -> f64 {
                if k < BODY_DOF {
                    ja[d][k]
                } else {
                    -cn.gb[d][k - BODY_DOF]
                }
            };
            let lcol = |k: usize, d: usize| -> f64 { if k < BODY_DOF { la[d][k] } else { 0.0 } };
            let idx = |k: usize| {
                if k < BODY_DOF {
                    cn.body_a * BODY_DOF + k
                } else {
                    cn.body_b * BODY_DOF + k - BODY_DOF
                }
            };
            for r in 0..2 * BODY_DOF {
                for k in 0..2 * BODY_DOF {
                    let mut x = 0.0;
                    for d in 0..3 {
                        let jr = jcol(r, d);
                        if jr == 0.0 {
                            continue;
                        }
                        for e in 0..3 {
                            x += jr
                                * (ck * (kr[d][e] * jcol(k, e) + cr[d][e] * lcol(k, e))
                                    + cc * cr[d][e] * jcol(k, e));
                        }
                    }
                    if x != 0.0 {
                        out.add(idx(r), idx(k), x);
                    }
                }
            }
        }
        self.route
            .for_each_matrix_entry(nv, cm, cc, ck, |i, j, x| out.add(i, j, x));
        let vel = self.opts.speed;
        for i in 0..self.tires.len() {
            self.build_map(i, t);
            self.gather(q, v);
            let (raw, _, _) = self.tire_state(i);
            if raw <= 0.0 {
                continue; // separated: no force, no tangent
            }
            let tire = self.tires[i];
            let len = self.map.len;
            let m = &self.map;
            let g = m.geometry;
            // Directions for the body columns (frame) and the beam columns (section axes).
            let wn = [g.n, tire.n0];
            let ws = [g.s, tire.s0];
            let wt = [g.t, [1.0, 0.0, 0.0]];
            let proj = |rows: &[Vec<f64>; 3], w: &[[f64; 3]; 2], k: usize| -> f64 {
                let w = &w[usize::from(k >= BODY_DOF)];
                rows[0][k] * w[0] + rows[1][k] * w[1] + rows[2][k] * w[2]
            };
            let s = g.s;
            // H~' s: only theta (col 3) and psi (col 4) of the bogie: (0, psi, -theta) . s.
            let hs = |k: usize| match k {
                3 => -s[2],
                4 => s[1],
                _ => 0.0,
            };
            // Projections of every column, once.
            let [pn, ps, pt, pc, ph] = &mut self.columns;
            for k in 0..len {
                pn[k] = proj(&m.r, &wn, k);
                ps[k] = proj(&m.r, &ws, k);
                pt[k] = proj(&m.r, &wt, k);
                pc[k] = proj(&m.cv, &wn, k);
                ph[k] = hs(k);
            }
            self.dense[..len * len].fill(0.0);
            for r in 0..len {
                let (rn, rs, rx, ar) = (pn[r], ps[r], pt[r], m.a[r]);
                for c in 0..len {
                    let (rn_c, rs_c, rx_c) = (pn[c], ps[c], pt[c]);
                    let (cn_c, hs_c) = (pc[c], ph[c]);
                    let mut x =
                        (ck * tire.k + cc * tire.c) * rn * rn_c - ck * tire.c * vel * rn * cn_c;
                    x += -ck * tire.k_alpha * rs * hs_c + cc * tire.k_alpha / vel * rs * rs_c;
                    x += ck * tire.k_m * ar * hs_c - cc * tire.k_m / vel * ar * rs_c;
                    x += cc * tire.k_x / vel * rx * rx_c;
                    self.dense[r * len + c] = x;
                }
            }
            for r in 0..len {
                for c in 0..len {
                    let x = self.dense[r * len + c];
                    if x != 0.0 {
                        out.add(m.idx[r], m.idx[c], x);
                    }
                }
            }
        }
    }
}
