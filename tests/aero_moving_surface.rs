//! The step API the flight simulator calls: surfaces given by moving corner positions and velocities.
//!
//! One physical motion, a finite wing (AR 8, 6 x 16 panels) pitching and plunging about its quarter-chord line, is
//! computed two ways:
//! (A) in the body frame: the lattice is fixed and the air carries the motion (`BodyFrameAir`, the path of the
//!     prescribed-motion cases; the influence matrix is factored once);
//! (B) in a frame translating with the mean flight: the air is a uniform stream and every step the corners are
//!     moved and given their velocities, as a deforming structure would give them (the influence matrix is
//!     re-assembled every step and solved by GMRES preconditioned with an older factorization, or re-factored).
//! The total force of (B), rotated into body axes, must equal that of (A). They differ only in where the newest
//! shed vortex sits in the first step (A: fixed to the body at the trailing edge; B: where the trailing edge was
//! one step earlier, O(h_dot dt)) and in the rotating frame's first-order wake convection in (A), so the
//! agreement is to a small fraction of the force amplitude (tolerance 0.1 % of the peak lift; measured 0.02 %).

use flexrom::aero::flow::{BodyFrameAir, RigidMotion};
use flexrom::aero::geometry::{Spacing, SurfaceSpec};
use flexrom::aero::{SolverSettings, SurfaceGrid, SurfaceState, UniformFlow, UvlmSolver};
use flexrom::math::Vec3;

#[test]
fn moving_corners_match_body_frame_motion() {
    let (u, chord, span) = (10.0, 1.0, 8.0);
    let spec = SurfaceSpec::rectangular("wing", chord, span, 6, 16, Spacing::Cosine);
    let body = spec.grid(0.0);
    let motion = RigidMotion {
        speed_m_s: u,
        alpha_rad: 3f64.to_radians(),
        pitch_amplitude_rad: 2f64.to_radians(),
        pitch_phase_rad: 0.7,
        plunge_amplitude_m: 0.05,
        omega_rad_s: 5.0, // k = omega b / U = 0.25
        axis_point_m: Vec3::new(0.25, 0.0, 0.0),
    };
    let dt = chord / 6.0 / u;
    let steps = 150;
    let settings = SolverSettings {
        max_wake_rows: 400,
        ..Default::default()
    };

    // (A) body frame
    let fixed = SurfaceState {
        surfaces: vec![body.clone()],
    };
    let air_a = BodyFrameAir {
        motion,
        gusts: Vec::new(),
    };
    let mut a = UvlmSolver::new(&fixed, settings.clone(), 0.0).unwrap();

    // (B) frame translating at -U along x_g with the pitch axis (no rotation): x' = X + U t e_x
    let moved = |t: f64| -> SurfaceState {
        let r = motion.rot_g_from_b(t);
        let (_, theta_dot) = motion.pitch(t);
        let (h, h_dot) = motion.plunge(t);
        let xa = motion.axis_point_m;
        let corners: Vec<Vec3> = body
            .corners
            .iter()
            .map(|x| xa + Vec3::new(0.0, 0.0, h) + r * (x - xa))
            .collect();
        let velocities: Vec<Vec3> = body
            .corners
            .iter()
            .map(|x| {
                Vec3::new(0.0, 0.0, h_dot) + Vec3::new(0.0, theta_dot, 0.0).cross(&(r * (x - xa)))
            })
            .collect();
        SurfaceState {
            surfaces: vec![SurfaceGrid {
                n_chord: body.n_chord,
                n_span: body.n_span,
                corners,
                velocities,
            }],
        }
    };
    let air_b = UniformFlow(Vec3::new(u, 0.0, 0.0));
    let mut b = UvlmSolver::new(&moved(0.0), settings, 0.0).unwrap();

    let q_s = 0.5 * 1.225 * u * u * chord * span;
    let (mut worst, mut peak) = (0.0_f64, 0.0_f64);
    for n in 1..=steps {
        let t = n as f64 * dt;
        let fa = a.step(&fixed, &air_a, dt).unwrap().total_force();
        let fb = b.step(&moved(t), &air_b, dt).unwrap().total_force();
        // B's force is in the translating (inertial-axes) frame: rotate into body axes
        let fb_body = motion.rot_g_from_b(t).transpose() * fb;
        peak = peak.max(fa.z.abs() / q_s);
        if n > 6 {
            worst = worst.max((fa - fb_body).norm() / q_s);
        }
        if n % 30 == 0 {
            println!(
                "t = {t:.3} s: body frame CZ {:.5}, moving corners CZ {:.5}, difference {:.2e}",
                fa.z / q_s,
                fb_body.z / q_s,
                (fa - fb_body).norm() / q_s
            );
        }
    }
    let stats = b.stats();
    println!(
        "worst force difference {worst:.2e} of q S (peak CZ {peak:.4}); moving corners: {} assemblies, {} factorizations, {} GMRES iterations in {} steps",
        stats.assemblies, stats.factorizations, stats.gmres_iterations, stats.steps
    );
    assert!(
        worst < 1e-3 * peak,
        "difference {worst:.3e} vs peak {peak:.3e}"
    );
    // the deforming path re-assembles every step but keeps using an old factorization as the GMRES
    // preconditioner (a 2 deg pitch and 0.05 chord plunge need about three iterations a step); the fixed one
    // factors once
    assert_eq!(stats.assemblies, steps);
    assert!(
        stats.factorizations <= 5,
        "{} factorizations",
        stats.factorizations
    );
    assert_eq!(a.stats().factorizations, 1);
}
