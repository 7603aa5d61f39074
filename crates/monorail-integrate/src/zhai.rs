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
//! coordinates) are by default advanced exactly over the step instead of by the formulas
//! above, under the coupling force extrapolated to predict the state the forces are evaluated
//! at and then interpolated between the step's two ends to correct it
//! ([`crate::exact_blocks`]), so that their own modes, however high, do not limit the step
//! ([`BlockTreatment`]). The forces a step leaves (tire forces) are those at the predicted
//! state; the correction moves the blocks by `h^2 / 6` times the force's second difference.

use std::sync::Mutex;

use nalgebra::{DMatrix, Matrix3};

use crate::error::IntegrateError;
use crate::exact_blocks::{ExactBlocks, one_step_coefficients};
use crate::state::{State, check_finite};
use crate::system::SecondOrderSystem;

/// How the explicit method advances the system's linear blocks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BlockTreatment {
    /// Exactly over each step under the coupling force interpolated linearly over it (after a
    /// prediction under the extrapolated force): the blocks' own modes do not limit the step.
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

/// Block frequencies tried by [`contact_critical_omega_h`], relative to the contact's coupled
/// frequency: a slow beam mode (the contact nearly rigid against the span) up to one as fast
/// as the contact. A block mode faster still reaches half a period per step (`w_b h ~ pi`,
/// where the exact propagator's eigenvalues meet at -1) below the contact's limit, and there
/// any explicit coupling can push an undamped mode off the unit circle, in a band of steps
/// whose width is the coupling's share of the mode's stiffness; the mode's own damping
/// (`exp(-xi w_b h)` per step) holds it, as for every high mode of the beams
/// (docs/integrators.md section 8).
const CONTACT_BLOCK_RATIOS: [f64; 3] = [0.01, 0.5, 1.0];

/// Spectral radius of one step of Zhai's method with the linear blocks advanced exactly
/// ([`crate::exact_blocks`]: predicted under the extrapolated force, corrected to the
/// interpolated one) on the smallest model of a contact: a spring of unit stiffness between a
/// mass of the explicit part (inverse mass `1 - share`) and one undamped block mode of unit
/// modal mass, frequency `block_ratio`, loaded with `phi^2 = share`, so that the contact's
/// coupled frequency `sqrt(k (1 / m_v + phi^2))` is 1 and `big_omega` is its `omega h`.
pub fn contact_spectral_radius(
    params: ZhaiParams,
    big_omega: f64,
    share: f64,
    block_ratio: f64,
) -> f64 {
    let (psi, phi_z, h) = (params.psi, params.phi, big_omega);
    let (inv_mass, phi) = (1.0 - share, share.sqrt());
    let e = one_step_coefficients(block_ratio, 0.0, h);
    // State (u, u', a_u, a_u before, eta, eta', p, p before), mapped by one started step.
    let step = |x: &[f64]| -> [f64; 8] {
        let [u, ud, au, aup, eta, etad, p, pp] = [x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]];
        let u1 = u + h * ud + (0.5 + psi) * h * h * au - psi * h * h * aup;
        let ud1 = ud + (1.0 + phi_z) * h * au - phi_z * h * aup;
        let dp = p - pp;
        let mut eta1 = e[0] * eta + e[1] * etad + e[2] * p + e[3] * dp;
        let mut etad1 = e[4] * eta + e[5] * etad + e[6] * p + e[7] * dp;
        let f = u1 - phi * eta1;
        let p1 = phi * f;
        let d = p1 - p - dp;
        eta1 += e[3] * d;
        etad1 += e[7] * d;
        [u1, ud1, -f * inv_mass, au, eta1, etad1, p1, p]
    };
    let mut g = DMatrix::<f64>::zeros(8, 8);
    for c in 0..8 {
        let mut x = [0.0; 8];
        x[c] = 1.0;
        for (r, y) in step(&x).into_iter().enumerate() {
            g[(r, c)] = y;
        }
    }
    g.complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max)
}

