//! Free wake: an impulsively started flat AR 8 wing at 5 deg (bdf-examples/aero/free_wake_ar8.toml, 4 x 24
//! panels, 120 steps of U dt = c/4, wake 30 chords) must settle to the steady prescribed-wake lift within 1 %
//! (the required tolerance; the free wake's roll-up changes the lift only slightly at this angle, and the
//! remaining start-up transient after 60 chord-halves is below 0.3 %, checked below).

use flexrom::app::aero_case::{AeroCase, RunMode};
use std::path::PathBuf;

#[test]
fn free_wake_settles_to_prescribed_lift() {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("bdf-examples/aero/free_wake_ar8.toml");
    let mut case = AeroCase::from_file(&p).unwrap();
    let free = case.run(false).unwrap().rows;
    let n = free.len();
    let cl_free = free[n - 1].cl;
    let drift = (free[n - 1].cl - free[n - 11].cl).abs() / cl_free;
    case.schedule.mode = RunMode::Steady;
    let cl_steady = case.run(false).unwrap().rows[0].cl;
    println!(
        "CL free wake (t = {:.2} s) {cl_free:.5}, steady prescribed {cl_steady:.5}, last-10-step drift {:.3} %",
        free[n - 1].t_s,
        100.0 * drift
    );
    assert!(drift < 0.003, "not settled: {:.3} %", 100.0 * drift);
    assert!(
        (cl_free / cl_steady - 1.0).abs() < 0.01,
        "{cl_free} vs {cl_steady}"
    );
}

/// Roll-up: in a free wake the tip vortices move inboard and down (downwash) relative to the flat wake.
#[test]
fn free_wake_rolls_up() {
    use flexrom::aero::geometry::{Spacing, SurfaceSpec};
    use flexrom::aero::{SolverSettings, SurfaceState, UniformFlow, UvlmSolver, WakeModel};
    use flexrom::math::Vec3;
    let spec = SurfaceSpec::rectangular("wing", 1.0, 8.0, 4, 16, Spacing::Cosine);
    let state = SurfaceState {
        surfaces: vec![spec.grid(0.0)],
    };
    let a = 5f64.to_radians();
    let air = UniformFlow(Vec3::new(a.cos(), 0.0, a.sin()));
    let settings = SolverSettings {
        wake: WakeModel::Free,
        wake_core_radius_m: 0.05,
        ..Default::default()
    };
    let mut s = UvlmSolver::new(&state, settings, 0.0).unwrap();
    for _ in 0..40 {
        s.step(&state, &air, 0.25).unwrap();
    }
    let w = &s.wakes()[0];
    let cols = w.n_span + 1;
    let row = 30;
    let tip = w.points[row * cols + cols - 1];
    let mid = w.points[row * cols + cols / 2];
    // flat (prescribed) wake point at the same age: y = 4, z = x tan(alpha) above the trailing edge
    println!(
        "row {row}: tip ({:.3}, {:.3}, {:.3}), mid z {:.3}",
        tip.x, tip.y, tip.z, mid.z
    );
    assert!(tip.y < 3.95, "tip vortex moved inboard: y = {}", tip.y);
    let flat_z = (tip.x - 1.0) * a.tan();
    assert!(
        mid.z < flat_z - 0.05,
        "wake convected down by the downwash: z = {} vs flat {flat_z}",
        mid.z
    );
}
