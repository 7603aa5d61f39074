//! One integrator step of a multi-span route: ten 22 m Chongqing spans, 10 modes per
//! direction (Timoshenko: 80 coordinates per span, 800 in all), under 24 moving point loads
//! (the running tires of a six-car train), for each integrator.

use criterion::{Criterion, criterion_group, criterion_main};
use monorail_beam::{PointLoad, Route, Section, Span, Theory};
use monorail_integrate::{Integrator, Method};
use monorail_sim::{MovingLoad, MovingLoads};

fn system() -> MovingLoads {
    let section = Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02).unwrap();
    let spans = (0..10)
        .map(|_| Span::new(22.0, section, Theory::Timoshenko, 10).unwrap())
        .collect();
    let route = Route::new(spans, 0.0).unwrap();
    // 6 cars x 2 bogies x 2 axles, axles 1.5 m apart, bogies 9.6 m apart, cars 14.8 m long.
    let mut loads = Vec::new();
    for car in 0..6 {
        for bogie in 0..2 {
            for axle in 0..2 {
                let s = 90.0 - (car as f64 * 14.8 + bogie as f64 * 9.6 + axle as f64 * 1.5);
                loads.push(MovingLoad {
                    initial_station: s,
                    load: PointLoad {
                        fz: -80e3,
                        fy: 2e3,
                        torque: 1e3,
                        ..PointLoad::default()
                    },
                });
            }
        }
    }
    MovingLoads::new(route, loads, 40.0 / 3.6)
}

fn bench(c: &mut Criterion) {
    for name in ["zhai", "newmark"] {
        let mut sys = system();
        let n = sys.route().n_dof();
        let zeros = vec![0.0; n];
        let method = Method::from_name(name).unwrap();
        let mut integ = Integrator::new(&mut sys, method, 1e-4, 0.0, &zeros, &zeros).unwrap();
        c.bench_function(&format!("route_step/10_spans_24_loads/{name}"), |b| {
            b.iter(|| integ.step(&mut sys).unwrap())
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
