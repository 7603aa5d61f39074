//! The train on rigid track: static equilibrium, natural modes against the check figures of
//! PARAMETERS.md and against a hand-built reduced model.

use monorail_contact::TireKind;
use monorail_vehicle::{LoadCase, Train, TrainPreset, rigid_track_modes};

/// Sum of the running tires' static forces (N).
fn running_load(t: &Train, eq: &monorail_vehicle::StaticEquilibrium) -> f64 {
    t.tires()
        .iter()
        .zip(&eq.tire_forces)
        .filter(|(tire, _)| tire.kind == TireKind::Running)
        .map(|(_, f)| f)
        .sum()
}

fn train(load: LoadCase) -> Train {
    Train::new(
        TrainPreset::embedded("chongqing-line2")
            .unwrap()
            .cars(load)
            .unwrap(),
    )
    .unwrap()
}

#[test]
fn running_tire_loads_sum_to_the_weight_and_side_wheels_hold_their_preloads() {
    for load in [LoadCase::AW0, LoadCase::AW3] {
        let t = train(load);
        let eq = t.static_equilibrium(9.81).unwrap();
        let weight: f64 = t.bodies().iter().map(|b| b.inertia.mass * 9.81).sum();
        let running = running_load(&t, &eq);
        // Equilibrium of vertical forces: exact up to the linear solve's rounding.
        assert!(
            (running / weight - 1.0).abs() < 1e-10,
            "{running} vs {weight}"
        );
        for (car, params) in t.cars().iter().enumerate() {
            // Symmetric car: every running tire carries (m_bogie + m_body / 2) g / 4.
            let each = (params.bogie.mass + 0.5 * params.car_body.mass) * 9.81 / 4.0;
            for (tire, f) in t.tires().iter().zip(&eq.tire_forces) {
                if t.bodies()[tire.body].car != car {
                    continue;
                }
                match tire.kind {
                    TireKind::Running => assert!((f / each - 1.0).abs() < 1e-9),
                    // Left/right symmetric: gravity moves nothing laterally.
                    _ => assert!((f / tire.params.preload - 1.0).abs() < 1e-9),
                }
            }
        }
    }
}

/// The lowest mode whose label matches; "bogie" labels match either bogie, because the front
/// and rear bogies of a car are identical and which of the pair dominates a mode is round-off.
fn frequency_of(modes: &[monorail_vehicle::VehicleMode], label: &str) -> f64 {
    let matches = |m: &str| {
        m == label || (label.contains(" bogie 1 ") && m == label.replace(" bogie 1 ", " bogie 2 "))
    };
    modes
        .iter()
        .find(|m| matches(&m.label))
        .unwrap_or_else(|| {
            panic!(
                "no mode {label}; have {:?}",
                modes.iter().map(|m| &m.label).collect::<Vec<_>>()
            )
        })
        .frequency
}

#[test]
fn rigid_track_modes_reproduce_the_check_figures() {
    let modes = rigid_track_modes(&train(LoadCase::AW0), 9.81).unwrap();
    assert_eq!(modes.len(), 90);
    // PARAMETERS.md check figures: body bounce ~1.15 Hz, pitch ~1.3 Hz, bogie bounce ~5.8 Hz.
    // "About" is read as within 8 % (the figures are quoted to two digits and were estimated
    // from uncoupled one-degree-of-freedom formulas). The lateral-plane figures (roll ~1.1 Hz,
    // bogie lateral ~5.8 Hz) are uncoupled estimates that the coupled model does not reproduce
    // (lateral air-spring and guide/stabilizing-wheel forces act below the centres of gravity
    // and couple lateral motion with roll): see docs/vehicle-model.md, and the test below.
    for (label, expected) in [
        ("MCF car body bounce", 1.15),
        ("MCF car body pitch", 1.3),
        ("MCF bogie 1 bounce", 5.8),
    ] {
        let f = frequency_of(&modes, label);
        assert!(
            (f / expected - 1.0).abs() < 0.08,
            "{label}: {f:.3} Hz vs {expected}"
        );
    }
}

#[test]
fn car_body_bounce_matches_a_hand_built_two_mass_model() {
    // By symmetry the car body's bounce couples only with the in-phase bounce of its two
    // bogies: M = diag(m_c, 2 m_b), K = [[4 k_z, -4 k_z], [-4 k_z, 4 k_z + 8 k_t]] (4 air
    // springs, 8 running tires). Its two roots must appear among the train's modes exactly.
    let t = train(LoadCase::AW0);
    let car = &t.cars()[1];
    let (mc, mb) = (car.car_body.mass, car.bogie.mass);
    let kz = 4.0 * car.air_spring_stiffness[2];
    let kt = 8.0 * car.running_tire.radial_stiffness;
    let (a, b, c, d) = (kz / mc, -kz / mc, -kz / (2.0 * mb), (kz + kt) / (2.0 * mb));
    let tr = a + d;
    let det = a * d - b * c;
    let disc = (tr * tr / 4.0 - det).sqrt();
    let roots =
        [tr / 2.0 - disc, tr / 2.0 + disc].map(|w2| w2.sqrt() / (2.0 * std::f64::consts::PI));
    let modes = rigid_track_modes(&t, 9.81).unwrap();
    for f in roots {
        let nearest = modes
            .iter()
            .map(|m| (m.frequency - f).abs())
            .fold(f64::INFINITY, f64::min);
        // Eigen-solver accuracy on a 90x90 symmetric matrix: ~1e-12 relative.
        assert!(
            nearest < 1e-9 * f,
            "{f} Hz not found (nearest gap {nearest})"
        );
    }
}

