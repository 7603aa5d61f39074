//! Element shape functions and matrices of the girder's finite elements.
//!
//! - Euler bending, torsion `(phi, phi')` and longitudinal motion `(u, u')`: Hermite's
//!   cubics, local dofs `(d_0, d'_0, d_1, d'_1)`; in bending the section rotation is the slope,
//!   `psi = w'`.
//! - Timoshenko bending: `w` cubic (Lagrange, nodes at 0, 1/3, 2/3, 1) and `psi` quadratic
//!   (nodes at 0, 1/2, 1), independent, local dofs `(w_0, psi_0, w_1, psi_1, w_1/3, w_2/3,
//!   psi_1/2)`; the last three are the element's own. `w'` and `psi` are then both quadratic,
//!   so the shear strain `w' - psi` is represented without locking and converges with the
//!   rest: frequencies converge as `h^4`, where the interdependent-interpolation element
//!   (cubic `w` and quadratic `psi` tied by `Phi = 12 E I / (kappa G A l^2)`, shear strain
//!   constant per element) converges only as `h^2` (the test of the mesh shows both).
//!
//! Matrices are integrated by 5-point Gauss-Legendre quadrature, exact for the degree-6
//! products of cubics.

use crate::span::Theory;

/// Local bending dofs of an element at most (Timoshenko).
pub(crate) const MAX_BENDING_DOFS: usize = 7;

/// Local bending dofs of an element of `theory`.
pub(crate) fn bending_dofs(theory: Theory) -> usize {
    match theory {
        Theory::Timoshenko => 7,
        Theory::EulerBernoulli => 4,
    }
}

/// Values of an element's bending shape functions at one point (unused entries 0).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct ShapeValues {
    /// Displacement `w` and its derivative `d/dx`.
    pub w: [f64; MAX_BENDING_DOFS],
    pub w_x: [f64; MAX_BENDING_DOFS],
    /// Section rotation `psi` (slope sense) and its derivative `d/dx`.
    pub psi: [f64; MAX_BENDING_DOFS],
    pub psi_x: [f64; MAX_BENDING_DOFS],
}

/// Hermite's cubics on an element of length `l` at `xi = (x - x_0) / l`: `w` the field,
/// `psi = w'`, `psi_x = w''`.
#[inline]
pub(crate) fn hermite(l: f64, xi: f64) -> ShapeValues {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    let mut s = ShapeValues::default();
    s.w[..4].copy_from_slice(&[
        2.0 * x3 - 3.0 * x2 + 1.0,
        l * (x3 - 2.0 * x2 + xi),
        3.0 * x2 - 2.0 * x3,
        l * (x3 - x2),
    ]);
    s.w_x[..4].copy_from_slice(&[
        6.0 * (x2 - xi) / l,
        3.0 * x2 - 4.0 * xi + 1.0,
        6.0 * (xi - x2) / l,
        3.0 * x2 - 2.0 * xi,
    ]);
    s.psi = s.w_x;
    s.psi_x[..4].copy_from_slice(&[
        (12.0 * xi - 6.0) / (l * l),
        (6.0 * xi - 4.0) / l,
        (6.0 - 12.0 * xi) / (l * l),
        (6.0 * xi - 2.0) / l,
    ]);
    s
}

/// Lagrange basis on `nodes` at `xi`: values and derivatives `d/d xi`.
fn lagrange<const N: usize>(nodes: [f64; N], xi: f64) -> ([f64; N], [f64; N]) {
    let mut value = [0.0; N];
    let mut slope = [0.0; N];
    for i in 0..N {
        let denominator: f64 = (0..N)
            .filter(|&j| j != i)
            .map(|j| nodes[i] - nodes[j])
            .product();
        value[i] = (0..N)
            .filter(|&j| j != i)
            .map(|j| xi - nodes[j])
            .product::<f64>()
            / denominator;
        slope[i] = (0..N)
            .filter(|&k| k != i)
            .map(|k| {
                (0..N)
                    .filter(|&j| j != i && j != k)
                    .map(|j| xi - nodes[j])
                    .product::<f64>()
            })
            .sum::<f64>()
            / denominator;
    }
    (value, slope)
}

