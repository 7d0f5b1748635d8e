//! Small fixed-size math shared by every stage: 3-vectors, 3x3 matrices and rotations
//! (nalgebra), many 3-vectors as structure-of-arrays ([`xyz`]) and the kernels compiled for the CPU's vector
//! instructions ([`simd`]). Big sparse and dense linear algebra uses faer.

pub mod gmres;
pub mod huge_pages;
pub mod qp;
pub mod quadrature;
pub mod rotation;
pub mod simd;
pub mod table;
pub mod xyz;

pub use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

/// A point or vector in 3-D space, in metres unless stated otherwise.
pub type Vec3 = Vector3<f64>;
/// A 3x3 matrix (rotation, inertia tensor, frame basis).
pub type Mat3 = Matrix3<f64>;

/// The skew-symmetric (cross-product) matrix of `v`: `skew(v) * w = v x w`.
pub fn skew(v: &Vec3) -> Mat3 {
    Mat3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}
