//! The configuration of the structure during the nonlinear solution: translation and total
//! rotation of every carrying grid, the multiplicative update from a free-DOF increment and the
//! exact rigid-body expansion to the carried grids.

use super::StaticSolution;
use crate::fe::corotational::NodalState;
use crate::fe::dof_map::Carrier;
use crate::fe::structure::Structure;
use crate::math::Vec3;
use crate::math::rotation::{quat_from_rotvec, rotvec_from_quat};
use crate::model::NodeIndex;
use nalgebra::UnitQuaternion;

/// Translation (m, basic) and total rotation of every grid; only carrying grids are meaningful
/// (carried grids keep the reference state here and are expanded by [`State::solution`]).
///
/// Each beam also keeps the relative translation of its grids, `u_B - u_A` (m, basic), summed
/// from the increments: on a fine mesh under large displacements, forming it as the difference
/// of two large translations would lose `|u| eps`, a spurious chord rotation of `|u| eps / l0`.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    pub nodes: Vec<NodalState>,
    /// Per beam of the structure (same order as `Structure::beams`): `u_B - u_A`, m, basic.
    pub beam_relative: Vec<Vec3>,
}

impl State {
    /// The undeformed configuration of `s`.
    pub fn reference(s: &Structure) -> Self {
        State {
            nodes: vec![NodalState::reference(); s.model.grids.len()],
            beam_relative: vec![Vec3::zeros(); s.beams.len()],
        }
    }

    /// Set the translation of grid `g` (m, basic), keeping the beams' relative translations
    /// consistent.
    pub fn set_translation(&mut self, s: &Structure, g: usize, translation: Vec3) {
        self.nodes[g].translation = translation;
        for (k, b) in s.beams.iter().enumerate() {
            if b.nodes[0].0 == g || b.nodes[1].0 == g {
                self.beam_relative[k] =
                    self.nodes[b.nodes[1].0].translation - self.nodes[b.nodes[0].0].translation;
            }
        }
    }

    /// Apply a free-DOF increment `dx` (translations m and spatial spins rad in each grid's DOF
    /// frame): `u += Q du`, `R = exp(skew(Q dw)) R`. Returns the scaled size of the increment,
    /// `max(|du| / length, |dw|)` over the grids (inf-norms per grid).
    pub fn apply_increment(&mut self, s: &Structure, dx: &[f64], length: f64) -> f64 {
        let mut size = 0.0f64;
        let dofs = s.dofs();
        let du_of = |g: usize| -> Vec3 { dofs.gather_translation(NodeIndex(g), dx) };
        for (rel, b) in self.beam_relative.iter_mut().zip(&s.beams) {
            *rel += du_of(b.nodes[1].0) - du_of(b.nodes[0].0);
        }
        for g in 0..dofs.n_grids() {
            if !dofs.has_free(NodeIndex(g)) {
                continue;
            }
            let [du, dw] = dofs.gather(NodeIndex(g), dx);
            size = size.max(du.amax() / length).max(dw.amax());
            let n = &mut self.nodes[g];
            n.translation += du;
            n.rotation = quat_from_rotvec(&dw) * n.rotation;
            n.rotation.renormalize();
        }
        size
    }

    /// Secant extrapolation along the load path: `self + s (self - previous)`, with the
    /// rotations extrapolated on the rotation group, `R = exp(s log(R_n R_p^T)) R_n`.
    pub fn extrapolate(&self, previous: &State, s: f64) -> State {
        let nodes = self
            .nodes
            .iter()
            .zip(&previous.nodes)
            .map(|(n, p)| {
                let step = rotvec_from_quat(&(n.rotation * p.rotation.inverse()));
                let mut rotation = quat_from_rotvec(&(step * s)) * n.rotation;
                rotation.renormalize();
                NodalState {
                    translation: n.translation + (n.translation - p.translation) * s,
                    rotation,
                }
            })
            .collect();
        let beam_relative = self
            .beam_relative
            .iter()
            .zip(&previous.beam_relative)
            .map(|(n, p)| n + (n - p) * s)
            .collect();
        State {
            nodes,
            beam_relative,
        }
    }

    /// Scaled size of the configuration, `max(|u| / length, |psi|)` over the carrying grids,
    /// with the rotation measured by the angle of the total rotation.
    pub fn size(&self, length: f64) -> f64 {
        self.nodes
            .iter()
            .map(|n| (n.translation.amax() / length).max(n.rotation.angle()))
            .fold(0.0, f64::max)
    }

    /// Every grid's translation and rotation: carried grids move rigidly with their master,
    /// `u_d = u_m + R_m arm - arm`, `R_d = R_m` (exact for any rotation).
    pub fn solution(&self, s: &Structure) -> StaticSolution {
        let n = s.model.grids.len();
        let mut translations = Vec::with_capacity(n);
        let mut rotations: Vec<UnitQuaternion<f64>> = Vec::with_capacity(n);
        for g in 0..n {
            match s.dofs().carrier(NodeIndex(g)) {
                Carrier::Own => {
                    translations.push(self.nodes[g].translation);
                    rotations.push(self.nodes[g].rotation);
                }
                Carrier::Rigid { master, arm } => {
                    let m = &self.nodes[master.0];
                    translations.push(m.translation + m.rotation * arm - arm);
                    rotations.push(m.rotation);
                }
            }
        }
        StaticSolution {
            translations,
            rotations,
            steps: Vec::new(),
        }
    }
}
