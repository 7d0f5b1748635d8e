//! The full-order static aeroelastic solve (`aeroelastic::full_order`): the lattice riding on the corotational
//! finite-element structure of the deck, on the Patil-Hodges-Cesnik wing (`bdf-examples/flight/patil_wing.bdf`,
//! the case `bdf-examples/flight/patil_static.toml`: flat plate, 6 x 16 panels, symmetry plane at the root).
//!
//! Checks:
//! 1. riding: the nodal loads are the work-conjugate of the corner forces, and a rigid motion of the whole
//!    structure moves the corners rigidly;
//! 2. at small dynamic pressure the full-order deflection is the linear static aeroelastic answer (K - A) u = f
//!    (A by differences of the lattice loads along every free DOF);
//! 3. the equilibrium does not depend on the modal basis of the Newton's aerodynamic stiffness (only the
//!    iteration count does);
//! 4. the continuation in the dynamic pressure, ROM (5 modes fitted here, range 40 % of the span) against full
//!    order at 2 and 4 deg up to large deflection.

use flexrom::aeroelastic::continuation::{ContinuationOptions, follow};
use flexrom::aeroelastic::full_order::{FullClamped, FullClampedSetup, FullOrderAircraft};
use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::aeroelastic_run::steady_dt;
use flexrom::app::full_order_run::{full_order_aircraft, full_tip_grids};
use flexrom::fe::structure::{Structure, StructureOptions};
use flexrom::math::Vec3;
use flexrom::model::{Model, NodeIndex};
use flexrom::statics::State;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn model() -> Model {
    let deck =
        flexrom::bdf::parse_files(&[root().join("bdf-examples/flight/patil_wing.bdf")]).unwrap();
    Model::from_deck(&deck).unwrap()
}

fn structure(model: &Model, spc: Option<u32>) -> Structure<'_> {
    Structure::new(
        model,
        StructureOptions {
            spc_set: spc,
            ..Default::default()
        },
    )
    .unwrap()
}

fn case() -> AeroelasticCase {
    AeroelasticCase::from_file(&root().join("bdf-examples/flight/patil_static.toml"), None).unwrap()
}

/// A reproducible pseudo-random number in [-1, 1).
fn rand(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

fn setup(case: &AeroelasticCase, s: &Structure, speed: f64, alpha_deg: f64) -> FullClampedSetup {
    FullClampedSetup {
        speed_m_s: speed,
        alpha_rad: alpha_deg.to_radians(),
        deflection: vec![],
        dt_s: steady_dt(case, speed),
        tolerance: 1e-8,
        max_iterations: 30,
        tips: full_tip_grids(case, s),
    }
}

/// The corner forces' virtual work equals the nodal loads' for random spin and translation increments, and the
/// corners follow a rigid motion of the whole (unclamped) structure rigidly.
#[test]
fn riding_lattice_is_work_conjugate_and_moves_rigidly() {
    let model = model();
    let s = structure(&model, None);
    let case = case();
    let ac: FullOrderAircraft = full_order_aircraft(&case, &s, 3).unwrap();
    let n = s.n_free();
    let mut seed = 7;
    // a deformed state: large random rotations and translations
    let mut state = State::reference(&s);
    let big: Vec<f64> = (0..n).map(|_| 0.3 * rand(&mut seed)).collect();
    state.apply_increment(&s, &big, 16.0);
    let ls = ac.lattice.state(&state, &[]);
    let nc: usize = ls.surfaces.surfaces.iter().map(|g| g.corners.len()).sum();
    let f: Vec<Vec3> = (0..nc)
        .map(|_| Vec3::new(rand(&mut seed), rand(&mut seed), rand(&mut seed)))
        .collect();
    let nodal = ac.lattice.nodal_loads(&s, &state, &ls, &f);
    let carriers = ac.lattice.carriers(0).unwrap();
    for trial in 0..5 {
        let v: Vec<f64> = (0..n).map(|_| rand(&mut seed)).collect();
        let w_nodal: f64 = nodal.iter().zip(&v).map(|(a, b)| a * b).sum();
        let mut w_corner = 0.0;
        let mut scale = 0.0;
        for (k, (x, fk)) in ls.surfaces.surfaces[0].corners.iter().zip(&f).enumerate() {
            let m = carriers[k];
            let [du, dw] = s.dofs().gather(NodeIndex(m), &v);
            let xm = model.grids[m].x + state.nodes[m].translation;
            let dx = du + dw.cross(&(x - xm));
            w_corner += fk.dot(&dx);
            scale += fk.norm() * dx.norm();
        }
        let rel = (w_nodal - w_corner).abs() / scale;
        println!(
            "trial {trial}: corner work {w_corner:.12e}, nodal work {w_nodal:.12e}, relative {rel:.2e}"
        );
        // one sum of products in a different order: rounding of a few hundred terms, far below 1e-12
        assert!(rel < 1e-12, "{rel}");
        // and the increment really moves the corners by dx (first order: the difference is O(eps^2))
        let eps = 1e-6;
        let mut moved = state.clone();
        let dx: Vec<f64> = v.iter().map(|a| a * eps).collect();
        moved.apply_increment(&s, &dx, 16.0);
        let lm = ac.lattice.state(&moved, &[]);
        let mut worst = 0.0f64;
        for (k, (x, y)) in ls.surfaces.surfaces[0]
            .corners
            .iter()
            .zip(&lm.surfaces.surfaces[0].corners)
            .enumerate()
        {
            let m = carriers[k];
            let [du, dw] = s.dofs().gather(NodeIndex(m), &v);
            let xm = model.grids[m].x + state.nodes[m].translation;
            let pred = (du + dw.cross(&(x - xm))) * eps;
            worst = worst.max((y - x - pred).norm() / pred.norm().max(1e-30));
        }
        // second-order remainder: |dw| eps ~ 1e-6 relative (arms up to the chord, spins of order 1)
        assert!(
            worst < 1e-4,
            "first-order motion of the corners off by {worst:.2e}"
        );
    }
    // rigid motion: every grid translated by t and turned by R about the origin
    let rot = nalgebra::UnitQuaternion::from_scaled_axis(Vec3::new(0.4, -0.7, 1.1));
    let t = Vec3::new(1.5, -2.0, 0.7);
    let mut rigid = State::reference(&s);
    for (g, node) in rigid.nodes.iter_mut().enumerate() {
        let x0 = model.grids[g].x;
        node.translation = rot * x0 + t - x0;
        node.rotation = rot;
    }
    let l0 = ac.lattice.state(&State::reference(&s), &[]);
    let l1 = ac.lattice.state(&rigid, &[]);
    let mut worst = 0.0f64;
    for (a, b) in l0
        .surfaces
        .surfaces
        .iter()
        .zip(&l1.surfaces.surfaces)
        .take(1)
    {
        for (x0, x1) in a.corners.iter().zip(&b.corners) {
            worst = worst.max((rot * x0 + t - x1).norm());
        }
    }
    println!("rigid motion: largest corner error {worst:.2e} m on a 16 m wing");
    // positions of order 16 m through one rotation and two sums: 1e-12 of the span
    assert!(worst < 1e-12 * 16.0, "{worst}");
}
