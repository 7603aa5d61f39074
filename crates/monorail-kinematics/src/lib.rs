//! Small-motion kinematics of a point fixed on a rigid body, shared by the tire contact, the
//! suspension and the track alignment (its small-angle trigonometry); no force law lives here.
//!
//! Frames (docs/vehicle-model.md section 1): x forward, y left, z up.
//! A body with coordinates `q = (y, z, phi, theta, psi)` moves a point at offset
//! `r = (rx, ry, rz)` from its centre of gravity (body axes = track axes at rest) by
//! `u = (0, y, z) + (phi, theta, psi) x r`:
//! ```text
//! u_x =                 theta rz - psi ry
//! u_y = y - phi rz             + psi rx
//! u_z = z + phi ry - theta rx
//! ```
//! The 3x5 matrix `G(r) = du/dq` maps body velocities to point velocities, and its transpose
//! maps a force `F` applied at the point to the body's generalized forces `G' F` (force and
//! moment `r x F`): the same matrix both ways, so work is conserved exactly.

/// Number of coordinates of one rigid body.
pub const BODY_DOF: usize = 5;

/// `G(r)`, row-major: rows `u_x, u_y, u_z`; columns `y, z, phi, theta, psi`.
pub type PointJacobian = [[f64; BODY_DOF]; 3];

/// The point Jacobian of offset `r` (m).
#[inline]
pub fn point_jacobian(r: [f64; 3]) -> PointJacobian {
    let [rx, ry, rz] = r;
    [
        [0.0, 0.0, 0.0, rz, -ry],
        [1.0, 0.0, -rz, 0.0, rx],
        [0.0, 1.0, ry, -rx, 0.0],
    ]
}

/// `G q`: displacement of the point (`q` the body's five coordinates). Only the non-zeros of
/// [`point_jacobian`]'s structure are used (a Jacobian from it, or one rotated into a rest
/// pose by the same construction, has zeros and ones in the same places).
#[inline]
pub fn point_motion(g: &PointJacobian, q: &[f64]) -> [f64; 3] {
    let q: &[f64; BODY_DOF] = q[..BODY_DOF].try_into().expect("five coordinates");
    [
        g[0][3] * q[3] + g[0][4] * q[4],
        q[0] + g[1][2] * q[2] + g[1][4] * q[4],
        q[1] + g[2][2] * q[2] + g[2][3] * q[3],
    ]
}

/// `f += G' F`: generalized forces of a force `force` applied at the point (the non-zeros of
/// [`point_jacobian`]'s structure, as [`point_motion`]).
#[inline]
pub fn add_point_force(g: &PointJacobian, force: [f64; 3], f: &mut [f64]) {
    let [fx, fy, fz] = force;
    f[0] += fy;
    f[1] += fz;
    f[2] += g[1][2] * fy + g[2][2] * fz;
    f[3] += g[0][3] * fx + g[2][3] * fz;
    f[4] += g[0][4] * fx + g[1][4] * fy;
}

/// A rotation `Rz(heading) Ry(pitch) Rx(roll)` as a 3x3 matrix: the axes of a beam section,
/// a body's rest orientation or a spring's axes, expressed in a body's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rotation {
    pub m: [[f64; 3]; 3],
}

impl Default for Rotation {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Rotation {
    pub const IDENTITY: Self = Self {
        m: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    };

    /// `Rz(heading) Ry(pitch) Rx(roll)` (rad), each right-handed about the frame's axes.
    #[inline]
    pub fn new(heading: f64, pitch: f64, roll: f64) -> Self {
        Self::from_sin_cos([sin_cos(heading), sin_cos(pitch), sin_cos(roll)])
    }

    /// [`Rotation::new`] from the sines and cosines `(sin, cos)` of heading, pitch and roll.
    #[inline]
    pub fn from_sin_cos(trig: [(f64, f64); 3]) -> Self {
        let [(sh, ch), (sp, cp), (sr, cr)] = trig;
        // Ry Rx, then rows 0 and 1 turned by Rz.
        let ry_rx = [
            [cp, sp * sr, sp * cr],
            [0.0, cr, -sr],
            [-sp, cp * sr, cp * cr],
        ];
        let mut m = [[0.0; 3]; 3];
        for k in 0..3 {
            m[0][k] = ch * ry_rx[0][k] - sh * ry_rx[1][k];
            m[1][k] = sh * ry_rx[0][k] + ch * ry_rx[1][k];
            m[2][k] = ry_rx[2][k];
        }
        Self { m }
    }

    /// `R v`.
    #[inline]
    pub fn apply(&self, v: [f64; 3]) -> [f64; 3] {
        let m = &self.m;
        [0, 1, 2].map(|r| m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2])
    }

    /// `R' v`.
    #[inline]
    pub fn apply_transpose(&self, v: [f64; 3]) -> [f64; 3] {
        let m = &self.m;
        [0, 1, 2].map(|c| m[0][c] * v[0] + m[1][c] * v[1] + m[2][c] * v[2])
    }
}

