//! The free-flying flexible body (src/flight): inertia of the reduced-order model's mass points coupled with its
//! rigid-body motion, no mean axes. Fixture: bdf-examples/cantilever.bdf (2 m aluminium strip, flap EI = 350 N m^2)
//! with a 2 kg "fuselage" CONM2 with inertia at the root (the clamp and body origin) and a 0.3 kg "pod" CONM2 with
//! inertia, offset 0.05 m below the tip, so the rotary-inertia terms and the rotating offsets take part.
//! The ROM keeps the four lowest clamped modes (flap 1-3 and in-plane 1).
//!
//! Checks:
//! 1. the rigid block of M(0) carries the model's mass and CG (from the deck's mass properties);
//! 2. the linearized free-flight vibration (M(0), K = diag(0, omega_p^2)) gives the free-free frequencies of the
//!    full finite-element model (same deck, no SPC, lumped mass as the ROM's mass points): Rayleigh-Ritz on the
//!    rigid modes plus clamped modes, so each ROM frequency must lie above the FE one and close to it - a
//!    wrong rigid-elastic coupling term would miss by far more (the clamped first flap mode is at 40 % of the
//!    free-free one);
//! 3. without gravity or aerodynamics, a spinning, translating, large-amplitude vibrating body keeps its energy and
//!    linear and angular momentum in `g` to integrator accuracy: the drift shrinks like dt^4 (fourth-order
//!    Runge-Kutta) when the step is halved, so it is integration error, not a modelling leak.
//!
//! Tolerances are the figures the README quotes (flight dynamics) with a margin of 2 to 5:
//! * first elastic free-free mode: the README's 0.95919 Hz against 0.95918 Hz (X-HALE) is a relative excess of at
//!   most 2.1e-5 in its five digits; bound 5e-5 (this deck: 1.2e-5). The second (in-plane) mode, for which the
//!   README quotes nothing, is held to the 0.22 % it reaches here with a margin of about 2: 0.5 %.
//! * drifts at dt = 1e-4: the README's energy 4.7e-9 and momenta 1e-8, each with a margin of 2: energy 1e-8,
//!   linear and angular momentum 2e-8 (this deck: 3.6e-9, 5.2e-9, 1.1e-8).

use flexrom::fe::assembly::assemble;
use flexrom::fe::beam::MassKind;
use flexrom::fe::modes::lowest_modes;
use flexrom::fe::structure::{Structure, StructureOptions};
use flexrom::flight::{FlightState, FreeFlexibleBody};
use flexrom::math::{UnitQuaternion, Vec3};
use flexrom::model::Model;
use flexrom::rom::model::ReducedModel;

mod rom_common;

const MODES: usize = 4;

fn model() -> Model {
    rom_common::cantilever_with_masses()
}

fn rom(model: &Model) -> ReducedModel {
    rom_common::cantilever_with_masses_rom(model, MODES)
}

