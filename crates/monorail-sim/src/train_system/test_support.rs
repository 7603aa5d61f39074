//! Small systems for the unit tests of the coupled model's rooms: the default preset's head
//! car alone on a level, graded or canted straight track, over rigid ground or one short span.

use std::sync::Arc;

use monorail_beam::{Route, Section, Span, Theory};
use monorail_track::{CantRamp, Element, HorizontalAlignment, Track, VerticalProfile};
use monorail_vehicle::{CarParams, LoadCase, Train, TrainPreset};

use super::{CouplingOptions, TrainOnRoute};

pub const GRAVITY: f64 = 9.81;
pub const SPEED: f64 = 10.0;
pub const SHEAR_CENTRE_DEPTH: f64 = 0.75;

/// The default preset's head car (tare load).
pub fn head_car() -> CarParams {
    let p = TrainPreset::embedded("chongqing-line2").unwrap();
    p.cars(LoadCase::AW0).unwrap().remove(0)
}

/// `car` without any damper, creep or aligning stiffness: only springs remain.
pub fn undamped(mut car: CarParams) -> CarParams {
    car.air_spring_damping = [0.0; 3];
    car.lateral_damper = 0.0;
    for t in [
        &mut car.running_tire,
        &mut car.guide_wheel,
        &mut car.stabilizing_wheel,
    ] {
        t.radial_damping = 0.0;
        t.cornering_stiffness = 0.0;
        t.aligning_stiffness = 0.0;
        t.longitudinal_stiffness = 0.0;
    }
    car
}

/// One 22 m Euler span (2 modes per block) starting at station `start`; `start` far ahead of
/// the car (1e5 m) leaves it on rigid ground.
pub fn one_span(start: f64) -> Route {
    let s = Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.0).unwrap();
    Route::new(
        vec![Span::new(22.0, s, Theory::EulerBernoulli, 2).unwrap()],
        start,
    )
    .unwrap()
}

/// A straight track rising at `grade` from elevation 0 at station 0, canted by `cant` (rad)
/// from station -200 to 800 m: an arc of radius 1e12 m, whose curvature (1e-12 /m) moves a
/// point 1.5 m ahead by 1e-12 m, far below every tolerance here.
pub fn graded_and_canted(grade: f64, cant: f64) -> Track {
    let mut track = Track::straight();
    track.plan = HorizontalAlignment::new(
        -200.0,
        &[Element::Arc {
            length: 1000.0,
            radius: 1e12,
            cant,
        }],
        CantRamp::Linear,
        false,
    )
    .unwrap();
    track.profile = VerticalProfile::new(0.0, 0.0, grade, &[], false).unwrap();
    track
}

/// `car` alone on `track` over `route`, its front at `front_station` at t = 0.
pub fn system(car: CarParams, track: Track, route: Route, front_station: f64) -> TrainOnRoute {
    let train = Train::new(vec![car]).unwrap();
    let eq = train.static_equilibrium(GRAVITY).unwrap();
    let opts = CouplingOptions {
        speed: SPEED,
        front_station,
        shear_centre_depth: SHEAR_CENTRE_DEPTH,
    };
    TrainOnRoute::new(train, route, Arc::new(track), &eq, opts).unwrap()
}

/// `car` on level straight track with its front bogie's centre 9 m into the 22 m span of
/// [`one_span`] (its tires on the span, the rear bogie's on rigid ground behind it) at t = 0.
pub fn front_bogie_on_span(car: CarParams) -> TrainOnRoute {
    let train = Train::new(vec![car.clone()]).unwrap();
    let bogie = train
        .bodies()
        .iter()
        .find(|b| b.kind == monorail_vehicle::BodyKind::Bogie(1))
        .unwrap()
        .station_offset;
    system(car, Track::straight(), one_span(bogie - 9.0), 0.0)
}

/// The index of the front bogie among the bodies.
pub fn front_bogie(sys: &TrainOnRoute) -> usize {
    sys.train()
        .bodies()
        .iter()
        .position(|b| b.kind == monorail_vehicle::BodyKind::Bogie(1))
        .unwrap()
}
