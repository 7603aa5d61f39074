//! Zhai's explicit two-step method (Zhai 1996).
//!
//! ```text
//! x_{n+1} = x_n + h v_n + (1/2 + psi) h^2 a_n - psi h^2 a_{n-1}
//! v_{n+1} = v_n + (1 + phi) h a_n - phi h a_{n-1}
//! a_{n+1} = M^{-1} f(t_{n+1}, x_{n+1}, v_{n+1})
//! ```
//! The first step uses `psi = phi = 0` (self-start). Forces are evaluated once per step from
//! the predicted state; there is no linear solve and no iteration.

use nalgebra::Matrix3;

use crate::error::IntegrateError;
use crate::state::{State, check_finite};
use crate::system::SecondOrderSystem;

/// Parameters of Zhai's method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZhaiParams {
    pub psi: f64,
    pub phi: f64,
}

impl Default for ZhaiParams {
    fn default() -> Self {
        Self { psi: 0.5, phi: 0.5 }
    }
}

impl ZhaiParams {
    /// Validated parameters, each in (0, 1].
    pub fn new(psi: f64, phi: f64) -> Result<Self, IntegrateError> {
        for (name, v) in [("psi", psi), ("phi", phi)] {
            if !(v.is_finite() && v > 0.0 && v <= 1.0) {
                return Err(IntegrateError::invalid(name, "in (0, 1]", v));
            }
        }
        Ok(Self { psi, phi })
    }
}

/// Spectral radius of Zhai's amplification matrix for `x'' + 2 xi w x' + w^2 x = 0` with
/// `big_omega = w h`, state `(x_n, h v_n, h^2 a_{n-1})`.
pub fn spectral_radius(params: ZhaiParams, big_omega: f64, xi: f64) -> f64 {
    let (psi, phi) = (params.psi, params.phi);
    let (o2, d) = (big_omega * big_omega, 2.0 * xi * big_omega);
    // h^2 a_n = -o2 X - d V
    let g = Matrix3::new(
        1.0 - (0.5 + psi) * o2,
        1.0 - (0.5 + psi) * d,
        -psi,
        -(1.0 + phi) * o2,
        1.0 - (1.0 + phi) * d,
        -phi,
        -o2,
        -d,
        0.0,
    );
    g.complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max)
}

/// The largest `w h` for which Zhai's method is stable on a mode with damping ratio `xi`,
/// found by bisection on the spectral radius of the amplification matrix (undamped with
/// `psi = phi = 1/2`: exactly 2, the central-difference limit).
pub fn critical_omega_h(params: ZhaiParams, xi: f64) -> f64 {
    // Marginal stability of the undamped oscillator has |z| = 1 up to rounding.
    let stable = |o: f64| spectral_radius(params, o, xi) <= 1.0 + 1e-9;
    let (mut lo, mut hi) = (1e-6, 4.0);
    if stable(hi) {
        return hi;
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if stable(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The explicit stability limit of `system`: `min over its stiffest modes of
/// critical_omega_h(xi) / omega`, with the mode that sets it.
pub fn stability_limit<S: SecondOrderSystem + ?Sized>(
    system: &S,
    params: ZhaiParams,
) -> Option<(f64, f64, f64, String)> {
    system
        .stiffest_modes()
        .into_iter()
        .filter(|(omega, _, _)| *omega > 0.0)
        .map(|(omega, xi, name)| (critical_omega_h(params, xi) / omega, omega, xi, name))
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

/// Zhai's method with its state.
#[derive(Debug, Clone)]
pub struct Zhai {
    params: ZhaiParams,
    dt: f64,
    state: State,
    a_prev: Vec<f64>,
    started: bool,
    step_limit: Option<f64>,
}

impl Zhai {
    /// Start at `(t0, q0, v0)`; checks `dt` against the stability limit unless
    /// `check_stability` is false (for tests that show the instability).
    pub fn new<S: SecondOrderSystem + ?Sized>(
        system: &mut S,
        params: ZhaiParams,
        dt: f64,
        t0: f64,
        q0: &[f64],
        v0: &[f64],
        check_stability: bool,
    ) -> Result<Self, IntegrateError> {
        let state = State::start(system, dt, t0, q0, v0)?;
        let limit = stability_limit(system, params);
        if check_stability
            && let Some((limit, omega, xi, name)) = &limit
            && dt > *limit
        {
            return Err(IntegrateError::StepAboveStabilityLimit {
                dt,
                limit: *limit,
                omega: *omega,
                damping_ratio: *xi,
                source_name: name.clone(),
            });
        }
        let a_prev = state.a.clone();
        Ok(Self {
            params,
            dt,
            state,
            a_prev,
            started: false,
            step_limit: limit.map(|l| l.0),
        })
    }

    pub fn state(&self) -> &State {
        &self.state
    }

    /// The stability limit found at start (s), if the system reported any mode.
    pub fn step_limit(&self) -> Option<f64> {
        self.step_limit
    }

    /// Advance one step.
    pub fn step<S: SecondOrderSystem + ?Sized>(
        &mut self,
        system: &mut S,
    ) -> Result<(), IntegrateError> {
        let (psi, phi) = if self.started {
            (self.params.psi, self.params.phi)
        } else {
            (0.0, 0.0)
        };
        let h = self.dt;
        let s = &mut self.state;
        for i in 0..s.q.len() {
            let (a, ap) = (s.a[i], self.a_prev[i]);
            s.q[i] += h * s.v[i] + h * h * ((0.5 + psi) * a - psi * ap);
            s.v[i] += h * ((1.0 + phi) * a - phi * ap);
        }
        std::mem::swap(&mut self.a_prev, &mut s.a);
        s.step += 1;
        s.t = s.t0 + s.step as f64 * h;
        system.force(s.t, &s.q, &s.v, &mut s.a);
        system.solve_mass(&mut s.a);
        self.started = true;
        check_finite(system, s).map_err(|e| match (e, self.step_limit) {
            (
                IntegrateError::Diverged {
                    t,
                    dof,
                    dof_name,
                    reason,
                },
                Some(limit),
            ) => IntegrateError::Diverged {
                t,
                dof,
                dof_name,
                reason: format!(
                    "{reason} (explicit step dt = {h:.3e} s, stability limit {limit:.3e} s \
                         from the stiffest modes at start; contact stiffening or a wrong \
                         stiffest-mode estimate can break it)"
                ),
            },
            (e, _) => e,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undamped_limit_is_two_and_damping_lowers_it() {
        let p = ZhaiParams::default();
        assert!((critical_omega_h(p, 0.0) - 2.0).abs() < 1e-6);
        let mut previous = 2.0;
        for xi in [0.01, 0.05, 0.2, 0.5] {
            let c = critical_omega_h(p, xi);
            assert!(c < previous, "xi={xi}: {c}");
            previous = c;
        }
    }
}
