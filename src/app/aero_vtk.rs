//! Legacy VTK (ASCII POLYDATA) of the panel grids and the wake, for ParaView.
//!
//! One file per snapshot: the surface panels (quads, cell data `gamma` [m^2/s] and `part` = 0) and the wake
//! rings (cell data `gamma` and `part` = 1), positions [m] in the body frame.

use crate::app::aero_run::Snapshot;
use std::fmt::Write;

/// The quads of a structured grid of `rows x columns` cells whose `(rows + 1) x (columns + 1)` points start at
/// index `base` in row-major order; the cells come in the same order.
fn grid_quads(base: usize, rows: usize, columns: usize) -> impl Iterator<Item = [usize; 4]> {
    let w = columns + 1;
    (0..rows).flat_map(move |i| {
        (0..columns).map(move |j| {
            [
                base + i * w + j,
                base + i * w + j + 1,
                base + (i + 1) * w + j + 1,
                base + (i + 1) * w + j,
            ]
        })
    })
}

/// The VTK text of a snapshot.
pub fn snapshot_vtk(s: &Snapshot, title: &str) -> String {
    let mut pts: Vec<[f64; 3]> = Vec::new();
    let mut quads: Vec<[usize; 4]> = Vec::new();
    let mut gamma: Vec<f64> = Vec::new();
    let mut part: Vec<u8> = Vec::new();
    let mut u = 0;
    for g in &s.surfaces {
        let base = pts.len();
        pts.extend(g.corners.iter().map(|p| [p.x, p.y, p.z]));
        for quad in grid_quads(base, g.n_chord, g.n_span) {
            quads.push(quad);
            gamma.push(s.gamma.get(u).copied().unwrap_or(0.0));
            part.push(0);
            u += 1;
        }
    }
    for wk in &s.wakes {
        let base = pts.len();
        pts.extend(wk.points.iter().map(|p| [p.x, p.y, p.z]));
        for (r, quad) in grid_quads(base, wk.ring_rows(), wk.n_span).enumerate() {
            quads.push(quad);
            gamma.push(wk.gamma[r]);
            part.push(1);
        }
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# vtk DataFile Version 3.0\n{} step {}\nASCII\nDATASET POLYDATA",
        title.replace('\n', " "),
        s.step
    );
    let _ = writeln!(out, "POINTS {} double", pts.len());
    for p in &pts {
        let _ = writeln!(out, "{:.9e} {:.9e} {:.9e}", p[0], p[1], p[2]);
    }
    let _ = writeln!(out, "POLYGONS {} {}", quads.len(), 5 * quads.len());
    for q in &quads {
        let _ = writeln!(out, "4 {} {} {} {}", q[0], q[1], q[2], q[3]);
    }
    let _ = writeln!(
        out,
        "CELL_DATA {}\nSCALARS gamma double 1\nLOOKUP_TABLE default",
        quads.len()
    );
    for g in &gamma {
        let _ = writeln!(out, "{g:.9e}");
    }
    let _ = writeln!(out, "SCALARS part int 1\nLOOKUP_TABLE default");
    for p in &part {
        let _ = writeln!(out, "{p}");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::geometry::{Spacing, SurfaceSpec};

    #[test]
    fn counts_are_consistent() {
        let g = SurfaceSpec::rectangular("w", 1.0, 2.0, 2, 3, Spacing::Uniform).grid(0.0);
        let s = Snapshot {
            step: 3,
            surfaces: vec![g],
            gamma: vec![1.0; 6],
            wakes: vec![],
        };
        let t = snapshot_vtk(&s, "x");
        assert!(
            t.contains("POINTS 12 double")
                && t.contains("POLYGONS 6 30")
                && t.contains("CELL_DATA 6")
        );
    }
}
