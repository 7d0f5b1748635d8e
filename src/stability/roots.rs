//! The roots s of det(s I - A - B G(s)) = 0 of a linearized system, one branch at a time: the p-method, a fixed
//! point on s. At the iterate s_k, G(s_k) is frozen and the eigenproblem of A + B G(s_k) solved; s_k+1 is its
//! eigenvalue that continues the branch. At convergence s is a root of the exact transfer G (no interpolation in a reduced frequency,
//! no rational approximation), so its real part is the true growth rate off the imaginary axis as well.
//! Units: s in 1/s (growth rate, angular frequency).

use crate::stability::linearized::Linearized;
use faer::{Mat, c64};

/// One root of a branch.
#[derive(Debug, Clone)]
pub struct Root {
    /// The eigenvalue s [1/s]: growth rate (real part) and angular frequency (imaginary part).
    pub s: c64,
    /// The shape: the state vector (largest entry 1).
    pub shape: Vec<c64>,
    /// Fixed-point iterations taken.
    pub iterations: usize,
    /// |s_k+1 - s_k| / max(|s|, 1) at the end.
    pub change: f64,
    /// Whether the change fell below the tolerance.
    pub converged: bool,
}

impl Root {
    /// Frequency [Hz].
    pub fn frequency_hz(&self) -> f64 {
        self.s.im.abs() / (2.0 * std::f64::consts::PI)
    }
    /// Damping ratio zeta = -Re s / |s| (positive: decaying).
    pub fn damping_ratio(&self) -> f64 {
        -self.s.re / self.s.norm().max(1e-300)
    }
}

/// The eigenvalues and shapes (state vectors, largest entry 1) of A + B G for G frozen at `s`. For a clamped wing
/// the force of the modal rates is taken as s G_qdot on the coordinates (the classical p-method, M s^2 + C s + K -
/// G_q - s G_qdot): the same roots where s is one, and a frozen problem whose heavily damped roots stay on their
/// branch (with the rates' force as a damping they jump to a neighbouring branch).
pub fn frozen_roots(w: &Linearized, g: &Mat<c64>, s: c64) -> Vec<(c64, Vec<c64>)> {
    let a = match w.layout {
        crate::stability::linearized::StateLayout::Clamped { modes: m } => {
            let gc = Mat::<c64>::from_fn(g.nrows(), g.ncols(), |i, j| {
                if j < m {
                    g[(i, j)] + s * g[(i, m + j)]
                } else {
                    c64::new(0.0, 0.0)
                }
            });
            w.system_matrix(&gc)
        }
        _ => w.system_matrix(g),
    };
    let n = a.nrows();
    let Ok(eig) = a.eigen() else {
        return Vec::new();
    };
    let (u, s) = (eig.U(), eig.S());
    (0..n)
        .map(|k| {
            let mut shape: Vec<c64> = (0..n).map(|i| u[(i, k)]).collect();
            normalize(&mut shape);
            (s.column_vector()[k], shape)
        })
        .collect()
}

/// Scale a shape so that its largest entry is 1.
fn normalize(x: &mut [c64]) {
    let big = x
        .iter()
        .copied()
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
        .unwrap_or(c64::new(1.0, 0.0));
    if big.norm() > 0.0 {
        for v in x.iter_mut() {
            *v /= big;
        }
    }
}

/// The modal assurance criterion |a^H b|^2 / (|a|^2 |b|^2) of two shapes.
pub fn mac(a: &[c64], b: &[c64]) -> f64 {
    let ab: c64 = a.iter().zip(b).map(|(x, y)| x.conj() * y).sum();
    let aa: f64 = a.iter().map(|x| x.norm_sqr()).sum();
    let bb: f64 = b.iter().map(|x| x.norm_sqr()).sum();
    ab.norm_sqr() / (aa * bb).max(1e-300)
}

/// The eigenvalue of the frozen problem at G(`s`) that continues the branch at `s` with shape `shape`: the
/// nearest in s, weighed with the shape correlation (1 - MAC counts as a relative distance of 1, so that two
/// branches of close frequency but different shape, a torsion and an in-plane bending, are told apart).
fn continue_branch(w: &Linearized, s: c64, shape: &[c64]) -> Option<(c64, Vec<c64>)> {
    let g = w.aerodynamic_matrix(s);
    let scale = s.norm().max(1.0);
    frozen_roots(w, &g, s)
        .into_iter()
        .filter(|(r, _)| r.im >= -1e-9 * scale)
        .min_by(|a, b| {
            let cost = |(r, v): &(c64, Vec<c64>)| {
                let d = (r - s).norm() / scale;
                let shape_term = if shape.is_empty() {
                    0.0
                } else {
                    1.0 - mac(v, shape)
                };
                d + 3.0 * shape_term
            };
            cost(a).total_cmp(&cost(b))
        })
}

/// The root of the branch that starts at `guess` [1/s] (upper half plane), with shape `like` to prefer (the
/// branch's shape at a neighbouring speed), to a relative change `tolerance`: the fixed point s = lambda(s) of
/// [`continue_branch`], two plain iterations and then the secant on f(s) = lambda(s) - s (heavily damped
/// branches, where the plain iteration does not contract).
pub fn root_near(
    w: &Linearized,
    guess: c64,
    like: Option<&[c64]>,
    tolerance: f64,
    max_iterations: usize,
) -> Root {
    let mut s = guess;
    let mut shape = like.map(|v| v.to_vec()).unwrap_or_default();
    let mut change = f64::INFINITY;
    // (s, f(s)) of the last iterate, for the secant
    let mut last: Option<(c64, c64)> = None;
    for it in 1..=max_iterations {
        let Some((r, v)) = continue_branch(w, s, &shape) else {
            break;
        };
        let f = r - s;
        let scale = s.norm().max(1.0);
        change = f.norm() / scale;
        shape = v;
        if change <= tolerance {
            return Root {
                s: r,
                shape,
                iterations: it,
                change,
                converged: true,
            };
        }
        let next = match last {
            Some((s0, f0)) if it > 2 && (f - f0).norm() > 1e-300 => s - f * (s - s0) / (f - f0),
            _ => r,
        };
        last = Some((s, f));
        // keep the secant step within the plain step's reach
        s = if (next - s).norm() > 4.0 * f.norm() {
            r
        } else {
            next
        };
    }
    Root {
        s,
        shape,
        iterations: max_iterations,
        change,
        converged: false,
    }
}
