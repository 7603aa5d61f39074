//! Implicit Newmark-family integrators: Newmark (beta, gamma) and generalized-alpha
//! (Chung & Hulbert 1993), in residual form with Newton iterations on `q_{n+1}`.
//!
//! With the Newmark relations
//! ```text
//! a_{n+1} = a0 (q_{n+1} - q_n) - a2 v_n - a3 a_n,   v_{n+1} = v_n + a6 a_n + a7 a_{n+1}
//! ```
//! (`a0 = 1/(beta h^2)`, `a2 = 1/(beta h)`, `a3 = 1/(2 beta) - 1`, `a6 = h (1 - gamma)`,
//! `a7 = gamma h`) the step solves
//! ```text
//! g(q) = M [(1 - am) a_{n+1} + am a_n] - f(t_{n+1-af}, (1-af) q + af q_n, (1-af) v_{n+1} + af v_n) = 0
//! ```
//! by Newton with the Jacobian `J = (1 - am) a0 M + (1 - af) (a1 C_t + K_t)`, `a1 = gamma/(beta h)`.
//! Newmark is `am = af = 0`; for a linear system `J` is the effective stiffness `K + a0 M + a1 C`
//! and one correction gives the effective-stiffness solution exactly.

use crate::error::IntegrateError;
use crate::exact_blocks::flush;
use crate::sparse::LinearSolver;
use crate::state::{State, check_finite};
use crate::system::TangentSystem;

/// Parameters of the Newmark family in generalized-alpha form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImplicitParams {
    pub beta: f64,
    pub gamma: f64,
    pub alpha_m: f64,
    pub alpha_f: f64,
}

impl ImplicitParams {
    /// Newmark with `gamma` in [1/2, 1] and `beta` in [gamma/2, 1/2]: the unconditionally
    /// stable range (`2 beta >= gamma >= 1/2`), the only one accepted since the implicit path
    /// makes no step-size check. Average acceleration: `(1/4, 1/2)`.
    pub fn newmark(beta: f64, gamma: f64) -> Result<Self, IntegrateError> {
        if !(gamma.is_finite() && (0.5..=1.0).contains(&gamma)) {
            return Err(IntegrateError::invalid("gamma", "in [0.5, 1]", gamma));
        }
        if !(beta.is_finite() && beta >= 0.5 * gamma && beta <= 0.5) {
            return Err(IntegrateError::invalid(
                "beta",
                &format!(
                    "in [gamma/2, 0.5] = [{}, 0.5] (unconditional stability)",
                    0.5 * gamma
                ),
                beta,
            ));
        }
        Ok(Self {
            beta,
            gamma,
            alpha_m: 0.0,
            alpha_f: 0.0,
        })
    }

    /// Generalized-alpha with spectral radius at infinite frequency `rho_inf` in [0, 1]:
    /// `am = (2 rho - 1)/(rho + 1)`, `af = rho/(rho + 1)`, `gamma = 1/2 - am + af`,
    /// `beta = (1 - am + af)^2 / 4`. Second order, unconditionally stable.
    pub fn generalized_alpha(rho_inf: f64) -> Result<Self, IntegrateError> {
        if !(rho_inf.is_finite() && (0.0..=1.0).contains(&rho_inf)) {
            return Err(IntegrateError::invalid("rho_inf", "in [0, 1]", rho_inf));
        }
        let am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
        let af = rho_inf / (rho_inf + 1.0);
        Ok(Self {
            beta: 0.25 * (1.0 - am + af).powi(2),
            gamma: 0.5 - am + af,
            alpha_m: am,
            alpha_f: af,
        })
    }
}

/// Newton settings of the implicit step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonSettings {
    /// Converged when `max |dq| <= absolute + relative * max |q|`.
    pub absolute: f64,
    pub relative: f64,
    pub max_iterations: usize,
    /// For non-linear systems, keep the last factorisation across steps and iterate with it
    /// (modified Newton); refactorise only when the sparsity pattern changes or a correction
    /// shrinks by less than 4x. Linear systems always use the exact tangent.
    pub reuse_jacobian: bool,
    /// For non-linear systems with linear blocks ([`crate::SecondOrderSystem::linear_blocks`]):
    /// iterate with a Jacobian that drops the coupling between the blocks and the rest
    /// (a partitioned Jacobian). The converged step is the same (the residual is exact); the
    /// iteration contracts by about the ratio of the coupling stiffness to the blocks' and the
    /// rest's effective stiffness (`~1e-4` for tires on beams), and the matrix's pattern no
    /// longer depends on where the coupling acts, so its symbolic analysis is done once.
    pub partitioned_jacobian: bool,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        Self {
            absolute: 1e-12,
            relative: 1e-10,
            max_iterations: 25,
            reuse_jacobian: true,
            partitioned_jacobian: true,
        }
    }
}