#[test]
fn rigid_block_and_free_free_frequencies() {
    let model = model();
    let rom = rom(&model);
    let body = FreeFlexibleBody::new(&rom);
    let n = body.inertia().dofs();
    let terms = body.inertia().terms(&vec![0.0; n], &[0.0; MODES]);
    let mp = model.mass_properties();
    let mass = terms.mass[(0, 0)];
    assert!(
        (mass / mp.total_kg - 1.0).abs() < 1e-12,
        "mass {mass} vs {}",
        mp.total_kg
    );
    // M_V,Omega = -m skew(cg): entry (1, 3) = m cg_z ... (0, 4) = m cg_z, (0, 5) = -m cg_y, (1, 5) = m cg_x
    let cg = Vec3::new(terms.mass[(1, 5)], -terms.mass[(0, 5)], terms.mass[(0, 4)]) / mass;
    for i in 0..3 {
        assert!(
            (cg[i] - mp.cg_m[i]).abs() < 1e-12,
            "cg {cg:?} vs {:?}",
            mp.cg_m
        );
    }

    // linearized free flight against the full FE model's free-free modes (lumped mass, like the mass points)
    let f_rom = body.free_vibration_frequencies_hz().unwrap();
    let s = Structure::new(
        &model,
        StructureOptions {
            spc_set: None,
            mass: MassKind::Lumped,
        },
    )
    .unwrap();
    let sys = assemble(&s).unwrap();
    let fe = lowest_modes(&sys.stiffness, &sys.mass, 9).unwrap();
    let f_fe = fe.frequencies_hz();
    println!(
        "clamped modes [Hz]: {:?}",
        rom.modes.iter().map(|m| m.frequency_hz).collect::<Vec<_>>()
    );
    println!("ROM free flight [Hz]: {:?}", &f_rom);
    println!("FE free-free [Hz]:    {:?}", &f_fe);
    for i in 0..6 {
        assert!(
            f_rom[i] < 1e-6 && f_fe[i] < 1e-3,
            "rigid mode {i}: {} / {}",
            f_rom[i],
            f_fe[i]
        );
    }
    // first flap and first in-plane free-free modes: Ritz upper bounds, within 5e-5 and 0.5 % (see the top)
    for (i, bound) in [(6, 5e-5), (7, 5e-3)] {
        let e = f_rom[i] / f_fe[i] - 1.0;
        println!(
            "elastic mode {}: ROM {:.4} Hz, FE {:.4} Hz ({:+.3} %, {e:+.2e}, bound {bound:.0e})",
            i - 5,
            f_rom[i],
            f_fe[i],
            100.0 * e
        );
        assert!(
            e > -1e-6 && e < bound,
            "mode {}: {:+.3} %",
            i - 5,
            100.0 * e
        );
    }
}

fn drift(body: &FreeFlexibleBody, s0: &FlightState, dt: f64, t_end: f64) -> (f64, f64, f64) {
    let i0 = body.invariants(s0).unwrap();
    let e0 = i0.kinetic_j + i0.strain_j;
    let mut s = s0.clone();
    let steps = (t_end / dt).round() as usize;
    let (mut de, mut dl, mut dh) = (0.0_f64, 0.0_f64, 0.0_f64);
    for _ in 0..steps {
        s = body.step_rk4(&s, dt, &[]).unwrap();
        let i = body.invariants(&s).unwrap();
        de = de.max(((i.kinetic_j + i.strain_j) - e0).abs() / e0);
        dl = dl.max((i.momentum_g - i0.momentum_g).norm() / i0.momentum_g.norm());
        dh = dh.max(
            (i.angular_momentum_g - i0.angular_momentum_g).norm() / i0.angular_momentum_g.norm(),
        );
    }
    let last = body.invariants(&s).unwrap();
    println!(
        "dt = {dt}: q = {:?}, strain energy share {:.2}; drifts: energy {de:.2e}, momentum {dl:.2e}, angular momentum {dh:.2e}",
        s.q.iter().map(|v| format!("{v:.3}")).collect::<Vec<_>>(),
        last.strain_j / (last.kinetic_j + last.strain_j)
    );
    (de, dl, dh)
}

#[test]
fn free_body_conserves_energy_and_momenta() {
    let model = model();
    let rom = rom(&model);
    let mut body = FreeFlexibleBody::new(&rom);
    body.gravity_g = Vec3::zeros();
    let mut s0 = FlightState::at_rest(MODES);
    s0.position_g = Vec3::new(3.0, -1.0, 2.0);
    s0.rot_g_from_b = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.5);
    s0.velocity_b = Vec3::new(4.0, -1.0, 0.5);
    s0.omega_b = Vec3::new(0.8, -1.2, 1.5);
    // a large first flap amplitude (about 15 % of the length at the tip) and some motion in the others
    s0.q = vec![0.25, 0.02, -0.01, 0.005];
    s0.qdot = vec![0.0, 0.3, 0.5, -0.2];
    let (e1, l1, h1) = drift(&body, &s0, 2e-4, 0.3);
    let (e2, l2, h2) = drift(&body, &s0, 1e-4, 0.3);
    // the README's figures with a margin of 2 (see the top)
    for (name, a, b, bound) in [
        ("energy", e1, e2, 1e-8),
        ("momentum", l1, l2, 2e-8),
        ("angular momentum", h1, h2, 2e-8),
    ] {
        assert!(b < bound, "{name} drift {b:.2e} (bound {bound:.0e})");
        // fourth order: halving dt divides the drift by about 16 (at least 8 here, or it is at rounding level)
        assert!(
            a / b > 8.0 || b < 1e-12,
            "{name}: drift {a:.2e} -> {b:.2e} when halving dt"
        );
    }
}

