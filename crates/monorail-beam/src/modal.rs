//! What the coupled model needs of a track beam, whichever it is: a simply supported
//! [`Span`] (closed-form modes, the fast path) or a continuous [`Girder`] (finite-element
//! modes). Both put their coordinates in independent blocks with modal damping and map them
//! to the motion of a point of a section by the same [`PointEntry`] terms, so a model written
//! against [`ModalBeam`] holds either.

use crate::error::BeamError;
use crate::girder::{Girder, GirderShapes};
use crate::modes::ModeShapes;
use crate::span::{Direction, NaturalMode, PointEntry, PointLoad, SectionMotion, Span, Spectrum};

/// A beam solved by modal superposition (see the module docs). Every method is the
/// implementing type's own, of the same name.
pub trait ModalBeam {
    /// The mode values at one station, reused between calls.
    type Shapes;

    /// Length along the beam (m).
    fn length(&self) -> f64;
    fn n_dof(&self) -> usize;
    fn natural_modes(&self) -> &[NaturalMode];
    /// Buffers for this beam's mode values.
    fn shapes(&self) -> Self::Shapes;
    /// Fill `shapes` at station `x` (m from the beam's start); off the beam, zero.
    fn evaluate(&self, shapes: &mut Self::Shapes, x: f64);
    fn for_each_point_entry(
        &self,
        shapes: &Self::Shapes,
        y: f64,
        h: f64,
        visit: impl FnMut(usize, PointEntry),
    );
    fn section_motions<const K: usize>(
        &self,
        shapes: &Self::Shapes,
        xs: [&[f64]; K],
    ) -> [SectionMotion; K];
    fn add_point_load(&self, shapes: &Self::Shapes, load: &PointLoad, f: &mut [f64]);
    fn for_each_block(&self, visit: impl FnMut(usize, usize, &[f64], &[f64], &[f64]));
    fn internal_force(&self, q: &[f64], q_dot: &[f64], f: &mut [f64]);
    fn solve_mass(&self, rhs: &mut [f64]);
    fn mass_times(&self, x: &[f64], out: &mut [f64]);
    fn energy(&self, q: &[f64], q_dot: &[f64]) -> f64;
    fn for_each_matrix_entry(
        &self,
        offset: usize,
        cm: f64,
        cc: f64,
        ck: f64,
        visit: impl FnMut(usize, usize, f64),
    );
    fn highest_mode(&self) -> (f64, f64);
    fn frequencies(&self, direction: Direction, spectrum: Spectrum) -> Result<Vec<f64>, BeamError>;
}

/// Forward each method to the type's inherent one of the same name.
macro_rules! forward {
    ($beam:ty, $shapes:ty) => {
        fn length(&self) -> f64 {
            <$beam>::length(self)
        }
        fn n_dof(&self) -> usize {
            <$beam>::n_dof(self)
        }
        fn natural_modes(&self) -> &[NaturalMode] {
            <$beam>::natural_modes(self)
        }
        #[inline(always)]
        fn for_each_point_entry(
            &self,
            shapes: &$shapes,
            y: f64,
            h: f64,
            visit: impl FnMut(usize, PointEntry),
        ) {
            <$beam>::for_each_point_entry(self, shapes, y, h, visit)
        }
        #[inline]
        fn section_motions<const K: usize>(
            &self,
            shapes: &$shapes,
            xs: [&[f64]; K],
        ) -> [SectionMotion; K] {
            <$beam>::section_motions(self, shapes, xs)
        }
        #[inline]
        fn add_point_load(&self, shapes: &$shapes, load: &PointLoad, f: &mut [f64]) {
            <$beam>::add_point_load(self, shapes, load, f)
        }
        fn for_each_block(&self, visit: impl FnMut(usize, usize, &[f64], &[f64], &[f64])) {
            <$beam>::for_each_block(self, visit)
        }
        #[inline]
        fn internal_force(&self, q: &[f64], q_dot: &[f64], f: &mut [f64]) {
            <$beam>::internal_force(self, q, q_dot, f)
        }
        #[inline]
        fn solve_mass(&self, rhs: &mut [f64]) {
            <$beam>::solve_mass(self, rhs)
        }
        #[inline]
        fn mass_times(&self, x: &[f64], out: &mut [f64]) {
            <$beam>::mass_times(self, x, out)
        }
        fn energy(&self, q: &[f64], q_dot: &[f64]) -> f64 {
            <$beam>::energy(self, q, q_dot)
        }
        fn for_each_matrix_entry(
            &self,
            offset: usize,
            cm: f64,
            cc: f64,
            ck: f64,
            visit: impl FnMut(usize, usize, f64),
        ) {
            <$beam>::for_each_matrix_entry(self, offset, cm, cc, ck, visit)
        }
        fn highest_mode(&self) -> (f64, f64) {
            <$beam>::highest_mode(self)
        }
        fn frequencies(
            &self,
            direction: Direction,
            spectrum: Spectrum,
        ) -> Result<Vec<f64>, BeamError> {
            <$beam>::frequencies(self, direction, spectrum)
        }
    };
}

