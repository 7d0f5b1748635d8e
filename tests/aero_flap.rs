//! A trailing-edge flap (`[surface.hinge] flap_chord_fraction`: the aft chordwise panel rows turn about the hinge
//! line; `aero::hinge_moment`): its lift and hinge-moment increments against thin-airfoil theory.
//!
//! Thin-airfoil theory of a flat plate of chord c with a flap of chord E c hinged at x_h = (1 - E) c
//! (x = c (1 - cos theta) / 2, cos theta_h = 2 E - 1), deflected by delta (trailing edge down): the Glauert
//! coefficients are A0 = alpha + delta (pi - theta_h) / pi, A_n = 2 delta sin(n theta_h) / (n pi), and their series
//! sums in closed form, sum A_n sin(n theta) = (delta / pi) ln|sin((theta + theta_h) / 2) / sin((theta - theta_h) / 2)|.
//! So the load l(x) = rho U gamma, gamma = 2 U (A0 (1 + cos theta) / sin theta + sum A_n sin(n theta)), is known
//! in closed form, its lift is c_l = 2 (pi - theta_h + sin theta_h) delta + 2 pi alpha, and its hinge moment
//! H = -int_{x_h}^{c} (x - x_h) l dx (positive in the deflection's sense: a load that pushes the trailing edge
//! up is negative) is integrated here numerically (the log singularity at the hinge graded out; the lift from the
//! same integration checks it against the closed form to 1e-10).
//!
//! Checks:
//! 1. a 2-D strip (one spanwise panel of 10^4 chords: the induced angle of its tip vortices is 1e-4 of the lift's),
//!    16 and 32 uniform chordwise panels, the flap a quarter of the chord: the lumped vortices see the flap's kink
//!    and the log-singular load at the hinge through the panels beside it, so the flap's lift and hinge moment
//!    converge like 1 / N (the error halves from 16 to 32 panels), and their extrapolation 2 s(32) - s(16) is
//!    within 0.2 % (lift) and 1 % (hinge moment) of theory; the flat plate's own hinge moment per alpha within
//!    0.5 % at 32 panels;
//! 2. a wing of aspect ratio 20 with a full-span flap: the flap's lift slope is the thin-airfoil flap
//!    effectiveness tau = c_l,delta / (2 pi) times the lattice's own 3-D lift slope CL_alpha (for a flap over the
//!    whole span the sections' zero-lift angle moves uniformly by -tau delta, so lifting-line theory gives
//!    CL_delta = tau CL_alpha exactly); within 1 %: the chordwise loading of a flap differs from that of an angle
//!    of attack, which the lattice's 3-D induction sees and lifting-line theory does not (seen +0.7 %, both
//!    extrapolated in the chordwise panels as above). Its hinge moment: the 2-D slopes with the section's
//!    effective angle of attack reduced by the induced angle, h_delta,3D = h_delta + h_alpha tau (CL_alpha /
//!    (2 pi) - 1) (strip theory with the 3-D lift slope), within 3 % (seen -1.0 %).

use flexrom::aero::geometry::{Hinge, Spacing, SurfaceSpec};
use flexrom::aero::hinge_moment::hinge_moment;
use flexrom::aero::{Lattice, SolverSettings, SurfaceState, UniformFlow, UvlmSolver};
use flexrom::math::Vec3;
use std::f64::consts::PI;

/// Flap chord fraction.
const E: f64 = 0.25;

/// Thin-airfoil (lift coefficient, hinge-moment coefficient H / (q c^2)) per unit span, for the flat plate
/// at `alpha` with the flap at `delta` [rad], by Gauss-Legendre on a graded mesh in theta.
fn thin_airfoil(alpha: f64, delta: f64) -> (f64, f64) {
    let th = (2.0 * E - 1.0).acos();
    let xh = 1.0 - E;
    let a0 = alpha + delta * (PI - th) / PI;
    // the load gamma / (2 U) times dx / dtheta = sin(theta) / 2, times 2: a0 (1 + cos) + (delta / pi) L sin
    let g = |t: f64| {
        let l = ((0.5 * (t + th)).sin() / (0.5 * (t - th)).sin()).abs().ln();
        a0 * (1.0 + t.cos()) + delta / PI * l * t.sin()
    };
    let x = |t: f64| 0.5 * (1.0 - t.cos());
    // 20-point Gauss-Legendre on [0, 1]
    let (nodes, weights) = gauss_legendre(20);
    // integrate f over [a, b] with the mesh graded towards `a` (theta - a = (b - a) s^3), in 400 cells
    let integrate = |f: &dyn Fn(f64) -> f64, a: f64, b: f64| {
        let cells = 400;
        let mut sum = 0.0;
        for k in 0..cells {
            let (s0, s1) = (k as f64 / cells as f64, (k + 1) as f64 / cells as f64);
            for (n, w) in nodes.iter().zip(&weights) {
                let s = s0 + (s1 - s0) * n;
                let t = a + (b - a) * s.powi(3);
                let dt = (b - a) * 3.0 * s * s * (s1 - s0);
                sum += w * f(t) * dt;
            }
        }
        sum
    };
    // lift: c_l = 2 int gamma / U dx = 2 int g dtheta, split at the hinge (graded towards it from both sides)
    let cl = 2.0 * (integrate(&|t| g(th - t), 0.0, th) + integrate(&g, th, PI));
    let ch = -2.0 * integrate(&|t| (x(t) - xh) * g(t), th, PI);
    (cl, ch)
}

