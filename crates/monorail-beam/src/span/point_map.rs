//! The map between a span's coordinates and the motion of, or a load on, a point of one of
//! its sections: the mode terms at a station, the point map, the section motion and the
//! point load (`docs/beam-model.md` section 7).

use super::{Span, Theory};
use crate::modes::ModeShapes;

/// Point load on a span at one station, in the span's axes (SI).
///
/// Moments are work-conjugate to the section rotations in slope sense: `moment_vertical` works
/// on `psi` (for Euler, on `w'`), i.e. it equals `-M_y` of a right-handed moment about y;
/// `moment_lateral` works on `theta` (`v'`), i.e. it equals `M_z`. `torque` is about the
/// shear-centre axis.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PointLoad {
    pub fx: f64,
    pub fy: f64,
    pub fz: f64,
    pub torque: f64,
    pub moment_vertical: f64,
    pub moment_lateral: f64,
}

/// Motion of the section at one station: displacements, rotations and deflection slopes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SectionMotion {
    /// Longitudinal displacement u (m).
    pub u: f64,
    /// Lateral displacement of the shear centre v (m).
    pub v: f64,
    /// Vertical displacement w (m).
    pub w: f64,
    /// Roll phi (rad).
    pub phi: f64,
    /// Rate of roll along the span d(phi)/dx (rad/m).
    pub phi_slope: f64,
    /// Deflection slopes dv/dx, dw/dx (-).
    pub v_slope: f64,
    pub w_slope: f64,
    /// Section rotations (slope sense); equal to the slopes for Euler beams.
    pub v_rotation: f64,
    pub w_rotation: f64,
}

impl SectionMotion {
    /// The motion of the section's point `y` to the left of the symmetry plane and `h` above
    /// the shear-centre axis, the section moving rigidly: its displacement `(u, v - h phi,
    /// w + y phi)` and the slopes of its lateral and vertical displacement `(0, v' - h phi',
    /// w' + y phi')`. The same map as [`Span::for_each_point_entry`] at `(y, h)`, summed.
    #[inline]
    pub fn at_point(&self, y: f64, h: f64) -> ([f64; 3], [f64; 3]) {
        (
            [self.u, self.v - h * self.phi, self.w + y * self.phi],
            [
                0.0,
                self.v_slope - h * self.phi_slope,
                self.w_slope + y * self.phi_slope,
            ],
        )
    }
}

impl PointLoad {
    /// Add a force `f` (span axes) acting at the section's point `y` to the left of the
    /// symmetry plane and `h` above the shear-centre axis: its components, and its torque
    /// about the shear-centre axis `y f_z - h f_y`. The transpose of
    /// [`SectionMotion::at_point`].
    #[inline]
    pub fn add_force_at_point(&mut self, f: [f64; 3], y: f64, h: f64) {
        self.fx += f[0];
        self.fy += f[1];
        self.fz += f[2];
        self.torque += y * f[2] - h * f[1];
    }
}

/// One non-zero of the map from a span's coordinates to the motion of a point of the section
/// ([`Span::for_each_point_entry`]): the value multiplies the coordinate it is visited with.
///
/// Axes are the span's (`0` = x forward, `1` = y left, `2` = z up); every entry is positive in
/// that right-handed convention (`docs/beam-model.md` section 7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PointEntry {
    /// Displacement of the point along axis 0, 1 or 2. Along x it is the axial displacement
    /// `u` of the beam axis: the fibre's share of the bending rotations is not included.
    Displacement(usize, f64),
    /// Slope `d/dx` of the point's displacement along axis 1 or 2 (none along x).
    Slope(usize, f64),
    /// Right-handed rotation of the section about axis 0 (the roll `phi`), 1 (`-psi`, the
    /// vertical bending rotation in slope sense) or 2 (`+theta`, the lateral one).
    Rotation(usize, f64),
    /// Rate of twist `d(phi)/dx` of the section.
    Twist(f64),
}

