//! SO(3) maps for rotation vectors: exponential, principal logarithm, quaternion conversion and
//! the tangent operator.
//!
//! A rotation vector `psi` (rad) is the rotation axis times the angle; `exp_so3(psi)` is the
//! rotation matrix `R = I + sin|psi|/|psi| S + (1 - cos|psi|)/|psi|^2 S^2`, `S = skew(psi)`
//! (Rodrigues). Every coefficient switches to its Taylor series for small angles, so the maps keep
//! full relative accuracy from 1e-300 rad to pi (the logarithm is computed from the quaternion with
//! `atan2`, never from `acos` of the trace).
//!
//! Spins are spatial (left): a variation of a rotation is `dR = skew(dw) R`, so an incremental
//! update reads `R_new = exp(skew(dw)) R`. The tangent operator `T(psi)` maps an additive
//! increment of the rotation vector to the spin it produces, `dw = T(psi) dpsi`:
//! `T = I + (1 - cos t)/t^2 S + (t - sin t)/t^3 S^2`, `t = |psi|` (the left Jacobian of SO(3)).
//! The material (right) counterpart is `T(psi)^T = T(-psi)`.

use super::{Mat3, Vec3, skew};
use nalgebra::{Quaternion, Rotation3, UnitQuaternion};

/// Below this angle (rad) the Rodrigues-type coefficients use their Taylor series (truncation
/// error below 1e-17 relative).
const SERIES_ANGLE: f64 = 0.1;
/// Below this angle (rad) the coefficients of the inverse tangent use their Bernoulli series.
const SERIES_ANGLE_INV: f64 = 0.5;

/// `sin t / t`.
fn sinc(t: f64) -> f64 {
    if t < SERIES_ANGLE {
        let t2 = t * t;
        1.0 - t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0)))
    } else {
        t.sin() / t
    }
}

/// `(1 - cos t) / t^2`.
fn cosc(t: f64) -> f64 {
    if t < SERIES_ANGLE {
        let t2 = t * t;
        0.5 * (1.0 - t2 / 12.0 * (1.0 - t2 / 30.0 * (1.0 - t2 / 56.0 * (1.0 - t2 / 90.0))))
    } else {
        (1.0 - t.cos()) / (t * t)
    }
}

/// `(t - sin t) / t^3`.
fn sincc(t: f64) -> f64 {
    if t < SERIES_ANGLE {
        let t2 = t * t;
        (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0 * (1.0 - t2 / 110.0)))) / 6.0
    } else {
        (t - t.sin()) / (t * t * t)
    }
}

/// Taylor coefficients of `d(t) = 1/t^2 - cot(t/2)/(2t) = sum_n |B_2n| t^(2n-2) / (2n)!`.
const INV_SERIES: [f64; 7] = [
    1.0 / 12.0,
    1.0 / 720.0,
    1.0 / 30240.0,
    1.0 / 1209600.0,
    1.0 / 47900160.0,
    691.0 / 1307674368000.0,
    7.0 / 523069747200.0,
];

/// `d(t) = 1/t^2 - cot(t/2)/(2t)`, the `S^2` coefficient of the inverse tangent.
fn inv_coef(t: f64) -> f64 {
    if t < SERIES_ANGLE_INV {
        let t2 = t * t;
        INV_SERIES.iter().rev().fold(0.0, |acc, c| acc * t2 + c)
    } else {
        let h = 0.5 * t;
        1.0 / (t * t) - h.cos() / (2.0 * t * h.sin())
    }
}

/// `d'(t) / t`, needed for the derivative of the inverse tangent.
fn inv_coef_rate(t: f64) -> f64 {
    if t < SERIES_ANGLE_INV {
        let t2 = t * t;
        INV_SERIES
            .iter()
            .enumerate()
            .skip(1)
            .rev()
            .fold(0.0, |acc, (n, c)| acc * t2 + 2.0 * n as f64 * c)
    } else {
        let h = 0.5 * t;
        let (s, c) = h.sin_cos();
        let t2 = t * t;
        -2.0 / (t2 * t2) + c / (2.0 * t2 * t * s) + 1.0 / (4.0 * t2 * s * s)
    }
}

/// Rotation matrix of the rotation vector `psi` (rad): `R = exp(skew(psi))`.
pub fn exp_so3(psi: &Vec3) -> Mat3 {
    let t = psi.norm();
    let s = skew(psi);
    Mat3::identity() + s * sinc(t) + s * s * cosc(t)
}

/// Principal rotation vector (rad, `|psi| <= pi`) of the rotation matrix `r`:
/// `exp_so3(log_so3(r)) = r`. `r` must be orthonormal with determinant +1.
pub fn log_so3(r: &Mat3) -> Vec3 {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
    rotvec_from_quat(&q)
}

