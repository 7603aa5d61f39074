//! A square sparse matrix with a fixed pattern, refilled in place and factorised with faer's
//! sparse LU; the symbolic analysis is done once per pattern, the numeric storage and the
//! scratch memory are reused, so a refactorisation allocates nothing.

use faer::Par;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::lu::{NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::sparse::{Pair, SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut};

/// Write access to the values of a [`SparseLu`] matrix by `(row, col)`.
pub struct TangentAssembler<'a> {
    col_ptr: &'a [usize],
    row_idx: &'a [usize],
    values: &'a mut [f64],
    missing: &'a mut Option<(usize, usize)>,
    /// Partition of each coordinate when the matrix keeps only entries within a partition
    /// (a partitioned Jacobian): entries across partitions are dropped.
    partition: Option<&'a [u32]>,
}

impl TangentAssembler<'_> {
    /// `A[row, col] += value`. An entry outside the declared pattern is remembered and
    /// reported by the integrator as an error; with a partitioned Jacobian an entry across
    /// partitions is dropped.
    #[inline]
    pub fn add(&mut self, row: usize, col: usize, value: f64) {
        if let Some(p) = self.partition
            && p[row] != p[col]
        {
            return;
        }
        let (lo, hi) = (self.col_ptr[col], self.col_ptr[col + 1]);
        match self.row_idx[lo..hi].binary_search(&row) {
            Ok(k) => self.values[lo + k] += value,
            Err(_) => {
                if value != 0.0 && self.missing.is_none() {
                    *self.missing = Some((row, col));
                }
            }
        }
    }

    /// Whether the matrix drops the coupling between different linear blocks and the rest of
    /// the system (a partitioned Jacobian): the system may then skip computing those entries.
    #[inline]
    pub fn drops_block_coupling(&self) -> bool {
        self.partition.is_some()
    }
}

/// Sparse matrix + LU factorisation with reusable symbolic analysis.
pub struct SparseLu {
    symbolic: SymbolicSparseColMat<usize>,
    values: Vec<f64>,
    lu_symbolic: SymbolicLu<usize>,
    numeric: NumericLu<usize, f64>,
    factor_scratch: MemBuffer,
    solve_scratch: MemBuffer,
    missing: Option<(usize, usize)>,
}

impl SparseLu {
    /// Build the pattern and its symbolic LU for an `n x n` matrix. The diagonal is always
    /// part of the pattern.
    pub fn new(n: usize, entries: &[(usize, usize)]) -> Result<Self, String> {
        let mut pairs: Vec<Pair<usize, usize>> = entries
            .iter()
            .map(|&(row, col)| Pair { row, col })
            .collect();
        pairs.extend((0..n).map(|i| Pair { row: i, col: i }));
        let (symbolic, _) = SymbolicSparseColMat::try_new_from_indices(n, n, &pairs)
            .map_err(|e| format!("sparsity pattern: {e:?}"))?;
        let lu_symbolic = factorize_symbolic_lu(symbolic.as_ref(), Default::default())
            .map_err(|e| format!("symbolic LU: {e:?}"))?;
        let factor_scratch = MemBuffer::new(
            lu_symbolic.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()),
        );
        let solve_scratch = MemBuffer::new(lu_symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
        let nnz = symbolic.row_idx().len();
        Ok(Self {
            symbolic,
            values: vec![0.0; nnz],
            lu_symbolic,
            numeric: NumericLu::new(),
            factor_scratch,
            solve_scratch,
            missing: None,
        })
    }

    /// Zero the values and hand out an assembler for them.
    pub fn assembler(&mut self) -> TangentAssembler<'_> {
        self.partitioned_assembler(None)
    }

    /// [`SparseLu::assembler`] that keeps only entries within one partition
    /// (`partition[i]` of coordinate `i`) when `partition` is given.
    pub fn partitioned_assembler<'a>(
        &'a mut self,
        partition: Option<&'a [u32]>,
    ) -> TangentAssembler<'a> {
        self.values.fill(0.0);
        self.missing = None;
        TangentAssembler {
            col_ptr: self.symbolic.col_ptr(),
            row_idx: self.symbolic.row_idx(),
            values: &mut self.values,
            missing: &mut self.missing,
            partition,
        }
    }

    /// Numeric LU of the current values (the first call allocates the factor storage; later
    /// calls with the same pattern reuse it).
    pub fn factorize(&mut self) -> Result<(), String> {
        if let Some((r, c)) = self.missing {
            return Err(format!(
                "tangent entry ({r}, {c}) is outside the declared sparsity pattern"
            ));
        }
        let a = SparseColMatRef::new(self.symbolic.as_ref(), &self.values);
        self.lu_symbolic
            .factorize_numeric_lu(
                &mut self.numeric,
                a,
                Par::Seq,
                MemStack::new(&mut self.factor_scratch),
                Default::default(),
            )
            .map(|_| ())
            .map_err(|e| format!("numeric LU: {e:?}"))
    }

    /// Overwrite `rhs` with `A^{-1} rhs` using the last factorisation.
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        let lu = faer::sparse::linalg::lu::LuRef::new_unchecked(&self.lu_symbolic, &self.numeric);
        let n = rhs.len();
        lu.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(rhs, n, 1),
            Par::Seq,
            MemStack::new(&mut self.solve_scratch),
        );
    }

    /// The value at `(row, col)` (0 outside the pattern); for diagnostics and tests.
    pub fn get(&self, row: usize, col: usize) -> f64 {
        let (cp, ri) = (self.symbolic.col_ptr(), self.symbolic.row_idx());
        let (lo, hi) = (cp[col], cp[col + 1]);
        ri[lo..hi]
            .binary_search(&row)
            .map_or(0.0, |k| self.values[lo + k])
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.values.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_nonsymmetric_system_and_refactors_with_new_values() {
        // A = [[4, 1, 0], [2, 5, 1], [0, 3, 6]]; b chosen from x = (1, -2, 3).
        let entries = [(0, 0), (0, 1), (1, 0), (1, 1), (1, 2), (2, 1), (2, 2)];
        let mut lu = SparseLu::new(3, &entries).unwrap();
        for scale in [1.0, 2.5] {
            {
                let mut a = lu.assembler();
                for &(r, c, v) in &[
                    (0, 0, 4.0),
                    (0, 1, 1.0),
                    (1, 0, 2.0),
                    (1, 1, 5.0),
                    (1, 2, 1.0),
                    (2, 1, 3.0),
                    (2, 2, 6.0),
                ] {
                    a.add(r, c, scale * v);
                }
            }
            lu.factorize().unwrap();
            let x = [1.0, -2.0, 3.0];
            let mut b = [
                scale * (4.0 * x[0] + x[1]),
                scale * (2.0 * x[0] + 5.0 * x[1] + x[2]),
                scale * (3.0 * x[1] + 6.0 * x[2]),
            ];
            lu.solve_in_place(&mut b);
            for i in 0..3 {
                assert!((b[i] - x[i]).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn an_entry_outside_the_pattern_is_an_error() {
        let mut lu = SparseLu::new(2, &[(0, 0)]).unwrap();
        lu.assembler().add(0, 1, 1.0);
        assert!(lu.factorize().unwrap_err().contains("outside"));
    }
}
