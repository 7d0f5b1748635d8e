//! The continuation path of a steady aeroelastic solve as files: `<stem>_path.csv` (one row per converged point:
//! speed, dynamic pressure, load factor, each tip's deflection and twist, lift, root bending moment, Newton
//! iterations, lattice solves, the aeroelastic and structural stiffness ratios) and plots of the tip deflection,
//! the tip twist and the stiffness ratio against the path's variable (speed for a clamped wing, the load factor
//! for a trim), SVG and PNG. Units in the column names; frames as in `aeroelastic::continuation::PathSummary`.

use crate::aeroelastic::continuation::PathPoint;
use crate::output::plot::{Series, plot_series};
use crate::output::write_atomic;
use std::path::Path;

/// The path as CSV text.
pub fn path_csv(points: &[PathPoint]) -> String {
    let tips = points
        .iter()
        .map(|p| p.summary.tip_deflection_m.len())
        .max()
        .unwrap_or(0);
    let mut csv = String::from("speed_m_s,dynamic_pressure_pa,load_factor");
    for k in 0..tips {
        csv.push_str(&format!(",tip{}_z_m,tip{}_twist_deg", k + 1, k + 1));
    }
    csv.push_str(",lift_n,root_bending_n_m,iterations,lattice_solves,stiffness_ratio,structural_stiffness_ratio\n");
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.6}"));
    for p in points {
        let c = &p.condition;
        csv.push_str(&format!(
            "{:.6},{:.6},{:.6}",
            c.speed_m_s, c.dynamic_pressure_pa, c.load_factor
        ));
        for k in 0..tips {
            let z = p.summary.tip_deflection_m.get(k).copied();
            let t = p.summary.tip_twist_deg.get(k).copied();
            csv.push_str(&format!(",{},{}", opt(z), opt(t)));
        }
        csv.push_str(&format!(
            ",{:.6},{:.6},{},{},{},{}\n",
            p.summary.lift_n,
            p.summary.root_bending_n_m,
            p.iterations,
            p.evaluations,
            opt(p.lowest_stiffness.as_ref().map(|l| l.ratio)),
            opt(p.structural_stiffness)
        ));
    }
    csv
}

/// Write `<stem>_path.csv` and, for a path of more than one point, its plots into `out`.
pub fn write_path(out: &Path, stem: &str, points: &[PathPoint]) -> anyhow::Result<()> {
    write_atomic(
        &out.join(format!("{stem}_path.csv")),
        path_csv(points).as_bytes(),
    )?;
    if points.len() < 2 {
        return Ok(());
    }
    // a clamped wing's path runs in speed, a trim's in the load factor at one speed
    let by_speed = points
        .windows(2)
        .any(|w| w[1].condition.speed_m_s != w[0].condition.speed_m_s);
    let (x_label, x): (&str, Vec<f64>) = if by_speed {
        (
            "speed [m/s]",
            points.iter().map(|p| p.condition.speed_m_s).collect(),
        )
    } else {
        (
            "load factor on the elastic equations",
            points.iter().map(|p| p.condition.load_factor).collect(),
        )
    };
    let tips = points[0].summary.tip_deflection_m.len();
    let column = |f: &dyn Fn(&PathPoint) -> Option<f64>| -> Vec<(f64, f64)> {
        points
            .iter()
            .zip(&x)
            .filter_map(|(p, x)| f(p).map(|v| (*x, v)))
            .collect()
    };
    let deflection: Vec<Vec<(f64, f64)>> = (0..tips)
        .map(|k| column(&|p| p.summary.tip_deflection_m.get(k).copied()))
        .collect();
    let twist: Vec<Vec<(f64, f64)>> = (0..tips)
        .map(|k| column(&|p| p.summary.tip_twist_deg.get(k).copied()))
        .collect();
    let names: Vec<String> = (0..tips).map(|k| format!("tip {}", k + 1)).collect();
    let aero = column(&|p| p.lowest_stiffness.as_ref().map(|l| l.ratio));
    let structural = column(&|p| p.structural_stiffness);
    fn series<'a>(v: &'a [Vec<(f64, f64)>], names: &'a [String]) -> Vec<Series<'a>> {
        v.iter()
            .zip(names)
            .map(|(p, n)| Series { name: n, points: p })
            .collect()
    }
    let stiffness = vec![
        Series {
            name: "aeroelastic / structural",
            points: &aero,
        },
        Series {
            name: "structure alone",
            points: &structural,
        },
    ];
    let plots: [(&str, &str, Vec<Series>); 3] = [
        ("tip", "tip deflection [m]", series(&deflection, &names)),
        ("twist", "tip twist [deg]", series(&twist, &names)),
        ("stiffness", "lowest stiffness ratio", stiffness),
    ];
    for (name, label, s) in &plots {
        for ext in ["svg", "png"] {
            plot_series(
                &out.join(format!("{stem}_path_{name}.{ext}")),
                &format!("continuation path: {label}"),
                x_label,
                label,
                s,
                false,
            )?;
        }
    }
    Ok(())
}
