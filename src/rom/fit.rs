//! Least-squares fit of the enhanced-modal model from nonlinear static solutions.
//!
//! 1. Project every solution: `q = Phi^T M u` over the free DOFs (so `u - Phi q` is
//!    M-orthogonal to the retained modes).
//! 2. Mode components: least squares of `u - Phi q` on the monomials of `q / s` (degree 2-4;
//!    `s_p` = largest |q_p| of the cases), one SVD shared by every field row.
//! 3. Generalized forces `Q_p = (du/dq_p)^T f` of each case with the fitted field (forces,
//!    moments through the rotation tangent, gravity on every mass point).
//! 4. Stiffness tensors: least squares of `Q_p - omega_p^2 q_p` on the monomials of degree 2-3,
//!    and the conservative variant: coefficients of a strain-energy polynomial of degree 3-4
//!    whose gradient matches the same forces (all modes in one system).
//!
//! Each case is weighted by `1/|q/s|^2` (relative least squares, the fitted parts grow like
//! `|q|^2`). Coefficients are returned for the physical `q`. The factorizations run sequentially, so a
//! fit is bit-for-bit reproducible whatever the thread count.

use super::model::*;
use super::monomials::Monomials;
use crate::fe::assembly::{LinearSystem, expand_linear};
use crate::fe::modes::Modes;
use crate::fe::structure::Structure;
use crate::math::{Mat3, Vec3};
use crate::model::loads::LoadCase;
use crate::statics::StaticSolution;
use faer::Mat;

/// Errors of the fit.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    #[error(
        "only {cases} load cases converged, fewer than the {unknowns} coefficients of the {what} fit; add cases or retain fewer modes"
    )]
    TooFewCases {
        cases: usize,
        unknowns: usize,
        what: &'static str,
    },
    #[error("the least-squares problem of the {0} fit is singular")]
    Singular(&'static str),
}

/// A solved load case used in the fit.
#[derive(Debug, Clone)]
pub struct FitCase {
    pub load: LoadCase,
    pub solution: StaticSolution,
}

/// The retained modes of a structure.
pub struct RetainedModes<'a> {
    pub modes: &'a Modes,
    /// Column indices of `modes.shapes` retained (0-based, ascending frequency).
    pub columns: Vec<usize>,
}

