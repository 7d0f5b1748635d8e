//! Rigid links (beam end offsets; the same kinematics serve RBE2 legs and CONM2 offsets): a
//! dependent point at offset `c` (m, basic) from its master grid, rigidly attached to it.
//!
//! Kinematics, exact for finite rotations: `x_dep = x_master + R c0`, `R_dep = R_master`, so with
//! the current offset `c = R c0` and spatial spins `w`, `du_dep = du_master + w_master × c`,
//! `dw_dep = dw_master`. Forces `[f, m]` at the dependent point act on the master as
//! `[f, m + c × f]`; because `c` turns with the master, a force `f` held at the dependent point
//! adds the stiffness `skew(f) skew(c)` on the master's rotations.

use crate::math::{Mat3, Vec3, skew};
use nalgebra::Matrix6;

/// `L(c)` (6x6): dependent-point DOFs `[du, dw]` from master DOFs, `[[I, -skew(c)], [0, I]]`.
/// Loads map back with `L(c)^T`.
pub fn rigid_link_map(c: &Vec3) -> Matrix6<f64> {
    let mut t = Matrix6::identity();
    t.fixed_view_mut::<3, 3>(0, 3).copy_from(&-skew(c));
    t
}

/// Stiffness on the master rotations (3x3, rotation block) from a force `f` (N, basic) held at
/// the current offset `c` (m, basic): the derivative of `c × f` at fixed `f`, `skew(f) skew(c)`.
pub fn rigid_link_rotation_stiffness(f: &Vec3, c: &Vec3) -> Mat3 {
    skew(f) * skew(c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::rotation::exp_so3;
    use approx::assert_relative_eq;

    #[test]
    fn map_is_the_linearised_rigid_motion() {
        let c0 = Vec3::new(0.3, -0.2, 0.5);
        let r = exp_so3(&Vec3::new(0.4, 1.0, -0.3));
        let c = r * c0;
        let w = Vec3::new(1e-7, -2e-7, 3e-7);
        let moved = exp_so3(&w) * r * c0 - c;
        let mut master = nalgebra::Vector6::zeros();
        master.fixed_rows_mut::<3>(3).copy_from(&w);
        // first order in the spin: the remainder is about |w|^2 |c| = 1e-13
        let dep = rigid_link_map(&c) * master;
        assert_relative_eq!(dep.fixed_rows::<3>(0).into_owned(), moved, epsilon = 1e-12);
    }

    #[test]
    fn rotation_stiffness_is_the_derivative_of_the_transferred_moment() {
        let (f, c) = (Vec3::new(2.0, -1.0, 0.5), Vec3::new(0.3, 0.4, -0.2));
        let h = 1e-6;
        let k = rigid_link_rotation_stiffness(&f, &c);
        for j in 0..3 {
            let dw = Vec3::ith(j, h);
            let mp = (exp_so3(&dw) * c).cross(&f);
            let mm = (exp_so3(&-dw) * c).cross(&f);
            assert_relative_eq!(
                (mp - mm) / (2.0 * h),
                k.column(j).into_owned(),
                epsilon = 1e-9
            );
        }
    }
}
