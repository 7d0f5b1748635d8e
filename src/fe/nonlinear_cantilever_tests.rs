//! Verification of the corotational element on large-deflection cantilevers, with a minimal
//! Newton loop (dense, assembled by hand) that lives only in these tests.
//!
//! References (shared reference table, A1 and A3): the inextensible Euler-Bernoulli elastica under
//! a tip dead load `k = P L^2 / EI` (Mattiasson 1981) and the roll-up under a tip moment
//! (exact circle). EA is 1e7 EI / L^2 and shear is rigid, so the element is nearly inextensible;
//! the remaining differences are the discretisation of the curve by straight chords, which must
//! fall as `1/n^2` with the element count n.

use super::corotational::{CorotationalBeam, NodalState};
use super::frame::BeamElement;
use super::section::{BeamProperties, Material};
use crate::math::Vec3;
use crate::math::rotation::{quat_from_rotvec, rotvec_from_quat};
use crate::model::Section;
use nalgebra::{DMatrix, DVector};
use std::f64::consts::{FRAC_2_PI, PI};

const LENGTH: f64 = 2.0;
const EI: f64 = 3.0;

/// Straight cantilever along basic x, grid 0 clamped, `n` elements; element y along basic y.
fn cantilever(n: usize) -> Vec<CorotationalBeam> {
    let (e, i) = (3.0e8, 1.0e-8);
    let sec = Section {
        a: 1e7 * EI / (LENGTH * LENGTH) / e,
        i1: i,
        i2: i,
        i12: 0.0,
        j: 2.0 * i,
        nsm: 0.0,
    };
    let props = BeamProperties::uniform(
        sec,
        Material {
            e,
            g: 0.4 * e,
            rho: 0.0,
        },
    );
    let h = LENGTH / n as f64;
    (0..n)
        .map(|k| {
            let elem = BeamElement {
                xa: Vec3::new(k as f64 * h, 0.0, 0.0),
                xb: Vec3::new((k + 1) as f64 * h, 0.0, 0.0),
                v: Vec3::y(),
                wa: Vec3::zeros(),
                wb: Vec3::zeros(),
                props,
                pins: super::pins::PinFlags::NONE,
            };
            CorotationalBeam::from_element(&elem).unwrap()
        })
        .collect()
}

/// Newton-Raphson in `steps` equal load increments up to the dead tip load `tip_load`
/// (`[F, M]`, basic), returning the grid states after each increment.
fn solve(elements: &[CorotationalBeam], tip_load: [f64; 6], steps: usize) -> Vec<Vec<NodalState>> {
    let n_nodes = elements.len() + 1;
    let ndof = 6 * n_nodes;
    let free = ndof - 6;
    let mut states = vec![NodalState::reference(); n_nodes];
    let mut history = Vec::new();
    let load_scale = tip_load.iter().map(|v| v.abs()).fold(0.0, f64::max);
    for step in 1..=steps {
        let lambda = step as f64 / steps as f64;
        let mut converged = false;
        for _ in 0..30 {
            let mut k = DMatrix::<f64>::zeros(ndof, ndof);
            let mut r = DVector::<f64>::zeros(ndof);
            for (e, elem) in elements.iter().enumerate() {
                let resp = elem.evaluate(&states[e], &states[e + 1]).unwrap();
                let o = 6 * e;
                let mut kb = k.view_mut((o, o), (12, 12));
                kb += resp.tangent;
                let mut rb = r.rows_mut(o, 12);
                rb += resp.force;
            }
            for (d, f) in tip_load.iter().enumerate() {
                r[ndof - 6 + d] -= lambda * f;
            }
            let kf = k.view((6, 6), (free, free)).into_owned();
            let rf = r.rows(6, free).into_owned();
            let dx = kf.lu().solve(&(-&rf)).expect("singular tangent");
            for (node, s) in states.iter_mut().enumerate().skip(1) {
                let o = 6 * (node - 1);
                s.translation += dx.fixed_rows::<3>(o);
                s.rotation = quat_from_rotvec(&dx.fixed_rows::<3>(o + 3).into_owned()) * s.rotation;
            }
            // the residual's round-off floor is about EA * 1e-15 (EA = 1e7 EI / L^2)
            if rf.amax() < 1e-6 * load_scale && dx.amax() < 1e-10 * LENGTH {
                converged = true;
                break;
            }
        }
        assert!(converged, "Newton did not converge at load step {step}");
        history.push(states.clone());
    }
    history
}