/// An implicit integrator with its state and linear solver.
pub struct Implicit {
    params: ImplicitParams,
    newton: NewtonSettings,
    dt: f64,
    state: State,
    lu: Option<LinearSolver>,
    pattern_key: Option<u64>,
    q_new: Vec<f64>,
    a_new: Vec<f64>,
    /// Acceleration of the step before the current one (for the predictor).
    a_prev: Vec<f64>,
    v_new: Vec<f64>,
    q_mid: Vec<f64>,
    v_mid: Vec<f64>,
    residual: Vec<f64>,
    scratch: Vec<f64>,
    pattern: Vec<(usize, usize)>,
    /// The pattern the current symbolic analysis was made for (sorted, without repeats).
    analysed: Vec<(usize, usize)>,
    /// Partition of each coordinate for a partitioned Jacobian (0: outside every linear
    /// block, `k + 1`: block `k`).
    partition: Option<Vec<u32>>,
}

impl Implicit {
    pub fn new<S: TangentSystem + ?Sized>(
        system: &mut S,
        params: ImplicitParams,
        newton: NewtonSettings,
        dt: f64,
        t0: f64,
        q0: &[f64],
        v0: &[f64],
    ) -> Result<Self, IntegrateError> {
        let state = State::start(system, dt, t0, q0, v0)?;
        let n = state.q.len();
        let a_prev = state.a.clone();
        let blocks = system.linear_blocks();
        let partition = (newton.partitioned_jacobian && !system.is_linear() && !blocks.is_empty())
            .then(|| {
                let mut p = vec![0u32; n];
                for (k, b) in blocks.iter().enumerate() {
                    let end = (b.offset + b.dim).min(n);
                    p[b.offset..end].fill(k as u32 + 1);
                }
                p
            });
        Ok(Self {
            params,
            newton,
            dt,
            state,
            lu: None,
            pattern_key: None,
            q_new: vec![0.0; n],
            a_new: vec![0.0; n],
            a_prev,
            v_new: vec![0.0; n],
            q_mid: vec![0.0; n],
            v_mid: vec![0.0; n],
            residual: vec![0.0; n],
            scratch: vec![0.0; n],
            pattern: Vec::new(),
            analysed: Vec::new(),
            partition,
        })
    }

    pub fn state(&self) -> &State {
        &self.state
    }

    pub fn params(&self) -> ImplicitParams {
        self.params
    }

    /// Advance one step.
    pub fn step<S: TangentSystem + ?Sized>(
        &mut self,
        system: &mut S,
    ) -> Result<(), IntegrateError> {
        let ImplicitParams {
            beta,
            gamma,
            alpha_m: am,
            alpha_f: af,
        } = self.params;
        let h = self.dt;
        let (a0, a1, a2, a3) = (
            1.0 / (beta * h * h),
            gamma / (beta * h),
            1.0 / (beta * h),
            0.5 / beta - 1.0,
        );
        let (a6, a7) = (h * (1.0 - gamma), gamma * h);
        let t_new = self.state.t0 + (self.state.step + 1) as f64 * h;
        let t_mid = t_new - af * h;
        let (cm, cc, ck) = ((1.0 - am) * a0, (1.0 - af) * a1, 1.0 - af);

        // Predictor: the Taylor series to third order with the jerk from the last two
        // accelerations (constant acceleration on the first step), which leaves the Newton
        // iteration an initial error of order h^4 instead of h^3.
        let (c2, c3) = (0.5 * h * h, h * h / 6.0);
        let c3 = if self.state.step > 0 { c3 } else { 0.0 };
        {
            let s = &self.state;
            for ((((qn, q), v), a), ap) in self
                .q_new
                .iter_mut()
                .zip(&s.q)
                .zip(&s.v)
                .zip(&s.a)
                .zip(&self.a_prev)
            {
                *qn = q + h * v + c2 * a + c3 * (a - ap);
            }
        }
        let linear = system.is_linear();
        let constant = system.tangent_is_constant();
        let reuse = !linear && self.newton.reuse_jacobian;
        // A partitioned Jacobian's pattern does not depend on where the coupling acts, and it
        // is an approximation by design (modified Newton refactorises when it contracts
        // poorly): the tires' positions are not watched for it.
        let pattern_changed =
            self.partition.is_none() && self.pattern_key != Some(system.pattern_key(t_mid));
        let mut need_factor = self.lu.is_none() || pattern_changed || !(constant || reuse);
        let mut fresh = false;
        let mut previous = f64::INFINITY;
        let mut converged = false;
        let mut correction = f64::INFINITY;
        for _ in 0..self.newton.max_iterations.max(1) {
            self.kinematics(a0, a2, a3, a6, a7, af);
            // residual = M [(1-am) a_new + am a_n] - f(t_mid, q_mid, v_mid)
            if am == 0.0 {
                system.mass_times(&self.a_new, &mut self.residual);
            } else {
                for ((x, an), a) in self.scratch.iter_mut().zip(&self.a_new).zip(&self.state.a) {
                    *x = (1.0 - am) * an + am * a;
                }
                system.mass_times(&self.scratch, &mut self.residual);
            }
            system.force(t_mid, &self.q_mid, &self.v_mid, &mut self.scratch);
            for (r, f) in self.residual.iter_mut().zip(&self.scratch) {
                *r = f - *r; // = -g
            }
            if need_factor {
                self.refactor(system, t_mid, cm, cc, ck)?;
                need_factor = false;
                fresh = true;
            }
            let lu = self.lu.as_mut().expect("factorized above");
            lu.solve_in_place(&mut self.residual);
            let (mut dmax, mut qmax) = (0.0f64, 0.0f64);
            for (q, d) in self.q_new.iter_mut().zip(&self.residual) {
                *q += d;
                dmax = dmax.max(d.abs());
                qmax = qmax.max(q.abs());
            }
            if !dmax.is_finite() {
                break;
            }
            correction = dmax;
            if linear || dmax <= self.newton.absolute + self.newton.relative * qmax {
                converged = true;
                break;
            }
            // A stale Jacobian that contracts poorly is replaced by the exact one.
            if reuse && !fresh && dmax > 0.25 * previous {
                need_factor = true;
            }
            previous = dmax;
        }
        if !converged && correction.is_finite() {
            return Err(IntegrateError::NoConvergence {
                t: t_new,
                iterations: self.newton.max_iterations,
                correction,
            });
        }
        self.kinematics(a0, a2, a3, a6, a7, af);
        let s = &mut self.state;
        // The new state, with decayed modes flushed to zero (they would otherwise sink into
        // the subnormal range, exact_blocks::flush); the old acceleration kept for the
        // predictor.
        std::mem::swap(&mut self.a_prev, &mut s.a);
        for (x, y) in s.q.iter_mut().zip(&self.q_new) {
            *x = flush(*y);
        }
        for (x, y) in s.v.iter_mut().zip(&self.v_new) {
            *x = flush(*y);
        }
        for (x, y) in s.a.iter_mut().zip(&self.a_new) {
            *x = flush(*y);
        }
        s.step += 1;
        s.t = t_new;
        check_finite(system, s)
    }