/// Nodes and weights of n-point Gauss-Legendre on [0, 1] (Newton on the Legendre polynomial).
fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = Vec::with_capacity(n);
    let mut weights = Vec::with_capacity(n);
    for i in 0..n {
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                (p0, p1) = (p1, p2);
            }
            dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        nodes.push(0.5 * (1.0 - z));
        weights.push(1.0 / ((1.0 - z * z) * dp * dp));
    }
    (nodes, weights)
}

/// The lattice's (CL, H / (q c^2 b)) of a flat rectangular wing of chord 1 and span `span` (`ns` cosine-spaced
/// spanwise panels, `nc` uniform chordwise), its aft quarter a flap at `delta`, at `alpha` [rad].
fn lattice(span: f64, nc: usize, ns: usize, alpha: f64, delta: f64) -> (f64, f64) {
    let mut spec = SurfaceSpec::rectangular("wing", 1.0, span, nc, ns, Spacing::Cosine);
    let first_row = ((1.0 - E) * nc as f64).round() as usize;
    spec.hinge = Some(Hinge {
        a: Vec3::new(1.0 - E, -span, 0.0),
        b: Vec3::new(1.0 - E, span, 0.0),
        first_row,
    });
    let state = SurfaceState {
        surfaces: vec![spec.grid(delta)],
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
    let loads = s
        .solve_steady(
            &state,
            &UniformFlow(Vec3::new(alpha.cos(), 0.0, alpha.sin())),
            1e3 * span.min(1e3),
        )
        .unwrap();
    let lat = Lattice::new(&state).unwrap();
    let f = loads.total_force();
    let q_s = 0.5 * span;
    let cl = (f.z * alpha.cos() - f.x * alpha.sin()) / q_s;
    let h = hinge_moment(&spec, &lat, 0, &loads).unwrap() / q_s;
    (cl, h)
}

/// Per-radian slopes (CL_delta, h_delta, CL_alpha, h_alpha) of the lattice by differences at +-d.
fn slopes(span: f64, nc: usize, ns: usize) -> [f64; 4] {
    let d = 0.5f64.to_radians();
    let (clp, hp) = lattice(span, nc, ns, 0.0, d);
    let (clm, hm) = lattice(span, nc, ns, 0.0, -d);
    let (cap, hap) = lattice(span, nc, ns, d, 0.0);
    let (cam, ham) = lattice(span, nc, ns, -d, 0.0);
    [
        (clp - clm) / (2.0 * d),
        (hp - hm) / (2.0 * d),
        (cap - cam) / (2.0 * d),
        (hap - ham) / (2.0 * d),
    ]
}

#[test]
fn thin_airfoil_integration_reproduces_the_closed_form_lift() {
    let th = (2.0 * E - 1.0).acos();
    let (cl, _) = thin_airfoil(0.0, 1.0);
    let exact = 2.0 * (PI - th + th.sin());
    assert!((cl - exact).abs() < 1e-10, "{cl} against {exact}");
    let (cl, _) = thin_airfoil(1.0, 0.0);
    assert!((cl - 2.0 * PI).abs() < 1e-10, "{cl}");
}

/// The slopes at 16 and 32 chordwise panels and their first-order extrapolation 2 s(32) - s(16).
fn refined(span: f64, ns: usize) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let s16 = slopes(span, 16, ns);
    let s32 = slopes(span, 32, ns);
    let mut x = [0.0; 4];
    for k in 0..4 {
        x[k] = 2.0 * s32[k] - s16[k];
    }
    (s16, s32, x)
}

