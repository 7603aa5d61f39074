//! The coupled system: a train on its tires over a route of flexible spans (straight track).
//!
//! Coordinates: the train's body coordinates (5 per body, measured from static equilibrium
//! on rigid track), then the route's modal coordinates. Every tire couples its bogie with the
//! span under its contact point through one relative-motion map
//! `u_rel = R q = G q_bogie - B q_span` (tire point minus beam surface point, track axes), with
//! the convective rate `u_rel' = R q' - v C q` (`C = [0, B_x]`, the surface's slope along x).
//! Radial force `F = max(0, F0 + k d + c d')`, `d = -n . u_rel`; side force `-K_alpha alpha`
//! along `s = n x e_x` and aligning moment `K_m alpha` about `n`, with
//! `alpha = s . (R q') / v - s . (H q_bogie)` (the surface-slope terms of slip and heading
//! cancel); longitudinal creep `-K_x e_x . u_rel' / v`. The force on the system is
//! `R' F_vec + a' M` (the bogie gets `+G' F`, the beam `-B' F`: action = reaction, one map both
//! ways) and the tangent is its exact derivative, so the explicit and implicit paths integrate
//! the same equations. Derivation: `docs/coupled-model.md`.

// Loops over the three track axes index several arrays at once, as the equations do.
#![allow(clippy::needless_range_loop)]

use monorail_beam::{ModeShapes, Route, Theory};
use monorail_contact::{BODY_DOF, ContactMonitor, TireKind, point_jacobian};
use monorail_integrate::{SecondOrderSystem, TangentAssembler, TangentSystem};
use monorail_vehicle::{StaticEquilibrium, Train};

use crate::error::SimError;

