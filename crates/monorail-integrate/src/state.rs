//! The state an integrator carries, and the checks every step makes on it.

use crate::error::IntegrateError;
use crate::system::SecondOrderSystem;

/// Time, displacement, velocity and acceleration at the current step.
#[derive(Debug, Clone)]
pub struct State {
    pub t0: f64,
    pub t: f64,
    pub step: u64,
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
}

impl State {
    /// Validate the inputs and compute the initial acceleration `M^{-1} f(t0, q0, v0)`.
    pub(crate) fn start<S: SecondOrderSystem + ?Sized>(
        system: &mut S,
        dt: f64,
        t0: f64,
        q0: &[f64],
        v0: &[f64],
    ) -> Result<Self, IntegrateError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(IntegrateError::invalid("dt", "finite and > 0 (s)", dt));
        }
        if !t0.is_finite() {
            return Err(IntegrateError::invalid("t0", "finite", t0));
        }
        let n = system.n_dof();
        for (name, x) in [("q0", q0), ("v0", v0)] {
            if x.len() != n {
                return Err(IntegrateError::invalid(
                    name,
                    &format!("of length {n} (the system's degrees of freedom)"),
                    x.len(),
                ));
            }
        }
        let mut a = vec![0.0; n];
        system.force(t0, q0, v0, &mut a);
        system.solve_mass(&mut a);
        let state = Self {
            t0,
            t: t0,
            step: 0,
            q: q0.to_vec(),
            v: v0.to_vec(),
            a,
        };
        check_finite(system, &state)?;
        Ok(state)
    }
}

/// `Err(Diverged)` naming the first coordinate that is non-finite or beyond the system's bound.
pub(crate) fn check_finite<S: SecondOrderSystem + ?Sized>(
    system: &S,
    s: &State,
) -> Result<(), IntegrateError> {
    let bound = system.state_bound();
    // One branch-free pass (NaN fails every comparison); the scan below only names the
    // culprit.
    let ok =
        s.q.iter()
            .zip(&s.v)
            .zip(&s.a)
            .fold(true, |ok, ((q, v), a)| {
                ok & (q.abs() <= bound) & (v.abs() <= bound) & a.is_finite()
            });
    if ok {
        return Ok(());
    }
    for i in 0..s.q.len() {
        let (q, v, a) = (s.q[i], s.v[i], s.a[i]);
        let reason = if !(q.is_finite() && v.is_finite() && a.is_finite()) {
            "non-finite displacement, velocity or acceleration"
        } else if q.abs() > bound || v.abs() > bound {
            "displacement or velocity beyond the physical bound"
        } else {
            continue;
        };
        return Err(IntegrateError::Diverged {
            t: s.t,
            dof: i,
            dof_name: system.dof_name(i),
            reason: format!("{reason} (q = {q:.3e}, v = {v:.3e}, a = {a:.3e})"),
        });
    }
    Ok(())
}