/// Uniform gravity on a free body deforms nothing: every point falls with g. From rest at a tilted attitude the
/// body origin must follow P0 + g t^2 / 2 while q, qdot and Omega stay at rounding level.
#[test]
fn free_fall_in_uniform_gravity() {
    let model = model();
    let rom = rom(&model);
    let body = FreeFlexibleBody::new(&rom);
    let mut s = FlightState::at_rest(MODES);
    // a state of another model's size is an error, not a panic
    assert!(
        body.step_rk4(&FlightState::at_rest(MODES + 1), 1e-3, &[])
            .is_err()
    );
    s.rot_g_from_b = UnitQuaternion::from_euler_angles(0.4, 0.3, -0.7);
    let p0 = s.position_g;
    let dt = 1e-3;
    for _ in 0..200 {
        s = body.step_rk4(&s, dt, &[]).unwrap();
    }
    let t = s.t_s;
    let expected = p0 + 0.5 * body.gravity_g * t * t;
    let err = (s.position_g - expected).norm();
    let qmax =
        s.q.iter()
            .chain(&s.qdot)
            .fold(0.0_f64, |a, v| a.max(v.abs()));
    println!(
        "t = {t:.3} s: position error {err:.2e} m, |q|,|qdot| <= {qmax:.2e}, |Omega| = {:.2e}",
        s.omega_b.norm()
    );
    assert!(err < 1e-10, "position error {err:.2e} m");
    assert!(qmax < 1e-10 && s.omega_b.norm() < 1e-10);
}

/// Coupling points on rigid bars (leading- and trailing-edge points beside every grid, 0.1 m off the beam axis):
/// their Jacobian is the derivative of their position (central differences, 1e-6), a point on a grid carries the
/// ROM's own generalized force of a nodal force there, and the generalized force of point forces is
/// [sum f, sum x x f, (dx/dq)^T f] with the modal part doing the virtual work of the forces.
#[test]
fn coupling_points_follow_the_structure_and_conserve_work() {
    use flexrom::flight::CouplingPoints;
    use flexrom::rom::model::RomLoad;
    let model = model();
    let rom = rom(&model);
    let mut pts = Vec::new();
    for g in &rom.grids {
        pts.push(Vec3::new(g.x[0], -0.1, 0.02));
        pts.push(Vec3::new(g.x[0], 0.1, -0.01));
    }
    let tip = rom.grids.iter().position(|g| g.id == 21).unwrap();
    pts.push(Vec3::new(
        rom.grids[tip].x[0],
        rom.grids[tip].x[1],
        rom.grids[tip].x[2],
    ));
    let (cp, grids) = CouplingPoints::attach_to_nearest(&rom, &pts, &[]).unwrap();
    // bad attachments are errors, not panics
    assert!(CouplingPoints::attach(&rom, &pts[..1], &[rom.grids.len()]).is_err());
    assert!(CouplingPoints::attach(&rom, &pts[..2], &[0]).is_err());
    assert_eq!(grids.last(), Some(&tip));
    let q = vec![0.2, -0.03, 0.02, 0.01];
    let qdot = vec![0.5, 0.1, -0.2, 0.3];
    let s = cp.state(&q, &qdot);
    let h = 1e-6;
    let mut worst = 0.0_f64;
    for p in 0..MODES {
        let (mut qp, mut qm) = (q.clone(), q.clone());
        qp[p] += h;
        qm[p] -= h;
        let (sp, sm) = (cp.state(&qp, &qdot), cp.state(&qm, &qdot));
        for k in 0..cp.len() {
            let fd = (sp.position[k] - sm.position[k]) / (2.0 * h);
            for i in 0..3 {
                worst = worst.max((fd[i] - s.jacobian[k][i * MODES + p]).abs());
            }
        }
    }
    println!("Jacobian vs central differences: {worst:.2e} m");
    assert!(worst < 1e-6, "{worst:.2e}");
    // elastic velocity = J qdot, by a difference along qdot
    let e = 1e-6;
    let qe: Vec<f64> = q.iter().zip(&qdot).map(|(a, b)| a + e * b).collect();
    let se = cp.state(&qe, &qdot);
    for k in 0..cp.len() {
        let fd = (se.position[k] - s.position[k]) / e;
        assert!((fd - s.elastic_velocity[k]).norm() < 1e-5, "point {k}");
    }
    // forces: rigid-body parts and the ROM's own projection of a nodal force at the tip grid
    let f: Vec<Vec3> = (0..cp.len())
        .map(|k| {
            if k + 1 == cp.len() {
                Vec3::new(1.0, -2.0, 30.0)
            } else {
                Vec3::zeros()
            }
        })
        .collect();
    let gf = cp.generalized_force(&s, &f);
    let tip_force = f[cp.len() - 1];
    let x_tip = s.position[cp.len() - 1];
    for i in 0..3 {
        assert!((gf[i] - tip_force[i]).abs() < 1e-12);
        assert!((gf[3 + i] - x_tip.cross(&tip_force)[i]).abs() < 1e-12);
    }
    let load = RomLoad {
        nodal: vec![(tip, tip_force, Vec3::zeros())],
        gravity: Vec3::zeros(),
    };
    let (qf, _) = rom.generalized_force(&rom.prepare_load(&load), &q);
    for p in 0..MODES {
        assert!(
            (gf[6 + p] - qf[p]).abs() < 1e-9 * (1.0 + qf[p].abs()),
            "mode {p}: {} vs {}",
            gf[6 + p],
            qf[p]
        );
    }
}

