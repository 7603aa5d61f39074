//! Mode-shape evaluation at a contact station: the Chebyshev recurrence against one libm
//! `sin`/`cos` per mode, and the full projection of a point load onto a span's modes.

use criterion::{Criterion, criterion_group, criterion_main};
use monorail_beam::{ModeShapes, PointLoad, Section, Span, Theory};
use std::hint::black_box;

fn direct(theta: f64, sin: &mut [f64], cos: &mut [f64]) {
    for (n, (s, c)) in sin.iter_mut().zip(cos.iter_mut()).enumerate() {
        let (a, b) = ((n + 1) as f64 * theta).sin_cos();
        *s = a;
        *c = b;
    }
}

fn bench(c: &mut Criterion) {
    for n in [10usize, 50] {
        let mut shapes = ModeShapes::new(n);
        let (mut s, mut co) = (vec![0.0; n], vec![0.0; n]);
        let mut x = 0.0;
        c.bench_function(&format!("mode_shapes/recurrence/{n}"), |b| {
            b.iter(|| {
                x = (x + 0.37) % 22.0;
                shapes.evaluate(22.0, black_box(x));
                black_box(&shapes.sin);
            })
        });
        c.bench_function(&format!("mode_shapes/direct_sin_cos/{n}"), |b| {
            b.iter(|| {
                x = (x + 0.37) % 22.0;
                direct(black_box(x) * std::f64::consts::PI / 22.0, &mut s, &mut co);
                black_box(&s);
            })
        });
    }
    let section = Section::rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02).unwrap();
    let span = Span::new(22.0, section, Theory::Timoshenko, 10).unwrap();
    let mut shapes = ModeShapes::new(10);
    let mut f = vec![0.0; span.n_dof()];
    let load = PointLoad {
        fx: 1.0,
        fy: 2.0,
        fz: -3.0,
        torque: 0.5,
        moment_vertical: 0.1,
        moment_lateral: 0.2,
    };
    let mut x = 0.0;
    c.bench_function("point_load/evaluate_and_project/10_modes", |b| {
        b.iter(|| {
            x = (x + 0.37) % 22.0;
            shapes.evaluate(22.0, black_box(x));
            span.add_point_load(&shapes, &load, &mut f);
            black_box(&f);
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
