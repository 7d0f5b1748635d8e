//! `flexrom run --full-reference`: each maneuver flown again on the deck's full-order corotational structure
//! (into `OUT/<name>_full/`), and the ROM flight compared with it (`app::flight_compare`, the comparison's
//! files beside the full-order flight), summed up in a table of `summary.md`.

use crate::app::flight_compare::{FlightComparison, compare_histories, write_comparison};
use std::fmt::Write as _;
use std::path::Path;

/// One maneuver, the ROM flight against the full-order one.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ReferenceRow {
    /// The maneuver (its case file's name).
    pub name: String,
    /// Peak tip deflection [m] (either tip, body z) of the ROM and of the full-order flight, and the ROM's
    /// difference [%].
    pub rom_peak_tip_m: f64,
    pub full_peak_tip_m: f64,
    pub peak_tip_difference_percent: f64,
    /// The largest difference of a tip's deflection over the flight [m], and against the full order's largest
    /// excursion from trim.
    pub tip_max_difference_m: f64,
    pub tip_difference_over_excursion: f64,
    /// The largest difference of the tips' twist [deg].
    pub tip_twist_max_difference_deg: f64,
    /// The largest differences of pitch theta and angle of attack [deg].
    pub pitch_max_difference_deg: f64,
    pub alpha_max_difference_deg: f64,
    /// The largest difference of the lift coefficient.
    pub cl_max_difference: f64,
}

/// The largest of `f` over the comparison's columns named in `cols`.
fn worst(
    c: &FlightComparison,
    cols: &[&str],
    f: impl Fn(&crate::app::flight_compare::ColumnComparison) -> f64,
) -> f64 {
    cols.iter()
        .filter_map(|n| c.column(n))
        .map(f)
        .fold(0.0, f64::max)
}

/// Compare the ROM flight `OUT/<name>/` of each maneuver with its full-order flight `OUT/<name>_full/`, write
/// the comparison (`compare.json`, `compare.md`, `compare.svg/.png`) into the full-order folder, and return
/// the summary's rows.
pub fn compare_with_full(out: &Path, names: &[String]) -> anyhow::Result<Vec<ReferenceRow>> {
    let tips = ["right_tip_z_m", "left_tip_z_m"];
    let mut rows = Vec::new();
    for name in names {
        let (rom, full) = (out.join(name), out.join(format!("{name}_full")));
        let c = compare_histories(
            &rom.join("history.csv"),
            &full.join("history.csv"),
            ["ROM", "full order"],
        )?;
        write_comparison(&full, &c)?;
        let rom_peak = worst(&c, &tips, |x| x.a_range[1]);
        let full_peak = worst(&c, &tips, |x| x.b_range[1]);
        rows.push(ReferenceRow {
            name: name.clone(),
            rom_peak_tip_m: rom_peak,
            full_peak_tip_m: full_peak,
            peak_tip_difference_percent: 100.0 * (rom_peak / full_peak - 1.0),
            tip_max_difference_m: worst(&c, &tips, |x| x.max_difference),
            tip_difference_over_excursion: worst(&c, &tips, |x| x.relative_to_excursion),
            tip_twist_max_difference_deg: worst(
                &c,
                &["right_tip_twist_deg", "left_tip_twist_deg"],
                |x| x.max_difference,
            ),
            pitch_max_difference_deg: worst(&c, &["theta_deg"], |x| x.max_difference),
            alpha_max_difference_deg: worst(&c, &["alpha_deg"], |x| x.max_difference),
            cl_max_difference: worst(&c, &["CL"], |x| x.max_difference),
        });
    }
    Ok(rows)
}

/// The `summary.md` section of the full-order reference flights.
pub fn reference_markdown(rows: &[ReferenceRow]) -> String {
    let mut s = String::new();
    if rows.is_empty() {
        return s;
    }
    let _ = writeln!(
        s,
        "\n## The ROM against the full-order structure in the same flight\n\nEach maneuver flown again on \
         the deck's corotational finite-element structure (`flexrom fly --structure full`, from its own \
         full-order trim; `<case>_full/`), the same lattice, inputs and time step. The differences are the \
         ROM's (and the two integrators'); `<case>_full/compare.md` has every column.\n"
    );
    let _ = writeln!(
        s,
        "| case | peak tip ROM / full [m] | peak tip difference | largest tip difference [m] (/ excursion) | \
         largest tip twist difference [deg] | largest pitch difference [deg] | largest alpha difference [deg] | \
         largest CL difference |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {:.4} / {:.4} | {:+.2} % | {:.4} ({:.1} %) | {:.3} | {:.3} | {:.3} | {:.4} |",
            r.name,
            r.rom_peak_tip_m,
            r.full_peak_tip_m,
            r.peak_tip_difference_percent,
            r.tip_max_difference_m,
            100.0 * r.tip_difference_over_excursion,
            r.tip_twist_max_difference_deg,
            r.pitch_max_difference_deg,
            r.alpha_max_difference_deg,
            r.cl_max_difference
        );
    }
    s
}
