//! Pin flags of Nastran CBEAM/CBAR (fields PA, PB): element DOFs at an end that are not
//! connected to the grid, removed from the stiffness by static condensation.
//!
//! The flags act in the element frame at the beam ends, digits 1-6 = `[ux, uy, uz, rx, ry, rz]`.
//! With `r` the released and `c` the connected DOFs, `K* = K_cc - K_cr K_rr^-1 K_rc` (zero rows
//! and columns for `r`): the released DOFs take the values that minimise the strain energy, so the
//! rigid-body modes stay stress-free. The mass matrix is left as is (the released DOFs' inertia
//! goes to the grid), which keeps the total mass.

use super::{FeError, Mat12};
use nalgebra::DMatrix;

/// Released element DOFs per end, element frame, `[ux, uy, uz, rx, ry, rz]`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct PinFlags {
    /// Released at end A.
    pub a: [bool; 6],
    /// Released at end B.
    pub b: [bool; 6],
}

impl PinFlags {
    /// No released DOF.
    pub const NONE: PinFlags = PinFlags {
        a: [false; 6],
        b: [false; 6],
    };

    /// Flags from Nastran's integer fields PA, PB (any of the digits 1-6, e.g. `456`; 0 or
    /// blank = none).
    pub fn from_nastran(pa: u32, pb: u32) -> Result<PinFlags, FeError> {
        let parse = |name: &'static str, mut v: u32| {
            let mut flags = [false; 6];
            let value = v as f64;
            while v > 0 {
                let d = (v % 10) as usize;
                if !(1..=6).contains(&d) {
                    return Err(FeError::InvalidProperty {
                        name,
                        value,
                        reason: "pin flag digits must be 1-6",
                    });
                }
                flags[d - 1] = true;
                v /= 10;
            }
            Ok(flags)
        };
        Ok(PinFlags {
            a: parse("PA", pa)?,
            b: parse("PB", pb)?,
        })
    }

    /// Whether any DOF is released.
    pub fn any(&self) -> bool {
        self.a.iter().chain(self.b.iter()).any(|&f| f)
    }

    /// Released flags over the 12 element DOFs (end A then end B).
    pub fn released(&self) -> [bool; 12] {
        let mut r = [false; 12];
        r[..6].copy_from_slice(&self.a);
        r[6..].copy_from_slice(&self.b);
        r
    }
}

/// Statically condensed element stiffness (element frame) with the pinned DOFs released.
/// Error if the released DOFs form a mechanism of the element alone (e.g. `rx` at both ends).
pub fn condense_pins(k: &Mat12, pins: &PinFlags) -> Result<Mat12, FeError> {
    if !pins.any() {
        return Ok(*k);
    }
    let released = pins.released();
    let rel: Vec<usize> = (0..12).filter(|&i| released[i]).collect();
    let con: Vec<usize> = (0..12).filter(|&i| !released[i]).collect();
    let k_rr = DMatrix::from_fn(rel.len(), rel.len(), |i, j| k[(rel[i], rel[j])]);
    let k_rc = DMatrix::from_fn(rel.len(), con.len(), |i, j| k[(rel[i], con[j])]);
    let scale = (0..12).map(|i| k[(i, i)].abs()).fold(0.0, f64::max);
    let eig = k_rr.clone().symmetric_eigenvalues();
    let smallest = eig.iter().copied().fold(f64::INFINITY, f64::min);
    if smallest.is_nan() || smallest <= 1e-10 * scale {
        return Err(FeError::PinMechanism {
            smallest_stiffness: smallest,
        });
    }
    let x = k_rr
        .cholesky()
        .ok_or(FeError::PinMechanism {
            smallest_stiffness: smallest,
        })?
        .solve(&k_rc);
    let mut out = Mat12::zeros();
    for (i, &ci) in con.iter().enumerate() {
        for (j, &cj) in con.iter().enumerate() {
            let coupling: f64 = (0..rel.len()).map(|r| k_rc[(r, i)] * x[(r, j)]).sum();
            out[(ci, cj)] = k[(ci, cj)] - coupling;
        }
    }
    Ok((out + out.transpose()) * 0.5)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::beam::local_stiffness;
    use crate::fe::section::{BeamProperties, Material};
    use crate::model::Section;
    use approx::assert_relative_eq;

    fn stiffness() -> (Mat12, f64, f64) {
        let sec = Section {
            a: 3.0e-4,
            i1: 4.0e-8,
            i2: 1.5e-8,
            i12: 0.0,
            j: 2.0e-8,
            nsm: 0.0,
        };
        let props = BeamProperties::uniform(
            sec,
            Material {
                e: 7.0e10,
                g: 2.7e10,
                rho: 0.0,
            },
        );
        let l = 1.3;
        (local_stiffness(l, &props).unwrap(), l, 7.0e10 * sec.i1)
    }

    #[test]
    fn nastran_digits_are_parsed() {
        let p = PinFlags::from_nastran(456, 0).unwrap();
        assert_eq!(p.a, [false, false, false, true, true, true]);
        assert!(!p.b.iter().any(|&f| f));
        assert!(PinFlags::from_nastran(0, 0).unwrap() == PinFlags::NONE);
        assert!(PinFlags::from_nastran(17, 0).is_err());
        assert!(PinFlags::from_nastran(0, 105).is_err());
    }

    #[test]
    fn pinned_end_b_gives_the_propped_stiffness() {
        // clamped at A, rz released at B: transverse stiffness at B is 3 EI / L^3, and the
        // element carries no moment about z at B
        let (k, l, ei) = stiffness();
        let pins = PinFlags::from_nastran(0, 6).unwrap();
        let kc = condense_pins(&k, &pins).unwrap();
        assert_relative_eq!(kc[(7, 7)], 3.0 * ei / l.powi(3), max_relative = 1e-12);
        assert_relative_eq!(kc[(5, 5)], 3.0 * ei / l, max_relative = 1e-12);
        assert_eq!(kc.row(11).norm(), 0.0);
        // the six rigid-body modes remain stress-free, plus the released rotation
        let eig = kc.symmetric_eigenvalues();
        assert_eq!(eig.iter().filter(|v| v.abs() < 1e-9 * kc.norm()).count(), 7);
        let mut spin_z = crate::fe::Vec12::zeros();
        spin_z[5] = 1.0;
        spin_z[11] = 1.0;
        spin_z[7] = l;
        assert!((kc * spin_z).norm() < 1e-12 * kc.norm());
    }

    #[test]
    fn a_torsion_mechanism_is_an_error() {
        let (k, _, _) = stiffness();
        let pins = PinFlags::from_nastran(4, 4).unwrap();
        assert!(matches!(
            condense_pins(&k, &pins),
            Err(FeError::PinMechanism { .. })
        ));
        assert_eq!(condense_pins(&k, &PinFlags::NONE).unwrap(), k);
    }
}
