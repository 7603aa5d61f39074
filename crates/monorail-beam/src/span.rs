//! A simply supported span and its modal model.
//!
//! Generalized coordinates per mode n (k_n = n pi / L), see `docs/beam-model.md`:
//! - vertical block: Euler `[W_n]`, Timoshenko `[W_n, Psi_n]` with `w = W sin(kx)`,
//!   section rotation `psi = Psi cos(kx)` (slope sense: `psi = w'` without shear);
//! - lateral-torsion block: Euler `[V_n, Phi_n]`, Timoshenko `[V_n, Theta_n, Phi_n]`, with the
//!   shear-centre deflection `v = V sin(kx)`, rotation `theta = Theta cos(kx)`, roll
//!   `phi = Phi sin(kx)`; the shear-centre offset couples V and Phi through the mass matrix;
//! - longitudinal block `[U_n]`, `u = U sin((2n - 1) pi x / (2L))`.
//!
//! The blocks are independent, so the span's mass, damping and stiffness are block-diagonal
//! and the explicit integrator inverts the mass block by block.

use nalgebra::{DMatrix, SymmetricEigen};

use crate::error::{BeamError, Range};
use crate::modes::ModeShapes;
use crate::section::Section;

/// Beam theory of a span.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Theory {
    /// Shear deformation and rotary inertia (two spectra per bending plane).
    Timoshenko,
    /// Euler-Bernoulli: no shear deformation, no rotary inertia in bending.
    EulerBernoulli,
}

impl std::str::FromStr for Theory {
    type Err = BeamError;
    fn from_str(s: &str) -> Result<Self, BeamError> {
        match s {
            "timoshenko" => Ok(Self::Timoshenko),
            "euler" | "euler-bernoulli" | "euler_bernoulli" => Ok(Self::EulerBernoulli),
            other => Err(BeamError::invalid(
                "theory",
                "one of \"timoshenko\", \"euler\"",
                format!("{other:?}"),
            )),
        }
    }
}

/// Direction of motion of a span.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    Vertical,
    Lateral,
    Torsion,
    Longitudinal,
}

impl std::str::FromStr for Direction {
    type Err = BeamError;
    fn from_str(s: &str) -> Result<Self, BeamError> {
        match s {
            "vertical" => Ok(Self::Vertical),
            "lateral" => Ok(Self::Lateral),
            "torsion" => Ok(Self::Torsion),
            "longitudinal" => Ok(Self::Longitudinal),
            other => Err(BeamError::invalid(
                "direction",
                "one of \"vertical\", \"lateral\", \"torsion\", \"longitudinal\"",
                format!("{other:?}"),
            )),
        }
    }
}

/// Which root of a block's frequency equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spectrum {
    /// The flexural (lower) root; the only one for Euler beams, torsion and longitudinal.
    Bending,
    /// The Timoshenko shear (upper) root of a bending plane.
    Shear,
}

impl std::str::FromStr for Spectrum {
    type Err = BeamError;
    fn from_str(s: &str) -> Result<Self, BeamError> {
        match s {
            "bending" => Ok(Self::Bending),
            "shear" => Ok(Self::Shear),
            other => Err(BeamError::invalid(
                "spectrum",
                "one of \"bending\", \"shear\"",
                format!("{other:?}"),
            )),
        }
    }
}

/// What a block eigenmode is, by where its kinetic energy lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModeKind {
    VerticalBending,
    VerticalShear,
    LateralBending,
    LateralShear,
    Torsion,
    Longitudinal,
}

/// One natural mode of a span: mode number n, kind, circular frequency (rad/s), damping ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NaturalMode {
    pub n: usize,
    pub kind: ModeKind,
    pub omega: f64,
    pub damping_ratio: f64,
}

/// A small dense block (dimension 1 to 3) of the span's modal matrices, row-major.
#[derive(Debug, Clone, Copy)]
struct Block {
    offset: usize,
    dim: usize,
    mass: [f64; 9],
    mass_inverse: [f64; 9],
    damping: [f64; 9],
    stiffness: [f64; 9],
}

impl Block {
    /// `f = -K q - C q_dot` on this block's coordinates, `D` its dimension.
    #[inline(always)]
    fn internal_force<const D: usize>(&self, q: &[f64], q_dot: &[f64], f: &mut [f64]) {
        let o = self.offset;
        let (q, v) = (&q[o..o + D], &q_dot[o..o + D]);
        for (i, fi) in f[o..o + D].iter_mut().enumerate() {
            let (k, c) = (
                &self.stiffness[i * D..i * D + D],
                &self.damping[i * D..i * D + D],
            );
            *fi = -(0..D).map(|j| k[j] * q[j] + c[j] * v[j]).sum::<f64>();
        }
    }

    /// `x <- A x` on this block's coordinates for one of its `D x D` matrices `a`.
    #[inline(always)]
    fn times<const D: usize>(&self, a: &[f64; 9], x: &mut [f64]) {
        let x = &mut x[self.offset..self.offset + D];
        let y: [f64; D] = std::array::from_fn(|i| (0..D).map(|j| a[i * D + j] * x[j]).sum());
        x.copy_from_slice(&y);
    }
}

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

