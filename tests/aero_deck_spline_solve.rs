//! The Patil wing's deck (`bdf-examples/aero_deck/patil_wing_aero.bdf`: a CAERO1 of 12 x 12 boxes and a SPLINE2
//! over its 33 grids) solved clamped at 25 m/s and 2 deg with the lattice carried through the SPLINE2
//! (`aero_deck/patil_static_deck_spline.toml`, `coupling = "spline"`) against the same case on rigid bars
//! (`aero_deck/patil_static_deck.toml`).
//!
//! Checks:
//! 1. tip deflection, tip twist and lift of the two couplings agree. Both turn the corners' arms with the grids'
//!    rotations (the spline in its rotation-aware form, `flight::coupling`); they differ in how a corner between
//!    two grids follows them: the spline interpolates the two neighbours' motions linearly, the bar carries the
//!    nearest grid's translation, rotation and twist up to 0.17 m along the span. At the rigid-bar solution's
//!    structural state the two lattices differ by 1.65e-3 m at most (0.06 % of the 2.72 m tip deflection, the
//!    heave between grids) and in chord incidence by the twist rate over that distance (up to 2.8e-4 rad near the
//!    root, alternating in sign from one corner line to the next), and their lift by 0.027 % (measured with the
//!    lattice solved on both at that state). The solved difference is that load change fed back through the
//!    elastic response (measured 0.062 % in lift, 2.3 times the fixed-state change); the bounds, 0.3 % in tip
//!    deflection and lift, allow a feedback of 10. The twist answers the chordwise load distribution, which the
//!    bar's local incidence error (10 % of the local twist near the root) moves: bound 1 % of the tip twist;
//! 2. the rotation-aware map is G to first order: at q = 0 the corners' Jacobian along a virtual dq equals the
//!    spline's dense G times the ROM field's Jacobian to 1e-12 of its size (the same products, summed in another
//!    order); and the coupling conserves work: at the spline solution, the corner forces' work on the corners'
//!    motion along dq, computed independently as Richardson-extrapolated central differences (h = 1e-3) of the
//!    carried corner positions, equals Q . dq of the lattice's generalized force to 1e-10 of the sum of the
//!    work's magnitudes (the extrapolation's h^4 error, 1.1e-8 at h = 1e-2, is 1e-12 at h = 1e-3, and the
//!    rounding of the differences, ~1e-16 x 16 m / h, is of the same order);
//! 3. a rigid structure: with the ROM's stiffness times 1e6 both couplings fly the undeformed lattice up to
//!    deflections of ~1e-6 of the flexible ones, and their lattices differ by ~1e-6 of the 1.65e-3 m corner
//!    difference: the corner forces agree to 1e-6 of the largest corner force and the lift to 1e-6 relative;
//! 4. the time loop: from each coupling's static solution (with the wake of the time step), the wing disturbed
//!    in its modal rates (`patil_flutter.toml`'s disturbance) for 0.15 s: the tip's excursion from its static
//!    deflection is the same through both couplings to 1 % of the largest excursion. The dynamic loads of the
//!    disturbance differ as the static ones do, by the corners' shape between grids (0.027 % of the lift at a
//!    fixed state, 0.06 % in tip deflection once solved); their feedback on a response of a few periods of the
//!    torsion mode stays within the static case's amplification of 10 (measured: 0.056 %; 0.15 % over 0.4 s).
//! 5. the full-order structure (`--structure full`): the same static case on the deck's corotational structure
//!    through the spline and through the rigid bars agrees as the ROM's couplings do (the couplings differ by the
//!    same corner shapes between grids): the bounds of check 1. Its riding is work-conjugate: at a state of
//!    large random rotations, the nodal loads of random corner forces do the corner forces' work along random
//!    increments, the corners' motion taken by central differences of the increment (step 1e-5: the O(h^2)
//!    remainder ~1e-10 and rounding ~1e-16 x 16 m / h ~ 2e-10 of the work): bound 1e-8 of the sum of the work's
//!    magnitudes; and a rigid motion of the structure moves every corner rigidly to 1e-12 of the 16 m span.
//! 6. the full-order riding's corner velocities (the full-order flight's lattice): at a state of large random
//!    rotations moving with random grid velocities and angular velocities (1 m/s, 1 rad/s), and turning about a
//!    hinge added along the quarter chord at 1.5 rad/s, the velocities of the spline-carried and of the
//!    bar-carried corners equal the central differences of their positions along that motion (step 1e-5: the
//!    O(h^2) remainder ~1e-10 and rounding ~1e-16 x 16 m / h ~ 2e-10 of the ~2 m/s velocities): bound 1e-8 of
//!    the largest corner velocity.
//! 7. the full-order flight (`app::full_flight_run`) of each coupling from its full-order static solution
//!    through a 1-cos gust (1 m/s over 4 m), 0.15 s: the tip's excursion from its static deflection is the same
//!    through both to 1 % of the largest excursion, the bound of check 4 (measured: 0.34 % of the 1.46 cm rise;
//!    with the spline corners moving only with their hinge, as at rest, 19 %).
//!
//! Bad input is refused by name: a spline grid the ROM does not hold (the spline card), a CAERO1 whose corners
//! no spline covers (the CAERO1), `coupling = "spline"` without the deck's lattice (the key).

