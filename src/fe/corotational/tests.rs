//! Tests of the corotational element: consistency of force and tangent (energy gradient,
//! central differences), rigid motions, objectivity, the linear limit, bad inputs.

use super::*;
use crate::fe::beam::{MassKind, local_stiffness};
use crate::fe::frame::global_matrices;
use crate::math::rotation::quat_from_rotvec;
use approx::assert_relative_eq;
use std::f64::consts::PI;

fn element() -> BeamElement {
    crate::fe::frame::tests::element_with_nsm(0.0)
}

fn state(u: [f64; 3], psi: [f64; 3]) -> NodalState {
    NodalState {
        translation: Vec3::from(u),
        rotation: quat_from_rotvec(&Vec3::from(psi)),
    }
}

/// A large deformed state: finite rotations of both grids, stretch and bending.
fn deformed() -> [NodalState; 2] {
    [
        state([0.02, -0.05, 0.03], [0.4, -0.3, 1.1]),
        state([-0.1, 0.2, -0.15], [0.6, 0.1, 0.8]),
    ]
}

/// Perturbation of grid DOF `k` (0..12) by `h`: translation, or spatial spin of the rotation.
fn perturb(s: &[NodalState; 2], k: usize, h: f64) -> [NodalState; 2] {
    let mut out = *s;
    let (node, dof) = (k / 6, k % 6);
    if dof < 3 {
        out[node].translation[dof] += h;
    } else {
        out[node].rotation = quat_from_rotvec(&Vec3::ith(dof - 3, h)) * out[node].rotation;
    }
    out
}

fn check_tangent_by_central_differences(elem: &CorotationalBeam, s: &[NodalState; 2]) -> f64 {
    let resp = elem.evaluate(&s[0], &s[1]).unwrap();
    let h = 1e-6;
    let mut fd = Mat12::zeros();
    for k in 0..12 {
        let p = perturb(s, k, h);
        let m = perturb(s, k, -h);
        let fp = elem.evaluate(&p[0], &p[1]).unwrap().force;
        let fm = elem.evaluate(&m[0], &m[1]).unwrap().force;
        fd.set_column(k, &((fp - fm) / (2.0 * h)));
    }
    (resp.tangent - fd).norm() / fd.norm()
}

#[test]
fn tangent_equals_central_difference_of_the_internal_force() {
    let elem = CorotationalBeam::from_element(&element()).unwrap();
    let s = deformed();
    let resp = elem.evaluate(&s[0], &s[1]).unwrap();
    // the state is far from linear (local rotations beyond the 0.5 rad series switch of
    // T^-1) and the tangent is not symmetric there
    let th =
        |r: &CorotationalResponse, i: usize| r.local_deformation.fixed_rows::<3>(1 + 3 * i).norm();
    assert!(th(&resp, 0).max(th(&resp, 1)) > 0.5);
    assert!((resp.tangent - resp.tangent.transpose()).norm() > 1e-4 * resp.tangent.norm());
    // a mildly deformed state, local rotations in the series branch (< 0.1 rad)
    let mild = [
        state([1e-3, -2e-3, 1e-3], [0.02, -0.01, 0.03]),
        state([-2e-3, 4e-3, -3e-3], [0.03, 0.01, 0.02]),
    ];
    let mild_resp = elem.evaluate(&mild[0], &mild[1]).unwrap();
    assert!(th(&mild_resp, 0).max(th(&mild_resp, 1)) < 0.1);
    // and the large state after three full turns of both nodes
    let turns =
        UnitQuaternion::from_scaled_axis(Vec3::new(1.0, -2.0, 0.5).normalize() * (6.0 * PI + 0.2));
    let rotated = rigidly_moved(&elem, &s, &turns, &Vec3::new(3.0, -1.0, 2.0));
    for (name, st) in [
        ("deformed", s),
        ("mildly deformed", mild),
        ("after three turns", rotated),
    ] {
        let err = check_tangent_by_central_differences(&elem, &st);
        eprintln!("relative tangent error ({name}): {err:e}");
        assert!(err < 1e-6, "relative tangent error ({name}) {err:e}");
    }
}