/// A simply supported straight span with its modal matrices.
#[derive(Debug, Clone)]
pub struct Span {
    length: f64,
    section: Section,
    theory: Theory,
    n_modes: usize,
    blocks: Vec<Block>,
    modes: Vec<NaturalMode>,
    n_dof: usize,
    /// `k_n = n pi / L` for n = 1..N, so the point map divides nothing per call.
    wavenumbers: Vec<f64>,
    /// Vertical modal flexibility `1/K_n` of each mode n (`1/(E I k^4)`, plus `1/(kappa G A
    /// k^2)` for Timoshenko), for the quasi-static deflection.
    static_flexibility: Vec<f64>,
}

/// Span length (m): from 10 cm (a laboratory model) to 1 km, above every simply supported
/// span (the longest are ~300 m).
pub const LENGTH_M: Range = Range::closed(0.1, 1000.0, "m");

impl Span {
    /// Largest number of modes per direction accepted.
    pub const MAX_MODES: usize = 200;

    /// Build the modal model: `length` in [`LENGTH_M`], `1 <= n_modes <= MAX_MODES`.
    pub fn new(
        length: f64,
        section: Section,
        theory: Theory,
        n_modes: usize,
    ) -> Result<Self, BeamError> {
        let length = LENGTH_M.check("length", length)?;
        if n_modes == 0 || n_modes > Self::MAX_MODES {
            return Err(BeamError::invalid(
                "n_modes",
                &format!("an integer in [1, {}]", Self::MAX_MODES),
                n_modes,
            ));
        }
        let mut span = Self {
            length,
            section,
            theory,
            n_modes,
            blocks: Vec::with_capacity(3 * n_modes),
            modes: Vec::with_capacity(6 * n_modes),
            n_dof: 0,
            wavenumbers: Vec::new(),
            static_flexibility: Vec::new(),
        };
        span.wavenumbers = (1..=n_modes).map(|n| span.wavenumber(n)).collect();
        let ei = section.youngs_modulus * section.inertia_vertical;
        let kga = section.shear_rigidity();
        span.static_flexibility = span
            .wavenumbers
            .iter()
            .map(|&k| {
                let mut flex = 1.0 / (ei * k.powi(4));
                if theory == Theory::Timoshenko {
                    flex += 1.0 / (kga * k * k);
                }
                flex
            })
            .collect();
        span.build_blocks();
        Ok(span)
    }

    pub fn length(&self) -> f64 {
        self.length
    }
    pub fn section(&self) -> &Section {
        &self.section
    }
    pub fn theory(&self) -> Theory {
        self.theory
    }
    pub fn n_modes(&self) -> usize {
        self.n_modes
    }
    /// Number of generalized coordinates of the span.
    pub fn n_dof(&self) -> usize {
        self.n_dof
    }
    /// Every block eigenmode, in block order.
    pub fn natural_modes(&self) -> &[NaturalMode] {
        &self.modes
    }

    /// Wavenumber of bending/torsion mode n (1-based), `n pi / L`.
    #[inline]
    pub fn wavenumber(&self, n: usize) -> f64 {
        n as f64 * std::f64::consts::PI / self.length
    }

    fn vertical_dim(&self) -> usize {
        match self.theory {
            Theory::Timoshenko => 2,
            Theory::EulerBernoulli => 1,
        }
    }
    fn lateral_dim(&self) -> usize {
        self.vertical_dim() + 1
    }

    /// Index of `W_n` (n 1-based).
    #[inline]
    pub fn vertical_dof(&self, n: usize) -> usize {
        (n - 1) * self.vertical_dim()
    }
    /// Index of `Psi_n`, Timoshenko only.
    #[inline]
    pub fn vertical_rotation_dof(&self, n: usize) -> Option<usize> {
        (self.theory == Theory::Timoshenko).then(|| self.vertical_dof(n) + 1)
    }
    /// Index of `V_n`.
    #[inline]
    pub fn lateral_dof(&self, n: usize) -> usize {
        self.n_modes * self.vertical_dim() + (n - 1) * self.lateral_dim()
    }
    /// Index of `Theta_n`, Timoshenko only.
    #[inline]
    pub fn lateral_rotation_dof(&self, n: usize) -> Option<usize> {
        (self.theory == Theory::Timoshenko).then(|| self.lateral_dof(n) + 1)
    }
    /// Index of `Phi_n`.
    #[inline]
    pub fn torsion_dof(&self, n: usize) -> usize {
        self.lateral_dof(n) + self.lateral_dim() - 1
    }
    /// Index of `U_n`.
    #[inline]
    pub fn longitudinal_dof(&self, n: usize) -> usize {
        self.n_modes * (self.vertical_dim() + self.lateral_dim()) + (n - 1)
    }

    /// What span coordinate `i` is, e.g. `"vertical deflection mode 3"`.
    pub fn dof_label(&self, i: usize) -> String {
        let (vd, ld, n) = (self.vertical_dim(), self.lateral_dim(), self.n_modes);
        if i < n * vd {
            let what = if i.is_multiple_of(vd) {
                "deflection"
            } else {
                "rotation"
            };
            format!("vertical {what} mode {}", i / vd + 1)
        } else if i < n * (vd + ld) {
            let j = i - n * vd;
            let what = match j % ld {
                0 => "lateral deflection",
                r if r == ld - 1 => "torsion",
                _ => "lateral rotation",
            };
            format!("{what} mode {}", j / ld + 1)
        } else if i < self.n_dof {
            format!("longitudinal mode {}", i - n * (vd + ld) + 1)
        } else {
            format!("dof {i} (outside the span)")
        }
    }

