//! Two flights side by side (`flexrom compare`, `flexrom run --full-reference`): every numeric column the two
//! `history.csv` files share (tips, pitch, angle of attack, lift coefficient, monitor loads, ...), the second
//! flight read at the first one's times, with each column's peaks, its largest difference and when, and that
//! difference against the reference's excursion from its start. The reference is the second flight (`b`): the
//! full-order structure when a ROM flight is checked against it. Units are the columns' own (their names end in
//! them: `_m`, `_deg`, `_N`, `_Nm`).

use crate::app::sweep::SweepError;
use crate::app::sweep::envelope::{Column, read_history};
use crate::output::panels::{Panel, plot_panels};
use crate::output::plot::Series;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Columns that are counters or state the two flights need not share a meaning of: not compared.
fn is_compared(name: &str) -> bool {
    let modal =
        name.len() > 1 && name.starts_with('q') && name[1..].chars().all(|c| c.is_ascii_digit());
    !(modal || name == "subiterations" || name == "stalled_sections")
}

/// Why two flights cannot be compared.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// A history could not be read (the message names the file).
    #[error("{0}")]
    History(String),
    /// A history has no time column or no rows.
    #[error("{}: {why}", path.display())]
    Empty {
        /// The file.
        path: PathBuf,
        /// What is missing.
        why: String,
    },
    /// The flights share no column or no time.
    #[error("{0}")]
    Disjoint(String),
    /// The comparison's files could not be written.
    #[error("{}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
}

/// One column of the two flights compared.
#[derive(Debug, Clone, Serialize)]
pub struct ColumnComparison {
    /// The history column (`right_tip_z_m`, `theta_deg`, `mon_root_wing_left_Mx_Nm`).
    pub column: String,
    /// Smallest and largest value of each flight over the compared times.
    pub a_range: [f64; 2],
    pub b_range: [f64; 2],
    /// The largest |a - b| over the compared times and the time [s] it occurs.
    pub max_difference: f64,
    pub at_t_s: f64,
    /// Root mean square of a - b over the compared times.
    pub rms_difference: f64,
    /// The reference's largest excursion from its first value (|b - b(t0)|), the scale of a dynamic response.
    pub b_excursion: f64,
    /// `max_difference` over the reference's largest magnitude (0 when it is zero).
    pub relative_to_peak: f64,
    /// `max_difference` over `b_excursion` (0 when the reference does not move).
    pub relative_to_excursion: f64,
}

/// Two flights compared, column by column.
#[derive(Debug, Clone, Serialize)]
pub struct FlightComparison {
    /// The histories: `a` (the flight checked) and `b` (the reference).
    pub a: PathBuf,
    pub b: PathBuf,
    /// Labels of the two flights in tables and plots.
    pub a_label: String,
    pub b_label: String,
    /// Times compared [s]: the first flight's rows inside the second's time span.
    pub rows: usize,
    pub t_span_s: [f64; 2],
    /// True when both flights have the same times (no interpolation); otherwise the reference is interpolated
    /// linearly to the first flight's times.
    pub same_times: bool,
    /// The columns compared, in the first flight's order.
    pub columns: Vec<ColumnComparison>,
    /// Columns in only one of the two histories (not compared).
    pub only_in_a: Vec<String>,
    pub only_in_b: Vec<String>,
    /// The histories of the figure's columns ([`FIGURE`]), each flight's (time [s], value) points, kept from the
    /// reading for [`write_comparison`].
    #[serde(skip)]
    figure: Vec<FigureColumn>,
}

/// A column of the figure and the two flights' (time [s], value) points.
type FigureColumn = (String, [Vec<(f64, f64)>; 2]);

/// The figure's panels: each one's y label and the columns it draws for both flights.
const FIGURE: [(&str, &[&str]); 3] = [
    ("tip deflection [m]", &["right_tip_z_m", "left_tip_z_m"]),
    ("pitch [deg]", &["theta_deg"]),
    ("lift coefficient", &["CL"]),
];

impl FlightComparison {
    /// The comparison of a column, if both flights have it.
    pub fn column(&self, name: &str) -> Option<&ColumnComparison> {
        self.columns.iter().find(|c| c.column == name)
    }
}

