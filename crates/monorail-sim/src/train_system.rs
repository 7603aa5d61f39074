//! The coupled system: a train on its tires over a route of flexible spans, along a spatial
//! alignment with beam-surface irregularities.
//!
//! Coordinates: the train's body coordinates (5 per body, measured from static equilibrium
//! on rigid level straight track; lateral and yaw relative to the alignment's tangent at the
//! body's own station, vertical, roll and pitch absolute), then the route's modal
//! coordinates. Every body is linearised about its rest pose on the track at its own station
//! (pitched by the grade, rolled by the cant, its centre of gravity on the tilted normal of the
//! running surface): its points move by `G(R0 r) q` about where that pose puts them. Every
//! tire couples its bogie with the span under its contact point through one relative-motion
//! map `u_rel = R q + delta(t)`, `R = [G(R0 r), -T B]` (tire point minus beam surface point,
//! in the bogie's frame): `T` rotates the beam section at the contact station (heading
//! difference, grade and cant) into that frame and `delta` is the exact rest geometry of the
//! contact (chord, versine, elevation, cant). The tire laws are `monorail_contact::tire`'s:
//! radial force `F = max(0, F0 + k d + c d')` with `d = -n . u_rel + r` (`r`: irregularity),
//! side force `-K_alpha alpha` along the surface's lateral `s`, aligning moment `K_m alpha`
//! about `n`, longitudinal creep along the tangent `t`, plus the traction that holds the
//! along-track weight on a grade. The force on the system is `R' F_vec + a' M` (action =
//! reaction, one map both ways) and the tangent is its exact derivative, so the explicit and
//! implicit paths integrate the same equations. Suspension connections follow
//! `monorail_vehicle::suspension` in the frames of the alignment. The model ([`TrainModel`])
//! is immutable and shared; a run ([`TrainOnRoute`]) holds only its workspace. Derivations:
//! `docs/coupled-model.md`, `docs/alignment-coupling.md`.

// Loops over the three track axes index several arrays at once, as the equations do.
#![allow(clippy::needless_range_loop)]

use std::sync::Arc;

use monorail_beam::{ModeShapes, PointEntry, PointLoad, Route, SectionMotion};
use monorail_contact::{
    BODY_DOF, ContactMonitor, PointJacobian, Rotation as Rot, TireKind, TireParams,
    add_point_force, cross, friction_limited, longitudinal_force, point_jacobian, point_motion,
    radial_force_unclipped, side_force_and_moment, sin_cos,
};
use monorail_integrate::{
    LinearBlock, SecondOrderSystem, StiffMode, TangentAssembler, TangentSystem,
};
use monorail_track::{Surface, Track};
use monorail_vehicle::{Connection, ConnectionFrame, StaticEquilibrium, Train};

use crate::error::SimError;

/// One non-zero of a tire's beam map: a row of `R` or `C` (axis, value), or the aligning map.
#[derive(Debug, Clone, Copy)]
enum Entry {
    R(usize, f64),
    C(usize, f64),
    A(f64),
}

/// A tire's radial force before clipping, its side-slip velocity and heading (the arguments
/// of [`side_force_and_moment`]) and the relative velocity `R q'`.
type TireResponse = (f64, f64, f64, [f64; 3]);

/// `cos(atan G)` at station `s`: the horizontal share of a length along the track.
#[inline]
fn cos_grade(track: &Track, s: f64) -> f64 {
    let g = track.profile.grade(s);
    1.0 / (1.0 + g * g).sqrt()
}

/// Grade `G`, grade angle `atan(G)` and its rate along the station `d(atan G)/ds` at
/// station `s`.
#[inline]
fn grade_angle(track: &Track, s: f64) -> (f64, f64, f64) {
    let g = track.profile.grade(s);
    (
        g,
        g.atan(),
        track.profile.vertical_curvature(s) / (1.0 + g * g),
    )
}

/// The rest pose of a body on the track at one time: pitched by the grade and rolled by the
/// cant at its own station, its centre of gravity on the tilted normal of the running surface
/// at its height above it. Bodies, springs and contacts are linearised about it.
#[derive(Debug, Clone, Copy)]
struct BodyRest {
    /// `R0 = Ry(-atan G) Rx(cant)` in the body's frame, and the roll alone `Rx(cant)`.
    rot: Rot,
    roll: Rot,
    /// Rest coordinates `(y, z, phi, theta, psi)` of the body (from level static
    /// equilibrium; the yaw of a car body on its chord is not included).
    q: [f64; BODY_DOF],
    /// Their time rates.
    v: [f64; BODY_DOF],
    /// Prescribed longitudinal position of the centre of gravity in the frame (m) and its
    /// rate (m/s): behind the station by `H sin(atan G)` on an up-grade.
    x: f64,
    x_rate: f64,
    /// Height of the centre of gravity above the running surface (m).
    height: f64,
    /// The body's station (m).
    station: f64,
    /// Curvature of the plan at the body's station (1/m) and its rate along it (1/m^2).
    curvature: f64,
    curvature_rate: f64,
}

