//! Steady flat rectangular wings, AR 4, 8, 20: lift slope against the converged vortex-lattice values of
//! `../shared/reference/README.md`, table B2 (copied here: 3.612, 4.586, 5.434 per rad, first-order Richardson
//! extrapolation of 16x96 and 24x144 horseshoe grids). Same extrapolation here from 8x48 and 16x96 ring grids
//! (uniform chordwise, cosine spanwise): CL* = 2 CL(16x96) - CL(8x48). Tolerance 0.5 %; the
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

/// Mirror symmetry: two half wings meeting at the centreline, each with a kink, 10 deg dihedral outboard, an
/// incidence offset and cosine spacing (the X-HALE layout), must carry mirror-image loads, steady and unsteady,
/// to 1e-6 relative: what is left is rounding noise d ~ 1e-16 m on the shared root edge, seen through the core
/// radius as v ~ Gamma d / (2 pi rc^2) (about 3e-8 here). With a 1e-9 m core radius the same noise broke the
/// symmetry by 2 %.
#[test]
fn mirrored_half_wings_carry_mirrored_loads() {
    let d = 10f64.to_radians();
    let half = |s: f64| {
        let le = [
            Vec3::new(-0.05, 0.0, 0.005),
            Vec3::new(-0.05, 1.0, 0.005),
            Vec3::new(-0.05, 1.0 + d.cos(), d.sin()),
        ];
        let te = [
            Vec3::new(0.15, 0.0, -0.012),
            Vec3::new(0.15, 1.0, -0.012),
            Vec3::new(0.15, 1.0 + d.cos(), d.sin() - 0.012),
        ];
        let m = |v: &Vec3| Vec3::new(v.x, s * v.y, v.z);
        let (mut le, mut te): (Vec<Vec3>, Vec<Vec3>) =
            (le.iter().map(m).collect(), te.iter().map(m).collect());
        if s < 0.0 {
            le.reverse();
            te.reverse();
        }
        SurfaceSpec {
            name: "half".into(),
            leading_edge: le,
            trailing_edge: te,
            panels_span: vec![8, 8],
            panels_chord: 4,
            spacing_span: Spacing::Cosine,
            spacing_chord: Spacing::Cosine,
            camber: None,
            hinge: None,
        }
    };
    let state = SurfaceState {
        surfaces: vec![half(1.0).grid(0.0), half(-1.0).grid(0.0)],
    };
    let a = 3f64.to_radians();
    let air = UniformFlow(Vec3::new(10.0 * a.cos(), 0.0, 10.0 * a.sin()));
    let mut s = UvlmSolver::new(&state, SolverSettings::default(), 0.0).unwrap();
    let split = |l: &flexrom::aero::PanelLoads| {
        let n = l.force.len() / 2;
        (
            l.force[..n].iter().sum::<Vec3>(),
            l.force[n..].iter().sum::<Vec3>(),
        )
    };
    let (r, l) = split(&s.solve_steady(&state, &air, 1e3).unwrap());
    assert!(
        (r.z - l.z).abs() < 1e-6 * r.z && (r.y + l.y).abs() < 1e-6 * r.z,
        "steady {r:?} {l:?}"
    );
    let mut last = None;
    for _ in 0..20 {
        last = Some(s.step(&state, &air, 0.005).unwrap());
    }
    let (r, l) = split(&last.unwrap());
    assert!(
        (r.z - l.z).abs() < 1e-6 * r.z && (r.y + l.y).abs() < 1e-6 * r.z,
        "unsteady {r:?} {l:?}"
    );
}
