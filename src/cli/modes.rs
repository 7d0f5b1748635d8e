//! `flexrom modes`: clamped (or free) normal modes of a deck.

use super::deck::{choose_spc, load_model};
use crate::fe::assembly::{assemble, expand_linear};
use crate::fe::beam::MassKind;
use crate::fe::modes::lowest_modes;
use crate::fe::structure::{Structure, StructureOptions};
use crate::math::Vec3;
use crate::output::vtk::{PointVectors, write_structure};
use anyhow::Context;
use clap::Args;
use faer::Mat;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Arguments of `flexrom modes`.
#[derive(Debug, Args)]
pub struct ModesArgs {
    /// BDF files forming one deck.
    #[arg(required = true)]
    pub decks: Vec<PathBuf>,
    /// Number of modes (default: ND of the deck's EIGRL, else 10).
    #[arg(long, short = 'n')]
    pub count: Option<usize>,
    /// Constraint set (SPC/SPC1 id); default: the subcase's, or the deck's only set.
    #[arg(long)]
    pub spc: Option<u32>,
    /// Take the constraint set from this subcase.
    #[arg(long)]
    pub subcase: Option<u32>,
    /// Lumped instead of consistent beam mass.
    #[arg(long)]
    pub lumped: bool,
    /// Print one JSON document (frequencies, generalized and effective masses, shapes) on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write the JSON document to this file as well.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write one legacy VTK file per mode (shape as point vectors) into this folder.
    #[arg(long)]
    pub vtk: Option<PathBuf>,
}

#[derive(Serialize)]
struct ModeOut {
    mode: usize,
    frequency_hz: f64,
    eigenvalue_rad2_s2: f64,
    generalized_mass: f64,
    /// Effective mass per direction: translations x, y, z (kg), rotations about the basic
    /// axes through the origin (kg m^2).
    effective_mass: [f64; 6],
    /// Per grid id: [T1, T2, T3, R1, R2, R3] in the basic frame.
    shape: BTreeMap<u32, [f64; 6]>,
}

#[derive(Serialize)]
struct ModesOut {
    spc_set: Option<u32>,
    free_dofs: usize,
    mass: &'static str,
    frequencies_hz: Vec<f64>,
    /// Totals for the effective-mass fractions: r_k^T M r_k per direction.
    rigid_body_mass: [f64; 6],
    modes: Vec<ModeOut>,
    warnings: Vec<String>,
}

/// Rigid-body vectors over the free DOFs: unit translations along basic x, y, z and unit
/// rotations about the basic axes through the origin.
fn rigid_body_vectors(s: &Structure) -> Mat<f64> {
    let mut r = Mat::<f64>::zeros(s.n_free, 6);
    for (g, grid) in s.model.grids.iter().enumerate() {
        let q = s.frame[g];
        for k in 0..6 {
            let (u, th) = if k < 3 {
                (Vec3::ith(k, 1.0), Vec3::zeros())
            } else {
                let ax = Vec3::ith(k - 3, 1.0);
                (ax.cross(&grid.x), ax)
            };
            let (ul, tl) = (q.transpose() * u, q.transpose() * th);
            for c in 0..3 {
                if let Some(i) = s.dof[g][c] {
                    r[(i, k)] = ul[c];
                }
                if let Some(i) = s.dof[g][c + 3] {
                    r[(i, k)] = tl[c];
                }
            }
        }
    }
    r
}