impl Span {
    /// Visit every mode n of the span with its coordinates and its shape values at the station
    /// where `shapes` were evaluated ([`ModeTerms`]): the one place that knows which
    /// coordinate each shape multiplies. The point map, the section motion and the point load
    /// are all built on it (this is inlined; no allocation, no division).
    #[inline(always)]
    pub fn for_each_mode(&self, shapes: &ModeShapes, mut visit: impl FnMut(&ModeTerms)) {
        for n in 1..=self.n_modes {
            visit(&self.mode_terms(shapes, n));
        }
    }

    /// Mode n (1-based) of [`Span::for_each_mode`].
    #[inline(always)]
    pub fn mode_terms(&self, shapes: &ModeShapes, n: usize) -> ModeTerms {
        let lateral = self.lateral_dof(n);
        let vertical = self.vertical_dof(n);
        let cn = shapes.cos[n - 1];
        ModeTerms {
            u: self.longitudinal_dof(n),
            v: lateral,
            w: vertical,
            phi: self.torsion_dof(n),
            rotations: (self.theory == Theory::Timoshenko).then_some((lateral + 1, vertical + 1)),
            sl: shapes.longitudinal[n - 1],
            sn: shapes.sin[n - 1],
            cn,
            kc: self.wavenumbers[n - 1] * cn,
        }
    }

    /// Visit every entry of the map from this span's coordinates to the motion of a point of
    /// the section at the station where `shapes` were evaluated: the point lies `y` to the
    /// left of the beam's symmetry plane and `h` above the shear-centre axis. `visit(k, e)`
    /// gets the local coordinate index `k` and the entry `e` (`docs/beam-model.md` section 7):
    ///
    /// ```text
    /// Displacement:  x: U_n L_n   y: (V_n - h Phi_n) S_n   z: (W_n + y Phi_n) S_n
    /// Slope:                      y: (V_n - h Phi_n) k C_n  z: (W_n + y Phi_n) k C_n
    /// Rotation:      x: Phi_n S_n  y: -Psi_n C_n (Euler -W_n k C_n)  z: Theta_n C_n (V_n k C_n)
    /// Twist:         Phi_n k C_n
    /// ```
    ///
    /// Built on [`Span::for_each_mode`]; the train's dense tire map uses it. Entries come mode
    /// by mode in a fixed order; a caller matching on the kind (this is inlined) pays only for
    /// the kinds it keeps.
    #[inline(always)]
    pub fn for_each_point_entry(
        &self,
        shapes: &ModeShapes,
        y: f64,
        h: f64,
        mut visit: impl FnMut(usize, PointEntry),
    ) {
        use PointEntry::{Displacement, Rotation, Slope, Twist};
        self.for_each_mode(shapes, |m| {
            let (sn, kc) = (m.sn, m.kc);
            visit(m.u, Displacement(0, m.sl));
            visit(m.v, Displacement(1, sn));
            visit(m.v, Slope(1, kc));
            visit(m.w, Displacement(2, sn));
            visit(m.w, Slope(2, kc));
            // The roll about the shear-centre axis moves the point by (0, -h, y) phi.
            visit(m.phi, Displacement(1, -h * sn));
            visit(m.phi, Displacement(2, y * sn));
            visit(m.phi, Slope(1, -h * kc));
            visit(m.phi, Slope(2, y * kc));
            visit(m.phi, Rotation(0, sn));
            visit(m.phi, Twist(kc));
            match m.rotations {
                Some((theta, psi)) => {
                    visit(theta, Rotation(2, m.cn));
                    visit(psi, Rotation(1, -m.cn));
                }
                None => {
                    visit(m.v, Rotation(2, kc));
                    visit(m.w, Rotation(1, -kc));
                }
            }
        });
    }

    /// Section motion at the station where `shapes` were evaluated (for this span): the point
    /// map of [`Span::for_each_point_entry`] on the shear-centre axis, summed mode by mode.
    #[inline]
    pub fn section_motion(&self, shapes: &ModeShapes, q: &[f64]) -> SectionMotion {
        self.section_motions(shapes, [q])[0]
    }

