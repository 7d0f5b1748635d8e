//! Element frame of a Nastran CBEAM/CBAR, rigid end offsets, and the element matrices in basic
//! components at the two grid points.
//!
//! Element frame: x from end A to end B (the ends are the grid points moved by the offsets WA,
//! WB); the orientation vector v lies in the x-y plane (plane 1); z = x × v normalized;
//! y = z × x. The frame is returned as `rot_b_from_e`, whose columns are the element axes in
//! basic components (`v_b = rot_b_from_e * v_e`).
//!
//! Offsets: a rigid link from grid G to beam end E, `w = x_E - x_G` (basic): `u_E = u_G + r_G × w`,
//! `r_E = r_G`. With `T` mapping grid DOFs (basic) to beam-end DOFs (element frame),
//! `K_b = T^T K_e T` and `M_b = T^T M_e T`.

use super::beam::{MassKind, local_mass, local_stiffness};
use super::pins::{PinFlags, condense_pins};
use super::rigid_link::rigid_link_map;
use super::section::BeamProperties;
use super::{FeError, Mat12};
use crate::math::{Mat3, Vec3};

/// Smallest admissible sine of the angle between the orientation vector and the element axis.
const MIN_SIN_ORIENTATION: f64 = 1e-8;

/// Element frame `rot_b_from_e` (columns: element x, y, z in basic components) of the beam from
/// end A at `xa` to end B at `xb` (m, basic) with orientation vector `v` (basic; only its
/// direction matters).
pub fn element_frame(xa: Vec3, xb: Vec3, v: Vec3) -> Result<Mat3, FeError> {
    let (ex, _) = chord(&xa, &xb)?;
    let z = ex.cross(&v);
    let sin_angle = if v.norm() > 0.0 {
        z.norm() / v.norm()
    } else {
        0.0
    };
    if sin_angle.is_nan() || sin_angle <= MIN_SIN_ORIENTATION {
        return Err(FeError::OrientationParallelToAxis { sin_angle });
    }
    let ez = z.normalize();
    let ey = ez.cross(&ex);
    Ok(Mat3::from_columns(&[ex, ey, ez]))
}

/// Unit vector from `xa` to `xb` and the distance (m); error if the points coincide (to 1e-12
/// relative to their distance from the origin) or are not finite.
pub(crate) fn chord(xa: &Vec3, xb: &Vec3) -> Result<(Vec3, f64), FeError> {
    let axis = xb - xa;
    let length = axis.norm();
    let scale = 1.0 + xa.norm().max(xb.norm());
    // written so that NaN is rejected too
    if length.is_nan() || length <= 1e-12 * scale {
        return Err(FeError::ZeroLength { length });
    }
    Ok((axis / length, length))
}

/// Transformation `T` (12x12) from grid DOFs in basic components to beam-end DOFs in the element
/// frame, for rigid offsets `wa`, `wb` (m, basic, from grid to beam end).
pub fn grid_to_element(rot_b_from_e: &Mat3, wa: &Vec3, wb: &Vec3) -> Mat12 {
    let mut rt = nalgebra::Matrix6::zeros();
    rt.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&rot_b_from_e.transpose());
    rt.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&rot_b_from_e.transpose());
    let mut t = Mat12::zeros();
    for (node, w) in [wa, wb].into_iter().enumerate() {
        t.fixed_view_mut::<6, 6>(6 * node, 6 * node)
            .copy_from(&(rt * rigid_link_map(w)));
    }
    t
}

/// A linear beam element as placed in the model (CBEAM/CBAR with resolved geometry).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BeamElement {
    /// Position of grid A, m, basic.
    pub xa: Vec3,
    /// Position of grid B, m, basic.
    pub xb: Vec3,
    /// Orientation vector, basic (direction only).
    pub v: Vec3,
    /// Offset WA from grid A to end A, m, basic.
    pub wa: Vec3,
    /// Offset WB from grid B to end B, m, basic.
    pub wb: Vec3,
    /// Section and material.
    pub props: BeamProperties,
    /// Pin flags PA, PB (element frame).
    pub pins: PinFlags,
}

impl BeamElement {
    /// Beam end positions `(xa + wa, xb + wb)`, m, basic.
    pub fn ends(&self) -> (Vec3, Vec3) {
        (self.xa + self.wa, self.xb + self.wb)
    }

    /// Distance between the beam ends, m.
    pub fn length(&self) -> f64 {
        let (a, b) = self.ends();
        (b - a).norm()
    }

    /// Element frame `rot_b_from_e` (see [`element_frame`]).
    pub fn frame(&self) -> Result<Mat3, FeError> {
        let (a, b) = self.ends();
        element_frame(a, b, self.v)
    }

    /// Stiffness in the element frame at the beam ends, pin flags condensed.
    pub fn element_stiffness(&self) -> Result<Mat12, FeError> {
        condense_pins(&local_stiffness(self.length(), &self.props)?, &self.pins)
    }
}

