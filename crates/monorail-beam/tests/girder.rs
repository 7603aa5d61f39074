//! The finite-element girder against references written here, sharing no code with it:
//! `Span`'s closed-form modes on one simply supported span, the exact frequency equations of
//! continuous and spring-supported Euler beams (solved by bisection of their determinant),
//! the three-moment equation for static deflection, and quadrature of the modes' kinetic
//! energy.

// The references' small dense eliminations read as the algebra with explicit indices.
#![allow(clippy::needless_range_loop)]

use monorail_beam::{Bearings, Direction, Girder, Section, SectionOptions, Span, Spectrum, Theory};
use std::f64::consts::PI;

fn chongqing() -> Section {
    Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02).unwrap()
}

/// A monosymmetric thin-walled box: shear-centre offset and warping, so that lateral bending
/// and torsion couple and the warping terms count.
fn coupled() -> Section {
    Section::new(
        3.5e10,
        1.45e10,
        2600.0,
        1.2,
        0.25,
        0.08,
        0.05,
        SectionOptions {
            warping_constant: 0.02,
            polar_inertia: Some(0.4),
            shear_centre_offset: 0.3,
            ..SectionOptions::default()
        },
    )
    .unwrap()
}

fn rigid() -> Bearings {
    Bearings::default()
}

/// Circular frequencies of the first `count` coordinates from `first` (one family).
fn family_omegas(g: &Girder, first: usize, count: usize) -> Vec<f64> {
    g.natural_modes()[first..first + count]
        .iter()
        .map(|m| m.omega)
        .collect()
}

fn hz(span: &Span, d: Direction, s: Spectrum) -> Vec<f64> {
    span.frequencies(d, s).unwrap_or_default()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a / b - 1.0).abs() < tol
}

// Four elements per half-wave of the highest kept mode (its error ~ (k h)^4 / 720 ~ 5e-4 in
// omega^2 at k h = pi / 4, so ~3e-4 in omega) and more for every lower one: 0.1 % holds the
// whole kept spectrum.
const MESH: f64 = 1e-3;

#[test]
fn one_simply_supported_span_has_the_closed_form_frequencies_of_span() {
    let (l, n) = (22.0, 8);
    for section in [chongqing(), coupled()] {
        for theory in [Theory::Timoshenko, Theory::EulerBernoulli] {
            let girder = Girder::new(&[l], section, theory, n, rigid()).unwrap();
            let span = Span::new(l, section, theory, 3 * n).unwrap();
            let vertical = hz(&span, Direction::Vertical, Spectrum::Bending);
            let got = girder
                .frequencies(Direction::Vertical, Spectrum::Bending)
                .unwrap();
            assert_eq!(got.len(), n, "{theory:?}");
            for (a, b) in got.iter().zip(&vertical) {
                assert!(close(*a, *b, MESH), "{theory:?} vertical {a} vs {b}");
            }
            // The lateral-torsion family: its 2n lowest against Span's lateral, shear and
            // torsion spectra merged (the shear-centre coupling mixes them; only the
            // spectrum is compared, not the labels).
            let mut merged: Vec<f64> = [Spectrum::Bending, Spectrum::Shear]
                .into_iter()
                .flat_map(|s| hz(&span, Direction::Lateral, s))
                .chain(hz(&span, Direction::Torsion, Spectrum::Bending))
                .collect();
            merged.sort_by(f64::total_cmp);
            let lateral = family_omegas(&girder, n, 2 * n);
            for (a, b) in lateral.iter().zip(&merged) {
                let a = a / (2.0 * PI);
                assert!(close(a, *b, MESH), "{theory:?} lateral-torsion {a} vs {b}");
            }
            let longitudinal = girder
                .frequencies(Direction::Longitudinal, Spectrum::Bending)
                .unwrap();
            let reference = hz(&span, Direction::Longitudinal, Spectrum::Bending);
            assert_eq!(longitudinal.len(), n);
            for (a, b) in longitudinal.iter().zip(&reference) {
                assert!(close(*a, *b, MESH), "{theory:?} longitudinal {a} vs {b}");
            }
        }
    }
    // Uncoupled (e = 0): the labels find Span's lateral and torsion spectra apart.
    let girder = Girder::new(&[l], chongqing(), Theory::Timoshenko, n, rigid()).unwrap();
    let span = Span::new(l, chongqing(), Theory::Timoshenko, 3 * n).unwrap();
    for d in [Direction::Lateral, Direction::Torsion] {
        let got = girder.frequencies(d, Spectrum::Bending).unwrap();
        assert!(!got.is_empty());
        for (a, b) in got.iter().zip(&hz(&span, d, Spectrum::Bending)) {
            assert!(close(*a, *b, MESH), "{d:?} {a} vs {b}");
        }
    }
}

