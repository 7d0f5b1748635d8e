//! Global sparse assembly of the linear stiffness and mass matrices over the free DOFs of a
//! [`Structure`], load vectors, and the expansion of a free-DOF vector back to every grid.
//!
//! Element matrices are formed in parallel (rayon) in basic components, rotated to the grids'
//! DOF frames, and summed into faer triplets (duplicates add up). Matrices are symmetric and
//! stored full.

use super::Mat12;
use super::frame::global_matrices;
use super::structure::{PlacedMass, Structure, StructureError, point_mass_matrix};
use crate::math::Vec3;
use crate::model::loads::LoadCase;
use faer::sparse::{SparseColMat, Triplet};
use rayon::prelude::*;

/// Sparse matrix over the free DOFs (full symmetric storage).
pub type SparseMatrix = SparseColMat<usize, f64>;

/// The linear stiffness `K` and mass `M` over the free DOFs.
#[derive(Debug, Clone)]
pub struct LinearSystem {
    pub stiffness: SparseMatrix,
    pub mass: SparseMatrix,
}

fn scatter(out: &mut Vec<Triplet<usize, usize, f64>>, dofs: &[Option<usize>], m: &[f64], n: usize) {
    for a in 0..n {
        let Some(i) = dofs[a] else { continue };
        for b in 0..n {
            let Some(j) = dofs[b] else { continue };
            let v = m[a + n * b];
            if v != 0.0 {
                out.push(Triplet::new(i, j, v));
            }
        }
    }
}

/// Stiffness and mass triplets of one chunk of elements.
type TripletPair = (
    Vec<Triplet<usize, usize, f64>>,
    Vec<Triplet<usize, usize, f64>>,
);

/// Assemble `K` and `M` of the structure.
pub fn assemble(s: &Structure) -> Result<LinearSystem, StructureError> {
    let mass_kind = s.options.mass;
    let parts: Vec<Result<TripletPair, StructureError>> = s
        .beams
        .par_chunks(256)
        .map(|chunk| {
            let mut tk = Vec::with_capacity(chunk.len() * 144);
            let mut tm = Vec::with_capacity(chunk.len() * 144);
            for b in chunk {
                let (k, m) = global_matrices(&b.element, mass_kind).map_err(|source| {
                    StructureError::Element {
                        card: "CBEAM/CBAR",
                        id: b.id,
                        source,
                    }
                })?;
                let t = s.frame_transform(b.nodes);
                let (k, m): (Mat12, Mat12) = (t.transpose() * k * t, t.transpose() * m * t);
                let dofs = s.element_dofs(b.nodes);
                scatter(&mut tk, &dofs, k.as_slice(), 12);
                scatter(&mut tm, &dofs, m.as_slice(), 12);
            }
            Ok((tk, tm))
        })
        .collect();
    let mut tk = Vec::new();
    let mut tm = Vec::new();
    for p in parts {
        let (k, m) = p?;
        tk.extend(k);
        tm.extend(m);
    }
    for pm in &s.masses {
        add_point_mass(s, pm, &mut tm);
    }
    let n = s.n_free();
    let stiffness =
        SparseColMat::try_new_from_triplets(n, n, &tk).expect("indices are below n_free");
    let mass = SparseColMat::try_new_from_triplets(n, n, &tm).expect("indices are below n_free");
    Ok(LinearSystem { stiffness, mass })
}

fn add_point_mass(s: &Structure, pm: &PlacedMass, out: &mut Vec<Triplet<usize, usize, f64>>) {
    let m6 = point_mass_matrix(pm.mass, &pm.offset, &pm.inertia);
    let q = s.dofs().frame(pm.node);
    let mut t = nalgebra::Matrix6::zeros();
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(q);
    t.fixed_view_mut::<3, 3>(3, 3).copy_from(q);
    let m6 = t.transpose() * m6 * t;
    scatter(out, s.dofs().node_dofs(pm.node), m6.as_slice(), 6);
}

/// Linear load vector over the free DOFs (reference configuration).
pub fn load_vector(s: &Structure, lc: &LoadCase) -> Vec<f64> {
    let mut f = vec![0.0; s.n_free()];
    for (node, force, moment) in s.reference_loads(lc) {
        s.dofs().scatter(node, [force, moment], &mut f);
    }
    f
}

/// Displacement of every grid (translation m, rotation rad; basic) from a free-DOF vector of
/// small displacements: carried grids follow their master rigidly, `u = u_m + theta_m x arm`
/// ([`super::dof_map::DofMap::expand`]).
pub fn expand_linear(s: &Structure, x: &[f64]) -> Vec<[Vec3; 2]> {
    s.dofs().expand(x)
}