    fn build_blocks(&mut self) {
        let s = self.section;
        let half = 0.5 * self.length;
        let (ea, rho) = (s.youngs_modulus * s.area, s.density);
        let kga = s.shear_rigidity();
        let e = s.shear_centre_offset;
        let timo = self.theory == Theory::Timoshenko;
        for n in 1..=self.n_modes {
            let k = self.wavenumber(n);
            let offset = self.vertical_dof(n);
            let (m, kk) = if timo {
                (
                    vec![rho * s.area, 0.0, 0.0, rho * s.inertia_vertical],
                    vec![
                        kga * k * k,
                        -kga * k,
                        -kga * k,
                        s.youngs_modulus * s.inertia_vertical * k * k + kga,
                    ],
                )
            } else {
                (
                    vec![rho * s.area],
                    vec![s.youngs_modulus * s.inertia_vertical * k.powi(4)],
                )
            };
            self.push_block(n, offset, half, m, kk, true);
        }
        for n in 1..=self.n_modes {
            let k = self.wavenumber(n);
            let offset = self.lateral_dof(n);
            let m_tors =
                rho * (s.polar_inertia + s.area * e * e) + rho * s.warping_constant * k * k;
            let k_tors = s.shear_modulus * s.torsion_constant * k * k
                + s.youngs_modulus * s.warping_constant * k.powi(4);
            let mc = -rho * s.area * e;
            let (m, kk) = if timo {
                (
                    vec![
                        rho * s.area,
                        0.0,
                        mc,
                        0.0,
                        rho * s.inertia_lateral,
                        0.0,
                        mc,
                        0.0,
                        m_tors,
                    ],
                    vec![
                        kga * k * k,
                        -kga * k,
                        0.0,
                        -kga * k,
                        s.youngs_modulus * s.inertia_lateral * k * k + kga,
                        0.0,
                        0.0,
                        0.0,
                        k_tors,
                    ],
                )
            } else {
                (
                    vec![rho * s.area, mc, mc, m_tors],
                    vec![
                        s.youngs_modulus * s.inertia_lateral * k.powi(4),
                        0.0,
                        0.0,
                        k_tors,
                    ],
                )
            };
            self.push_block(n, offset, half, m, kk, false);
        }
        for n in 1..=self.n_modes {
            let kl = (2 * n - 1) as f64 * std::f64::consts::PI / (2.0 * self.length);
            let offset = self.longitudinal_dof(n);
            let mut block = self.make_block(offset, half, vec![rho * s.area], vec![ea * kl * kl]);
            let (omega, _) = modal_damping(&mut block, s.damping_ratio);
            self.modes.push(NaturalMode {
                n,
                kind: ModeKind::Longitudinal,
                omega: omega[0],
                damping_ratio: s.damping_ratio,
            });
            self.blocks.push(block);
        }
        self.n_dof = self.longitudinal_dof(self.n_modes) + 1;
    }

    fn make_block(&self, offset: usize, half: f64, m: Vec<f64>, k: Vec<f64>) -> Block {
        let dim = (m.len() as f64).sqrt() as usize;
        let mut block = Block {
            offset,
            dim,
            mass: [0.0; 9],
            mass_inverse: [0.0; 9],
            damping: [0.0; 9],
            stiffness: [0.0; 9],
        };
        for i in 0..dim * dim {
            block.mass[i] = half * m[i];
            block.stiffness[i] = half * k[i];
        }
        let inv = DMatrix::from_row_slice(dim, dim, &block.mass[..dim * dim])
            .try_inverse()
            .expect("a block mass matrix of positive section properties is positive definite");
        for i in 0..dim {
            for j in 0..dim {
                block.mass_inverse[i * dim + j] = inv[(i, j)];
            }
        }
        block
    }

    /// Add a bending (vertical, or lateral-torsion) block and label its eigenmodes.
    fn push_block(
        &mut self,
        n: usize,
        offset: usize,
        half: f64,
        m: Vec<f64>,
        k: Vec<f64>,
        vertical: bool,
    ) {
        let mut block = self.make_block(offset, half, m, k);
        let (omega, shapes) = modal_damping(&mut block, self.section.damping_ratio);
        let dim = block.dim;
        // Mass-scaled participation of each coordinate, to label the eigenmodes.
        let share = |mode: usize, coord: usize| {
            let x = shapes[(coord, mode)];
            x * x * block.mass[coord * dim + coord]
        };
        let mut kinds = vec![ModeKind::VerticalBending; dim];
        if vertical {
            if dim == 2 {
                kinds[1] = ModeKind::VerticalShear; // ascending order: shear root is upper
            }
        } else {
            let torsion = (0..dim)
                .max_by(|&a, &b| {
                    let fa = share(a, dim - 1) / (0..dim).map(|c| share(a, c)).sum::<f64>();
                    let fb = share(b, dim - 1) / (0..dim).map(|c| share(b, c)).sum::<f64>();
                    fa.total_cmp(&fb)
                })
                .unwrap_or(0);
            let mut bending_seen = false;
            for (mode, kind) in kinds.iter_mut().enumerate() {
                *kind = if mode == torsion {
                    ModeKind::Torsion
                } else if !bending_seen {
                    bending_seen = true;
                    ModeKind::LateralBending
                } else {
                    ModeKind::LateralShear
                };
            }
        }
        for (mode, kind) in kinds.into_iter().enumerate() {
            self.modes.push(NaturalMode {
                n,
                kind,
                omega: omega[mode],
                damping_ratio: self.section.damping_ratio,
            });
        }
        self.blocks.push(block);
    }

