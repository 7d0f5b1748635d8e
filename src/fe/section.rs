//! Section and material data of a beam (Nastran PBEAM/PBAR and MAT1 meaning) and their linear
//! variation along a tapered element. The section at a station is the model's
//! [`crate::model::Section`].
//!
//! Element frame `e` (see [`super::frame::element_frame`]). `I1 = ∫ y^2 dA` (about element z,
//! bending in plane 1 = x-y), `I2 = ∫ z^2 dA` (about element y, bending in plane 2 = x-z),
//! `I12 = ∫ y z dA`, `J` the torsion constant. With curvatures `k = [k_y, k_z] = d[ry, rz]/dx`,
//! the bending moments are `[My, Mz] = E [[I2, -I12], [-I12, I1]] k` (from `eps = -y k_z + z k_y`,
//! `My = ∫ z sigma dA`, `Mz = -∫ y sigma dA`).
//!
//! Properties at the fraction `s = x/L` of the element are linear interpolations of the end A and
//! end B values, as Nastran interpolates PBEAM stations.

use crate::model::Section;
use nalgebra::SMatrix;

/// Linear elastic isotropic material (MAT1).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Material {
    /// Young's modulus E, Pa.
    pub e: f64,
    /// Shear modulus G, Pa.
    pub g: f64,
    /// Density rho, kg/m^3.
    pub rho: f64,
}

/// Everything a linear beam element needs besides its geometry.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BeamProperties {
    /// Section at end A.
    pub end_a: Section,
    /// Section at end B (equal to `end_a` for a uniform element).
    pub end_b: Section,
    /// Material.
    pub material: Material,
    /// Shear factor K1: shear area `K1 A` for shear in plane 1 (element y). `None`: shear rigid.
    pub k1: Option<f64>,
    /// Shear factor K2: shear area `K2 A` for shear in plane 2 (element z). `None`: shear rigid.
    pub k2: Option<f64>,
}

/// Section compliance `C`: generalized strains `[eps, gamma_y, gamma_z, kappa_x, kappa_y,
/// kappa_z] = C [N, Vy, Vz, T, My, Mz]` (1/N, 1/N, 1/N, 1/(N m^2), 1/(N m^2), 1/(N m^2)).
pub type Compliance = SMatrix<f64, 6, 6>;

impl BeamProperties {
    /// A uniform element.
    pub fn uniform(section: Section, material: Material) -> Self {
        BeamProperties {
            end_a: section,
            end_b: section,
            material,
            k1: None,
            k2: None,
        }
    }

    /// Section at the fraction `s = x / L` (0 at end A, 1 at end B).
    pub fn section_at(&self, s: f64) -> Section {
        self.end_a.lerp(&self.end_b, s)
    }