impl BodyRest {
    /// Where the point at level offset `r` from the centre of gravity is, in the body's frame,
    /// less its motion `G(R0 r) q` from the body's coordinates: with the exact rest geometry,
    /// `(x, 0, H) + R0 r - omega0 x (R0 r)`, so the point sits at `R0 r` from the centre at
    /// rest and moves by `G(R0 r)` about it.
    fn point(&self, r: [f64; 3]) -> ([f64; 3], PointJacobian) {
        let rr = self.rot.apply(r);
        let w = cross([self.q[2], self.q[3], 0.0], rr);
        (
            [
                self.x + rr[0] - w[0],
                rr[1] - w[1],
                self.height + rr[2] - w[2],
            ],
            point_jacobian(rr),
        )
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
    /// Contact point relative to the beam's shear-centre axis: lateral offset and height (m).
    beam_y: f64,
    beam_h: f64,
    /// `G0' n0 F0`: the static load's generalized force on the bogie on level track.
    static_load: [f64; BODY_DOF],
    /// The tire's laws ([`monorail_contact::tire`]) with the static radial force as the
    /// reference `P0` (running tires: their share of the weight; side wheels: the preload)
    /// and no longitudinal creep for the side wheels.
    law: TireParams,
}

/// The alignment at one tire at one time, in its bogie's frame.
#[derive(Debug, Clone, Copy, Default)]
struct TireGeometry {
    n: [f64; 3],
    s: [f64; 3],
    /// Surface tangent.
    t: [f64; 3],
    /// Station of the contact (m).
    station: f64,
    /// The bogie's point Jacobian at the contact, `G(R0 r)` (about the rest pose).
    g: PointJacobian,
    /// Rest geometry `delta` of `u_rel` and its time rate.
    delta: [f64; 3],
    delta_rate: [f64; 3],
    /// Traction (running tires, N along `t`): the share of the along-track weight component
    /// this tire holds, `F0 sin(atan G)`.
    traction: f64,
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
    cant_rate: f64,
    elevation: f64,
    grade: f64,
    /// Rate of the grade angle `atan G` along the station (rad/m).
    pitch_rate: f64,
    /// Curvature at the body's own station.
    body_curvature: f64,
    /// The section axes `T = Rz(heading) Ry(-pitch) Rx(cant)` and the sines and cosines of
    /// its three factors' angles (heading, -pitch, cant).
    rot: Rot,
    trig: [(f64, f64); 3],
}

/// A suspension connection (car body `a` to bogie `b`): its law and its static force.
#[derive(Debug, Clone)]
struct ConnectionData {
    law: Connection,
    /// Static force on body `b` (N, level axes).
    static_force: [f64; 3],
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
            rot: Rot::IDENTITY,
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

/// What never changes during a run of a train coupled to a route of spans along a track: the
/// built train, route, track and every tire's and connection's precomputed data. Immutable,
/// `Send + Sync`: many runs (threads) share one model by reference through an `Arc`, each
/// with its own [`TrainOnRoute`] workspace.
#[derive(Debug)]
pub struct TrainModel {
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
    /// Per body: its car body's station relative to the train's front at t = 0, and its own
    /// offset from it along the car (0 for a car body; a bogie's `+-l_c`, measured along the
    /// car, so its station is `l_c cos(atan G)` ahead of the car body's on a grade).
    body_stations: Vec<(f64, f64)>,
}

/// A train coupled to a route of spans along a track: a shared [`TrainModel`] and the per-run
/// workspace (caches of the time-only geometry, the tire map scratch, the contact monitor).
pub struct TrainOnRoute {
    model: Arc<TrainModel>,
    shapes: ModeShapes,
    /// `(span, x)` the shapes were last evaluated at.
    shapes_at: Option<(usize, f64)>,
    map: TireMap,
    /// Time-only geometry of every tire, connection and body frame, valid at `geometry_time`.
    geometry_time: f64,
    tire_geometry: Vec<(Rot, TireGeometry)>,
    connection_geometry: Vec<ConnectionFrame>,
    /// Curvature and its rate at each body's station.
    body_frames: Vec<(f64, f64)>,
    /// Rest pose of each body on the track, valid at `geometry_time`.
    body_rest: Vec<BodyRest>,
    monitor: ContactMonitor,
    /// The beam's section motion (from q and from q') at the contact station `(span, x)`
    /// last evaluated within the current force evaluation.
    station_motion: Option<((usize, f64), SectionMotion, SectionMotion)>,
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
    point_motion(g, &q[o..o + BODY_DOF])
}

impl TrainModel {
    /// Build the model of `train` coupled to `route` along `track`, with the static loads of
    /// `equilibrium` (on level straight track).
    pub fn new(
        train: Train,
        route: Route,
        track: Arc<Track>,
        equilibrium: &StaticEquilibrium,
        opts: CouplingOptions,
    ) -> Result<Arc<Self>, SimError> {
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
            .map(|(c, &f0)| ConnectionData {
                law: c.clone(),
                static_force: f0,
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
                let g = point_jacobian(t.offset);
                TireData {
                    body: t.body,
                    g,
                    static_load: std::array::from_fn(|k| (0..3).map(|d| g[d][k] * n[d] * f0).sum()),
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
                    beam_y: t.offset[1],
                    beam_h: contact_height + opts.shear_centre_depth,
                    law: TireParams {
                        preload: f0,
                        longitudinal_stiffness: if t.kind == TireKind::Running {
                            t.params.longitudinal_stiffness
                        } else {
                            0.0
                        },
                        ..t.params
                    },
                }
            })
            .collect();
        let body_stations = bodies
            .iter()
            .map(|b| {
                let car_body = bodies
                    .iter()
                    .find(|x| x.car == b.car && x.kind == monorail_vehicle::BodyKind::CarBody)
                    .map_or(b.station_offset, |x| x.station_offset);
                (car_body, b.station_offset - car_body)
            })
            .collect();
        Ok(Arc::new(Self {
            train,
            route,
            track,
            opts,
            n_vehicle,
            mass,
            load_stiffness,
            connections,
            tires,
            body_stations,
        }))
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
}

/// A run reads its model's train, route, track and speed directly.
impl std::ops::Deref for TrainOnRoute {
    type Target = TrainModel;
    fn deref(&self) -> &TrainModel {
        &self.model
    }
}

impl TrainOnRoute {
    /// Build the model ([`TrainModel::new`]) and a workspace for it.
    pub fn new(
        train: Train,
        route: Route,
        track: Arc<Track>,
        equilibrium: &StaticEquilibrium,
        opts: CouplingOptions,
    ) -> Result<Self, SimError> {
        Ok(Self::from_model(TrainModel::new(
            train,
            route,
            track,
            equilibrium,
            opts,
        )?))
    }

    /// A fresh workspace on a shared model: runs on different threads share the model.
    pub fn from_model(model: Arc<TrainModel>) -> Self {
        let max_span = model
            .route
            .spans()
            .iter()
            .map(|s| s.n_dof())
            .max()
            .unwrap_or(0);
        let max_modes = model
            .route
            .spans()
            .iter()
            .map(|s| s.n_modes())
            .max()
            .unwrap_or(1);
        let len = BODY_DOF + max_span;
        let n_tires = model.tires.len();
        Self {
            model,
            shapes: ModeShapes::new(max_modes),
            shapes_at: None,
            map: TireMap::new(len.max(2 * BODY_DOF)),
            geometry_time: f64::NAN,
            tire_geometry: vec![(Rot::IDENTITY, TireGeometry::default()); n_tires],
            connection_geometry: Vec::new(),
            body_frames: Vec::new(),
            body_rest: Vec::new(),
            monitor: ContactMonitor::new(n_tires),
            station_motion: None,
            radial_forces: vec![0.0; n_tires],
            local_q: vec![0.0; len],
            local_v: vec![0.0; len],
            dense: vec![0.0; len.max(2 * BODY_DOF).pow(2)],
            columns: std::array::from_fn(|_| vec![0.0; len.max(2 * BODY_DOF)]),
        }
    }

