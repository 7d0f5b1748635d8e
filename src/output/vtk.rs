//! Legacy VTK (ASCII polydata) files for ParaView: the structure as lines (beams and rigid
//! elements) over the grid points, with point vectors such as displacements or mode shapes
//! (use ParaView's "Warp By Vector" to see the deformed shape).

use crate::math::Vec3;
use crate::model::Model;
use std::fmt::Write as _;
use std::path::Path;

/// A named vector field over the grids.
pub struct PointVectors<'a> {
    pub name: &'a str,
    pub values: &'a [Vec3],
}

/// The lines that draw the structure, as pairs of grid indices: each beam, then each rigid link's independent
/// grid to each of its dependent grids.
pub fn structure_lines(model: &Model) -> Vec<(usize, usize)> {
    let mut lines: Vec<(usize, usize)> = model
        .beams
        .iter()
        .map(|b| (b.nodes[0].0, b.nodes[1].0))
        .collect();
    for r in &model.rigid {
        for (d, _) in &r.dependent {
            lines.push((r.independent.0, d.0));
        }
    }
    lines
}

/// Write the model's grids, beams and rigid links with the given point vectors. `positions`
/// overrides the grid positions (e.g. a deformed shape); `None` uses the reference positions.
pub fn write_structure(
    path: &Path,
    model: &Model,
    title: &str,
    positions: Option<&[Vec3]>,
    vectors: &[PointVectors],
) -> std::io::Result<()> {
    let n = model.grids.len();
    let mut s = String::with_capacity(64 * n + 1024);
    let _ = writeln!(
        s,
        "# vtk DataFile Version 3.0\n{}\nASCII\nDATASET POLYDATA",
        title.replace('\n', " ")
    );
    let _ = writeln!(s, "POINTS {n} double");
    for (i, g) in model.grids.iter().enumerate() {
        let x = positions.map(|p| p[i]).unwrap_or(g.x);
        let _ = writeln!(s, "{:.9e} {:.9e} {:.9e}", x.x, x.y, x.z);
    }
    let lines = structure_lines(model);
    let _ = writeln!(s, "LINES {} {}", lines.len(), 3 * lines.len());
    for (a, b) in &lines {
        let _ = writeln!(s, "2 {a} {b}");
    }
    let _ = writeln!(
        s,
        "CELL_DATA {}\nSCALARS kind int 1\nLOOKUP_TABLE default",
        lines.len()
    );
    for k in 0..lines.len() {
        let _ = writeln!(s, "{}", if k < model.beams.len() { 0 } else { 1 });
    }
    let _ = writeln!(s, "POINT_DATA {n}");
    for v in vectors {
        let _ = writeln!(s, "VECTORS {} double", v.name.replace(' ', "_"));
        for x in v.values {
            let _ = writeln!(s, "{:.9e} {:.9e} {:.9e}", x.x, x.y, x.z);
        }
    }
    let _ = writeln!(s, "SCALARS grid_id int 1\nLOOKUP_TABLE default");
    for g in &model.grids {
        let _ = writeln!(s, "{}", g.id.0);
    }
    super::write_atomic(path, s.as_bytes())
}