#[test]
fn flap_on_a_two_dimensional_strip_against_thin_airfoil_theory() {
    let (cl_d, h_d) = thin_airfoil(0.0, 1.0);
    let (_, h_a) = thin_airfoil(1.0, 0.0);
    let (s16, s32, x) = refined(1e4, 1);
    println!(
        "thin airfoil: cl_delta {cl_d:.5}, h_delta {h_d:.5}, h_alpha {h_a:.5}\n\
         lattice 16 [CL_delta, h_delta, CL_alpha, h_alpha]: {s16:.5?}\nlattice 32: {s32:.5?}\n\
         extrapolated: {x:.5?}"
    );
    // the flat plate's lift slope is the lumped-vortex method's exact 2 pi at any panel count (1e-3: the strip's
    // finite span)
    for s in [&s16, &s32] {
        assert!((s[2] / (2.0 * PI) - 1.0).abs() < 1e-3, "CL_alpha {}", s[2]);
    }
    // the flap's kink is not: its lift and hinge moment converge like 1 / N (seen: the error halves, -2.8 % and
    // -1.4 % in lift, +4.7 % and +2.5 % in hinge moment) ...
    for (k, exact) in [(0, cl_d), (1, h_d)] {
        let ratio = (s16[k] - exact) / (s32[k] - exact);
        assert!(
            (1.6..2.4).contains(&ratio),
            "slope {k}: error ratio {ratio}"
        );
    }
    // ... to thin-airfoil theory: the extrapolation within 0.2 % in lift (seen 0.04 %) and 1 % in hinge moment
    // (seen 0.27 %: what remains is of higher order, the panels beside the hinge's log-singular load)
    assert!((x[0] / cl_d - 1.0).abs() < 0.002, "CL_delta {}", x[0]);
    assert!((x[1] / h_d - 1.0).abs() < 0.01, "h_delta {}", x[1]);
    // the flat plate's own hinge moment (no kink) converges faster (seen +1.0 % and +0.25 %, the error falling
    // 3.9 times): 32 panels within 0.5 %
    assert!(
        (s32[3] - h_a).abs() < (s16[3] - h_a).abs() / 3.0,
        "h_alpha {s16:?} {s32:?}"
    );
    assert!((s32[3] / h_a - 1.0).abs() < 0.005, "h_alpha {}", s32[3]);
}

#[test]
fn full_span_flap_on_a_wing_of_aspect_ratio_20() {
    let (cl_d, h_d) = thin_airfoil(0.0, 1.0);
    let (_, h_a) = thin_airfoil(1.0, 0.0);
    let tau = cl_d / (2.0 * PI);
    let (s16, s32, x) = refined(20.0, 40);
    let expected_cl = tau * x[2];
    let expected_h = h_d + h_a * tau * (x[2] / (2.0 * PI) - 1.0);
    println!(
        "AR 20, 16 and 32 chordwise panels [CL_delta, h_delta, CL_alpha, h_alpha]: {s16:.5?}, {s32:.5?}; \
         extrapolated {x:.5?}: CL_delta against tau CL_alpha {expected_cl:.5}, h_delta against strip theory \
         {expected_h:.5}"
    );
    assert!((x[0] / expected_cl - 1.0).abs() < 0.01, "CL_delta {}", x[0]);
    assert!((x[1] / expected_h - 1.0).abs() < 0.03, "h_delta {}", x[1]);
}

/// The case file's flap (`bdf-examples/aero/flap_rect_ar20.toml`) runs through `flexrom aero`'s path: its lift and
/// hinge moment equal the lattice's own above (same grid, same deflection) to round-off, the steady CSV carries
/// the hinge moment, and a flap whose hinge is not a panel edge, or whose axis is off its hinge line, is refused
/// with the key.
#[test]
fn flap_case_file_and_its_refusals() {
    use flexrom::app::aero_case::AeroCase;
    use flexrom::app::aero_report::rows_csv;
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("bdf-examples/aero/flap_rect_ar20.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let dir = path.parent().unwrap();
    let case = AeroCase::from_toml(&text, dir, "flap").unwrap();
    let result = case.run(false).unwrap();
    let row = &result.rows[0];
    assert_eq!(row.alpha_deg, 0.0);
    let (cl, h) = lattice(20.0, 16, 40, 0.0, 2f64.to_radians());
    let q_s = 0.5 * 1.225 * 100.0 * 20.0;
    assert!((row.cl / cl - 1.0).abs() < 1e-9, "{} {cl}", row.cl);
    assert!((row.hinge_moment_nm[0] / (h * q_s) - 1.0).abs() < 1e-9);
    let csv = rows_csv(&result.rows, true, &["wing"]);
    assert!(csv.lines().next().unwrap().ends_with(",hinge_wing_Nm"));
    // refusals, by key
    let bad = text.replace("flap_chord_fraction = 0.25", "flap_chord_fraction = 0.3");
    let e = AeroCase::from_toml(&bad, dir, "flap")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("surface.wing.hinge.flap_chord_fraction")
            && e.contains("not a chordwise panel edge"),
        "{e}"
    );
    let bad = text.replace(
        "axis_a_m = [0.75, -10.0, 0.0]",
        "axis_a_m = [0.7, -10.0, 0.0]",
    );
    let e = AeroCase::from_toml(&bad, dir, "flap")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("surface.wing.hinge.axis_a_m") && e.contains("hinge line"),
        "{e}"
    );
}

