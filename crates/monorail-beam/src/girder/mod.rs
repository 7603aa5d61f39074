//! A girder continuous over its inner supports, on elastic or rigid bearings, and its modal
//! model by finite elements.
//!
//! The continuum is `Span`'s (`docs/beam-model.md` sections 2-5): Timoshenko or Euler
//! bending in two planes, torsion with warping coupled to lateral bending through the
//! shear-centre offset (in the kinetic energy), longitudinal motion. Each decoupled family
//! (vertical `(w, psi)`, lateral-torsion `(v, theta, phi, phi')`, longitudinal `(u)`) is
//! meshed with the elements of `element.rs`, assembled with its bearings (`assemble.rs`) and
//! solved for its lowest modes (`eigen.rs`). Each kept mode, mass-normalised, is one
//! generalized coordinate with mass 1, stiffness `omega^2` and damping `2 xi omega`: the
//! girder's modal matrices are diagonal, 1x1 blocks which the integrator advances exactly.
//! `docs/girders.md` has the formulation and its verification.
//!
//! Coordinates: `n_modes` vertical modes, then `2 n_modes` lateral-torsion modes, then
//! `n_modes` longitudinal modes, each family in ascending frequency. Lateral bending and
//! torsion share a family (and the shear-centre coupling mixes them), so twice as many of
//! its modes are kept: as many as `Span` keeps of the two.

use crate::error::{BeamError, Range};
use crate::section::Section;
use crate::span::{Direction, LENGTH_M, ModeKind, NaturalMode, Spectrum, Theory};

mod assemble;
mod bearings;
mod eigen;
mod element;
mod family;
mod shapes;
#[cfg(test)]
mod tests;

pub use bearings::{BEARING_DAMPING, BEARING_STIFFNESS, Bearings};
pub use shapes::GirderShapes;

use assemble::{FamilyMatrices, Mesh, TorsionLine};
use bearings::Support;
use element::BendingPlane;
use family::{FamilyModes, family};

/// A girder's total length (m): 0.1 m (one shortest span) to 1 km, as long as the longest
/// single span: continuous units of track beams and viaducts are a few hundred metres, and
/// the mesh (elements per span and per kept half-wave) stays small enough for a dense
/// eigen-solver.
pub const TOTAL_LENGTH_M: Range = Range::closed(0.1, 1000.0, "m");

/// Elements per half-wave of the highest kept mode (the mesh has `3 * 2 n_modes` elements,
/// shared out over the spans by length): both elements converge as `h^4` in frequency, and
/// three per half-wave hold the worst kept mode of a span within ~1.3e-4 of the closed form
/// (the convergence test measures 6e-4 at two, 4e-5 at four), the lower modes far closer.
/// Every element more costs the dense eigen-solver its cube.
const ELEMENTS_PER_HALF_WAVE: usize = 3;
/// Elements on every span at least, so that a short span beside long ones is still meshed.
const MIN_ELEMENTS_PER_SPAN: usize = 8;

/// A girder continuous over `spans.len()` spans with its modal model.
#[derive(Debug, Clone)]
pub struct Girder {
    spans: Vec<f64>,
    length: f64,
    section: Section,
    theory: Theory,
    n_modes: usize,
    bearings: Bearings,
    mesh: Mesh,
    vertical: FamilyModes,
    lateral: FamilyModes,
    longitudinal: FamilyModes,
    /// One per coordinate, in coordinate order.
    modes: Vec<NaturalMode>,
}

impl Girder {
    /// Largest number of modes per direction accepted. The lateral-torsion family keeps
    /// twice as many and the mesh grows with them: at 30 modes a Timoshenko girder's
    /// lateral-torsion family has ~1300 coordinates, whose dense eigenproblem takes ~2 s
    /// (the cost grows as the cube of the modes).
    pub const MAX_MODES: usize = 30;
    /// Largest number of spans of one girder: continuous units have a few spans; 20 keeps
    /// the mesh's minimum per span within the dense eigen-solver's reach.
    pub const MAX_SPANS: usize = 20;

    /// Build the modal model of a girder over `spans` (each in [`LENGTH_M`], their sum in
    /// [`TOTAL_LENGTH_M`], `1 <= spans.len() <= MAX_SPANS`), `1 <= n_modes <= MAX_MODES`, on
    /// `bearings` (each field in its range, see [`Bearings`]).
    pub fn new(
        spans: &[f64],
        section: Section,
        theory: Theory,
        n_modes: usize,
        bearings: Bearings,
    ) -> Result<Self, BeamError> {
        Self::with_mesh(
            spans,
            section,
            theory,
            n_modes,
            bearings,
            ELEMENTS_PER_HALF_WAVE,
        )
    }