    /// The shared model.
    pub fn model(&self) -> &Arc<TrainModel> {
        &self.model
    }

    /// Index of the first beam coordinate.
    pub fn beam_offset(&self) -> usize {
        self.model.n_vehicle
    }
    /// Radial force of every tire at the last force evaluation or
    /// [`TrainOnRoute::observe_contacts`] (N).
    pub fn radial_forces(&self) -> &[f64] {
        &self.radial_forces
    }

    /// Static radial force of every tire (N), in [`Train::tires`] order.
    pub fn static_tire_forces(&self) -> Vec<f64> {
        self.model.tires.iter().map(|t| t.law.preload).collect()
    }

    /// Quasi-static mid-span deflection of every span (m, downward; `out[span]`) under the
    /// running tires' static loads at their stations at time `t`: the reference of dynamic
    /// amplification.
    pub fn static_midspan_deflections(&self, t: f64, out: &mut [f64]) {
        out.fill(0.0);
        let spans = self.model.route.spans();
        for (i, tire) in self.model.tires.iter().enumerate() {
            if tire.surface != Surface::Running {
                continue;
            }
            if let Some((k, x)) = self.model.route.locate(self.tire_station(i, t)) {
                let sp = &spans[k];
                out[k] += sp.static_midspan_deflection(x, tire.law.preload);
            }
        }
    }

    /// Station of body `b`'s centre at time `t` (m). A bogie's offset from its car body is
    /// measured along the car, so on a grade its station is `l_c cos(atan G)` from the car
    /// body's (the stations are horizontal arc lengths).
    #[inline]
    pub fn body_station(&self, b: usize, t: f64) -> f64 {
        let (car_body, along) = self.model.body_stations[b];
        let s = self.model.opts.front_station + self.model.opts.speed * t + car_body;
        if along == 0.0 {
            s
        } else {
            s + along * cos_grade(&self.model.track, s)
        }
    }

    /// The rest pose of body `b` on the track at time `t`: `(y, z, roll, pitch, yaw)` (m, rad),
    /// the coordinates a body would have resting at its station (elevation, cant, grade).
    pub fn rest_pose(&self, b: usize, t: f64) -> [f64; BODY_DOF] {
        self.rest_of(b, t).q
    }

    /// Curvature of the plan at body `b`'s station at time `t` (1/m) and its rate along the
    /// station (1/m^2).
    pub fn body_curvature(&self, b: usize, t: f64) -> (f64, f64) {
        if self.geometry_time == t {
            return self.body_frames[b];
        }
        let ps = self.model.track.plan.state(self.body_station(b, t));
        (ps.curvature, ps.curvature_rate)
    }

    /// The rest pose of body `b` at time `t` (time only).
    fn body_rest_at(&self, b: usize, t: f64) -> BodyRest {
        let s = self.body_station(b, t);
        let vel = self.model.opts.speed;
        let ps = self.model.track.plan.state(s);
        let (grade, pitch, pitch_rate) = grade_angle(&self.model.track, s);
        let (gamma, phi) = (pitch, ps.cant);
        let h = self.model.train.bodies()[b].cg_height;
        let (sg, cg) = sin_cos(gamma);
        let (sp, cp) = sin_cos(phi);
        let rot = Rot::from_sin_cos([(0.0, 1.0), (-sg, cg), (sp, cp)]);
        let (dg, dp) = (vel * pitch_rate, vel * ps.cant_rate);
        // The centre of gravity at R0 (0, 0, H) from the running surface under the station:
        // (-H sin g cos p, -H sin p, H cos g cos p), z above the elevation.
        let q = [
            -h * sp,
            self.model.track.profile.elevation(s) + h * (cg * cp - 1.0),
            phi,
            -gamma,
            0.0,
        ];
        let v = [
            -h * cp * dp,
            vel * grade - h * (sg * cp * dg + cg * sp * dp),
            dp,
            -dg,
            0.0,
        ];
        BodyRest {
            rot,
            roll: Rot {
                m: [[1.0, 0.0, 0.0], [0.0, cp, -sp], [0.0, sp, cp]],
            },
            q,
            v,
            x: -h * sg * cp,
            x_rate: -h * (cg * cp * dg - sg * sp * dp),
            height: h,
            station: s,
            curvature: ps.curvature,
            curvature_rate: ps.curvature_rate,
        }
    }

