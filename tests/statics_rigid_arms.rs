//! Loads through rigid arms: a CONM2 with its own offset on a grid carried by an RBE2 at the tip
//! of a massless cantilever, under gravity. The arm rotates exactly with the tip, so the
//! moment at the root balances the load at its deformed position, at any rotation.

mod statics_common;

use flexrom::fe::corotational::{CorotationalBeam, NodalState};
use flexrom::math::Vec3;
use flexrom::model::loads::{LoadCase, NodalLoad};
use flexrom::statics::{SolverOptions, solve, solve_linear};
use statics_common::*;

const N: usize = 10;
const MASS: f64 = 3.0;
const OFFSET: [f64; 3] = [0.05, -0.1, 0.2];

fn deck() -> String {
    // grid 100 on an RBE2 arm from the tip (grid 11); grid 101 at the CONM2's centre, on the
    // same RBE2, for the same load given as a nodal force
    let c = Vec3::new(LENGTH + 0.3, 0.2, 0.1) + Vec3::from(OFFSET);
    let extra = format!(
        "GRID,100,,{:.6e},0.2,0.1\nGRID,101,,{:.17e},{:.17e},{:.17e}\nRBE2,50,{},123456,100,101\nCONM2,60,100,,{MASS:.6e},{:.6e},{:.6e},{:.6e}\n",
        LENGTH + 0.3,
        c.x,
        c.y,
        c.z,
        N + 1,
        OFFSET[0],
        OFFSET[1],
        OFFSET[2]
    );
    cantilever_deck(N, &extra)
}

/// Root moment of the first beam's internal forces (N m, basic) in a solution.
fn root_moment(
    s: &flexrom::fe::structure::Structure,
    sol: &flexrom::statics::StaticSolution,
) -> (Vec3, Vec3) {
    let b = &s.beams[0];
    let e = CorotationalBeam::from_element(&b.element).unwrap();
    let st = |g: usize| NodalState {
        translation: sol.translations[g],
        rotation: sol.rotations[g],
    };
    let r = e.evaluate(&st(b.nodes[0].0), &st(b.nodes[1].0)).unwrap();
    (
        r.force.fixed_rows::<3>(0).into_owned(),
        r.force.fixed_rows::<3>(3).into_owned(),
    )
}

#[test]
fn mass_on_a_rigid_arm_under_gravity() {
    let m = model(&deck());
    let s = structure(&m);
    let (root, centre) = (idx(&m, 1), idx(&m, 101));
    let arm_ref = m.grids[centre].x - m.grids[root].x;
    for g in [1e-3, 9.81 * 40.0] {
        let lc = LoadCase {
            nodal: vec![],
            gravity: Vec3::new(0.0, 0.0, -g),
        };
        let sol = solve(
            &s,
            &lc,
            &SolverOptions {
                steps: if g > 1.0 { 10 } else { 1 },
                ..Default::default()
            },
        )
        .expect("converges");
        let f = Vec3::new(0.0, 0.0, -g * MASS);
        // grid 101 sits on the mass centre: deformed lever arm from the root
        let arm = m.grids[centre].x + sol.translations[centre] - m.grids[root].x;
        let (fr, mr) = root_moment(&s, &sol);
        // the root's internal force balances the whole load: f_root = -F, m_root = -arm x F;
        // both exact up to the Newton tolerance (1e-9 of the load)
        let m_expect = -arm.cross(&f);
        let err_m = (mr - m_expect).norm() / m_expect.norm();
        let err_f = (fr + f).norm() / f.norm();
        let tip_rot = sol.rotations[idx(&m, N as u32 + 1)].angle();
        eprintln!(
            "g = {g}: tip rotation {tip_rot:.3} rad, root moment {mr:.6?} vs -(arm x F) {m_expect:.6?}: {err_m:.1e}, force {err_f:.1e}"
        );
        assert!(err_m < 1e-8 && err_f < 1e-8);
        if g < 1.0 {
            // small load: the reference arm, m g x arm, to O(load) (rotations ~1e-6 here)
            let m_ref = -arm_ref.cross(&f);
            assert!(
                (mr - m_ref).norm() < 1e-5 * m_ref.norm(),
                "small-load root moment"
            );
            // and the linear solution carries the same load through the same arm
            let lin = solve_linear(&s, &lc).unwrap();
            let (dt, _) = difference(&lin, &sol);
            assert!(dt < 1e-5, "linear vs nonlinear {dt:e}");
        } else {
            assert!(
                tip_rot > 0.5,
                "the load must rotate the tip strongly ({tip_rot})"
            );
        }
        // carried grids follow the tip exactly: x_d = x_m + R_m arm
        let tip = idx(&m, N as u32 + 1);
        for d in [idx(&m, 100), centre] {
            let a = m.grids[d].x - m.grids[tip].x;
            let expect = m.grids[tip].x + sol.translations[tip] + sol.rotations[tip] * a;
            assert!((m.grids[d].x + sol.translations[d] - expect).norm() < 1e-12);
            assert!(sol.rotations[d].angle_to(&sol.rotations[tip]) < 1e-15);
        }
        // the same load as a nodal force at the carried grid on the mass centre: same state
        let nodal = LoadCase {
            nodal: vec![NodalLoad {
                node: m.node(flexrom::model::GridId(101)).unwrap(),
                force: f,
                moment: Vec3::zeros(),
            }],
            gravity: Vec3::zeros(),
        };
        let other = solve(
            &s,
            &nodal,
            &SolverOptions {
                steps: if g > 1.0 { 10 } else { 1 },
                ..Default::default()
            },
        )
        .unwrap();
        let (dt, dr) = difference(&sol, &other);
        assert!(
            dt < 1e-9 && dr < 1e-9,
            "gravity vs nodal force: {dt:e} {dr:e}"
        );
    }
}