/// Free DOFs with a zero diagonal in both `K` and `M` (grids that nothing holds or carries),
/// as "grid G component C" names, the first few of them.
fn unsupported_dofs(s: &Structure, sys: &crate::fe::assembly::LinearSystem) -> Option<String> {
    let diag = |m: &crate::fe::assembly::SparseMatrix, i: usize| {
        m.as_ref().get(i, i).copied().unwrap_or(0.0)
    };
    let mut names = Vec::new();
    let mut total = 0;
    for (g, dofs) in s.dof.iter().enumerate() {
        for (k, d) in dofs.iter().enumerate() {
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

/// Run `flexrom modes`.
pub fn run(args: &ModesArgs) -> anyhow::Result<()> {
    let model = load_model(&args.decks)?;
    let spc = choose_spc(&model, args.spc, args.subcase)?;
    // Mode count: --count, else ND of the EIGRL that the subcase's METHOD selects, else ND of
    // the EIGRL with the smallest id that has one, else 10.
    let subcase = match args.subcase {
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
    let count = match args.count {
        Some(n) => n,
        None => method_nd.or(first_nd).map(|n| n as usize).unwrap_or(10),
    };
    let options = StructureOptions {
        spc_set: spc,
        mass: if args.lumped {
            MassKind::Lumped
        } else {
            MassKind::Consistent
        },
    };
    if count == 0 {
        anyhow::bail!("--count 0: ask for at least one mode");
    }
    let structure = Structure::new(&model, options)?;
    let sys = assemble(&structure)?;
    let t = std::time::Instant::now();
    let modes = lowest_modes(&sys.stiffness, &sys.mass, count.min(structure.n_free))
        .map_err(|e| match unsupported_dofs(&structure, &sys) {
            Some(names) => anyhow::anyhow!(e).context(format!(
                "normal modes: degrees of freedom with neither stiffness nor mass: {names} (constrain them or connect the grids)"
            )),
            None => anyhow::anyhow!(e).context("normal modes"),
        })?;
    eprintln!(
        "{} modes of {} free DOFs in {:.3} s",
        modes.eigenvalues.len(),
        structure.n_free,
        t.elapsed().as_secs_f64()
    );
    let freqs = modes.frequencies_hz();
    let r = rigid_body_vectors(&structure);
    let mr = &sys.mass * &r;
    let mut rigid_body_mass = [0.0; 6];
    for (k, v) in rigid_body_mass.iter_mut().enumerate() {
        *v = (0..structure.n_free).map(|i| r[(i, k)] * mr[(i, k)]).sum();
    }
    let mut out_modes = Vec::with_capacity(freqs.len());
    let mut shapes_basic: Vec<Vec<[Vec3; 2]>> = Vec::with_capacity(freqs.len());
    for (j, f) in freqs.iter().enumerate() {
        let phi: Vec<f64> = (0..structure.n_free)
            .map(|i| modes.shapes[(i, j)])
            .collect();
        let mphi = &sys.mass * modes.shapes.col(j);
        let gm: f64 = (0..structure.n_free).map(|i| phi[i] * mphi[i]).sum();
        let mut eff = [0.0; 6];
        for (k, e) in eff.iter_mut().enumerate() {
            let l: f64 = (0..structure.n_free).map(|i| r[(i, k)] * mphi[i]).sum();
            *e = l * l / gm;
        }
        let basic = expand_linear(&structure, &phi);
        let shape = model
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
    let mut warnings = model.warnings.clone();
    warnings.extend(structure.warnings.iter().cloned());
    let report = ModesOut {
        spc_set: spc,
        free_dofs: structure.n_free,
        mass: if args.lumped { "lumped" } else { "consistent" },
        frequencies_hz: freqs.clone(),
        rigid_body_mass,
        modes: out_modes,
        warnings,
    };
    if let Some(dir) = &args.vtk {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        for (j, basic) in shapes_basic.iter().enumerate() {
            let tr: Vec<Vec3> = basic.iter().map(|x| x[0]).collect();
            let rot: Vec<Vec3> = basic.iter().map(|x| x[1]).collect();
            let path = dir.join(format!("mode_{:03}.vtk", j + 1));
            write_structure(
                &path,
                &model,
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
        eprintln!(
            "wrote {} VTK files to {}",
            shapes_basic.len(),
            dir.display()
        );
    }
    if let Some(path) = &args.out {
        crate::output::write_json(path, &report)
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    if args.json {
        println!("{}", serde_json::to_string(&report)?);
        return Ok(());
    }
    println!(
        "{} modes, {} free DOFs, SPC set {}",
        freqs.len(),
        structure.n_free,
        spc.map(|s| s.to_string()).unwrap_or_else(|| "none".into())
    );
    println!(
        "{:>5} {:>14} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "mode", "frequency Hz", "Mx %", "My %", "Mz %", "Ix %", "Iy %", "Iz %"
    );
    for m in &report.modes {
        let pct = |k: usize| {
            if rigid_body_mass[k] > 0.0 {
                100.0 * m.effective_mass[k] / rigid_body_mass[k]
            } else {
                0.0
            }
        };
        println!(
            "{:>5} {:>14.6} {:>10.2} {:>10.2} {:>10.2} {:>10.2} {:>10.2} {:>10.2}",
            m.mode,
            m.frequency_hz,
            pct(0),
            pct(1),
            pct(2),
            pct(3),
            pct(4),
            pct(5)
        );
    }
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}
