//! The assembled tangent of the nonlinear system is the derivative of its residual (internal
//! forces, loads through rotating rigid arms, dead and follower loads, gravity on offset masses):
//! compared with central differences along the spins and translations of every free DOF in a
//! strongly deformed configuration.

mod statics_common;

use flexrom::math::Vec3;
use flexrom::math::rotation::quat_from_rotvec;
use flexrom::model::loads::{LoadCase, NodalLoad};
use flexrom::statics::{Evaluation, LoadBehaviour, PreparedLoads, State, System};
use statics_common::*;

fn dense_tangent(system: &System, ev: &Evaluation, n: usize) -> Vec<Vec<f64>> {
    let mut k = vec![vec![0.0; n]; n];
    let p = system.pattern();
    let (cp, ri) = (p.col_ptr(), p.row_idx());
    for j in 0..n {
        for q in cp[j]..cp[j + 1] {
            k[ri[q]][j] += ev.values[q];
        }
    }
    k
}

fn check(behaviour: LoadBehaviour) {
    // 4 beams, an RBE2 arm from the tip to grid 100 carrying a load and a CONM2 with its own
    // offset, gravity on everything (beam density nonzero)
    let extra = "GRID,100,,2.1,0.3,-0.2\nRBE2,50,5,123456,100\nCONM2,60,100,,3.0,0.05,-0.1,0.2\nCONM2,61,3,,1.5,0.,0.2,0.\n";
    let mut text = cantilever_deck(4, extra);
    text = text.replace(
        &format!("MAT1,1,{E:.17e},{:.17e},,0.\n", 0.4 * E),
        &format!("MAT1,1,{E:.17e},{:.17e},,2700.\n", 0.4 * E),
    );
    // a soft axial stiffness (EA L^2 / EI = 10) so that the load-stiffness terms (~ P arm) are a
    // few per cent of the largest entries instead of 1e-7 of them
    let a_stiff = AXIAL_RATIO * I / (LENGTH * LENGTH);
    let a_soft = 10.0 * I / (LENGTH * LENGTH);
    text = text.replace(
        &format!("PBAR,1,1,{a_stiff:.17e}"),
        &format!("PBAR,1,1,{a_soft:.17e}"),
    );
    assert!(text.contains(&format!("{a_soft:.17e}")));
    let m = model(&text);
    let s = structure(&m);
    let p = EI / (LENGTH * LENGTH);
    let lc = LoadCase {
        nodal: vec![
            NodalLoad {
                node: m.node(flexrom::model::GridId(100)).unwrap(),
                force: Vec3::new(0.3 * p, -0.5 * p, 2.0 * p),
                moment: Vec3::new(0.2 * p, 0.1 * p, -0.3 * p),
            },
            NodalLoad {
                node: m.node(flexrom::model::GridId(4)).unwrap(),
                force: Vec3::new(0.0, p, -p),
                moment: Vec3::new(0.0, 0.4 * p, 0.0),
            },
        ],
        gravity: Vec3::new(0.0, 2.0, -9.81),
    };
    let system = System::new(&s, PreparedLoads::new(&s, &lc, behaviour)).unwrap();
    // a large, general configuration
    let mut state = State::reference(&s);
    for g in 1..5 {
        let t = g as f64;
        state.set_translation(&s, g, Vec3::new(-0.05 * t, 0.03 * t * t, 0.1 * t));
        state.nodes[g].rotation = quat_from_rotvec(&Vec3::new(0.2 * t, -0.3 * t, 0.15 * t * t));
    }
    let lambda = 0.7;
    let mut ev = Evaluation::default();
    system.evaluate(&state, lambda, &mut ev).unwrap();
    let n = s.n_free();
    let k = dense_tangent(&system, &ev, n);
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    let scale = k.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
    // per column block: compare relative to the largest entry of the column type (forces vs
    // moments differ by orders of magnitude)
    for j in 0..n {
        let mut dx = vec![0.0; n];
        dx[j] = h;
        let mut plus = state.clone();
        plus.apply_increment(&s, &dx, 1.0);
        dx[j] = -h;
        let mut minus = state.clone();
        minus.apply_increment(&s, &dx, 1.0);
        let (mut ep, mut em) = (Evaluation::default(), Evaluation::default());
        system.evaluate(&plus, lambda, &mut ep).unwrap();
        system.evaluate(&minus, lambda, &mut em).unwrap();
        let col_scale = (0..n)
            .map(|i| k[i][j].abs())
            .fold(0.0, f64::max)
            .max(1e-12 * scale);
        for i in 0..n {
            let fd = (ep.residual[i] - em.residual[i]) / (2.0 * h);
            worst = worst.max((fd - k[i][j]).abs() / col_scale);
        }
    }
    eprintln!("{behaviour:?}: largest tangent error {worst:.2e} of the column's largest entry");
    // central differences with h = 1e-6: truncation h^2 ~ 1e-12 relative, round-off
    // eps |r| / h ~ 1e-16 * EA-scale forces / 1e-6 relative to the column: 1e-6 is a safe margin
    // for an exact tangent, while a missing load-stiffness term is of order 1e-2 .. 1 here.
    assert!(worst < 1e-6, "{behaviour:?}: tangent error {worst:e}");
}

#[test]
fn tangent_is_the_derivative_of_the_residual_dead_loads() {
    check(LoadBehaviour::Dead);
}

#[test]
fn tangent_is_the_derivative_of_the_residual_follower_loads() {
    check(LoadBehaviour::Follower);
}