/// `(sin x, cos x)`. The angles of an alignment (relative headings, grades, cant) are small:
/// below 0.25 rad by the Taylor series to degree 12 (truncation below 3e-18, rounding a few
/// ulp; about a fifth of libm's cost), beyond it libm.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() > 0.25 {
        return x.sin_cos();
    }
    let x2 = x * x;
    // Horner in x^2: sin = x (1 - x^2/3! + ... - x^10/11!), cos = 1 - x^2/2! + ... + x^12/12!
    // (the reciprocals are constants, so no division is left).
    let s = x
        * (1.0
            - x2 * (1.0 / 6.0)
                * (1.0
                    - x2 * (1.0 / 20.0)
                        * (1.0
                            - x2 * (1.0 / 42.0)
                                * (1.0 - x2 * (1.0 / 72.0) * (1.0 - x2 * (1.0 / 110.0))))));
    let c = 1.0
        - x2 * 0.5
            * (1.0
                - x2 * (1.0 / 12.0)
                    * (1.0
                        - x2 * (1.0 / 30.0)
                            * (1.0
                                - x2 * (1.0 / 56.0)
                                    * (1.0 - x2 * (1.0 / 90.0) * (1.0 - x2 * (1.0 / 132.0))))));
    (s, c)
}

/// `a x b`.
#[inline]
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_motion_and_force_are_the_full_products_of_the_jacobian() {
        // The full matrix products, written out, against the structured forms (equal to
        // rounding: the dropped terms are exact zeros and ones).
        let g = point_jacobian([0.8, -1.3, 2.1]);
        let q = [0.3, -0.7, 0.11, -0.05, 0.02];
        let full: [f64; 3] = std::array::from_fn(|d| (0..BODY_DOF).map(|k| g[d][k] * q[k]).sum());
        let u = point_motion(&g, &q);
        let force = [4.0, -2.5, 7.0];
        let mut f = [0.0; BODY_DOF];
        add_point_force(&g, force, &mut f);
        for d in 0..3 {
            assert!((u[d] - full[d]).abs() < 1e-15);
        }
        for k in 0..BODY_DOF {
            let fk: f64 = (0..3).map(|d| g[d][k] * force[d]).sum();
            assert!((f[k] - fk).abs() < 1e-15);
        }
    }

    #[test]
    fn small_angle_sin_cos_matches_libm() {
        // Reference: libm. The series' truncation at 0.25 rad is below 3e-18; rounding of
        // the nested products stays within a few ulp (4e-16 absolute).
        for i in -1000..=1000 {
            let x = 0.3 * i as f64 / 1000.0;
            let (s, c) = sin_cos(x);
            assert!((s - x.sin()).abs() <= 4e-16, "sin {x}");
            assert!((c - x.cos()).abs() <= 4e-16, "cos {x}");
        }
    }

    #[test]
    fn jacobian_transpose_gives_the_force_and_its_moment_about_the_cg() {
        // G' F must equal (F_y, F_z, M_x, M_y, M_z) with M = r x F (a closed form).
        let r = [1.3, -0.425, -0.5];
        let force = [200.0, -3000.0, 1500.0];
        let g = point_jacobian(r);
        let mut f = [0.0; 5];
        add_point_force(&g, force, &mut f);
        let m = [
            r[1] * force[2] - r[2] * force[1],
            r[2] * force[0] - r[0] * force[2],
            r[0] * force[1] - r[1] * force[0],
        ];
        let expected = [force[1], force[2], m[0], m[1], m[2]];
        for k in 0..5 {
            assert!(
                (f[k] - expected[k]).abs() < 1e-9,
                "{k}: {f:?} vs {expected:?}"
            );
        }
    }

    #[test]
    fn rotation_is_the_product_of_the_three_axis_rotations() {
        // Rz(h) Ry(p) Rx(r) applied to a vector, one elementary rotation at a time (closed
        // forms), and its transpose inverts it.
        let (h, p, r) = (0.3f64, -0.06f64, 0.12f64);
        let v = [0.75, -0.425, -1.2];
        let rx = [
            v[0],
            r.cos() * v[1] - r.sin() * v[2],
            r.sin() * v[1] + r.cos() * v[2],
        ];
        let ry = [
            p.cos() * rx[0] + p.sin() * rx[2],
            rx[1],
            -p.sin() * rx[0] + p.cos() * rx[2],
        ];
        let rz = [
            h.cos() * ry[0] - h.sin() * ry[1],
            h.sin() * ry[0] + h.cos() * ry[1],
            ry[2],
        ];
        let rot = Rotation::new(h, p, r);
        let got = rot.apply(v);
        let back = rot.apply_transpose(got);
        for k in 0..3 {
            assert!((got[k] - rz[k]).abs() < 1e-15, "{got:?} vs {rz:?}");
            assert!((back[k] - v[k]).abs() < 1e-15);
        }
    }

    #[test]
    fn small_rotation_matches_the_exact_rotation_to_first_order() {
        // Rotate r by small angles exactly (R = Rz Ry Rx) and compare with G q: the
        // difference is second order, ~|angle|^2 |r|.
        let r = [0.75f64, 0.22, -0.2];
        let (phi, theta, psi): (f64, f64, f64) = (1e-4, -2e-4, 1.5e-4);
        let (sx, cx) = phi.sin_cos();
        let (sy, cy) = theta.sin_cos();
        let (sz, cz) = psi.sin_cos();
        let rx = [r[0], cx * r[1] - sx * r[2], sx * r[1] + cx * r[2]];
        let ry = [cy * rx[0] + sy * rx[2], rx[1], -sy * rx[0] + cy * rx[2]];
        let rz = [cz * ry[0] - sz * ry[1], sz * ry[0] + cz * ry[1], ry[2]];
        let exact = [rz[0] - r[0], rz[1] - r[1], rz[2] - r[2]];
        let u = point_motion(&point_jacobian(r), &[0.0, 0.0, phi, theta, psi]);
        for k in 0..3 {
            assert!((u[k] - exact[k]).abs() < 1e-7, "{k}: {u:?} vs {exact:?}");
        }
    }
}
