//! External loads in the deformed configuration and their consistent load stiffness.
//!
//! Every load acts on a carrying grid `m` through a rigid arm `a0` (reference, m, basic; zero for a
//! load on the grid itself) that rotates with the grid: current arm `c = R_m a0`.
//!
//! * Dead force `F` at the arm end: force `F` and moment `c x F` on `m`; the moment changes with
//!   the spin `dw` of `m` as `d(c x F) = skew(F) skew(c) dw`.
//! * Follower force and moment: `F = R_m F0`, `M = R_m M0`, so the whole resultant about `m`,
//!   `[F, M + c x F]`, turns with `m`: `d[F, M_m] = -[skew(F), skew(M_m)] dw`.
//! * Gravity `g` on every mass (CONM2 at its rotating offset, beam mass lumped at the beam ends,
//!   which sit on rotating offsets) is always dead. The gravity of all masses on one carrying
//!   grid sums to a dead force `m_tot g` at the arm `sum(m_i a_i) / m_tot`, exactly, for any rotation.
//!
//! Moments are conjugate to spatial spins, as the corotational beam's internal forces are.

use super::LoadBehaviour;
use super::state::State;
use crate::fe::structure::Structure;
use crate::math::{Vec3, skew};
use crate::model::loads::LoadCase;
use nalgebra::{Matrix6, Vector6};

/// One load on a carrying grid through a rigid arm (all basic, at load factor 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointLoad {
    /// Carrying grid (index into the model's grids).
    pub node: usize,
    /// Arm from the carrying grid to the point of application, reference configuration, m.
    pub arm: Vec3,
    /// Force, N (reference direction for a follower load).
    pub force: Vec3,
    /// Moment, N m (reference direction for a follower load).
    pub moment: Vec3,
    /// Turns with the grid.
    pub follower: bool,
}

/// A load case resolved onto the carrying grids.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PreparedLoads {
    pub loads: Vec<PointLoad>,
}

/// Resultant and load-stiffness contribution of one load at one carrying grid.
#[derive(Debug, Clone, Copy)]
pub struct LoadContribution {
    pub node: usize,
    /// `[F, M]` about the carrying grid, N and N m, basic.
    pub resultant: Vector6<f64>,
    /// Contribution to the tangent of the residual `f_int - f_ext`, i.e. `-d f_ext / d[u, w]`.
    pub stiffness: Matrix6<f64>,
}

impl PreparedLoads {
    /// Resolve `lc` onto the carrying grids of `s`; nodal loads follow `behaviour`.
    pub fn new(s: &Structure, lc: &LoadCase, behaviour: LoadBehaviour) -> Self {
        let follower = behaviour == LoadBehaviour::Follower;
        let mut loads = Vec::new();
        for l in &lc.nodal {
            if l.force == Vec3::zeros() && l.moment == Vec3::zeros() {
                continue;
            }
            let (m, arm) = s.carried(l.node);
            loads.push(PointLoad {
                node: m.0,
                arm,
                force: l.force,
                moment: l.moment,
                follower,
            });
        }
        if lc.gravity != Vec3::zeros() {
            // per carrying grid: total mass and first moment of the mass about the grid
            let n = s.model.grids.len();
            let mut mass = vec![0.0; n];
            let mut first = vec![Vec3::zeros(); n];
            for pm in &s.masses {
                mass[pm.node.0] += pm.mass;
                first[pm.node.0] += pm.offset * pm.mass;
            }
            for e in s.beam_end_masses() {
                mass[e.node.0] += e.mass;
                first[e.node.0] += e.offset * e.mass;
            }
            for g in 0..n {
                if mass[g] > 0.0 {
                    loads.push(PointLoad {
                        node: g,
                        arm: first[g] / mass[g],
                        force: lc.gravity * mass[g],
                        moment: Vec3::zeros(),
                        follower: false,
                    });
                }
            }
        }
        PreparedLoads { loads }
    }

    /// Resultants at load factor `lambda` in the configuration `state`, with their load stiffness.
    pub fn contributions(&self, state: &State, lambda: f64) -> Vec<LoadContribution> {
        self.loads
            .iter()
            .map(|l| {
                let r = state.nodes[l.node].rotation;
                let c = r * l.arm;
                let mut resultant = Vector6::zeros();
                let mut stiffness = Matrix6::zeros();
                if l.follower {
                    let f = r * l.force * lambda;
                    let m = r * l.moment * lambda + c.cross(&f);
                    resultant.fixed_rows_mut::<3>(0).copy_from(&f);
                    resultant.fixed_rows_mut::<3>(3).copy_from(&m);
                    stiffness.fixed_view_mut::<3, 3>(0, 3).copy_from(&skew(&f));
                    stiffness.fixed_view_mut::<3, 3>(3, 3).copy_from(&skew(&m));
                } else {
                    let f = l.force * lambda;
                    resultant.fixed_rows_mut::<3>(0).copy_from(&f);
                    resultant
                        .fixed_rows_mut::<3>(3)
                        .copy_from(&(l.moment * lambda + c.cross(&f)));
                    stiffness
                        .fixed_view_mut::<3, 3>(3, 3)
                        .copy_from(&-(skew(&f) * skew(&c)));
                }
                LoadContribution {
                    node: l.node,
                    resultant,
                    stiffness,
                }
            })
            .collect()
    }
}
