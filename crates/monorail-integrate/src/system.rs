//! The second-order systems the integrators advance.

/// A mechanical system `M q'' = f(t, q, q')`, where `f` holds every force but inertia
/// (`f = F(t, q, q') - C q' - K q` for a linear system).
pub trait SecondOrderSystem {
    /// Number of generalized coordinates.
    fn n_dof(&self) -> usize;

    /// Write `f(t, q, q')` into `f` (overwrite). Called once per explicit step; it must not
    /// allocate.
    fn force(&mut self, t: f64, q: &[f64], q_dot: &[f64], f: &mut [f64]);

    /// Overwrite `rhs` with `M^{-1} rhs`. The mass matrix is constant.
    fn solve_mass(&self, rhs: &mut [f64]);

    /// `(omega, damping_ratio, source)` of the stiffest parts of the system, for the explicit
    /// stability check: every natural circular frequency of the system must be bounded by one
    /// of these. Called once, before the first step.
    fn stiffest_modes(&self) -> Vec<(f64, f64, String)>;

    /// A human-readable name of coordinate `dof` for error messages.
    fn dof_name(&self, dof: usize) -> String {
        format!("dof {dof}")
    }

    /// Largest plausible magnitude of any coordinate or velocity; beyond it a run is declared
    /// diverged. Default 1e6 (metres, radians, metres per second for the models here).
    fn state_bound(&self) -> f64 {
        1e6
    }
}

/// A system that also gives its tangent matrices, for the implicit integrators.
pub trait TangentSystem: SecondOrderSystem {
    /// `out = M x`.
    fn mass_times(&self, x: &[f64], out: &mut [f64]);

    /// An identifier of the tangent's sparsity pattern at time `t`; the pattern is rebuilt
    /// (and its symbolic factorisation redone) only when this changes.
    fn pattern_key(&self, t: f64) -> u64;

    /// Every `(row, col)` where the tangent may be non-zero while the key is unchanged
    /// (repeats allowed). Called only when the key changes.
    fn pattern(&self, t: f64, entries: &mut Vec<(usize, usize)>);

    /// Add `cm M + cc C_t + ck K_t` at `(t, q, q')` into `out`, where `C_t = -df/dq'` and
    /// `K_t = -df/dq`.
    #[allow(clippy::too_many_arguments)]
    fn tangent(
        &mut self,
        t: f64,
        q: &[f64],
        q_dot: &[f64],
        cm: f64,
        cc: f64,
        ck: f64,
        out: &mut crate::sparse::TangentAssembler<'_>,
    );

    /// `f` is affine in `(q, q')` at each `t`: one Newton correction solves a step exactly.
    fn is_linear(&self) -> bool {
        false
    }

    /// The tangents do not depend on `t`, `q` or `q'`: factorise once for the whole run.
    fn tangent_is_constant(&self) -> bool {
        false
    }
}
