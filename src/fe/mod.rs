//! Beam element kernels: the linear 3-D beam (stiffness and mass in the element frame, the
//! transformation to basic components with rigid end offsets) and the corotational beam that the
//! geometrically nonlinear static solver assembles.
//!
//! Frames: `b` is the basic frame of the model; `e` is the element frame of Nastran CBEAM/CBAR
//! (x from end A to end B, the orientation vector in the x-y plane, see [`frame::element_frame`]).
//! Element vectors and matrices have 12 DOFs, per node `[ux, uy, uz, rx, ry, rz]`, node A then
//! node B. SI units: m, N, N m, kg, rad.
//!
//! Modules: [`section`] (section and material data, their variation along the element),
//! [`beam`] (linear element matrices in the element frame), [`pins`] (pin flags), [`rigid_link`] (offset kinematics),
//! [`frame`] (element frame, offsets,
//! basic-frame matrices), [`corotational`] (nonlinear internal force and consistent tangent); over the whole
//! structure [`structure`] and [`dof_map`] (grids to free DOFs), [`assembly`] (K and M), [`components`]
//! (independent substructures) and [`modes`] (normal modes).

pub mod assembly;
pub mod beam;
pub mod components;
pub mod corotational;
pub mod dof_map;
pub mod frame;
pub mod modes;
#[cfg(test)]
mod nonlinear_cantilever_tests;
pub mod pins;
pub mod rigid_link;
pub mod section;
pub mod structure;

use nalgebra::{SMatrix, SVector};

/// A 12x12 element matrix (stiffness in N/m, N, N m; mass in kg, kg m, kg m^2).
pub type Mat12 = SMatrix<f64, 12, 12>;
/// A 12-vector of element DOFs or forces, per node `[ux, uy, uz, rx, ry, rz]`, node A then B.
pub type Vec12 = SVector<f64, 12>;

/// Errors of the element kernels: bad geometry or properties, degenerate deformed states.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FeError {
    /// The two beam ends (after offsets) coincide.
    #[error("zero-length beam element: distance between ends A and B is {length:e} m")]
    ZeroLength {
        /// Distance between the ends, m.
        length: f64,
    },
    /// The orientation vector is (nearly) parallel to the element axis.
    #[error("orientation vector parallel to the element axis (sine of the angle {sin_angle:e})")]
    OrientationParallelToAxis {
        /// Sine of the angle between the orientation vector and the axis.
        sin_angle: f64,
    },
    /// A section or material value outside its admissible range.
    #[error("invalid beam property {name} = {value:e}: {reason}")]
    InvalidProperty {
        /// Field name, e.g. `"A (end B)"`.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What is required of it.
        reason: &'static str,
    },
    /// The bending inertia matrix is not positive definite (`I1 I2 <= I12^2`).
    #[error(
        "bending inertia not positive definite at end {end}: I1 = {i1:e}, I2 = {i2:e}, I12 = {i12:e}"
    )]
    BendingInertiaNotPositive {
        /// `'A'` or `'B'`.
        end: char,
        /// Area moment in plane 1, m^4.
        i1: f64,
        /// Area moment in plane 2, m^4.
        i2: f64,
        /// Product of inertia, m^4.
        i12: f64,
    },
    /// The initial element frame given to the corotational element is not a rotation whose
    /// x-axis points from end A to end B.
    #[error("initial element frame inconsistent with the element axis (deviation {deviation:e})")]
    InconsistentFrame {
        /// Largest deviation from orthonormality or from the axis direction.
        deviation: f64,
    },
    /// Pin flags release a mechanism of the element itself (e.g. torsion at both ends).
    #[error(
        "pin flags release a mechanism of the element (smallest released stiffness {smallest_stiffness:e})"
    )]
    PinMechanism {
        /// Smallest eigenvalue of the released-DOF stiffness block.
        smallest_stiffness: f64,
    },
    /// The corotated frame is undefined: the mean nodal y-axis is parallel to the current chord
    /// (a local rotation near 90 degrees, far outside the small-strain assumption).
    #[error("corotated frame undefined: mean nodal y-axis parallel to the chord (|q2| = {q2:e})")]
    DegenerateCorotatedFrame {
        /// Component of the mean nodal y-axis normal to the chord.
        q2: f64,
    },
}
