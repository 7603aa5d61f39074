//! One car in a crosswind on rigid straight smooth ground: the roll-moment statics of a
//! steady wind by hand, and the car body's response to a harmonic gust against the frequency
//! response of a linear model written here from the preset's values.

use std::f64::consts::PI;
use std::sync::Arc;

use monorail_beam::{Route, Section, Span, Theory};
use monorail_integrate::{Integrator, Method};
use monorail_sim::wind::{GustSpectrum, Wind, WindSpec};
use monorail_sim::{CouplingOptions, Surroundings, TrainOnRoute};
use monorail_track::Track;
use monorail_vehicle::{AeroCoefficients, BodyKind, CarParams, LoadCase, Train, TrainPreset};

const G: f64 = 9.81;
/// The train's speed (m/s): 40 km/h.
const SPEED: f64 = 40.0 / 3.6;
/// The mean wind (m/s), from the left across the track.
const WIND: f64 = 20.0;
const RHO: f64 = 1.225;

/// A route far beyond the run: the car stays on rigid ground.
fn far_route() -> Route {
    let s = Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02).unwrap();
    Route::new(
        vec![Span::new(22.0, s, Theory::Timoshenko, 2).unwrap()],
        1e5,
    )
    .unwrap()
}

/// The preset's intermediate car (tare): no pitching or yawing moment, so a crosswind moves
/// it sideways and rolls it only.
fn intermediate() -> CarParams {
    let p = TrainPreset::embedded("chongqing-line2").unwrap();
    let car = p.cars(LoadCase::AW0).unwrap().remove(1);
    let aero = car.aero.as_ref().unwrap();
    assert!(aero.yaw.iter().chain(&aero.pitch).all(|c| *c == 0.0));
    car
}

fn spec(ramp: f64) -> WindSpec {
    WindSpec {
        speed: WIND,
        direction: 0.5 * PI,
        ramp,
        air_density: RHO,
        turbulence_intensity: 0.0,
        length_scale: 80.0,
        spectrum: GustSpectrum::VonKarman,
    }
}

/// `car` alone at [`SPEED`] in `wind` (built by `wind` from the train).
fn system(car: CarParams, wind: impl FnOnce(&Train) -> Wind) -> TrainOnRoute {
    let train = Train::new(vec![car]).unwrap();
    let eq = train.static_equilibrium(G).unwrap();
    let opts = CouplingOptions {
        speed: SPEED,
        front_station: 0.0,
        shear_centre_depth: 0.75,
    };
    let wind = wind(&train);
    TrainOnRoute::with_surroundings(
        train,
        far_route(),
        Arc::new(Track::straight()),
        &eq,
        opts,
        Surroundings {
            joints: None,
            wind: Some(wind),
        },
    )
    .unwrap()
}

/// Run `sys` (Newmark at `dt`) to `t_end`, visiting every accepted state.
fn run(
    sys: &mut TrainOnRoute,
    dt: f64,
    t_end: f64,
    mut visit: impl FnMut(&mut TrainOnRoute, f64, &[f64], &[f64]),
) {
    let (q0, v0) = sys.initial_state();
    let method = Method::from_name("newmark").unwrap();
    let mut integ = Integrator::new(sys, method, dt, 0.0, &q0, &v0).unwrap();
    for _ in 0..(t_end / dt).round() as usize {
        integ.step(sys).unwrap();
        let s = integ.state();
        let (t, q, v) = (s.t, s.q.clone(), s.v.clone());
        visit(sys, t, &q, &v);
    }
}

/// The table `c` of `aero` at the yaw angle `psi` (rad, in [0, 90] degrees), linear between
/// its angles, by hand.
fn table(aero: &AeroCoefficients, c: &[f64], psi: f64) -> f64 {
    let d = psi.to_degrees();
    let a = &aero.yaw_deg;
    let k = (0..a.len() - 1).find(|&k| d <= a[k + 1]).unwrap();
    c[k] + (d - a[k]) / (a[k + 1] - a[k]) * (c[k + 1] - c[k])
}

/// Side force, lift (N) and rolling moment about the running surface (N m) of a wind `u`
/// from the left on `aero` at [`SPEED`], by hand: `psi = atan(u / V)`, `q = rho (u^2 + V^2)
/// / 2`.
fn hand_load(aero: &AeroCoefficients, u: f64) -> [f64; 3] {
    let psi = u.atan2(SPEED);
    let q = 0.5 * RHO * (u * u + SPEED * SPEED) * aero.reference_area;
    [
        q * table(aero, &aero.side, psi),
        q * table(aero, &aero.lift, psi),
        q * aero.reference_length * table(aero, &aero.roll, psi),
    ]
}