#[test]
fn internal_force_is_the_gradient_of_the_strain_energy() {
    // U = d_l . K_l d_l / 2; f_k = dU / d(p_k) with spin perturbations of the rotations
    let elem = CorotationalBeam::from_element(&element()).unwrap();
    let energy = |s: &[NodalState; 2]| {
        let r = elem.evaluate(&s[0], &s[1]).unwrap();
        0.5 * r.local_deformation.dot(&r.local_force)
    };
    let s = deformed();
    let f = elem.evaluate(&s[0], &s[1]).unwrap().force;
    let h = 1e-6;
    let fd = Vec12::from_fn(|k, _| {
        (energy(&perturb(&s, k, h)) - energy(&perturb(&s, k, -h))) / (2.0 * h)
    });
    let err = (f - fd).norm() / f.norm();
    eprintln!("relative error of the force against the energy gradient: {err:e}");
    assert!(err < 1e-7, "relative error {err:e}");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]
    #[test]
    fn tangent_is_consistent_in_random_large_states(
        u in proptest::array::uniform12(-0.15f64..0.15),
        psi in proptest::array::uniform6(-1.2f64..1.2),
        turn in proptest::array::uniform3(-4.0f64..4.0),
    ) {
        let elem = CorotationalBeam::from_element(&element()).unwrap();
        let s = [
            state([u[0], u[1], u[2]], [psi[0], psi[1], psi[2]]),
            state([u[6], u[7], u[8]], [psi[0] + 0.3 * psi[3], psi[1] + 0.3 * psi[4], psi[2] + 0.3 * psi[5]]),
        ];
        // on top, a rigid rotation of up to 4 sqrt(3) rad
        let q = UnitQuaternion::from_scaled_axis(Vec3::from(turn));
        let s = rigidly_moved(&elem, &s, &q, &Vec3::new(u[3], u[4], u[5]));
        let err = check_tangent_by_central_differences(&elem, &s);
        proptest::prop_assert!(err < 1e-6, "relative tangent error {:e}", err);
    }
}

#[test]
fn pinned_element_has_a_consistent_tangent_and_no_released_moment() {
    let mut e = element();
    e.wb = Vec3::zeros();
    e.pins = crate::fe::pins::PinFlags::from_nastran(0, 56).unwrap();
    let elem = CorotationalBeam::from_element(&e).unwrap();
    let s = deformed();
    let err = check_tangent_by_central_differences(&elem, &s);
    assert!(err < 1e-6, "relative tangent error {err:e}");
    // end B (no offset) transmits no moment about the released element y and z axes:
    // the local moments there vanish
    let resp = elem.evaluate(&s[0], &s[1]).unwrap();
    assert!(resp.local_force.fixed_rows::<2>(5).norm() < 1e-9 * resp.local_force.norm());
}

/// Grid states after a rigid motion (rotation `q` about the origin, then translation `t`)
/// applied on top of the states `s`.
fn rigidly_moved(
    elem: &CorotationalBeam,
    s: &[NodalState; 2],
    q: &UnitQuaternion<f64>,
    t: &Vec3,
) -> [NodalState; 2] {
    let mut out = *s;
    for i in 0..2 {
        let grid0 = elem.ends0[i] - elem.offsets0[i];
        let now = grid0 + s[i].translation;
        out[i].translation = q * now + t - grid0;
        out[i].rotation = q * s[i].rotation;
    }
    out
}

#[test]
fn large_rigid_motions_produce_no_internal_force() {
    let elem = CorotationalBeam::from_element(&element()).unwrap();
    let k_scale = elem
        .evaluate(&NodalState::reference(), &NodalState::reference())
        .unwrap()
        .tangent
        .norm();
    let reference = [NodalState::reference(); 2];
    for (axis, angle) in [
        ([0.3, -1.0, 0.7], 170f64.to_radians()),
        ([1.0, 1.0, -0.2], 6.0 * PI),
        ([-0.5, 0.2, 0.9], 6.0 * PI + 2.5),
    ] {
        let q = UnitQuaternion::from_scaled_axis(Vec3::from(axis).normalize() * angle);
        let s = rigidly_moved(&elem, &reference, &q, &Vec3::new(5.0, -2.0, 7.0));
        let resp = elem.evaluate(&s[0], &s[1]).unwrap();
        assert!(
            resp.force.norm() < 1e-9 * k_scale * elem.length0(),
            "force {:e}",
            resp.force.norm()
        );
        assert!(resp.local_deformation.norm() < 1e-12);
    }
}

