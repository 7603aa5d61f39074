//! The law of a suspension connection (an air spring or a damper between a car body and a
//! bogie): one formulation for the static equilibrium and the eigen-analysis on level straight
//! track and for the run along an alignment.
//!
//! The deflection is the difference of the two attachment points in the bogie's frame,
//! `D = c + Rz (p_a + G_a q_a) - (p_b + G_b q_b)`: `c` is the car body's frame origin in the
//! bogie's frame, `Rz` its yaw against it, `p` each end's rest point less its body's rest
//! motion and `G` the point Jacobians about the bodies' rest poses. The spring acts in its own
//! axes `A` (columns in the bogie's frame): `F = A (K A' D + C A' D') + P F0` on the bogie, the
//! opposite on the car body, with the static force `F0` turned by `P`. On level straight track
//! every rotation is the identity, `c` is the level spacing and `D = G_a q_a - G_b q_b`.
//! Derivations: `docs/vehicle-model.md` and `docs/alignment-coupling.md`.

use monorail_kinematics::{BODY_DOF, PointJacobian, Rotation, point_jacobian};

use crate::train::Connection;

/// Where a connection's two ends are at one time, in the bogie's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConnectionFrame {
    /// The car body's frame origin in the bogie's frame (longitudinal, lateral; m) and the
    /// rates of both (m/s).
    pub origin: [f64; 2],
    pub origin_rate: [f64; 2],
    /// The car body's frame turned into the bogie's (yaw) and its rate (rad/s).
    pub yaw: Rotation,
    pub yaw_rate: f64,
    /// Spring axes (columns) in the bogie's frame.
    pub axes: Rotation,
    /// Turn of the static force.
    pub preload: Rotation,
    /// The car body's attachment point less its rest motion (car body frame, m), its point
    /// Jacobian, and the car body's prescribed longitudinal rate (m/s).
    pub rest_a: [f64; 3],
    pub ga: PointJacobian,
    pub x_rate_a: f64,
    /// The same for the bogie's attachment point.
    pub rest_b: [f64; 3],
    pub gb: PointJacobian,
    pub x_rate_b: f64,
}

impl ConnectionFrame {
    /// Level straight track, the bodies in their level rest poses: the car body's centre of
    /// gravity `cg_a` and the bogie's `cg_b` above the running surface, the bogie's centre
    /// `along` ahead of the car body's.
    pub fn level(c: &Connection, cg_a: f64, cg_b: f64, along: f64) -> Self {
        let lift = |r: [f64; 3], h: f64| [r[0], r[1], r[2] + h];
        Self {
            origin: [-along, 0.0],
            origin_rate: [0.0; 2],
            yaw: Rotation::IDENTITY,
            yaw_rate: 0.0,
            axes: Rotation::IDENTITY,
            preload: Rotation::IDENTITY,
            rest_a: lift(c.offset_a, cg_a),
            ga: point_jacobian(c.offset_a),
            x_rate_a: 0.0,
            rest_b: lift(c.offset_b, cg_b),
            gb: point_jacobian(c.offset_b),
            x_rate_b: 0.0,
        }
    }

    /// `d(Rz w)/dt = yaw_rate e_z x (Rz w)`.
    #[inline]
    fn turn(&self, w: [f64; 3]) -> [f64; 3] {
        let rw = self.yaw.apply(w);
        [-self.yaw_rate * rw[1], self.yaw_rate * rw[0], 0.0]
    }
}

/// `G q` for the 5 coordinates `q` of one body (the one point map of monorail-contact).
#[inline]
fn motion(g: &PointJacobian, q: &[f64]) -> [f64; 3] {
    monorail_kinematics::point_motion(g, q)
}

impl Connection {
    /// Deflection `D` and its rate in the bogie's frame (m, m/s) from the car body's
    /// coordinates `qa`, `va` and the bogie's `qb`, `vb` (5 each).
    pub fn deflection(
        &self,
        f: &ConnectionFrame,
        (qa, va): (&[f64], &[f64]),
        (qb, vb): (&[f64], &[f64]),
    ) -> ([f64; 3], [f64; 3]) {
        let ua = motion(&f.ga, qa);
        let pa_local = [0, 1, 2].map(|d| f.rest_a[d] + ua[d]);
        let pa = f.yaw.apply(pa_local);
        let ub = motion(&f.gb, qb);
        let origin = [f.origin[0], f.origin[1], 0.0];
        let d = [0, 1, 2].map(|k| origin[k] + pa[k] - f.rest_b[k] - ub[k]);
        let mut wa = motion(&f.ga, va);
        wa[0] += f.x_rate_a;
        let wa = f.yaw.apply(wa);
        let mut wb = motion(&f.gb, vb);
        wb[0] += f.x_rate_b;
        let turn = f.turn(pa_local);
        let rate = [f.origin_rate[0], f.origin_rate[1], 0.0];
        let dr = [0, 1, 2].map(|k| rate[k] + turn[k] + wa[k] - wb[k]);
        (d, dr)
    }