/// A history's time column and its compared columns, each with a value at every time.
struct History {
    t: Vec<f64>,
    columns: Vec<(String, Vec<f64>)>,
}

fn history(path: &Path) -> Result<History, CompareError> {
    let cols = read_history(path).map_err(|e: SweepError| CompareError::History(e.to_string()))?;
    let empty = |why: &str| CompareError::Empty {
        path: path.to_path_buf(),
        why: why.into(),
    };
    let first = cols.first().ok_or_else(|| empty("no numeric column"))?;
    let t: Vec<f64> = first
        .points
        .iter()
        .map(|p| p.0)
        .collect::<Option<_>>()
        .ok_or_else(|| empty("no `t_s` column"))?;
    if t.is_empty() {
        return Err(empty("no rows"));
    }
    if t.windows(2).any(|w| w[1] <= w[0]) {
        return Err(empty("the times in `t_s` do not increase"));
    }
    let full = |c: &Column| c.points.len() == t.len();
    Ok(History {
        columns: cols
            .iter()
            .filter(|c| is_compared(&c.name) && full(c))
            .map(|c| (c.name.clone(), c.points.iter().map(|p| p.1).collect()))
            .collect(),
        t,
    })
}

/// The value of the samples `y` at times `t` (increasing) at time `x` inside them, linearly.
fn interpolate(t: &[f64], y: &[f64], x: f64) -> f64 {
    let k = t.partition_point(|&ti| ti <= x).clamp(1, t.len() - 1);
    let (t0, t1) = (t[k - 1], t[k]);
    let s = if t1 > t0 { (x - t0) / (t1 - t0) } else { 0.0 };
    y[k - 1] + s * (y[k] - y[k - 1])
}

/// Compare the flight of history `a` against the reference history `b` (both `history.csv` of `flexrom fly`).
pub fn compare_histories(
    a: &Path,
    b: &Path,
    labels: [&str; 2],
) -> Result<FlightComparison, CompareError> {
    let (ha, hb) = (history(a)?, history(b)?);
    let tol = 1e-9 * (1.0 + hb.t.last().copied().unwrap_or(0.0).abs());
    let (lo, hi) = (hb.t[0] - tol, hb.t[hb.t.len() - 1] + tol);
    let rows: Vec<usize> = (0..ha.t.len())
        .filter(|&i| ha.t[i] >= lo && ha.t[i] <= hi)
        .collect();
    if rows.is_empty() {
        return Err(CompareError::Disjoint(format!(
            "{} and {} share no time: {:.4} .. {:.4} s against {:.4} .. {:.4} s",
            a.display(),
            b.display(),
            ha.t[0],
            ha.t[ha.t.len() - 1],
            hb.t[0],
            hb.t[hb.t.len() - 1]
        )));
    }
    let same_times =
        ha.t.len() == hb.t.len() && ha.t.iter().zip(&hb.t).all(|(x, y)| (x - y).abs() <= tol);
    let names_b: Vec<&str> = hb.columns.iter().map(|c| c.0.as_str()).collect();
    let mut columns = Vec::new();
    for (name, ya) in &ha.columns {
        let Some(k) = names_b.iter().position(|n| n == name) else {
            continue;
        };
        let yb = &hb.columns[k].1;
        let b_at = |i: usize| {
            if same_times {
                yb[i]
            } else {
                interpolate(&hb.t, yb, ha.t[i].clamp(hb.t[0], hb.t[hb.t.len() - 1]))
            }
        };
        let range = |v: &mut dyn Iterator<Item = f64>| {
            v.fold([f64::INFINITY, f64::NEG_INFINITY], |r, x| {
                [r[0].min(x), r[1].max(x)]
            })
        };
        let bs: Vec<f64> = rows.iter().map(|&i| b_at(i)).collect();
        let (mut max_difference, mut at_t_s, mut sq) = (0.0f64, ha.t[rows[0]], 0.0);
        for (j, &i) in rows.iter().enumerate() {
            let d = (ya[i] - bs[j]).abs();
            sq += d * d;
            if d > max_difference {
                (max_difference, at_t_s) = (d, ha.t[i]);
            }
        }
        let b_excursion = bs.iter().map(|v| (v - bs[0]).abs()).fold(0.0, f64::max);
        let b_peak = bs.iter().map(|v| v.abs()).fold(0.0, f64::max);
        let ratio = |den: f64| if den > 0.0 { max_difference / den } else { 0.0 };
        columns.push(ColumnComparison {
            column: name.clone(),
            a_range: range(&mut rows.iter().map(|&i| ya[i])),
            b_range: range(&mut bs.iter().copied()),
            max_difference,
            at_t_s,
            rms_difference: (sq / rows.len() as f64).sqrt(),
            b_excursion,
            relative_to_peak: ratio(b_peak),
            relative_to_excursion: ratio(b_excursion),
        });
    }
    if columns.is_empty() {
        return Err(CompareError::Disjoint(format!(
            "{} and {} share no compared column",
            a.display(),
            b.display()
        )));
    }
    let only = |h: &History, other: &History| -> Vec<String> {
        h.columns
            .iter()
            .filter(|c| !other.columns.iter().any(|o| o.0 == c.0))
            .map(|c| c.0.clone())
            .collect()
    };
    let points = |h: &History, name: &str| -> Option<Vec<(f64, f64)>> {
        let col = h.columns.iter().find(|x| x.0 == name)?;
        Some(h.t.iter().copied().zip(col.1.iter().copied()).collect())
    };
    let figure = FIGURE
        .iter()
        .flat_map(|(_, names)| names.iter())
        .filter(|name| columns.iter().any(|c| c.column == **name))
        .filter_map(|name| Some((name.to_string(), [points(&ha, name)?, points(&hb, name)?])))
        .collect();
    Ok(FlightComparison {
        a: a.to_path_buf(),
        b: b.to_path_buf(),
        a_label: labels[0].into(),
        b_label: labels[1].into(),
        rows: rows.len(),
        t_span_s: [ha.t[rows[0]], ha.t[rows[rows.len() - 1]]],
        same_times,
        columns,
        only_in_a: only(&ha, &hb),
        only_in_b: only(&hb, &ha),
        figure,
    })
}

