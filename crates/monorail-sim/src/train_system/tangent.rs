//! The exact Jacobian of the forces for the implicit integrators: mass, the static loads'
//! geometric stiffness, the suspension's tangent, the spans' blocks and every tire's dense
//! block on its bogie and span from the tire laws' derivatives (`monorail_contact::tire`).

use monorail_contact::{
    longitudinal_force_derivative, radial_force_derivatives, side_force_and_moment_derivatives,
};
use monorail_integrate::{TangentAssembler, TangentSystem};
use monorail_kinematics::BODY_DOF;

use super::TrainOnRoute;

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
            // on the radial force and the slip direction (the rest of
            // `monorail_contact::friction_limited_derivatives`) is left out: a modified-Newton
            // Jacobian only has to contract, the residual is exact.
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
            // The tire laws' derivatives carried through the map: the compression
            // `d = -n . u_rel + r` with rate `-n . (R q' - v C q + delta') + r'`, the slip angle
            // `s . (R q') / v - H~' s . q` (less the rest yaw) and the slip ratio
            // `t . (R q' + delta') / v`; the tangent holds `-df/dq` (times ck) and `-df/dq'`
            // (times cc) of `f = R' F + a' M`.
            let (dk, dc) = radial_force_derivatives(&tire.law);
            let (dfa, dma) = side_force_and_moment_derivatives(&tire.law);
            let dfx = longitudinal_force_derivative(&tire.law);
            self.dense[..len * len].fill(0.0);
            for r in 0..len {
                let (rn, rs, rx, ar) = (pn[r], ps[r], pt[r], m.a[r]);
                for c in 0..len {
                    let (rn_c, rs_c, rx_c) = (pn[c], ps[c], pt[c]);
                    let (cn_c, hs_c) = (pc[c], ph[c]);
                    let mut x = (ck * dk + cc * dc) * rn * rn_c - ck * dc * vel * rn * cn_c;
                    let mut creep_part = ck * dfa * rs * hs_c - cc * dfa / vel * rs * rs_c;
                    creep_part += ck * dma * ar * hs_c - cc * dma / vel * ar * rs_c;
                    creep_part -= cc * dfx / vel * rx * rx_c;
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
