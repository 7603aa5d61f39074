//! The Sperling ride index (GB/T 5599; definitions and defaults in docs/evaluation.md).
//!
//! One harmonic of peak amplitude `A` (m/s^2) at `f` (Hz): `W = 3.57 (A^3 F(f) / f)^(1/10)`
//! (`0.896 (a^3 F / f)^(1/10)` with `a` in cm/s^2), `F` the direction's frequency weighting.
//! FFT method: per segment, the single-sided amplitude spectrum's lines in the band, combined
//! as `W = (sum W_i^10)^(1/10)`. Filter method: `W = 4.42 a_w^0.3`, `a_w` the RMS of the
//! acceleration weighted by `|H(f)| = c (F(f) / f)^(1/3)`, with `c = (3.57 2^0.15 / 4.42)^(10/3)`
//! fixed so that both methods agree on a single harmonic (the weighting the filter form
//! implies). Segments are non-overlapping, each with its mean removed (the 0 Hz line lies
//! outside every band); a signal shorter than one segment is one segment.

use crate::error::{EvalError, check_signal};
use crate::signal::{one_sided, remove_mean, rfft, window};

/// Direction of the car-body acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    Vertical,
    Lateral,
}

/// Spectral window of the FFT method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Window {
    /// No window: exact for harmonics at line frequencies.
    #[default]
    Rectangular,
    /// Periodic Hann, amplitude-corrected (coherent gain 1/2).
    Hann,
}

/// FFT or filter (RMS) method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SperlingMethod {
    #[default]
    Fft,
    Filter,
}

impl std::str::FromStr for Direction {
    type Err = EvalError;
    fn from_str(s: &str) -> Result<Self, EvalError> {
        match s {
            "vertical" => Ok(Self::Vertical),
            "lateral" => Ok(Self::Lateral),
            other => Err(EvalError::invalid(
                "direction",
                "one of \"vertical\", \"lateral\"",
                format!("{other:?}"),
            )),
        }
    }
}

impl std::str::FromStr for Window {
    type Err = EvalError;
    fn from_str(s: &str) -> Result<Self, EvalError> {
        match s {
            "rectangular" | "none" => Ok(Self::Rectangular),
            "hann" => Ok(Self::Hann),
            other => Err(EvalError::invalid(
                "window",
                "one of \"rectangular\", \"hann\"",
                format!("{other:?}"),
            )),
        }
    }
}

impl std::str::FromStr for SperlingMethod {
    type Err = EvalError;
    fn from_str(s: &str) -> Result<Self, EvalError> {
        match s {
            "fft" => Ok(Self::Fft),
            "filter" => Ok(Self::Filter),
            other => Err(EvalError::invalid(
                "method",
                "one of \"fft\", \"filter\"",
                format!("{other:?}"),
            )),
        }
    }
}

/// Settings of the index: defaults as docs/evaluation.md says (5 s segments, 0.5-40 Hz, no
/// window).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SperlingSettings {
    /// Segment length (s), > 0.
    pub segment: f64,
    /// Band (Hz), 0 < low < high.
    pub band: (f64, f64),
    pub window: Window,
    pub method: SperlingMethod,
}

impl Default for SperlingSettings {
    fn default() -> Self {
        Self {
            segment: 5.0,
            band: (0.5, 40.0),
            window: Window::Rectangular,
            method: SperlingMethod::Fft,
        }
    }
}