    /// [`Span::section_motion`] of several coordinate vectors at once (e.g. `q` and `q'`), in
    /// one pass over the modes: the coordinates are read block by block in their layout
    /// ([`Span::mode_terms`] names the same places), so the sums stay in registers.
    #[inline]
    pub fn section_motions<const K: usize>(
        &self,
        shapes: &ModeShapes,
        xs: [&[f64]; K],
    ) -> [SectionMotion; K] {
        let n = self.n_modes;
        let (vd, ld) = (self.vertical_dim(), self.lateral_dim());
        let timoshenko = self.theory == Theory::Timoshenko;
        let mut out = [SectionMotion::default(); K];
        for (m, x) in out.iter_mut().zip(xs) {
            let vertical = x[..n * vd].chunks_exact(vd);
            let lateral = x[n * vd..n * (vd + ld)].chunks_exact(ld);
            let longitudinal = &x[n * (vd + ld)..n * (vd + ld + 1)];
            let terms = shapes.sin[..n]
                .iter()
                .zip(&shapes.cos[..n])
                .zip(&shapes.longitudinal[..n])
                .zip(&self.wavenumbers);
            for ((((&sn, &cn), &sl), &k), ((wv, lat), &u)) in
                terms.zip(vertical.zip(lateral).zip(longitudinal))
            {
                let kc = k * cn;
                let (w, v, phi) = (wv[0], lat[0], lat[ld - 1]);
                m.u += sl * u;
                m.v += sn * v;
                m.w += sn * w;
                m.phi += sn * phi;
                m.v_slope += kc * v;
                m.w_slope += kc * w;
                m.phi_slope += kc * phi;
                // Slope sense: the rotation about y is -psi (Euler: -w').
                if timoshenko {
                    m.v_rotation += cn * lat[1];
                    m.w_rotation += cn * wv[1];
                } else {
                    m.v_rotation += kc * v;
                    m.w_rotation += kc * w;
                }
            }
        }
        out
    }

    /// Add the generalized forces of `load` (at the station of `shapes`) into `f`.
    ///
    /// This is the transpose of [`Span::section_motion`] (the same point map): the virtual
    /// work of the load equals `f . delta q`, so forces on the beam and motions read from it
    /// stay energy-consistent. The torque works on the roll, `moment_vertical` on `psi`
    /// (minus the rotation about y) and `moment_lateral` on `theta`.
    #[inline]
    pub fn add_point_load(&self, shapes: &ModeShapes, load: &PointLoad, f: &mut [f64]) {
        let n = self.n_modes;
        let (vd, ld) = (self.vertical_dim(), self.lateral_dim());
        let timoshenko = self.theory == Theory::Timoshenko;
        let (vertical, rest) = f[..n * (vd + ld + 1)].split_at_mut(n * vd);
        let (lateral, longitudinal) = rest.split_at_mut(n * ld);
        let terms = shapes.sin[..n]
            .iter()
            .zip(&shapes.cos[..n])
            .zip(&shapes.longitudinal[..n])
            .zip(&self.wavenumbers);
        for ((((&sn, &cn), &sl), &k), ((wv, lat), u)) in terms.zip(
            vertical
                .chunks_exact_mut(vd)
                .zip(lateral.chunks_exact_mut(ld))
                .zip(longitudinal.iter_mut()),
        ) {
            *u += load.fx * sl;
            lat[0] += load.fy * sn;
            wv[0] += load.fz * sn;
            lat[ld - 1] += load.torque * sn;
            if timoshenko {
                lat[1] += load.moment_lateral * cn;
                wv[1] += load.moment_vertical * cn;
            } else {
                let kc = k * cn;
                lat[0] += load.moment_lateral * kc;
                wv[0] += load.moment_vertical * kc;
            }
        }
    }
}

/// Mode n of a span at one station ([`Span::for_each_mode`]): the local indices of its
/// coordinates and its shape values.
#[derive(Debug, Clone, Copy)]
pub struct ModeTerms {
    /// `U_n`, `V_n`, `W_n`, `Phi_n`.
    pub u: usize,
    pub v: usize,
    pub w: usize,
    pub phi: usize,
    /// Timoshenko: the section rotations `(Theta_n, Psi_n)`; Euler: none (the slopes).
    pub rotations: Option<(usize, usize)>,
    /// `sin((2n - 1) pi x / (2 L))`, `sin(n pi x / L)`, `cos(n pi x / L)`, `k_n cos(n pi x / L)`.
    pub sl: f64,
    pub sn: f64,
    pub cn: f64,
    pub kc: f64,
}
