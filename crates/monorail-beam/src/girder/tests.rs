//! Unit tests of the girder: the mesh's convergence, the fields' continuity at the nodes.

use super::*;
use crate::span::Span;

fn chongqing() -> Section {
    Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02).unwrap()
}

/// Largest relative error of the kept vertical and lateral-torsion frequencies of one span
/// against `Span`'s closed form.
fn error(theory: Theory, per_half_wave: usize) -> f64 {
    let (l, n) = (22.0, 8);
    let s = chongqing();
    let g = Girder::with_mesh(&[l], s, theory, n, Bearings::default(), per_half_wave).unwrap();
    let span = Span::new(l, s, theory, 3 * n).unwrap();
    let vertical = span
        .frequencies(Direction::Vertical, Spectrum::Bending)
        .unwrap();
    let mut lateral: Vec<f64> = [Direction::Lateral, Direction::Torsion]
        .into_iter()
        .flat_map(|d| span.frequencies(d, Spectrum::Bending).unwrap())
        .collect();
    lateral.sort_by(f64::total_cmp);
    let hz = |i: usize| g.natural_modes()[i].omega / (2.0 * std::f64::consts::PI);
    let v = (0..n).map(|i| (hz(g.vertical_dof(i)) / vertical[i] - 1.0).abs());
    let t = (0..2 * n).map(|i| (hz(g.lateral_dof(i)) / lateral[i] - 1.0).abs());
    v.chain(t).fold(0.0, f64::max)
}

#[test]
fn the_kept_frequencies_converge_as_h_to_the_fourth_and_the_mesh_holds_them() {
    // Against the closed form: halving the elements' length divides the worst kept
    // frequency's error by about 2^4 = 16 for both elements (Hermite cubics; the cubic w,
    // quadratic psi Timoshenko element); the interdependent-interpolation Timoshenko element
    // would divide it by 4 only. Measured: 7.2e-3, 4.8e-4, 3.1e-5 (Timoshenko) and 9.3e-3,
    // 6.3e-4, 4.0e-5 (Euler) at 1, 2, 4 elements per half-wave. At the chosen mesh the worst
    // kept mode is within 2.5e-4, a quarter of the 1e-3 the comparisons with Span allow.
    for theory in [Theory::Timoshenko, Theory::EulerBernoulli] {
        let errors: Vec<f64> = [1, 2, 4].iter().map(|&p| error(theory, p)).collect();
        for pair in errors.windows(2) {
            let rate = pair[0] / pair[1];
            assert!((10.0..25.0).contains(&rate), "{theory:?} {errors:?}");
        }
        let chosen = error(theory, ELEMENTS_PER_HALF_WAVE);
        assert!(chosen < 2.5e-4, "{theory:?}: {chosen}");
    }
}

#[test]
fn the_fields_are_continuous_at_the_nodes_and_take_the_nodal_values() {
    // Each element's shape functions take the nodal dofs' values at its ends: evaluated a
    // billionth of an element left of every node and on it (the element to its right), w,
    // psi, v, theta, phi and u agree to 1e-6 of a mode's scale 1 / sqrt(rho A) (the offset
    // moves them by ~1e-9 of it; w' may jump for Timoshenko, phi' at an inner support without
    // warping), and a rigid support's constrained w, v, phi are 0 to round-off.
    for theory in [Theory::Timoshenko, Theory::EulerBernoulli] {
        let g = Girder::new(&[18.0, 25.0], chongqing(), theory, 4, Bearings::default()).unwrap();
        let (mut left, mut right) = (g.shapes(), g.shapes());
        let scale = 1.0 / chongqing().mass_per_length().sqrt();
        for (i, &x) in g.nodes().iter().enumerate() {
            let e = i.min(g.n_elements() - 1);
            // The station just inside the element to the left, and the node itself (right).
            let before = if i == 0 {
                x
            } else {
                x - 1e-9 * g.mesh.element_length(e)
            };
            g.evaluate(&mut left, before);
            g.evaluate(&mut right, x);
            let pairs = [
                (&left.w, &right.w),
                (&left.psi, &right.psi),
                (&left.v, &right.v),
                (&left.theta, &right.theta),
                (&left.phi, &right.phi),
                (&left.u, &right.u),
            ];
            for (a, b) in pairs {
                for (p, q) in a.iter().zip(b.iter()) {
                    assert!((p - q).abs() < 1e-6 * scale, "{theory:?} node {i}");
                }
            }
            if g.mesh.support(i) {
                for values in [&right.w, &right.v, &right.phi] {
                    assert!(
                        values.iter().all(|v| v.abs() < 1e-12 * scale),
                        "{theory:?} node {i}"
                    );
                }
            }
        }
    }
}
