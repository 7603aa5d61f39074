//! How the core writes numbers to people: a range's bound as the documentation writes it
//! (`0.1`, `1e4`), and a value a user gave as Python prints it (`1e+308`, `0.5`), so that every
//! crate's messages read alike (`field: must be finite and > 0, in [1, 1e6] (Hz), got 1e+300`).

/// A bound as the documentation writes it: `0.1`, `200`, `1e4`, `1e-4`, `2.5e-5`; six
/// significant digits at most (`0.0277778`).
pub fn bound(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-3..1e4).contains(&a) {
        if x.fract() == 0.0 {
            return format!("{}", x as i64);
        }
        let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
        let fixed = format!("{x:.decimals$}");
        fixed.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        let sci = format!("{x:.5e}");
        let (mantissa, exponent) = sci.split_once('e').unwrap_or((&sci, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        format!("{mantissa}e{exponent}")
    }
}

/// A value given by the user, echoed as Python prints a float (`1e+308`, `5e-324`, `0.5`,
/// `nan`): the messages reach Python users, who wrote the value that way.
pub fn repr(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    // Rust's Debug form switches to exponents at the same magnitudes as Python's repr
    // (below 1e-4 and from 1e16); only the exponent's sign and width differ.
    let text = format!("{x:?}");
    match text.split_once('e') {
        Some((mantissa, exponent)) => {
            let (sign, digits) = match exponent.strip_prefix('-') {
                Some(d) => ('-', d),
                None => ('+', exponent),
            };
            format!("{mantissa}e{sign}{digits:0>2}")
        }
        None => text,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_are_written_as_the_documentation_writes_them() {
        // Hand-written expectations: the forms docs/ and the Python messages use.
        for (x, text) in [
            (0.0, "0"),
            (0.1, "0.1"),
            (200.0, "200"),
            (1e4, "1e4"),
            (1e-4, "1e-4"),
            (2.5e-5, "2.5e-5"),
            (1e12, "1e12"),
            (-100.0, "-100"),
            (0.1 / 3.6, "0.0277778"),
        ] {
            assert_eq!(bound(x), text, "{x}");
        }
    }

    #[test]
    fn values_are_echoed_as_python_prints_them() {
        // Python's repr of each, typed by hand.
        for (x, text) in [
            (1e308, "1e+308"),
            (5e-324, "5e-324"),
            (1e-5, "1e-05"),
            (1.5e-7, "1.5e-07"),
            (0.5, "0.5"),
            (100.0, "100.0"),
            (-20.0, "-20.0"),
            (f64::NAN, "nan"),
            (f64::INFINITY, "inf"),
            (1e16, "1e+16"),
            (1e15, "1000000000000000.0"),
        ] {
            assert_eq!(repr(x), text, "{x}");
        }
    }
}
