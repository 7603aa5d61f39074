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
use crate::section::Section;

mod point_map;
#[cfg(test)]
mod tests;

pub use point_map::{ModeTerms, PointEntry, PointLoad, SectionMotion};

/// Beam theory of a span.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Theory {
    /// Shear deformation and rotary inertia (two spectra per bending plane).
    Timoshenko,
    /// Euler-Bernoulli: no shear deformation, no rotary inertia in bending.
    EulerBernoulli,
}

impl Theory {
    /// The theory's name as a scenario writes it (what [`str::parse`] reads back).
    pub fn name(self) -> &'static str {
        match self {
            Self::Timoshenko => "timoshenko",
            Self::EulerBernoulli => "euler",
        }
    }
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

/// The highest circular frequency (rad/s) among `modes` and its damping ratio; `(0, 0)` for
/// none.
pub(crate) fn highest_of(modes: &[NaturalMode]) -> (f64, f64) {
    modes
        .iter()
        .map(|m| (m.omega, m.damping_ratio))
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap_or((0.0, 0.0))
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
        let kind = mode_kind(direction, spectrum, self.theory)?;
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
        highest_of(&self.modes)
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
}

/// The kind of mode one direction and spectrum name: the rule `Span` and `Girder` share
/// (the shear spectrum exists only in Timoshenko bending).
pub(crate) fn mode_kind(
    direction: Direction,
    spectrum: Spectrum,
    theory: Theory,
) -> Result<ModeKind, BeamError> {
    Ok(match (direction, spectrum) {
        (Direction::Vertical, Spectrum::Bending) => ModeKind::VerticalBending,
        (Direction::Lateral, Spectrum::Bending) => ModeKind::LateralBending,
        (Direction::Vertical, Spectrum::Shear) if theory == Theory::Timoshenko => {
            ModeKind::VerticalShear
        }
        (Direction::Lateral, Spectrum::Shear) if theory == Theory::Timoshenko => {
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
    })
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
