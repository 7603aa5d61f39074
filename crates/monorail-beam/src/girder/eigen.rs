//! The lowest modes of one family, `K x = lambda M x`, by faer.
//!
//! The problem is solved in its inverse form `M x = mu K x`, `mu = 1 / lambda`: with the
//! Cholesky factor `K = L L'` it becomes the symmetric `B y = mu y`, `B = L^-1 M L^-T`, and
//! `x = L^-T y`. A dense symmetric eigen-solver's error is about `eps` times the largest
//! eigenvalue: in the direct form (`L^-1 K L^-T` from `M = L L'`) that is the highest
//! element mode's `omega^2`, which on a fine mesh swamps the lowest modes (a 400-element
//! span loses them entirely); in the inverse form it is `1 / omega_1^2`, so the lowest modes,
//! the ones kept, carry round-off alone. `K` is positive definite because every bearing has
//! a positive stiffness (a girder on them is no mechanism).

use faer::{Mat, Side};

use super::assemble::FamilyMatrices;
use crate::error::BeamError;

/// The `count` lowest eigenpairs: circular frequencies ascending and the mass-normalised
/// modes (`x' M x = 1`) as the columns of a `n x count` matrix.
///
/// The bearings' ranges keep `K` positive definite; should round-off still defeat its
/// factor (a bearing at the edge of its range on an extreme section), the error names
/// `stiffness_fields` rather than the solver panicking.
pub(crate) fn lowest_modes(
    family: &FamilyMatrices,
    count: usize,
    stiffness_fields: &str,
) -> Result<(Vec<f64>, Mat<f64>), BeamError> {
    let llt = family.stiffness.llt(Side::Lower).map_err(|_| {
        BeamError::invalid(
            stiffness_fields,
            "a stiffness that leaves the girder restrained to round-off",
            "a stiffness matrix that is not positive definite",
        )
    })?;
    let l = llt.L();
    // B = L^-1 (L^-1 M)': M is symmetric, so this is L^-1 M L^-T.
    let mut b = family.mass.clone();
    l.solve_lower_triangular_in_place(b.as_mut());
    let mut b = b.transpose().to_owned();
    l.solve_lower_triangular_in_place(b.as_mut());
    let n = b.nrows();
    let b = Mat::from_fn(n, n, |i, j| 0.5 * (b[(i, j)] + b[(j, i)]));
    let eig = b
        .self_adjoint_eigen(Side::Lower)
        .expect("the symmetric eigen-solver converges on a finite matrix");
    // Ascending mu: the largest, the lowest modes, are the last columns.
    let mu = eig.S().column_vector();
    let columns: Vec<usize> = (0..count).map(|i| n - 1 - i).collect();
    let mut modes = Mat::from_fn(n, count, |r, c| eig.U()[(r, columns[c])]);
    l.transpose()
        .solve_upper_triangular_in_place(modes.as_mut());
    let mut omega = Vec::with_capacity(count);
    for (c, &col) in columns.iter().enumerate() {
        // x' K x = 1, so x' M x = mu; mass-normalise by the computed product, not by mu.
        let x = modes.col(c);
        let mx = &family.mass * x;
        let scale = 1.0 / (x.transpose() * &mx).sqrt();
        for r in 0..n {
            modes[(r, c)] *= scale;
        }
        omega.push(1.0 / mu[col].sqrt());
    }
    Ok((omega, modes))
}