    /// Natural frequencies (Hz), ascending, of one direction and spectrum.
    ///
    /// Euler beams, torsion and longitudinal motion have only the bending spectrum.
    pub fn frequencies(
        &self,
        direction: Direction,
        spectrum: Spectrum,
    ) -> Result<Vec<f64>, BeamError> {
        let kind = match (direction, spectrum) {
            (Direction::Vertical, Spectrum::Bending) => ModeKind::VerticalBending,
            (Direction::Lateral, Spectrum::Bending) => ModeKind::LateralBending,
            (Direction::Vertical, Spectrum::Shear) if self.theory == Theory::Timoshenko => {
                ModeKind::VerticalShear
            }
            (Direction::Lateral, Spectrum::Shear) if self.theory == Theory::Timoshenko => {
                ModeKind::LateralShear
            }
            (Direction::Torsion, Spectrum::Bending) => ModeKind::Torsion,
            (Direction::Longitudinal, Spectrum::Bending) => ModeKind::Longitudinal,
            _ => {
                return Err(BeamError::invalid(
                    "spectrum",
                    "\"bending\" for Euler beams, torsion and longitudinal motion \
                     (\"shear\" exists only for Timoshenko bending)",
                    "\"shear\"",
                ));
            }
        };
        let mut f: Vec<f64> = self
            .modes
            .iter()
            .filter(|m| m.kind == kind)
            .map(|m| m.omega / (2.0 * std::f64::consts::PI))
            .collect();
        f.sort_by(f64::total_cmp);
        Ok(f)
    }

    /// Quasi-static vertical deflection (m, along the load) at `x_obs` under a vertical force
    /// `p` (N) at `x_load`, from the modes kept: `sum_n (2/L) sin(k x_load) sin(k x_obs) p /
    /// K_n` with the modal flexibility `1/K_n = 1/(E I k^4)` (+ `1/(kappa G A k^2)` for
    /// Timoshenko). The reference of dynamic amplification: the same truncation as the run.
    pub fn static_vertical_deflection(&self, x_load: f64, p: f64, x_obs: f64) -> f64 {
        let l = self.length();
        // sin(n theta) for both stations by the Chebyshev recurrence (modes.rs): two sin/cos
        // pairs for all N modes, no allocation.
        let (ta, tb) = (
            std::f64::consts::PI * x_load / l,
            std::f64::consts::PI * x_obs / l,
        );
        let (sa1, ca1) = ta.sin_cos();
        let (sb1, cb1) = tb.sin_cos();
        let (mut sa, mut sa_prev, mut sb, mut sb_prev) = (sa1, 0.0, sb1, 0.0);
        let mut w = 0.0;
        for &flex in &self.static_flexibility {
            w += flex * sa * sb;
            (sa, sa_prev) = (2.0 * ca1 * sa - sa_prev, sa);
            (sb, sb_prev) = (2.0 * cb1 * sb - sb_prev, sb);
        }
        2.0 / l * p * w
    }

    /// [`Span::static_vertical_deflection`] observed at mid-span, where `sin(k_n L/2)` is 1, 0,
    /// -1, 0, ... exactly: only the odd modes count, and one sine per load is needed (it is
    /// evaluated for every running tire at every recorded sample).
    pub fn static_midspan_deflection(&self, x_load: f64, p: f64) -> f64 {
        let l = self.length();
        let (s1, c1) = (std::f64::consts::PI * x_load / l).sin_cos();
        let (mut sa, mut sa_prev) = (s1, 0.0);
        let mut w = 0.0;
        for (n, &flex) in self.static_flexibility.iter().enumerate() {
            // Mode n + 1: sin((n + 1) pi / 2) = +1, 0, -1, 0 for n = 0, 1, 2, 3 (mod 4).
            match n % 4 {
                0 => w += flex * sa,
                2 => w -= flex * sa,
                _ => {}
            }
            (sa, sa_prev) = (2.0 * c1 * sa - sa_prev, sa);
        }
        2.0 / l * p * w
    }

    /// Highest circular frequency of the span (rad/s) and its damping ratio.
    pub fn highest_mode(&self) -> (f64, f64) {
        self.modes
            .iter()
            .map(|m| (m.omega, m.damping_ratio))
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap_or((0.0, 0.0))
    }

    /// Visit every block of the span's modal matrices as `(offset, dim, mass, damping,
    /// stiffness)`, each matrix `dim x dim` row-major, in ascending order of offset. The
    /// blocks are independent and their damping is modal: an integrator may advance each
    /// exactly.
    pub fn for_each_block(&self, mut visit: impl FnMut(usize, usize, &[f64], &[f64], &[f64])) {
        let mut blocks: Vec<&Block> = self.blocks.iter().collect();
        blocks.sort_by_key(|b| b.offset);
        for b in blocks {
            let n = b.dim * b.dim;
            visit(
                b.offset,
                b.dim,
                &b.mass[..n],
                &b.damping[..n],
                &b.stiffness[..n],
            );
        }
    }