impl SperlingSettings {
    /// The samples per segment for a record of `len` samples at `sample_rate` (Hz), after
    /// checking the settings against it: the band below the Nyquist frequency and a segment
    /// long enough to resolve the band. What [`sperling`] checks, for callers that must refuse
    /// settings before a record exists.
    pub fn segment_samples(&self, len: usize, sample_rate: f64) -> Result<usize, EvalError> {
        let (lo, hi) = self.band;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
            return Err(EvalError::invalid(
                "band",
                "0 < low < high (Hz)",
                format!("({lo}, {hi})"),
            ));
        }
        if hi > 0.5 * sample_rate {
            return Err(EvalError::invalid(
                "band",
                &format!(
                    "below the Nyquist frequency {} Hz (raise the sample rate)",
                    0.5 * sample_rate
                ),
                format!("({lo}, {hi})"),
            ));
        }
        if !(self.segment.is_finite() && self.segment > 0.0) {
            return Err(EvalError::invalid(
                "segment",
                "finite and > 0 (s)",
                self.segment,
            ));
        }
        let per = ((self.segment * sample_rate).round() as usize).max(8);
        let n = if len < per { len } else { per };
        let df = sample_rate / n as f64;
        if df > hi - lo {
            return Err(EvalError::invalid(
                "segment",
                &format!(
                    "long enough to resolve the band (line spacing {df} Hz > band width {} Hz)",
                    hi - lo
                ),
                n as f64 / sample_rate,
            ));
        }
        Ok(n)
    }
}

/// The index of every segment and their maximum.
#[derive(Debug, Clone, PartialEq)]
pub struct SperlingResult {
    pub max: f64,
    pub segments: Vec<f64>,
    /// Length of each segment actually used (s): `settings.segment` rounded to whole samples,
    /// or the whole signal when shorter.
    pub segment_length: f64,
}

/// The frequency weighting `F(f)` (docs/evaluation.md, Sperling index).
pub fn sperling_weighting(direction: Direction, f: f64) -> f64 {
    let (k, corner, top, high) = match direction {
        Direction::Vertical => (0.325, 5.9, 400.0, 20.0),
        Direction::Lateral => (0.8, 5.4, 650.0, 26.0),
    };
    if f <= 0.0 {
        0.0
    } else if f < corner {
        k * f * f
    } else if f < high {
        top / (f * f)
    } else {
        1.0
    }
}

/// `c` of the filter method's weighting `|H| = c (F / f)^(1/3)`.
fn filter_constant() -> f64 {
    (3.57 * 2f64.powf(0.15) / 4.42).powf(1.0 / 0.3)
}

/// The grade of an index: < 2.5 excellent, < 2.75 good, <= 3.0 qualified, else failed.
pub fn sperling_grade(w: f64) -> &'static str {
    if w < 2.5 {
        "excellent"
    } else if w < 2.75 {
        "good"
    } else if w <= 3.0 {
        "qualified"
    } else {
        "failed"
    }
}

/// The Sperling index of a car-body acceleration (m/s^2) sampled at `sample_rate` (Hz).
pub fn sperling(
    acceleration: &[f64],
    sample_rate: f64,
    direction: Direction,
    settings: SperlingSettings,
) -> Result<SperlingResult, EvalError> {
    check_signal(acceleration, sample_rate, 8)?;
    let n = settings.segment_samples(acceleration.len(), sample_rate)?;
    let (lo, hi) = settings.band;
    let df = sample_rate / n as f64;
    let (w, gain) = window(settings.window, n);
    let c = filter_constant();
    let mut segments = Vec::new();
    for chunk in acceleration.chunks_exact(n) {
        let mut x = chunk.to_vec();
        remove_mean(&mut x);
        x.iter_mut().zip(&w).for_each(|(v, w)| *v *= w);
        let spec = rfft(&x);
        let mut acc = 0.0;
        for (k, z) in spec.iter().enumerate().skip(1) {
            let f = k as f64 * df;
            if f < lo || f > hi {
                continue;
            }
            let two = one_sided(n, k);
            let a = two * z.norm() / (n as f64 * gain);
            let weight = sperling_weighting(direction, f);
            acc += match settings.method {
                // sum of W_i^10 / 3.57^10 = sum A^3 F / f
                SperlingMethod::Fft => a * a * a * weight / f,
                // weighted mean square: sum (A |H|)^2 / 2
                SperlingMethod::Filter => {
                    let h = c * (weight / f).cbrt();
                    0.5 * (a * h).powi(2)
                }
            };
        }
        segments.push(match settings.method {
            SperlingMethod::Fft => 3.57 * acc.powf(0.1),
            SperlingMethod::Filter => 4.42 * acc.sqrt().powf(0.3),
        });
    }
    let max = segments.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Ok(SperlingResult {
        max,
        segments,
        segment_length: n as f64 / sample_rate,
    })
}