#[test]
fn small_deformation_limit_is_the_linear_element() {
    let e = element();
    let elem = CorotationalBeam::from_element(&e).unwrap();
    let (k_lin, _) = global_matrices(&e, MassKind::Consistent).unwrap();
    let r = NodalState::reference();
    let resp = elem.evaluate(&r, &r).unwrap();
    assert_relative_eq!(resp.tangent, k_lin, epsilon = 1e-10 * k_lin.norm());
    assert!(resp.force.norm() < 1e-12 * k_lin.norm() * e.length());
    // force of a small displacement agrees with the linear force to first order
    let dq = Vec12::from_fn(|i, _| {
        [0.3, -0.7, 0.5, 0.9, -0.4, 0.2][i % 6] * if i < 6 { 1.0 } else { -1.3 }
    });
    for eps in [1e-4, 1e-5] {
        let s = [
            NodalState {
                translation: dq.fixed_rows::<3>(0) * eps,
                rotation: quat_from_rotvec(&(dq.fixed_rows::<3>(3) * eps)),
            },
            NodalState {
                translation: dq.fixed_rows::<3>(6) * eps,
                rotation: quat_from_rotvec(&(dq.fixed_rows::<3>(9) * eps)),
            },
        ];
        let f = elem.evaluate(&s[0], &s[1]).unwrap().force;
        let f_lin = k_lin * dq * eps;
        // second-order terms: relative difference proportional to eps
        assert!(
            (f - f_lin).norm() < 20.0 * eps * f_lin.norm(),
            "eps {eps}: {:e}",
            (f - f_lin).norm() / f_lin.norm()
        );
    }
}

#[test]
fn forces_and_tangent_are_objective() {
    let elem = CorotationalBeam::from_element(&element()).unwrap();
    let s = deformed();
    let q = UnitQuaternion::from_scaled_axis(Vec3::new(-0.2, 0.9, 0.4).normalize() * 2.9);
    let moved = rigidly_moved(&elem, &s, &q, &Vec3::new(-1.0, 4.0, 0.5));
    let a = elem.evaluate(&s[0], &s[1]).unwrap();
    let b = elem.evaluate(&moved[0], &moved[1]).unwrap();
    let rot = q.to_rotation_matrix().into_inner();
    let mut big = Mat12::zeros();
    for k in 0..4 {
        big.fixed_view_mut::<3, 3>(3 * k, 3 * k).copy_from(&rot);
    }
    assert_relative_eq!(b.force, big * a.force, epsilon = 1e-10 * a.force.norm());
    assert_relative_eq!(
        b.tangent,
        big * a.tangent * big.transpose(),
        epsilon = 1e-10 * a.tangent.norm()
    );
    assert_relative_eq!(b.local_deformation, a.local_deformation, epsilon = 1e-12);
}

#[test]
fn internal_force_is_in_equilibrium() {
    // forces sum to zero and moments about the origin sum to zero in any state
    let elem = CorotationalBeam::from_element(&element()).unwrap();
    let s = deformed();
    let f = elem.evaluate(&s[0], &s[1]).unwrap().force;
    let mut sum_f = Vec3::zeros();
    let mut sum_m = Vec3::zeros();
    for (i, si) in s.iter().enumerate() {
        let x = elem.ends0[i] - elem.offsets0[i] + si.translation;
        let fi = f.fixed_rows::<3>(6 * i).into_owned();
        sum_f += fi;
        sum_m += f.fixed_rows::<3>(6 * i + 3) + x.cross(&fi);
    }
    assert!(sum_f.norm() < 1e-9 * f.norm());
    assert!(sum_m.norm() < 1e-9 * f.norm());
}

#[test]
fn bad_inputs_are_errors() {
    let e = element();
    let (a, b) = e.ends();
    let k = local_stiffness(e.length(), &e.props).unwrap();
    let f = e.frame().unwrap();
    let z = Vec3::zeros();
    assert!(matches!(
        CorotationalBeam::new(a, a, f, z, z, &k),
        Err(FeError::ZeroLength { .. })
    ));
    let skewed = crate::math::rotation::exp_so3(&Vec3::new(0.0, 0.0, 0.1)) * f;
    assert!(matches!(
        CorotationalBeam::new(a, b, skewed, z, z, &k),
        Err(FeError::InconsistentFrame { .. })
    ));
    let elem = CorotationalBeam::from_element(&e).unwrap();
    // end B moved onto end A
    let collapse = NodalState {
        translation: a - b,
        rotation: UnitQuaternion::identity(),
    };
    let r = elem.evaluate(&NodalState::reference(), &collapse);
    assert!(matches!(r, Err(FeError::ZeroLength { .. })));
    // both nodal y-axes turned onto the chord
    let y = f.column(1).into_owned();
    let q = UnitQuaternion::rotation_between(&y, &f.column(0).into_owned()).unwrap();
    let turned = NodalState {
        translation: Vec3::zeros(),
        rotation: q,
    };
    let r = CorotationalBeam::new(a, b, f, z, z, &k)
        .unwrap()
        .evaluate(&turned, &turned);
    assert!(matches!(r, Err(FeError::DegenerateCorotatedFrame { .. })));
}
