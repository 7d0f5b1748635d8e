//! Independent substructures: the connected components of the free DOFs, two DOFs being connected when the
//! stiffness or the mass couples them.
//!
//! A structure clamped at one grid often falls apart into pieces that share no element, for example the two wing
//! halves of an aircraft clamped at its centre. Each piece's modes are zero on every other piece, and mirror-image
//! pieces have equal frequencies: a solver of the whole pencil returns an arbitrary mix of such a pair, which
//! [`crate::fe::modes::lowest_modes`] avoids by solving each piece on its own.

use super::assembly::SparseMatrix;
use faer::sparse::{SparseColMat, Triplet};

/// The connected components of the DOF graph of the given matrices (all `n x n`, structural nonzeros as
/// edges), each as its ascending DOF indices; components ordered by their smallest DOF.
pub fn dof_components(matrices: &[&SparseMatrix]) -> Vec<Vec<usize>> {
    let n = matrices.first().map_or(0, |a| a.nrows());
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for a in matrices {
        let r = a.as_ref();
        for j in 0..r.ncols() {
            for i in r.row_idx_of_col(j) {
                let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
                if ri != rj {
                    // the smaller index is the root, so components come out ordered by their first DOF
                    parent[ri.max(rj)] = ri.min(rj);
                }
            }
        }
    }
    let mut index_of_root = vec![usize::MAX; n];
    let mut parts: Vec<Vec<usize>> = Vec::new();
    for i in 0..n {
        let r = root(&mut parent, i);
        if index_of_root[r] == usize::MAX {
            index_of_root[r] = parts.len();
            parts.push(Vec::new());
        }
        parts[index_of_root[r]].push(i);
    }
    parts
}

/// The square submatrix of `a` on the DOFs `dofs` (ascending), in their order.
pub fn submatrix(a: &SparseMatrix, dofs: &[usize]) -> SparseMatrix {
    let mut local = vec![usize::MAX; a.nrows()];
    for (l, &g) in dofs.iter().enumerate() {
        local[g] = l;
    }
    let r = a.as_ref();
    let mut t = Vec::new();
    for (lj, &j) in dofs.iter().enumerate() {
        for (i, v) in r.row_idx_of_col(j).zip(r.val_of_col(j)) {
            if local[i] != usize::MAX {
                t.push(Triplet::new(local[i], lj, *v));
            }
        }
    }
    SparseColMat::try_new_from_triplets(dofs.len(), dofs.len(), &t)
        .expect("indices within the submatrix")
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// An `n x n` sparse matrix of `(row, column, value)` entries.
    pub(crate) fn matrix(n: usize, entries: &[(usize, usize, f64)]) -> SparseMatrix {
        let t: Vec<_> = entries
            .iter()
            .map(|&(i, j, v)| Triplet::new(i, j, v))
            .collect();
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    #[test]
    fn components_join_through_either_matrix() {
        // K couples 0-2 and 3-4, M couples 2-5; 1 stands alone
        let k = matrix(
            6,
            &[
                (0, 0, 1.0),
                (0, 2, -1.0),
                (2, 0, -1.0),
                (3, 4, 2.0),
                (4, 3, 2.0),
            ],
        );
        let m = matrix(6, &[(2, 5, 0.5), (5, 2, 0.5), (1, 1, 1.0)]);
        assert_eq!(
            dof_components(&[&k, &m]),
            vec![vec![0, 2, 5], vec![1], vec![3, 4]]
        );
        let s = submatrix(&k, &[0, 2, 5]);
        assert_eq!(s.as_ref().get(1, 0).copied(), Some(-1.0));
        assert_eq!(s.as_ref().get(0, 0).copied(), Some(1.0));
        assert_eq!(s.compute_nnz(), 3);
    }
}
