//! Tip moment roll-up (reference table A3, exact circle) with dead and follower moments, and
//! the cantilever under a follower tip force against the elastica integrated here (the method
//! of the reference appendix: phi'' = -k cos(phi) from the tip).

mod statics_common;

use flexrom::math::Vec3;
use flexrom::math::rotation::rotvec_from_quat;
use flexrom::statics::{LoadBehaviour, SolverOptions, solve};
use statics_common::*;
use std::f64::consts::PI;

#[test]
fn tip_moment_rolls_up_to_the_full_circle() {
    // A3: lambda = M L / (2 pi EI) -> (x_tip/L, z_tip/L); tip rotation 2 pi lambda. The values are the
    // reference's printed digits (at lambda = 0.25 they are 2/pi, rounded as printed).
    #[allow(clippy::approx_constant)]
    let table = [
        (0.05, 0.983632, 0.155792),
        (0.10, 0.935489, 0.303959),
        (0.125, 0.900316, 0.372923),
        (0.20, 0.756827, 0.549867),
        (0.25, 0.636620, 0.636620),
        (0.30, 0.504551, 0.694455),
        (0.40, 0.233872, 0.719785),
        (0.50, 0.000000, 0.636620),
        (0.60, -0.155915, 0.479857),
        (0.70, -0.216236, 0.297624),
        (0.75, -0.212207, 0.212207),
        (0.80, -0.189207, 0.137467),
        (0.90, -0.103943, 0.033773),
        (1.00, 0.0, 0.0),
    ];
    // The corotational element puts every grid exactly on a circle (each element carries the
    // constant moment with equal and opposite end rotations about its chord): the discrete
    // circle has radius l0 / (2 sin(pi lambda / n)) instead of L / (2 pi lambda), a relative
    // curvature error (pi lambda / n)^2 / 6 = 6.6e-4 at lambda = 1 with n = 50 elements. So the
    // tip is compared with 50 elements to 1e-3 L (0.1 % of the length; relative errors are
    // meaningless at the zero crossings), and every grid is checked to lie on the discrete circle
    // to 1e-8 of its radius.
    let n = 50;
    let m = model(&cantilever_deck(n, ""));
    let s = structure(&m);
    let tip = idx(&m, n as u32 + 1);
    for behaviour in [LoadBehaviour::Dead, LoadBehaviour::Follower] {
        for &(lambda, x_exact, z_exact) in &table {
            let moment = lambda * 2.0 * PI * EI / LENGTH;
            let load = point_load(
                &m,
                n as u32 + 1,
                Vec3::zeros(),
                Vec3::new(0.0, -moment, 0.0),
            );
            let steps = (lambda * 20.0).ceil() as usize;
            let sol = solve(
                &s,
                &load,
                &SolverOptions {
                    steps,
                    behaviour,
                    ..Default::default()
                },
            )
            .unwrap_or_else(|e| panic!("lambda {lambda}: {e}"));
            let t = sol.translations[tip];
            let (x, z) = ((LENGTH + t.x) / LENGTH, t.z / LENGTH);
            // total tip rotation about -y: the quaternion keeps any angle; compare the rotation
            let expect =
                flexrom::math::rotation::quat_from_rotvec(&Vec3::new(0.0, -2.0 * PI * lambda, 0.0));
            let rot_err = sol.rotations[tip].angle_to(&expect);
            let iterations: usize = sol.steps.iter().map(|s| s.iterations).sum();
            eprintln!(
                "{behaviour:?} lambda {lambda:>5}: x/L {x:+.6} ({:+.1e}) z/L {z:+.6} ({:+.1e}) rotation error {rot_err:.1e}; {} increments, {iterations} iterations",
                x - x_exact,
                z - z_exact,
                sol.steps.len()
            );
            assert!(
                (x - x_exact).abs() < 1e-3 && (z - z_exact).abs() < 1e-3,
                "lambda {lambda}"
            );
            assert!(
                rot_err < 1e-8,
                "tip rotation at lambda {lambda}: {rot_err:e}"
            );
            let th = PI * lambda / n as f64;
            let radius = LENGTH / n as f64 / (2.0 * th.sin());
            for (g, grid) in m.grids.iter().enumerate() {
                let pos = grid.x + sol.translations[g];
                let off = ((pos - Vec3::new(0.0, 0.0, radius)).norm() - radius).abs();
                assert!(
                    off < 1e-8 * radius,
                    "grid {} off the circle by {off:e} at lambda {lambda}",
                    grid.id.0
                );
            }
        }
    }
}