/// The field rows' value, Jacobian and Jacobian rate (the one evaluation the inertia and the coupling points use)
/// agree with the whole field and its central differences: value to rounding, Jacobian and rate to the
/// truncation of a difference step of 1e-5 of the fitted range (relative error ~1e-9; bound 1e-6).
#[test]
fn field_rows_match_the_field_and_its_differences() {
    use flexrom::flight::field_rows::FieldRows;
    let model = model();
    let rom = rom(&model);
    let rows: Vec<usize> = (0..rom.rows()).step_by(5).collect();
    let fr = FieldRows::new(&rom, &rows);
    let scale = &rom.fit.q_scale;
    let q: Vec<f64> = (0..MODES)
        .map(|p| 0.4 * scale[p] * (1.0 - 0.3 * p as f64))
        .collect();
    let qd: Vec<f64> = (0..MODES)
        .map(|p| 0.7 * scale[p] * (0.5 - 0.2 * p as f64))
        .collect();
    let f = fr.evaluate(&q, &qd);
    let u = rom.displacement(&q);
    let umax = u.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    for (i, &r) in rows.iter().enumerate() {
        assert!((f.value[i] - u[r]).abs() <= 1e-12 * umax, "value row {r}");
    }
    let at = |x: &[f64]| rom.displacement(x);
    for p in 0..MODES {
        let h = 1e-5 * scale[p];
        let mut qp = q.clone();
        let mut qm = q.clone();
        qp[p] += h;
        qm[p] -= h;
        let (up, um) = (at(&qp), at(&qm));
        let jmax = (0..rows.len()).fold(0.0f64, |a, i| a.max(f.jacobian[(i, p)].abs()));
        for (i, &r) in rows.iter().enumerate() {
            let fd = (up[r] - um[r]) / (2.0 * h);
            assert!(
                (f.jacobian[(i, p)] - fd).abs() <= 1e-6 * jmax,
                "jacobian row {r} mode {p}"
            );
        }
    }
    // rate: d/ds of J(q + s qd) qd at s = 0
    let eps = 1e-5;
    let shifted = |s: f64| {
        let x: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + s * b).collect();
        let g = fr.evaluate(&x, &qd);
        (0..rows.len())
            .map(|i| (0..MODES).map(|p| g.jacobian[(i, p)] * qd[p]).sum::<f64>())
            .collect::<Vec<f64>>()
    };
    let (jp, jm) = (shifted(eps), shifted(-eps));
    let rmax = f.jacobian_rate.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    assert!(rmax > 0.0, "the field is nonlinear, so its Jacobian moves");
    for i in 0..rows.len() {
        let fd = (jp[i] - jm[i]) / (2.0 * eps);
        assert!(
            (f.jacobian_rate[i] - fd).abs() <= 1e-6 * rmax,
            "rate row {}",
            rows[i]
        );
    }
}