    /// `f = -K q - C q_dot` for this span's coordinates (overwrites `f`).
    #[inline]
    pub fn internal_force(&self, q: &[f64], q_dot: &[f64], f: &mut [f64]) {
        for b in &self.blocks {
            match b.dim {
                1 => b.internal_force::<1>(q, q_dot, f),
                2 => b.internal_force::<2>(q, q_dot, f),
                _ => b.internal_force::<3>(q, q_dot, f),
            }
        }
    }

    /// `rhs <- M^{-1} rhs`, block by block.
    #[inline]
    pub fn solve_mass(&self, rhs: &mut [f64]) {
        for b in &self.blocks {
            match b.dim {
                1 => b.times::<1>(&b.mass_inverse, rhs),
                2 => b.times::<2>(&b.mass_inverse, rhs),
                _ => b.times::<3>(&b.mass_inverse, rhs),
            }
        }
    }

    /// `out = M x` for this span's coordinates.
    #[inline]
    pub fn mass_times(&self, x: &[f64], out: &mut [f64]) {
        out[..self.n_dof].copy_from_slice(&x[..self.n_dof]);
        for b in &self.blocks {
            match b.dim {
                1 => b.times::<1>(&b.mass, out),
                2 => b.times::<2>(&b.mass, out),
                _ => b.times::<3>(&b.mass, out),
            }
        }
    }

    /// Kinetic plus elastic energy `q_dot' M q_dot / 2 + q' K q / 2` (J).
    pub fn energy(&self, q: &[f64], q_dot: &[f64]) -> f64 {
        let mut e = 0.0;
        for b in &self.blocks {
            let d = b.dim;
            for i in 0..d {
                for j in 0..d {
                    e += 0.5 * b.mass[i * d + j] * q_dot[b.offset + i] * q_dot[b.offset + j];
                    e += 0.5 * b.stiffness[i * d + j] * q[b.offset + i] * q[b.offset + j];
                }
            }
        }
        e
    }

    /// Visit every entry of `cm M + cc C + ck K`, as `(row, col, value)` with rows and columns
    /// shifted by `offset` (the span's place in a larger system).
    pub fn for_each_matrix_entry(
        &self,
        offset: usize,
        cm: f64,
        cc: f64,
        ck: f64,
        mut visit: impl FnMut(usize, usize, f64),
    ) {
        for b in &self.blocks {
            let d = b.dim;
            for i in 0..d {
                for j in 0..d {
                    let v = cm * b.mass[i * d + j]
                        + cc * b.damping[i * d + j]
                        + ck * b.stiffness[i * d + j];
                    visit(offset + b.offset + i, offset + b.offset + j, v);
                }
            }
        }
    }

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

/// Undamped eigenpairs of a block (ascending, mass-normalised) and its modal damping matrix
/// `C = M Phi diag(2 xi omega) Phi' M`, which gives every block mode the ratio `xi` exactly.
fn modal_damping(block: &mut Block, xi: f64) -> (Vec<f64>, DMatrix<f64>) {
    let d = block.dim;
    let m = DMatrix::from_row_slice(d, d, &block.mass[..d * d]);
    let k = DMatrix::from_row_slice(d, d, &block.stiffness[..d * d]);
    let l = m
        .clone()
        .cholesky()
        .expect("block mass is positive definite")
        .l();
    let l_inv = l
        .clone()
        .try_inverse()
        .expect("Cholesky factor is invertible");
    let a = &l_inv * &k * l_inv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..d).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let omega: Vec<f64> = order
        .iter()
        .map(|&i| eig.eigenvalues[i].max(0.0).sqrt())
        .collect();
    let y = DMatrix::from_fn(d, d, |r, c| eig.eigenvectors[(r, order[c])]);
    let phi = l_inv.transpose() * y; // Phi' M Phi = I
    let mphi = &m * &phi;
    let c = &mphi
        * DMatrix::from_diagonal(&nalgebra::DVector::from_fn(d, |i, _| 2.0 * xi * omega[i]))
        * mphi.transpose();
    for i in 0..d {
        for j in 0..d {
            block.damping[i * d + j] = 0.5 * (c[(i, j)] + c[(j, i)]);
        }
    }
    (omega, phi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Section;

    #[test]
    fn the_span_length_is_held_to_its_range_by_name() {
        let s = Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02).unwrap();
        let span = |l: f64| Span::new(l, s, Theory::EulerBernoulli, 1);
        assert!(span(0.1).is_ok() && span(1000.0).is_ok());
        for bad in [0.1 * (1.0 - 1e-12), 1000.0 * (1.0 + 1e-12), 0.0, f64::NAN] {
            let e = span(bad).unwrap_err().to_string();
            assert!(
                e.starts_with("length: must be finite and > 0, in [0.1, 1000] (m), got "),
                "{e}"
            );
        }
        let e = Span::new(22.0, s, Theory::EulerBernoulli, Span::MAX_MODES + 1).unwrap_err();
        assert_eq!(
            e.to_string(),
            "n_modes: must be an integer in [1, 200], got 201"
        );
    }