/// The Timoshenko element's functions (local dofs as the module docs list them).
#[inline]
pub(crate) fn timoshenko(l: f64, xi: f64) -> ShapeValues {
    let (w, w_xi) = lagrange([0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0], xi);
    let (p, p_xi) = lagrange([0.0, 0.5, 1.0], xi);
    let mut s = ShapeValues::default();
    // (w_0, psi_0, w_1, psi_1, w_1/3, w_2/3, psi_1/2) from the Lagrange orders.
    for (local, node) in [(0, 0), (2, 3), (4, 1), (5, 2)] {
        s.w[local] = w[node];
        s.w_x[local] = w_xi[node] / l;
    }
    for (local, node) in [(1, 0), (3, 2), (6, 1)] {
        s.psi[local] = p[node];
        s.psi_x[local] = p_xi[node] / l;
    }
    s
}

/// The bending functions of `theory`.
#[inline]
pub(crate) fn bending(theory: Theory, l: f64, xi: f64) -> ShapeValues {
    match theory {
        Theory::Timoshenko => timoshenko(l, xi),
        Theory::EulerBernoulli => hermite(l, xi),
    }
}

/// 5-point Gauss-Legendre abscissae on `[0, 1]` and weights (summing to 1).
const GAUSS: [(f64, f64); 5] = {
    const A: f64 = 0.538_469_310_105_683_1;
    const B: f64 = 0.906_179_845_938_664;
    const WA: f64 = 0.478_628_670_499_366_5;
    const WB: f64 = 0.236_926_885_056_189_1;
    const W0: f64 = 0.568_888_888_888_888_9;
    [
        (0.5 * (1.0 - B), 0.5 * WB),
        (0.5 * (1.0 - A), 0.5 * WA),
        (0.5, 0.5 * W0),
        (0.5 * (1.0 + A), 0.5 * WA),
        (0.5 * (1.0 + B), 0.5 * WB),
    ]
};

/// A square element matrix of dimension `dim`, row-major.
#[derive(Debug, Clone)]
pub(crate) struct ElementMatrix {
    pub dim: usize,
    pub values: Vec<f64>,
}

impl ElementMatrix {
    pub fn zeros(dim: usize) -> Self {
        Self {
            dim,
            values: vec![0.0; dim * dim],
        }
    }

    /// `self += c a b'` on the rows `rows..` and columns `cols..` (`a`, `b` of length `n`).
    #[inline]
    fn outer(&mut self, c: f64, a: &[f64], b: &[f64], rows: usize, cols: usize) {
        for (i, ai) in a.iter().enumerate() {
            for (j, bj) in b.iter().enumerate() {
                self.values[(rows + i) * self.dim + cols + j] += c * ai * bj;
            }
        }
    }

    /// `d' A d` over the block from `first` of the size of `d`.
    pub fn quadratic(&self, d: &[f64], first: usize) -> f64 {
        let mut s = 0.0;
        for (i, di) in d.iter().enumerate() {
            for (j, dj) in d.iter().enumerate() {
                s += self.values[(first + i) * self.dim + first + j] * di * dj;
            }
        }
        s
    }
}

/// Rigidities and inertias of one bending plane: `E I`, `kappa G A` (Timoshenko), mass per
/// length `rho A`, rotary inertia `rho I` (only with Timoshenko, as `Span` has it).
#[derive(Debug, Clone, Copy)]
pub(crate) struct BendingPlane {
    pub theory: Theory,
    pub ei: f64,
    pub kga: f64,
    pub rho_a: f64,
    pub rho_i: f64,
}

/// Matrices of a bending element: stiffness, and the translational and rotary mass apart (the
/// mode labels weigh the two kinetic energies).
#[derive(Debug, Clone)]
pub(crate) struct BendingElement {
    pub stiffness: ElementMatrix,
    pub mass_translation: ElementMatrix,
    pub mass_rotation: ElementMatrix,
}