/// Follower tip force perpendicular to the tip: phi'' = -k cos(phi), phi(1) = phi'(1) = 0,
/// theta_tip = -phi(0), theta = phi + theta_tip, x' = cos(theta), w' = sin(theta) (s = 0..1).
/// RK4 in two passes (phi from the tip, then positions from the root), 20,000 steps: error
/// ~h^4 = 1e-17.
fn follower_elastica(k: f64) -> (f64, f64, f64) {
    let steps = 20_000;
    let h = 1.0 / steps as f64;
    // pass 1: phi from s = 1 down to s = 0, storing phi at every node
    let f = |y: [f64; 2]| [y[1], -k * y[0].cos()];
    let mut y = [0.0, 0.0];
    let mut phi = vec![0.0; steps + 1];
    let mut half = vec![0.0; steps]; // phi at the midpoints (RK4 of the half step)
    phi[steps] = 0.0;
    for i in (0..steps).rev() {
        let hh = -h;
        let k1 = f(y);
        let k2 = f([y[0] + 0.5 * hh * k1[0], y[1] + 0.5 * hh * k1[1]]);
        let k3 = f([y[0] + 0.5 * hh * k2[0], y[1] + 0.5 * hh * k2[1]]);
        let k4 = f([y[0] + hh * k3[0], y[1] + hh * k3[1]]);
        // midpoint value by the Hermite cubic of the step
        let y_next = [
            y[0] + hh / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
            y[1] + hh / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
        ];
        half[i] = 0.5 * (y[0] + y_next[0]) + hh / 8.0 * (y[1] - y_next[1]);
        y = y_next;
        phi[i] = y[0];
    }
    let theta_tip = -phi[0];
    // pass 2: x and w by Simpson on each step
    let (mut x, mut w) = (0.0, 0.0);
    for i in 0..steps {
        let (a, b, c) = (
            phi[i] + theta_tip,
            half[i] + theta_tip,
            phi[i + 1] + theta_tip,
        );
        x += h / 6.0 * (a.cos() + 4.0 * b.cos() + c.cos());
        w += h / 6.0 * (a.sin() + 4.0 * b.sin() + c.sin());
    }
    (1.0 - x, w, theta_tip)
}

#[test]
fn follower_tip_force_matches_the_follower_elastica() {
    // the integrator against the dead-load elastica is not available, so check it on the small
    // load limit first: w/L -> k/3, theta -> k/2 (same as dead to first order)
    let (_, w, th) = follower_elastica(1e-4);
    assert!((w / 1e-4 - 1.0 / 3.0).abs() < 1e-4 && (th / 1e-4 - 0.5).abs() < 1e-4);
    // The chord discretisation error falls as 1/n^2 (ratio 4 from 20 to 40 elements, checked):
    // up to 1e-3 relative with 20 elements at k = 5 (the follower load bends the beam beyond
    // 120 degrees), 2.5e-4 with 40, which is compared to 0.1 %.
    let mut errors: Vec<f64> = Vec::new();
    for n in [20usize, 40] {
        let m = model(&cantilever_deck(n, ""));
        let s = structure(&m);
        let tip = idx(&m, n as u32 + 1);
        for k in [1.0, 3.0, 5.0] {
            let (u_e, w_e, th_e) = follower_elastica(k);
            let p = k * EI / (LENGTH * LENGTH);
            let load = point_load(&m, n as u32 + 1, Vec3::new(0.0, 0.0, p), Vec3::zeros());
            let sol = solve(
                &s,
                &load,
                &SolverOptions {
                    steps: 10,
                    behaviour: LoadBehaviour::Follower,
                    ..Default::default()
                },
            )
            .expect("converges");
            let t = sol.translations[tip];
            let got = [
                -t.x / LENGTH,
                t.z / LENGTH,
                rotvec_from_quat(&sol.rotations[tip]).norm(),
            ];
            for (name, (g, e)) in ["u/L", "w/L", "theta"]
                .iter()
                .zip(got.iter().zip([u_e, w_e, th_e]))
            {
                let rel = (g - e) / e;
                eprintln!(
                    "follower n = {n} k = {k}: {name:>5} = {g:.6} (elastica {e:.6}), relative {rel:+.2e}"
                );
                if n == 40 {
                    assert!(rel.abs() < 1e-3, "follower k = {k}: {name}");
                }
                errors.push(rel);
            }
        }
    }
    // per (k, quantity): error with 20 elements over the error with 40
    for i in 0..9 {
        let ratio = errors[i] / errors[i + 9];
        assert!(
            (3.0..5.0).contains(&ratio),
            "mesh convergence ratio {ratio} (entry {i})"
        );
    }
}