    /// a_new, v_new from q_new; the interpolated q_mid, v_mid.
    fn kinematics(&mut self, a0: f64, a2: f64, a3: f64, a6: f64, a7: f64, af: f64) {
        let s = &self.state;
        let old = s.q.iter().zip(&s.v).zip(&s.a);
        let new = self
            .q_new
            .iter()
            .zip(self.a_new.iter_mut())
            .zip(self.v_new.iter_mut());
        let mid = self.q_mid.iter_mut().zip(self.v_mid.iter_mut());
        for ((((q, v), a), ((qn, an), vn)), (qm, vm)) in old.zip(new).zip(mid) {
            let acc = a0 * (qn - q) - a2 * v - a3 * a;
            let vel = v + a6 * a + a7 * acc;
            *an = acc;
            *vn = vel;
            *qm = (1.0 - af) * qn + af * q;
            *vm = (1.0 - af) * vel + af * v;
        }
    }

    /// The pattern of `system` at `t` (within partitions for a partitioned Jacobian) and a
    /// new symbolic analysis when it differs from the last one.
    fn analyse<S: TangentSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
    ) -> Result<(), IntegrateError> {
        self.pattern.clear();
        system.pattern(t, &mut self.pattern);
        if let Some(p) = &self.partition {
            self.pattern.retain(|&(r, c)| p[r] == p[c]);
        }
        self.pattern.sort_unstable();
        self.pattern.dedup();
        if self.lu.is_none() || self.pattern != self.analysed {
            let lu = LinearSolver::new(system.n_dof(), &self.pattern, self.partition.as_deref())
                .map_err(|message| IntegrateError::LinearSolver { t, message })?;
            self.lu = Some(lu);
            std::mem::swap(&mut self.analysed, &mut self.pattern);
        }
        Ok(())
    }

    /// Fill the matrix with `cm M + cc C_t + ck K_t` at the iterate.
    fn assemble<S: TangentSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
        cm: f64,
        cc: f64,
        ck: f64,
    ) {
        let lu = self.lu.as_mut().expect("analysed before");
        let mut asm = lu.partitioned_assembler(self.partition.as_deref());
        system.tangent(t, &self.q_mid, &self.v_mid, cm, cc, ck, &mut asm);
    }

    fn refactor<S: TangentSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
        cm: f64,
        cc: f64,
        ck: f64,
    ) -> Result<(), IntegrateError> {
        // A partitioned Jacobian keeps only entries within the blocks and within the rest,
        // which do not depend on where the coupling acts: its pattern is kept, and rebuilt
        // only if an assembly actually falls outside it.
        let keep = self.partition.is_some() && self.lu.is_some();
        if !keep {
            let key = system.pattern_key(t);
            if self.pattern_key != Some(key) || self.lu.is_none() {
                self.analyse(system, t)?;
            }
            self.pattern_key = Some(key);
        }
        self.assemble(system, t, cm, cc, ck);
        if self
            .lu
            .as_ref()
            .is_some_and(LinearSolver::has_missing_entry)
            && keep
        {
            self.analyse(system, t)?;
            self.assemble(system, t, cm, cc, ck);
        }
        let lu = self.lu.as_mut().expect("built above");
        lu.factorize()
            .map_err(|message| IntegrateError::LinearSolver { t, message })?;
        Ok(())
    }
}