use flexrom::aero::flow::{Gust, GustProfile, SpanwiseShape};
use flexrom::aero::geometry::Hinge;
use flexrom::aeroelastic::full_order::RidingLattice;
use flexrom::app::aero_case_deck::{panel_splines, read_deck_aero};
use flexrom::app::aeroelastic_case::{AeroelasticCase, CouplingKind, TimeCase, chordwise_panel_m};
use flexrom::app::aeroelastic_run::{clamped, time_run};
use flexrom::app::full_flight_run::full_time_run;
use flexrom::app::full_order_run::{
    clamped_setup, clamped_structure, full_clamped_path, full_order_aircraft, full_tips, load_model,
};
use flexrom::dynamics::DynamicsOptions;
use flexrom::flight::field_rows::FieldRows;
use flexrom::math::Vec3;
use flexrom::rom::model::ReducedModel;
use flexrom::statics::State;
use std::path::PathBuf;

mod rom_common;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn case(name: &str) -> AeroelasticCase {
    AeroelasticCase::from_file(&root().join("bdf-examples/aero_deck").join(name), None).unwrap()
}

/// The ROM with its stiffness (modal frequencies squared, cubic and energy terms) times `factor`.
fn stiffened(rom: &ReducedModel, factor: f64) -> ReducedModel {
    let mut r = rom.clone();
    for md in &mut r.modes {
        md.omega2 *= factor;
    }
    r.stiffness.data.iter_mut().for_each(|v| *v *= factor);
    r.energy.iter_mut().for_each(|v| *v *= factor);
    r
}

struct Answer {
    /// Tip deflection [m], tip twist [rad] (rotation about y at grid 33), lift [N] (the clamp's vertical force).
    tip: [f64; 3],
    q: Vec<f64>,
    /// Corner forces of the real corners [N], `b`.
    corner_force: Vec<Vec3>,
    /// The lattice's generalized force on the modal coordinates of `corner_force`.
    q_force: Vec<f64>,
}

fn solve(case: &AeroelasticCase, rom: &ReducedModel) -> Answer {
    let ac = case.aircraft(rom).unwrap();
    let (sol, _) = clamped(case, &ac, &flexrom::progress::Silent).unwrap();
    let q = sol.point.state.q.clone();
    let u = rom.displacement(&q);
    let g = rom.grids.iter().position(|g| g.id == 33).unwrap();
    let n = ac.surfaces.real_corners();
    let all = &sol.point.loads.corner_force;
    let gf = ac.surfaces.generalized_force(&sol.point.lattice, all);
    Answer {
        tip: [u[6 * g + 2], u[6 * g + 4], sol.root_force_b.z],
        q,
        corner_force: all[..n].to_vec(),
        q_force: gf[6..].to_vec(),
    }
}

