//! The implicit step's linear solvers. A square sparse matrix with a fixed pattern, refilled in
//! place and factorised with faer's sparse LU (the symbolic analysis done once per pattern,
//! the numeric storage and scratch reused, so a refactorisation allocates nothing); and, for a
//! partitioned Jacobian, which is block-diagonal, dense blocks with their own small LUs.

use faer::Par;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::lu::{NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::sparse::{Pair, SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut};

/// Write access to the values of a [`SparseLu`] or [`BlockLu`] matrix by `(row, col)`.
pub struct TangentAssembler<'a> {
    storage: Storage<'a>,
    missing: &'a mut Option<(usize, usize)>,
    /// Partition of each coordinate when the matrix keeps only entries within a partition
    /// (a partitioned Jacobian): entries across partitions are dropped.
    partition: Option<&'a [u32]>,
}

/// Where an assembler writes: a compressed-column pattern, or dense diagonal blocks.
enum Storage<'a> {
    Sparse {
        col_ptr: &'a [usize],
        row_idx: &'a [usize],
        values: &'a mut [f64],
    },
    Blocks {
        /// Block of each coordinate, its index within the block, each block's dimension and
        /// the start of its row-major values.
        block_of: &'a [u32],
        local: &'a [u32],
        dims: &'a [usize],
        starts: &'a [usize],
        values: &'a mut [f64],
    },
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
        let slot = match &mut self.storage {
            Storage::Sparse {
                col_ptr,
                row_idx,
                values,
            } => {
                let (lo, hi) = (col_ptr[col], col_ptr[col + 1]);
                row_idx[lo..hi]
                    .binary_search(&row)
                    .ok()
                    .map(|k| &mut values[lo + k])
            }
            Storage::Blocks {
                block_of,
                local,
                dims,
                starts,
                values,
            } => {
                let b = block_of[row] as usize;
                (b == block_of[col] as usize).then(|| {
                    &mut values[starts[b] + local[row] as usize * dims[b] + local[col] as usize]
                })
            }
        };
        match slot {
            Some(x) => *x += value,
            None => {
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
            storage: Storage::Sparse {
                col_ptr: self.symbolic.col_ptr(),
                row_idx: self.symbolic.row_idx(),
                values: &mut self.values,
            },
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

    /// Whether the last assembly added a non-zero outside the pattern.
    pub fn has_missing_entry(&self) -> bool {
        self.missing.is_some()
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.values.len()
    }
}

/// A block-diagonal matrix stored as dense blocks, each factorised by LU with partial
/// pivoting: the form a partitioned Jacobian takes. The blocks are the connected components of
/// the pattern within each partition (a car and its bogies, one beam mode's directions), a few
/// to a few tens of coordinates each, so dense storage and a dense solve cost less than a
/// general sparse solve of the whole system and need no symbolic analysis.
pub struct BlockLu {
    block_of: Vec<u32>,
    local: Vec<u32>,
    dims: Vec<usize>,
    starts: Vec<usize>,
    /// Global coordinates of each block, in block order (`members[starts_of_members[b]..]`).
    members: Vec<usize>,
    member_starts: Vec<usize>,
    values: Vec<f64>,
    /// Row exchanged with row `k` at elimination step `k`, per block (block-local).
    pivots: Vec<u32>,
    /// The explicit inverse of each block (row-major, at the block's values start), computed
    /// from its LU: a solve is then one small product per block. The solves give Newton
    /// corrections, whose accuracy sets only how fast Newton converges, not where (the
    /// residual is exact), so the inverse's weaker backward stability costs nothing here.
    inverse: Vec<f64>,
    /// The inverses of the blocks of dimension 1, 2 and 3 packed with their coordinates
    /// (most blocks of a beam's modes are this small), and the larger blocks' indices: the
    /// solve's loops over them carry no per-block dispatch.
    packed1: Vec<(usize, f64)>,
    packed2: Vec<([usize; 2], [f64; 4])>,
    packed3: Vec<([usize; 3], [f64; 9])>,
    large: Vec<usize>,
    scratch: Vec<f64>,
    missing: Option<(usize, usize)>,
}

impl BlockLu {
    /// The blocks of an `n x n` matrix with the non-zeros `entries`, keeping only those within
    /// a partition when `partition` is given (the diagonal is always kept).
    pub fn new(n: usize, entries: &[(usize, usize)], partition: Option<&[u32]>) -> Self {
        // Union-find over the kept entries: each component is one block.
        let mut parent: Vec<usize> = (0..n).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        for &(r, c) in entries {
            if partition.is_some_and(|p| p[r] != p[c]) {
                continue;
            }
            let (a, b) = (root(&mut parent, r), root(&mut parent, c));
            if a != b {
                parent[a.max(b)] = a.min(b);
            }
        }
        // Blocks numbered by their smallest coordinate; members in increasing order.
        let mut block_of = vec![u32::MAX; n];
        let mut dims = Vec::new();
        let mut local = vec![0u32; n];
        for i in 0..n {
            let r = root(&mut parent, i);
            if block_of[r] == u32::MAX {
                block_of[r] = dims.len() as u32;
                dims.push(0);
            }
            let b = block_of[r] as usize;
            block_of[i] = b as u32;
            local[i] = dims[b] as u32;
            dims[b] += 1;
        }
        let mut member_starts = Vec::with_capacity(dims.len() + 1);
        let mut starts = Vec::with_capacity(dims.len());
        let (mut m, mut v) = (0, 0);
        for &d in &dims {
            member_starts.push(m);
            starts.push(v);
            m += d;
            v += d * d;
        }
        member_starts.push(m);
        let mut members = vec![0; n];
        for i in 0..n {
            members[member_starts[block_of[i] as usize] + local[i] as usize] = i;
        }
        let max_dim = dims.iter().copied().max().unwrap_or(0);
        Self {
            block_of,
            local,
            starts,
            members,
            member_starts,
            values: vec![0.0; v],
            inverse: vec![0.0; v],
            packed1: Vec::new(),
            packed2: Vec::new(),
            packed3: Vec::new(),
            large: Vec::new(),
            pivots: vec![0; n],
            scratch: vec![0.0; max_dim],
            dims,
            missing: None,
        }
    }

    /// Zero the values and hand out an assembler for them (entries across partitions are
    /// dropped when `partition` is given).
    pub fn partitioned_assembler<'a>(
        &'a mut self,
        partition: Option<&'a [u32]>,
    ) -> TangentAssembler<'a> {
        self.values.fill(0.0);
        self.missing = None;
        TangentAssembler {
            storage: Storage::Blocks {
                block_of: &self.block_of,
                local: &self.local,
                dims: &self.dims,
                starts: &self.starts,
                values: &mut self.values,
            },
            missing: &mut self.missing,
            partition,
        }
    }

    /// LU with partial pivoting of every block, in place.
    pub fn factorize(&mut self) -> Result<(), String> {
        // Until this factorisation is complete, nothing of the last one may be used: a failure
        // half-way leaves no mixed inverse behind.
        self.packed1.clear();
        self.packed2.clear();
        self.packed3.clear();
        self.large.clear();
        if let Some((r, c)) = self.missing {
            return Err(format!(
                "tangent entry ({r}, {c}) is outside the declared sparsity pattern"
            ));
        }
        for (b, &d) in self.dims.iter().enumerate() {
            let a = &mut self.values[self.starts[b]..self.starts[b] + d * d];
            let piv = &mut self.pivots[self.member_starts[b]..self.member_starts[b] + d];
            for k in 0..d {
                let (mut p, mut big) = (k, a[k * d + k].abs());
                for i in k + 1..d {
                    if a[i * d + k].abs() > big {
                        (p, big) = (i, a[i * d + k].abs());
                    }
                }
                if !(big > 0.0 && big.is_finite()) {
                    let coordinate = self.members[self.member_starts[b] + k];
                    return Err(format!(
                        "numeric LU: zero or non-finite pivot at coordinate {coordinate}"
                    ));
                }
                piv[k] = p as u32;
                if p != k {
                    for j in 0..d {
                        a.swap(k * d + j, p * d + j);
                    }
                }
                let inv = 1.0 / a[k * d + k];
                for i in k + 1..d {
                    let l = a[i * d + k] * inv;
                    a[i * d + k] = l;
                    if l != 0.0 {
                        for j in k + 1..d {
                            a[i * d + j] -= l * a[k * d + j];
                        }
                    }
                }
            }
            // Column j of the inverse: the LU solve of e_j.
            let (a, piv) = (&*a, &*piv);
            let inverse = &mut self.inverse[self.starts[b]..self.starts[b] + d * d];
            let e = &mut self.scratch[..d];
            for j in 0..d {
                e.fill(0.0);
                e[j] = 1.0;
                lu_solve(a, piv, e);
                for (i, x) in e.iter().enumerate() {
                    inverse[i * d + j] = *x;
                }
            }
        }
        self.pack();
        Ok(())
    }

    /// Copy the small blocks' inverses next to their coordinates (after a factorisation).
    fn pack(&mut self) {
        self.packed1.clear();
        self.packed2.clear();
        self.packed3.clear();
        self.large.clear();
        for (b, &d) in self.dims.iter().enumerate() {
            let (v0, m0) = (self.starts[b], self.member_starts[b]);
            let (inv, members) = (&self.inverse[v0..v0 + d * d], &self.members[m0..m0 + d]);
            match d {
                1 => self.packed1.push((members[0], inv[0])),
                2 => self.packed2.push((
                    std::array::from_fn(|k| members[k]),
                    std::array::from_fn(|k| inv[k]),
                )),
                3 => self.packed3.push((
                    std::array::from_fn(|k| members[k]),
                    std::array::from_fn(|k| inv[k]),
                )),
                _ => self.large.push(b),
            }
        }
    }

    /// Overwrite `rhs` with `A^{-1} rhs` using the last factorisation.
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        for &(i, inv) in &self.packed1 {
            rhs[i] *= inv;
        }
        for (members, inv) in &self.packed2 {
            apply_inverse(inv, members, rhs);
        }
        for (members, inv) in &self.packed3 {
            apply_inverse(inv, members, rhs);
        }
        for &b in &self.large {
            let (d, v0, m0) = (self.dims[b], self.starts[b], self.member_starts[b]);
            let members = &self.members[m0..m0 + d];
            let x = &mut self.scratch[..d];
            for (xk, &i) in x.iter_mut().zip(members) {
                *xk = rhs[i];
            }
            let inv = &self.inverse[v0..v0 + d * d];
            for (row, &m) in inv.chunks_exact(d).zip(members) {
                rhs[m] = row.iter().zip(&*x).map(|(a, y)| a * y).sum();
            }
        }
    }

    /// Whether the last assembly added a non-zero outside every block.
    pub fn has_missing_entry(&self) -> bool {
        self.missing.is_some()
    }

    /// Dimensions of the blocks.
    pub fn block_dims(&self) -> &[usize] {
        &self.dims
    }
}

