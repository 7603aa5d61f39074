//! Mode shapes of a simply supported span, evaluated by recurrence.
//!
//! For `theta = pi x / L`, the bending and torsion shapes are `sin(n theta)` and their rotations
//! `cos(n theta)`, n = 1..N. One `sin`/`cos` pair and the Chebyshev recurrence
//! `s_{n+1} = 2 cos(theta) s_n - s_{n-1}` give all N values (the same for `cos`), so a contact
//! evaluates N modes for the price of one trigonometric call. The longitudinal shapes
//! `sin((2n - 1) theta / 2)` (one end fixed, one sliding) obey the same recurrence in steps of
//! `theta`. Rounding error grows about like n^2 eps near the supports (5e-13 at n = 100,
//! 2e-12 at n = 200; see the tests and `docs/beam-model.md`).

/// Mode-shape values of one span at one station, reused between calls (no allocation).
#[derive(Debug, Clone)]
pub struct ModeShapes {
    /// `sin(n pi x / L)`, n = 1..N.
    pub sin: Vec<f64>,
    /// `cos(n pi x / L)`, n = 1..N.
    pub cos: Vec<f64>,
    /// `sin((2n - 1) pi x / (2 L))`, n = 1..N.
    pub longitudinal: Vec<f64>,
}

impl ModeShapes {
    /// Buffers for `n_modes` modes, all zero.
    pub fn new(n_modes: usize) -> Self {
        Self {
            sin: vec![0.0; n_modes],
            cos: vec![0.0; n_modes],
            longitudinal: vec![0.0; n_modes],
        }
    }

    /// Number of modes held.
    pub fn n_modes(&self) -> usize {
        self.sin.len()
    }

    /// Fill every shape at local station `x` of a span of length `length`.
    #[inline]
    pub fn evaluate(&mut self, length: f64, x: f64) {
        let theta = std::f64::consts::PI * x / length;
        fill_sin_cos(theta, &mut self.sin, &mut self.cos);
        fill_odd_half_sin(theta, &mut self.longitudinal);
    }

    /// Zero every shape: a station off the span, which the span's modes do not see.
    #[inline]
    pub fn clear(&mut self) {
        self.sin.fill(0.0);
        self.cos.fill(0.0);
        self.longitudinal.fill(0.0);
    }
}

/// `sin[n-1] = sin(n theta)`, `cos[n-1] = cos(n theta)` for n = 1..len, by recurrence.
#[inline]
pub fn fill_sin_cos(theta: f64, sin: &mut [f64], cos: &mut [f64]) {
    debug_assert_eq!(sin.len(), cos.len());
    let (s1, c1) = theta.sin_cos();
    let two_c1 = 2.0 * c1;
    let (mut s_prev, mut c_prev) = (0.0, 1.0); // n = 0
    let (mut s, mut c) = (s1, c1); // n = 1
    for (sn, cn) in sin.iter_mut().zip(cos.iter_mut()) {
        *sn = s;
        *cn = c;
        let s_next = two_c1 * s - s_prev;
        let c_next = two_c1 * c - c_prev;
        s_prev = s;
        c_prev = c;
        s = s_next;
        c = c_next;
    }
}

/// `out[n-1] = sin((2n - 1) theta / 2)` for n = 1..len, by recurrence.
#[inline]
pub fn fill_odd_half_sin(theta: f64, out: &mut [f64]) {
    let half = 0.5 * theta;
    let two_c = 2.0 * theta.cos();
    let mut prev = -half.sin(); // n = 0: sin(-theta/2)
    let mut cur = half.sin(); // n = 1
    for o in out.iter_mut() {
        *o = cur;
        let next = two_c * cur - prev;
        prev = cur;
        cur = next;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recurrence_matches_direct_trigonometry() {
        // Reference: one libm call per mode. Tolerance: the recurrence's rounding grows like
        // n * eps / sin(theta)-ish; 100 modes stay below 1e-12 away from theta = 0, pi.
        let n = 100;
        let mut m = ModeShapes::new(n);
        for &x in &[0.0, 0.37, 5.5, 11.0, 17.3, 21.999, 22.0] {
            m.evaluate(22.0, x);
            let th = std::f64::consts::PI * x / 22.0;
            for k in 0..n {
                let nn = (k + 1) as f64;
                assert!(
                    (m.sin[k] - (nn * th).sin()).abs() < 1e-12,
                    "sin n={nn} x={x}"
                );
                assert!(
                    (m.cos[k] - (nn * th).cos()).abs() < 1e-12,
                    "cos n={nn} x={x}"
                );
                let l = ((2.0 * nn - 1.0) * th / 2.0).sin();
                assert!((m.longitudinal[k] - l).abs() < 1e-12, "long n={nn} x={x}");
            }
        }
    }
}