    #[test]
    fn static_deflection_converges_to_the_closed_form() {
        // Euler, P at a from the left end, observed at x >= a:
        // w = P a (L - x) (2 L x - x^2 - a^2) / (6 E I L); with 200 modes the series' error
        // (terms decay as n^-4) is below 1e-7 relative. Timoshenko adds the shear deflection
        // P a b / (kappa G A L) under the load.
        let s = Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02).unwrap();
        let (l, a, p) = (22.0, 8.0, 1e5);
        let ei = s.youngs_modulus * s.inertia_vertical;
        let euler = Span::new(l, s, Theory::EulerBernoulli, 200).unwrap();
        let (x, b) = (11.0, l - a);
        let closed = p * a * (l - x) * (2.0 * l * x - x * x - a * a) / (6.0 * ei * l);
        let got = euler.static_vertical_deflection(a, p, x);
        assert!((got / closed - 1.0).abs() < 1e-7, "{got} vs {closed}");
        let tim = Span::new(l, s, Theory::Timoshenko, 200).unwrap();
        let under =
            tim.static_vertical_deflection(a, p, a) - euler.static_vertical_deflection(a, p, a);
        let shear = p * a * b / (s.shear_rigidity() * l);
        // The shear part's series decays as n^-2 (a kink under the load): its tail beyond N
        // modes is about 1/(2N) against a sum of pi^2 a b / (2 L^2), 2.2e-3 for N = 200.
        assert!((under / shear - 1.0).abs() < 3e-3, "{under} vs {shear}");
    }

    #[test]
    fn midspan_static_deflection_is_the_closed_form_of_a_point_load() {
        // Euler, P at a <= L/2: w(L/2) = P a (3 L^2 - 4 a^2) / (48 E I); the series' terms
        // decay as n^-4, so with 200 modes its error is below 1e-7 relative.
        let s = Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02).unwrap();
        let (l, p) = (22.0, 1e5);
        let ei = s.youngs_modulus * s.inertia_vertical;
        let euler = Span::new(l, s, Theory::EulerBernoulli, 200).unwrap();
        for a in [1.3, 5.0, 8.0, 11.0] {
            let closed = p * a * (3.0 * l * l - 4.0 * a * a) / (48.0 * ei);
            let got = euler.static_midspan_deflection(a, p);
            assert!((got / closed - 1.0).abs() < 1e-7, "{a}: {got} vs {closed}");
            // Symmetric: the load at L - a deflects the middle as much.
            let mirror = euler.static_midspan_deflection(l - a, p);
            assert!(
                (mirror / closed - 1.0).abs() < 1e-7,
                "{a}: {mirror} vs {closed}"
            );
        }
    }

    #[test]
    fn midspan_static_deflection_is_the_general_one_at_half_the_span() {
        // Same series, the observation's sines known exactly (the general form's recurrence
        // from sin_cos(pi / 2) carries 1e-16 where they vanish): agreement to round-off.
        let s = Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02).unwrap();
        for theory in [Theory::Timoshenko, Theory::EulerBernoulli] {
            let span = Span::new(22.0, s, theory, 40).unwrap();
            for a in [0.0, 1.3, 8.0, 11.0, 17.5, 22.0] {
                let mid = span.static_midspan_deflection(a, 1e5);
                let general = span.static_vertical_deflection(a, 1e5, 11.0);
                let scale = span.static_vertical_deflection(11.0, 1e5, 11.0);
                assert!(
                    (mid - general).abs() < 1e-12 * scale,
                    "{theory:?} {a}: {mid} {general}"
                );
            }
        }
    }

    #[test]
    fn load_projection_is_the_transpose_of_the_section_motion_map() {
        // Energy consistency: the virtual work of a point load on a virtual motion q equals
        // f(load) . q for every q, which holds exactly when the projection is the transpose
        // of the motion map. Checked on pseudo-random q for both theories (1e-12 relative:
        // sums of ~100 products in double precision).
        let base = Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02).unwrap();
        for theory in [Theory::Timoshenko, Theory::EulerBernoulli] {
            let span = Span::new(22.0, base, theory, 7).unwrap();
            let mut shapes = ModeShapes::new(7);
            shapes.evaluate(22.0, 6.3);
            let q: Vec<f64> = (0..span.n_dof())
                .map(|i| ((i * 7919 % 101) as f64 / 50.0) - 1.0)
                .collect();
            let load = PointLoad {
                fx: 1.3,
                fy: -2.1,
                fz: 0.7,
                torque: 0.4,
                moment_vertical: -0.9,
                moment_lateral: 1.7,
            };
            let mut f = vec![0.0; span.n_dof()];
            span.add_point_load(&shapes, &load, &mut f);
            let work_modal: f64 = f.iter().zip(&q).map(|(a, b)| a * b).sum();
            let m = span.section_motion(&shapes, &q);
            let work_physical = load.fx * m.u
                + load.fy * m.v
                + load.fz * m.w
                + load.torque * m.phi
                + load.moment_vertical * m.w_rotation
                + load.moment_lateral * m.v_rotation;
            assert!((work_modal - work_physical).abs() < 1e-12 * work_physical.abs().max(1.0));
        }
    }

    /// The point map evaluated independently: shapes from libm, the coordinate layout written
    /// out (vertical blocks, lateral-torsion blocks, longitudinal), the section translated by
    /// `(u, v, w)` and rolled by `phi` about the shear-centre axis, which moves the point
    /// `(0, y, h)` by `phi e_x x (0, y, h) = (0, -h phi, y phi)`. Returns the point's
    /// displacement, its slopes `d/dx` (x entry unused), the section's right-handed rotation
    /// `(phi, -psi, theta)` and the twist `phi'`.
    fn closed_form_point_motion(
        theory: Theory,
        n_modes: usize,
        length: f64,
        x: f64,
        y: f64,
        h: f64,
        q: &[f64],
    ) -> ([f64; 3], [f64; 3], [f64; 3], f64) {
        let timo = theory == Theory::Timoshenko;
        let (vd, ld) = if timo { (2, 3) } else { (1, 2) };
        let (mut u, mut v, mut w, mut phi, mut psi, mut theta) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let (mut dv, mut dw, mut dphi) = (0.0, 0.0, 0.0);
        for j in 0..n_modes {
            let k = (j + 1) as f64 * std::f64::consts::PI / length;
            let kl = (2 * j + 1) as f64 * std::f64::consts::PI / (2.0 * length);
            let (s, c, sl) = ((k * x).sin(), (k * x).cos(), (kl * x).sin());
            let wn = q[j * vd];
            let lat = n_modes * vd + j * ld;
            let (vn, pn) = (q[lat], q[lat + ld - 1]);
            let un = q[n_modes * (vd + ld) + j];
            u += un * sl;
            v += vn * s;
            w += wn * s;
            phi += pn * s;
            dv += vn * k * c;
            dw += wn * k * c;
            dphi += pn * k * c;
            if timo {
                psi += q[j * vd + 1] * c;
                theta += q[lat + 1] * c;
            } else {
                psi += wn * k * c;
                theta += vn * k * c;
            }
        }
        (
            [u, v - h * phi, w + y * phi],
            [0.0, dv - h * dphi, dw + y * dphi],
            [phi, -psi, theta],
            dphi,
        )
    }

    #[test]
    fn point_map_matches_the_closed_form_and_its_transpose_is_the_point_load() {
        // Reference: `closed_form_point_motion`, written without the map or the Chebyshev
        // recurrence. Tolerance 1e-12 relative: the recurrence's rounding at 9 modes is about
        // 1e-15 (docs/beam-model.md section 8), the sums have ~50 terms of order 1.
        let base = Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02).unwrap();
        let (length, n_modes) = (22.0, 9);
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut random = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for theory in [Theory::Timoshenko, Theory::EulerBernoulli] {
            let span = Span::new(length, base, theory, n_modes).unwrap();
            let mut shapes = ModeShapes::new(n_modes);
            for (x, y, h) in [
                (6.3, 0.22, 0.75),
                (11.0, -0.425, -0.25),
                (17.9, 0.425, 0.45),
            ] {
                shapes.evaluate(length, x);
                let q: Vec<f64> = (0..span.n_dof()).map(|_| random()).collect();
                let (mut disp, mut slope, mut rot, mut twist) = ([0.0; 3], [0.0; 3], [0.0; 3], 0.0);
                span.for_each_point_entry(&shapes, y, h, |k, e| match e {
                    PointEntry::Displacement(d, v) => disp[d] += v * q[k],
                    PointEntry::Slope(d, v) => slope[d] += v * q[k],
                    PointEntry::Rotation(d, v) => rot[d] += v * q[k],
                    PointEntry::Twist(v) => twist += v * q[k],
                });
                let (d0, s0, r0, t0) =
                    closed_form_point_motion(theory, n_modes, length, x, y, h, &q);
                let close = |a: f64, b: f64| (a - b).abs() < 1e-12 * b.abs().max(1.0);
                for d in 0..3 {
                    assert!(close(disp[d], d0[d]), "{theory:?} displacement {d}");
                    assert!(close(slope[d], s0[d]), "{theory:?} slope {d}");
                    assert!(close(rot[d], r0[d]), "{theory:?} rotation {d}");
                }
                assert!(close(twist, t0), "{theory:?} twist");

                // Transpose: a force F at the point and a moment vector M on the section,
                // moved to the axes as docs/beam-model.md section 7 says (torque about the
                // shear centre y Fz - h Fy + Mx; slope-sense moments -My, +Mz; the axial
                // fibre terms of Fx are not part of the point map). Its generalized force
                // from `add_point_load` must do the work F . u + M . omega of the closed form
                // on every q, and equal the point map's transpose entry by entry.
                let (force, moment) = (
                    [random(), random(), random()],
                    [random(), random(), random()],
                );
                let load = PointLoad {
                    fx: force[0],
                    fy: force[1],
                    fz: force[2],
                    torque: moment[0] + y * force[2] - h * force[1],
                    moment_vertical: -moment[1],
                    moment_lateral: moment[2],
                };
                let mut f = vec![0.0; span.n_dof()];
                span.add_point_load(&shapes, &load, &mut f);
                let mut f_map = vec![0.0; span.n_dof()];
                span.for_each_point_entry(&shapes, y, h, |k, e| match e {
                    PointEntry::Displacement(d, v) => f_map[k] += force[d] * v,
                    PointEntry::Rotation(d, v) => f_map[k] += moment[d] * v,
                    _ => {}
                });
                for (a, b) in f.iter().zip(&f_map) {
                    assert!((a - b).abs() < 1e-12, "{theory:?}: {a} vs {b}");
                }
                let work_modal: f64 = f.iter().zip(&q).map(|(a, b)| a * b).sum();
                let work_physical: f64 = (0..3).map(|d| force[d] * d0[d] + moment[d] * r0[d]).sum();
                assert!(
                    close(work_modal, work_physical),
                    "{theory:?}: {work_modal} vs {work_physical}"
                );
            }
        }
    }

    #[test]
    fn the_point_motion_and_load_of_the_section_are_the_point_map_summed() {
        // SectionMotion::at_point and PointLoad::add_force_at_point against the point map at
        // (y, h) applied entry by entry: the same sums in another order, so equal to rounding
        // (1e-12 relative to the terms' scale).
        let base = Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02).unwrap();
        for theory in [Theory::Timoshenko, Theory::EulerBernoulli] {
            let span = Span::new(22.0, base, theory, 7).unwrap();
            let q: Vec<f64> = (0..span.n_dof()).map(|k| (k as f64 * 0.37).sin()).collect();
            let mut shapes = ModeShapes::new(7);
            shapes.evaluate(22.0, 6.3);
            let (y, h) = (-0.42, 1.1);
            let (mut disp, mut slope) = ([0.0; 3], [0.0; 3]);
            span.for_each_point_entry(&shapes, y, h, |k, e| match e {
                PointEntry::Displacement(d, v) => disp[d] += v * q[k],
                PointEntry::Slope(d, v) => slope[d] += v * q[k],
                _ => {}
            });
            let (d2, s2) = span.section_motion(&shapes, &q).at_point(y, h);
            for d in 0..3 {
                assert!((disp[d] - d2[d]).abs() < 1e-12, "{theory:?} disp {d}");
                assert!((slope[d] - s2[d]).abs() < 1e-12, "{theory:?} slope {d}");
            }
            // Every field of the section motion (rotations and twist too) on the axis.
            let mut m = SectionMotion::default();
            span.for_each_point_entry(&shapes, 0.0, 0.0, |k, e| match e {
                PointEntry::Displacement(0, v) => m.u += v * q[k],
                PointEntry::Displacement(1, v) => m.v += v * q[k],
                PointEntry::Displacement(_, v) => m.w += v * q[k],
                PointEntry::Slope(1, v) => m.v_slope += v * q[k],
                PointEntry::Slope(_, v) => m.w_slope += v * q[k],
                PointEntry::Rotation(0, v) => m.phi += v * q[k],
                PointEntry::Rotation(1, v) => m.w_rotation -= v * q[k],
                PointEntry::Rotation(_, v) => m.v_rotation += v * q[k],
                PointEntry::Twist(v) => m.phi_slope += v * q[k],
            });
            let fast = span.section_motion(&shapes, &q);
            let pairs = [
                (m.u, fast.u),
                (m.v, fast.v),
                (m.w, fast.w),
                (m.phi, fast.phi),
                (m.phi_slope, fast.phi_slope),
                (m.v_slope, fast.v_slope),
                (m.w_slope, fast.w_slope),
                (m.v_rotation, fast.v_rotation),
                (m.w_rotation, fast.w_rotation),
            ];
            for (i, (a, b)) in pairs.into_iter().enumerate() {
                assert!((a - b).abs() < 1e-12, "{theory:?} section motion field {i}");
            }
            let force = [3.0, -2.0, 5.0];
            let (mv, ml) = (0.7, -1.3);
            let mut by_map = vec![0.0; span.n_dof()];
            span.for_each_point_entry(&shapes, y, h, |k, e| match e {
                PointEntry::Displacement(d, v) => by_map[k] += v * force[d],
                PointEntry::Rotation(1, v) => by_map[k] -= mv * v,
                PointEntry::Rotation(2, v) => by_map[k] += ml * v,
                _ => {}
            });
            let mut load = PointLoad {
                moment_vertical: mv,
                moment_lateral: ml,
                ..PointLoad::default()
            };
            load.add_force_at_point(force, y, h);
            let mut by_load = vec![0.0; span.n_dof()];
            span.add_point_load(&shapes, &load, &mut by_load);
            for k in 0..span.n_dof() {
                assert!(
                    (by_map[k] - by_load[k]).abs() < 1e-12,
                    "{theory:?} load {k}"
                );
            }
        }
    }

    #[test]
    fn dof_labels_name_every_coordinate() {
        let base = Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02).unwrap();
        let span = Span::new(22.0, base, Theory::Timoshenko, 3).unwrap();
        assert_eq!(
            span.dof_label(span.vertical_dof(2)),
            "vertical deflection mode 2"
        );
        assert_eq!(span.dof_label(span.torsion_dof(3)), "torsion mode 3");
        assert_eq!(
            span.dof_label(span.longitudinal_dof(1)),
            "longitudinal mode 1"
        );
        assert_eq!(
            span.dof_label(span.lateral_rotation_dof(1).unwrap()),
            "lateral rotation mode 1"
        );
    }
}