#[test]
fn spline_coupling_agrees_with_the_rigid_bars_and_conserves_work() {
    let rom = rom_common::patil_wing();
    let rigid = case("patil_static_deck.toml");
    let spline = case("patil_static_deck_spline.toml");
    assert_eq!(rigid.coupling, CouplingKind::Rigid);
    assert_eq!(spline.coupling, CouplingKind::Spline);
    assert_eq!(spline.splines.len(), 1);
    let a = solve(&rigid, &rom);
    let b = solve(&spline, &rom);
    let names = ["tip deflection [m]", "tip twist [rad]", "lift [N]"];
    for k in 0..3 {
        let d = (b.tip[k] - a.tip[k]).abs();
        let rel = d / a.tip[k].abs();
        println!(
            "{}: rigid bars {:.9e}, spline {:.9e}, difference {d:.3e} ({:.4} %)",
            names[k],
            a.tip[k],
            b.tip[k],
            100.0 * rel
        );
        let bound = if k == 1 {
            0.01 * a.tip[k].abs()
        } else {
            0.003 * a.tip[k].abs()
        };
        assert!(d <= bound, "{}: {} vs {}", names[k], b.tip[k], a.tip[k]);
    }

    // The rotation-aware map is G to first order: at q = 0 the corners' Jacobian is G times the field's.
    let (aero, model) =
        read_deck_aero(&[root().join("bdf-examples/aero_deck/patil_wing_aero.bdf")]).unwrap();
    let ps = &panel_splines(&aero, &model).unwrap()[0];
    let rows: Vec<usize> = ps
        .grids
        .iter()
        .flat_map(|&gi| {
            let id = model.grids[gi].id.0;
            let r = rom.grids.iter().position(|g| g.id == id).unwrap();
            6 * r..6 * r + 6
        })
        .collect();
    let m = rom.m();
    let dq: Vec<f64> = (0..m)
        .map(|p| 0.3 + 0.17 * p as f64 * (-1f64).powi(p as i32))
        .collect();
    let ac = spline.aircraft(&rom).unwrap();
    let zero = vec![0.0; m];
    let field = FieldRows::new(&rom, &rows).evaluate(&zero, &zero);
    let dus: Vec<f64> = (0..rows.len())
        .map(|r| (0..m).map(|p| field.jacobian[(r, p)] * dq[p]).sum())
        .collect();
    let linear = ps.g.displacements(&dus);
    let at_rest = ac.surfaces.state(&zero, &zero, &[], &[]).coupled;
    let n = linear.len();
    let (mut worst, mut size) = (0.0f64, 0.0f64);
    for (c, want) in linear.iter().enumerate() {
        let jac = &at_rest.jacobian[c];
        let got = Vec3::from_fn(|i, _| (0..m).map(|p| jac[i * m + p] * dq[p]).sum());
        worst = worst.max((got - want).norm());
        size = size.max(want.norm());
    }
    println!(
        "at q = 0: corner Jacobian against G: {:.2e} of {size:.3e} m",
        worst / size
    );
    assert!(worst <= 1e-12 * size, "{worst}");

    // Work conservation at the spline solution: the corner forces' work on the corners' motion along dq
    // (Richardson-extrapolated central differences of the carried positions) against Q . dq.
    let position = |t: f64| {
        let q: Vec<f64> = b.q.iter().zip(&dq).map(|(q, d)| q + t * d).collect();
        ac.surfaces.state(&q, &zero, &[], &[]).coupled.position
    };
    let central = |h: f64| {
        let (p, mneg) = (position(h), position(-h));
        p.iter()
            .zip(&mneg)
            .map(|(a, b)| (a - b) / (2.0 * h))
            .collect::<Vec<Vec3>>()
    };
    let h = 1e-3;
    let (d1, d2) = (central(h), central(h / 2.0));
    let dx: Vec<Vec3> = d1
        .iter()
        .zip(&d2)
        .map(|(a, b)| (4.0 * b - a) / 3.0)
        .collect();
    assert_eq!(dx.len(), n);
    assert_eq!(dx.len(), b.corner_force.len());
    let (mut work, mut scale) = (0.0, 0.0);
    for (f, d) in b.corner_force.iter().zip(&dx) {
        work += f.dot(d);
        scale += (f[0] * d[0]).abs() + (f[1] * d[1]).abs() + (f[2] * d[2]).abs();
    }
    let q_dq: f64 = b.q_force.iter().zip(&dq).map(|(a, b)| a * b).sum();
    let err = (work - q_dq).abs() / scale;
    println!(
        "virtual work: corners {work:.12e} J, Q . dq {q_dq:.12e} J, difference {err:.2e} of {scale:.3e} J"
    );
    assert!(err <= 1e-10, "{err}");
}