    /// [`Girder::new`] with `per_half_wave` elements per half-wave of the highest kept mode
    /// (the convergence test refines it).
    pub(crate) fn with_mesh(
        spans: &[f64],
        section: Section,
        theory: Theory,
        n_modes: usize,
        bearings: Bearings,
        per_half_wave: usize,
    ) -> Result<Self, BeamError> {
        if spans.is_empty() || spans.len() > Self::MAX_SPANS {
            return Err(BeamError::invalid(
                "spans",
                &format!("a list of 1 to {} span lengths", Self::MAX_SPANS),
                format!("{} spans", spans.len()),
            ));
        }
        for (i, &l) in spans.iter().enumerate() {
            LENGTH_M.check(&format!("spans[{i}]"), l)?;
        }
        let length = TOTAL_LENGTH_M.check("spans (total length)", spans.iter().sum())?;
        if n_modes == 0 || n_modes > Self::MAX_MODES {
            return Err(BeamError::invalid(
                "n_modes",
                &format!("an integer in [1, {}]", Self::MAX_MODES),
                n_modes,
            ));
        }
        let bearings = bearings.validated()?;

        let target = (per_half_wave * 2 * n_modes) as f64;
        let elements: Vec<usize> = spans
            .iter()
            .map(|&l| ((target * l / length).ceil() as usize).max(MIN_ELEMENTS_PER_SPAN))
            .collect();
        let mesh = Mesh::new(spans, &elements);

        let s = section;
        let timoshenko = theory == Theory::Timoshenko;
        let (rho, e) = (s.density, s.shear_centre_offset);
        let plane = |inertia: f64| BendingPlane {
            theory,
            ei: s.youngs_modulus * inertia,
            kga: s.shear_rigidity(),
            rho_a: rho * s.area,
            rho_i: if timoshenko { rho * inertia } else { 0.0 },
        };
        let (vertical_plane, lateral_plane) = (plane(s.inertia_vertical), plane(s.inertia_lateral));
        let torsion = TorsionLine {
            gj: s.shear_modulus * s.torsion_constant,
            eiw: s.youngs_modulus * s.warping_constant,
            inertia: rho * (s.polar_inertia + s.area * e * e),
            warping_inertia: rho * s.warping_constant,
            coupling: -rho * s.area * e,
        };
        let b = bearings;

        let dofs = assemble::vertical_dofs(
            &mesh,
            &Support::new(b.vertical_stiffness, b.vertical_damping),
            theory,
        );
        let matrices = FamilyMatrices::assemble(&mesh, &dofs, |l| {
            assemble::vertical_element(&vertical_plane, l)
        });
        let (vertical, v_modes) = family(
            &mesh,
            &dofs,
            &matrices,
            n_modes,
            s.damping_ratio,
            ("vertical_stiffness", "vertical_damping"),
        )?;

        let dofs = assemble::lateral_dofs(
            &mesh,
            &Support::new(b.lateral_stiffness, b.lateral_damping),
            &Support::new(b.torsional_stiffness, b.torsional_damping),
            theory,
            s.warping_constant == 0.0,
        );
        let matrices = FamilyMatrices::assemble(&mesh, &dofs, |l| {
            assemble::lateral_torsion_element(&lateral_plane, &torsion, l)
        });
        let (lateral, l_modes) = family(
            &mesh,
            &dofs,
            &matrices,
            2 * n_modes,
            s.damping_ratio,
            (
                "lateral_stiffness, torsional_stiffness",
                "lateral_damping, torsional_damping",
            ),
        )?;

        let dofs = assemble::longitudinal_dofs(
            &mesh,
            &Support::new(b.longitudinal_stiffness, b.longitudinal_damping),
        );
        let (ea, rho_a) = (s.youngs_modulus * s.area, rho * s.area);
        let matrices = FamilyMatrices::assemble(&mesh, &dofs, |l| {
            element::hermite_element(l, ea, 0.0, rho_a, 0.0)
        });
        let (longitudinal, u_modes) = family(
            &mesh,
            &dofs,
            &matrices,
            n_modes,
            s.damping_ratio,
            ("longitudinal_stiffness", "longitudinal_damping"),
        )?;

        let mut girder = Self {
            spans: spans.to_vec(),
            length,
            section,
            theory,
            n_modes,
            bearings,
            mesh,
            vertical,
            lateral,
            longitudinal,
            modes: Vec::with_capacity(4 * n_modes),
        };
        girder.label(
            &vertical_plane,
            &lateral_plane,
            &torsion,
            v_modes,
            l_modes,
            u_modes,
        );
        Ok(girder)
    }

