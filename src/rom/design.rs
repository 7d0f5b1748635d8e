//! Load-case design for the fit: forces shaped like the retained modes, `f = M Phi diag(omega^2)
//! c` (so that the linear response is exactly `q = c`), for single modes, pairs and triples,
//! every sign combination, at several amplitudes up to a target deflection; and their solution
//! with the corotational solver in parallel.
//!
//! The amplitude of each mode is bounded by the target deflection, by a largest rotation and by
//! the static response to the modal force of the first mode (see [`mode_amplitudes`]), so stiff
//! modes are not driven past what realistic loads reach.

use super::retained::RetainedModes;
use crate::fe::assembly::{LinearSystem, expand_linear};
use crate::fe::structure::Structure;
use crate::math::Vec3;
use crate::model::NodeIndex;
use crate::model::loads::{LoadCase, NodalLoad};
use crate::progress::Progress;
use crate::statics::{SolverOptions, StaticSolution, StaticsError};
use rayon::prelude::*;

/// Target deflection of the load cases.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Deflection {
    /// Fraction of the largest free length from the clamp.
    Fraction(f64),
    /// Metres.
    Metres(f64),
}

impl std::str::FromStr for Deflection {
    type Err = String;
    /// `0.4` (a fraction of the free length) or `1.2m` (metres).
    fn from_str(s: &str) -> Result<Self, String> {
        let t = s.trim();
        let (num, metres) = match t.strip_suffix('m') {
            Some(n) => (n.trim(), true),
            None => (t, false),
        };
        let v: f64 = num.parse().map_err(|_| format!("'{s}' is not a deflection: give a fraction of the free length (0.4) or metres (1.2m)"))?;
        if !(v > 0.0 && v.is_finite()) {
            return Err(format!("deflection '{s}' must be positive"));
        }
        Ok(if metres {
            Deflection::Metres(v)
        } else {
            Deflection::Fraction(v)
        })
    }
}

/// Options of the design.
#[derive(Debug, Clone)]
pub struct DesignOptions {
    pub max_deflection: Deflection,
    /// Largest rotation a mode is driven to (rad).
    pub max_rotation_rad: f64,
    pub single_amplitudes: Vec<f64>,
    pub pair_amplitudes: Vec<f64>,
    pub triple_amplitudes: Vec<f64>,
}

impl Default for DesignOptions {
    fn default() -> Self {
        DesignOptions {
            max_deflection: Deflection::Fraction(0.4),
            max_rotation_rad: 0.6,
            single_amplitudes: vec![0.1, 0.25, 0.5, 0.75, 1.0],
            pair_amplitudes: vec![0.5, 1.0],
            triple_amplitudes: vec![0.8],
        }
    }
}

/// A designed load case.
#[derive(Debug, Clone)]
pub struct DesignedCase {
    pub name: String,
    /// Linear modal amplitudes c (the linear response q).
    pub coefficients: Vec<f64>,
    pub load: LoadCase,
}

/// Grids that carry the structure: beam nodes, or every grid of a model without beams.
fn structural_grids(s: &Structure) -> Vec<usize> {
    let mut on_beam = vec![false; s.model.grids.len()];
    for b in &s.beams {
        on_beam[b.nodes[0].0] = true;
        on_beam[b.nodes[1].0] = true;
    }
    let v: Vec<usize> = (0..on_beam.len()).filter(|&g| on_beam[g]).collect();
    if v.is_empty() {
        (0..s.model.grids.len()).collect()
    } else {
        v
    }
}

/// Distance of each grid from the nearest constrained grid (`None` when nothing is
/// constrained).
pub(crate) fn free_lengths(s: &Structure) -> Option<Vec<f64>> {
    let grids = &s.model.grids;
    let fixed: Vec<usize> = (0..grids.len())
        .filter(|&g| s.dofs().is_constrained(NodeIndex(g)))
        .collect();
    if fixed.is_empty() {
        return None;
    }
    Some(
        grids
            .iter()
            .map(|grid| {
                fixed
                    .iter()
                    .map(|&f| (grid.x - grids[f].x).norm())
                    .fold(f64::INFINITY, f64::min)
            })
            .collect(),
    )
}

/// The largest free length of a beam node from the constrained grids and the beam node where
/// it is reached (the "tip"). `None` when nothing is constrained.
pub fn reference_length(s: &Structure) -> Option<(f64, NodeIndex)> {
    let d = free_lengths(s)?;
    structural_grids(s)
        .into_iter()
        .map(|g| (d[g], NodeIndex(g)))
        .max_by(|a, b| a.0.total_cmp(&b.0))
}

/// Beam nodes whose free length is within 2 % of the largest (both wing tips of a symmetric
/// aircraft, say).
pub fn tip_candidates(s: &Structure) -> Vec<NodeIndex> {
    let (Some(d), Some((lmax, _))) = (free_lengths(s), reference_length(s)) else {
        return Vec::new();
    };
    structural_grids(s)
        .into_iter()
        .filter(|&g| d[g] >= 0.98 * lmax)
        .map(NodeIndex)
        .collect()
}

/// Nodal loads (basic frame) of a free-DOF force vector.
pub fn load_from_free_vector(s: &Structure, f: &[f64]) -> LoadCase {
    let mut nodal = Vec::new();
    for g in 0..s.model.grids.len() {
        if !s.dofs().has_free(NodeIndex(g)) {
            continue;
        }
        let [force, moment] = s.dofs().gather(NodeIndex(g), f);
        if force.norm() > 0.0 || moment.norm() > 0.0 {
            nodal.push(NodalLoad {
                node: NodeIndex(g),
                force,
                moment,
            });
        }
    }
    LoadCase {
        nodal,
        gravity: Vec3::zeros(),
    }
}

