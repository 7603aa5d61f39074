//! The girder's mesh, the numbering of each family's coordinates and the assembly of its
//! stiffness and mass.
//!
//! A rigid bearing constrains its coordinate: the coordinate is not numbered (`None`), so the
//! assembled matrices are those of the constrained system. An elastic bearing adds its
//! stiffness to the diagonal entry of the support's coordinate, and its damper is kept aside
//! for the modal damping.

use faer::Mat;

use super::bearings::Support;
use super::element::{BendingPlane, ElementMatrix, bending_dofs, hermite_element, lateral_element};
use crate::span::Theory;

/// Nodes of the girder: the supports and the element ends between them.
#[derive(Debug, Clone)]
pub(crate) struct Mesh {
    /// Station of each node (m), ascending from 0.
    pub nodes: Vec<f64>,
    /// Node index of each support, the girder's ends included.
    pub supports: Vec<usize>,
}

impl Mesh {
    /// `elements[i]` equal elements on span `i`; the support stations are the spans' running
    /// sums, so a node sits exactly on every support.
    pub fn new(spans: &[f64], elements: &[usize]) -> Self {
        let mut nodes = vec![0.0];
        let mut supports = vec![0];
        let mut start = 0.0;
        for (&l, &n) in spans.iter().zip(elements) {
            let end = start + l;
            nodes.extend((1..n).map(|j| start + l * j as f64 / n as f64));
            nodes.push(end);
            supports.push(nodes.len() - 1);
            start = end;
        }
        Self { nodes, supports }
    }

    pub fn n_elements(&self) -> usize {
        self.nodes.len() - 1
    }

    pub fn element_length(&self, e: usize) -> f64 {
        self.nodes[e + 1] - self.nodes[e]
    }

    /// Whether node `i` is a support between two spans.
    pub fn inner_support(&self, i: usize) -> bool {
        i != 0 && i + 1 != self.nodes.len() && self.supports.binary_search(&i).is_ok()
    }

    /// Whether node `i` is a support.
    pub fn support(&self, i: usize) -> bool {
        self.supports.binary_search(&i).is_ok()
    }
}

/// The coordinates of one family: for each element, the family index of each local dof
/// (`None`: constrained), and the bearings' springs and dampers on the free ones.
#[derive(Debug, Clone)]
pub(crate) struct FamilyDofs {
    /// Local dofs per element.
    pub per_element: usize,
    pub count: usize,
    /// `per_element` entries per element.
    pub elements: Vec<Option<usize>>,
    pub springs: Vec<(usize, f64)>,
    pub dampers: Vec<(usize, f64)>,
}

impl FamilyDofs {
    fn new(per_element: usize) -> Self {
        Self {
            per_element,
            count: 0,
            elements: Vec::new(),
            springs: Vec::new(),
            dampers: Vec::new(),
        }
    }

    /// A new coordinate, or `None` where `support` is rigid (with its spring and damper
    /// recorded where it is elastic).
    fn number(&mut self, support: Option<&Support>) -> Option<usize> {
        if support.is_some_and(Support::rigid) {
            return None;
        }
        let i = self.count;
        self.count += 1;
        if let Some(s) = support {
            self.springs.push((i, s.stiffness.unwrap_or(0.0)));
            if s.damping > 0.0 {
                self.dampers.push((i, s.damping));
            }
        }
        Some(i)
    }

    /// The local dofs of element `e`.
    pub fn of_element(&self, e: usize) -> &[Option<usize>] {
        &self.elements[e * self.per_element..(e + 1) * self.per_element]
    }
}

/// Vertical family: `(w, psi)` at every node, `w` on the vertical bearing at the supports;
/// Timoshenko elements add their own three. Element dofs as `element.rs` orders them.
pub(crate) fn vertical_dofs(mesh: &Mesh, bearing: &Support, theory: Theory) -> FamilyDofs {
    let internal = bending_dofs(theory) - 4;
    let mut f = FamilyDofs::new(4 + internal);
    let nodes: Vec<[Option<usize>; 2]> = (0..mesh.nodes.len())
        .map(|i| {
            let w = f.number(mesh.support(i).then_some(bearing));
            [w, f.number(None)]
        })
        .collect();
    for pair in nodes.windows(2) {
        f.elements
            .extend([pair[0][0], pair[0][1], pair[1][0], pair[1][1]]);
        for _ in 0..internal {
            let i = f.number(None);
            f.elements.push(i);
        }
    }
    f
}