    /// Name each mode by where its kinetic energy lies (as `Span` does): in a lateral-torsion
    /// mode, `Torsion` when the roll's share exceeds the bending's; in a bending mode,
    /// `...Shear` when the section rotation's rotary share exceeds the translation's.
    fn label(
        &mut self,
        vertical_plane: &BendingPlane,
        lateral_plane: &BendingPlane,
        torsion: &TorsionLine,
        vertical: Vec<(f64, f64)>,
        lateral: Vec<(f64, f64)>,
        longitudinal: Vec<(f64, f64)>,
    ) {
        let n_e = self.mesh.n_elements();
        let nb = element::bending_dofs(self.theory);
        // (translation, rotation, torsion) kinetic energies of each mode.
        let mut share_v = vec![[0.0; 3]; vertical.len()];
        let mut share_l = vec![[0.0; 3]; lateral.len()];
        for e in 0..n_e {
            let l = self.mesh.element_length(e);
            let el = vertical_plane.element(l);
            for (m, share) in share_v.iter_mut().enumerate() {
                let d = self.vertical.of(e, m);
                share[0] += el.mass_translation.quadratic(d, 0);
                share[1] += el.mass_rotation.quadratic(d, 0);
            }
            let el = lateral_plane.element(l);
            let (_, whole) = assemble::lateral_torsion_element(lateral_plane, torsion, l);
            for (m, share) in share_l.iter_mut().enumerate() {
                let d = self.lateral.of(e, m);
                share[0] += el.mass_translation.quadratic(&d[..nb], 0);
                share[1] += el.mass_rotation.quadratic(&d[..nb], 0);
                share[2] += whole.quadratic(&d[nb..], nb);
            }
        }
        // The ordinal of each mode among its kind, counted in ascending order.
        let mut counts = [0usize; 6];
        let mut push = |modes: &mut Vec<NaturalMode>, kind: ModeKind, (omega, xi): (f64, f64)| {
            let n = &mut counts[kind as usize];
            *n += 1;
            modes.push(NaturalMode {
                n: *n,
                kind,
                omega,
                damping_ratio: xi,
            });
        };
        let mut modes = Vec::with_capacity(4 * self.n_modes);
        for (mode, s) in vertical.into_iter().zip(&share_v) {
            let kind = if s[1] > s[0] {
                ModeKind::VerticalShear
            } else {
                ModeKind::VerticalBending
            };
            push(&mut modes, kind, mode);
        }
        for (mode, s) in lateral.into_iter().zip(&share_l) {
            let kind = if s[2] > s[0] + s[1] {
                ModeKind::Torsion
            } else if s[1] > s[0] {
                ModeKind::LateralShear
            } else {
                ModeKind::LateralBending
            };
            push(&mut modes, kind, mode);
        }
        for mode in longitudinal {
            push(&mut modes, ModeKind::Longitudinal, mode);
        }
        self.modes = modes;
    }

    pub fn spans(&self) -> &[f64] {
        &self.spans
    }
    /// Total length (m).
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
    pub fn bearings(&self) -> &Bearings {
        &self.bearings
    }
    /// Number of generalized coordinates, `4 n_modes`.
    pub fn n_dof(&self) -> usize {
        self.modes.len()
    }
    /// Number of finite elements along the girder.
    pub fn n_elements(&self) -> usize {
        self.mesh.n_elements()
    }
    /// Stations of the mesh's nodes (m); the supports are among them.
    pub fn nodes(&self) -> &[f64] {
        &self.mesh.nodes
    }
    /// Every mode, in coordinate order; `n` is its ordinal among the kept modes of its kind
    /// (ascending frequency), where `Span`'s is the mode's wave number.
    pub fn natural_modes(&self) -> &[NaturalMode] {
        &self.modes
    }

    /// Index of vertical mode `i` (0-based, ascending frequency).
    pub fn vertical_dof(&self, i: usize) -> usize {
        i
    }
    /// Index of lateral-torsion mode `i` (0-based, ascending frequency).
    pub fn lateral_dof(&self, i: usize) -> usize {
        self.vertical.count + i
    }
    /// Index of longitudinal mode `i` (0-based, ascending frequency).
    pub fn longitudinal_dof(&self, i: usize) -> usize {
        self.vertical.count + self.lateral.count + i
    }

