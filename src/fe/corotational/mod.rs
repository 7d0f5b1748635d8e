//! Corotational 3-D beam (element-independent formulation: Crisfield 1990; Battini & Pacoste
//! 2002): internal force and consistent tangent of a linear beam whose rigid motion is removed by
//! a frame that follows the element.
//!
//! Input: the reference beam ends `x0_A`, `x0_B` (after offsets, m, basic), the reference element
//! frame `R0` (columns = element axes in basic), the rigid offsets `w_A`, `w_B` (grid to beam end,
//! m, basic, reference configuration), the local stiffness on the 7 deformational DOFs
//! `[u_l, th_A, th_B]` and the current grid states (translation, total rotation `R_i` applied to
//! the reference triads; any magnitude).
//!
//! Kinematics: ends `x_i = x0_i + u_i + (R_i - I) w_i`; corotated frame `Rr = [r1 r2 r3]`,
//! `r1` along the current chord, `r3 ∝ r1 × q`, `q = (R_A + R_B) R0 e_y / 2`; local extension
//! `u_l = l - l0`; local rotations `th_i = log(Rr^T R_i R0)`. Local forces `f_l = K_l d_l`.
//!
//! Output (basic, at the grids, DOFs `[ux, uy, uz, rx, ry, rz]` per grid, A then B): internal
//! forces with moments conjugate to spatial spins (`dR_i = skew(dw_i) R_i`, i.e. updates
//! `R_new = exp(skew(dw)) R`), and the consistent tangent `df/d[u, w]` with every geometric term
//! (chord rotation, corotated-frame variation, the `T^-1(th)` terms, offsets). The tangent is not
//! symmetrised: it is the exact derivative, non-symmetric away from equilibrium.

mod frame_variation;

use super::frame::{BeamElement, chord};
use super::rigid_link::{rigid_link_map, rigid_link_rotation_stiffness};
use super::{FeError, Mat12, Vec12};
use crate::math::rotation::{log_so3, tangent_inv, tangent_inv_transpose_derivative};
use crate::math::{Mat3, UnitQuaternion, Vec3, skew};
use frame_variation::FrameVariation;
use nalgebra::{SMatrix, SVector};

/// Stiffness on the deformational DOFs `[u_l, th_A (3), th_B (3)]`.
pub type Mat7 = SMatrix<f64, 7, 7>;
/// A vector on the deformational DOFs `[u_l, th_A (3), th_B (3)]`.
pub type Vec7 = SVector<f64, 7>;

/// Positions of the deformational DOFs among the 12 element-frame DOFs: end B axial
/// translation, then end A and end B rotations.
const DEFORMATIONAL_DOFS: [usize; 7] = [6, 3, 4, 5, 9, 10, 11];

/// Smallest admissible normal component of the mean nodal y-axis (unit vectors) to the chord.
const MIN_Q2: f64 = 1e-6;

/// The 7x7 deformational stiffness `S^T K S` of a 12x12 element-frame stiffness, where `S` puts
/// `u_l` at end B's `ux` and the local rotations at the end rotations (end A fixed in translation,
/// end B on the local x-axis).
pub fn deformational_stiffness(k: &Mat12) -> Mat7 {
    Mat7::from_fn(|i, j| k[(DEFORMATIONAL_DOFS[i], DEFORMATIONAL_DOFS[j])])
}

/// State of one grid point: translation (m, basic) and total rotation from the reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodalState {
    /// Translation from the reference position, m, basic.
    pub translation: Vec3,
    /// Total rotation applied to the reference nodal triad (and to the offset).
    pub rotation: UnitQuaternion<f64>,
}

impl NodalState {
    /// The reference (undeformed) state.
    pub fn reference() -> Self {
        NodalState {
            translation: Vec3::zeros(),
            rotation: UnitQuaternion::identity(),
        }
    }
}

/// Result of one element evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct CorotationalResponse {
    /// Internal forces at the grids (N, N m), basic, moments conjugate to spatial spins.
    pub force: Vec12,
    /// Consistent tangent `d force / d [u_A, w_A, u_B, w_B]` (spins `w`), not symmetrised.
    pub tangent: Mat12,
    /// Local deformations `[u_l (m), th_A (rad, 3), th_B (rad, 3)]` in the corotated frame.
    pub local_deformation: Vec7,
    /// Local forces `K_l d_l`: `[N (N), m_A (N m, 3), m_B (N m, 3)]`, conjugate to `d_l`.
    pub local_force: Vec7,
}

/// A corotational beam element in its reference configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct CorotationalBeam {
    ends0: [Vec3; 2],
    frame0: Mat3,
    offsets0: [Vec3; 2],
    length0: f64,
    k_local: Mat7,
}