    /// The state in which the train starts: every body in its rest pose on the track at its
    /// own station (elevation, pitch by the grade, roll with the cant about the running
    /// surface) with the rates of that pose, the car body centred on the chord between its
    /// bogies, yawed along it. On a straight track of constant grade and cant it is the rest
    /// state; a train starting on a curve starts close to its steady state.
    pub fn initial_state(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.n_dof();
        let (mut q, mut v) = (vec![0.0; n], vec![0.0; n]);
        let plan = &self.model.track.plan;
        let bodies = self.model.train.bodies();
        for (b, body) in bodies.iter().enumerate() {
            let rest = self.body_rest_at(b, 0.0);
            let o = b * BODY_DOF;
            q[o..o + BODY_DOF].copy_from_slice(&rest.q);
            v[o..o + BODY_DOF].copy_from_slice(&rest.v);
            if body.kind == monorail_vehicle::BodyKind::CarBody {
                let s = self.body_station(b, 0.0);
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
        self.station_motion = None;
        for i in 0..self.model.tires.len() {
            let radial = self.contact(i, q, v).0.0.max(0.0);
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
        (0..self.model.connections.len())
            .map(|c| {
                let (fc, ..) = self.connection_force(c, t, q, v);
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
        let nv = self.model.n_vehicle;
        let mut e: f64 = (0..nv)
            .map(|i| 0.5 * self.model.mass[i] * v[i] * v[i])
            .sum();
        for &(i, j, k) in &self.model.load_stiffness {
            e += 0.5 * q[i] * k * q[j];
        }
        for c in 0..self.model.connections.len() {
            let (d, _, frame) = self.connection_state(c, t, q, v);
            let d = frame.axes.apply_transpose(d);
            let k = self.model.connections[c].law.stiffness;
            e += 0.5 * (0..3).map(|x| k[x] * d[x] * d[x]).sum::<f64>();
        }
        e += self.model.route.energy(&q[nv..], &v[nv..]);
        for i in 0..self.model.tires.len() {
            self.build_map(i, t);
            self.gather(q, v);
            let tire = self.model.tires[i];
            let n = self.map.geometry.n;
            let rq = self.map_times(&self.map.r, &self.local_q);
            let gq = [0, 1, 2].map(|dd| Self::dot(&self.map.r[dd], &self.local_q, BODY_DOF));
            let d = -dot3(n, rq);
            // u_surface = G q_bogie - R q
            let n_surface = dot3(n, [gq[0] - rq[0], gq[1] - rq[1], gq[2] - rq[2]]);
            e += 0.5 * tire.law.radial_stiffness * d * d + tire.law.preload * n_surface;
        }
        e
    }

    /// `dE/dt` at fixed coordinates: the power of the contacts moving over the deflected
    /// beam, `sum (F0 + k d) v n . (C q)` (W), for [`TrainOnRoute::mechanical_energy`].
    pub fn explicit_power(&mut self, t: f64, q: &[f64]) -> f64 {
        let mut p = 0.0;
        for i in 0..self.model.tires.len() {
            self.build_map(i, t);
            self.gather(q, q);
            let tire = self.model.tires[i];
            let n = self.map.geometry.n;
            let d = -dot3(n, self.map_times(&self.map.r, &self.local_q));
            let nc = dot3(n, self.map_times(&self.map.cv, &self.local_q));
            p += (tire.law.preload + tire.law.radial_stiffness * d) * self.model.opts.speed * nc;
        }
        p
    }

    /// Station of tire `i`'s contact point at time `t`: its offset along the bogie, measured
    /// along the track, projected by the grade at the bogie's station.
    #[inline]
    fn tire_station(&self, i: usize, t: f64) -> f64 {
        if self.geometry_time == t {
            return self.tire_geometry[i].1.station;
        }
        let tire = &self.model.tires[i];
        let sb = self.body_station(tire.body, t);
        sb + tire.rest[0] * cos_grade(&self.model.track, sb)
    }

    /// The rest poses of every body at `t`: those of `update_geometry` when they are current.
    fn rest_of(&self, b: usize, t: f64) -> BodyRest {
        if self.geometry_time == t {
            self.body_rest[b]
        } else {
            self.body_rest_at(b, t)
        }
    }

    /// The frame of connection `c` at time `t` (time only): the car body's frame in the
    /// bogie's, the spring axes (the bogie's rest orientation), the roll of the static force
    /// by the cant, and each end's rest point and Jacobian about its body's rest pose.
    fn connection_frame(&self, c: usize, t: f64) -> ConnectionFrame {
        let cn = &self.model.connections[c].law;
        let plan = &self.model.track.plan;
        let sb = self.body_station(cn.body_b, t);
        let rel = plan.relative_motion(sb, self.body_station(cn.body_a, t));
        self.connection_frame_with(c, t, rel, Rot::new(rel.heading, 0.0, 0.0))
    }

    /// [`TrainOnRoute::connection_frame`] from the relative geometry of its two bodies'
    /// stations and the car body's yaw against the bogie (shared by the connections of one
    /// pair).
    fn connection_frame_with(
        &self,
        c: usize,
        t: f64,
        rel: monorail_track::Relative,
        yaw: Rot,
    ) -> ConnectionFrame {
        let cn = &self.model.connections[c].law;
        let vel = self.model.opts.speed;
        let (ra, rb) = (self.rest_of(cn.body_a, t), self.rest_of(cn.body_b, t));
        let (rest_a, ga) = ra.point(cn.offset_a);
        let (rest_b, gb) = rb.point(cn.offset_b);
        ConnectionFrame {
            origin: [rel.chord, rel.offset],
            origin_rate: [vel * rel.chord_rate, vel * rel.offset_rate],
            yaw,
            yaw_rate: vel * rel.heading_rate,
            axes: rb.rot,
            preload: rb.roll,
            rest_a,
            ga,
            x_rate_a: ra.x_rate,
            rest_b,
            gb,
            x_rate_b: rb.x_rate,
        }
    }

    /// The frame of connection `c` at `t`: the one of `update_geometry` when current.
    fn frame_of(&self, c: usize, t: f64) -> ConnectionFrame {
        if self.geometry_time == t {
            self.connection_geometry[c]
        } else {
            self.connection_frame(c, t)
        }
    }

    /// Deflection and rate of connection `c` at `(t, q, v)` in the bogie's frame, and its frame.
    fn connection_state(
        &self,
        c: usize,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> ([f64; 3], [f64; 3], ConnectionFrame) {
        let cn = &self.model.connections[c].law;
        let frame = self.frame_of(c, t);
        let (a, b) = (cn.body_a * BODY_DOF, cn.body_b * BODY_DOF);
        let (d, dr) = cn.deflection(
            &frame,
            (&q[a..a + BODY_DOF], &v[a..a + BODY_DOF]),
            (&q[b..b + BODY_DOF], &v[b..b + BODY_DOF]),
        );
        (d, dr, frame)
    }

    /// Force of connection `c` in its spring axes (without static part) and the total force
    /// on the bogie in frame axes (with the static part rolled by the cant), and its frame.
    fn connection_force(
        &self,
        c: usize,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> ([f64; 3], [f64; 3], ConnectionFrame) {
        let (d, dr, frame) = self.connection_state(c, t, q, v);
        let cn = &self.model.connections[c];
        let (fc, total) = cn.law.force(&frame, d, dr, cn.static_force);
        (fc, total, frame)
    }

    /// The alignment at station `s` seen from a body in its rest pose.
    fn station_geometry(&self, body: &BodyRest, s: f64) -> StationGeometry {
        let track = &self.model.track;
        let ps = track.plan.state(s);
        let (grade, pitch, pitch_rate) = grade_angle(track, s);
        let rel = track.plan.relative_motion(body.station, s);
        let trig = [sin_cos(rel.heading), sin_cos(-pitch), sin_cos(ps.cant)];
        StationGeometry {
            rot: Rot::from_sin_cos(trig),
            trig,
            rel,
            cant_rate: ps.cant_rate,
            elevation: track.profile.elevation(s),
            grade,
            pitch_rate,
            body_curvature: body.curvature,
        }
    }

    /// The time-only geometry of tire `i` from the alignment at its station and its bogie's
    /// rest pose.
    fn tire_frame(
        &self,
        i: usize,
        station: f64,
        g: &StationGeometry,
        bogie: &BodyRest,
    ) -> (Rot, TireGeometry) {
        let tire = &self.model.tires[i];
        let vel = self.model.opts.speed;
        let rel = &g.rel;
        let rot = g.rot;
        let n = rot.apply(tire.n0);
        let side = rot.apply(tire.s0);
        let tangent = [rot.m[0][0], rot.m[1][0], rot.m[2][0]];
        // Rest surface point: (chord, offset, elevation) + T (0, eta, zeta); the tire's point
        // from the bogie's rest pose.
        let p = [0.0, tire.rest[1], tire.rest[2]];
        let tp = rot.apply(p);
        let (point, jacobian) =
            bogie.point([tire.rest[0], tire.rest[1], tire.rest[2] - bogie.height]);
        let delta = [
            point[0] - rel.chord - tp[0],
            point[1] - rel.offset - tp[1],
            point[2] - g.elevation - tp[2],
        ];
        // d(T p)/ds for T = Rz(h) Ry(-g) Rx(c): each factor's rate as a rotation about its
        // axis, carried through the factors after it.
        let [(sh, ch), (sp, cp), (sr, cr)] = g.trig;
        let rx = |v: [f64; 3]| [v[0], cr * v[1] - sr * v[2], sr * v[1] + cr * v[2]];
        let ry = |v: [f64; 3]| [cp * v[0] + sp * v[2], v[1], -sp * v[0] + cp * v[2]];
        let rz = |v: [f64; 3]| [ch * v[0] - sh * v[1], sh * v[0] + ch * v[1], v[2]];
        let rx_p = rx(p);
        let ry_rx_p = ry(rx_p);
        let roll_part = rz(ry(cross([g.cant_rate, 0.0, 0.0], rx_p)));
        let pitch_part = rz(cross([0.0, -g.pitch_rate, 0.0], ry_rx_p));
        let heading_part = cross([0.0, 0.0, rel.heading_rate], tp);
        let dtp = [0, 1, 2].map(|d| roll_part[d] + pitch_part[d] + heading_part[d]);
        let delta_rate = [
            bogie.x_rate - vel * (rel.chord_rate + dtp[0]),
            -vel * (rel.offset_rate + dtp[1]),
            -vel * (g.grade + dtp[2]),
        ];
        let (irr, slope) = self
            .model
            .track
            .irregularity
            .at(tire.surface, tire.left, station);
        let traction = if tire.surface == Surface::Running {
            // sin(atan G) = -sin(-pitch)
            -tire.law.preload * sp
        } else {
            0.0
        };
        (
            rot,
            TireGeometry {
                n,
                s: side,
                t: tangent,
                station,
                g: jacobian,
                delta,
                delta_rate,
                traction,
                alpha: g.body_curvature * (-tire.rest[1] * side[0] + tire.rest[0] * side[1]),
                irregularity: irr,
                irregularity_rate: vel * slope,
            },
        )
    }

    /// Evaluate the time-only geometry of every body's rest pose, tire, connection and body
    /// frame at `t`, once per time (an implicit step's Newton iterations reuse it). Tires of
    /// a bogie at the same offset along it (left and right) share one station geometry.
    fn update_geometry(&mut self, t: f64) {
        if self.geometry_time == t {
            return;
        }
        let mut rests = std::mem::take(&mut self.body_rest);
        rests.clear();
        let mut frames = std::mem::take(&mut self.body_frames);
        frames.clear();
        for b in 0..self.model.train.bodies().len() {
            let rest = self.body_rest_at(b, t);
            frames.push((rest.curvature, rest.curvature_rate));
            rests.push(rest);
        }
        self.body_rest = rests;
        self.body_frames = frames;
        let mut tires = std::mem::take(&mut self.tire_geometry);
        let mut last: Option<(usize, f64, StationGeometry, f64)> = None;
        for (i, slot) in tires.iter_mut().enumerate() {
            let tire = &self.model.tires[i];
            let bogie = &self.body_rest[tire.body];
            let (g, station) = match last {
                Some((b, x, g, st)) if b == tire.body && x == tire.rest[0] => (g, st),
                _ => {
                    let sb = bogie.station;
                    let st = sb + tire.rest[0] * cos_grade(&self.model.track, sb);
                    (self.station_geometry(bogie, st), st)
                }
            };
            last = Some((tire.body, tire.rest[0], g, station));
            *slot = self.tire_frame(i, station, &g, bogie);
        }
        self.tire_geometry = tires;
        // Connections read the rest poses through `rest_of`, which needs `geometry_time`.
        self.geometry_time = t;
        let mut conns = std::mem::take(&mut self.connection_geometry);
        conns.clear();
        let mut pair: Option<(usize, usize, monorail_track::Relative, Rot)> = None;
        for c in 0..self.model.connections.len() {
            let cn = &self.model.connections[c].law;
            let (rel, yaw) = match pair {
                Some((a, b, rel, yaw)) if a == cn.body_a && b == cn.body_b => (rel, yaw),
                _ => {
                    let (sa, sb) = (
                        self.body_rest[cn.body_a].station,
                        self.body_rest[cn.body_b].station,
                    );
                    let rel = self.model.track.plan.relative_motion(sb, sa);
                    (rel, Rot::new(rel.heading, 0.0, 0.0))
                }
            };
            pair = Some((cn.body_a, cn.body_b, rel, yaw));
            conns.push(self.connection_frame_with(c, t, rel, yaw));
        }
        self.connection_geometry = conns;
    }

    /// Fill `self.map` for tire `i` at time `t`: its bogie's columns, those of the span under
    /// it (if any), and the alignment at its station.
    fn build_map(&mut self, i: usize, t: f64) {
        self.update_geometry(t);
        let tire = self.model.tires[i];
        let (rot, geometry) = self.tire_geometry[i];
        let s = geometry.station;
        let m = &mut self.map;
        m.geometry = geometry;
        m.rot = rot;
        let b0 = tire.body * BODY_DOF;
        for k in 0..BODY_DOF {
            m.idx[k] = b0 + k;
            for d in 0..3 {
                m.r[d][k] = geometry.g[d][k];
                m.cv[d][k] = 0.0;
            }
            m.a[k] = 0.0;
        }
        // Relative rotation about the normal: bogie part (phi, theta, psi) . n.
        m.a[2] = geometry.n[0];
        m.a[3] = geometry.n[1];
        m.a[4] = geometry.n[2];
        m.len = BODY_DOF;
        let Some((span_index, x)) = self.model.route.locate(s) else {
            return;
        };
        let span = &self.model.route.spans()[span_index];
        let o = self.model.n_vehicle + self.model.route.dof_offset(span_index);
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
        Self::for_each_beam_entry(&self.model.tires[i], span, &self.shapes, |k, e| match e {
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
        let (fvec, moment, _) = self.tire_force_and_creep_scale(i, response);
        (fvec, moment)
    }

    /// [`TrainOnRoute::tire_force_from`] and the factor the friction limit puts on the creep
    /// forces (1 below the limit).
    fn tire_force_and_creep_scale(
        &mut self,
        i: usize,
        response: TireResponse,
    ) -> ([f64; 3], f64, f64) {
        let (raw, side_slip, heading, rv) = response;
        let tire = &self.model.tires[i];
        let radial = raw.max(0.0);
        self.radial_forces[i] = radial;
        let g = &self.tire_geometry[i].1;
        let vel = self.model.opts.speed;
        // Radial along n; creep and traction only while in contact. The longitudinal slip is
        // the contact point's velocity along the surface tangent relative to the surface point
        // at its moving station (`R q' + delta'`: on a grade the bogie's climb at `v G` is the
        // track's, not a slip).
        // The creep forces are friction-limited, so they vanish continuously as the tire
        // unloads.
        let (side_force, moment, fx, scale) = if radial > 0.0 {
            let slip = [0, 1, 2].map(|d| rv[d] + g.delta_rate[d]);
            let (side, moment) = side_force_and_moment(&tire.law, vel, side_slip, heading);
            let creep = longitudinal_force(&tire.law, vel, dot3(g.t, slip));
            let (side, moment, creep, scale) =
                friction_limited(&tire.law, radial, side, moment, creep);
            (side, moment, creep + g.traction, scale)
        } else {
            (0.0, 0.0, 0.0, 0.0)
        };
        let fvec = [0, 1, 2].map(|d| radial * g.n[d] + side_force * g.s[d] + fx * g.t[d]);
        (fvec, moment, scale)
    }

    /// Force of every tire on its bogie (N, in the bogie's frame: x along the tangent at the
    /// bogie's station, y left, z up), total (static load included).
    pub fn tire_force_vectors(&mut self, t: f64, q: &[f64], v: &[f64]) -> Vec<[f64; 3]> {
        (0..self.model.tires.len())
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
        let tire = &self.model.tires[i];
        let vel = self.model.opts.speed;
        let u = [0, 1, 2].map(|d| rq[d] + g.delta[d]);
        let ud = [0, 1, 2].map(|d| rv[d] - vel * cq[d] + g.delta_rate[d]);
        let d = -dot3(g.n, u) + g.irregularity;
        let d_dot = -dot3(g.n, ud) + g.irregularity_rate;
        let raw = radial_force_unclipped(&tire.law, d, d_dot);
        // alpha = s . (R q') / v - heading, heading = s . (H q_bogie) - alpha_rest with
        // H q_bogie = (0, psi, -theta).
        let s = g.s;
        let heading = s[1] * psi - s[2] * theta - g.alpha;
        (raw, dot3(s, rv), heading, rv)
    }

    /// Tire `i`'s response at `(q, v)` (`tire_response`) and the span under it: the fast path
    /// of the force evaluation, at the time of the last `update_geometry`. The beam's motion
    /// is summed over the modes once per contact station ([`TrainOnRoute::station_motion`])
    /// and read at each tire's point of the section.
    fn contact(&mut self, i: usize, q: &[f64], v: &[f64]) -> (TireResponse, Option<(usize, f64)>) {
        let located = self.locate_tire(i);
        (self.contact_at(i, located, q, v), located)
    }

    /// The span under tire `i` and the local station, at the time of the last
    /// `update_geometry`.
    #[inline]
    fn locate_tire(&self, i: usize) -> Option<(usize, f64)> {
        self.model.route.locate(self.tire_geometry[i].1.station)
    }

    /// [`TrainOnRoute::contact`] with the span under the tire already located.
    fn contact_at(
        &mut self,
        i: usize,
        located: Option<(usize, f64)>,
        q: &[f64],
        v: &[f64],
    ) -> TireResponse {
        if let Some((span, x)) = located {
            self.update_station_motion(span, x, q, v);
        }
        let tire = &self.model.tires[i];
        let ob = tire.body * BODY_DOF;
        let (rot, g) = &self.tire_geometry[i];
        let (mut rq, mut rv) = (motion(&g.g, q, ob), motion(&g.g, v, ob));
        let mut cq = [0.0; 3];
        if let (Some(_), Some((_, mq, mv))) = (located, &self.station_motion) {
            // R = [G, -T B]: the beam part of R q is minus the surface point's motion.
            let (dq, sq) = mq.at_point(tire.beam_y, tire.beam_h);
            let (dv, _) = mv.at_point(tire.beam_y, tire.beam_h);
            let (bq, bv) = (rot.apply(dq), rot.apply(dv));
            for d in 0..3 {
                rq[d] -= bq[d];
                rv[d] -= bv[d];
            }
            cq = rot.apply(sq);
        }
        self.tire_response(i, g, rq, rv, cq, q[ob + 3], q[ob + 4])
    }

    /// The section motion (from `q` and `v`) of span `span` at local station `x`, kept in
    /// `station_motion` for every tire at that station until the next force evaluation.
    fn update_station_motion(&mut self, span: usize, x: f64, q: &[f64], v: &[f64]) {
        if matches!(self.station_motion, Some((key, ..)) if key == (span, x)) {
            return;
        }
        let sp = &self.model.route.spans()[span];
        if self.shapes_at != Some((span, x)) {
            self.shapes.evaluate(sp.length(), x);
            self.shapes_at = Some((span, x));
        }
        let o = self.model.n_vehicle + self.model.route.dof_offset(span);
        let r = o..o + sp.n_dof();
        let [mq, mv] = sp.section_motions(&self.shapes, [&q[r.clone()], &v[r]]);
        self.station_motion = Some(((span, x), mq, mv));
    }

    /// Add the load gathered at one contact station onto its span (`f` the whole system's
    /// forces); the shapes are that station's.
    fn flush_station_load(&self, station: (usize, f64), load: &PointLoad, f: &mut [f64]) {
        debug_assert_eq!(self.shapes_at, Some(station));
        let (span, _) = station;
        let sp = &self.model.route.spans()[span];
        let o = self.model.n_vehicle + self.model.route.dof_offset(span);
        sp.add_point_load(&self.shapes, load, &mut f[o..o + sp.n_dof()]);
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
    /// Every force on the system at `(t, q, v)` into `f` (overwritten): the train's, the
    /// tires' on both sides, and with `beam_internal` the spans' own `-K q - C q'` (without it
    /// the spans' rows hold the coupling force alone).
    fn forces(&mut self, t: f64, q: &[f64], v: &[f64], f: &mut [f64], beam_internal: bool) {
        let nv = self.model.n_vehicle;
        f[..nv].fill(0.0);
        self.update_geometry(t);
        // The static loads' geometric stiffness acts on the rotations away from the rest pose
        // (the lever arms are rotated into it exactly).
        for &(i, j, k) in &self.model.load_stiffness {
            f[i] -= k * (q[j] - self.body_rest[j / BODY_DOF].q[j % BODY_DOF]);
        }
        // Frame loads of the yawing frames: centrifugal and yaw at each body's own station.
        let v2 = self.model.opts.speed * self.model.opts.speed;
        for (b, body) in self.model.train.bodies().iter().enumerate() {
            let (kappa, kappa_rate) = self.body_frames[b];
            f[b * BODY_DOF] -= body.inertia.mass * v2 * kappa;
            f[b * BODY_DOF + 4] -= body.inertia.yaw_inertia * v2 * kappa_rate;
        }
        for c in 0..self.model.connections.len() {
            // Bogie: Gb' F - Gb0' F0; car body: -(Rz Ga)' F + Ga0' F0 (`G` about the rest
            // pose, `G0` level: the static parts on level track are in equilibrium with
            // gravity).
            let frame = &self.connection_geometry[c];
            let cn = &self.model.connections[c];
            let (oa, ob) = (cn.law.body_a * BODY_DOF, cn.law.body_b * BODY_DOF);
            let (d, dr) = cn.law.deflection(
                frame,
                (&q[oa..oa + BODY_DOF], &v[oa..oa + BODY_DOF]),
                (&q[ob..ob + BODY_DOF], &v[ob..ob + BODY_DOF]),
            );
            let (_, total) = cn.law.force(frame, d, dr, cn.static_force);
            let (mut fa, mut fb) = ([0.0; BODY_DOF], [0.0; BODY_DOF]);
            cn.law
                .add_generalized_forces(frame, total, cn.static_force, &mut fa, &mut fb);
            for k in 0..BODY_DOF {
                f[oa + k] += fa[k];
                f[ob + k] += fb[k];
            }
        }
        if beam_internal {
            self.model
                .route
                .internal_force(&q[nv..], &v[nv..], &mut f[nv..]);
        } else {
            f[nv..].fill(0.0);
        }
        // Tires: the beam's motion summed once per contact station, and the loads of the
        // station's tires gathered into one point load on the span (the dense map of
        // `build_map` serves the tangent; the two are the same sums, checked against each
        // other by the finite-difference tangent test).
        self.station_motion = None;
        let mut pending: Option<((usize, f64), PointLoad)> = None;
        for i in 0..self.model.tires.len() {
            let located = self.locate_tire(i);
            if let Some((station, load)) = pending
                && Some(station) != located
            {
                self.flush_station_load(station, &load, f);
                pending = None;
            }
            let response = self.contact_at(i, located, q, v);
            let (fvec, moment) = self.tire_force_from(i, response);
            let tire = &self.model.tires[i];
            let (rot, g) = &self.tire_geometry[i];
            let ob = tire.body * BODY_DOF;
            // Bogie: G' F - G0' n0 F0 (`G` about the rest pose; the static load on level
            // track, through the level `G0`, is in equilibrium with gravity and the
            // suspension preloads) and the moment about n.
            let fb = &mut f[ob..ob + BODY_DOF];
            add_point_force(&g.g, fvec, fb);
            for (x, s) in fb.iter_mut().zip(&tire.static_load) {
                *x -= s;
            }
            f[ob + 2] += moment * g.n[0];
            f[ob + 3] += moment * g.n[1];
            f[ob + 4] += moment * g.n[2];
            if let Some(station) = located {
                // The reaction on the beam at the tire's point of the section, and the
                // aligning moment about the normal on the section's rotations (n_x = 0).
                let fsec = rot.apply_transpose(fvec);
                let load = &mut pending.get_or_insert((station, PointLoad::default())).1;
                load.add_force_at_point([-fsec[0], -fsec[1], -fsec[2]], tire.beam_y, tire.beam_h);
                load.moment_vertical += tire.n0[1] * moment;
                load.moment_lateral -= tire.n0[2] * moment;
            }
        }
        if let Some((station, load)) = pending {
            self.flush_station_load(station, &load, f);
        }
    }
}

impl SecondOrderSystem for TrainOnRoute {
    fn n_dof(&self) -> usize {
        self.model.n_vehicle + self.model.route.n_dof()
    }

    fn force(&mut self, t: f64, q: &[f64], v: &[f64], f: &mut [f64]) {
        self.forces(t, q, v, f, true);
    }

    fn coupling_rates(&mut self, t: f64, q: &[f64], v: &[f64], out: &mut [f64]) -> bool {
        self.forces(t, q, v, out, false);
        for (r, m) in out[..self.model.n_vehicle].iter_mut().zip(&self.model.mass) {
            *r /= m;
        }
        true
    }

    fn solve_mass(&self, rhs: &mut [f64]) {
        for (r, m) in rhs[..self.model.n_vehicle].iter_mut().zip(&self.model.mass) {
            *r /= m;
        }
        self.model
            .route
            .solve_mass(&mut rhs[self.model.n_vehicle..]);
    }

    fn stiffest_modes(&self) -> Vec<StiffMode> {
        let mut out = Vec::new();
        // Each bogie on all its tires at once (rigid ground): omega^2 <= sum k |G' n|^2 / m,
        // the trace bound over its translational and rotational inertias.
        for (b, body) in self.model.train.bodies().iter().enumerate() {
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
            for t in self.model.tires.iter().filter(|t| t.body == b) {
                for (k, m) in inertia.iter().enumerate() {
                    let gn: f64 = (0..3).map(|d| t.g[d][k] * t.n0[d]).sum();
                    w2 += t.law.radial_stiffness * gn * gn / m;
                    c_sum += t.law.radial_damping * gn * gn / m;
                    let gs: f64 = (0..3).map(|d| t.g[d][k] * t.s0[d]).sum();
                    creep += (t.law.cornering_stiffness * gs * gs
                        + t.law.longitudinal_stiffness * t.g[0][k].powi(2))
                        / (m * self.model.opts.speed);
                }
            }
            if w2 > 0.0 {
                let w = w2.sqrt();
                out.push(StiffMode::new(
                    w,
                    (c_sum / (2.0 * w)).min(0.99),
                    format!("the tires of {}", self.model.train.body_name(b)),
                ));
            }
            if creep > 0.0 {
                // Creep acts as a damper of rate creep (1/s); Zhai's damped limit at xi = 1/2
                // with omega = creep is below the exact bound 1/creep.
                out.push(StiffMode::new(
                    creep,
                    0.5,
                    format!("the tire creep of {}", self.model.train.body_name(b)),
                ));
            }
        }
        // Beam modes, stiffened by every tire of the train at once (an over-estimate that
        // keeps the bound safe), against the deflection modes' modal mass rho A L / 2.
        let k_total: f64 = self
            .model
            .tires
            .iter()
            .map(|t| t.law.radial_stiffness)
            .sum();
        // With the beam's blocks advanced exactly, what stays explicit is the tires' load on
        // them: the tire stiffness against the modal mass, the coupling frequency.
        for (i, span) in self.model.route.spans().iter().enumerate() {
            let (w, xi) = span.highest_mode();
            let modal_mass = 0.5 * span.section().mass_per_length() * span.length();
            out.push(StiffMode::of_linear_blocks(
                (w * w + k_total / modal_mass).sqrt(),
                xi,
                format!("the highest mode kept on span {}", i + 1),
            ));
            out.push(StiffMode::new(
                (k_total / modal_mass).sqrt(),
                xi,
                format!("the tires loading span {}", i + 1),
            ));
        }
        out
    }

    fn linear_blocks(&self) -> Vec<LinearBlock> {
        crate::route_linear_blocks(&self.model.route, self.model.n_vehicle)
    }

    fn dof_name(&self, dof: usize) -> String {
        if dof < self.model.n_vehicle {
            self.model.train.dof_name(dof)
        } else {
            self.model.route.dof_label(dof - self.model.n_vehicle)
        }
    }
}

impl TangentSystem for TrainOnRoute {
    fn mass_times(&self, x: &[f64], out: &mut [f64]) {
        let nv = self.model.n_vehicle;
        for i in 0..nv {
            out[i] = self.model.mass[i] * x[i];
        }
        self.model.route.mass_times(&x[nv..], &mut out[nv..]);
    }

    fn pattern_key(&self, t: f64) -> u64 {
        // FNV-1a over the span under every tire: changes exactly when a tire crosses a joint
        // or enters / leaves the route.
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for i in 0..self.model.tires.len() {
            let span = self
                .model
                .route
                .locate(self.tire_station(i, t))
                .map_or(u64::MAX, |(s, _)| s as u64);
            h = (h ^ span).wrapping_mul(0x0100_0000_01b3);
        }
        h
    }

    fn pattern(&self, t: f64, entries: &mut Vec<(usize, usize)>) {
        entries.extend(self.model.load_stiffness.iter().map(|&(i, j, _)| (i, j)));
        for c in &self.model.connections {
            let (oa, ob) = (c.law.body_a * BODY_DOF, c.law.body_b * BODY_DOF);
            for r in (oa..oa + BODY_DOF).chain(ob..ob + BODY_DOF) {
                for k in (oa..oa + BODY_DOF).chain(ob..ob + BODY_DOF) {
                    entries.push((r, k));
                }
            }
        }
        let nv = self.model.n_vehicle;
        self.model
            .route
            .for_each_matrix_entry(nv, 1.0, 1.0, 1.0, |i, j, _| entries.push((i, j)));
        for (i, tire) in self.model.tires.iter().enumerate() {
            let b0 = tire.body * BODY_DOF;
            let mut cols: Vec<usize> = (b0..b0 + BODY_DOF).collect();
            if let Some((s, _)) = self.model.route.locate(self.tire_station(i, t)) {
                let o = nv + self.model.route.dof_offset(s);
                cols.extend(o..o + self.model.route.spans()[s].n_dof());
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
        let nv = self.model.n_vehicle;
        for i in 0..nv {
            out.add(i, i, cm * self.model.mass[i]);
        }
        for &(i, j, k) in &self.model.load_stiffness {
            out.add(i, j, ck * k);
        }
        self.update_geometry(t);
        // Connections: the suspension law's tangent in each connection's frame.
        for c in 0..self.model.connections.len() {
            let frame = self.frame_of(c, t);
            let cn = &self.model.connections[c].law;
            let (oa, ob) = (cn.body_a * BODY_DOF, cn.body_b * BODY_DOF);
            let idx = |k: usize| {
                if k < BODY_DOF {
                    oa + k
                } else {
                    ob + k - BODY_DOF
                }
            };
            cn.for_each_tangent_entry(&frame, cc, ck, |r, k, x| out.add(idx(r), idx(k), x));
        }
        self.model
            .route
            .for_each_matrix_entry(nv, cm, cc, ck, |i, j, x| out.add(i, j, x));
        let vel = self.model.opts.speed;
        for i in 0..self.model.tires.len() {
            self.build_map(i, t);
            self.gather(q, v);
            let response = self.tire_state(i);
            if response.0 <= 0.0 {
                continue; // separated: no force, no tangent
            }
            // Under the friction limit the creep terms are scaled; the limit's own dependence
            // on the radial force and the slip direction is left out (a modified-Newton
            // Jacobian: it only has to contract, the residual is exact).
            let (_, _, creep) = self.tire_force_and_creep_scale(i, response);
            let tire = self.model.tires[i];
            // A partitioned Jacobian keeps no tire entry on the beam's coordinates: the
            // bogie's columns only.
            let len = if out.drops_block_coupling() {
                BODY_DOF
            } else {
                self.map.len
            };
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
                        (ck * tire.law.radial_stiffness + cc * tire.law.radial_damping) * rn * rn_c
                            - ck * tire.law.radial_damping * vel * rn * cn_c;
                    let mut creep_part = -ck * tire.law.cornering_stiffness * rs * hs_c
                        + cc * tire.law.cornering_stiffness / vel * rs * rs_c;
                    creep_part += ck * tire.law.aligning_stiffness * ar * hs_c
                        - cc * tire.law.aligning_stiffness / vel * ar * rs_c;
                    creep_part += cc * tire.law.longitudinal_stiffness / vel * rx * rx_c;
                    x += creep * creep_part;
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