impl ModalBeam for Span {
    type Shapes = ModeShapes;
    forward!(Span, ModeShapes);

    fn shapes(&self) -> ModeShapes {
        ModeShapes::new(self.n_modes())
    }

    #[inline]
    fn evaluate(&self, shapes: &mut ModeShapes, x: f64) {
        if (0.0..=self.length()).contains(&x) {
            shapes.evaluate(self.length(), x);
        } else {
            shapes.clear();
        }
    }
}

impl ModalBeam for Girder {
    type Shapes = GirderShapes;
    forward!(Girder, GirderShapes);

    fn shapes(&self) -> GirderShapes {
        Girder::shapes(self)
    }

    #[inline]
    fn evaluate(&self, shapes: &mut GirderShapes, x: f64) {
        Girder::evaluate(self, shapes, x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Bearings, Section, Theory};

    /// Quasi-static vertical deflection at `x` under 100 kN at `a`, written once against the
    /// trait: the generalized force, `q = K^-1 f` block by block, the section motion.
    fn static_w<B: ModalBeam>(beam: &B, a: f64, x: f64) -> f64 {
        let n = beam.n_dof();
        let mut shapes = beam.shapes();
        beam.evaluate(&mut shapes, a);
        let mut f = vec![0.0; n];
        let load = PointLoad {
            fz: 1e5,
            ..PointLoad::default()
        };
        beam.add_point_load(&shapes, &load, &mut f);
        let mut q = vec![0.0; n];
        beam.for_each_block(|o, d, _, _, k| match d {
            1 => q[o] = f[o] / k[0],
            2 => {
                let det = k[0] * k[3] - k[1] * k[2];
                q[o] = (k[3] * f[o] - k[1] * f[o + 1]) / det;
                q[o + 1] = (k[0] * f[o + 1] - k[2] * f[o]) / det;
            }
            _ => {} // lateral-torsion blocks: no vertical load reaches them
        });
        beam.evaluate(&mut shapes, x);
        beam.section_motions(&shapes, [&q])[0].w
    }

    #[test]
    fn a_span_and_a_one_span_girder_deflect_alike_through_the_trait() {
        // The Euler point-load deflection P b x (L^2 - b^2 - x^2) / (6 E I L) (x <= a),
        // reached by both beams through the same generic code: the span's 200-mode series
        // (error < 1e-7) and the girder's 30 modes (terms ~ m^-4: ~1e-5) with its mesh.
        let s = Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02).unwrap();
        let (l, a, x) = (22.0, 8.0, 5.0);
        let ei = s.youngs_modulus * s.inertia_vertical;
        let b = l - a;
        let closed = 1e5 * b * x * (l * l - b * b - x * x) / (6.0 * ei * l);
        let span = Span::new(l, s, Theory::EulerBernoulli, 200).unwrap();
        let girder = Girder::new(&[l], s, Theory::EulerBernoulli, 30, Bearings::default()).unwrap();
        assert!((static_w(&span, a, x) / closed - 1.0).abs() < 1e-6);
        assert!((static_w(&girder, a, x) / closed - 1.0).abs() < 1e-4);
        // Off the beam, nothing.
        assert_eq!(static_w(&girder, a, 30.0), 0.0);
        assert_eq!(static_w(&span, a, -1.0), 0.0);
    }
}
