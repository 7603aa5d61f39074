//! Spectra, a zero-phase low-pass and statistics of a signal.

use std::cell::RefCell;

use realfft::RealFftPlanner;
use realfft::num_complex::Complex;

use crate::error::{EvalError, check_signal};
use crate::sperling::Window;

/// Peak, extremes and RMS of a signal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stats {
    pub max_abs: f64,
    pub max: f64,
    pub min: f64,
    pub mean: f64,
    /// About zero (not about the mean).
    pub rms: f64,
}

/// Statistics of `signal` (all NaN for an empty signal).
pub fn stats(signal: &[f64]) -> Stats {
    if signal.is_empty() {
        return Stats {
            max_abs: f64::NAN,
            max: f64::NAN,
            min: f64::NAN,
            mean: f64::NAN,
            rms: f64::NAN,
        };
    }
    let n = signal.len() as f64;
    let (mut max, mut min, mut sum, mut sq) = (f64::NEG_INFINITY, f64::INFINITY, 0.0, 0.0);
    for &x in signal {
        max = max.max(x);
        min = min.min(x);
        sum += x;
        sq += x * x;
    }
    Stats {
        max_abs: max.abs().max(min.abs()),
        max,
        min,
        mean: sum / n,
        rms: (sq / n).sqrt(),
    }
}

thread_local! {
    /// One planner per thread: it keeps the plans (twiddles, Bluestein kernels) of the lengths
    /// seen, which cost as much to make as several transforms of a record's length. A plan
    /// computes the same transform whether new or cached, so results do not depend on it.
    static PLANNER: RefCell<RealFftPlanner<f64>> = RefCell::new(RealFftPlanner::new());
}

/// Real FFT of `x` (length n): the n/2 + 1 complex lines, unnormalized.
pub(crate) fn rfft(x: &[f64]) -> Vec<Complex<f64>> {
    let plan = PLANNER.with(|p| p.borrow_mut().plan_fft_forward(x.len()));
    let mut input = x.to_vec();
    let mut out = plan.make_output_vec();
    plan.process(&mut input, &mut out)
        .expect("buffers made by the plan have its lengths");
    out
}

/// Inverse of [`rfft`] for a length-`n` signal, normalized (1/n).
pub(crate) fn irfft(mut spectrum: Vec<Complex<f64>>, n: usize) -> Vec<f64> {
    let plan = PLANNER.with(|p| p.borrow_mut().plan_fft_inverse(n));
    // The DC line (and the Nyquist line of an even length) of a real signal are real; the
    // weighting may have left rounding in their imaginary parts.
    spectrum[0].im = 0.0;
    if n.is_multiple_of(2) {
        let last = spectrum.len() - 1;
        spectrum[last].im = 0.0;
    }
    let mut out = plan.make_output_vec();
    plan.process(&mut spectrum, &mut out)
        .expect("buffers made by the plan have its lengths");
    let scale = 1.0 / n as f64;
    out.iter_mut().for_each(|x| *x *= scale);
    out
}

/// Factor of line `k` of a length-`n` real FFT in a single-sided sum: 2, except the
/// Nyquist line of an even length, which has no mirror image.
#[inline]
pub(crate) fn one_sided(n: usize, k: usize) -> f64 {
    if n.is_multiple_of(2) && k == n / 2 {
        1.0
    } else {
        2.0
    }
}

/// Remove the mean of `x` in place (a whole-period harmonic is left exactly as it is).
pub(crate) fn remove_mean(x: &mut [f64]) {
    if x.is_empty() {
        return;
    }
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    x.iter_mut().for_each(|v| *v -= mean);
}

/// Window weights and their coherent gain (mean of the weights).
pub(crate) fn window(kind: Window, n: usize) -> (Vec<f64>, f64) {
    match kind {
        Window::Rectangular => (vec![1.0; n], 1.0),
        Window::Hann => {
            // Periodic Hann: exact coherent gain 1/2 and no scalloping at bin centres.
            let w: Vec<f64> = (0..n)
                .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos())
                .collect();
            (w, 0.5)
        }
    }
}

/// Single-sided amplitude spectrum of `signal` after removing its mean: frequencies
/// (Hz) and peak amplitudes (units of the signal), lines 1..=n/2. A sine of amplitude `A` at a
/// line frequency reads `A` (with either window).
pub fn amplitude_spectrum(
    signal: &[f64],
    sample_rate: f64,
    window_kind: Window,
) -> Result<(Vec<f64>, Vec<f64>), EvalError> {
    check_signal(signal, sample_rate, 4)?;
    let n = signal.len();
    let (w, gain) = window(window_kind, n);
    let mut x = signal.to_vec();
    remove_mean(&mut x);
    x.iter_mut().zip(&w).for_each(|(v, w)| *v *= w);
    let spec = rfft(&x);
    let (mut f, mut a) = (Vec::with_capacity(n / 2), Vec::with_capacity(n / 2));
    for (k, c) in spec.iter().enumerate().skip(1) {
        let two = one_sided(n, k);
        f.push(k as f64 * sample_rate / n as f64);
        a.push(two * c.norm() / (n as f64 * gain));
    }
    Ok((f, a))
}

/// Zero-phase low-pass: the magnitude of an 8th-order Butterworth, `1 / sqrt(1 + (f/fc)^16)`
/// (the response of a 4th-order Butterworth run forwards and backwards), applied to the
/// spectrum of the signal extended by its mirror image (so the record's ends meet without a
/// jump). Within about `2 / cutoff` seconds of either end the result carries end effects.
pub fn lowpass(signal: &[f64], sample_rate: f64, cutoff: f64) -> Result<Vec<f64>, EvalError> {
    check_signal(signal, sample_rate, 2)?;
    if !(cutoff.is_finite() && cutoff > 0.0 && cutoff < 0.5 * sample_rate) {
        return Err(EvalError::invalid(
            "cutoff",
            &format!(
                "> 0 and below the Nyquist frequency {} Hz",
                0.5 * sample_rate
            ),
            cutoff,
        ));
    }
    let n = signal.len();
    let mut x = Vec::with_capacity(2 * n);
    x.extend_from_slice(signal);
    x.extend(signal.iter().rev());
    let m = x.len();
    let mut spec = rfft(&x);
    for (k, c) in spec.iter_mut().enumerate() {
        let f = k as f64 * sample_rate / m as f64;
        *c *= 1.0 / (1.0 + (f / cutoff).powi(16)).sqrt();
    }
    let mut y = irfft(spec, m);
    y.truncate(n);
    Ok(y)
}