/// Mass points of the lumped mass model: point masses at their centres and the beam mass
/// lumped at the beam ends, each moving with its carrying grid.
pub fn mass_points(s: &Structure) -> Vec<MassPoint> {
    let mut out = Vec::new();
    let arr = |m: &Mat3| {
        [
            [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
            [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
            [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
        ]
    };
    for pm in &s.masses {
        let x = s.model.grids[pm.node.0].x + pm.offset;
        out.push(MassPoint {
            grid: pm.node.0,
            x: [x.x, x.y, x.z],
            mass: pm.mass,
            inertia: arr(&pm.inertia),
        });
    }
    for e in s.beam_end_masses() {
        if e.mass > 0.0 {
            let x = s.model.grids[e.node.0].x + e.offset;
            out.push(MassPoint {
                grid: e.node.0,
                x: [x.x, x.y, x.z],
                mass: e.mass,
                inertia: arr(&e.inertia),
            });
        }
    }
    out
}

/// The field vector (grid translations and rotation vectors, mass-point translations) of a
/// nonlinear solution.
pub fn field_of_solution(s: &Structure, points: &[MassPoint], sol: &StaticSolution) -> Vec<f64> {
    let ng = s.model.grids.len();
    let mut u = vec![0.0; 6 * ng + 3 * points.len()];
    let rv = sol.rotation_vectors();
    for g in 0..ng {
        for k in 0..3 {
            u[6 * g + k] = sol.translations[g][k];
            u[6 * g + 3 + k] = rv[g][k];
        }
    }
    for (k, p) in points.iter().enumerate() {
        let x0 = Vec3::new(p.x[0], p.x[1], p.x[2]);
        let off = x0 - s.model.grids[p.grid].x;
        let r = sol.rotations[p.grid];
        let d = sol.translations[p.grid] + (r * off - off);
        for c in 0..3 {
            u[6 * ng + 3 * k + c] = d[c];
        }
    }
    u
}

/// Linear mode components over the field rows (rows x m).
pub fn linear_field(s: &Structure, points: &[MassPoint], retained: &RetainedModes) -> Matrix {
    let ng = s.model.grids.len();
    let m = retained.columns.len();
    let mut phi = Matrix::zeros(6 * ng + 3 * points.len(), m);
    for (j, &c) in retained.columns.iter().enumerate() {
        let x: Vec<f64> = (0..s.n_free)
            .map(|i| retained.modes.shapes[(i, c)])
            .collect();
        let grid = expand_linear(s, &x);
        for g in 0..ng {
            for k in 0..3 {
                phi.set(6 * g + k, j, grid[g][0][k]);
                phi.set(6 * g + 3 + k, j, grid[g][1][k]);
            }
        }
        for (k, p) in points.iter().enumerate() {
            let off = Vec3::new(p.x[0], p.x[1], p.x[2]) - s.model.grids[p.grid].x;
            let d = grid[p.grid][0] + grid[p.grid][1].cross(&off);
            for c2 in 0..3 {
                phi.set(6 * ng + 3 * k + c2, j, d[c2]);
            }
        }
    }
    phi
}

/// Modal coordinates `q = Phi^T M u` of a solution.
pub fn project(
    s: &Structure,
    sys: &LinearSystem,
    retained: &RetainedModes,
    sol: &StaticSolution,
) -> Vec<f64> {
    let u = sol.free_dof_vector(s);
    let uc = faer::Col::<f64>::from_fn(s.n_free, |i| u[i]);
    let mu = &sys.mass * &uc;
    retained
        .columns
        .iter()
        .map(|&c| {
            (0..s.n_free)
                .map(|i| retained.modes.shapes[(i, c)] * mu[i])
                .sum()
        })
        .collect()
}

/// The load of a case as a ROM load (grid indices are the model's).
pub fn rom_load(lc: &LoadCase) -> RomLoad {
    RomLoad {
        nodal: lc
            .nodal
            .iter()
            .map(|l| (l.node.0, l.force, l.moment))
            .collect(),
        gravity: lc.gravity,
    }
}

/// Singular values below this fraction of the largest are treated as zero: the combinations
/// of monomials they belong to are not identifiable from the cases (terms that vanish by a
/// symmetry of the structure, say) and get the minimum-norm value zero instead of noise.
const RANK_TOLERANCE: f64 = 1e-10;

/// A least-squares solution with its diagnostics.
struct Lstsq {
    x: Mat<f64>,
    relative_residual: f64,
    /// Largest over smallest kept singular value.
    condition: f64,
    /// Number of singular values dropped.
    dropped: usize,
}

/// Least squares `min |A X - B|` by the thin SVD, truncated at [`RANK_TOLERANCE`]
/// (minimum-norm solution when A is rank deficient).
fn lstsq(a: &Mat<f64>, b: &Mat<f64>, what: &'static str) -> Result<Lstsq, FitError> {
    if a.nrows() < a.ncols() {
        return Err(FitError::TooFewCases {
            cases: a.nrows(),
            unknowns: a.ncols(),
            what,
        });
    }
    let svd = a.thin_svd().map_err(|_| FitError::Singular(what))?;
    let s = svd.S().column_vector();
    let k = s.nrows();
    let smax = if k > 0 { s[0] } else { 0.0 };
    if !(smax > 0.0) {
        return Err(FitError::Singular(what));
    }
    let kept: Vec<usize> = (0..k).filter(|&i| s[i] > RANK_TOLERANCE * smax).collect();
    let smin = kept.iter().map(|&i| s[i]).fold(f64::INFINITY, f64::min);
    // X = V S^+ U^T B over the kept singular values.
    let utb = svd.U().transpose() * b;
    let mut scaled = Mat::<f64>::zeros(k, b.ncols());
    for &i in &kept {
        for j in 0..b.ncols() {
            scaled[(i, j)] = utb[(i, j)] / s[i];
        }
    }
    let x = svd.V() * &scaled;
    let r = a * &x - b;
    let bn = b.norm_l2();
    Ok(Lstsq {
        relative_residual: if bn > 0.0 { r.norm_l2() / bn } else { 0.0 },
        condition: smax / smin,
        dropped: k - kept.len(),
        x,
    })
}

/// Fit the reduced-order model from solved cases.
pub fn fit(
    s: &Structure,
    sys: &LinearSystem,
    retained: &RetainedModes,
    cases: &[FitCase],
    provenance: Provenance,
    stiffness_form: StiffnessForm,
) -> Result<ReducedModel, FitError> {
    let prev_par = faer::get_global_parallelism();
    faer::set_global_parallelism(faer::Par::Seq);
    let result = fit_sequential(s, sys, retained, cases, provenance, stiffness_form);
    faer::set_global_parallelism(prev_par);
    result
}

fn fit_sequential(
    s: &Structure,
    sys: &LinearSystem,
    retained: &RetainedModes,
    cases: &[FitCase],
    provenance: Provenance,
    stiffness_form: StiffnessForm,
) -> Result<ReducedModel, FitError> {
    let m = retained.columns.len();
    let points = mass_points(s);
    let phi = linear_field(s, &points, retained);
    let rows = phi.rows;
    let n = cases.len();
    let qs: Vec<Vec<f64>> = cases
        .iter()
        .map(|c| project(s, sys, retained, &c.solution))
        .collect();
    let us: Vec<Vec<f64>> = cases
        .iter()
        .map(|c| field_of_solution(s, &points, &c.solution))
        .collect();
    let mut scale = vec![0.0f64; m];
    for q in &qs {
        for p in 0..m {
            scale[p] = scale[p].max(q[p].abs());
        }
    }
    for v in scale.iter_mut() {
        if *v == 0.0 {
            *v = 1.0;
        }
    }
    let scaled = |q: &[f64]| -> Vec<f64> { q.iter().zip(&scale).map(|(a, b)| a / b).collect() };
    // Relative least squares: the higher-order parts grow like |q|^2, so each case is weighted
    // by 1/|q/s|^2 and small-load cases count as much as large ones.
    let weights: Vec<f64> = qs
        .iter()
        .map(|q| {
            let n2: f64 = scaled(q).iter().map(|v| v * v).sum();
            1.0 / n2.max(1e-4)
        })
        .collect();
    let mut report = FitReport {
        q_scale: scale.clone(),
        ..Default::default()
    };

    // 2. Mode components.
    let field_monomials = Monomials::new(m, 2..=4, 3);
    let nf = field_monomials.len();
    let vals: Vec<Vec<f64>> = qs
        .iter()
        .map(|q| field_monomials.values(&scaled(q)))
        .collect();
    let a = Mat::<f64>::from_fn(n, nf, |k, a| weights[k] * vals[k][a]);
    let lin: Vec<Vec<f64>> = (0..n)
        .map(|k| {
            (0..rows)
                .map(|r| {
                    phi.row(r)
                        .iter()
                        .zip(&qs[k])
                        .map(|(x, y)| x * y)
                        .sum::<f64>()
                })
                .collect()
        })
        .collect();
    let b = Mat::<f64>::from_fn(n, rows, |k, r| weights[k] * (us[k][r] - lin[k][r]));
    let Lstsq {
        x,
        condition,
        dropped,
        ..
    } = lstsq(&a, &b, "mode-component")?;
    report.displacement_condition = condition;
    if dropped > 0 {
        report.notes.push(format!("mode components: {dropped} of {nf} monomial combinations are not identifiable from the cases and were set to zero (truncated SVD)"));
    }
    let fscale = field_monomials.scale_factors(&scale);
    let mut phi_higher = Matrix::zeros(rows, nf);
    for r in 0..rows {
        for al in 0..nf {
            phi_higher.set(r, al, x[(al, r)] / fscale[al]);
        }
    }
    let resid = &a * &x - &b;
    let u_rms = (us
        .iter()
        .zip(&weights)
        .map(|(u, w)| u.iter().map(|v| (w * v).powi(2)).sum::<f64>())
        .sum::<f64>()
        / (n * rows) as f64)
        .sqrt();
    report.displacement_residual_relative = if u_rms > 0.0 {
        (resid.squared_norm_l2() / (n * rows) as f64).sqrt() / u_rms
    } else {
        0.0
    };

    let modes: Vec<RetainedMode> = retained
        .columns
        .iter()
        .map(|&c| {
            let l = retained.modes.eigenvalues[c];
            RetainedMode {
                number: c + 1,
                frequency_hz: l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI),
                omega2: l,
            }
        })
        .collect();
    let grids = s
        .model
        .grids
        .iter()
        .map(|g| RomGrid {
            id: g.id.0,
            x: [g.x.x, g.x.y, g.x.z],
        })
        .collect();
    let stiffness_monomials = Monomials::new(m, 2..=3, 3);
    // All quartic energy terms: a product of four different modes still has a gradient of
    // three excited modes in the fourth equation, so triples identify it.
    let energy_monomials = Monomials::new(m, 3..=4, 4);
    let mut rom = ReducedModel {
        schema_version: SCHEMA_VERSION,
        provenance,
        modes,
        grids,
        mass_points: points,
        phi,
        field_monomials,
        phi_higher,
        stiffness: Matrix::zeros(m, stiffness_monomials.len()),
        stiffness_monomials,
        energy: vec![0.0; energy_monomials.len()],
        energy_monomials,
        stiffness_form,
        fit: FitReport::default(),
    };

    // 3. Generalized forces of the cases with the fitted field.
    let rhs: Vec<Vec<f64>> = cases
        .iter()
        .zip(&qs)
        .map(|(c, q)| {
            let pl = rom.prepare_load(&rom_load(&c.load));
            let (qf, _) = rom.generalized_force(&pl, q);
            (0..m).map(|p| qf[p] - rom.modes[p].omega2 * q[p]).collect()
        })
        .collect();

    // 4a. Stiffness tensors.
    let ns = rom.stiffness_monomials.len();
    let vals: Vec<Vec<f64>> = qs
        .iter()
        .map(|q| rom.stiffness_monomials.values(&scaled(q)))
        .collect();
    let a = Mat::<f64>::from_fn(n, ns, |k, al| weights[k] * vals[k][al]);
    let b = Mat::<f64>::from_fn(n, m, |k, p| weights[k] * rhs[k][p]);
    let Lstsq {
        x,
        relative_residual,
        condition,
        dropped,
    } = lstsq(&a, &b, "stiffness")?;
    report.stiffness_condition = condition;
    report.stiffness_residual_relative = relative_residual;
    if dropped > 0 {
        report.notes.push(format!(
            "stiffness: {dropped} of {ns} monomial combinations not identifiable, set to zero"
        ));
    }
    let sscale = rom.stiffness_monomials.scale_factors(&scale);
    for p in 0..m {
        for al in 0..ns {
            rom.stiffness.set(p, al, x[(al, p)] / sscale[al]);
        }
    }

    // 4b. Strain-energy polynomial: dU/dq_p = rhs_p, i.e. sum_b c_b d(qh^b)/dqh_p = s_p rhs_p.
    let ne = rom.energy_monomials.len();
    let jacs: Vec<Vec<f64>> = qs
        .iter()
        .map(|q| rom.energy_monomials.jacobian(&scaled(q)))
        .collect();
    let a = Mat::<f64>::from_fn(n * m, ne, |row, be| {
        weights[row / m] * jacs[row / m][be * m + row % m]
    });
    let b = Mat::<f64>::from_fn(n * m, 1, |row, _| {
        weights[row / m] * rhs[row / m][row % m] * scale[row % m]
    });
    let Lstsq {
        x,
        relative_residual,
        condition,
        dropped,
    } = lstsq(&a, &b, "strain-energy")?;
    report.energy_condition = condition;
    report.energy_residual_relative = relative_residual;
    if dropped > 0 {
        report.notes.push(format!(
            "strain energy: {dropped} of {ne} monomial combinations not identifiable, set to zero"
        ));
    }
    let escale = rom.energy_monomials.scale_factors(&scale);
    for be in 0..ne {
        rom.energy[be] = x[(be, 0)] / escale[be];
    }
    rom.fit = report;
    Ok(rom)
}

/// What [`build`] did besides the fit.
#[derive(Debug, Clone)]
pub struct BuildSummary {
    pub cases_designed: usize,
    /// Cases that did not converge: (name, reason); they are left out of the fit.
    pub failures: Vec<(String, String)>,
    /// Largest displacement of the tip grid among the fitted cases (m).
    pub max_tip_deflection_m: f64,
    pub solve_seconds: f64,
    pub fit_seconds: f64,
}

/// The whole fit: design the load cases, solve them with the corotational solver in parallel
/// (`progress` ticks per case), leave out the ones that fail, and fit. `provenance` is completed
/// with the case counts and the largest tip deflection.
#[allow(clippy::too_many_arguments)]
pub fn build(
    s: &Structure,
    sys: &LinearSystem,
    retained: &RetainedModes,
    design: &super::design::DesignOptions,
    solver: &crate::statics::SolverOptions,
    mut provenance: Provenance,
    form: StiffnessForm,
    progress: &indicatif::ProgressBar,
) -> Result<(ReducedModel, BuildSummary), FitError> {
    let m = retained.columns.len();
    let need = Monomials::new(m, 2..=4, 3).len();
    let cases = super::design::design(s, sys, retained, design, need + need / 2);
    progress.set_length(cases.len() as u64);
    let t = std::time::Instant::now();
    let loads: Vec<LoadCase> = cases.iter().map(|c| c.load.clone()).collect();
    let sols = super::design::solve_cases(s, &loads, solver, progress);
    let solve_seconds = t.elapsed().as_secs_f64();
    let tip = super::design::reference_length(s).map(|r| r.1);
    let mut fit_cases = Vec::with_capacity(cases.len());
    let mut failures = Vec::new();
    let mut max_tip: f64 = 0.0;
    for (c, r) in cases.iter().zip(sols) {
        match r {
            Ok(solution) => {
                if let Some(tip) = tip {
                    max_tip = max_tip.max(solution.translations[tip.0].norm());
                }
                fit_cases.push(FitCase {
                    load: c.load.clone(),
                    solution,
                });
            }
            Err(e) => failures.push((c.name.clone(), e.to_string())),
        }
    }
    provenance.load_cases_solved = cases.len();
    provenance.load_cases_used = fit_cases.len();
    provenance.max_tip_deflection_m = max_tip;
    let t = std::time::Instant::now();
    let mut rom = fit(s, sys, retained, &fit_cases, provenance, form)?;
    if !failures.is_empty() {
        rom.fit.notes.push(format!(
            "{} of {} load cases did not converge and were left out",
            failures.len(),
            cases.len()
        ));
    }
    let fit_seconds = t.elapsed().as_secs_f64();
    Ok((
        rom,
        BuildSummary {
            cases_designed: cases.len(),
            failures,
            max_tip_deflection_m: max_tip,
            solve_seconds,
            fit_seconds,
        },
    ))
}
