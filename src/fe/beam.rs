//! Linear two-node 3-D beam in its element frame: stiffness and mass (12x12), DOFs per node
//! `[ux, uy, uz, rx, ry, rz]`, node A then node B, at the beam ends (offsets come later, in
//! [`super::frame`]).
//!
//! Stiffness: force-based (flexibility) formulation, exact for a linear elastic beam whose section
//! varies along the element. The end B flexibility of the cantilever clamped at A is
//! `F = ∫ b(x)^T C(x) b(x) dx`, with `C` the section compliance (axial, Timoshenko shear in both
//! planes, torsion, coupled bending with I12) and `b` the exact equilibrium map from end B forces
//! to section resultants; `K = G^T F^-1 G`, `G` mapping the 12 DOFs to the 6 deformation modes
//! (end B motion relative to the rigid motion of end A). Gauss quadrature (8 points on 4 segments)
//! integrates `F`; for a uniform element it reproduces the textbook Euler-Bernoulli or Timoshenko
//! matrices.
//!
//! Mass: consistent (linear axial and torsion fields, cubic Hermite bending fields) integrated over
//! `m(x) = rho A(x) + NSM(x)` and the polar inertia `rho (I1 + I2)(x)`; rotary inertia of the
//! bending rotations is neglected. Or lumped (see [`MassKind::Lumped`]).

use super::section::{BeamProperties, Compliance};
use super::{FeError, Mat12};
use crate::math::quadrature::composite_gauss_unit;
use nalgebra::{Matrix6, SMatrix};
use std::sync::OnceLock;

/// Gauss points per segment and segments of the quadrature along the element.
const GAUSS_POINTS: usize = 8;
const GAUSS_SEGMENTS: usize = 4;

/// The quadrature rule on `[0, 1]` along the element, built once.
fn rule() -> &'static [(f64, f64)] {
    static RULE: OnceLock<Vec<(f64, f64)>> = OnceLock::new();
    RULE.get_or_init(|| composite_gauss_unit(GAUSS_POINTS, GAUSS_SEGMENTS))
}

/// Which mass matrix to build.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum MassKind {
    /// Consistent mass from the element's shape functions.
    Consistent,
    /// Diagonal mass: translational mass `∫ m(x) N_i(x) dx` at each end (`N_A = 1 - x/L`,
    /// `N_B = x/L`: half of the element mass for a uniform element; total mass and centre of mass
    /// preserved when tapered), torsional inertia `∫ rho (I1 + I2) N_i dx` on `rx`, zero on `ry`,
    /// `rz`.
    Lumped,
}

/// End B flexibility (6x6, end B forces `[Fx, Fy, Fz, Mx, My, Mz]` to end B displacements and
/// rotations relative to the clamped end A) of an element of length `length` (m).
pub fn tip_flexibility(length: f64, props: &BeamProperties) -> Matrix6<f64> {
    let mut f = Matrix6::zeros();
    for &(s, w) in rule() {
        let arm = length * (1.0 - s);
        // section resultants [N, Vy, Vz, T, My, Mz] at x from end B forces:
        // M(x) = M_B + (L - x) e_x × F_B
        let mut b = Matrix6::identity();
        b[(4, 2)] = -arm;
        b[(5, 1)] = arm;
        let c: Compliance = props.compliance_at(s);
        f += b.transpose() * c * b * (w * length);
    }
    f
}

/// The 6x12 map from element DOFs to deformation modes: end B translation and rotation relative
/// to the rigid motion of end A, `d = [u_B - u_A - r_A × (L e_x), r_B - r_A]`.
pub fn deformation_map(length: f64) -> SMatrix<f64, 6, 12> {
    let mut g = SMatrix::<f64, 6, 12>::zeros();
    for i in 0..6 {
        g[(i, i)] = -1.0;
        g[(i, i + 6)] = 1.0;
    }
    // r_A × (L e_x) = L (0, r_z, -r_y)
    g[(1, 5)] = -length;
    g[(2, 4)] = length;
    g
}

