//! Output of a case: history CSV (SI units in the column names), the plot as SVG and PNG and the VTK
//! snapshots, each written atomically.

use crate::app::aero_case::{AeroCase, RunMode};
use crate::app::aero_run::{CaseResult, Row};
use crate::app::aero_vtk::snapshot_vtk;
use crate::output::plot::{Series, plot_series};
use crate::output::write_atomic;
use std::path::{Path, PathBuf};

/// CSV text of the rows; `hinged` names the hinged surfaces, whose hinge moments close each row
/// (`hinge_<surface>_Nm`).
pub fn rows_csv(rows: &[Row], steady: bool, hinged: &[&str]) -> String {
    let mut s = String::new();
    s += if steady {
        "alpha_deg,CL,CD_induced,CD_viscous,CM,span_efficiency"
    } else {
        "t_s,CL,CD_induced,CD_viscous,CM"
    };
    s += ",Fx_N,Fy_N,Fz_N,Mx_Nm,My_Nm,Mz_Nm";
    for name in hinged {
        s += &format!(",hinge_{name}_Nm");
    }
    s += "\n";
    for r in rows {
        let first = if steady { r.alpha_deg } else { r.t_s };
        s += &format!(
            "{first:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
            r.cl, r.cd_induced, r.cd_viscous, r.cm
        );
        if steady {
            s += &format!(",{:.9e}", r.span_efficiency);
        }
        for v in r
            .force_n
            .iter()
            .chain(&r.moment_nm)
            .chain(&r.hinge_moment_nm)
        {
            s += &format!(",{v:.9e}");
        }
        s += "\n";
    }
    s
}

/// The plot's series: CL, 10 CD (induced + viscous) and CM against alpha (steady) or time.
fn plot_data(rows: &[Row], steady: bool) -> [(&'static str, Vec<(f64, f64)>); 3] {
    let x = |r: &Row| if steady { r.alpha_deg } else { r.t_s };
    [
        ("CL", rows.iter().map(|r| (x(r), r.cl)).collect()),
        (
            "10 CD (induced + viscous)",
            rows.iter()
                .map(|r| (x(r), 10.0 * (r.cd_induced + r.cd_viscous)))
                .collect(),
        ),
        ("CM", rows.iter().map(|r| (x(r), r.cm)).collect()),
    ]
}

/// Write `history.csv` (or `steady.csv`), `history.svg` and `.png` (or `steady.*`) and the VTK snapshots into `dir`; returns the paths.
pub fn write_outputs(
    case: &AeroCase,
    result: &CaseResult,
    dir: &Path,
) -> anyhow::Result<Vec<PathBuf>> {
    let steady = case.schedule.mode == RunMode::Steady;
    let mut written = Vec::new();
    let csv = dir.join(if steady { "steady.csv" } else { "history.csv" });
    let hinged: Vec<&str> = case
        .geometry
        .surfaces
        .iter()
        .filter(|s| s.hinge.is_some())
        .map(|s| s.name.as_str())
        .collect();
    write_atomic(&csv, rows_csv(&result.rows, steady, &hinged).as_bytes())?;
    written.push(csv);
    let data = plot_data(&result.rows, steady);
    let series: Vec<Series> = data
        .iter()
        .map(|(name, points)| Series { name, points })
        .collect();
    for ext in ["svg", "png"] {
        let p = dir.join(format!(
            "{}.{ext}",
            if steady { "steady" } else { "history" }
        ));
        plot_series(
            &p,
            &case.title,
            if steady { "alpha [deg]" } else { "t [s]" },
            "coefficient",
            &series,
            false,
        )
        .map_err(|e| anyhow::anyhow!("plot {}: {e}", p.display()))?;
        written.push(p);
    }
    let mut snapshots = Vec::with_capacity(result.snapshots.len());
    for s in &result.snapshots {
        let name = crate::output::series_file("lattice", 5, s.step as u64, "vtk");
        let p = dir.join(&name);
        write_atomic(&p, snapshot_vtk(s, &case.title).as_bytes())?;
        written.push(p);
        snapshots.push(name);
    }
    crate::output::remove_stale_series(dir, "lattice", 5, "vtk", &snapshots)?;
    Ok(written)
}
