//! Steady flat rectangular wings, AR 4, 8, 20: lift slope against the converged vortex-lattice values of
//! /work/shared/reference/README.md B2 (copied here: 3.612, 4.586, 5.434 per rad, first-order Richardson
//! extrapolation of 16x96 and 24x144 horseshoe grids). Same extrapolation here from 8x48 and 16x96 ring grids
//! (uniform chordwise, cosine spanwise): CL* = 2 CL(16x96) - CL(8x48). Tolerance 0.5 % (the issue's); the
//! reference itself is good to about 0.1 % (its 16 -> 24 step moves 0.2-0.3 % and is extrapolated out).

use flexrom::aero::geometry::{Spacing, SurfaceSpec};
use flexrom::aero::{SolverSettings, SurfaceState, UniformFlow, UvlmSolver};
use flexrom::math::Vec3;

/// (CL_alpha [1/rad], span efficiency) of a flat rectangular wing of chord 1 and aspect ratio `ar`.
fn slope(ar: f64, nc: usize, ns: usize) -> (f64, f64) {
    let spec = SurfaceSpec::rectangular("wing", 1.0, ar, nc, ns, Spacing::Cosine);
    let state = SurfaceState {
        surfaces: vec![spec.grid(0.0)],
    };
    let mut s = UvlmSolver::new(
        &state,
        SolverSettings {
            density_kg_m3: 1.0,
            ..Default::default()
        },
        0.0,
    )
    .unwrap();
    // small angle: sin/cos nonlinearity below 1e-4 of the slope
    let a = 1f64.to_radians();
    let loads = s
        .solve_steady(
            &state,
            &UniformFlow(Vec3::new(a.cos(), 0.0, a.sin())),
            1e3 * ar,
        )
        .unwrap();
    let f = loads.total_force();
    let q_s = 0.5 * ar;
    let cl = (f.z * a.cos() - f.x * a.sin()) / q_s;
    let cd = (f.x * a.cos() + f.z * a.sin()) / q_s;
    (cl / a, cl * cl / (std::f64::consts::PI * ar * cd))
}

fn check(ar: f64, reference: f64, e_indicative: f64) {
    let (c1, e1) = slope(ar, 8, 48);
    let (c2, e2) = slope(ar, 16, 96);
    let (c, e) = (2.0 * c2 - c1, 2.0 * e2 - e1);
    println!(
        "AR {ar}: CL_alpha 8x48 {c1:.4}, 16x96 {c2:.4}, extrapolated {c:.4} (B2 {reference}); e {e1:.4} {e2:.4} -> {e:.4}"
    );
    assert!(
        (c / reference - 1.0).abs() < 0.005,
        "AR {ar}: {c:.4} vs {reference}"
    );
    // coarse grids overestimate the slope (B2 notes +1.5 % at AR 4, 8x48): the sequence must converge from above
    assert!(c1 > c2 && c2 > c, "AR {ar}: not converging from above");
    // span efficiency: B2's indicative Glauert-fit values (+-0.01 there); Kutta-Joukowski near-field induced
    // drag on these grids, extrapolated the same way, must land within 0.02 of them and below 1
    assert!(
        (e - e_indicative).abs() < 0.02 && e < 1.0,
        "AR {ar}: e = {e:.4}"
    );
}

#[test]
fn lift_slope_ar4() {
    check(4.0, 3.612, 0.99);
}

#[test]
fn lift_slope_ar8() {
    check(8.0, 4.586, 0.97);
}

#[test]
fn lift_slope_ar20() {
    check(20.0, 5.434, 0.90);
}