/// Element stiffness (12x12, element frame, at the beam ends) of a linear elastic beam of length
/// `length` (m) whose section varies linearly from end A to end B.
pub fn local_stiffness(length: f64, props: &BeamProperties) -> Result<Mat12, FeError> {
    check_length(length)?;
    props.validate()?;
    let flex = tip_flexibility(length, props);
    // validated properties make `flex` symmetric positive definite
    let k_bb = flex
        .cholesky()
        .map(|c| c.inverse())
        .ok_or(FeError::InvalidProperty {
            name: "section compliance",
            value: flex.determinant(),
            reason: "end flexibility must be positive definite",
        })?;
    let g = deformation_map(length);
    let k = g.transpose() * k_bb * g;
    Ok((k + k.transpose()) * 0.5)
}

/// Element mass (12x12, element frame, at the beam ends), kg, kg m, kg m^2.
pub fn local_mass(length: f64, props: &BeamProperties, kind: MassKind) -> Result<Mat12, FeError> {
    check_length(length)?;
    props.validate()?;
    let mut m = Mat12::zeros();
    for &(s, w) in rule() {
        let dx = w * length;
        let mu = props.mass_per_length_at(s) * dx;
        let ip = props.polar_inertia_per_length_at(s) * dx;
        let lin = [1.0 - s, s];
        match kind {
            MassKind::Consistent => {
                let n = shape_functions(s, length);
                m += n.transpose() * Displacements::from_diagonal(&[mu, mu, mu, ip].into()) * n;
            }
            MassKind::Lumped => {
                for (node, ni) in lin.iter().enumerate() {
                    for d in 0..3 {
                        m[(6 * node + d, 6 * node + d)] += mu * ni;
                    }
                    m[(6 * node + 3, 6 * node + 3)] += ip * ni;
                }
            }
        }
    }
    Ok((m + m.transpose()) * 0.5)
}

type Displacements = nalgebra::Matrix4<f64>;

/// Interpolation of `[u, v, w, theta_x]` at `s = x/L` from the 12 DOFs: linear for `u` and
/// `theta_x`, cubic Hermite for `v` (slope `rz`) and `w` (slope `-ry`).
fn shape_functions(s: f64, length: f64) -> SMatrix<f64, 4, 12> {
    let (s2, s3) = (s * s, s * s * s);
    let h1 = 1.0 - 3.0 * s2 + 2.0 * s3;
    let h2 = (s - 2.0 * s2 + s3) * length;
    let h3 = 3.0 * s2 - 2.0 * s3;
    let h4 = (s3 - s2) * length;
    let mut n = SMatrix::<f64, 4, 12>::zeros();
    n[(0, 0)] = 1.0 - s;
    n[(0, 6)] = s;
    n[(1, 1)] = h1;
    n[(1, 5)] = h2;
    n[(1, 7)] = h3;
    n[(1, 11)] = h4;
    n[(2, 2)] = h1;
    n[(2, 4)] = -h2;
    n[(2, 8)] = h3;
    n[(2, 10)] = -h4;
    n[(3, 3)] = 1.0 - s;
    n[(3, 9)] = s;
    n
}