/// The largest `omega h` of a contact's coupled frequency for which Zhai's method with the
/// linear blocks advanced exactly is stable on [`contact_spectral_radius`]'s model, over the
/// block frequencies [`CONTACT_BLOCK_RATIOS`], for the blocks' share `share` of the coupled
/// frequency (rounded up to a multiple of 1/20: the limit falls as the share grows). With
/// `psi = phi = 1/2` it falls from 2 (Zhai's, a contact on a rigid beam) to about 1 (a contact
/// on a light beam). Found by a scan upwards (the stable range need not be an interval) and a
/// bisection at the first unstable step; remembered for each share and parameter pair.
pub fn contact_critical_omega_h(params: ZhaiParams, share: f64) -> f64 {
    static CACHE: Mutex<Vec<(u64, u64, usize, f64)>> = Mutex::new(Vec::new());
    let grid = (share.clamp(0.0, 1.0) * 20.0).ceil() as usize;
    let key = (params.psi.to_bits(), params.phi.to_bits(), grid);
    let cached =
        |c: &Vec<(u64, u64, usize, f64)>| c.iter().find(|e| (e.0, e.1, e.2) == key).map(|e| e.3);
    if let Some(x) = cached(&CACHE.lock().unwrap_or_else(|e| e.into_inner())) {
        return x;
    }
    // A share of exactly 1 (an immovable explicit side) leaves that side's free drift, a
    // double eigenvalue 1 that rounding splits by 1e-8: the model stops at a mass 1e3 times
    // the blocks' side, the limit.
    let share = (grid as f64 / 20.0).min(0.999);
    let stable =
        |o: f64, ratio: f64| contact_spectral_radius(params, o, share, ratio) <= 1.0 + 1e-9;
    let first_unstable = |ratio: f64| {
        let step = 0.02;
        let mut hi = step;
        while hi <= 4.0 && stable(hi, ratio) {
            hi += step;
        }
        if hi > 4.0 {
            return 4.0;
        }
        let mut lo = hi - step;
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if stable(mid, ratio) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    };
    let limit = CONTACT_BLOCK_RATIOS
        .iter()
        .map(|&r| first_unstable(r))
        .fold(f64::INFINITY, f64::min);
    CACHE
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .push((key.0, key.1, key.2, limit));
    limit
}

/// The explicit stability limit of `system`: `min over its stiffest modes of
/// critical_omega_h(xi) / omega`, with the mode that sets it. With the linear blocks advanced
/// exactly, their own modes are left out, and a contact with them
/// ([`crate::StiffMode::contact_share`]) is held to [`contact_critical_omega_h`] (scaled by
/// the damping's effect on Zhai's own limit) instead of Zhai's.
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
            let zhai = critical_omega_h(params, xi);
            let critical = match m.contact_share {
                Some(share) if exact => {
                    contact_critical_omega_h(params, share) * zhai / critical_omega_h(params, 0.0)
                }
                _ => zhai,
            };
            (critical / omega, omega, xi, m.source)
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
                exact.take_coupling(&mut s.q, &mut s.v, &mut s.a);
            }
            exact => {
                system.force(s.t, &s.q, &s.v, &mut s.a);
                system.solve_mass(&mut s.a);
                if let Some(exact) = exact {
                    exact.take_acceleration(&mut s.q, &mut s.v, &mut s.a);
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

    #[test]
    fn contact_limit_is_zhai_on_a_rigid_beam_and_falls_with_the_blocks_share() {
        // Limit case: with no share on the blocks the coupled mode is the explicit mass on its
        // spring alone, Zhai's undamped limit 2. With a share s on the blocks the limit is
        // that of a contact whose blocks' side were three times as stiff, Omega_crit =
        // 2 / sqrt(1 + 2 s) (1.155 at s = 1): the law the amplification matrix follows for
        // slow blocks, against which a scan that missed an unstable step, or a scheme
        // change (the uncorrected advance goes unstable near Omega = 0.1), would show. The
        // scan's grid rounds the share up to 1/20 and stops at 0.999: 2e-3 of the limit.
        let p = ZhaiParams::default();
        for share in [0.0, 0.25, 0.5, 0.75, 0.95, 1.0] {
            let c = contact_critical_omega_h(p, share);
            let hand = 2.0 / (1.0 + 2.0 * share).sqrt();
            assert!(
                (c / hand - 1.0).abs() < 2e-3,
                "share {share}: {c} vs {hand}"
            );
        }
    }
}