#[test]
fn lateral_plane_check_figures_are_the_uncoupled_estimates_not_the_coupled_modes() {
    // The check figures follow from uncoupled formulas: roll on the air springs with gravity,
    // sqrt((4 k_z b_s^2 - m g h) / I_roll), and bogie lateral on its six side wheels,
    // sqrt(6 k_side / m_b). Reproduce them (within 8 %) from the preset, then show that the
    // coupled model's roll-dominated and bogie-lateral-dominated modes lie elsewhere (a
    // finding about PARAMETERS.md, recorded in docs/vehicle-model.md).
    let t = train(LoadCase::AW0);
    let car = &t.cars()[0];
    let g = &car.geometry;
    let h = car.car_body_cg_height - g.air_spring_height;
    let k_roll = 4.0 * car.air_spring_stiffness[2] * g.air_spring_lateral_offset.powi(2)
        - car.car_body.mass * 9.81 * h;
    let roll = (k_roll / car.car_body.roll_inertia).sqrt() / (2.0 * std::f64::consts::PI);
    let lateral = (6.0 * car.guide_wheel.radial_stiffness / car.bogie.mass).sqrt()
        / (2.0 * std::f64::consts::PI);
    assert!((roll / 1.1 - 1.0).abs() < 0.08, "{roll}");
    assert!((lateral / 5.8 - 1.0).abs() < 0.08, "{lateral}");
    let modes = rigid_track_modes(&t, 9.81).unwrap();
    let coupled_roll = frequency_of(&modes, "MCF car body roll");
    let coupled_lateral = frequency_of(&modes, "MCF bogie 1 lateral");
    assert!(coupled_roll > 1.2 * roll, "{coupled_roll} vs {roll}");
    assert!(
        coupled_lateral < 0.7 * lateral,
        "{coupled_lateral} vs {lateral}"
    );
}

#[test]
fn geometric_stiffness_is_the_hessian_of_the_exact_load_potential() {
    // V(angles) = -F . (R(angles) r - r) with the exact rotation R = exp([angles]x) (Rodrigues);
    // its Hessian at zero by central differences (step 1e-4: truncation ~1e-8 relative, well
    // under the 1e-5 bound) must equal the closed form.
    use monorail_vehicle::force_geometric_stiffness;
    let f = [3.0e3, -2.0e3, 4.0e4];
    let r = [1.3, -0.425, -0.5];
    let potential = |a: [f64; 3]| -> f64 {
        let th = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        let rr = if th == 0.0 {
            r
        } else {
            let k = a.map(|x| x / th);
            let kxr = [
                k[1] * r[2] - k[2] * r[1],
                k[2] * r[0] - k[0] * r[2],
                k[0] * r[1] - k[1] * r[0],
            ];
            let kdr = k[0] * r[0] + k[1] * r[1] + k[2] * r[2];
            [0, 1, 2].map(|i| r[i] * th.cos() + kxr[i] * th.sin() + k[i] * kdr * (1.0 - th.cos()))
        };
        -(0..3).map(|i| f[i] * (rr[i] - r[i])).sum::<f64>()
    };
    let h = 1e-4;
    let k = force_geometric_stiffness(f, r);
    for i in 0..3 {
        for j in 0..3 {
            let at = |si: f64, sj: f64| {
                let mut a = [0.0; 3];
                a[i] += si * h;
                a[j] += sj * h;
                potential(a)
            };
            let hess =
                (at(1.0, 1.0) - at(1.0, -1.0) - at(-1.0, 1.0) + at(-1.0, -1.0)) / (4.0 * h * h);
            let scale = 4.0e4;
            assert!(
                (hess - k[i][j]).abs() < 1e-5 * scale,
                "({i},{j}): {hess} vs {}",
                k[i][j]
            );
        }
    }
}

#[test]
fn running_tire_preloads_enter_the_equilibrium_and_loads_still_sum_to_the_weight() {
    // A running-tire preload is a prestressed spring: equilibrium must include it, so the
    // tires still carry exactly the weight (a missing G' n P0 would add 4 P0 per bogie).
    let mut cars = TrainPreset::embedded("chongqing-line2")
        .unwrap()
        .cars(LoadCase::AW0)
        .unwrap();
    cars.truncate(1);
    cars[0].running_tire.preload = 40e3;
    let t = Train::new(cars).unwrap();
    let eq = t.static_equilibrium(9.81).unwrap();
    let weight: f64 = t.bodies().iter().map(|b| b.inertia.mass * 9.81).sum();
    let running = running_load(&t, &eq);
    assert!(
        (running / weight - 1.0).abs() < 1e-10,
        "{running} vs {weight}"
    );
}