fn check_length(length: f64) -> Result<(), FeError> {
    if length > 0.0 && length.is_finite() {
        Ok(())
    } else {
        Err(FeError::ZeroLength { length })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::Vec12;
    use crate::fe::section::Material;
    use crate::model::Section;
    use approx::assert_relative_eq;

    const L: f64 = 1.7;

    fn material() -> Material {
        Material {
            e: 7.0e10,
            g: 2.7e10,
            rho: 2700.0,
        }
    }

    fn section() -> Section {
        Section {
            a: 3.0e-4,
            i1: 4.0e-8,
            i2: 1.5e-8,
            i12: 0.0,
            j: 2.0e-8,
            nsm: 0.4,
        }
    }

    /// Textbook uniform beam stiffness (Przemieniecki) with shear parameters `phi = 12 EI / (k G A L^2)`.
    fn textbook_stiffness(p: &BeamProperties, phi1: f64, phi2: f64) -> Mat12 {
        let (s, m) = (p.end_a, p.material);
        let mut k = Mat12::zeros();
        let mut put = |dofs: [usize; 2], c: f64| {
            for (a, &i) in dofs.iter().enumerate() {
                for (b, &j) in dofs.iter().enumerate() {
                    k[(i, j)] += if a == b { c } else { -c };
                }
            }
        };
        put([0, 6], m.e * s.a / L);
        put([3, 9], m.g * s.j / L);
        let l = L;
        for (dofs, ei, phi, sg) in [
            ([1, 5, 7, 11], m.e * s.i1, phi1, 1.0),
            ([2, 4, 8, 10], m.e * s.i2, phi2, -1.0),
        ] {
            let a = ei / ((1.0 + phi) * l * l * l);
            let b = sg * 6.0 * l;
            let (c1, c2) = ((4.0 + phi) * l * l, (2.0 - phi) * l * l);
            let blk = [
                [12.0, b, -12.0, b],
                [b, c1, -b, c2],
                [-12.0, -b, 12.0, -b],
                [b, c2, -b, c1],
            ];
            for (r, &i) in dofs.iter().enumerate() {
                for (c, &j) in dofs.iter().enumerate() {
                    k[(i, j)] += a * blk[r][c];
                }
            }
        }
        k
    }

    #[test]
    fn uniform_element_equals_textbook_euler_bernoulli_and_timoshenko() {
        let mut p = BeamProperties::uniform(section(), material());
        let k = local_stiffness(L, &p).unwrap();
        let kt = textbook_stiffness(&p, 0.0, 0.0);
        assert_relative_eq!(k, kt, epsilon = 1e-11 * kt.norm());
        p.k1 = Some(0.85);
        p.k2 = Some(0.6);
        let s = p.end_a;
        let phi = |ei: f64, k: f64| 12.0 * ei / (k * p.material.g * s.a * L * L);
        let (phi1, phi2) = (
            phi(p.material.e * s.i1, 0.85),
            phi(p.material.e * s.i2, 0.6),
        );
        let k = local_stiffness(L, &p).unwrap();
        let kt = textbook_stiffness(&p, phi1, phi2);
        assert_relative_eq!(k, kt, epsilon = 1e-11 * kt.norm());
    }

    fn cantilever_tip(k: &Mat12, load: [f64; 6]) -> [f64; 6] {
        let kbb = k.fixed_view::<6, 6>(6, 6).into_owned();
        let d = kbb.lu().solve(&nalgebra::Vector6::from(load)).unwrap();
        [d[0], d[1], d[2], d[3], d[4], d[5]]
    }

    #[test]
    fn single_element_tip_deflection_is_exact() {
        let mut p = BeamProperties::uniform(section(), material());
        let (e, g, s) = (p.material.e, p.material.g, p.end_a);
        let pl = 120.0;
        let d = cantilever_tip(
            &local_stiffness(L, &p).unwrap(),
            [0.0, pl, 0.0, 0.0, 0.0, 0.0],
        );
        assert_relative_eq!(
            d[1],
            pl * L.powi(3) / (3.0 * e * s.i1),
            max_relative = 1e-12
        );
        assert_relative_eq!(d[5], pl * L * L / (2.0 * e * s.i1), max_relative = 1e-12);
        p.k1 = Some(0.85);
        p.k2 = Some(0.6);
        let k = local_stiffness(L, &p).unwrap();
        let d = cantilever_tip(&k, [0.0, pl, 0.0, 0.0, 0.0, 0.0]);
        let exact = pl * L.powi(3) / (3.0 * e * s.i1) + pl * L / (0.85 * g * s.a);
        assert_relative_eq!(d[1], exact, max_relative = 1e-12);
        let d = cantilever_tip(&k, [0.0, 0.0, pl, 0.0, 0.0, 0.0]);
        let exact = pl * L.powi(3) / (3.0 * e * s.i2) + pl * L / (0.6 * g * s.a);
        assert_relative_eq!(d[2], exact, max_relative = 1e-12);
        assert_relative_eq!(d[4], -pl * L * L / (2.0 * e * s.i2), max_relative = 1e-12);
        let d = cantilever_tip(&k, [pl, 0.0, 0.0, pl, 0.0, 0.0]);
        assert_relative_eq!(d[0], pl * L / (e * s.a), max_relative = 1e-12);
        assert_relative_eq!(d[3], pl * L / (g * s.j), max_relative = 1e-12);
    }

    /// Composite Simpson rule with `n` (even) intervals on [0, L], independent of the Gauss rule.
    fn simpson(f: impl Fn(f64) -> f64, n: usize) -> f64 {
        let h = L / n as f64;
        let mut sum = f(0.0) + f(L);
        for i in 1..n {
            sum += f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        sum * h / 3.0
    }

    #[test]
    fn tapered_tip_flexibility_matches_direct_integration() {
        let mut p = BeamProperties::uniform(section(), material());
        p.k1 = Some(0.8);
        for (ratio_i, ratio_a) in [(1.06, 1.03), (0.3, 0.55)] {
            p.end_b.i1 = section().i1 * ratio_i;
            p.end_b.i2 = section().i2 * ratio_i;
            p.end_b.a = section().a * ratio_a;
            let e = p.material.e;
            let ei = |x: f64| e * (p.end_a.i1 + (p.end_b.i1 - p.end_a.i1) * x / L);
            let ga = |x: f64| 0.8 * p.material.g * (p.end_a.a + (p.end_b.a - p.end_a.a) * x / L);
            let f = tip_flexibility(L, &p);
            let n = 20_000;
            let f_vv = simpson(|x| (L - x).powi(2) / ei(x) + 1.0 / ga(x), n);
            let f_vr = simpson(|x| (L - x) / ei(x), n);
            let f_rr = simpson(|x| 1.0 / ei(x), n);
            assert_relative_eq!(f[(1, 1)], f_vv, max_relative = 1e-11);
            assert_relative_eq!(f[(1, 5)], f_vr, max_relative = 1e-11);
            assert_relative_eq!(f[(5, 5)], f_rr, max_relative = 1e-11);
            // end A alone would be wrong by far more than the tolerance
            let uniform = tip_flexibility(
                L,
                &BeamProperties {
                    end_b: p.end_a,
                    ..p
                },
            );
            assert!((uniform[(1, 1)] - f_vv).abs() > 1e-3 * f_vv);
        }
    }

    #[test]
    fn stiffness_has_the_six_rigid_modes_and_is_symmetric() {
        let mut p = BeamProperties::uniform(section(), material());
        p.end_b.i1 *= 0.7;
        p.end_a.i12 = 5e-9;
        p.k2 = Some(0.7);
        let k = local_stiffness(L, &p).unwrap();
        assert_relative_eq!(k, k.transpose(), epsilon = 1e-14 * k.norm());
        let g = deformation_map(L);
        // the rigid modes are the null space of the deformation map
        let eig = k.symmetric_eigenvalues();
        let zero = eig.iter().filter(|v| v.abs() < 1e-9 * k.norm()).count();
        assert_eq!(zero, 6);
        let mut rigid = Vec12::zeros();
        rigid[5] = 1.0; // rotation about z at A with the matching translation at B
        rigid[11] = 1.0;
        rigid[7] = L;
        assert_relative_eq!((g * rigid).norm(), 0.0, epsilon = 1e-15);
        assert!((k * rigid).norm() < 1e-12 * k.norm());
    }

    #[test]
    fn uniform_consistent_mass_equals_textbook() {
        let p = BeamProperties::uniform(section(), material());
        let m = local_mass(L, &p, MassKind::Consistent).unwrap();
        let mu = p.mass_per_length_at(0.5);
        let ip = p.polar_inertia_per_length_at(0.5);
        let c = mu * L / 420.0;
        assert_relative_eq!(m[(0, 0)], mu * L / 3.0, max_relative = 1e-13);
        assert_relative_eq!(m[(0, 6)], mu * L / 6.0, max_relative = 1e-13);
        assert_relative_eq!(m[(3, 3)], ip * L / 3.0, max_relative = 1e-13);
        assert_relative_eq!(m[(3, 9)], ip * L / 6.0, max_relative = 1e-13);
        assert_relative_eq!(m[(1, 1)], 156.0 * c, max_relative = 1e-13);
        assert_relative_eq!(m[(1, 5)], 22.0 * L * c, max_relative = 1e-13);
        assert_relative_eq!(m[(1, 7)], 54.0 * c, max_relative = 1e-13);
        assert_relative_eq!(m[(1, 11)], -13.0 * L * c, max_relative = 1e-13);
        assert_relative_eq!(m[(5, 5)], 4.0 * L * L * c, max_relative = 1e-13);
        assert_relative_eq!(m[(5, 11)], -3.0 * L * L * c, max_relative = 1e-13);
        assert_relative_eq!(m[(2, 4)], -22.0 * L * c, max_relative = 1e-13);
        assert_relative_eq!(m[(2, 10)], 13.0 * L * c, max_relative = 1e-13);
        assert_relative_eq!(m[(4, 10)], -3.0 * L * L * c, max_relative = 1e-13);
    }

    #[test]
    fn tapered_mass_total_and_inertia_match_hand_values() {
        let mut p = BeamProperties::uniform(section(), material());
        p.end_b.a *= 1.6;
        p.end_b.nsm = 0.1;
        p.end_b.i2 *= 2.0;
        let (ma, mb) = (p.mass_per_length_at(0.0), p.mass_per_length_at(1.0));
        let (ia, ib) = (
            p.polar_inertia_per_length_at(0.0),
            p.polar_inertia_per_length_at(1.0),
        );
        let total = 0.5 * (ma + mb) * L;
        // rigid rotation about element z through end A: v = x, rz = 1
        let mut rot_z = Vec12::zeros();
        rot_z[5] = 1.0;
        rot_z[11] = 1.0;
        rot_z[7] = L;
        let second_moment = ma * L.powi(3) / 3.0 + (mb - ma) * L.powi(3) / 4.0;
        let mut spin_x = Vec12::zeros();
        spin_x[3] = 1.0;
        spin_x[9] = 1.0;
        for kind in [MassKind::Consistent, MassKind::Lumped] {
            let m = local_mass(L, &p, kind).unwrap();
            for d in 0..3 {
                let mut t = Vec12::zeros();
                t[d] = 1.0;
                t[d + 6] = 1.0;
                assert_relative_eq!(t.dot(&(m * t)), total, max_relative = 1e-13);
            }
            assert_relative_eq!(
                spin_x.dot(&(m * spin_x)),
                0.5 * (ia + ib) * L,
                max_relative = 1e-13
            );
            if kind == MassKind::Consistent {
                assert_relative_eq!(rot_z.dot(&(m * rot_z)), second_moment, max_relative = 1e-13);
            } else {
                // first moments preserved: the lumped masses keep the centre of mass
                let x_cg = (ma * L * L / 2.0 + (mb - ma) * L * L / 3.0) / total;
                assert_relative_eq!(m[(6, 6)] * L / total, x_cg, max_relative = 1e-13);
                assert_eq!(m[(4, 4)], 0.0);
                assert_relative_eq!(m, Mat12::from_diagonal(&m.diagonal()), epsilon = 0.0);
            }
        }
    }

    #[test]
    fn bad_length_is_an_error() {
        let p = BeamProperties::uniform(section(), material());
        assert!(matches!(
            local_stiffness(0.0, &p),
            Err(FeError::ZeroLength { .. })
        ));
        assert!(matches!(
            local_mass(f64::NAN, &p, MassKind::Lumped),
            Err(FeError::ZeroLength { .. })
        ));
    }
}