/// The columns a reader looks at first, in this order, when the flights have them.
const HEADLINE: [&str; 8] = [
    "right_tip_z_m",
    "left_tip_z_m",
    "right_tip_twist_deg",
    "theta_deg",
    "alpha_deg",
    "phi_deg",
    "CL",
    "z_m",
];

/// The comparison as a Markdown section: the headline columns, then every other one.
pub fn markdown(c: &FlightComparison) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} (`{}`) against {} (`{}`), {} times from {:.3} to {:.3} s{}.\n",
        c.a_label,
        c.a.display(),
        c.b_label,
        c.b.display(),
        c.rows,
        c.t_span_s[0],
        c.t_span_s[1],
        if c.same_times {
            ""
        } else {
            " (the reference interpolated linearly to the first flight's times)"
        }
    );
    let _ = writeln!(
        s,
        "| column | {a} min .. max | {b} min .. max | largest difference | at t [s] | / peak | / excursion |",
        a = c.a_label,
        b = c.b_label
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    let order = HEADLINE.iter().filter_map(|h| c.column(h)).chain(
        c.columns
            .iter()
            .filter(|x| !HEADLINE.contains(&x.column.as_str())),
    );
    for x in order {
        let _ = writeln!(
            s,
            "| {} | {:.5} .. {:.5} | {:.5} .. {:.5} | {:.3e} | {:.3} | {:.2} % | {:.2} % |",
            x.column,
            x.a_range[0],
            x.a_range[1],
            x.b_range[0],
            x.b_range[1],
            x.max_difference,
            x.at_t_s,
            100.0 * x.relative_to_peak,
            100.0 * x.relative_to_excursion
        );
    }
    for (label, cols) in [(&c.a_label, &c.only_in_a), (&c.b_label, &c.only_in_b)] {
        if !cols.is_empty() {
            let _ = writeln!(s, "\nOnly in {label} (not compared): {}.", cols.join(", "));
        }
    }
    s
}

