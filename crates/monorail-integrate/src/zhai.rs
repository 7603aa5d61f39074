//! Zhai's explicit two-step method (Zhai 1996).
//!
//! ```text
//! x_{n+1} = x_n + h v_n + (1/2 + psi) h^2 a_n - psi h^2 a_{n-1}
//! v_{n+1} = v_n + (1 + phi) h a_n - phi h a_{n-1}
//! a_{n+1} = M^{-1} f(t_{n+1}, x_{n+1}, v_{n+1})
//! ```
//! The first step uses `psi = phi = 0` (self-start). Forces are evaluated once per step from
//! the predicted state; there is no linear solve and no iteration.
//!
//! The system's linear blocks ([`SecondOrderSystem::linear_blocks`], the beam's modal
//! coordinates) are by default advanced exactly over the step under the extrapolated coupling
//! force ([`crate::exact_blocks`]) instead of by the formulas above, so that their own modes,
//! however high, do not limit the step ([`BlockTreatment`]).

use nalgebra::Matrix3;

use crate::error::IntegrateError;
use crate::exact_blocks::ExactBlocks;
use crate::state::{State, check_finite};
use crate::system::SecondOrderSystem;

/// How the explicit method advances the system's linear blocks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BlockTreatment {
    /// Exactly over each step under the linearly extrapolated coupling force: the blocks' own
    /// modes do not limit the step.
    #[default]
    Exact,
    /// By Zhai's formulas like every other coordinate: the step must resolve every mode.
    Explicit,
}

/// Parameters of Zhai's method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZhaiParams {
    pub psi: f64,
    pub phi: f64,
    pub blocks: BlockTreatment,
}

impl Default for ZhaiParams {
    fn default() -> Self {
        Self {
            psi: 0.5,
            phi: 0.5,
            blocks: BlockTreatment::Exact,
        }
    }
}

/// Zhai's parameters psi and phi (-): from 0.01 (below it the predictor's extrapolation
/// vanishes to rounding) to 1; 1/2 is the method's recommended value.
pub const PARAMETER: (f64, f64) = (0.01, 1.0);

/// A mode's damping ratio (-) for the stability limit: in [0, 1), underdamped (an
/// overdamped mode does not oscillate, and the limit's bisection assumes it does).
pub const DAMPING_RATIO: (f64, f64) = (0.0, 1.0);

impl ZhaiParams {
    /// Validated parameters, each in [`PARAMETER`], with the linear blocks advanced exactly.
    pub fn new(psi: f64, phi: f64) -> Result<Self, IntegrateError> {
        let (lo, hi) = PARAMETER;
        for (name, v) in [("psi", psi), ("phi", phi)] {
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return Err(IntegrateError::invalid(
                    name,
                    &format!("finite and > 0, in [{lo}, {hi}]"),
                    monorail_format::repr(v),
                ));
            }
        }
        Ok(Self {
            psi,
            phi,
            blocks: BlockTreatment::Exact,
        })
    }

    /// These parameters with the linear blocks treated as `blocks`.
    pub fn with_blocks(self, blocks: BlockTreatment) -> Self {
        Self { blocks, ..self }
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
///
/// For a damping ratio from a user, [`checked_critical_omega_h`].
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

/// [`critical_omega_h`] for a damping ratio `xi` checked against [`DAMPING_RATIO`].
pub fn checked_critical_omega_h(params: ZhaiParams, xi: f64) -> Result<f64, IntegrateError> {
    let (lo, hi) = DAMPING_RATIO;
    if xi.is_finite() && xi >= lo && xi < hi {
        Ok(critical_omega_h(params, xi))
    } else {
        Err(IntegrateError::invalid(
            "damping_ratio",
            &format!("finite and >= 0, in [{lo}, {hi})"),
            monorail_format::repr(xi),
        ))
    }
}

/// The explicit stability limit of `system`: `min over its stiffest modes of
/// critical_omega_h(xi) / omega`, with the mode that sets it. With the linear blocks advanced
/// exactly, their own modes are left out.
pub fn stability_limit<S: SecondOrderSystem + ?Sized>(
    system: &S,
    params: ZhaiParams,
) -> Option<(f64, f64, f64, String)> {
    let exact = params.blocks == BlockTreatment::Exact && !system.linear_blocks().is_empty();
    system
        .stiffest_modes()
        .into_iter()
        .filter(|m| m.omega > 0.0 && !(exact && m.in_linear_blocks))
        .map(|m| {
            let (omega, xi) = (m.omega, m.damping_ratio);
            (critical_omega_h(params, xi) / omega, omega, xi, m.source)
        })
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
    /// The linear blocks' exact propagators, and the coordinate ranges outside them that
    /// Zhai's formulas advance.
    exact: Option<ExactBlocks>,
    explicit_ranges: Vec<(usize, usize)>,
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
        let n = state.q.len();
        let blocks = match params.blocks {
            BlockTreatment::Exact => system.linear_blocks(),
            BlockTreatment::Explicit => Vec::new(),
        };
        let (exact, explicit_ranges) = if blocks.is_empty() {
            (None, vec![(0, n)])
        } else {
            let exact = ExactBlocks::new(&blocks, dt, &state.q, &state.v, &state.a)?;
            let mut ranges = Vec::new();
            let mut start = 0;
            for (a, b) in exact.ranges() {
                if a > start {
                    ranges.push((start, a));
                }
                start = b;
            }
            if start < n {
                ranges.push((start, n));
            }
            (Some(exact), ranges)
        };
        Ok(Self {
            params,
            dt,
            state,
            a_prev,
            started: false,
            step_limit: limit.map(|l| l.0),
            exact,
            explicit_ranges,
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
        let (cq, cq_prev) = (h * h * (0.5 + psi), h * h * psi);
        let (cv, cv_prev) = (h * (1.0 + phi), h * phi);
        for &(start, end) in &self.explicit_ranges {
            for i in start..end {
                let (a, ap) = (s.a[i], self.a_prev[i]);
                s.q[i] += h * s.v[i] + cq * a - cq_prev * ap;
                s.v[i] += cv * a - cv_prev * ap;
            }
        }
        if let Some(exact) = &mut self.exact {
            exact.step(&mut s.q, &mut s.v, self.started);
        }
        std::mem::swap(&mut self.a_prev, &mut s.a);
        s.step += 1;
        s.t = s.t0 + s.step as f64 * h;
        match &mut self.exact {
            Some(exact) if system.coupling_rates(s.t, &s.q, &s.v, &mut s.a) => {
                exact.take_coupling(&mut s.a);
            }
            exact => {
                system.force(s.t, &s.q, &s.v, &mut s.a);
                system.solve_mass(&mut s.a);
                if let Some(exact) = exact {
                    exact.take_acceleration(&s.a);
                }
            }
        }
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
