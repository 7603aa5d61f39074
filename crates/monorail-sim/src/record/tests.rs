//! The catalog, the selection and the sampler against hand values.

use monorail_contact::TireKind;
use monorail_integrate::SecondOrderSystem;
use monorail_kinematics::BODY_DOF;
use monorail_track::Track;

use super::catalog::GROUPS;
use super::sampler::SampleState;
use super::select::edit_distance;
use super::*;
use crate::train_system::TrainOnRoute;
use crate::train_system::test_support::{
    GRAVITY, SPEED, front_bogie, graded_and_canted, head_car, one_span, system,
};

fn names(catalog: &Catalog, sel: &Selection) -> Vec<String> {
    sel.channels
        .iter()
        .map(|&c| catalog.channels[c].name.clone())
        .collect()
}

fn patterns(p: &[&str]) -> Vec<String> {
    p.iter().map(|s| s.to_string()).collect()
}

/// A family's pattern as a glob: every `{...}` placeholder or choice as `*`.
fn family_glob(pattern: &str) -> String {
    let mut out = String::new();
    let mut depth = 0;
    for c in pattern.chars() {
        match c {
            '{' => {
                depth += 1;
                out.push('*');
            }
            '}' => depth -= 1,
            _ if depth == 0 => out.push(c),
            _ => {}
        }
    }
    out
}

#[test]
fn globs_match_by_hand() {
    for (p, n, ok) in [
        ("MCF.*.force", "MCF.bogie1.running.front_left.force", true),
        (
            "MCF.*.force",
            "MCF.bogie1.running.front_left.force.x",
            false,
        ),
        ("span?.midspan.*", "span3.midspan.torsion", true),
        ("span?.midspan.*", "span12.midspan.torsion", false),
        ("*", "", true),
        ("?", "", false),
        ("a**b", "ab", true),
        ("*a*a*a", "aaa", true),
        ("*a*a*a*", "aa", false),
        ("roll", "MCF.car_body.roll.total", false),
    ] {
        assert_eq!(glob_match(p, n), ok, "{p} on {n}");
    }
}

#[test]
fn edit_distances_by_hand() {
    let d = |a: &str, b: &str| {
        edit_distance(
            &a.chars().collect::<Vec<_>>(),
            &b.chars().collect::<Vec<_>>(),
        )
    };
    // kitten -> sitten -> sittin -> sitting
    assert_eq!(d("kitten", "sitting"), 3);
    assert_eq!(d("", "abc"), 3);
    assert_eq!(d("abc", "abc"), 0);
    assert_eq!(d("roll", "rolls"), 1);
}

fn head_car_catalog(probes: &[BeamProbe]) -> (TrainOnRoute, Catalog) {
    let sys = system(head_car(), Track::straight(), one_span(1e5), 0.0);
    let catalog = Catalog::new(sys.train(), sys.route(), probes);
    (sys, catalog)
}

#[test]
fn the_catalog_names_every_channel_once_after_its_family_pattern() {
    let probe = BeamProbe { span: 0, x: 5.5 };
    let (sys, catalog) = head_car_catalog(&[probe]);
    let mut seen = std::collections::HashSet::new();
    for c in &catalog.channels {
        let f = &FAMILIES[c.family];
        assert!(
            f.pattern
                .split(", ")
                .any(|p| glob_match(&family_glob(p), &c.name)),
            "{} does not follow {}",
            c.name,
            f.pattern
        );
        assert_eq!(c.unit, f.unit);
        assert!(seen.insert(c.name.clone()), "{} twice", c.name);
    }
    // Every family has channels; the default ones come first.
    let families: Vec<usize> = catalog.channels.iter().map(|c| c.family).collect();
    assert!((0..FAMILIES.len()).all(|f| families.contains(&f)));
    let n_default = catalog.n_default();
    assert!(families[n_default..].iter().all(|&f| !FAMILIES[f].default));
    // By hand, one car on one span: the car body at its centre and over its two bogies,
    // vertical and lateral; every tire; five mid-span channels.
    let n_tires = sys.train().tires().len();
    assert_eq!(catalog.n_default(), 3 * 2 + n_tires + 5);
    assert_eq!(
        catalog.channels[0].name,
        "MCF.car_body.acceleration.vertical"
    );
    assert_eq!(
        catalog.channels[3].name,
        "MCF.car_body.over_bogie1.acceleration.lateral"
    );
    let probe_names: Vec<&str> = catalog
        .channels
        .iter()
        .filter(|c| c.name.starts_with("span1.x"))
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(
        probe_names,
        [
            "span1.x5.5.deflection",
            "span1.x5.5.lateral_deflection",
            "span1.x5.5.torsion",
            "span1.x5.5.acceleration"
        ]
    );
    assert_eq!(BeamProbe { span: 2, x: 11.0 }.name(), "span3.x11");
    assert_eq!(BeamProbe { span: 0, x: -0.0 }.name(), "span1.x0");
}

