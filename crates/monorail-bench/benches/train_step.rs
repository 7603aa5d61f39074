//! The coupled train: one integrator step with the six-car train over ten 22 m spans
//! (10 modes per direction, 40 km/h, the default compound alignment with irregularities), from
//! one fixed state per iteration so the figure does not drift as the train moves; the kernels
//! of a step (force evaluation, coupling rates, exact beam-block advance); and a full run until
//! the train has left the last span.

use std::time::{Duration, Instant};

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use monorail_integrate::exact_blocks::ExactBlocks;
use monorail_integrate::{Integrator, Method, SecondOrderSystem};
use monorail_sim::{CouplingOptions, Scenario, TrainOnRoute, simulate};

/// The default scenario's model with the train's front 60 m onto the route (all six cars on
/// spans), advanced 200 steps from rest so that every coordinate is non-trivial.
fn loaded_system(method: &str) -> (TrainOnRoute, Vec<f64>, Vec<f64>) {
    let b = Scenario::default().build().unwrap();
    let eq = b.train.static_equilibrium(b.gravity).unwrap();
    let opts = CouplingOptions {
        speed: b.speed,
        front_station: b.route.start() + 60.0,
        shear_centre_depth: b.shear_centre_depth,
    };
    let mut sys = TrainOnRoute::new(b.train, b.route, b.track, &eq, opts).unwrap();
    let (q0, v0) = sys.initial_state();
    let mut integ = Integrator::new(
        &mut sys,
        Method::from_name(method).unwrap(),
        b.dt,
        0.0,
        &q0,
        &v0,
    )
    .unwrap();
    for _ in 0..200 {
        integ.step(&mut sys).unwrap();
    }
    let (q, v) = (integ.state().q.clone(), integ.state().v.clone());
    (sys, q, v)
}

fn bench(c: &mut Criterion) {
    for method in ["zhai", "newmark"] {
        let (mut sys, q, v) = loaded_system(method);
        let dt = Scenario::default().solver.step();
        let m = Method::from_name(method).unwrap();
        // Each timed step starts from the same state: a fresh integrator, one untimed step
        // (the implicit one factorises there), then the timed, steady-state step.
        c.bench_function(&format!("train_step/6_cars_10_spans/{method}"), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let mut integ = Integrator::new(&mut sys, m, dt, 200.0 * dt, &q, &v).unwrap();
                    integ.step(&mut sys).unwrap();
                    let start = Instant::now();
                    integ.step(&mut sys).unwrap();
                    total += start.elapsed();
                }
                total
            })
        });
    }
    // The kernels, from the same fixed state: one force evaluation (every tire's contact and
    // law, every suspension connection, the loads on the beam), the coupling rates the
    // explicit step uses instead, and the exact advance of the beam's modal blocks.
    let (mut sys, q, v) = loaded_system("zhai");
    let n = sys.n_dof();
    let mut f = vec![0.0; n];
    let t = 200.0 * Scenario::default().solver.step();
    c.bench_function("kernels/force_evaluation", |b| {
        b.iter(|| sys.force(t, black_box(&q), black_box(&v), &mut f))
    });
    c.bench_function("kernels/coupling_rates", |b| {
        b.iter(|| sys.coupling_rates(t, black_box(&q), black_box(&v), &mut f))
    });
    sys.force(t, &q, &v, &mut f);
    sys.solve_mass(&mut f);
    let blocks = sys.linear_blocks();
    let mut exact =
        ExactBlocks::new(&blocks, Scenario::default().solver.step(), &q, &v, &f).unwrap();
    let (mut qb, mut vb, mut ab) = (q.clone(), v.clone(), f.clone());
    c.bench_function("kernels/exact_beam_blocks_step", |b| {
        b.iter(|| {
            exact.step(&mut qb, &mut vb, true);
            ab.copy_from_slice(&f);
            exact.take_acceleration(&mut qb, &mut vb, black_box(&mut ab));
        })
    });
    let mut group = c.benchmark_group("full_run");
    group.sample_size(10);
    group.bench_function("default_scenario/zhai", |b| {
        b.iter(|| simulate(&Scenario::default()).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
