//! The map between the grids of a model and the free degrees of freedom of its structure.
//!
//! Each grid either moves with its own DOFs or is carried rigidly by a master grid
//! ([`Carrier`]). A grid that moves on its own has six components `[T1, T2, T3, R1, R2, R3]`
//! in its displacement (CD) frame `Q` (columns: the CD axes in basic components); each component
//! that is not fixed gets the next free DOF index. Grid values are translations (m) and
//! rotation vectors (rad), or forces (N) and moments (N m), in basic components; free-DOF values
//! are the same in the grid's CD frame, `x = Q^T v`.
//!
//! * [`DofMap::gather`]: a grid's values from a free-DOF vector (`v = Q x`, fixed components 0);
//! * [`DofMap::scatter`]: add a grid's values into a free-DOF vector (`x += Q^T v` on the free
//!   components);
//! * [`DofMap::expand`]: every grid's values of a small displacement, carried grids following
//!   their master rigidly (`u = u_m + theta_m x arm`).

use crate::math::{Mat3, Vec3};
use crate::model::{DofSet, NodeIndex};

/// How a grid moves: with its own DOFs, or rigidly with a master grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Carrier {
    Own,
    Rigid {
        master: NodeIndex,
        /// Arm from the master to this grid in the reference configuration, m, basic.
        arm: Vec3,
    },
}

/// Free DOF numbering, DOF frames and carriers of every grid.
#[derive(Debug, Clone)]
pub struct DofMap {
    /// Per grid: how it moves.
    carrier: Vec<Carrier>,
    /// Per grid: DOF frame (columns: CD axes in basic).
    frame: Vec<Mat3>,
    /// Per grid: free DOF index of each component (None: fixed, or the grid is carried).
    dof: Vec<[Option<usize>; 6]>,
    n_free: usize,
}

impl DofMap {
    /// Number the free DOFs: grid by grid, component by component, every component of a grid
    /// that moves on its own and is not in its `fixed` set. All three slices are per grid.
    pub fn new(carrier: Vec<Carrier>, frame: Vec<Mat3>, fixed: &[DofSet]) -> DofMap {
        let n = carrier.len();
        let mut dof = vec![[None; 6]; n];
        let mut n_free = 0;
        for i in 0..n {
            if carrier[i] != Carrier::Own {
                continue;
            }
            for k in 0..6 {
                if !fixed[i].has(k + 1) {
                    dof[i][k] = Some(n_free);
                    n_free += 1;
                }
            }
        }
        DofMap {
            carrier,
            frame,
            dof,
            n_free,
        }
    }

    /// Number of free DOFs.
    #[inline]
    pub fn n_free(&self) -> usize {
        self.n_free
    }

    /// Number of grids.
    #[inline]
    pub fn n_grids(&self) -> usize {
        self.dof.len()
    }

    /// Free DOF index of each component of grid `g` (None: fixed, or the grid is carried).
    #[inline]
    pub fn node_dofs(&self, g: NodeIndex) -> &[Option<usize>; 6] {
        &self.dof[g.0]
    }

    /// DOF frame `Q` of grid `g` (columns: CD axes in basic components).
    #[inline]
    pub fn frame(&self, g: NodeIndex) -> &Mat3 {
        &self.frame[g.0]
    }

    /// How grid `g` moves.
    #[inline]
    pub fn carrier(&self, g: NodeIndex) -> Carrier {
        self.carrier[g.0]
    }

    /// Carrying grid and arm (m, basic) of any grid (itself and zero for a grid that moves on
    /// its own).
    #[inline]
    pub fn carried(&self, g: NodeIndex) -> (NodeIndex, Vec3) {
        match self.carrier[g.0] {
            Carrier::Own => (g, Vec3::zeros()),
            Carrier::Rigid { master, arm } => (master, arm),
        }
    }

    /// Grid `g` has at least one free DOF.
    #[inline]
    pub fn has_free(&self, g: NodeIndex) -> bool {
        self.dof[g.0].iter().any(Option::is_some)
    }

    /// Grid `g` moves on its own and has at least one fixed component.
    pub fn is_constrained(&self, g: NodeIndex) -> bool {
        self.carrier[g.0] == Carrier::Own && self.dof[g.0].iter().any(Option::is_none)
    }

    /// The translation of grid `g` (basic) from the free-DOF vector `x` (fixed components 0).
    #[inline]
    pub fn gather_translation(&self, g: NodeIndex, x: &[f64]) -> Vec3 {
        let dofs = &self.dof[g.0];
        let mut u = Vec3::zeros();
        for k in 0..3 {
            if let Some(i) = dofs[k] {
                u[k] = x[i];
            }
        }
        self.frame[g.0] * u
    }

    /// Translation and rotation (or force and moment) of grid `g`, basic, from the free-DOF
    /// vector `x` (fixed components 0; a carried grid has none of its own).
    #[inline]
    pub fn gather(&self, g: NodeIndex, x: &[f64]) -> [Vec3; 2] {
        let dofs = &self.dof[g.0];
        let (mut u, mut r) = (Vec3::zeros(), Vec3::zeros());
        for k in 0..3 {
            if let Some(i) = dofs[k] {
                u[k] = x[i];
            }
            if let Some(i) = dofs[k + 3] {
                r[k] = x[i];
            }
        }
        let q = &self.frame[g.0];
        [q * u, q * r]
    }

    /// Add the translation and rotation (or force and moment) `v` of grid `g`, basic, into the
    /// free-DOF vector `x` (`x += Q^T v` on the free components; fixed ones are dropped).
    #[inline]
    pub fn scatter(&self, g: NodeIndex, v: [Vec3; 2], x: &mut [f64]) {
        let q = &self.frame[g.0];
        let (ul, rl) = (q.transpose() * v[0], q.transpose() * v[1]);
        let dofs = &self.dof[g.0];
        for k in 0..3 {
            if let Some(i) = dofs[k] {
                x[i] += ul[k];
            }
            if let Some(i) = dofs[k + 3] {
                x[i] += rl[k];
            }
        }
    }

    /// Displacement of every grid (translation m, rotation rad; basic) from a free-DOF vector of
    /// small displacements: carried grids follow their master rigidly, `u = u_m + theta_m x arm`.
    pub fn expand(&self, x: &[f64]) -> Vec<[Vec3; 2]> {
        (0..self.n_grids())
            .map(|g| {
                let (m, arm) = self.carried(NodeIndex(g));
                let [u, r] = self.gather(m, x);
                [u + r.cross(&arm), r]
            })
            .collect()
    }
}
