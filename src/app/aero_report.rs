//! Output of a case: history CSV (SI units in the column names), an SVG plot and the VTK snapshots, each
//! written atomically.
// `!(x > 0.0)` is meant: NaN must fail these checks too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::aero::case::{AeroCase, RunMode};
use crate::aero::run::{CaseResult, Row};
use crate::aero::vtk::snapshot_vtk;
use crate::output::write_atomic;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// CSV text of the rows.
pub fn rows_csv(rows: &[Row], steady: bool) -> String {
    let mut s = String::new();
    s += if steady {
        "alpha_deg,CL,CD_induced,CD_viscous,CM,span_efficiency"
    } else {
        "t_s,CL,CD_induced,CD_viscous,CM"
    };
    s += ",Fx_N,Fy_N,Fz_N,Mx_Nm,My_Nm,Mz_Nm\n";
    for r in rows {
        let first = if steady { r.alpha_deg } else { r.t_s };
        s += &format!(
            "{first:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
            r.cl, r.cd_induced, r.cd_viscous, r.cm
        );
        if steady {
            s += &format!(",{:.9e}", r.span_efficiency);
        }
        for v in r.force_n.iter().chain(&r.moment_nm) {
            s += &format!(",{v:.9e}");
        }
        s += "\n";
    }
    s
}

fn plot_svg(rows: &[Row], steady: bool, title: &str) -> Result<String, String> {
    let _ = plotters::style::register_font(
        "sans-serif",
        plotters::style::FontStyle::Normal,
        dejavu::sans::regular(),
    );
    let xs: Vec<f64> = rows
        .iter()
        .map(|r| if steady { r.alpha_deg } else { r.t_s })
        .collect();
    let series: [(&str, Vec<f64>, RGBColor); 3] = [
        ("CL", rows.iter().map(|r| r.cl).collect(), BLUE),
        (
            "10 CD (induced + viscous)",
            rows.iter()
                .map(|r| 10.0 * (r.cd_induced + r.cd_viscous))
                .collect(),
            RED,
        ),
        ("CM", rows.iter().map(|r| r.cm).collect(), GREEN),
    ];
    let (mut x0, mut x1) = (
        xs.iter().copied().fold(f64::INFINITY, f64::min),
        xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    if !(x1 > x0) {
        x0 -= 1.0;
        x1 += 1.0;
    }
    let finite = series
        .iter()
        .flat_map(|s| s.1.iter().copied())
        .filter(|v| v.is_finite());
    let (mut y0, mut y1) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !(y1 > y0) {
        y0 -= 1.0;
        y1 += 1.0;
    }
    let pad = 0.05 * (y1 - y0);
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, (800, 500)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(if steady { "alpha [deg]" } else { "t [s]" })
            .y_desc("coefficient")
            .draw()
            .map_err(|e| e.to_string())?;
        for (name, ys, color) in &series {
            let pts: Vec<(f64, f64)> = xs
                .iter()
                .copied()
                .zip(ys.iter().copied())
                .filter(|p| p.1.is_finite())
                .collect();
            let c = *color;
            if steady {
                chart
                    .draw_series(pts.iter().map(|p| Circle::new(*p, 3, c.filled())))
                    .map_err(|e| e.to_string())?;
            }
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(*name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(text)
}

/// Write `history.csv` (or `steady.csv`), `history.svg` and the VTK snapshots into `dir`; returns the paths.
pub fn write_outputs(
    case: &AeroCase,
    result: &CaseResult,
    dir: &Path,
) -> anyhow::Result<Vec<PathBuf>> {
    let steady = case.mode == RunMode::Steady;
    let mut written = Vec::new();
    let csv = dir.join(if steady { "steady.csv" } else { "history.csv" });
    write_atomic(&csv, rows_csv(&result.rows, steady).as_bytes())?;
    written.push(csv);
    let svg = dir.join(if steady { "steady.svg" } else { "history.svg" });
    let text = plot_svg(&result.rows, steady, &case.title)
        .map_err(|e| anyhow::anyhow!("plot {}: {e}", svg.display()))?;
    write_atomic(&svg, text.as_bytes())?;
    written.push(svg);
    for s in &result.snapshots {
        let p = dir.join(format!("lattice_{:05}.vtk", s.step));
        write_atomic(&p, snapshot_vtk(s, &case.title).as_bytes())?;
        written.push(p);
    }
    Ok(written)
}