    /// What coordinate `i` is, e.g. `"vertical mode 3"`.
    pub fn dof_label(&self, i: usize) -> String {
        let (v, l) = (self.vertical.count, self.lateral.count);
        if i < v {
            format!("vertical mode {}", i + 1)
        } else if i < v + l {
            format!("lateral-torsion mode {}", i - v + 1)
        } else if i < self.n_dof() {
            format!("longitudinal mode {}", i - v - l + 1)
        } else {
            format!("dof {i} (outside the girder)")
        }
    }

    /// The coordinates of the modes of one direction and spectrum, ascending in frequency
    /// (the same choice and errors as [`crate::Span::frequencies`]).
    pub fn modes_of(
        &self,
        direction: Direction,
        spectrum: Spectrum,
    ) -> Result<Vec<usize>, BeamError> {
        let kind = crate::span::mode_kind(direction, spectrum, self.theory)?;
        let mut out: Vec<usize> = (0..self.n_dof())
            .filter(|&i| self.modes[i].kind == kind)
            .collect();
        out.sort_by(|&a, &b| self.modes[a].omega.total_cmp(&self.modes[b].omega));
        Ok(out)
    }

    /// Natural frequencies (Hz), ascending, of one direction and spectrum among the kept
    /// modes.
    pub fn frequencies(
        &self,
        direction: Direction,
        spectrum: Spectrum,
    ) -> Result<Vec<f64>, BeamError> {
        Ok(self
            .modes_of(direction, spectrum)?
            .into_iter()
            .map(|i| self.modes[i].omega / (2.0 * std::f64::consts::PI))
            .collect())
    }

    /// Highest circular frequency (rad/s) and its damping ratio.
    pub fn highest_mode(&self) -> (f64, f64) {
        crate::span::highest_of(&self.modes)
    }

    /// Visit every block of the modal matrices as `(offset, dim, mass, damping, stiffness)`,
    /// ascending in offset: here every coordinate is its own 1x1 block `[1], [2 xi omega],
    /// [omega^2]`.
    pub fn for_each_block(&self, mut visit: impl FnMut(usize, usize, &[f64], &[f64], &[f64])) {
        for (i, m) in self.modes.iter().enumerate() {
            let (c, k) = modal_terms(m);
            visit(i, 1, &[1.0], &[c], &[k]);
        }
    }

    /// `f = -K q - C q_dot` for this girder's coordinates (overwrites `f`).
    #[inline]
    pub fn internal_force(&self, q: &[f64], q_dot: &[f64], f: &mut [f64]) {
        for (i, m) in self.modes.iter().enumerate() {
            let (c, k) = modal_terms(m);
            f[i] = -(k * q[i] + c * q_dot[i]);
        }
    }

    /// `rhs <- M^{-1} rhs`: the identity (the modes are mass-normalised).
    #[inline]
    pub fn solve_mass(&self, _rhs: &mut [f64]) {}

    /// `out = M x` for this girder's coordinates.
    #[inline]
    pub fn mass_times(&self, x: &[f64], out: &mut [f64]) {
        let n = self.n_dof();
        out[..n].copy_from_slice(&x[..n]);
    }

    /// Kinetic plus elastic energy `q_dot' q_dot / 2 + sum omega^2 q^2 / 2` (J).
    pub fn energy(&self, q: &[f64], q_dot: &[f64]) -> f64 {
        self.modes
            .iter()
            .enumerate()
            .map(|(i, m)| 0.5 * (q_dot[i] * q_dot[i] + m.omega * m.omega * q[i] * q[i]))
            .sum()
    }

    /// Visit every entry of `cm M + cc C + ck K` as `(row, col, value)`, shifted by `offset`.
    pub fn for_each_matrix_entry(
        &self,
        offset: usize,
        cm: f64,
        cc: f64,
        ck: f64,
        mut visit: impl FnMut(usize, usize, f64),
    ) {
        for (i, m) in self.modes.iter().enumerate() {
            let (c, k) = modal_terms(m);
            visit(offset + i, offset + i, cm + cc * c + ck * k);
        }
    }
}

/// `(2 xi omega, omega^2)` of a mass-normalised mode.
#[inline]
fn modal_terms(m: &NaturalMode) -> (f64, f64) {
    (2.0 * m.damping_ratio * m.omega, m.omega * m.omega)
}
