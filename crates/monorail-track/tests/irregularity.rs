//! Seeded profile synthesis: variance against the discrete sum of its harmonics, the PSD's
//! integral, reproducibility.

use monorail_track::{Psd, Synthesis, synthesize};
use std::f64::consts::PI;

#[test]
fn sample_variance_over_a_full_period_equals_the_discrete_sum_to_round_off() {
    // Harmonics on the exact grid Omega_k = (10 + k) 2 pi / P (band chosen so), samples
    // covering one period P: the cosines are orthogonal on the grid, so mean(r^2) equals
    // sum A_k^2 / 2 up to rounding (1e-12 relative).
    let period = 200.0;
    let d_omega = 2.0 * PI / period;
    let n = 400;
    let lo = 10.5 * d_omega;
    let hi = lo + n as f64 * d_omega;
    let running = Psd::preset("running").unwrap();
    let omega: Vec<f64> = (0..=50).map(|i| lo + (hi - lo) * i as f64 / 50.0).collect();
    let g: Vec<f64> = omega
        .iter()
        .map(|&w| running.eval(w.clamp(running.band().0, running.band().1)))
        .collect();
    let psd = Psd::table(omega, g).unwrap();
    let m = 4096;
    let dx = period / m as f64;
    let p = synthesize(
        &psd,
        0.0,
        period,
        dx,
        7,
        Synthesis {
            harmonics: n,
            jitter: false,
            scale: 1.0,
        },
    )
    .unwrap();
    let mean_sq: f64 = p.values[..m].iter().map(|v| v * v).sum::<f64>() / m as f64;
    let mean: f64 = p.values[..m].iter().sum::<f64>() / m as f64;
    assert!(mean.abs() < 1e-12 * mean_sq.sqrt());
    assert!(
        (mean_sq / p.discrete_variance() - 1.0).abs() < 1e-12,
        "{mean_sq} vs {}",
        p.discrete_variance()
    );
}

#[test]
fn discrete_variance_approaches_the_psd_integral() {
    // sum G(Omega_k) dOmega is the midpoint rule of int G: with 2000 bins its error is
    // ~ (dOmega^2 / 24) |G''| relative, below 1e-3 here.
    let psd = Psd::preset("guide").unwrap();
    let (lo, hi) = psd.band();
    let p = synthesize(
        &psd,
        0.0,
        10.0,
        0.05,
        1,
        Synthesis {
            harmonics: 2000,
            jitter: false,
            scale: 1.0,
        },
    )
    .unwrap();
    let fine = 400_000;
    let h = (hi - lo) / fine as f64;
    let integral: f64 = (0..fine)
        .map(|k| psd.eval(lo + (k as f64 + 0.5) * h) * h)
        .sum();
    assert!((p.discrete_variance() / integral - 1.0).abs() < 1e-3);
}

#[test]
fn the_same_seed_gives_the_same_profile_and_different_seeds_different_ones() {
    let psd = Psd::preset("running").unwrap();
    let s = Synthesis::default();
    let a = synthesize(&psd, 0.0, 300.0, 0.05, 42, s).unwrap();
    let b = synthesize(&psd, 0.0, 300.0, 0.05, 42, s).unwrap();
    let c = synthesize(&psd, 0.0, 300.0, 0.05, 43, s).unwrap();
    assert!(
        a.values
            .iter()
            .zip(&b.values)
            .all(|(x, y)| x.to_bits() == y.to_bits())
    );
    let diff = a
        .values
        .iter()
        .zip(&c.values)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let rms = (a.discrete_variance()).sqrt();
    assert!(diff > rms, "different seeds must give different profiles");
}

#[test]
fn bad_synthesis_inputs_name_the_field() {
    let psd = Psd::preset("running").unwrap();
    let s = Synthesis::default();
    let err = synthesize(&psd, 0.0, 100.0, 0.5, 1, s)
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("dx: must be <= pi / Omega_u"), "{err}");
    assert!(
        Psd::preset("nope")
            .unwrap_err()
            .to_string()
            .starts_with("psd: must be one of")
    );
    assert!(
        Psd::table(vec![1.0, 0.5], vec![1.0, 1.0])
            .unwrap_err()
            .to_string()
            .starts_with("psd.table.omega[1]")
    );
}
