//! Physical ranges of the indices' settings: the Sperling segment and band, and low-pass
//! cut-offs. They keep out what has no meaning (NaN, infinities, zero or negative values) and
//! what only looks like a number (a cut-off of 5e-324 Hz, a band of 1e308 Hz) but silently
//! changes or breaks a result. The kernels themselves ([`crate::sperling`],
//! [`crate::lowpass`]) check only what they need to compute (> 0, below the Nyquist
//! frequency); whoever takes settings from a user checks them here first.

use crate::error::EvalError;
use monorail_format::{bound, repr};

/// Band edges and low-pass cut-offs (Hz). From 0.1 Hz (below it lies quasi-static motion --
/// curving, grades -- not vibration; a cut-off near 0 would remove the signal itself) to
/// 1 kHz (structure-borne noise, above every comfort weighting: Sperling's F(f) is flat from
/// 26 Hz, ISO 2631's band ends at 100 Hz).
pub const FREQUENCY_HZ: (f64, f64) = (0.1, 1000.0);

/// Sperling segment length (s). At least 1 ms (a thousand samples at the highest rate; the
/// segment's line spacing must also resolve the band, 0.025 s for the default one, which
/// [`crate::SperlingSettings::segment_samples`] checks against the record); at most 1e4 s,
/// the longest run, so that one segment can span a record.
pub const SEGMENT_S: (f64, f64) = (1e-3, 1e4);

/// Sample rate of a vibration record (Hz). At least 1 Hz: the lowest band edges of the
/// indices (ISO 2631's 0.4 Hz high-pass, Sperling's 0.5 Hz) need a Nyquist frequency above
/// them. At most 1 MHz: a thousand times the highest band edge allowed ([`FREQUENCY_HZ`]).
pub const SAMPLE_RATE_HZ: (f64, f64) = (1.0, 1e6);

/// A tire's static force (N), the reference of its dynamic load factor and unloading. From
/// 1 mN (far below any tire, and a ratio max / static that stays finite for every finite
/// record) to 1e8 N (ten thousand tonnes on one tire).
pub const STATIC_FORCE_N: (f64, f64) = (1e-3, 1e8);

/// A value as the messages echo it: `5e-324`, `1e300`, `100.0` (never 324 digits).
fn echo(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else {
        format!("{x:?}")
    }
}

/// The allowed band as the messages word it.
pub fn band_allowed() -> String {
    let (lo, hi) = FREQUENCY_HZ;
    format!("(low, high) with {lo} <= low < high <= {hi} (Hz)")
}

/// `Ok(segment)` for a Sperling segment length (s) in [`SEGMENT_S`].
pub fn check_segment(segment: f64) -> Result<f64, EvalError> {
    check_positive("segment", segment, SEGMENT_S, "s")
}

/// `Ok(band)` for a band (Hz) with both edges in [`FREQUENCY_HZ`] and `low < high`; with the
/// record's `sample_rate` (Hz), also below its Nyquist frequency (a record sampled too slowly
/// for the band is the band's fault, as [`crate::sperling`] reports it).
pub fn check_band(band: (f64, f64), sample_rate: Option<f64>) -> Result<(f64, f64), EvalError> {
    let (lo, hi) = band;
    let (min, max) = FREQUENCY_HZ;
    let edge = |f: f64| f.is_finite() && (min..=max).contains(&f);
    let given = || format!("({}, {})", echo(lo), echo(hi));
    if !(edge(lo) && edge(hi) && lo < hi) {
        return Err(EvalError::invalid("band", &band_allowed(), given()));
    }
    if let Some(fs) = sample_rate
        && fs > 0.0
        && fs < 2.0 * hi
    {
        return Err(EvalError::invalid(
            "band",
            &format!(
                "below the Nyquist frequency {} Hz (raise the sample rate)",
                0.5 * fs
            ),
            given(),
        ));
    }
    Ok(band)
}

/// `Ok(x)` for `x` finite in `[low, high]`, else an error naming `field` with the range
/// worded as every positive range is (`finite and > 0, in [1, 1e6] (Hz)`).
fn check_positive(
    field: &str,
    x: f64,
    (low, high): (f64, f64),
    unit: &str,
) -> Result<f64, EvalError> {
    if x.is_finite() && (low..=high).contains(&x) {
        Ok(x)
    } else {
        Err(EvalError::invalid(
            field,
            &format!(
                "finite and > 0, in [{}, {}] ({unit})",
                bound(low),
                bound(high)
            ),
            repr(x),
        ))
    }
}

/// `Ok(fs)` for a record's sample rate (Hz) in [`SAMPLE_RATE_HZ`].
pub fn check_sample_rate(fs: f64) -> Result<f64, EvalError> {
    check_positive("sample_rate", fs, SAMPLE_RATE_HZ, "Hz")
}

/// `Ok(force)` for a tire's static force (N) in [`STATIC_FORCE_N`].
pub fn check_static_force(force: f64) -> Result<f64, EvalError> {
    check_positive("static_force", force, STATIC_FORCE_N, "N")
}