    /// Check the ranges the element formulation needs: E, G, A, J > 0; the bending inertia
    /// matrix positive definite at both ends (then also in between); rho >= 0 and
    /// rho A + NSM >= 0; K1, K2 > 0.
    pub fn validate(&self) -> Result<(), super::FeError> {
        use super::FeError::InvalidProperty;
        let positive = |name, value: f64| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(InvalidProperty {
                    name,
                    value,
                    reason: "must be positive",
                })
            }
        };
        let non_negative = |name, value: f64| {
            if value >= 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(InvalidProperty {
                    name,
                    value,
                    reason: "must be non-negative",
                })
            }
        };
        let m = &self.material;
        positive("E", m.e)?;
        positive("G", m.g)?;
        non_negative("RHO", m.rho)?;
        if let Some(k) = self.k1 {
            positive("K1", k)?;
        }
        if let Some(k) = self.k2 {
            positive("K2", k)?;
        }
        for (end, s) in [('A', &self.end_a), ('B', &self.end_b)] {
            let tag = |a: &'static str, b: &'static str| if end == 'A' { a } else { b };
            positive(tag("A (end A)", "A (end B)"), s.a)?;
            positive(tag("J (end A)", "J (end B)"), s.j)?;
            // NSM may be negative (a mass correction) as long as the total is not
            non_negative(
                tag("RHO A + NSM (end A)", "RHO A + NSM (end B)"),
                m.rho * s.a + s.nsm,
            )?;
            if !(s.i1 > 0.0 && s.i2 > 0.0 && s.i1 * s.i2 > s.i12 * s.i12 && s.i12.is_finite()) {
                return Err(super::FeError::BendingInertiaNotPositive {
                    end,
                    i1: s.i1,
                    i2: s.i2,
                    i12: s.i12,
                });
            }
        }
        Ok(())
    }

    /// Section compliance at the fraction `s = x / L`, for resultants ordered
    /// `[N, Vy, Vz, T, My, Mz]`; shear terms are zero where the element is shear rigid.
    pub fn compliance_at(&self, s: f64) -> Compliance {
        let sec = self.section_at(s);
        let (e, g) = (self.material.e, self.material.g);
        let mut c = Compliance::zeros();
        c[(0, 0)] = 1.0 / (e * sec.a);
        if let Some(k1) = self.k1 {
            c[(1, 1)] = 1.0 / (k1 * g * sec.a);
        }
        if let Some(k2) = self.k2 {
            c[(2, 2)] = 1.0 / (k2 * g * sec.a);
        }
        c[(3, 3)] = 1.0 / (g * sec.j);
        // inverse of E [[I2, -I12], [-I12, I1]]
        let det = e * (sec.i1 * sec.i2 - sec.i12 * sec.i12);
        c[(4, 4)] = sec.i1 / det;
        c[(5, 5)] = sec.i2 / det;
        c[(4, 5)] = sec.i12 / det;
        c[(5, 4)] = sec.i12 / det;
        c
    }

    /// Translational mass per length `rho A + NSM` (kg/m) at the fraction `s`.
    pub fn mass_per_length_at(&self, s: f64) -> f64 {
        let sec = self.section_at(s);
        self.material.rho * sec.a + sec.nsm
    }

    /// Torsional (polar) mass moment of inertia per length `rho (I1 + I2)` (kg m) at `s`.
    pub fn polar_inertia_per_length_at(&self, s: f64) -> f64 {
        let sec = self.section_at(s);
        self.material.rho * (sec.i1 + sec.i2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::FeError;
    use approx::assert_relative_eq;

    fn props() -> BeamProperties {
        let sec = Section {
            a: 0.01,
            i1: 2e-5,
            i2: 1e-5,
            i12: 4e-6,
            j: 1.5e-5,
            nsm: 0.3,
        };
        let mut p = BeamProperties::uniform(
            sec,
            Material {
                e: 7e10,
                g: 2.6e10,
                rho: 2700.0,
            },
        );
        p.end_b.a = 0.02;
        p.end_b.i1 = 4e-5;
        p
    }

    #[test]
    fn compliance_inverts_the_bending_stiffness() {
        let p = props();
        let c = p.compliance_at(0.25);
        let sec = p.section_at(0.25);
        assert_relative_eq!(sec.a, 0.0125, epsilon = 1e-15);
        let e = p.material.e;
        let d = nalgebra::Matrix2::new(e * sec.i2, -e * sec.i12, -e * sec.i12, e * sec.i1);
        let cb = c.fixed_view::<2, 2>(4, 4).into_owned();
        assert_relative_eq!(cb * d, nalgebra::Matrix2::identity(), epsilon = 1e-12);
        assert_eq!(c[(1, 1)], 0.0);
    }

    #[test]
    fn validation_rejects_bad_values() {
        assert!(props().validate().is_ok());
        let mut p = props();
        p.end_b.i12 = 5e-5;
        assert!(matches!(
            p.validate(),
            Err(FeError::BendingInertiaNotPositive { end: 'B', .. })
        ));
        let mut p = props();
        p.end_a.a = 0.0;
        assert!(matches!(
            p.validate(),
            Err(FeError::InvalidProperty {
                name: "A (end A)",
                ..
            })
        ));
        let mut p = props();
        p.k2 = Some(-1.0);
        assert!(matches!(
            p.validate(),
            Err(FeError::InvalidProperty { name: "K2", .. })
        ));
        let mut p = props();
        p.material.g = f64::NAN;
        assert!(p.validate().is_err());
    }
}
