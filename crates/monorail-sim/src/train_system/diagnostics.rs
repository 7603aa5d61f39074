//! What a run reports besides its motion: contact monitoring and the tires' radial forces,
//! the static loads, the mechanical energy and the contacts' power (the conservation check),
//! the stiffest modes that bound an explicit step, and the coordinates' names.

use monorail_contact::ContactMonitor;
#[cfg(doc)]
use monorail_integrate::SecondOrderSystem;
use monorail_integrate::StiffMode;
use monorail_kinematics::BODY_DOF;
use monorail_track::Surface;

use super::{TrainOnRoute, dot3};

impl TrainOnRoute {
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

    /// The stiffest modes of the coupled system, for the explicit step's stability limit
    /// ([`SecondOrderSystem::stiffest_modes`]): upper bounds of the tires on their bogies and
    /// of the spans' highest modes under the tires.
    pub(super) fn stiffest_mode_bounds(&self) -> Vec<StiffMode> {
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

    /// Name of coordinate `dof`: the train's, then the route's.
    pub(super) fn coordinate_name(&self, dof: usize) -> String {
        if dof < self.model.n_vehicle {
            self.model.train.dof_name(dof)
        } else {
            self.model.route.dof_label(dof - self.model.n_vehicle)
        }
    }
}