/// Tip `(u/L, w/L, theta)` for a tip load in +z: shortening, deflection, rotation angle.
fn tip(states: &[NodalState]) -> (f64, f64, f64) {
    let s = states.last().unwrap();
    let u = -s.translation.x / LENGTH;
    let w = s.translation.z / LENGTH;
    (u, w, rotvec_from_quat(&s.rotation).norm())
}

#[test]
fn tip_dead_load_matches_the_elastica() {
    // A1: k -> (u/L, w/L, theta)
    let cases = [
        (1.0, [0.056433, 0.301721, 0.461352], 2),
        (10.0, [0.554996, 0.810609, 1.430286], 10),
    ];
    for (k, exact, steps) in cases {
        let mut errors = Vec::new();
        for n in [10, 20] {
            let p = k * EI / (LENGTH * LENGTH);
            let history = solve(&cantilever(n), [0.0, 0.0, p, 0.0, 0.0, 0.0], steps);
            let (u, w, th) = tip(history.last().unwrap());
            let err = [u - exact[0], w - exact[1], th - exact[2]];
            eprintln!(
                "elastica k = {k}, n = {n}: u/L {u:.6} w/L {w:.6} theta {th:.6}; errors {:.2e} {:.2e} {:.2e}",
                err[0], err[1], err[2]
            );
            errors.push(err.iter().map(|e| e.abs()).fold(0.0, f64::max));
        }
        // 20 elements within 1e-3 of the exact values (the table has 6 digits), and the error
        // falls like 1/n^2 (ratio near 4) when the mesh is refined from 10 to 20 elements
        assert!(errors[1] < 1e-3, "k = {k}: error {:e}", errors[1]);
        let ratio = errors[0] / errors[1];
        assert!(
            (3.0..5.0).contains(&ratio),
            "k = {k}: convergence ratio {ratio}"
        );
    }
}

#[test]
fn tip_moment_rolls_the_beam_up_into_a_circle() {
    // A3: tip moment M = lambda 2 pi EI / L about -y bends the beam towards +z
    let n = 20;
    let m_full = 2.0 * PI * EI / LENGTH;
    let steps = 20;
    let history = solve(&cantilever(n), [0.0, 0.0, 0.0, 0.0, -m_full, 0.0], steps);
    // exact tip: x/L = sin(2 pi lambda) / (2 pi lambda), z/L = (1 - cos(2 pi lambda)) / (2 pi lambda)
    for (lambda, x_exact, z_exact) in [
        (0.25, FRAC_2_PI, FRAC_2_PI),
        (0.5, 0.0, FRAC_2_PI),
        (1.0, 0.0, 0.0),
    ] {
        let states = &history[(lambda * steps as f64).round() as usize - 1];
        let s = states.last().unwrap();
        let x = (LENGTH + s.translation.x) / LENGTH;
        let z = s.translation.z / LENGTH;
        eprintln!(
            "roll-up lambda = {lambda}: x/L {x:.6} z/L {z:.6}; errors {:.2e} {:.2e}",
            x - x_exact,
            z - z_exact
        );
        // chords of a circle: the curvature error is (pi lambda / n)^2 / 6 relative
        assert!(
            (x - x_exact).abs() < 1e-3 && (z - z_exact).abs() < 1e-3,
            "lambda {lambda}"
        );
        // the discrete solution is exact: under a pure moment each element carries the constant
        // moment 2 EI th / l0 with end rotations -th, th about its chord, th = pi lambda / n, and
        // keeps its length, so every grid lies on the circle of radius l0 / (2 sin th) through
        // the root, and the tip has turned by exactly 2 pi lambda
        let th = PI * lambda / n as f64;
        let radius = LENGTH / n as f64 / (2.0 * th.sin());
        for (i, g) in states.iter().enumerate() {
            let pos = Vec3::new(i as f64 * LENGTH / n as f64, 0.0, 0.0) + g.translation;
            let dist = (pos - Vec3::new(0.0, 0.0, radius)).norm();
            assert!(
                (dist - radius).abs() < 1e-8 * radius,
                "grid {i} off the circle at lambda {lambda}"
            );
            let expect = quat_from_rotvec(&Vec3::new(0.0, -2.0 * th * i as f64, 0.0));
            assert!(
                expect.angle_to(&g.rotation) < 1e-8,
                "grid {i} rotation at lambda {lambda}"
            );
        }
    }
}