impl BendingPlane {
    /// `K = int E I psi_x psi_x' + kGA (w_x - psi)(w_x - psi)'` (Euler: `E I w'' w''`),
    /// `M = int rho A w w' + rho I psi psi'` (Euler: `rho A w w'`).
    pub fn element(&self, l: f64) -> BendingElement {
        let n = bending_dofs(self.theory);
        let timoshenko = self.theory == Theory::Timoshenko;
        let mut out = BendingElement {
            stiffness: ElementMatrix::zeros(n),
            mass_translation: ElementMatrix::zeros(n),
            mass_rotation: ElementMatrix::zeros(n),
        };
        for (xi, weight) in GAUSS {
            let s = bending(self.theory, l, xi);
            let dx = weight * l;
            let (psi_x, w) = (&s.psi_x[..n], &s.w[..n]);
            out.stiffness.outer(self.ei * dx, psi_x, psi_x, 0, 0);
            out.mass_translation.outer(self.rho_a * dx, w, w, 0, 0);
            if timoshenko {
                let gamma: Vec<f64> = (0..n).map(|i| s.w_x[i] - s.psi[i]).collect();
                out.stiffness.outer(self.kga * dx, &gamma, &gamma, 0, 0);
                out.mass_rotation
                    .outer(self.rho_i * dx, &s.psi[..n], &s.psi[..n], 0, 0);
            }
        }
        out
    }
}

/// Hermite element of a field `f` with energies `1/2 int (c0 f_x^2 + c1 f_xx^2)` and
/// `1/2 int (m0 f_t^2 + m1 f_xt^2)`: torsion (`G J`, `E I_w`; `rho (I_p + A e^2)`,
/// `rho I_w`) and longitudinal motion (`E A`, 0; `rho A`, 0). Returns `(K, M)`.
pub(crate) fn hermite_element(
    l: f64,
    c0: f64,
    c1: f64,
    m0: f64,
    m1: f64,
) -> (ElementMatrix, ElementMatrix) {
    let (mut k, mut m) = (ElementMatrix::zeros(4), ElementMatrix::zeros(4));
    for (xi, weight) in GAUSS {
        let s = hermite(l, xi);
        let dx = weight * l;
        let (f, f_x, f_xx) = (&s.w[..4], &s.w_x[..4], &s.psi_x[..4]);
        k.outer(c0 * dx, f_x, f_x, 0, 0);
        k.outer(c1 * dx, f_xx, f_xx, 0, 0);
        m.outer(m0 * dx, f, f, 0, 0);
        m.outer(m1 * dx, f_x, f_x, 0, 0);
    }
    (k, m)
}

/// The lateral-torsion element: lateral bending `(v, theta)` in the first `n` dofs
/// ([`bending_dofs`]), torsion `(phi, phi')` in the last four, coupled by the kinetic
/// energy's `-rho A e v_t phi_t` (`coupling = -rho A e`). Returns `(K, M)`.
pub(crate) fn lateral_element(
    plane: &BendingPlane,
    torsion: (ElementMatrix, ElementMatrix),
    coupling: f64,
    l: f64,
) -> (ElementMatrix, ElementMatrix) {
    let bend = plane.element(l);
    let n = bend.stiffness.dim;
    let dim = n + 4;
    let (mut k, mut m) = (ElementMatrix::zeros(dim), ElementMatrix::zeros(dim));
    for i in 0..n {
        for j in 0..n {
            k.values[i * dim + j] = bend.stiffness.values[i * n + j];
            m.values[i * dim + j] =
                bend.mass_translation.values[i * n + j] + bend.mass_rotation.values[i * n + j];
        }
    }
    let (kt, mt) = torsion;
    for i in 0..4 {
        for j in 0..4 {
            k.values[(n + i) * dim + n + j] = kt.values[i * 4 + j];
            m.values[(n + i) * dim + n + j] = mt.values[i * 4 + j];
        }
    }
    for (xi, weight) in GAUSS {
        let v = bending(plane.theory, l, xi);
        let phi = hermite(l, xi);
        let c = coupling * weight * l;
        m.outer(c, &v.w[..n], &phi.w[..4], 0, n);
        m.outer(c, &phi.w[..4], &v.w[..n], n, 0);
    }
    (k, m)
}
