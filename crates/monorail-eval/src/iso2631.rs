//! ISO 2631-1:1997 frequency weightings Wk (vertical) and Wd (horizontal), Annex A: the
//! product of a band limit (second-order Butterworth high-pass at 0.4 Hz and low-pass at
//! 100 Hz), an acceleration-velocity transition and, for Wk, an upward step:
//!
//! ```text
//! H_h = s^2 / (s^2 + w1 s / Q1 + w1^2)           Q1 = 1/sqrt(2)
//! H_l = w2^2 / (s^2 + w2 s / Q1 + w2^2)
//! H_t = (1 + s / w3) / (1 + s / (Q4 w4) + s^2 / w4^2)
//! H_s = (s^2 + s w5 / Q5 + w5^2) / (s^2 + s w6 / Q6 + w6^2)
//! ```
//!
//! Wk: f3 = f4 = 12.5 Hz, Q4 = 0.63, f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91;
//! Wd: f3 = f4 = 2 Hz, Q4 = 0.63, no step. The weighted RMS applies the complex weighting to
//! the spectrum of the whole signal, its mean removed.

use realfft::num_complex::Complex;

use crate::error::{EvalError, check_signal};
use crate::signal::{one_sided, remove_mean, rfft};

/// An ISO 2631-1 weighting.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IsoWeighting {
    /// Vertical (z), seated or standing.
    Wk,
    /// Horizontal (x, y).
    Wd,
}

impl std::str::FromStr for IsoWeighting {
    type Err = EvalError;
    fn from_str(s: &str) -> Result<Self, EvalError> {
        match s {
            "Wk" | "wk" => Ok(Self::Wk),
            "Wd" | "wd" => Ok(Self::Wd),
            other => Err(EvalError::invalid(
                "weighting",
                "one of \"Wk\", \"Wd\"",
                format!("{other:?}"),
            )),
        }
    }
}

fn response(weighting: IsoWeighting, f: f64) -> Complex<f64> {
    let w = |x: f64| 2.0 * std::f64::consts::PI * x;
    let s = Complex::new(0.0, w(f));
    let q1 = std::f64::consts::FRAC_1_SQRT_2;
    let (w1, w2) = (w(0.4), w(100.0));
    let hh = s * s / (s * s + s * (w1 / q1) + w1 * w1);
    let hl = Complex::new(w2 * w2, 0.0) / (s * s + s * (w2 / q1) + w2 * w2);
    let (f3, f4, q4) = match weighting {
        IsoWeighting::Wk => (12.5, 12.5, 0.63),
        IsoWeighting::Wd => (2.0, 2.0, 0.63),
    };
    let (w3, w4) = (w(f3), w(f4));
    let ht = (s / w3 + 1.0) / (s / (q4 * w4) + s * s / (w4 * w4) + 1.0);
    let hs = match weighting {
        IsoWeighting::Wk => {
            let (w5, q5, w6, q6) = (w(2.37), 0.91, w(3.35), 0.91);
            (s * s + s * (w5 / q5) + w5 * w5) / (s * s + s * (w6 / q6) + w6 * w6)
        }
        IsoWeighting::Wd => Complex::new(1.0, 0.0),
    };
    hh * hl * ht * hs
}

/// `|W(f)|` of a weighting at `f` (Hz).
pub fn iso2631_gain(weighting: IsoWeighting, f: f64) -> f64 {
    response(weighting, f).norm()
}

/// The frequency-weighted RMS acceleration `a_w` (m/s^2) of `acceleration` (m/s^2) at
/// `sample_rate` (Hz), its mean removed first.
pub fn iso2631_weighted_rms(
    acceleration: &[f64],
    sample_rate: f64,
    weighting: IsoWeighting,
) -> Result<f64, EvalError> {
    check_signal(acceleration, sample_rate, 8)?;
    let n = acceleration.len();
    let mut x = acceleration.to_vec();
    remove_mean(&mut x);
    let spec = rfft(&x);
    // Parseval, single-sided: mean square = sum over k >= 1 of 2 |X_k|^2 / n^2 (Nyquist once).
    let mut ms = 0.0;
    for (k, z) in spec.iter().enumerate().skip(1) {
        let f = k as f64 * sample_rate / n as f64;
        let two = one_sided(n, k);
        ms += two * (z * response(weighting, f)).norm_sqr() / (n as f64 * n as f64);
    }
    Ok(ms.sqrt())
}
