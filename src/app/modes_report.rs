//! The normal-modes report: how many modes a deck asks for, the rigid-body vectors and the
//! generalized and effective masses of each mode, the mode shapes per grid in the basic frame,
//! and one VTK file per mode. Effective masses are per direction: translations along basic
//! x, y, z (kg) and rotations about the basic axes through the origin (kg m^2).

use crate::fe::assembly::{LinearSystem, SparseMatrix, expand_linear};
use crate::fe::modes::Modes;
use crate::fe::structure::Structure;
use crate::math::Vec3;
use crate::model::{Model, NodeIndex};
use crate::output::shapes::{ModeShape, plot_mode_shapes};
use crate::output::vtk::{PointVectors, write_structure};
use anyhow::Context;
use faer::Mat;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// One mode of the report.
#[derive(Debug, Clone, Serialize)]
pub struct ModeOut {
    pub mode: usize,
    pub frequency_hz: f64,
    pub eigenvalue_rad2_s2: f64,
    pub generalized_mass: f64,
    /// Effective mass per direction: translations x, y, z (kg), rotations about the basic
    /// axes through the origin (kg m^2).
    pub effective_mass: [f64; 6],
    /// Per grid id: [T1, T2, T3, R1, R2, R3] in the basic frame.
    pub shape: BTreeMap<u32, [f64; 6]>,
}

/// The report of `flexrom modes` (its `--json` document).
#[derive(Debug, Clone, Serialize)]
pub struct ModesReport {
    pub spc_set: Option<u32>,
    pub free_dofs: usize,
    pub mass: &'static str,
    pub frequencies_hz: Vec<f64>,
    /// Totals for the effective-mass fractions: r_k^T M r_k per direction.
    pub rigid_body_mass: [f64; 6],
    pub modes: Vec<ModeOut>,
    pub warnings: Vec<String>,
}

/// The number of modes to compute: `count` when given, else ND of the EIGRL that the subcase's
/// METHOD selects (the subcase `subcase`, or the first), else ND of the EIGRL with the smallest
/// id that has one, else 10.
pub fn mode_count(model: &Model, count: Option<usize>, subcase: Option<u32>) -> usize {
    let subcase = match subcase {
        Some(id) => model.subcases.iter().find(|s| s.id == id),
        None => model.subcases.first(),
    };
    let method_nd = subcase
        .and_then(|s| s.method)
        .and_then(|sid| model.eigrl.get(&sid).copied().flatten());
    let first_nd = {
        let mut ids: Vec<(&u32, &Option<u32>)> = model.eigrl.iter().collect();
        ids.sort();
        ids.into_iter().find_map(|(_, nd)| *nd)
    };
    match count {
        Some(n) => n,
        None => method_nd.or(first_nd).map(|n| n as usize).unwrap_or(10),
    }
}

/// Rigid-body vectors over the free DOFs (columns): unit translations along basic x, y, z and
/// unit rotations about the basic axes through the origin.
pub fn rigid_body_vectors(s: &Structure) -> Mat<f64> {
    let n = s.n_free();
    let mut r = Mat::<f64>::zeros(n, 6);
    let mut col = vec![0.0; n];
    for k in 0..6 {
        col.iter_mut().for_each(|v| *v = 0.0);
        for (g, grid) in s.model.grids.iter().enumerate() {
            let (u, th) = if k < 3 {
                (Vec3::ith(k, 1.0), Vec3::zeros())
            } else {
                let ax = Vec3::ith(k - 3, 1.0);
                (ax.cross(&grid.x), ax)
            };
            s.dofs().scatter(NodeIndex(g), [u, th], &mut col);
        }
        for (i, v) in col.iter().enumerate() {
            r[(i, k)] = *v;
        }
    }
    r
}

/// Free DOFs with a zero diagonal in both `K` and `M` (grids that nothing holds or carries),
/// as "grid G component C" names, the first few of them.
pub fn unsupported_dofs(s: &Structure, sys: &LinearSystem) -> Option<String> {
    let diag = |m: &SparseMatrix, i: usize| m.as_ref().get(i, i).copied().unwrap_or(0.0);
    let mut names = Vec::new();
    let mut total = 0;
    for g in 0..s.model.grids.len() {
        for (k, d) in s.dofs().node_dofs(NodeIndex(g)).iter().enumerate() {
            if let Some(i) = *d
                && diag(&sys.stiffness, i) == 0.0
                && diag(&sys.mass, i) == 0.0
            {
                total += 1;
                if names.len() < 6 {
                    names.push(format!("grid {} component {}", s.model.grids[g].id, k + 1));
                }
            }
        }
    }
    (total > 0).then(|| {
        let more = if total > names.len() {
            format!(" and {} more", total - names.len())
        } else {
            String::new()
        };
        format!("{}{more}", names.join(", "))
    })
}

