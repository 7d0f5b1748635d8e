//! The far-field approximation (quadtrees of wake and bound ring blocks, second-order multipole expansions beyond
//! radius / theta, theta = 0.25 by default; see src/aero/far_field.rs) against the exact sum on a wing with a long
//! wake: an impulsively started AR 10 wing, 6 x 40 panels, 60 steps (wake 60 rows, 2400 rings). Tolerances: 0.01 %
//! in CL and 0.05 % in the induced drag, two orders of magnitude below the discretisation error of such grids (1 %
//! and more, see aero_steady); the drag is a small difference of large segment forces, so it amplifies the ~5e-5
//! relative velocity error of the far field (far_field unit tests). Measured: CL -0.002 %, CDi +0.010 % (the
//! one-level plain-doublet wake blocks used before gave -0.049 % and +0.16 %, against tolerances of 0.1 % and 0.5 %).

use flexrom::aero::geometry::{Spacing, SurfaceSpec};
use flexrom::aero::{SolverSettings, SurfaceState, UniformFlow, UvlmSolver};
use flexrom::math::Vec3;

fn run(theta: f64) -> (f64, f64) {
    let spec = SurfaceSpec::rectangular("wing", 1.0, 10.0, 6, 40, Spacing::Cosine);
    let state = SurfaceState {
        surfaces: vec![spec.grid(0.0)],
    };
    let a = 4f64.to_radians();
    let air = UniformFlow(Vec3::new(a.cos(), 0.0, a.sin()));
    let settings = SolverSettings {
        density_kg_m3: 1.0,
        far_field_theta: theta,
        ..Default::default()
    };
    let mut s = UvlmSolver::new(&state, settings, 0.0).unwrap();
    let mut last = None;
    for _ in 0..60 {
        last = Some(s.step(&state, &air, 1.0 / 6.0).unwrap());
    }
    let f = last.unwrap().total_force();
    let q_s = 0.5 * 10.0;
    (
        (f.z * a.cos() - f.x * a.sin()) / q_s,
        (f.x * a.cos() + f.z * a.sin()) / q_s,
    )
}

#[test]
fn far_field_changes_loads_negligibly() {
    let (cl0, cd0) = run(0.0);
    let (cl1, cd1) = run(0.25);
    println!("exact CL {cl0:.6} CDi {cd0:.7}; far field CL {cl1:.6} CDi {cd1:.7}");
    assert!((cl1 / cl0 - 1.0).abs() < 1e-4, "CL {cl1} vs {cl0}");
    assert!((cd1 / cd0 - 1.0).abs() < 5e-4, "CDi {cd1} vs {cd0}");
}