/// Unit quaternion of the rotation vector `psi` (rad).
pub fn quat_from_rotvec(psi: &Vec3) -> UnitQuaternion<f64> {
    let h = 0.5 * psi.norm();
    let k = 0.5 * sinc(h);
    UnitQuaternion::new_unchecked(Quaternion::new(h.cos(), k * psi.x, k * psi.y, k * psi.z))
}

/// Principal rotation vector (rad, `|psi| <= pi`) of the unit quaternion `q` (`q` and `-q` give
/// the same result).
pub fn rotvec_from_quat(q: &UnitQuaternion<f64>) -> Vec3 {
    let (w, v) = if q.w < 0.0 {
        (-q.w, -q.imag())
    } else {
        (q.w, q.imag())
    };
    let n = v.norm();
    // atan2(n, w) / n with its series where n << w, which is the only place it could lose digits.
    let factor = if n < 1e-6 * w {
        let r2 = (n / w) * (n / w);
        2.0 / w * (1.0 - r2 / 3.0)
    } else {
        2.0 * n.atan2(w) / n
    };
    v * factor
}

/// Principal rotation vector `psi` (rad) taking orientation `qa` to `qb` by a spatial rotation:
/// `qb = exp(psi) qa`, i.e. `psi = log(qb qa^-1)`.
pub fn rotation_vector_between(qa: &UnitQuaternion<f64>, qb: &UnitQuaternion<f64>) -> Vec3 {
    rotvec_from_quat(&(qb * qa.inverse()))
}

/// Tangent operator `T(psi)`: the spatial spin produced by an additive increment of the
/// rotation vector, `exp(psi + dpsi) = exp(skew(T(psi) dpsi)) exp(psi) + O(dpsi^2)`.
pub fn tangent(psi: &Vec3) -> Mat3 {
    let t = psi.norm();
    let s = skew(psi);
    Mat3::identity() + s * cosc(t) + s * s * sincc(t)
}

/// Inverse tangent operator `T(psi)^-1 = I - S/2 + d(t) S^2`, `d = 1/t^2 - cot(t/2)/(2t)`:
/// the rotation-vector increment produced by a spatial spin, `dpsi = T^-1(psi) dw`.
/// Regular for `|psi| < 2 pi`.
pub fn tangent_inv(psi: &Vec3) -> Mat3 {
    let s = skew(psi);
    Mat3::identity() - s * 0.5 + s * s * inv_coef(psi.norm())
}