/// The report of `modes` of `s`, with every grid's shape (translation m, rotation rad per unit
/// modal amplitude, basic) per mode. `mass` names the mass matrix ("consistent" or "lumped").
pub fn modes_report(
    s: &Structure,
    sys: &LinearSystem,
    modes: &Modes,
    spc_set: Option<u32>,
    mass: &'static str,
) -> (ModesReport, Vec<Vec<[Vec3; 2]>>) {
    let n = s.n_free();
    let freqs = modes.frequencies_hz();
    let r = rigid_body_vectors(s);
    let mr = &sys.mass * &r;
    let mut rigid_body_mass = [0.0; 6];
    for (k, v) in rigid_body_mass.iter_mut().enumerate() {
        *v = (0..n).map(|i| r[(i, k)] * mr[(i, k)]).sum();
    }
    let mut out_modes = Vec::with_capacity(freqs.len());
    let mut shapes_basic: Vec<Vec<[Vec3; 2]>> = Vec::with_capacity(freqs.len());
    for (j, f) in freqs.iter().enumerate() {
        let phi: Vec<f64> = (0..n).map(|i| modes.shapes[(i, j)]).collect();
        let mphi = &sys.mass * modes.shapes.col(j);
        let gm: f64 = (0..n).map(|i| phi[i] * mphi[i]).sum();
        let mut eff = [0.0; 6];
        for (k, e) in eff.iter_mut().enumerate() {
            let l: f64 = (0..n).map(|i| r[(i, k)] * mphi[i]).sum();
            *e = l * l / gm;
        }
        let basic = expand_linear(s, &phi);
        let shape = s
            .model
            .grids
            .iter()
            .zip(&basic)
            .map(|(g, [u, th])| (g.id.0, [u.x, u.y, u.z, th.x, th.y, th.z]))
            .collect();
        out_modes.push(ModeOut {
            mode: j + 1,
            frequency_hz: *f,
            eigenvalue_rad2_s2: modes.eigenvalues[j],
            generalized_mass: gm,
            effective_mass: eff,
            shape,
        });
        shapes_basic.push(basic);
    }
    let mut warnings = s.model.warnings.clone();
    warnings.extend(s.warnings.iter().cloned());
    let report = ModesReport {
        spc_set,
        free_dofs: n,
        mass,
        frequencies_hz: freqs,
        rigid_body_mass,
        modes: out_modes,
        warnings,
    };
    (report, shapes_basic)
}

/// One legacy VTK file per mode into `dir` (`mode_001.vtk`, ...): the shape's translations and
/// rotations as point vectors; `freqs` (Hz) go into the titles.
pub fn write_mode_vtk(
    dir: &Path,
    model: &Model,
    freqs: &[f64],
    shapes_basic: &[Vec<[Vec3; 2]>],
) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    for (j, basic) in shapes_basic.iter().enumerate() {
        let tr: Vec<Vec3> = basic.iter().map(|x| x[0]).collect();
        let rot: Vec<Vec3> = basic.iter().map(|x| x[1]).collect();
        let path = dir.join(crate::output::series_file("mode", 3, j as u64 + 1, "vtk"));
        write_structure(
            &path,
            model,
            &format!("flexrom mode {} {:.6} Hz", j + 1, freqs[j]),
            None,
            &[
                PointVectors {
                    name: "translation",
                    values: &tr,
                },
                PointVectors {
                    name: "rotation",
                    values: &rot,
                },
            ],
        )
        .with_context(|| format!("cannot write {}", path.display()))?;
    }
    let written: Vec<String> = (1..=shapes_basic.len() as u64)
        .map(|j| crate::output::series_file("mode", 3, j, "vtk"))
        .collect();
    crate::output::remove_stale_series(dir, "mode", 3, "vtk", &written)
        .with_context(|| format!("cannot remove the earlier mode files in {}", dir.display()))?;
    Ok(())
}

/// Modes drawn by [`write_mode_plot`]: the first six (the X-HALE's three bending pairs).
pub const PLOTTED_MODES: usize = 6;

/// The first [`PLOTTED_MODES`] mode shapes of `name` (the deck, in the title) in a 3-D view, as `path` with the
/// extensions `.svg` and `.png` (an extension given is replaced); returns the two files.
pub fn write_mode_plot(
    path: &Path,
    name: &str,
    model: &Model,
    freqs: &[f64],
    shapes_basic: &[Vec<[Vec3; 2]>],
) -> anyhow::Result<[std::path::PathBuf; 2]> {
    let translations: Vec<Vec<Vec3>> = shapes_basic
        .iter()
        .take(PLOTTED_MODES)
        .map(|basic| basic.iter().map(|x| x[0]).collect())
        .collect();
    let modes: Vec<ModeShape> = translations
        .iter()
        .zip(freqs)
        .enumerate()
        .map(|(j, (t, f))| ModeShape {
            title: format!("mode {}: {f:.3} Hz", j + 1),
            translations: t,
        })
        .collect();
    let files = [path.with_extension("svg"), path.with_extension("png")];
    for file in &files {
        plot_mode_shapes(
            file,
            &format!(
                "{name}: the first {} mode shapes (largest translation drawn at {:.0} % of the structure's size)",
                modes.len(),
                100.0 * crate::output::shapes::DISPLAY_FRACTION
            ),
            model,
            &modes,
        )
        .with_context(|| format!("cannot write {}", file.display()))?;
    }
    Ok(files)
}