/// `x <- A^{-1} x` for a dense `d x d` LU (unit lower, upper, row exchanges `piv`) in place.
fn lu_solve(lu: &[f64], piv: &[u32], x: &mut [f64]) {
    let d = x.len();
    for (k, &p) in piv.iter().enumerate() {
        x.swap(k, p as usize);
    }
    for i in 1..d {
        let s: f64 = lu[i * d..i * d + i]
            .iter()
            .zip(&x[..i])
            .map(|(l, y)| l * y)
            .sum();
        x[i] -= s;
    }
    for i in (0..d).rev() {
        let s: f64 = lu[i * d + i + 1..(i + 1) * d]
            .iter()
            .zip(&x[i + 1..])
            .map(|(u, y)| u * y)
            .sum();
        x[i] = (x[i] - s) / lu[i * d + i];
    }
}

/// `rhs[members] <- inv rhs[members]` for a `D x D` row-major inverse (`N = D * D`).
#[inline]
fn apply_inverse<const D: usize, const N: usize>(
    inv: &[f64; N],
    members: &[usize; D],
    rhs: &mut [f64],
) {
    let x: [f64; D] = members.map(|m| rhs[m]);
    for (i, &m) in members.iter().enumerate() {
        rhs[m] = (0..D).map(|k| inv[i * D + k] * x[k]).sum();
    }
}