#[test]
fn in_a_steady_crosswind_the_tire_forces_balance_the_rolling_moment_about_the_track_axis() {
    // Statics of the whole car about the track axis (the running surface's centreline, x
    // forward, y left, z up) once the ramp's transient is gone, every force at its point of
    // application by hand: every tire's force on its bogie at its contact point (running
    // tires at y = +-running_tire_y on the surface, guide and stabilizing wheels on the faces
    // y = +-beam_half_width at their heights: the preset's geometry) carried by its bogie's
    // sway; the weights at the bodies' displaced centres of gravity (`-m g y`); the couple
    // of the air springs' static loads across their lateral shear (the model's springs carry
    // their static load as a dead load at both ends, so the pair sheared by `D_y` is a couple
    // `F_0 D_y`); the wind's rolling moment about the running surface (`M_x`, with its side
    // force and lift at the car body's displaced centre of gravity). Their sum is zero. The
    // lateral dampers' and side wheels' radial damping at ten times the preset's settle the
    // sway within the run (statics unchanged). Measured: weights +42 % of the wind's moment,
    // air springs' couple -20 %, contact points' sway -6 %; residual -0.70 % of it, the same
    // at 16 s and 24 s (no transient left): the second-order terms the model's rest-pose
    // Jacobians leave out, the suspension's and tires' dynamic forces (the side force, 15 kN)
    // times the displacements (1 cm), ~150 N m. Tolerance 1 %.
    let mut car = intermediate();
    car.lateral_damper *= 10.0;
    car.guide_wheel.radial_damping *= 10.0;
    car.stabilizing_wheel.radial_damping *= 10.0;
    let aero = car.aero.clone().unwrap();
    let geometry = car.geometry;
    let (m_c, h_c) = (car.car_body.mass, car.car_body_cg_height);
    let mut sys = system(car, |train| Wind::new(spec(2.0), train, 30.0, 1).unwrap());
    let (q0, _) = sys.initial_state();
    let t_end = 16.0;
    let mut last = (Vec::new(), Vec::new());
    run(&mut sys, 2e-3, t_end, |_, _, q, v| {
        last = (q.to_vec(), v.to_vec());
    });
    let (q, v) = last;
    let forces = sys.tire_force_vectors(t_end, &q, &v);
    let train = sys.train().clone();
    let mut tires = 0.0;
    for (tire, f) in train.tires().iter().zip(&forces) {
        let side = tire.offset[1].signum();
        let (y, z) = match tire.kind {
            monorail_contact::TireKind::Running => (side * geometry.running_tire_y, 0.0),
            monorail_contact::TireKind::Guide => {
                (side * geometry.beam_half_width, geometry.guide_wheel_height)
            }
            monorail_contact::TireKind::Stabilizing => (
                side * geometry.beam_half_width,
                geometry.stabilizing_wheel_height,
            ),
        };
        // The contact point carried by its bogie's sway: `u = G(r) q_b` at `r = (., y, z -
        // h_b)` from the bogie's centre of gravity.
        let b = tire.body * 5;
        let rz = z - geometry.bogie_cg_height;
        let (uy, uz) = (q[b] - q[b + 2] * rz, q[b + 1] - q0[b + 1] + q[b + 2] * y);
        tires += (y + uy) * f[2] - (z + uz) * f[1];
    }
    let mut weights = 0.0;
    let mut car_body = 0;
    for (b, body) in train.bodies().iter().enumerate() {
        weights -= body.inertia.mass * G * q[b * 5];
        if body.kind == BodyKind::CarBody {
            car_body = b;
        }
    }
    let o = car_body * 5;
    // The air springs' static loads, half the car body's weight over each bogie, press up on
    // the car body at its spring seats and down on the bogie at its own: sheared sideways by
    // `D_y`, the two ends' lateral offset, the pair is a couple `F_0 D_y`.
    let mut springs = 0.0;
    for (b, body) in train.bodies().iter().enumerate() {
        if let BodyKind::Bogie(_) = body.kind {
            let h = geometry.air_spring_height;
            let top = q[o] - q[o + 2] * (h - h_c);
            let bottom = q[b * 5] - q[b * 5 + 2] * (h - geometry.bogie_cg_height);
            springs += 0.5 * m_c * G * (top - bottom);
        }
    }
    let [side, lift, roll] = hand_load(&aero, WIND);
    let wind = roll + q[o] * lift - (q[o + 1] - q0[o + 1]) * side;
    let total = tires + weights + springs + wind;
    eprintln!(
        "tires {tires:.1} N m, weights {weights:.1} N m, air springs {springs:.1} N m, \
         wind {wind:.1} N m (M_x {roll:.1}): residual {total:.2} N m ({:.2e} of the wind's)",
        total / wind
    );
    // Each term matters: more than the tolerance.
    assert!(
        weights.abs().min(springs.abs()) > 0.1 * wind.abs(),
        "{weights}, {springs}"
    );
    assert!(total.abs() < 1e-2 * wind.abs(), "residual {total} N m");
}