#[test]
fn spline_and_bars_carry_the_same_loads_on_a_rigid_structure() {
    let rom = stiffened(&rom_common::patil_wing(), 1e6);
    let a = solve(&case("patil_static_deck.toml"), &rom);
    let b = solve(&case("patil_static_deck_spline.toml"), &rom);
    let fmax = a.corner_force.iter().map(|f| f.norm()).fold(0.0, f64::max);
    let worst = a
        .corner_force
        .iter()
        .zip(&b.corner_force)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, f64::max);
    let lift = (b.tip[2] - a.tip[2]).abs() / a.tip[2].abs();
    println!(
        "stiffened 1e6: tip {:.3e} m (rigid bars) {:.3e} m (spline); corner forces differ by {:.2e} of the largest \
         ({fmax:.3e} N), lift by {lift:.2e}",
        a.tip[0],
        b.tip[0],
        worst / fmax
    );
    assert!(worst <= 1e-6 * fmax, "{worst}");
    assert!(lift <= 1e-6, "{lift}");
}

/// The tip deflection [m] history of `case` disturbed in its modal rates from its static solution for 0.15 s.
fn disturbed_tip(mut case: AeroelasticCase, rom: &ReducedModel) -> Vec<f64> {
    let dt = chordwise_panel_m(&case.aero) / case.speed_m_s;
    case.time = Some(TimeCase {
        duration_s: 0.15,
        dt_s: dt,
        max_subiterations: 20,
        tolerance: 1e-8,
        initial_q: vec![],
        initial_qdot: vec![0.02, 0.02, 0.02, 0.0, 0.02],
        output_every: 1,
        vtk_every: 0,
        range_factor: 10.0,
        dt_given: true,
        accept_unconverged: false,
    });
    let ac = case.aircraft(rom).unwrap();
    let (sol, solver) = clamped(&case, &ac, &flexrom::progress::Silent).unwrap();
    let rec = time_run(&case, &ac, solver, sol.point, &flexrom::progress::Silent).unwrap();
    assert!(rec.stopped.is_none(), "{:?}", rec.stopped);
    rec.rows.iter().map(|r| r.tip_m[0]).collect()
}

#[test]
fn spline_and_bars_fly_the_same_disturbed_wing() {
    let rom = rom_common::patil_wing();
    let a = disturbed_tip(case("patil_static_deck.toml"), &rom);
    let b = disturbed_tip(case("patil_static_deck_spline.toml"), &rom);
    assert_eq!(a.len(), b.len());
    let excursion = a.iter().map(|t| (t - a[0]).abs()).fold(0.0, f64::max);
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| ((x - a[0]) - (y - b[0])).abs())
        .fold(0.0, f64::max);
    println!(
        "{} steps: static tip {:.9} m (rigid bars) {:.9} m (spline); excursion {excursion:.4e} m, the couplings' \
         excursions differ by {worst:.3e} m ({:.3} %)",
        a.len() - 1,
        a[0],
        b[0],
        100.0 * worst / excursion
    );
    assert!(
        excursion > 1e-4,
        "the disturbance moves the tip: {excursion}"
    );
    assert!(worst <= 0.01 * excursion, "{worst} of {excursion}");
}

