//! Spectra, a zero-phase low-pass and statistics of a signal.

use std::cell::RefCell;
use std::collections::HashMap;
use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};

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

/// Plans of the lengths a thread has transformed, forward and inverse, at most
/// [`PLAN_CACHE`] of each (then the cache starts again).
type Plans<T> = RefCell<HashMap<usize, Arc<T>>>;
const PLAN_CACHE: usize = 32;

thread_local! {
    // A plan (twiddles, Bluestein kernels) costs as much to make as several transforms of a
    // record's length. Each is made by a fresh planner, so it depends on its length alone,
    // never on what the thread planned before (a shared planner builds new plans on the
    // ones it holds): results stay bitwise the same in any thread and order.
    static FORWARD: Plans<dyn RealToComplex<f64>> = RefCell::new(HashMap::new());
    static INVERSE: Plans<dyn ComplexToReal<f64>> = RefCell::new(HashMap::new());
}

fn cached<T: ?Sized>(
    cache: &'static std::thread::LocalKey<Plans<T>>,
    n: usize,
    make: impl FnOnce() -> Arc<T>,
) -> Arc<T> {
    cache.with(|c| {
        let mut c = c.borrow_mut();
        if c.len() >= PLAN_CACHE && !c.contains_key(&n) {
            c.clear();
        }
        Arc::clone(c.entry(n).or_insert_with(make))
    })
}

/// Real FFT of `x` (length n): the n/2 + 1 complex lines, unnormalized.
pub(crate) fn rfft(x: &[f64]) -> Vec<Complex<f64>> {
    let plan = cached(&FORWARD, x.len(), || {
        RealFftPlanner::<f64>::new().plan_fft_forward(x.len())
    });
    let mut input = x.to_vec();
    let mut out = plan.make_output_vec();
    plan.process(&mut input, &mut out)
        .expect("buffers made by the plan have its lengths");
    out
}

/// Inverse of [`rfft`] for a length-`n` signal, normalized (1/n).
pub(crate) fn irfft(mut spectrum: Vec<Complex<f64>>, n: usize) -> Vec<f64> {
    let plan = cached(&INVERSE, n, || {
        RealFftPlanner::<f64>::new().plan_fft_inverse(n)
    });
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_transform_does_not_depend_on_what_the_thread_planned_before() {
        // 30171 = 3 x 89 x 113: a Bluestein length, whose plan is built of smaller ones.
        let x: Vec<f64> = (0..30171)
            .map(|k| ((k * 7919) % 1000) as f64 - 500.0)
            .collect();
        let fresh = std::thread::spawn({
            let x = x.clone();
            move || lowpass(&x, 1000.0, 44.0).expect("valid")
        })
        .join()
        .expect("no panic");
        for n in [89, 113, 267, 339, 10057, 60342] {
            let warm: Vec<f64> = (0..n).map(|k| k as f64).collect();
            let _ = lowpass(&warm, 1000.0, 44.0);
        }
        let warmed = lowpass(&x, 1000.0, 44.0).expect("valid");
        assert!(
            fresh
                .iter()
                .zip(&warmed)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
    }
}
