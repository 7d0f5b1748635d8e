//! X-HALE rigid geometry at 16 m/s, rho = 1.22161 (bdf-examples/aero/xhale_steady.toml): CL vs angle of attack
//! and the trim-lift check of the X-HALE data notes (sec. 5.2) (weight 10.862 kg x g = 106.5 N, so
//! CL_trim = 106.5 / (q S) ~ 0.57 at about 0.5 deg body angle with a 3-D slope near 5.5 /rad). The case reads
//! the EMX-07 camber line and polars from bdf-examples/aero/xhale/.

use flexrom::app::aero_case::AeroCase;
use std::path::PathBuf;

#[test]
fn xhale_lift_curve_and_trim_lift() {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("bdf-examples/aero/xhale_steady.toml");
    let case = AeroCase::from_file(&p).unwrap();
    let rows = case.run(false).unwrap().rows;
    for r in &rows {
        println!(
            "alpha {:5.2} deg: CL {:.4}, CDi {:.5}, CDv {:.5}, CM {:.4}, e {:.3}",
            r.alpha_deg, r.cl, r.cd_induced, r.cd_viscous, r.cm, r.span_efficiency
        );
    }
    // lift slope of the whole aircraft from the two ends of the sweep
    let (a, b) = (rows.first().unwrap(), rows.last().unwrap());
    let slope = (b.cl - a.cl) / (b.alpha_deg - a.alpha_deg).to_radians();
    // trim: interpolate the angle where the lift equals the weight
    let q = 0.5 * case.flow.density_kg_m3 * case.flow.motion.speed_m_s.powi(2);
    let weight = 10.862 * 9.80665;
    let cl_trim = weight / (q * case.reference.area_m2);
    let k = rows
        .windows(2)
        .position(|w| w[0].cl <= cl_trim && w[1].cl >= cl_trim)
        .expect("trim CL inside the sweep");
    let (r0, r1) = (&rows[k], &rows[k + 1]);
    let alpha_trim =
        r0.alpha_deg + (cl_trim - r0.cl) / (r1.cl - r0.cl) * (r1.alpha_deg - r0.alpha_deg);
    println!("CL_alpha {slope:.3} /rad, CL_trim {cl_trim:.4}, alpha_trim {alpha_trim:.3} deg");
    // plausibility, not a reference: AR 15 wing (lifting line ~5.5 /rad) plus about 18 % more lifting area in the
    // tails; 5 deg incidence and EMX-07 camber put the trim angle near 0.5 deg (README sec. 5.2 estimate)
    assert!((5.0..7.0).contains(&slope), "slope {slope}");
    assert!((-0.5..1.5).contains(&alpha_trim), "alpha_trim {alpha_trim}");
    assert!((cl_trim - 0.57).abs() < 0.01);
    for r in rows.iter().filter(|r| r.alpha_deg >= 0.0) {
        assert!(
            r.span_efficiency > 0.75 && r.span_efficiency < 1.0,
            "e = {}",
            r.span_efficiency
        );
        assert!(
            r.cd_viscous > 0.01 && r.cd_viscous < 0.03,
            "profile drag {}",
            r.cd_viscous
        );
    }
}