/// The same flap from a Nastran deck: a CAERO1 of 16 x 40 boxes and an AESURF (hinge line the y axis of its CID1,
/// at x = 0.75 m) over its aft 4 chordwise rows over the whole span becomes a surface whose `[surface.hinge]` turns
/// those rows (`flap_chord_fraction` 0.25); at 2 deg its lift and hinge moment equal the TOML case's with the
/// same (uniform) spanwise panels to round-off. An AESURF over part of the span is no flap: the surface has no
/// hinge.
#[test]
fn aesurf_over_the_aft_rows_is_a_flap() {
    use flexrom::app::aero_case::{AeroCase, DeflectionSchedule};
    use flexrom::app::aero_case_deck::{DeckFlow, aero_case_from_deck};
    use flexrom::model::Model;
    use flexrom::model::aero_deck::AeroModel;
    let (nc, ns, eid) = (16usize, 40usize, 1001u32);
    let deck_text = |spans: std::ops::Range<usize>| {
        let ids: Vec<String> = spans
            .flat_map(|j| (12..nc).map(move |i| (eid as usize + i + nc * j).to_string()))
            .collect();
        let mut aelist = String::from("AELIST,10");
        for (n, id) in ids.iter().enumerate() {
            if n == 7 || (n > 7 && (n - 7) % 8 == 0) {
                aelist += ",+\n+";
            }
            aelist += ",";
            aelist += id;
        }
        format!(
            "CEND\nBEGIN BULK\nGRID,1,,0.0,0.0,0.0\nAERO,0,10.0,1.0,1.225\nAEROS,0,0,1.0,20.0,20.0\n\
             PAERO1,1000\nCAERO1,{eid},1000,,{ns},{nc},,,1,+\n+,0.0,-10.0,0.0,1.0,0.0,10.0,0.0,1.0\n\
             CORD2R,5,,0.75,0.0,0.0,0.75,0.0,1.0,+\n+,1.75,0.0,0.0\nAESURF,1,FLAP,5,10\n{aelist}\nENDDATA\n"
        )
    };
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("bdf-examples/aero");
    let flow = DeckFlow {
        speed_m_s: 10.0,
        density_kg_m3: 1.225,
        alpha_deg: 0.0,
    };
    let case_of = |text: &str| {
        let deck = flexrom::bdf::parse_str(text, "flap.bdf").unwrap();
        let model = Model::from_deck(&deck).unwrap();
        let aero = AeroModel::from_deck(&deck, &model).unwrap().unwrap();
        aero_case_from_deck(&aero, &flow, "flap", &dir).unwrap()
    };
    let mut deck_case = case_of(&deck_text(0..ns));
    let h = deck_case.geometry.surfaces[0]
        .hinge
        .expect("the AESURF's flap");
    assert_eq!(h.first_row, 12);
    deck_case.geometry.deflections[0] = Some(DeflectionSchedule::constant(2f64.to_radians()));
    let text = std::fs::read_to_string(dir.join("flap_rect_ar20.toml"))
        .unwrap()
        .replace("spacing_span = \"cosine\"", "spacing_span = \"uniform\"")
        .replace("alpha_sweep_deg = [0.0, 2.0]", "alpha_sweep_deg = [0.0]");
    let toml_case = AeroCase::from_toml(&text, &dir, "flap").unwrap();
    let (d, t) = (deck_case.run(false).unwrap(), toml_case.run(false).unwrap());
    let (d, t) = (&d.rows[0], &t.rows[0]);
    println!(
        "deck: CL {:.9}, hinge {:.9e} N m; TOML: CL {:.9}, hinge {:.9e} N m",
        d.cl, d.hinge_moment_nm[0], t.cl, t.hinge_moment_nm[0]
    );
    assert!(t.hinge_moment_nm[0] < 0.0);
    assert!((d.cl / t.cl - 1.0).abs() < 1e-12);
    assert!((d.hinge_moment_nm[0] / t.hinge_moment_nm[0] - 1.0).abs() < 1e-12);
    // the AESURF over half the span only: not laid into the lattice
    let half = case_of(&deck_text(0..ns / 2));
    assert!(half.geometry.surfaces[0].hinge.is_none());
}