fn write(dir: &std::path::Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn bad_spline_input_is_refused_by_name() {
    let dir = std::env::temp_dir().join(format!("flexrom-spline-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let deck =
        std::fs::read_to_string(root().join("bdf-examples/aero_deck/patil_wing_aero.bdf")).unwrap();
    let deck = deck.replace(
        "INCLUDE '../flight/patil_wing.bdf'",
        &format!(
            "INCLUDE '{}'",
            root().join("bdf-examples/flight/patil_wing.bdf").display()
        ),
    );
    let case_text = |bdf: &str, extra: &str| {
        format!(
            "title = \"t\"\nrom = \"r.rom.json\"\n{extra}\ndeck = [\"{bdf}\"]\ncoupling = \"spline\"\n\
             [flight]\nspeed_m_s = 25.0\ndensity_kg_m3 = 0.0889\ngravity = false\nclamped = true\n\
             alpha_deg = 2.0\n"
        )
    };
    // the spline covers only the inboard boxes: the outboard corners follow nothing
    write(
        &dir,
        "part.bdf",
        &deck.replace("    1001    1144      10", "    1001    1072      10"),
    );
    let c = write(&dir, "part.toml", &case_text("part.bdf", "aero = \"deck\""));
    let e = AeroelasticCase::from_file(&c, None)
        .unwrap_err()
        .to_string();
    println!("{e}");
    assert!(e.contains("CAERO1 1001") && e.contains("no spline"), "{e}");
    // coupling = "spline" with a lattice of an aero case file
    let c = write(
        &dir,
        "toml.toml",
        &case_text(
            "x.bdf",
            &format!(
                "aero = \"{}\"",
                root().join("bdf-examples/aero/patil_wing.toml").display()
            ),
        ),
    );
    let e = AeroelasticCase::from_file(&c, None)
        .unwrap_err()
        .to_string();
    println!("{e}");
    assert!(
        e.contains("coupling") && e.contains("aero = \"deck\""),
        "{e}"
    );
    // a spline grid the structure does not hold: a structure of grids 1..32 (no tip grid)
    let case = case("patil_static_deck_spline.toml");
    let e = case
        .carried_surfaces(|id| (id < 33).then(|| id as usize - 1), "ROM")
        .map(|_| ())
        .unwrap_err()
        .to_string();
    println!("{e}");
    assert!(e.contains("grid 33") && e.contains("SPLINE2 2001"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn full_order_structure_rides_the_splines_as_the_rom() {
    let deck = root().join("bdf-examples/aero_deck/patil_wing_aero.bdf");
    let mut answers = Vec::new();
    for name in ["patil_static_deck.toml", "patil_static_deck_spline.toml"] {
        let case = case(name);
        let model = load_model(&case, std::slice::from_ref(&deck)).unwrap();
        let s = clamped_structure(&case, &model, 1).unwrap();
        let ac = full_order_aircraft(&case, &s, 5).unwrap();
        let (_, sol) =
            full_clamped_path(&ac, clamped_setup(&case, &s), &flexrom::progress::Silent).unwrap();
        let tip = full_tips(&case, &s, &sol.state);
        let t = tip.iter().find(|t| t.grid == 33).unwrap();
        answers.push([t.deflection_m, t.twist_deg.to_radians(), sol.root_force_b.z]);
    }
    let (a, b) = (answers[0], answers[1]);
    let names = ["tip deflection [m]", "tip twist [rad]", "lift [N]"];
    for k in 0..3 {
        let d = (b[k] - a[k]).abs();
        println!(
            "full order, {}: rigid bars {:.9e}, spline {:.9e}, difference {d:.3e} ({:.4} %)",
            names[k],
            a[k],
            b[k],
            100.0 * d / a[k].abs()
        );
        let bound = if k == 1 { 0.01 } else { 0.003 } * a[k].abs();
        assert!(d <= bound, "{}: {} vs {}", names[k], b[k], a[k]);
    }
}

#[test]
fn full_order_spline_riding_is_work_conjugate_and_moves_rigidly() {
    let case = case("patil_static_deck_spline.toml");
    let deck = root().join("bdf-examples/aero_deck/patil_wing_aero.bdf");
    let model = load_model(&case, &[deck]).unwrap();
    let s = clamped_structure(&case, &model, 1).unwrap();
    let ac = full_order_aircraft(&case, &s, 3).unwrap();
    let n = s.n_free();
    let mut seed = 11u64;
    let mut rand = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let mut state = State::reference(&s);
    let big: Vec<f64> = (0..n).map(|_| 0.3 * rand()).collect();
    state.apply_increment(&s, &big, 16.0);
    let ls = ac.lattice.state(&state, &[]);
    let nc: usize = ls.surfaces.surfaces.iter().map(|g| g.corners.len()).sum();
    let real = ls.surfaces.surfaces[0].corners.len();
    let f: Vec<Vec3> = (0..nc).map(|_| Vec3::new(rand(), rand(), rand())).collect();
    let nodal = ac.lattice.nodal_loads(&s, &state, &ls, &f);
    for trial in 0..3 {
        let v: Vec<f64> = (0..n).map(|_| rand()).collect();
        let w_nodal: f64 = nodal.iter().zip(&v).map(|(a, b)| a * b).sum();
        let h = 1e-5;
        let moved = |sign: f64| {
            let mut m = state.clone();
            let dx: Vec<f64> = v.iter().map(|a| sign * h * a).collect();
            m.apply_increment(&s, &dx, 16.0);
            ac.lattice.state(&m, &[]).surfaces.surfaces[0]
                .corners
                .clone()
        };
        let (plus, minus) = (moved(1.0), moved(-1.0));
        let (mut w_corner, mut scale) = (0.0, 0.0);
        for k in 0..real {
            let dx = (plus[k] - minus[k]) / (2.0 * h);
            w_corner += f[k].dot(&dx);
            scale += (f[k][0] * dx[0]).abs() + (f[k][1] * dx[1]).abs() + (f[k][2] * dx[2]).abs();
        }
        let rel = (w_nodal - w_corner).abs() / scale;
        println!(
            "trial {trial}: corner work {w_corner:.12e}, nodal work {w_nodal:.12e}, relative {rel:.2e}"
        );
        assert!(rel < 1e-8, "{rel}");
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
    let worst = l0.surfaces.surfaces[0]
        .corners
        .iter()
        .zip(&l1.surfaces.surfaces[0].corners)
        .map(|(x0, x1)| (rot * x0 + t - x1).norm())
        .fold(0.0, f64::max);
    println!("rigid motion: largest corner error {worst:.2e} m on a 16 m wing");
    assert!(worst < 1e-12 * 16.0, "{worst}");
}

#[test]
fn full_order_riding_corner_velocities_are_the_time_derivative_of_the_corners() {
    let case = case("patil_static_deck_spline.toml");
    let deck = root().join("bdf-examples/aero_deck/patil_wing_aero.bdf");
    let model = load_model(&case, &[deck]).unwrap();
    let s = clamped_structure(&case, &model, 1).unwrap();
    let spline = full_order_aircraft(&case, &s, 3).unwrap().lattice;
    // the same surfaces on rigid bars (each corner on its nearest spline grid), and both turned about a hinge
    // along the quarter chord: the hinge's corner velocity through the spline's rotation terms and the bars
    let bars_case = self::case("patil_static_deck.toml");
    let bars = full_order_aircraft(&bars_case, &s, 3).unwrap().lattice;
    let hinged = |l: &RidingLattice| {
        let mut surfaces = l.surfaces().to_vec();
        for c in &mut surfaces {
            let le = &c.spec.leading_edge;
            let (a, b) = (le[0], le[le.len() - 1]);
            c.spec.hinge = Some(Hinge {
                a: a + Vec3::new(0.25, 0.0, 0.0),
                b: b + Vec3::new(0.25, 0.0, 0.0),
                first_row: 0,
            });
        }
        RidingLattice::new(&s, surfaces, l.symmetry_plane()).unwrap()
    };
    let lattices = [
        ("spline", spline.clone()),
        ("rigid bars", bars.clone()),
        ("spline, hinged", hinged(&spline)),
        ("rigid bars, hinged", hinged(&bars)),
    ];
    let mut seed = 5u64;
    let mut rand = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    // a state of large rotations, random grid velocities [m/s] and spatial angular velocities [rad/s]
    let mut state = State::reference(&s);
    let big: Vec<f64> = (0..s.n_free()).map(|_| 0.3 * rand()).collect();
    state.apply_increment(&s, &big, 16.0);
    let vel: Vec<[Vec3; 2]> = (0..model.grids.len())
        .map(|_| {
            [
                Vec3::new(rand(), rand(), rand()),
                Vec3::new(rand(), rand(), rand()),
            ]
        })
        .collect();
    let (delta, rate) = (0.2, 1.5);
    // the state moved along that motion for a time t: u + t v, exp(t omega) R; the hinge at delta + t rate
    let at = |t: f64| {
        let mut m = state.clone();
        for (n, [v, w]) in m.nodes.iter_mut().zip(&vel) {
            n.translation += t * v;
            n.rotation = nalgebra::UnitQuaternion::from_scaled_axis(t * w) * n.rotation;
        }
        m
    };
    let h = 1e-5;
    let (plus, minus) = (at(h), at(-h));
    for (name, l) in &lattices {
        let moving = l.moving_state(&state, Some(&vel), &[delta], &[rate]);
        let xp = l.state(&plus, &[delta + h * rate]);
        let xm = l.state(&minus, &[delta - h * rate]);
        let (mut worst, mut scale) = (0.0f64, 0.0f64);
        for ((g, p), m) in moving
            .surfaces
            .surfaces
            .iter()
            .zip(&xp.surfaces.surfaces)
            .zip(&xm.surfaces.surfaces)
        {
            for ((v, a), b) in g.velocities.iter().zip(&p.corners).zip(&m.corners) {
                let fd = (a - b) / (2.0 * h);
                worst = worst.max((v - fd).norm());
                scale = scale.max(v.norm());
            }
        }
        println!(
            "{name}: largest corner velocity {scale:.4e} m/s, largest difference from the central \
             difference {worst:.2e} m/s ({:.2e} relative)",
            worst / scale
        );
        assert!(worst <= 1e-8 * scale, "{name}: {worst} against {scale}");
    }
}

#[test]
fn full_order_flight_through_the_splines_follows_the_rigid_bars() {
    // the deck case through a 1-cos gust (1 m/s over 4 m), 0.15 s from each coupling's full-order static solution
    let deck = root().join("bdf-examples/aero_deck/patil_wing_aero.bdf");
    let mut tips = Vec::new();
    for name in ["patil_static_deck.toml", "patil_static_deck_spline.toml"] {
        let mut c = case(name);
        let model = load_model(&c, std::slice::from_ref(&deck)).unwrap();
        c.time = Some(TimeCase {
            duration_s: 0.15,
            dt_s: chordwise_panel_m(&c.aero) / c.speed_m_s,
            max_subiterations: 20,
            tolerance: 1e-8,
            initial_q: vec![],
            initial_qdot: vec![],
            output_every: 1,
            vtk_every: 0,
            range_factor: 10.0,
            dt_given: true,
            accept_unconverged: false,
        });
        c.gusts = vec![Gust {
            profile: GustProfile::OneMinusCosine,
            amplitude_m_s: 1.0,
            length_m: 4.0,
            front_x_m: -1.0,
            direction: Vec3::z(),
            spanwise: SpanwiseShape::Uniform,
            semi_span_m: 16.0,
        }];
        let (rec, _) = full_time_run(
            &c,
            &model,
            1,
            5,
            None,
            DynamicsOptions::default(),
            &flexrom::progress::Silent,
        )
        .unwrap();
        assert!(rec.stopped.is_none(), "{name}: {:?}", rec.stopped);
        let t: Vec<f64> = rec.rows.iter().map(|r| r.tip_m[0]).collect();
        tips.push(t);
    }
    let (a, b) = (&tips[0], &tips[1]);
    assert_eq!(a.len(), b.len());
    let excursion = |t: &[f64]| t.iter().map(|x| (x - t[0]).abs()).fold(0.0, f64::max);
    let largest = excursion(a).max(excursion(b));
    let worst = a
        .iter()
        .zip(b)
        .map(|(x, y)| ((x - a[0]) - (y - b[0])).abs())
        .fold(0.0, f64::max);
    println!(
        "full-order flight: tip excursion {:.6e} m (rigid bars) {:.6e} m (spline), largest difference {worst:.3e} m \
         ({:.3} % of the largest)",
        excursion(a),
        excursion(b),
        100.0 * worst / largest
    );
    assert!(largest > 0.0);
    assert!(worst <= 0.01 * largest, "{worst} against {largest}");
}