/// Stiffness and mass (12x12 each) in basic components at the two grid points, DOFs per grid
/// `[ux, uy, uz, rx, ry, rz]`, grid A then grid B, offsets included by the rigid-link
/// transformation.
pub fn global_matrices(elem: &BeamElement, mass: MassKind) -> Result<(Mat12, Mat12), FeError> {
    let rot = elem.frame()?;
    let length = elem.length();
    let k = elem.element_stiffness()?;
    let m = local_mass(length, &elem.props, mass)?;
    let t = grid_to_element(&rot, &elem.wa, &elem.wb);
    let kb = t.transpose() * k * t;
    let mb = t.transpose() * m * t;
    Ok(((kb + kb.transpose()) * 0.5, (mb + mb.transpose()) * 0.5))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::fe::Vec12;
    use crate::fe::section::Material;
    use crate::math::rotation::exp_so3;
    use crate::model::Section;
    use approx::assert_relative_eq;

    fn element() -> BeamElement {
        element_with_nsm(0.2)
    }

    /// A skew, offset, tapered element with I12 and shear flexibility (also the corotational tests' element),
    /// with non-structural mass `nsm` [kg/m].
    pub(crate) fn element_with_nsm(nsm: f64) -> BeamElement {
        let sec = Section {
            a: 2.0e-4,
            i1: 3.0e-8,
            i2: 1.0e-8,
            i12: 6.0e-9,
            j: 1.2e-8,
            nsm,
        };
        let mut props = BeamProperties::uniform(
            sec,
            Material {
                e: 7.0e10,
                g: 2.6e10,
                rho: 2700.0,
            },
        );
        props.end_b.i1 *= 1.06;
        props.end_b.a *= 0.95;
        props.k1 = Some(0.8);
        props.k2 = Some(0.7);
        BeamElement {
            xa: Vec3::new(0.2, -0.4, 1.0),
            xb: Vec3::new(1.1, 0.3, 1.4),
            v: Vec3::new(0.1, 0.2, 1.0),
            wa: Vec3::new(0.0, 0.05, -0.02),
            wb: Vec3::new(0.03, 0.0, 0.04),
            props,
            pins: PinFlags::NONE,
        }
    }

    /// Grid DOFs of a rigid motion: translation `t` plus small rotation `r` about the origin.
    fn rigid(e: &BeamElement, t: Vec3, r: Vec3) -> Vec12 {
        let mut q = Vec12::zeros();
        for (node, x) in [e.xa, e.xb].into_iter().enumerate() {
            q.fixed_rows_mut::<3>(6 * node)
                .copy_from(&(t + r.cross(&x)));
            q.fixed_rows_mut::<3>(6 * node + 3).copy_from(&r);
        }
        q
    }

    #[test]
    fn frame_follows_the_nastran_convention() {
        let f = element_frame(
            Vec3::zeros(),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
        )
        .unwrap();
        assert_relative_eq!(f, Mat3::identity(), epsilon = 1e-15);
        let e = element();
        let f = e.frame().unwrap();
        let (a, b) = e.ends();
        assert_relative_eq!(f.transpose() * f, Mat3::identity(), epsilon = 1e-15);
        assert_relative_eq!(f.determinant(), 1.0, epsilon = 1e-15);
        assert_relative_eq!(
            f.column(0).into_owned(),
            (b - a).normalize(),
            epsilon = 1e-15
        );
        assert_relative_eq!(f.column(2).dot(&e.v), 0.0, epsilon = 1e-15);
        assert!(f.column(1).dot(&e.v) > 0.0);
    }

    #[test]
    fn bad_geometry_is_an_error_not_a_panic() {
        let x = Vec3::new(1.0, 2.0, 3.0);
        let r = element_frame(x, x, Vec3::z());
        assert!(matches!(r, Err(FeError::ZeroLength { .. })));
        let r = element_frame(x, x + Vec3::new(1.0, 1.0, 0.0), Vec3::new(-2.0, -2.0, 0.0));
        assert!(matches!(r, Err(FeError::OrientationParallelToAxis { .. })));
        let r = element_frame(x, x + Vec3::x(), Vec3::zeros());
        assert!(matches!(r, Err(FeError::OrientationParallelToAxis { .. })));
        let mut e = element();
        e.wb = e.xa + e.wa - e.xb;
        assert!(matches!(
            global_matrices(&e, MassKind::Consistent),
            Err(FeError::ZeroLength { .. })
        ));
    }

    #[test]
    fn rigid_body_modes_have_zero_strain_energy_with_offsets() {
        let e = element();
        let (k, _) = global_matrices(&e, MassKind::Consistent).unwrap();
        let scale = k.norm();
        for i in 0..6 {
            let mut tr = [Vec3::zeros(), Vec3::zeros()];
            tr[i / 3][i % 3] = 1.0;
            let q = rigid(&e, tr[0], tr[1]);
            assert!((k * q).norm() < 1e-12 * scale * q.norm(), "rigid mode {i}");
        }
        let eig = k.symmetric_eigenvalues();
        assert_eq!(eig.iter().filter(|v| v.abs() < 1e-10 * scale).count(), 6);
    }

    #[test]
    fn product_of_inertia_equals_rotated_principal_section() {
        // principal moments (about eta, zeta) rotated by alpha about the element x-axis
        let (ip1, ip2, alpha) = (5.0e-8, 1.0e-8, 0.4f64);
        let (c, s) = (alpha.cos(), alpha.sin());
        let mut coupled = element();
        coupled.wa = Vec3::zeros();
        coupled.wb = Vec3::zeros();
        coupled.v = Vec3::new(-0.3, 1.0, 0.2);
        let set = |p: &mut BeamProperties, i1: f64, i2: f64, i12: f64| {
            for sec in [&mut p.end_a, &mut p.end_b] {
                (sec.i1, sec.i2, sec.i12) = (i1, i2, i12);
            }
        };
        set(
            &mut coupled.props,
            ip1 * c * c + ip2 * s * s,
            ip1 * s * s + ip2 * c * c,
            (ip1 - ip2) * s * c,
        );
        let mut principal = coupled;
        set(&mut principal.props, ip1, ip2, 0.0);
        principal.props.k2 = principal.props.k1; // shear factors must agree across the rotation
        coupled.props.k2 = coupled.props.k1;
        // principal y-axis (eta) = cos(alpha) y + sin(alpha) z of the coupled element
        let f = coupled.frame().unwrap();
        principal.v = f.column(1) * c + f.column(2) * s;
        let (kc, _) = global_matrices(&coupled, MassKind::Consistent).unwrap();
        let (kp, _) = global_matrices(&principal, MassKind::Consistent).unwrap();
        assert_relative_eq!(kc, kp, epsilon = 1e-11 * kp.norm());
        // and the coupling is really there: dropping I12 changes the matrix
        let mut uncoupled = coupled;
        set(
            &mut uncoupled.props,
            coupled.props.end_a.i1,
            coupled.props.end_a.i2,
            0.0,
        );
        let (ku, _) = global_matrices(&uncoupled, MassKind::Consistent).unwrap();
        assert!((ku - kp).norm() > 1e-3 * kp.norm());
    }

    #[test]
    fn mass_about_an_axis_matches_hand_values_with_offsets() {
        // straight element along basic x from (0,0,0)+wa to (L,0,0)+wb, both offsets (0, 0, h):
        // the beam line is at height h above the grid line.
        let (l, h) = (2.0, 0.3);
        let mut e = element();
        e.xa = Vec3::zeros();
        e.xb = Vec3::new(l, 0.0, 0.0);
        e.wa = Vec3::new(0.0, 0.0, h);
        e.wb = Vec3::new(0.0, 0.0, h);
        e.v = Vec3::y();
        let p = e.props;
        let (ma, mb) = (p.mass_per_length_at(0.0), p.mass_per_length_at(1.0));
        let (ia, ib) = (
            p.polar_inertia_per_length_at(0.0),
            p.polar_inertia_per_length_at(1.0),
        );
        let total = 0.5 * (ma + mb) * l;
        for kind in [MassKind::Consistent, MassKind::Lumped] {
            let (_, m) = global_matrices(&e, kind).unwrap();
            let q = rigid(&e, Vec3::new(0.3, -0.5, 0.8), Vec3::zeros());
            assert_relative_eq!(
                q.dot(&(m * q)),
                total * q.norm_squared() / 2.0,
                max_relative = 1e-13
            );
            // rotation about the basic x-axis (the grid line): beam mass at distance h
            let q = rigid(&e, Vec3::zeros(), Vec3::x());
            let expect = total * h * h + 0.5 * (ia + ib) * l;
            assert_relative_eq!(q.dot(&(m * q)), expect, max_relative = 1e-13);
        }
        // rotation about the basic z-axis through grid A (consistent mass only: no rotary inertia)
        let (_, m) = global_matrices(&e, MassKind::Consistent).unwrap();
        let q = rigid(&e, Vec3::zeros(), Vec3::z());
        let expect = ma * l.powi(3) / 3.0 + (mb - ma) * l.powi(3) / 4.0;
        assert_relative_eq!(q.dot(&(m * q)), expect, max_relative = 1e-13);
    }

    #[test]
    fn rotating_the_whole_element_rotates_its_matrices() {
        let e = element();
        let rot = exp_so3(&Vec3::new(0.7, -1.9, 0.4));
        let moved = BeamElement {
            xa: rot * e.xa,
            xb: rot * e.xb,
            v: rot * e.v,
            wa: rot * e.wa,
            wb: rot * e.wb,
            ..e
        };
        let mut big = Mat12::zeros();
        for b in 0..4 {
            big.fixed_view_mut::<3, 3>(3 * b, 3 * b).copy_from(&rot);
        }
        let (k, m) = global_matrices(&e, MassKind::Consistent).unwrap();
        let (k2, m2) = global_matrices(&moved, MassKind::Consistent).unwrap();
        assert_relative_eq!(k2, big * k * big.transpose(), epsilon = 1e-11 * k.norm());
        assert_relative_eq!(m2, big * m * big.transpose(), epsilon = 1e-13 * m.norm());
    }
}