/// The linear solver of an implicit step: a general sparse LU, or dense blocks when the
/// Jacobian is partitioned (block-diagonal by construction).
pub(crate) enum LinearSolver {
    Sparse(Box<SparseLu>),
    Blocks(Box<BlockLu>),
}

impl LinearSolver {
    /// A solver for the pattern `entries`: dense blocks when `partition` is given.
    pub(crate) fn new(
        n: usize,
        entries: &[(usize, usize)],
        partition: Option<&[u32]>,
    ) -> Result<Self, String> {
        Ok(match partition {
            Some(p) => Self::Blocks(Box::new(BlockLu::new(n, entries, Some(p)))),
            None => Self::Sparse(Box::new(SparseLu::new(n, entries)?)),
        })
    }

    pub(crate) fn partitioned_assembler<'a>(
        &'a mut self,
        partition: Option<&'a [u32]>,
    ) -> TangentAssembler<'a> {
        match self {
            Self::Sparse(lu) => lu.partitioned_assembler(partition),
            Self::Blocks(lu) => lu.partitioned_assembler(partition),
        }
    }

    pub(crate) fn factorize(&mut self) -> Result<(), String> {
        match self {
            Self::Sparse(lu) => lu.factorize(),
            Self::Blocks(lu) => lu.factorize(),
        }
    }

    pub(crate) fn solve_in_place(&mut self, rhs: &mut [f64]) {
        match self {
            Self::Sparse(lu) => lu.solve_in_place(rhs),
            Self::Blocks(lu) => lu.solve_in_place(rhs),
        }
    }

    pub(crate) fn has_missing_entry(&self) -> bool {
        match self {
            Self::Sparse(lu) => lu.has_missing_entry(),
            Self::Blocks(lu) => lu.has_missing_entry(),
        }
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

    #[test]
    fn blocks_are_the_components_and_solve_like_the_sparse_lu() {
        // Coordinates {0, 2} and {1, 3, 4} coupled; 5 alone; (2, 5) crosses partitions and is
        // dropped. The values need pivoting (zero leading diagonal in the second block).
        let partition = [0u32, 0, 0, 0, 0, 1];
        let entries = [
            (0, 2),
            (2, 0),
            (1, 3),
            (3, 1),
            (3, 4),
            (4, 3),
            (1, 4),
            (2, 5),
        ];
        let values = [
            (0, 0, 3.0),
            (0, 2, 1.0),
            (2, 0, -2.0),
            (2, 2, 5.0),
            (1, 1, 0.0),
            (1, 3, 2.0),
            (3, 1, 4.0),
            (3, 3, 1.0),
            (3, 4, -1.0),
            (4, 3, 0.5),
            (4, 4, 6.0),
            (1, 4, 1.5),
            (5, 5, 7.0),
            (2, 5, 9.0),
        ];
        let mut blocks = BlockLu::new(6, &entries, Some(&partition));
        assert_eq!(blocks.block_dims(), &[2, 3, 1]);
        let kept: Vec<(usize, usize)> = entries
            .iter()
            .copied()
            .filter(|&(r, c)| partition[r] == partition[c])
            .collect();
        let mut sparse = SparseLu::new(6, &kept).unwrap();
        {
            let mut a = blocks.partitioned_assembler(Some(&partition));
            let mut b = sparse.partitioned_assembler(Some(&partition));
            for &(r, c, v) in &values {
                a.add(r, c, v);
                b.add(r, c, v);
            }
        }
        assert!(!blocks.has_missing_entry());
        blocks.factorize().unwrap();
        sparse.factorize().unwrap();
        let rhs = [1.0, -2.0, 0.5, 3.0, -1.0, 4.0];
        let (mut x, mut y) = (rhs, rhs);
        blocks.solve_in_place(&mut x);
        sparse.solve_in_place(&mut y);
        for i in 0..6 {
            // Both are backward stable on these well-conditioned blocks: agreement to a few
            // ulps of the solution's size.
            assert!(
                (x[i] - y[i]).abs() < 1e-14 * y[i].abs().max(1.0),
                "{i}: {x:?} {y:?}"
            );
        }
    }

    #[test]
    fn an_entry_between_blocks_of_one_partition_is_missing_and_a_zero_pivot_an_error() {
        let mut blocks = BlockLu::new(3, &[(0, 1)], None);
        blocks.partitioned_assembler(None).add(1, 2, 1.0);
        assert!(blocks.has_missing_entry());
        assert!(blocks.factorize().unwrap_err().contains("outside"));
        let mut singular = BlockLu::new(2, &[(0, 1), (1, 0)], None);
        {
            let mut a = singular.partitioned_assembler(None);
            a.add(0, 0, 1.0);
            a.add(0, 1, 2.0);
            a.add(1, 0, 2.0);
            a.add(1, 1, 4.0);
        }
        assert!(singular.factorize().unwrap_err().contains("pivot"));
    }

    #[test]
    fn a_block_above_the_small_size_is_solved_by_its_lu() {
        // One dense 5 x 5 block with a zero leading diagonal (pivoting needed): A x = b for a
        // chosen x, checked against x itself.
        let n = 5;
        let a = |i: usize, j: usize| {
            if i == j {
                if i == 0 { 0.0 } else { 4.0 + i as f64 }
            } else {
                1.0 / (1.0 + i as f64 + 2.0 * j as f64)
            }
        };
        let entries: Vec<(usize, usize)> =
            (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).collect();
        let mut blocks = BlockLu::new(n, &entries, None);
        assert_eq!(blocks.block_dims(), &[5]);
        {
            let mut asm = blocks.partitioned_assembler(None);
            for &(i, j) in &entries {
                asm.add(i, j, a(i, j));
            }
        }
        blocks.factorize().unwrap();
        let x = [1.0, -2.0, 0.5, 3.0, -1.5];
        let mut b: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| a(i, j) * x[j]).sum())
            .collect();
        blocks.solve_in_place(&mut b);
        for i in 0..n {
            // A well-conditioned 5 x 5 system: a few ulps.
            assert!((b[i] - x[i]).abs() < 1e-14, "{i}: {b:?}");
        }
    }
}