impl CorotationalBeam {
    /// Element from reference beam ends `end_a`, `end_b` (m, basic, after offsets), reference
    /// frame `rot_b_from_e` (columns: element axes; x along `end_b - end_a`), offsets
    /// `offset_a`, `offset_b` (grid to beam end, m, basic) and the 12x12 element-frame stiffness
    /// of the linear element (only its deformational part is used).
    pub fn new(
        end_a: Vec3,
        end_b: Vec3,
        rot_b_from_e: Mat3,
        offset_a: Vec3,
        offset_b: Vec3,
        k_element: &Mat12,
    ) -> Result<Self, FeError> {
        let (axis0, length0) = chord(&end_a, &end_b)?;
        let orth = (rot_b_from_e.transpose() * rot_b_from_e - Mat3::identity()).amax();
        let axis = (rot_b_from_e.column(0) - axis0).amax();
        let det = (rot_b_from_e.determinant() - 1.0).abs();
        let deviation = orth.max(axis).max(det);
        if deviation.is_nan() || deviation > 1e-9 {
            return Err(FeError::InconsistentFrame { deviation });
        }
        Ok(CorotationalBeam {
            ends0: [end_a, end_b],
            frame0: rot_b_from_e,
            offsets0: [offset_a, offset_b],
            length0,
            k_local: deformational_stiffness(k_element),
        })
    }

    /// Corotational element of a linear beam element (its frame, offsets and stiffness).
    pub fn from_element(elem: &BeamElement) -> Result<Self, FeError> {
        let (a, b) = elem.ends();
        Self::new(
            a,
            b,
            elem.frame()?,
            elem.wa,
            elem.wb,
            &elem.element_stiffness()?,
        )
    }

    /// Reference length between the beam ends, m.
    pub fn length0(&self) -> f64 {
        self.length0
    }

    /// Internal force and consistent tangent at the grid states `a`, `b`.
    pub fn evaluate(
        &self,
        a: &NodalState,
        b: &NodalState,
    ) -> Result<CorotationalResponse, FeError> {
        self.evaluate_relative(a, b, &(b.translation - a.translation))
    }

    /// Like [`Self::evaluate`], with the relative translation `u_B - u_A` (m, basic) given by the
    /// caller. A solver that accumulates it from its (small) increments keeps it to round-off
    /// of the element size, where `u_B - u_A` formed from large translations loses `|u| eps`,
    /// which the stiffness of short elements (`EI / l0^3`) turns into spurious forces.
    pub fn evaluate_relative(
        &self,
        a: &NodalState,
        b: &NodalState,
        relative_translation: &Vec3,
    ) -> Result<CorotationalResponse, FeError> {
        let rot = [
            a.rotation.to_rotation_matrix().into_inner(),
            b.rotation.to_rotation_matrix().into_inner(),
        ];
        let offsets = [rot[0] * self.offsets0[0], rot[1] * self.offsets0[1]];
        // chord change from the displacements alone: forming the chord from absolute end
        // positions would lose |x| eps of it, which EA / l0 turns into a spurious axial force
        let chord_change = relative_translation + (offsets[1] - self.offsets0[1])
            - (offsets[0] - self.offsets0[0]);
        let beam = self.evaluate_ends(&chord_change, &rot)?;
        Ok(with_offsets(beam, &offsets))
    }