/// Lateral-torsion family: `(v, theta, phi, phi')` at every node, `v` on the lateral and
/// `phi` on the torsional bearing at the supports, and the Timoshenko elements' own bending
/// dofs. Element dofs: the bending ones (as `element.rs` orders them), then `(phi_0, phi'_0,
/// phi_1, phi'_1)`.
///
/// Without warping rigidity (`split_twist`), the rate of twist jumps at an inner support
/// (the support's reaction torque), so each side of it gets its own `phi'`; with warping the
/// section's warping is continuous over the support and so is `phi'`.
pub(crate) fn lateral_dofs(
    mesh: &Mesh,
    lateral: &Support,
    torsional: &Support,
    theory: Theory,
    split_twist: bool,
) -> FamilyDofs {
    let internal = bending_dofs(theory) - 4;
    let mut f = FamilyDofs::new(8 + internal);
    // (v, theta, phi, phi' on the left, phi' on the right)
    let nodes: Vec<[Option<usize>; 5]> = (0..mesh.nodes.len())
        .map(|i| {
            let support = mesh.support(i);
            let v = f.number(support.then_some(lateral));
            let theta = f.number(None);
            let phi = f.number(support.then_some(torsional));
            let left = f.number(None);
            let right = if split_twist && mesh.inner_support(i) {
                f.number(None)
            } else {
                left
            };
            [v, theta, phi, left, right]
        })
        .collect();
    for pair in nodes.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        f.elements.extend([a[0], a[1], b[0], b[1]]);
        for _ in 0..internal {
            let i = f.number(None);
            f.elements.push(i);
        }
        f.elements.extend([a[2], a[4], b[2], b[3]]);
    }
    f
}

/// Longitudinal family: `(u, u')` at every node, `u` on the longitudinal bearing at the first
/// support only (the others slide). Element dofs `(u_0, u'_0, u_1, u'_1)`.
pub(crate) fn longitudinal_dofs(mesh: &Mesh, bearing: &Support) -> FamilyDofs {
    let mut f = FamilyDofs::new(4);
    let nodes: Vec<[Option<usize>; 2]> = (0..mesh.nodes.len())
        .map(|i| {
            let u = f.number((i == 0).then_some(bearing));
            [u, f.number(None)]
        })
        .collect();
    for pair in nodes.windows(2) {
        f.elements
            .extend([pair[0][0], pair[0][1], pair[1][0], pair[1][1]]);
    }
    f
}

/// Stiffness and mass of one family, dense (the eigen-solver is dense).
pub(crate) struct FamilyMatrices {
    pub stiffness: Mat<f64>,
    pub mass: Mat<f64>,
}

impl FamilyMatrices {
    /// Zero matrices with the bearings' springs on their diagonal entries.
    fn new(dofs: &FamilyDofs) -> Self {
        let mut out = Self {
            stiffness: Mat::zeros(dofs.count, dofs.count),
            mass: Mat::zeros(dofs.count, dofs.count),
        };
        for &(i, k) in &dofs.springs {
            out.stiffness[(i, i)] += k;
        }
        out
    }

    /// Add element `e`'s matrices `k`, `m` (of `dofs.per_element` dofs).
    fn scatter(&mut self, dofs: &FamilyDofs, e: usize, k: &ElementMatrix, m: &ElementMatrix) {
        let local = dofs.of_element(e);
        let d = dofs.per_element;
        for (i, gi) in local.iter().enumerate() {
            let Some(gi) = *gi else { continue };
            for (j, gj) in local.iter().enumerate() {
                let Some(gj) = *gj else { continue };
                self.stiffness[(gi, gj)] += k.values[i * d + j];
                self.mass[(gi, gj)] += m.values[i * d + j];
            }
        }
    }

    /// Assemble every element of `mesh`, `element(l)` giving `(K, M)` of a length.
    pub fn assemble(
        mesh: &Mesh,
        dofs: &FamilyDofs,
        element: impl Fn(f64) -> (ElementMatrix, ElementMatrix),
    ) -> Self {
        let mut out = Self::new(dofs);
        for e in 0..mesh.n_elements() {
            let (k, m) = element(mesh.element_length(e));
            out.scatter(dofs, e, &k, &m);
        }
        out
    }
}

/// `(K, M)` of a vertical bending element.
pub(crate) fn vertical_element(plane: &BendingPlane, l: f64) -> (ElementMatrix, ElementMatrix) {
    let el = plane.element(l);
    let mut m = el.mass_translation;
    for (a, b) in m.values.iter_mut().zip(&el.mass_rotation.values) {
        *a += b;
    }
    (el.stiffness, m)
}

/// Torsion's rigidities and inertias: `G J`, `E I_w`, `rho (I_p + A e^2)`, `rho I_w`, and
/// the shear-centre coupling `-rho A e`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TorsionLine {
    pub gj: f64,
    pub eiw: f64,
    pub inertia: f64,
    pub warping_inertia: f64,
    pub coupling: f64,
}

/// `(K, M)` of a lateral-torsion element.
pub(crate) fn lateral_torsion_element(
    plane: &BendingPlane,
    torsion: &TorsionLine,
    l: f64,
) -> (ElementMatrix, ElementMatrix) {
    let t = hermite_element(
        l,
        torsion.gj,
        torsion.eiw,
        torsion.inertia,
        torsion.warping_inertia,
    );
    lateral_element(plane, t, torsion.coupling, l)
}