/// Write `compare.json`, `compare.md` and the figure `compare.svg`/`.png` (the tips, pitch and lift coefficient
/// of both flights over time) into `dir`, each whole or not at all.
pub fn write_comparison(dir: &Path, c: &FlightComparison) -> Result<Vec<PathBuf>, CompareError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| CompareError::Write { path, source }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let json = dir.join("compare.json");
    crate::output::write_json(&json, c).map_err(io(&json))?;
    let md = dir.join("compare.md");
    let text = format!("# {} against {}\n\n{}", c.a_label, c.b_label, markdown(c));
    crate::output::write_atomic(&md, text.as_bytes()).map_err(io(&md))?;
    let mut out = vec![json, md];
    // each panel's label and its named series
    type Named<'p> = (String, &'p [(f64, f64)]);
    let mut data: Vec<(&str, Vec<Named>)> = Vec::new();
    for (label, names) in FIGURE {
        let mut series = Vec::new();
        for name in names {
            if let Some((_, [pa, pb])) = c.figure.iter().find(|f| f.0 == *name) {
                series.push((format!("{}: {name}", c.a_label), pa.as_slice()));
                series.push((format!("{}: {name}", c.b_label), pb.as_slice()));
            }
        }
        if !series.is_empty() {
            data.push((label, series));
        }
    }
    if !data.is_empty() {
        let panels: Vec<Panel> = data
            .iter()
            .map(|(label, series)| Panel {
                y_label: label,
                series: series
                    .iter()
                    .map(|(name, p)| Series { name, points: p })
                    .collect(),
            })
            .collect();
        let title = format!("{} against {}", c.a_label, c.b_label);
        for ext in ["svg", "png"] {
            let path = dir.join(format!("compare.{ext}"));
            plot_panels(&path, &title, "t [s]", &panels).map_err(|e| CompareError::Write {
                path: path.clone(),
                source: std::io::Error::other(e.to_string()),
            })?;
            out.push(path);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        std::fs::create_dir_all(dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn differences_at_shared_and_interpolated_times() {
        let dir = std::env::temp_dir().join(format!("flexrom_compare_{}", std::process::id()));
        // a: z = t^2 at t = 0, 0.5, 1, 1.5, 2; b: z = t at t = 0 .. 2 step 1 (interpolated at 0.5, 1.5)
        let a = write(
            &dir,
            "a.csv",
            "t_s,right_tip_z_m,q1,only_a\n0,0,1,1\n0.5,0.25,1,1\n1,1,1,1\n1.5,2.25,1,1\n2,4,1,1\n",
        );
        let b = write(
            &dir,
            "b.csv",
            "t_s,right_tip_z_m,only_b\n0,0,3\n1,1,3\n2,2,3\n",
        );
        let c = compare_histories(&a, &b, ["a", "b"]).unwrap();
        assert!(!c.same_times);
        assert_eq!(c.rows, 5);
        let z = c.column("right_tip_z_m").unwrap();
        // differences 0, 0.25, 0, 0.75, 2
        assert!((z.max_difference - 2.0).abs() < 1e-15 && (z.at_t_s - 2.0).abs() < 1e-15);
        let rms = ((0.25f64.powi(2) + 0.75f64.powi(2) + 4.0) / 5.0).sqrt();
        assert!((z.rms_difference - rms).abs() < 1e-15);
        assert_eq!(z.b_range, [0.0, 2.0]);
        assert!((z.relative_to_excursion - 1.0).abs() < 1e-15);
        // modal coordinates are not compared; one-sided columns are named
        assert!(c.column("q1").is_none());
        assert_eq!(c.only_in_a, vec!["only_a".to_string()]);
        assert_eq!(c.only_in_b, vec!["only_b".to_string()]);
        // a flight against itself: zero everywhere, the same times
        let s = compare_histories(&a, &a, ["a", "a"]).unwrap();
        assert!(s.same_times && s.columns.iter().all(|x| x.max_difference == 0.0));
        let md = markdown(&c);
        assert!(md.contains("| right_tip_z_m |") && md.contains("interpolated"));
        // disjoint times are refused by name
        let late = write(&dir, "late.csv", "t_s,right_tip_z_m\n5,0\n6,1\n");
        let e = compare_histories(&a, &late, ["a", "late"]).unwrap_err();
        assert!(e.to_string().contains("share no time"), "{e}");
        let bad = write(&dir, "bad.csv", "t_s,right_tip_z_m\n1,0\n1,1\n");
        let e = compare_histories(&bad, &b, ["bad", "b"]).unwrap_err();
        assert!(
            e.to_string().contains("bad.csv") && e.to_string().contains("increase"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