#[test]
fn selection_is_the_defaults_then_the_matches_in_catalog_order() {
    let (sys, catalog) = head_car_catalog(&[]);
    let n_default = catalog.n_default();
    let default = Selection::new(&catalog, &[]).unwrap();
    assert_eq!(default.channels, (0..n_default).collect::<Vec<_>>());
    // The groups in any order give the catalog's order: displacement before roll.
    let both = Selection::new(&catalog, &patterns(&["roll", "displacement"])).unwrap();
    let got = names(&catalog, &both);
    let n_bodies = sys.train().bodies().len();
    assert_eq!(got.len(), n_default + 6 * n_bodies);
    assert_eq!(got[n_default], "MCF.car_body.displacement.lateral");
    assert_eq!(got[n_default + 3], "MCF.car_body.displacement.yaw");
    assert_eq!(got[n_default + 4 * n_bodies], "MCF.car_body.roll.relative");
    // A pattern overlapping the defaults and another pattern adds each channel once.
    let sel = Selection::new(
        &catalog,
        &patterns(&["*.force", "MCF.bogie1.*.slip_angle", "*slip_angle"]),
    )
    .unwrap();
    let got = names(&catalog, &sel);
    let slips = sys.train().tires().len();
    assert_eq!(got.len(), n_default + slips);
    assert!(got[n_default..].iter().all(|n| n.ends_with(".slip_angle")));
    for (g, _) in GROUPS {
        assert!(Selection::new(&catalog, &patterns(&[g])).is_ok());
    }
}

#[test]
fn an_unknown_pattern_is_refused_with_the_nearest_names() {
    let (_, catalog) = head_car_catalog(&[]);
    let err = Selection::new(&catalog, &patterns(&["roll", "MCF.car_body.rol.total"]))
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with(
            "output.channels[1]: must be one of [\"displacement\", \"roll\", \
             \"suspension_force\"], each at most once"
        ),
        "{err}"
    );
    // One deletion from the wanted name; the next nearest differ by more.
    assert!(
        err.contains("nearest: [\"MCF.car_body.roll.total\""),
        "{err}"
    );
    assert!(err.ends_with("got \"MCF.car_body.rol.total\""), "{err}");
    let dup = Selection::new(&catalog, &patterns(&["*.force", "*.force"])).unwrap_err();
    assert!(dup.to_string().starts_with("output.channels[1]:"));
}

/// The value of every selected channel at the state `(t, q, v, a)` of `sys`.
fn sample(
    sys: &mut TrainOnRoute,
    probes: &[BeamProbe],
    pattern: &[&str],
    (t, q, v, a): (f64, &[f64], &[f64], &[f64]),
) -> Vec<(String, f64)> {
    let catalog = Catalog::new(sys.train(), sys.route(), probes);
    let sel = Selection::new(&catalog, &patterns(pattern)).unwrap();
    let (mut sampler, channels) = Sampler::new(sys, &catalog, &sel.channels, GRAVITY);
    sys.observe_contacts(t, q, v);
    let mut out = vec![0.0; channels.len()];
    let state = SampleState {
        t,
        q,
        v,
        a,
        forces_at_state: false,
    };
    sampler.sample(sys, &state, |c, x| out[c] = x);
    channels.into_iter().map(|c| c.name).zip(out).collect()
}

fn value(values: &[(String, f64)], name: &str) -> f64 {
    values
        .iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("no {name}"))
        .1
}