    /// The spring-damper force in its axes without the static part (`K A' D + C A' D'`, N)
    /// and the total force on the bogie in its frame with the static force `static_force`
    /// (level axes) turned by the frame.
    pub fn force(
        &self,
        f: &ConnectionFrame,
        deflection: [f64; 3],
        rate: [f64; 3],
        static_force: [f64; 3],
    ) -> ([f64; 3], [f64; 3]) {
        let d = f.axes.apply_transpose(deflection);
        let dr = f.axes.apply_transpose(rate);
        let fc = [0, 1, 2].map(|x| self.stiffness[x] * d[x] + self.damping[x] * dr[x]);
        let (dynamic, stat) = (f.axes.apply(fc), f.preload.apply(static_force));
        (fc, [0, 1, 2].map(|x| dynamic[x] + stat[x]))
    }

    /// Add the generalized forces of the total force `total` on the bogie (frame axes) to the
    /// bogie's `fb` and, reversed, to the car body's `fa` (5 each), less the static force's
    /// level share `G0' F0` (in equilibrium with gravity on level track): bogie
    /// `G_b' F - G_b0' F0`, car body `G_a0' F0 - (Rz G_a)' F`.
    pub fn add_generalized_forces(
        &self,
        f: &ConnectionFrame,
        total: [f64; 3],
        static_force: [f64; 3],
        fa: &mut [f64],
        fb: &mut [f64],
    ) {
        let (ga0, gb0) = (point_jacobian(self.offset_a), point_jacobian(self.offset_b));
        let back = f.yaw.apply_transpose(total);
        for k in 0..BODY_DOF {
            let (mut xa, mut xb) = (0.0, 0.0);
            for d in 0..3 {
                xb += f.gb[d][k] * total[d] - gb0[d][k] * static_force[d];
                xa += ga0[d][k] * static_force[d] - f.ga[d][k] * back[d];
            }
            fa[k] += xa;
            fb[k] += xb;
        }
    }