    /// Internal force and tangent at the beam ends (no offsets) for the change of the chord
    /// `x_B - x_A` from the reference and the nodal rotation matrices.
    fn evaluate_ends(
        &self,
        chord_change: &Vec3,
        rot: &[Mat3; 2],
    ) -> Result<CorotationalResponse, FeError> {
        let chord0 = self.ends0[1] - self.ends0[0];
        let chord = chord0 + chord_change;
        let l = chord.norm();
        if l.is_nan() || l <= 1e-9 * self.length0 {
            return Err(FeError::ZeroLength { length: l });
        }
        let r1 = chord / l;
        let y0 = self.frame0.column(1).into_owned();
        let qn = [rot[0] * y0, rot[1] * y0];
        let q = (qn[0] + qn[1]) * 0.5;
        let normal = r1.cross(&q);
        let q2 = normal.norm();
        if q2.is_nan() || q2 < MIN_Q2 {
            return Err(FeError::DegenerateCorotatedFrame { q2 });
        }
        let r3 = normal / q2;
        let r2 = r3.cross(&r1);
        let rr = Mat3::from_columns(&[r1, r2, r3]);

        // local deformations and forces
        let theta = [
            log_so3(&(rr.transpose() * rot[0] * self.frame0)),
            log_so3(&(rr.transpose() * rot[1] * self.frame0)),
        ];
        let mut d = Vec7::zeros();
        // l - l0 without cancellation: (|c|^2 - |c0|^2) / (|c| + |c0|), c - c0 = chord_change
        d[0] = chord_change.dot(&(chord + chord0)) / (l + self.length0);
        d.fixed_rows_mut::<3>(1).copy_from(&theta[0]);
        d.fixed_rows_mut::<3>(4).copy_from(&theta[1]);
        let fl = self.k_local * d;
        let axial = fl[0];
        let m_bar = [
            fl.fixed_rows::<3>(1).into_owned(),
            fl.fixed_rows::<3>(4).into_owned(),
        ];
        let t_inv = [tangent_inv(&theta[0]), tangent_inv(&theta[1])];
        // moments conjugate to local spins
        let m_spin = [
            t_inv[0].transpose() * m_bar[0],
            t_inv[1].transpose() * m_bar[1],
        ];

        // frame variation: local spin of Rr, omega = G^T E^T dp
        let frame = FrameVariation::new(l, &rr, &qn);
        let gt = frame.g_transpose();
        let mut p = SMatrix::<f64, 6, 12>::zeros();
        for i in 0..3 {
            p[(i, 3 + i)] = 1.0;
            p[(3 + i, 9 + i)] = 1.0;
        }
        p.fixed_rows_mut::<3>(0).zip_apply(&gt, |x, g| *x -= g);
        p.fixed_rows_mut::<3>(3).zip_apply(&gt, |x, g| *x -= g);
        let mut e = Mat12::zeros();
        for k in 0..4 {
            e.fixed_view_mut::<3, 3>(3 * k, 3 * k).copy_from(&rr);
        }
        let mut r = Vec12::zeros();
        r.fixed_rows_mut::<3>(0).copy_from(&-r1);
        r.fixed_rows_mut::<3>(6).copy_from(&r1);
        let mut m6 = SVector::<f64, 6>::zeros();
        m6.fixed_rows_mut::<3>(0).copy_from(&m_spin[0]);
        m6.fixed_rows_mut::<3>(3).copy_from(&m_spin[1]);
        let f_moment = e * (p.transpose() * m6);
        let force = r * axial + f_moment;

        // material part: B^T K_a B with B = [r^T; P E^T]
        let mut bmat = SMatrix::<f64, 7, 12>::zeros();
        bmat.row_mut(0).copy_from(&r.transpose());
        bmat.fixed_rows_mut::<6>(1).copy_from(&(p * e.transpose()));
        let mut ba = Mat7::identity();
        ba.fixed_view_mut::<3, 3>(1, 1).copy_from(&t_inv[0]);
        ba.fixed_view_mut::<3, 3>(4, 4).copy_from(&t_inv[1]);
        let mut ka = ba.transpose() * self.k_local * ba;
        for i in 0..2 {
            let h = tangent_inv_transpose_derivative(&theta[i], &m_bar[i]) * t_inv[i];
            let mut blk = ka.fixed_view_mut::<3, 3>(1 + 3 * i, 1 + 3 * i);
            blk += h;
        }
        let mut k = bmat.transpose() * ka * bmat;

        // rotation of the chord under the axial force
        let a = (Mat3::identity() - r1 * r1.transpose()) * (axial / l);
        for (i, j, s) in [(0, 0, 1.0), (0, 6, -1.0), (6, 0, -1.0), (6, 6, 1.0)] {
            let mut blk = k.fixed_view_mut::<3, 3>(i, j);
            blk += a * s;
        }
        // rotation of the corotated frame carrying the moment part of the force
        let spin_r = rr * gt * e.transpose();
        for blk in 0..4 {
            let fk = f_moment.fixed_rows::<3>(3 * blk).into_owned();
            let mut rows = k.fixed_rows_mut::<3>(3 * blk);
            rows -= skew(&fk) * spin_r;
        }
        // variation of G (through l and the components of q) at fixed moments
        k -= e * frame.g_times_m_variation(&(m_spin[0] + m_spin[1])) * e.transpose();

        Ok(CorotationalResponse {
            force,
            tangent: k,
            local_deformation: d,
            local_force: fl,
        })
    }
}

/// Moves beam-end forces and tangent to the grids through the rigid offsets `c_i` (current,
/// basic), see [`super::rigid_link`].
fn with_offsets(mut beam: CorotationalResponse, offsets: &[Vec3; 2]) -> CorotationalResponse {
    let mut t = Mat12::zeros();
    for (i, c) in offsets.iter().enumerate() {
        t.fixed_view_mut::<6, 6>(6 * i, 6 * i)
            .copy_from(&rigid_link_map(c));
    }
    let f_end = beam.force;
    let mut k = t.transpose() * beam.tangent * t;
    for (i, c) in offsets.iter().enumerate() {
        let f = f_end.fixed_rows::<3>(6 * i).into_owned();
        let mut blk = k.fixed_view_mut::<3, 3>(6 * i + 3, 6 * i + 3);
        blk += rigid_link_rotation_stiffness(&f, c);
    }
    beam.force = t.transpose() * f_end;
    beam.tangent = k;
    beam
}

#[cfg(test)]
mod tests;
