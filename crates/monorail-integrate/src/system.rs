//! The second-order systems the integrators advance.

/// One bound of the explicit stability check: a circular frequency (rad/s) that bounds part of
/// the system's spectrum, the damping ratio that goes with it and what it comes from.
#[derive(Debug, Clone, PartialEq)]
pub struct StiffMode {
    pub omega: f64,
    pub damping_ratio: f64,
    pub source: String,
    /// The bound is a mode of the system's linear blocks (stiffened by what couples to them):
    /// an integrator that advances those blocks exactly need not resolve it.
    pub in_linear_blocks: bool,
    /// The bound is the coupled frequency of a contact between the explicitly integrated part
    /// and the linear blocks, `omega^2 = k (1 / m_v + sum_j phi_j^2)` (`k` the contact
    /// stiffness, `m_v` the explicit side's mass, `phi_j` the blocks' mass-normalised modes at
    /// the contact), and this is the blocks' share of it, `k sum_j phi_j^2 / omega^2`, in
    /// [0, 1]. With the blocks advanced exactly such a contact is explicit on both sides but
    /// integrated by two different schemes, whose limit is lower than Zhai's
    /// ([`crate::zhai::contact_critical_omega_h`]).
    pub contact_share: Option<f64>,
}

impl StiffMode {
    /// A bound of the explicitly integrated part.
    pub fn new(omega: f64, damping_ratio: f64, source: impl Into<String>) -> Self {
        Self {
            omega,
            damping_ratio,
            source: source.into(),
            in_linear_blocks: false,
            contact_share: None,
        }
    }

    /// The coupled frequency of a contact with the linear blocks ([`Self::contact_share`]),
    /// `share` the blocks' part of `omega^2` (clamped to [0, 1]).
    pub fn contact(omega: f64, damping_ratio: f64, share: f64, source: impl Into<String>) -> Self {
        Self {
            contact_share: Some(if share.is_nan() {
                1.0
            } else {
                share.clamp(0.0, 1.0)
            }),
            ..Self::new(omega, damping_ratio, source)
        }
    }

    /// A bound that comes from the linear blocks' own modes.
    pub fn of_linear_blocks(omega: f64, damping_ratio: f64, source: impl Into<String>) -> Self {
        Self {
            in_linear_blocks: true,
            ..Self::new(omega, damping_ratio, source)
        }
    }
}

/// Coordinates `offset..offset + dim` whose equations are linear with constant matrices,
/// `M_b q_b'' + C_b q_b' + K_b q_b = g_b(t, q, q')`, where `g_b` is everything else `f` puts
/// on them (the coupling to the rest of the system). `M_b`, `C_b`, `K_b` are `dim x dim`,
/// row-major, symmetric, `M_b` and `K_b` positive definite, and the damping is modal
/// (`C_b` diagonal in the undamped eigenvectors), so the block splits into independent damped
/// oscillators.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearBlock {
    pub offset: usize,
    pub dim: usize,
    pub mass: Vec<f64>,
    pub damping: Vec<f64>,
    pub stiffness: Vec<f64>,
}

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

    /// Bounds of the stiffest parts of the system, for the explicit stability check: every
    /// natural circular frequency of the system must be bounded by one of these. Called once,
    /// before the first step.
    fn stiffest_modes(&self) -> Vec<StiffMode>;

    /// The system's linear, time-invariant blocks ([`LinearBlock`]), disjoint and in
    /// ascending order of offset: the explicit integrator advances them exactly over each step
    /// ([`crate::zhai::BlockTreatment::Exact`]), so their own modes do not limit the step.
    /// Default: none.
    fn linear_blocks(&self) -> Vec<LinearBlock> {
        Vec::new()
    }

    /// The rates an explicit step that advances the linear blocks exactly needs, in one pass:
    /// overwrite `out` with `M^{-1} f(t, q, q')` on the coordinates outside the blocks and with
    /// the coupling force `g_b` (`f` without the blocks' own `-C_b q_b' - K_b q_b`, not divided
    /// by the mass) on the blocks' coordinates, and return `true`. The default returns `false`
    /// without writing: the integrator then calls `force` and `solve_mass` and recovers the
    /// coupling from the acceleration. Called once per explicit step; it must not allocate.
    fn coupling_rates(&mut self, _t: f64, _q: &[f64], _q_dot: &[f64], _out: &mut [f64]) -> bool {
        false
    }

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