/// The load whose linear response is `q = c`: `f = M Phi diag(omega^2) c`.
pub fn modal_load(
    s: &Structure,
    sys: &LinearSystem,
    retained: &RetainedModes,
    c: &[f64],
) -> LoadCase {
    let n = s.n_free();
    let v = faer::Col::<f64>::from_fn(n, |i| {
        retained
            .columns
            .iter()
            .zip(c)
            .map(|(&col, cp)| {
                retained.modes.shapes[(i, col)] * retained.modes.eigenvalues[col] * cp
            })
            .sum()
    });
    let f = &sys.mass * &v;
    let fv: Vec<f64> = (0..n).map(|i| f[i]).collect();
    load_from_free_vector(s, &fv)
}

/// Amplitude of each retained mode: the smallest of (target deflection / largest grid
/// translation of the mode), (largest rotation / largest grid rotation of the mode) and twice
/// the static response of the mode to the generalized force that drives the first retained
/// mode to its amplitude (`2 a_1 omega_1^2 / omega_p^2`). The last bound keeps stiff modes
/// (in-plane bending, torsion) in the range that distributed loads of the same size reach,
/// instead of driving every mode to the full deflection.
pub fn mode_amplitudes(
    s: &Structure,
    retained: &RetainedModes,
    target_m: f64,
    max_rotation: f64,
) -> Vec<f64> {
    let own: Vec<f64> = retained
        .columns
        .iter()
        .map(|&c| {
            let x: Vec<f64> = (0..s.n_free())
                .map(|i| retained.modes.shapes[(i, c)])
                .collect();
            let e = expand_linear(s, &x);
            let ut = e.iter().map(|v| v[0].norm()).fold(0.0, f64::max);
            let ur = e.iter().map(|v| v[1].norm()).fold(0.0, f64::max);
            let a = if ut > 0.0 {
                target_m / ut
            } else {
                f64::INFINITY
            };
            let b = if ur > 0.0 {
                max_rotation / ur
            } else {
                f64::INFINITY
            };
            a.min(b)
        })
        .collect();
    let (Some(&c1), Some(&a1)) = (retained.columns.first(), own.first()) else {
        return own;
    };
    let w1 = retained.modes.eigenvalues[c1];
    retained
        .columns
        .iter()
        .zip(&own)
        .map(|(&c, &a)| a.min(2.0 * a1 * w1 / retained.modes.eigenvalues[c]))
        .collect()
}

fn combos(m: usize, k: usize) -> Vec<Vec<usize>> {
    fn rec(m: usize, k: usize, start: usize, cur: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if cur.len() == k {
            out.push(cur.clone());
            return;
        }
        for i in start..m {
            cur.push(i);
            rec(m, k, i + 1, cur, out);
            cur.pop();
        }
    }
    let mut out = Vec::new();
    rec(m, k, 0, &mut Vec::new(), &mut out);
    out
}

/// Design the fit cases: singles, pairs and triples of modes, all signs, the amplitudes of
/// `opt` (fractions of each mode's amplitude), so that there are at least `min_cases`.
pub fn design(
    s: &Structure,
    sys: &LinearSystem,
    retained: &RetainedModes,
    opt: &DesignOptions,
    min_cases: usize,
) -> Vec<DesignedCase> {
    let m = retained.columns.len();
    let length = reference_length(s).map(|r| r.0).unwrap_or(1.0);
    let target = match opt.max_deflection {
        Deflection::Fraction(f) => f * length,
        Deflection::Metres(v) => v,
    };
    let amp = mode_amplitudes(s, retained, target, opt.max_rotation_rad);
    let mut specs: Vec<(String, Vec<f64>)> = Vec::new();
    let add_group = |k: usize, levels: &[f64], specs: &mut Vec<(String, Vec<f64>)>| {
        if k > m {
            return;
        }
        for set in combos(m, k) {
            for signs in 0..(1usize << k) {
                for &lev in levels {
                    let mut c = vec![0.0; m];
                    let mut name = String::new();
                    for (b, &p) in set.iter().enumerate() {
                        let sgn = if signs >> b & 1 == 1 { -1.0 } else { 1.0 };
                        c[p] = sgn * lev * amp[p] / (k as f64).sqrt();
                        name.push_str(&format!(
                            "{}{}",
                            if sgn > 0.0 { '+' } else { '-' },
                            retained.columns[p] + 1
                        ));
                    }
                    specs.push((format!("modes {name} at {lev:.3}"), c));
                }
            }
        }
    };
    add_group(1, &opt.single_amplitudes, &mut specs);
    add_group(2, &opt.pair_amplitudes, &mut specs);
    add_group(3, &opt.triple_amplitudes, &mut specs);
    // Not enough for the coefficients: add triple (or pair) levels between the given ones.
    let mut extra = 0.55;
    while specs.len() < min_cases && extra < 1.0 {
        let k = if m >= 3 { 3 } else { m.min(2) };
        add_group(k, &[extra], &mut specs);
        if m == 1 {
            add_group(1, &[extra, extra + 0.1], &mut specs);
        }
        extra += 0.1;
    }
    specs
        .into_iter()
        .map(|(name, c)| DesignedCase {
            load: modal_load(s, sys, retained, &c),
            name,
            coefficients: c,
        })
        .collect()
}

/// Solve load cases with the corotational solver in parallel (one case per task; results in
/// input order), ticking `progress` after each.
pub fn solve_cases(
    s: &Structure,
    loads: &[LoadCase],
    options: &SolverOptions,
    progress: &dyn Progress,
) -> Vec<Result<StaticSolution, StaticsError>> {
    loads
        .par_iter()
        .map(|lc| {
            let r = crate::statics::solve(s, lc, options);
            progress.inc(1);
            r
        })
        .collect()
}