/// Derivative of `T^-T(psi) m` with respect to `psi` at fixed `m` (a 3x3 matrix): the term that
/// makes a tangent stiffness consistent when moments `m` conjugate to rotation-vector increments
/// are turned into moments `T^-T m` conjugate to spins.
pub fn tangent_inv_transpose_derivative(psi: &Vec3, m: &Vec3) -> Mat3 {
    // T^-T m = m + psi x m / 2 + d(t) (psi (psi . m) - t^2 m)
    let t = psi.norm();
    let pm = psi.dot(m);
    let w = psi * pm - m * (t * t);
    -skew(m) * 0.5
        + w * psi.transpose() * inv_coef_rate(t)
        + (Mat3::identity() * pm + psi * m.transpose() - m * psi.transpose() * 2.0) * inv_coef(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;
    use std::f64::consts::PI;

    fn rotvec(dir: [f64; 3], angle: f64) -> Vec3 {
        let d = Vec3::new(dir[0], dir[1], dir[2]);
        d.normalize() * angle
    }

    fn direction() -> impl Strategy<Value = [f64; 3]> {
        prop::array::uniform3(-1.0f64..1.0)
            .prop_filter("non-zero", |d| d.iter().map(|x| x * x).sum::<f64>() > 1e-2)
    }

    #[test]
    fn exp_matches_nalgebra_rodrigues() {
        for psi in [
            Vec3::new(0.3, -0.2, 0.5),
            Vec3::new(2.0, 1.0, -1.5),
            Vec3::new(0.05, 0.0, 0.01),
        ] {
            let r = Rotation3::from_scaled_axis(psi);
            assert_relative_eq!(exp_so3(&psi), *r.matrix(), epsilon = 1e-15);
            let q = quat_from_rotvec(&psi);
            assert_relative_eq!(q.to_rotation_matrix().matrix(), r.matrix(), epsilon = 1e-15);
        }
    }

    #[test]
    fn log_is_accurate_at_tiny_angles_and_near_pi() {
        for angle in [
            1e-300,
            1e-12,
            1e-8,
            1e-6,
            1e-3,
            0.0999,
            0.1001,
            1.0,
            3.0,
            PI - 1e-9,
        ] {
            let psi = rotvec([0.3, -0.8, 0.5], angle);
            let back = log_so3(&exp_so3(&psi));
            assert_relative_eq!(back, psi, max_relative = 1e-12, epsilon = 0.0);
            let back_q = rotvec_from_quat(&quat_from_rotvec(&psi));
            assert_relative_eq!(back_q, psi, max_relative = 1e-14, epsilon = 0.0);
        }
    }

    #[test]
    fn log_returns_the_principal_vector() {
        // 3 pi / 2 about +z is -pi/2 about z; exactly pi keeps its magnitude.
        let back = log_so3(&exp_so3(&Vec3::new(0.0, 0.0, 1.5 * PI)));
        assert_relative_eq!(back, Vec3::new(0.0, 0.0, -0.5 * PI), epsilon = 1e-14);
        let at_pi = log_so3(&exp_so3(&rotvec([1.0, 2.0, -0.5], PI)));
        assert_relative_eq!(at_pi.norm(), PI, epsilon = 1e-12);
        assert_relative_eq!(
            exp_so3(&at_pi),
            exp_so3(&rotvec([1.0, 2.0, -0.5], PI)),
            epsilon = 1e-12
        );
        // q and -q give the same vector.
        let q = quat_from_rotvec(&Vec3::new(0.4, 0.1, -0.2));
        let minus_q = UnitQuaternion::new_unchecked(-q.into_inner());
        assert_relative_eq!(
            rotvec_from_quat(&minus_q),
            rotvec_from_quat(&q),
            epsilon = 1e-15
        );
    }

    #[test]
    fn series_and_closed_forms_agree_at_the_switch() {
        for t in [SERIES_ANGLE, SERIES_ANGLE_INV] {
            let (lo, hi) = (t * (1.0 - 1e-15), t * (1.0 + 1e-15));
            assert_relative_eq!(sinc(lo), sinc(hi), max_relative = 1e-13);
            assert_relative_eq!(cosc(lo), cosc(hi), max_relative = 1e-13);
            assert_relative_eq!(sincc(lo), sincc(hi), max_relative = 1e-11);
            assert_relative_eq!(inv_coef(lo), inv_coef(hi), max_relative = 1e-11);
            assert_relative_eq!(inv_coef_rate(lo), inv_coef_rate(hi), max_relative = 1e-9);
        }
    }

    #[test]
    fn tangent_matches_central_difference_of_spins() {
        let h = 1e-6;
        for angle in [1e-9, 0.05, 0.7, 2.0, 3.1] {
            let psi = rotvec([0.2, 0.9, -0.4], angle);
            let t = tangent(&psi);
            for k in 0..3 {
                let mut e = Vec3::zeros();
                e[k] = h;
                let spin = log_so3(&(exp_so3(&(psi + e)) * exp_so3(&(psi - e)).transpose()));
                assert_relative_eq!(spin / (2.0 * h), t.column(k).into_owned(), epsilon = 1e-9);
            }
            assert_relative_eq!(tangent_inv(&psi) * t, Mat3::identity(), epsilon = 1e-13);
            assert_relative_eq!(tangent(&-psi), t.transpose(), epsilon = 1e-15);
        }
    }

    #[test]
    fn derivative_of_inverse_tangent_matches_finite_difference() {
        let h = 1e-6;
        let m = Vec3::new(0.7, -1.3, 0.4);
        for angle in [1e-7, 0.3, 0.5, 1.7, 3.0] {
            let psi = rotvec([-0.6, 0.2, 0.8], angle);
            let d = tangent_inv_transpose_derivative(&psi, &m);
            for k in 0..3 {
                let mut e = Vec3::zeros();
                e[k] = h;
                let fd = (tangent_inv(&(psi + e)).transpose() * m
                    - tangent_inv(&(psi - e)).transpose() * m)
                    / (2.0 * h);
                assert_relative_eq!(fd, d.column(k).into_owned(), epsilon = 1e-8);
            }
        }
    }

    #[test]
    fn rotation_vector_between_composes() {
        let qa = quat_from_rotvec(&Vec3::new(2.0, -1.0, 0.3));
        let psi = Vec3::new(-0.4, 0.9, 1.1);
        let qb = quat_from_rotvec(&psi) * qa;
        assert_relative_eq!(rotation_vector_between(&qa, &qb), psi, epsilon = 1e-14);
    }

    proptest! {
        #[test]
        fn exp_log_round_trip(dir in direction(), log_angle in -12.0f64..0.49) {
            // angles from 1e-12 rad up to 3.09 rad
            let psi = rotvec(dir, 10f64.powf(log_angle));
            let r = exp_so3(&psi);
            prop_assert!((r.transpose() * r - Mat3::identity()).norm() < 1e-14);
            prop_assert!((log_so3(&r) - psi).norm() <= 1e-13 * psi.norm().max(1e-300) + 1e-300);
            prop_assert!((rotvec_from_quat(&quat_from_rotvec(&psi)) - psi).norm() <= 1e-14 * psi.norm());
        }

        #[test]
        fn quaternion_and_matrix_agree(dir in direction(), angle in 0.0f64..PI) {
            let psi = rotvec(dir, angle);
            let q = quat_from_rotvec(&psi);
            prop_assert!((q.to_rotation_matrix().matrix() - exp_so3(&psi)).norm() < 1e-14);
            prop_assert!((q.norm() - 1.0).abs() < 1e-15);
        }
    }
}
