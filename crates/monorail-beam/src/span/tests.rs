//! Unit tests of the span: ranges, modal matrices against closed forms, the point map.

use super::*;
use crate::Section;
use crate::modes::ModeShapes;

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
    let under = tim.static_vertical_deflection(a, p, a) - euler.static_vertical_deflection(a, p, a);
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
            let (d0, s0, r0, t0) = closed_form_point_motion(theory, n_modes, length, x, y, h, &q);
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
