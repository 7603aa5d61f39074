//! One family's kept modes: solved, damped by the section and the bearings, and laid out
//! element by element for the evaluation at a station.

use super::assemble::{FamilyDofs, FamilyMatrices, Mesh};
use super::eigen;
use crate::error::BeamError;

/// The modes of one family: for each element and each kept mode, the values of the
/// element's local dofs (constrained ones 0), element-major.
#[derive(Debug, Clone)]
pub(crate) struct FamilyModes {
    pub count: usize,
    pub per_element: usize,
    pub values: Vec<f64>,
}

impl FamilyModes {
    /// Local dofs of mode `m` on element `e`.
    #[inline]
    pub fn of(&self, e: usize, m: usize) -> &[f64] {
        let start = (e * self.count + m) * self.per_element;
        &self.values[start..start + self.per_element]
    }
}

/// Solve one family for its `count` lowest modes, with their damping ratios: the section's
/// ratio plus the bearings' dampers on the mode, `phi' C_b phi / (2 omega)` (the modes'
/// off-diagonal damping neglected). A ratio of 1 or more is refused naming `damping_field`,
/// a stiffness the eigen-solver cannot factor naming `stiffness_fields`.
pub(crate) fn family(
    mesh: &Mesh,
    dofs: &FamilyDofs,
    matrices: &FamilyMatrices,
    count: usize,
    section_ratio: f64,
    (stiffness_fields, damping_field): (&str, &str),
) -> Result<(FamilyModes, Vec<(f64, f64)>), BeamError> {
    let (omega, shapes) = eigen::lowest_modes(matrices, count, stiffness_fields)?;
    let mut modes = Vec::with_capacity(count);
    for (m, &w) in omega.iter().enumerate() {
        let bearing: f64 = dofs
            .dampers
            .iter()
            .map(|&(i, c)| c * shapes[(i, m)] * shapes[(i, m)])
            .sum();
        let xi = section_ratio + bearing / (2.0 * w);
        if !crate::section::DAMPING_RATIO.contains(xi) {
            return Err(BeamError::invalid(
                damping_field,
                "small enough that every mode's damping ratio stays below 1",
                format!("a damping ratio of {xi} in mode {} of the family", m + 1),
            ));
        }
        modes.push((w, xi));
    }
    let per = dofs.per_element;
    let mut values = vec![0.0; mesh.n_elements() * count * per];
    for e in 0..mesh.n_elements() {
        for (j, g) in dofs.of_element(e).iter().enumerate() {
            let Some(g) = *g else { continue };
            for m in 0..count {
                values[(e * count + m) * per + j] = shapes[(g, m)];
            }
        }
    }
    Ok((
        FamilyModes {
            count,
            per_element: per,
            values,
        },
        modes,
    ))
}