/// `Ok(cutoff)` for a low-pass cut-off (Hz) named `field`: at least 0.1 Hz, and with the
/// record's `sample_rate` (Hz) below its Nyquist frequency. Without it (settings given
/// before the record exists) only the lower bound: the kernel checks the Nyquist frequency.
pub fn check_cutoff(field: &str, cutoff: f64, sample_rate: Option<f64>) -> Result<f64, EvalError> {
    let min = FREQUENCY_HZ.0;
    match sample_rate {
        None if cutoff.is_finite() && cutoff >= min => Ok(cutoff),
        None => Err(EvalError::invalid(
            field,
            &format!("finite and >= {min} (Hz)"),
            echo(cutoff),
        )),
        Some(fs) => {
            let nyquist = 0.5 * fs;
            if cutoff.is_finite() && cutoff >= min && cutoff < nyquist {
                Ok(cutoff)
            } else {
                Err(EvalError::invalid(
                    field,
                    &format!(
                        "finite and > 0, in [{min}, {nyquist}) (Hz, below half the sample rate)"
                    ),
                    echo(cutoff),
                ))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The nearest floats on either side of a bound, far enough to survive rounding.
    fn around(x: f64) -> (f64, f64) {
        (x * (1.0 - 1e-12), x * (1.0 + 1e-12))
    }

    #[test]
    fn the_segment_is_held_to_its_range_by_name() {
        let (lo, hi) = SEGMENT_S;
        assert_eq!(check_segment(lo), Ok(lo));
        assert_eq!(check_segment(hi), Ok(hi));
        for bad in [around(lo).0, around(hi).1, 5e-324, f64::NAN] {
            let e = check_segment(bad).unwrap_err().to_string();
            assert!(
                e.starts_with("segment: must be finite and > 0, in [0.001, 1e4] (s), got "),
                "{e}"
            );
        }
        assert!(
            check_segment(5e-324)
                .unwrap_err()
                .to_string()
                .ends_with("got 5e-324")
        );
    }

    #[test]
    fn the_sample_rate_and_static_force_are_held_to_their_ranges_by_name() {
        for (check, (lo, hi), head) in [
            (
                check_sample_rate as fn(f64) -> Result<f64, EvalError>,
                SAMPLE_RATE_HZ,
                "sample_rate: must be finite and > 0, in [1, 1e6] (Hz), got ",
            ),
            (
                check_static_force,
                STATIC_FORCE_N,
                "static_force: must be finite and > 0, in [0.001, 1e8] (N), got ",
            ),
        ] {
            assert_eq!(check(lo), Ok(lo));
            assert_eq!(check(hi), Ok(hi));
            for bad in [
                around(lo).0,
                around(hi).1,
                0.0,
                -1.0,
                f64::NAN,
                f64::INFINITY,
            ] {
                let e = check(bad).unwrap_err().to_string();
                assert!(e.starts_with(head), "{e}");
            }
        }
    }

    #[test]
    fn the_band_is_held_to_its_range_by_name() {
        let (lo, hi) = FREQUENCY_HZ;
        assert_eq!(check_band((lo, hi), None), Ok((lo, hi)));
        let head = "band: must be (low, high) with 0.1 <= low < high <= 1000 (Hz), got ";
        for bad in [
            (around(lo).0, 40.0),
            (0.5, around(hi).1),
            (40.0, 0.5),
            (5.0, 5.0),
            (f64::NAN, 40.0),
        ] {
            let e = check_band(bad, None).unwrap_err().to_string();
            assert!(e.starts_with(head), "{e}");
        }
        // 40 Hz needs 80 Hz of sampling: 80 passes, just below it names the Nyquist frequency.
        assert!(check_band((0.5, 40.0), Some(80.0)).is_ok());
        let e = check_band((0.5, 40.0), Some(79.0)).unwrap_err().to_string();
        assert!(
            e.starts_with("band: must be below the Nyquist frequency 39.5 Hz"),
            "{e}"
        );
    }

    #[test]
    fn a_cutoff_is_held_to_its_range_by_name() {
        let lo = FREQUENCY_HZ.0;
        assert_eq!(check_cutoff("cutoff", lo, None), Ok(lo));
        assert_eq!(check_cutoff("cutoff", 1e6, None), Ok(1e6)); // the kernel's to refuse
        let e = check_cutoff("lowpass_hz", around(lo).0, None)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("lowpass_hz: must be finite and >= 0.1 (Hz), got "),
            "{e}"
        );
        // At 200 Hz the Nyquist frequency is 100 Hz: open at the top.
        assert!(check_cutoff("cutoff", lo, Some(200.0)).is_ok());
        assert!(check_cutoff("cutoff", around(100.0).0, Some(200.0)).is_ok());
        for bad in [100.0, around(lo).0, f64::NAN] {
            let e = check_cutoff("cutoff", bad, Some(200.0))
                .unwrap_err()
                .to_string();
            let head = "cutoff: must be finite and > 0, in [0.1, 100) (Hz, below half the sample \
                        rate), got ";
            assert!(e.starts_with(head), "{e}");
        }
    }
}