/// `det` of the exact frequency equation of an Euler beam over `spans` (rigid inner
/// supports; ends on vertical springs `end_spring`, `None`: rigid), at wavenumber `beta`,
/// with `w_i = A cos bx + B sin bx + C cosh bx + D sinh bx` on each span (local x): two end
/// conditions at each end, and at each inner support `w = 0` on both sides with slope and
/// moment continuous. Rows are divided by the powers of `beta` (the roots stay).
fn euler_determinant(spans: &[f64], beta: f64, end_spring: Option<f64>, ei: f64) -> f64 {
    let n = 4 * spans.len();
    let mut a = vec![vec![0.0; n]; n];
    let basis = |x: f64| {
        let (s, c, sh, ch) = (
            (beta * x).sin(),
            (beta * x).cos(),
            (beta * x).sinh(),
            (beta * x).cosh(),
        );
        // w, w'/b, w''/b^2, w'''/b^3
        [
            [c, s, ch, sh],
            [-s, c, sh, ch],
            [-c, -s, ch, sh],
            [s, -c, sh, ch],
        ]
    };
    let mut row = 0;
    let put =
        |row: &mut usize, span: usize, coefficients: [f64; 4], sign: f64, a: &mut Vec<Vec<f64>>| {
            for j in 0..4 {
                a[*row][4 * span + j] += sign * coefficients[j];
            }
        };
    // Ends: w'' = 0 and either w = 0 or E I w''' = -/+ k w (spring at x = 0 / x = L).
    let last = spans.len() - 1;
    for (span, x, sign) in [(0, 0.0, -1.0), (last, spans[last], 1.0)] {
        let b = basis(x);
        put(&mut row, span, b[2], 1.0, &mut a);
        row += 1;
        match end_spring {
            None => put(&mut row, span, b[0], 1.0, &mut a),
            Some(k) => {
                let r: [f64; 4] =
                    std::array::from_fn(|j| ei * beta.powi(3) * b[3][j] - sign * k * b[0][j]);
                put(&mut row, span, r, 1.0, &mut a);
            }
        }
        row += 1;
    }
    for i in 0..last {
        let (end, start) = (basis(spans[i]), basis(0.0));
        put(&mut row, i, end[0], 1.0, &mut a);
        row += 1;
        put(&mut row, i + 1, start[0], 1.0, &mut a);
        row += 1;
        for d in [1, 2] {
            put(&mut row, i, end[d], 1.0, &mut a);
            put(&mut row, i + 1, start[d], -1.0, &mut a);
            row += 1;
        }
    }
    // Gaussian elimination with partial pivoting.
    let mut det = 1.0;
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        if p != c {
            a.swap(p, c);
            det = -det;
        }
        det *= a[c][c];
        if a[c][c] == 0.0 {
            return 0.0;
        }
        for r in c + 1..n {
            let f = a[r][c] / a[c][c];
            for k in c..n {
                a[r][k] -= f * a[c][k];
            }
        }
    }
    det
}