#[test]
fn body_channels_are_the_coordinates_less_the_rest_pose_by_hand() {
    // On a track canted by 0.05 rad throughout, the rest pose rolls every body by the cant:
    // roll.relative = phi - 0.05, roll.total = phi. Velocities and coordinate accelerations
    // are q' and q'' themselves. One subtraction of numbers below 1: 1e-15.
    let cant = 0.05;
    let mut sys = system(head_car(), graded_and_canted(0.0, cant), one_span(1e5), 0.0);
    let n = sys.n_dof();
    let q: Vec<f64> = (0..n).map(|k| 1e-3 * (k as f64 + 1.0)).collect();
    let v: Vec<f64> = (0..n).map(|k| 0.1 + k as f64).collect();
    let a: Vec<f64> = (0..n).map(|k| -2.0 * k as f64).collect();
    let got = sample(
        &mut sys,
        &[],
        &["roll", "*.velocity.*", "*.coordinate_acceleration.*"],
        (0.5, &q, &v, &a),
    );
    let train = sys.train();
    for b in 0..train.bodies().len() {
        let name = train.body_name(b);
        let o = b * BODY_DOF;
        let rel = value(&got, &format!("{name}.roll.relative"));
        assert!((rel - (q[o + 2] - cant)).abs() < 1e-15, "{name}: {rel}");
        assert_eq!(value(&got, &format!("{name}.roll.total")), q[o + 2]);
        for (k, dof) in ["lateral", "bounce", "roll", "pitch", "yaw"]
            .iter()
            .enumerate()
        {
            assert_eq!(value(&got, &format!("{name}.velocity.{dof}")), v[o + k]);
            assert_eq!(
                value(&got, &format!("{name}.coordinate_acceleration.{dof}")),
                a[o + k]
            );
        }
    }
    // On level straight track the rest pose is zero: displacement = q.
    let mut sys = system(head_car(), Track::straight(), one_span(1e5), 0.0);
    let got = sample(&mut sys, &[], &["displacement"], (0.5, &q, &v, &a));
    for b in 0..sys.train().bodies().len() {
        let name = sys.train().body_name(b);
        for (k, dof) in [(0, "lateral"), (1, "bounce"), (3, "pitch"), (4, "yaw")] {
            let d = value(&got, &format!("{name}.displacement.{dof}"));
            assert_eq!(d, q[b * BODY_DOF + k], "{name}.{dof}");
        }
    }
}

#[test]
fn a_beam_probe_is_the_mode_shape_sum_by_hand() {
    // On a simply supported span the vertical deflection at x is -sum_n sin(n pi x / L) W_n
    // (positive downward), the lateral sum_n sin(n pi x / L) V_n and the roll
    // sum_n sin(n pi x / L) Phi_n. Sums of two terms of order 1e-3: 1e-17 of rounding.
    let x = 5.5;
    let mut sys = system(head_car(), Track::straight(), one_span(1e5), 0.0);
    let n = sys.n_dof();
    let o = sys.beam_offset();
    let q: Vec<f64> = (0..n).map(|k| 1e-4 * (k as f64 + 1.0).sin()).collect();
    let a: Vec<f64> = (0..n).map(|k| (k as f64 * 0.7).cos()).collect();
    let z = vec![0.0; n];
    let probe = BeamProbe { span: 0, x };
    let got = sample(&mut sys, &[probe], &[], (0.0, &q, &z, &a));
    let span = &sys.route().spans()[0];
    let l = span.length();
    let s = |m: usize| (m as f64 * std::f64::consts::PI * x / l).sin();
    let sum = |dof: &dyn Fn(usize) -> usize, y: &[f64]| -> f64 {
        (1..=span.n_modes()).map(|m| s(m) * y[o + dof(m)]).sum()
    };
    let w = -sum(&|m| span.vertical_dof(m), &q);
    let wa = -sum(&|m| span.vertical_dof(m), &a);
    let v = sum(&|m| span.lateral_dof(m), &q);
    let phi = sum(&|m| span.torsion_dof(m), &q);
    assert!(w.abs() > 1e-6 && v.abs() > 1e-6 && phi.abs() > 1e-6);
    for (what, hand, tol) in [
        ("deflection", w, 1e-17),
        ("lateral_deflection", v, 1e-17),
        ("torsion", phi, 1e-17),
        ("acceleration", wa, 1e-14),
    ] {
        let g = value(&got, &format!("span1.x5.5.{what}"));
        assert!((g - hand).abs() < tol, "{what}: {g} vs {hand}");
    }
    // At L/2 the probe is the mid-span channel's own map: the same numbers.
    let mid = BeamProbe {
        span: 0,
        x: 0.5 * l,
    };
    let got = sample(&mut sys, &[mid], &[], (0.0, &q, &z, &a));
    for what in [
        "deflection",
        "lateral_deflection",
        "torsion",
        "acceleration",
    ] {
        assert_eq!(
            value(&got, &format!("span1.x11.{what}")),
            value(&got, &format!("span1.midspan.{what}"))
        );
    }
}

#[test]
fn a_bogie_sliding_sideways_slips_its_running_tires_by_w_over_v() {
    // By hand: the front bogie sliding left at w gives its running tires the slip angle
    // w / v and the side force -K_alpha w / v (far below the friction limit); the rear
    // bogie's tires do not slip. Rounding of one division: 1e-15 relative.
    let mut sys = system(head_car(), Track::straight(), one_span(1e5), 0.0);
    let n = sys.n_dof();
    let bogie = front_bogie(&sys);
    let z = vec![0.0; n];
    let w = 0.02;
    let mut v = z.clone();
    v[bogie * BODY_DOF] = w;
    let got = sample(
        &mut sys,
        &[],
        &["*.side_force", "*.slip_angle"],
        (0.0, &z, &v, &z),
    );
    let train = sys.train();
    for (i, tire) in train.tires().iter().enumerate() {
        if tire.kind != TireKind::Running {
            continue;
        }
        let name = train.tire_name(i);
        let alpha = value(&got, &format!("{name}.slip_angle"));
        let side = value(&got, &format!("{name}.side_force"));
        let (hand_alpha, hand_side) = if tire.body == bogie {
            (w / SPEED, -tire.params.cornering_stiffness * w / SPEED)
        } else {
            (0.0, 0.0)
        };
        assert!(
            (alpha - hand_alpha).abs() <= 1e-15 * w / SPEED,
            "{name}: {alpha}"
        );
        assert!(
            (side - hand_side).abs() <= 1e-12 * hand_side.abs().max(1.0),
            "{name}: {side} vs {hand_side}"
        );
    }
}