/// One tire with everything the hot loop needs, precomputed.
#[derive(Debug, Clone, Copy)]
struct TireData {
    body: usize,
    g: [[f64; BODY_DOF]; 3],
    normal: [f64; 3],
    side: [f64; 3],
    /// Station of the contact point relative to the train's front at t = 0 (m).
    station_offset: f64,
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

/// Per-tire scratch of length `5 + span dofs`: rows of `R`, `C`, the aligning map `a`.
#[derive(Debug, Clone)]
struct TireMap {
    len: usize,
    /// Global indices of the local coordinates.
    idx: Vec<usize>,
    r: [Vec<f64>; 3],
    cv: [Vec<f64>; 3],
    a: Vec<f64>,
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

/// A train coupled to a route of spans.
pub struct TrainOnRoute {
    train: Train,
    route: Route,
    opts: CouplingOptions,
    n_vehicle: usize,
    mass: Vec<f64>,
    /// `(row, col, stiffness, damping)` of the suspension and static-load geometric stiffness.
    vehicle_matrix: Vec<(usize, usize, f64, f64)>,
    tires: Vec<TireData>,
    shapes: ModeShapes,
    map: TireMap,
    monitor: ContactMonitor,
    radial_forces: Vec<f64>,
    local_q: Vec<f64>,
    local_v: Vec<f64>,
    dense: Vec<f64>,
}

impl TrainOnRoute {
    pub fn new(
        train: Train,
        route: Route,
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
        let mut acc = std::collections::BTreeMap::<(usize, usize), (f64, f64)>::new();
        train.for_each_suspension_entry(0.0, 1.0, |i, j, v| acc.entry((i, j)).or_default().0 += v);
        train.for_each_suspension_entry(1.0, 0.0, |i, j, v| acc.entry((i, j)).or_default().1 += v);
        let kg = train.static_load_stiffness(equilibrium);
        for i in 0..n_vehicle {
            for j in 0..n_vehicle {
                if kg[(i, j)] != 0.0 {
                    acc.entry((i, j)).or_default().0 += kg[(i, j)];
                }
            }
        }
        let vehicle_matrix = acc
            .into_iter()
            .map(|((i, j), (k, c))| (i, j, k, c))
            .collect();
        let tires: Vec<TireData> = train
            .tires()
            .iter()
            .zip(&equilibrium.tire_forces)
            .map(|(t, &f0)| {
                let body = &train.bodies()[t.body];
                let n = t.normal;
                // s = n x e_x
                let side = [0.0, n[2], -n[1]];
                let contact_height = t.offset[2] + body.cg_height;
                TireData {
                    body: t.body,
                    g: point_jacobian(t.offset),
                    normal: n,
                    side,
                    station_offset: body.station_offset + t.offset[0],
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
            opts,
            n_vehicle,
            mass,
            vehicle_matrix,
            tires,
            shapes: ModeShapes::new(max_modes),
            map: TireMap::new(len),
            monitor: ContactMonitor::new(n_tires),
            radial_forces: vec![0.0; n_tires],
            local_q: vec![0.0; len],
            local_v: vec![0.0; len],
            dense: vec![0.0; len * len],
        })
    }

    pub fn train(&self) -> &Train {
        &self.train
    }
    pub fn route(&self) -> &Route {
        &self.route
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

    /// Evaluate every tire's radial force at an accepted state `(t, q, v)`, keep them for
    /// [`TrainOnRoute::radial_forces`] and record every loss or regain of contact. Call it
    /// once per accepted step (not from inside an implicit iteration).
    pub fn observe_contacts(&mut self, t: f64, q: &[f64], v: &[f64]) {
        for i in 0..self.tires.len() {
            self.build_map(i, t);
            self.gather(q, v);
            let radial = self.tire_state(i).0.max(0.0);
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

    /// Mechanical energy (J) without dampers and creep: kinetic energy of bodies and beam,
    /// suspension and static-load stiffness `q' K q / 2`, beam strain energy, and per tire
    /// `k d^2 / 2 + F0 n . u_surface` (the static load's potential, whose gravity counterpart is
    /// in equilibrium). With every damper and creep force off, its rate equals
    /// [`TrainOnRoute::explicit_power`]: the work of the moving contacts.
    pub fn mechanical_energy(&mut self, t: f64, q: &[f64], v: &[f64]) -> f64 {
        let nv = self.n_vehicle;
        let mut e: f64 = (0..nv).map(|i| 0.5 * self.mass[i] * v[i] * v[i]).sum();
        for &(i, j, k, _) in &self.vehicle_matrix {
            e += 0.5 * q[i] * k * q[j];
        }
        e += self.route.energy(&q[nv..], &v[nv..]);
        for i in 0..self.tires.len() {
            self.build_map(i, t);
            self.gather(q, v);
            let tire = self.tires[i];
            let (len, n) = (self.map.len, tire.normal);
            let mut d = 0.0;
            let mut n_surface = 0.0;
            for dd in 0..3 {
                let rq = Self::dot(&self.map.r[dd], &self.local_q, len);
                let gq = Self::dot(&self.map.r[dd], &self.local_q, BODY_DOF);
                d -= n[dd] * rq;
                n_surface += n[dd] * (gq - rq); // u_surface = G q_bogie - R q
            }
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
            let (len, n) = (self.map.len, tire.normal);
            let mut d = 0.0;
            let mut nc = 0.0;
            for dd in 0..3 {
                d -= n[dd] * Self::dot(&self.map.r[dd], &self.local_q, len);
                nc += n[dd] * Self::dot(&self.map.cv[dd], &self.local_q, len);
            }
            p += (tire.static_force + tire.k * d) * self.opts.speed * nc;
        }
        p
    }

    /// Station of tire `i`'s contact point at time `t`.
    #[inline]
    fn tire_station(&self, i: usize, t: f64) -> f64 {
        self.opts.front_station + self.opts.speed * t + self.tires[i].station_offset
    }

    /// Fill `self.map` for tire `i` at time `t`: its bogie's columns, and those of the span
    /// under it (if any).
    fn build_map(&mut self, i: usize, t: f64) {
        let tire = &self.tires[i];
        let m = &mut self.map;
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
        m.a[2] = tire.normal[0];
        m.a[3] = tire.normal[1];
        m.a[4] = tire.normal[2];
        m.len = BODY_DOF;
        let s = self.opts.front_station + self.opts.speed * t + tire.station_offset;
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
        self.shapes.evaluate(span.length(), x);
        let (y, h) = (tire.beam_y, tire.beam_h);
        let (ny, nz) = (tire.normal[1], tire.normal[2]);
        let timoshenko = span.theory() == Theory::Timoshenko;
        for n in 1..=span.n_modes() {
            let (sn, cn, sl) = (
                self.shapes.sin[n - 1],
                self.shapes.cos[n - 1],
                self.shapes.longitudinal[n - 1],
            );
            let kn = span.wavenumber(n);
            let (iw, iv, ip, iu) = (
                BODY_DOF + span.vertical_dof(n),
                BODY_DOF + span.lateral_dof(n),
                BODY_DOF + span.torsion_dof(n),
                BODY_DOF + span.longitudinal_dof(n),
            );
            // Surface point: u_x = U sl, u_y = (V - h Phi) sin, u_z = (W + y Phi) sin; the
            // map R holds -B (tire minus surface), C holds +B_x.
            m.r[0][iu] -= sl;
            m.r[1][iv] -= sn;
            m.r[1][ip] += h * sn;
            m.r[2][iw] -= sn;
            m.r[2][ip] -= y * sn;
            m.cv[1][iv] += kn * cn;
            m.cv[1][ip] -= h * kn * cn;
            m.cv[2][iw] += kn * cn;
            m.cv[2][ip] += y * kn * cn;
            // Beam section rotation about z (v_rotation) and about y (-w_rotation).
            if timoshenko {
                let (ivr, iwr) = (
                    BODY_DOF + span.lateral_rotation_dof(n).unwrap_or(0),
                    BODY_DOF + span.vertical_rotation_dof(n).unwrap_or(0),
                );
                m.a[ivr] -= nz * cn;
                m.a[iwr] += ny * cn;
            } else {
                m.a[iv] -= nz * kn * cn;
                m.a[iw] += ny * kn * cn;
            }
        }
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

    /// Radial force before clipping, `alpha`, and the relative velocity, for the gathered
    /// tire `i`.
    fn tire_state(&self, i: usize) -> (f64, f64, [f64; 3]) {
        let tire = &self.tires[i];
        let (m, len, vel) = (&self.map, self.map.len, self.opts.speed);
        let mut u = [0.0; 3];
        let mut ud = [0.0; 3];
        let mut rv = [0.0; 3];
        for d in 0..3 {
            u[d] = Self::dot(&m.r[d], &self.local_q, len);
            rv[d] = Self::dot(&m.r[d], &self.local_v, len);
            ud[d] = rv[d] - vel * Self::dot(&m.cv[d], &self.local_q, len);
        }
        let n = tire.normal;
        let d: f64 = -(0..3).map(|k| n[k] * u[k]).sum::<f64>();
        let d_dot: f64 = -(0..3).map(|k| n[k] * ud[k]).sum::<f64>();
        let raw = tire.static_force + tire.k * d + tire.c * d_dot;
        // alpha = s . (R q') / v - s . (H q_bogie), H q_bogie = (0, psi, -theta).
        let s = tire.side;
        let (theta, psi) = (self.local_q[3], self.local_q[4]);
        let alpha = (s[1] * rv[1] + s[2] * rv[2]) / vel - (s[1] * psi - s[2] * theta);
        (raw, alpha, ud)
    }
}

impl SecondOrderSystem for TrainOnRoute {
    fn n_dof(&self) -> usize {
        self.n_vehicle + self.route.n_dof()
    }

    fn force(&mut self, t: f64, q: &[f64], v: &[f64], f: &mut [f64]) {
        let nv = self.n_vehicle;
        f[..nv].fill(0.0);
        for &(i, j, k, c) in &self.vehicle_matrix {
            f[i] -= k * q[j] + c * v[j];
        }
        self.route.internal_force(&q[nv..], &v[nv..], &mut f[nv..]);
        for i in 0..self.tires.len() {
            self.build_map(i, t);
            self.gather(q, v);
            let (raw, alpha, ud) = self.tire_state(i);
            let tire = self.tires[i];
            let len = self.map.len;
            let radial = raw.max(0.0);
            self.radial_forces[i] = radial;
            // Force vector on the tire point: radial along n, creep only while in contact.
            let (side_force, moment, fx) = if radial > 0.0 {
                (
                    -tire.k_alpha * alpha,
                    tire.k_m * alpha,
                    -tire.k_x * ud[0] / self.opts.speed,
                )
            } else {
                (0.0, 0.0, 0.0)
            };
            let (n, s) = (tire.normal, tire.side);
            let fvec = [
                radial * n[0] + side_force * s[0] + fx,
                radial * n[1] + side_force * s[1],
                radial * n[2] + side_force * s[2],
            ];
            let f0 = tire.static_force;
            let m = &self.map;
            for k in 0..len {
                let mut g = moment * m.a[k];
                for d in 0..3 {
                    g += m.r[d][k] * fvec[d];
                }
                if k < BODY_DOF {
                    // The static load is in equilibrium with gravity and the suspension
                    // preloads (coordinates are measured from static equilibrium).
                    for d in 0..3 {
                        g -= m.r[d][k] * n[d] * f0;
                    }
                }
                f[m.idx[k]] += g;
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
                    let gn: f64 = (0..3).map(|d| t.g[d][k] * t.normal[d]).sum();
                    w2 += t.k * gn * gn / m;
                    c_sum += t.c * gn * gn / m;
                    let gs: f64 = (0..3).map(|d| t.g[d][k] * t.side[d]).sum();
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
        entries.extend(self.vehicle_matrix.iter().map(|&(i, j, _, _)| (i, j)));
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
        for &(i, j, k, c) in &self.vehicle_matrix {
            out.add(i, j, ck * k + cc * c);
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
            let (n, s) = (tire.normal, tire.side);
            // Row vectors over the local coordinates.
            let proj = |rows: &[Vec<f64>; 3], w: [f64; 3], k: usize| -> f64 {
                rows[0][k] * w[0] + rows[1][k] * w[1] + rows[2][k] * w[2]
            };
            // H~' s: only theta (col 3) and psi (col 4) of the bogie: (0, psi, -theta) . s.
            let hs = |k: usize| match k {
                3 => -s[2],
                4 => s[1],
                _ => 0.0,
            };
            self.dense[..len * len].fill(0.0);
            for r in 0..len {
                let (rn, rs, rx, ar) = (proj(&m.r, n, r), proj(&m.r, s, r), m.r[0][r], m.a[r]);
                for c in 0..len {
                    let (rn_c, rs_c, rx_c) = (proj(&m.r, n, c), proj(&m.r, s, c), m.r[0][c]);
                    let (cn_c, cx_c, hs_c) = (proj(&m.cv, n, c), m.cv[0][c], hs(c));
                    let mut x =
                        (ck * tire.k + cc * tire.c) * rn * rn_c - ck * tire.c * vel * rn * cn_c;
                    x += -ck * tire.k_alpha * rs * hs_c + cc * tire.k_alpha / vel * rs * rs_c;
                    x += ck * tire.k_m * ar * hs_c - cc * tire.k_m / vel * ar * rs_c;
                    x += -ck * tire.k_x * rx * cx_c + cc * tire.k_x / vel * rx * rx_c;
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