/// The first `count` circular frequencies of [`euler_determinant`]: a scan in `beta` for
/// sign changes, each bisected to round-off.
fn euler_frequencies(
    spans: &[f64],
    section: &Section,
    end_spring: Option<f64>,
    count: usize,
) -> Vec<f64> {
    let ei = section.youngs_modulus * section.inertia_vertical;
    let mu = section.density * section.area;
    let total: f64 = spans.iter().sum();
    let det = |b: f64| euler_determinant(spans, b, end_spring, ei);
    let mut roots = Vec::new();
    let step = 1e-3 / total;
    let mut b0 = 0.02 / total;
    let mut d0 = det(b0);
    while roots.len() < count {
        let b1 = b0 + step;
        let d1 = det(b1);
        if d0.signum() != d1.signum() {
            let (mut lo, mut hi, mut dlo) = (b0, b1, d0);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                let dm = det(mid);
                if dm.signum() == dlo.signum() {
                    (lo, dlo) = (mid, dm);
                } else {
                    hi = mid;
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        (b0, d0) = (b1, d1);
    }
    roots.iter().map(|b| b * b * (ei / mu).sqrt()).collect()
}

#[test]
fn two_equal_continuous_spans_have_the_classical_roots() {
    // lambda L = pi, 3.9266, 2 pi, 7.0686 (the clamped-pinned roots for the antisymmetric
    // ... symmetric modes), omega = (lambda L)^2 / L^2 sqrt(E I / rho A); the tabulated
    // roots have 5 digits, so 1e-4 of them plus the mesh's 1e-3.
    let s = chongqing();
    let l = 22.0;
    let girder = Girder::new(&[l, l], s, Theory::EulerBernoulli, 4, rigid()).unwrap();
    let c = (s.youngs_modulus * s.inertia_vertical / (s.density * s.area)).sqrt();
    let omegas = family_omegas(&girder, 0, 4);
    for (got, root) in omegas.iter().zip([PI, 3.9266, 2.0 * PI, 7.0686]) {
        let reference = root * root / (l * l) * c;
        assert!(close(*got, reference, MESH), "{got} vs {reference}");
    }
    // The determinant reference gives the same roots (it checks itself on the table).
    let det = euler_frequencies(&[l, l], &s, None, 4);
    for (a, root) in det.iter().zip([PI, 3.9266, 2.0 * PI, 7.0686]) {
        assert!(close(*a, root * root / (l * l) * c, 1e-4));
    }
}

#[test]
fn continuous_girders_of_equal_and_unequal_spans_match_the_frequency_equation() {
    let s = chongqing();
    for spans in [
        vec![22.0, 22.0, 22.0],
        vec![20.0, 30.0],
        vec![18.0, 25.0, 15.0],
        vec![12.0, 30.0, 30.0, 12.0],
    ] {
        let n = 8;
        let girder = Girder::new(&spans, s, Theory::EulerBernoulli, n, rigid()).unwrap();
        let reference = euler_frequencies(&spans, &s, None, n);
        for (i, (a, b)) in family_omegas(&girder, 0, n)
            .iter()
            .zip(&reference)
            .enumerate()
        {
            assert!(close(*a, *b, MESH), "{spans:?} mode {}: {a} vs {b}", i + 1);
        }
    }
}

#[test]
fn a_span_on_end_springs_goes_from_bouncing_to_simply_supported() {
    let s = chongqing();
    let l: f64 = 22.0;
    let ei = s.youngs_modulus * s.inertia_vertical;
    let n = 6;
    for ratio in [1.0, 10.0, 100.0, 1e3, 1e5] {
        let k = ratio * ei / l.powi(3);
        let bearings = Bearings {
            vertical_stiffness: k,
            ..Bearings::default()
        };
        let girder = Girder::new(&[l], s, Theory::EulerBernoulli, n, bearings).unwrap();
        let reference = euler_frequencies(&[l], &s, Some(k), n);
        for (i, (a, b)) in family_omegas(&girder, 0, n)
            .iter()
            .zip(&reference)
            .enumerate()
        {
            assert!(
                close(*a, *b, MESH),
                "k L^3/EI = {ratio} mode {}: {a} vs {b}",
                i + 1
            );
        }
    }
    // The stiffest finite bearing is the rigid support: omega = (n pi / L)^2 sqrt(EI / mu),
    // within the mesh's 1e-3 (the spring's own softening, ~EI pi^4 / (k L^3) ~ 1e-4, is
    // inside it).
    let bearings = Bearings {
        vertical_stiffness: 1e13,
        ..Bearings::default()
    };
    let girder = Girder::new(&[l], s, Theory::EulerBernoulli, n, bearings).unwrap();
    let c = (ei / (s.density * s.area)).sqrt();
    for (i, a) in family_omegas(&girder, 0, n).iter().enumerate() {
        let reference = ((i + 1) as f64 * PI / l).powi(2) * c;
        assert!(
            close(*a, reference, MESH),
            "mode {}: {a} vs {reference}",
            i + 1
        );
    }
}

/// Deflection (along the load) of a continuous Euler beam under a point load `p` at `a`
/// (from the girder's start), at `x`: the support moments from the three-moment equation,
/// then in each span the simply supported span's Green function on the bending moment
/// (piecewise linear: Simpson's rule exact on each piece between kinks).
fn three_moment_deflection(spans: &[f64], ei: f64, p: f64, a: f64, x: f64) -> f64 {
    let s = spans.len();
    let starts: Vec<f64> = std::iter::once(0.0)
        .chain(spans.iter().scan(0.0, |acc, l| {
            *acc += l;
            Some(*acc)
        }))
        .collect();
    let span_of = |x: f64| (0..s).find(|&i| x <= starts[i + 1]).unwrap();
    let (load_span, local_a) = {
        let i = span_of(a);
        (i, a - starts[i])
    };
    // Unknown moments at the inner supports 1..s-1; M_0 = M_s = 0 (sagging positive).
    let m_inner = s - 1;
    let mut mat = vec![vec![0.0; m_inner + 1]; m_inner];
    for j in 1..s {
        let r = j - 1;
        let (ll, lr) = (spans[j - 1], spans[j]);
        if j >= 2 {
            mat[r][j - 2] = ll;
        }
        mat[r][j - 1] = 2.0 * (ll + lr);
        if j < s - 1 {
            mat[r][j] = lr;
        }
        let mut rhs = 0.0;
        let (aa, l) = (local_a, spans[load_span]);
        let bb = l - aa;
        if load_span == j - 1 {
            rhs -= p * aa * bb * (l + aa) / l;
        }
        if load_span == j {
            rhs -= p * aa * bb * (l + bb) / l;
        }
        mat[r][m_inner] = rhs;
    }
    // Gauss-Jordan on the small system.
    for c in 0..m_inner {
        let pivot = mat[c][c];
        for k in 0..=m_inner {
            mat[c][k] /= pivot;
        }
        for r in 0..m_inner {
            if r != c {
                let f = mat[r][c];
                for k in 0..=m_inner {
                    mat[r][k] -= f * mat[c][k];
                }
            }
        }
    }
    let support_moment = |j: usize| {
        if j == 0 || j == s {
            0.0
        } else {
            mat[j - 1][m_inner]
        }
    };
    let i = span_of(x);
    let (l, xl) = (spans[i], x - starts[i]);
    let (ml, mr) = (support_moment(i), support_moment(i + 1));
    let moment = |t: f64| {
        let mut m = ml * (1.0 - t / l) + mr * t / l;
        if i == load_span {
            let (aa, bb) = (local_a, l - local_a);
            m += if t <= aa {
                p * bb * t / l
            } else {
                p * aa * (l - t) / l
            };
        }
        m
    };
    let green = |t: f64| {
        if t <= xl {
            t * (l - xl) / l
        } else {
            xl * (l - t) / l
        }
    };
    let mut kinks = vec![0.0, xl, l];
    if i == load_span {
        kinks.push(local_a);
    }
    kinks.sort_by(f64::total_cmp);
    let f = |t: f64| green(t) * moment(t) / ei;
    kinks
        .windows(2)
        .map(|w| (w[1] - w[0]) / 6.0 * (f(w[0]) + 4.0 * f(0.5 * (w[0] + w[1])) + f(w[1])))
        .sum()
}

#[test]
fn static_deflection_of_a_continuous_girder_is_the_three_moment_solution() {
    // The girder's flexibility from its kept modes, sum w(a) w(x) / omega^2 with the
    // largest mode count: the series' terms fall as omega^-2 ~ m^-4, its tail beyond 50
    // modes on 3 spans is ~1e-4 of the deflection, the elements' static error far smaller.
    let s = chongqing();
    let ei = s.youngs_modulus * s.inertia_vertical;
    let spans = [18.0, 25.0, 15.0];
    let girder = Girder::new(
        &spans,
        s,
        Theory::EulerBernoulli,
        Girder::MAX_MODES,
        rigid(),
    )
    .unwrap();
    let (mut loaded, mut observed) = (girder.shapes(), girder.shapes());
    let p = 1e5;
    for a in [7.0, 30.5, 52.0] {
        girder.evaluate(&mut loaded, a);
        let peak = three_moment_deflection(&spans, ei, p, a, a);
        for x in [3.0, 9.0, 18.0, 24.0, 30.5, 40.0, 47.0, 52.0, 56.0] {
            girder.evaluate(&mut observed, x);
            let got = girder.static_vertical_deflection(&loaded, p, &observed);
            let reference = three_moment_deflection(&spans, ei, p, a, x);
            assert!(
                (got - reference).abs() < 1e-3 * peak.abs(),
                "load {a} at {x}: {got} vs {reference}"
            );
        }
    }
}

/// `int f` over the girder by 5-point Gauss on each element (the modes are polynomials of
/// degree <= 3 per element, their products <= 6: exact).
fn integrate(girder: &Girder, mut f: impl FnMut(f64) -> f64) -> f64 {
    let a = 0.538_469_310_105_683_1;
    let b = 0.906_179_845_938_664;
    let points = [
        (-b, 0.236_926_885_056_189_1),
        (-a, 0.478_628_670_499_366_5),
        (0.0, 0.568_888_888_888_888_9),
        (a, 0.478_628_670_499_366_5),
        (b, 0.236_926_885_056_189_1),
    ];
    girder
        .nodes()
        .windows(2)
        .map(|w| {
            let (mid, half) = (0.5 * (w[0] + w[1]), 0.5 * (w[1] - w[0]));
            points
                .iter()
                .map(|&(t, wt)| wt * half * f(mid + t * half))
                .sum::<f64>()
        })
        .sum()
}

#[test]
fn the_modes_are_mass_normalised_and_orthogonal_by_quadrature() {
    // The kinetic energy of docs/beam-model.md sections 2-5 with the fields evaluated at the
    // quadrature points: int rho A w_i w_j + rho I psi_i psi_j = delta_ij (vertical),
    // int rho A (v - e phi)_i (v - e phi)_j + rho I_l theta theta + rho I_p phi phi +
    // rho I_w phi' phi' = delta_ij (lateral-torsion), int rho A u_i u_j = delta_ij. Exact
    // quadrature of the exact modes: 1e-9 for the eigen-solver's orthogonality.
    let s = coupled();
    let (rho, a, e) = (s.density, s.area, s.shear_centre_offset);
    for theory in [Theory::Timoshenko, Theory::EulerBernoulli] {
        let timo = theory == Theory::Timoshenko;
        let bearings = Bearings {
            vertical_stiffness: 3e8,
            lateral_stiffness: 2e8,
            torsional_stiffness: 5e8,
            longitudinal_stiffness: 1e9,
            ..Bearings::default()
        };
        let girder = Girder::new(&[18.0, 25.0], s, theory, 5, bearings).unwrap();
        let mut shapes = girder.shapes();
        let n = girder.n_modes();
        for i in 0..n {
            for j in 0..n {
                let vertical = integrate(&girder, |x| {
                    girder.evaluate(&mut shapes, x);
                    let r = if timo { rho * s.inertia_vertical } else { 0.0 };
                    rho * a * shapes.w[i] * shapes.w[j] + r * shapes.psi[i] * shapes.psi[j]
                });
                let longitudinal = integrate(&girder, |x| {
                    girder.evaluate(&mut shapes, x);
                    rho * a * shapes.u[i] * shapes.u[j]
                });
                let delta = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (vertical - delta).abs() < 1e-9,
                    "{theory:?} vertical {i} {j}: {vertical}"
                );
                assert!(
                    (longitudinal - delta).abs() < 1e-9,
                    "{theory:?} longitudinal {i} {j}"
                );
            }
        }
        for i in 0..2 * n {
            for j in 0..2 * n {
                let lateral = integrate(&girder, |x| {
                    girder.evaluate(&mut shapes, x);
                    let r = if timo { rho * s.inertia_lateral } else { 0.0 };
                    let (vi, vj) = (
                        shapes.v[i] - e * shapes.phi[i],
                        shapes.v[j] - e * shapes.phi[j],
                    );
                    rho * a * vi * vj
                        + r * shapes.theta[i] * shapes.theta[j]
                        + rho * s.polar_inertia * shapes.phi[i] * shapes.phi[j]
                        + rho * s.warping_constant * shapes.phi_slope[i] * shapes.phi_slope[j]
                });
                let delta = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (lateral - delta).abs() < 1e-9,
                    "{theory:?} lateral {i} {j}: {lateral}"
                );
            }
        }
    }
}