#[test]
fn suspension_deflections_are_the_car_bodys_lift_by_hand() {
    // The car body lifted by dz (no rotation, nothing moving) on level straight track
    // stretches every air spring vertically by dz; the force of each element is its
    // stiffness times its deflection in its spring axes (no rate). 1e-12 of the force and
    // 1e-15 m of the deflection bound rounding.
    let mut sys = system(head_car(), Track::straight(), one_span(1e5), 0.0);
    let n = sys.n_dof();
    let car_body = 0;
    let dz = 3e-3;
    let mut q = vec![0.0; n];
    q[car_body * BODY_DOF + 1] = dz;
    let z = vec![0.0; n];
    let got = sample(
        &mut sys,
        &[],
        &["*.deflection.*", "suspension_force"],
        (0.0, &q, &z, &z),
    );
    for c in sys.train().connections() {
        for (k, axis) in ["along", "lateral", "vertical"].iter().enumerate() {
            let d = value(&got, &format!("{}.deflection.{axis}", c.name));
            let f = value(&got, &format!("{}.force.{axis}", c.name));
            let hand = c.stiffness[k] * d;
            assert!(
                (f - hand).abs() <= 1e-12 * hand.abs().max(1.0),
                "{}: {f} vs {hand}",
                c.name
            );
            if c.name.contains("air_spring") && *axis == "vertical" {
                assert!((d.abs() - dz).abs() < 1e-15, "{}: {d}", c.name);
            }
        }
    }
}

#[test]
fn a_tire_station_is_its_bogies_plus_its_offset_along_the_car_by_hand() {
    // On a 4 % grade an offset l along the car covers l / sqrt(1 + 0.04^2) of station.
    let grade = 0.04;
    let sys = system(
        head_car(),
        graded_and_canted(grade, 0.0),
        one_span(1e5),
        0.0,
    );
    let c = 1.0 / (1.0 + grade * grade).sqrt();
    let profile = &sys.track().profile;
    let (s, l) = (12.0, -7.5);
    let got = station_along_car(Some(profile), s, l);
    assert!((got - (s + l * c)).abs() < 1e-14);
    assert_eq!(station_along_car(None, s, l), s + l);
    // The coupled system places a bogie by the same rule.
    let train = sys.train();
    let bogie = front_bogie(&sys);
    let car_body = train.bodies()[0].station_offset;
    let along = train.bodies()[bogie].station_offset - car_body;
    let t = 0.7;
    let car = SPEED * t + car_body;
    assert!((sys.body_station(bogie, t) - (car + along * c)).abs() < 1e-12);
}

const CHANNELS_DOC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/channels.md");

#[test]
fn docs_channels_md_is_the_catalog() {
    let text = std::fs::read_to_string(CHANNELS_DOC).unwrap_or_default();
    assert!(
        text == channels_markdown(),
        "docs/channels.md: run `cargo test -p monorail-sim -- --ignored write_docs_channels_md`"
    );
}

/// Writes docs/channels.md from the catalog.
#[test]
#[ignore]
fn write_docs_channels_md() {
    std::fs::write(CHANNELS_DOC, channels_markdown()).unwrap();
}

#[test]
fn probes_are_read_from_toml_and_refused_out_of_range() {
    let ok = crate::Scenario::from_toml("[output]\nbeam_probes = [[1, 5.5], [2, 11]]\n").unwrap();
    let v = ok.validate().unwrap();
    assert_eq!(
        v.beam_probes(),
        [
            BeamProbe { span: 0, x: 5.5 },
            BeamProbe { span: 1, x: 11.0 }
        ]
    );
    let n = ok.route.n_spans;
    let bad = crate::Scenario::from_toml(&format!("[output]\nbeam_probes = [[{}, 1.0]]\n", n + 1))
        .and_then(|s| s.validate().map(|_| ()))
        .unwrap_err()
        .to_string();
    assert!(
        bad.starts_with("output.beam_probes[0]: must be [span, x] with span an integer in [1, "),
        "{bad}"
    );
}