    /// Visit the connection's tangent `ck J' (K_r J + C_r L) + cc J' C_r J` over its ten
    /// local coordinates (car body's 5, then the bogie's 5): `J = [Rz G_a, -G_b]`, `L = [d(Rz
    /// G_a)/dt, 0]`, `K_r = A K A'`, `C_r = A C A'`. On level track it is `ck K_s + cc C_s`.
    pub fn for_each_tangent_entry(
        &self,
        f: &ConnectionFrame,
        cc: f64,
        ck: f64,
        mut visit: impl FnMut(usize, usize, f64),
    ) {
        let mut j = [[0.0; 2 * BODY_DOF]; 3];
        let mut l = [[0.0; 2 * BODY_DOF]; 3];
        for k in 0..BODY_DOF {
            let col = [f.ga[0][k], f.ga[1][k], f.ga[2][k]];
            let (jk, lk) = (f.yaw.apply(col), f.turn(col));
            for d in 0..3 {
                j[d][k] = jk[d];
                l[d][k] = lk[d];
                j[d][BODY_DOF + k] = -f.gb[d][k];
            }
        }
        let rolled = |diag: [f64; 3]| -> [[f64; 3]; 3] {
            let mut m = [[0.0; 3]; 3];
            for e in 0..3 {
                let mut unit = [0.0; 3];
                unit[e] = 1.0;
                let col = f.axes.apply(unit);
                for r in 0..3 {
                    for k in 0..3 {
                        m[r][k] += col[r] * diag[e] * col[k];
                    }
                }
            }
            m
        };
        let (kr, cr) = (rolled(self.stiffness), rolled(self.damping));
        for r in 0..2 * BODY_DOF {
            for k in 0..2 * BODY_DOF {
                let mut x = 0.0;
                for d in 0..3 {
                    if j[d][r] == 0.0 {
                        continue;
                    }
                    for e in 0..3 {
                        x += j[d][r]
                            * (ck * (kr[d][e] * j[e][k] + cr[d][e] * l[e][k])
                                + cc * cr[d][e] * j[e][k]);
                    }
                }
                if x != 0.0 {
                    visit(r, k, x);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spring() -> Connection {
        Connection {
            name: "test".into(),
            body_a: 0,
            body_b: 1,
            offset_a: [4.8, 1.0, -0.9],
            offset_b: [0.0, 1.0, 0.8],
            stiffness: [0.15e6, 0.15e6, 0.3e6],
            damping: [0.0, 0.0, 15e3],
        }
    }

    #[test]
    fn on_level_track_the_deflection_is_the_difference_of_the_point_motions() {
        // D = G(r_a) q_a - G(r_b) q_b (closed form of the point kinematics, written out).
        let c = spring();
        let f = ConnectionFrame::level(&c, 1.9, 0.2, 4.8);
        let qa = [0.01, -0.02, 0.003, -0.004, 0.005];
        let qb = [-0.002, 0.001, 0.002, 0.001, -0.003];
        let (d, dr) = c.deflection(&f, (&qa, &qa), (&qb, &qb));
        let point = |r: [f64; 3], q: &[f64; 5]| {
            [
                q[3] * r[2] - q[4] * r[1],
                q[0] - q[2] * r[2] + q[4] * r[0],
                q[1] + q[2] * r[1] - q[3] * r[0],
            ]
        };
        let (ua, ub) = (point(c.offset_a, &qa), point(c.offset_b, &qb));
        for k in 0..3 {
            assert!((d[k] - (ua[k] - ub[k])).abs() < 1e-15, "{d:?}");
            assert!((dr[k] - (ua[k] - ub[k])).abs() < 1e-15);
        }
    }

    #[test]
    fn the_tangent_is_the_derivative_of_the_force_on_a_yawing_rolled_frame() {
        // Finite differences of the generalized forces against the tangent entries, on a
        // frame with yaw, yaw rate, rolled and pitched axes: central differences, error
        // O(h^2) ~ 1e-10 of the entries.
        let c = spring();
        let mut f = ConnectionFrame::level(&c, 1.9, 0.2, 4.8);
        f.yaw = Rotation::new(0.048, 0.0, 0.0);
        f.yaw_rate = 0.11;
        f.axes = Rotation::new(0.0, -0.06, -0.12);
        f.preload = Rotation::new(0.0, 0.0, -0.12);
        let f0 = [0.0, 0.0, 50e3];
        let base = [
            0.01, -0.02, 0.003, -0.004, 0.005, -0.002, 0.001, 0.002, 0.001, -0.003,
        ];
        let generalized = |q: &[f64; 10], v: &[f64; 10]| {
            let (d, dr) = c.deflection(&f, (&q[..5], &v[..5]), (&q[5..], &v[5..]));
            let (_, total) = c.force(&f, d, dr, f0);
            let (mut fa, mut fb) = ([0.0; 5], [0.0; 5]);
            c.add_generalized_forces(&f, total, f0, &mut fa, &mut fb);
            let mut out = [0.0; 10];
            out[..5].copy_from_slice(&fa);
            out[5..].copy_from_slice(&fb);
            out
        };
        for (ck, cc) in [(1.0, 0.0), (0.0, 1.0)] {
            let mut tangent = [[0.0; 10]; 10];
            c.for_each_tangent_entry(&f, cc, ck, |r, k, x| tangent[r][k] += x);
            for k in 0..10 {
                let h = 1e-6;
                let (mut qp, mut qm) = (base, base);
                let (mut vp, mut vm) = (base, base);
                if ck > 0.0 {
                    qp[k] += h;
                    qm[k] -= h;
                } else {
                    vp[k] += h;
                    vm[k] -= h;
                }
                let (fp, fm) = (generalized(&qp, &vp), generalized(&qm, &vm));
                for r in 0..10 {
                    let fd = -(fp[r] - fm[r]) / (2.0 * h);
                    assert!(
                        (fd - tangent[r][k]).abs() < 1e-6 * (1.0 + tangent[r][k].abs()),
                        "ck {ck} [{r}][{k}]: {fd} vs {}",
                        tangent[r][k]
                    );
                }
            }
        }
    }
}
