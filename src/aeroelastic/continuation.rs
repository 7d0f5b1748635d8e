//! Continuation of a steady aeroelastic equilibrium along a load parameter lambda in (0, 1], and the static
//! divergence test along the path.
//!
//! A problem ([`Equilibrium`]) maps lambda to its condition (a clamped wing: the dynamic pressure lambda q_target,
//! speed sqrt(lambda) U; a trim: the load factor lambda on the elastic equations at the flight speed) and solves
//! its equilibrium from a guess. [`follow`] steps lambda from 0 to 1 (natural-parameter continuation, Keller 1977):
//! the guess of each step is the secant predictor through the last two converged states; a step whose Newton fails
//! is halved, a step that converges in few iterations lets the next one grow.
//!
//! At every converged point the problem returns its aeroelastic stiffness in the elastic coordinates, normalized by
//! the structure's own tangent so that it is the identity without air at the deformed state (ROM: L^-1 (dK/dq -
//! dQ/dq) L^-T with L L^T = dK/dq; full order: I - Phi^T M K_T^-1 dF/dq through the modes). Its lowest real
//! eigenvalue mu (the stiffness ratio) falls from 1 toward 0 as the air softens the structure and crosses zero at
//! static divergence, where K_s - q K_a turns singular. The structure's own tangent is checked apart: when it loses
//! positive definiteness the structure model fails by itself (buckling, or a reduced-order model driven beyond the
//! range its polynomials hold), which is named as such ([`AeroelasticError::StructuralInstability`]), not as a
//! divergence. mu is linear in the dynamic pressure for a
//! linear structure in linear flow, so the divergence pressure is located by the linear trend of mu between the
//! last two points (interpolated when mu changed sign, extrapolated when Newton failed with mu falling toward zero).
//! An equilibrium with mu <= 0 lies on the unstable branch: it is never returned as the result unless the caller
//! asks for it ([`ContinuationOptions::allow_unstable`]), and then labelled.

use crate::aeroelastic::AeroelasticError;
use crate::progress::Progress;
use faer::Mat;

/// The physical condition of a path parameter value.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Condition {
    /// Path parameter lambda (0 unloaded, 1 the target).
    pub lambda: f64,
    /// Speed [m/s].
    pub speed_m_s: f64,
    /// Dynamic pressure [Pa].
    pub dynamic_pressure_pa: f64,
    /// Factor on the external loads of the elastic equations (1 but in a load-factor homotopy).
    pub load_factor: f64,
}

/// Quantities a path and a comparison report at every converged point.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct PathSummary {
    /// Vertical deflection of each reported tip [m], `b` (z).
    pub tip_deflection_m: Vec<f64>,
    /// Twist of each reported tip [deg]: the rotation about the body y axis, nose up positive.
    pub tip_twist_deg: Vec<f64>,
    /// Lift [N]: the aerodynamic force normal to the stream in the x-z plane (free stream -x_b rotated by the
    /// angle of attack), the real surfaces only.
    pub lift_n: f64,
    /// Bending moment at the root [N m]: the moment about the stream direction (roll axis) that the clamp or the
    /// body supplies, the aerodynamic, gravity and thrust loads of the structure about the body origin.
    pub root_bending_n_m: f64,
}

/// The aeroelastic stiffness of the elastic coordinates at an equilibrium, normalized to the identity without
/// air (row-major, n x n), with a name per coordinate.
#[derive(Debug, Clone)]
pub struct Stiffness {
    /// The normalized stiffness.
    pub matrix: Mat<f64>,
    /// A name per coordinate ("mode 3 (torsion)").
    pub coordinates: Vec<String>,
}

/// The lowest real eigenvalue of a normalized stiffness and what it is made of.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LowestStiffness {
    /// The stiffness ratio mu (1 without air, 0 at divergence).
    pub ratio: f64,
    /// The coordinates of its eigenvector that carry at least a tenth of its squared norm, largest first, with
    /// their shares.
    pub content: Vec<(String, f64)>,
}

impl LowestStiffness {
    /// "torsion of the wing"-style words: the dominant coordinates with their shares.
    pub fn describe(&self) -> String {
        self.content
            .iter()
            .map(|(name, share)| format!("{name} {:.0} %", 100.0 * share))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl Stiffness {
    /// The lowest real eigenvalue (by value; eigenvalues whose imaginary part exceeds 1e-9 of their modulus are
    /// complex pairs and skipped) and its eigenvector's content. `None` for an empty or defective matrix.
    pub fn lowest(&self) -> Option<LowestStiffness> {
        let n = self.matrix.nrows();
        if n == 0 || (0..n).any(|i| (0..n).any(|j| !self.matrix[(i, j)].is_finite())) {
            return None;
        }
        let eig = self.matrix.as_ref().eigen().ok()?;
        let vals = eig.S();
        let vecs = eig.U();
        let mut best: Option<(usize, f64)> = None;
        for k in 0..n {
            let v = vals[k];
            if v.im.abs() > 1e-9 * v.norm().max(1e-300) {
                continue;
            }
            if best.is_none_or(|(_, b)| v.re < b) {
                best = Some((k, v.re));
            }
        }
        let (k, ratio) = best?;
        let w: Vec<f64> = (0..n).map(|i| vecs[(i, k)].norm_sqr()).collect();
        let total: f64 = w.iter().sum::<f64>().max(1e-300);
        let mut content: Vec<(String, f64)> = self
            .coordinates
            .iter()
            .zip(&w)
            .map(|(c, v)| (c.clone(), v / total))
            .filter(|(_, s)| *s >= 0.1)
            .collect();
        content.sort_by(|a, b| b.1.total_cmp(&a.1));
        Some(LowestStiffness { ratio, content })
    }
}

/// A converged equilibrium of a problem.
#[derive(Debug, Clone)]
pub struct Solved<S> {
    /// The problem's state (unknowns and whatever its evaluation needs again).
    pub state: S,
    /// Newton iterations taken.
    pub iterations: usize,
    /// Residual evaluations (lattice solves), Jacobians and the stiffness included.
    pub evaluations: usize,
    /// The normalized aeroelastic stiffness at the solution.
    pub stiffness: Stiffness,
    /// The structure's own tangent stiffness, normalized alike (without the aerodynamic stiffness): when its
    /// lowest eigenvalue falls to zero too, the structure model itself loses stability (buckling, or a
    /// reduced-order model beyond its range), not the air.
    pub structural: Option<Stiffness>,
    /// What the path reports.
    pub summary: PathSummary,
}

/// A steady aeroelastic equilibrium along the path parameter lambda.
pub trait Equilibrium {
    /// The state of a solution (unknowns and what predicts the next).
    type State: Clone;
    /// The condition at `lambda`.
    fn condition(&self, lambda: f64) -> Condition;
    /// The state at lambda = 0, the guess of the first step.
    fn unloaded(&self) -> Self::State;
    /// The secant predictor: `newer + ratio (newer - older)`.
    fn extrapolate(&self, older: &Self::State, newer: &Self::State, ratio: f64) -> Self::State;
    /// Solve at `lambda` from `guess`. A Newton failure ([`AeroelasticError::DidNotConverge`] or
    /// [`AeroelasticError::Singular`]) makes the continuation cut its step; any other error ends it.
    fn solve(
        &mut self,
        lambda: f64,
        guess: &Self::State,
        progress: &dyn Progress,
    ) -> Result<Solved<Self::State>, AeroelasticError>;
}

/// Step control of [`follow`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuationOptions {
    /// First step in lambda (1: try the target directly, cutting back on failure).
    pub first_step: f64,
    /// Largest step.
    pub max_step: f64,
    /// Smallest step: below it the continuation stops and says where.
    pub min_step: f64,
    /// Growth of the step after an easy one.
    pub growth: f64,
    /// A step that converges in at most this many Newton iterations is easy.
    pub easy_iterations: usize,
    /// Return an equilibrium past divergence (labelled unstable) instead of the divergence error.
    pub allow_unstable: bool,
    /// Stop at a static divergence or a structural instability (a clamped wing). Off, the stiffness ratios are
    /// only reported: in a trim the elastic block's stiffness holds the trim variables fixed, so its zero is not
    /// the free aircraft's loss of a trim (whose stability is a dynamic question).
    pub check_stability: bool,
}

impl ContinuationOptions {
    /// A clamped wing: four steps to start with (the path is worth seeing), growing to half the range.
    pub fn clamped() -> Self {
        Self {
            first_step: 0.25,
            max_step: 0.5,
            min_step: 1.0 / 1024.0,
            growth: 1.6,
            easy_iterations: 4,
            allow_unstable: false,
            check_stability: true,
        }
    }

    /// A trim: the target first, cut back when Newton fails there.
    pub fn trim() -> Self {
        Self {
            first_step: 1.0,
            max_step: 1.0,
            check_stability: false,
            ..Self::clamped()
        }
    }
}

/// One converged point of the path.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PathPoint {
    /// Where.
    pub condition: Condition,
    /// Newton iterations.
    pub iterations: usize,
    /// Residual evaluations (lattice solves).
    pub evaluations: usize,
    /// The lowest real eigenvalue of the normalized aeroelastic stiffness (`None`: none real).
    pub lowest_stiffness: Option<LowestStiffness>,
    /// The lowest real eigenvalue of the structure's own normalized tangent (without the air), when known.
    pub structural_stiffness: Option<f64>,
    /// What the point reports.
    pub summary: PathSummary,
    /// Wall time of the step [s].
    pub seconds: f64,
}

impl PathPoint {
    /// One line for a log: speed, load factor, tips, twist, iterations and the stiffness ratio.
    pub fn describe(&self) -> String {
        let c = &self.condition;
        let list = |v: &[f64], unit: &str| {
            v.iter()
                .map(|x| format!("{x:.4}{unit}"))
                .collect::<Vec<_>>()
                .join(" ")
        };
        format!(
            "  path: U {:.3} m/s (q {:.1} Pa, load factor {:.3}): tip {} twist {} lift {:.4} N, {} iterations, \
             stiffness ratio {}{}",
            c.speed_m_s,
            c.dynamic_pressure_pa,
            c.load_factor,
            list(&self.summary.tip_deflection_m, " m"),
            list(&self.summary.tip_twist_deg, " deg"),
            self.summary.lift_n,
            self.iterations,
            match &self.lowest_stiffness {
                Some(l) => format!("{:.4} ({})", l.ratio, l.describe()),
                None => "-".into(),
            },
            match self.structural_stiffness {
                Some(v) => format!(", structure alone {v:.4}"),
                None => String::new(),
            }
        )
    }
}

/// A followed path: its points, the last solution (at lambda = 1 unless the path ended in divergence with
/// `allow_unstable`), and the step cutbacks.
#[derive(Debug, Clone)]
pub struct Path<S> {
    /// Converged points, lambda increasing.
    pub points: Vec<PathPoint>,
    /// The solution at lambda = 1.
    pub last: Solved<S>,
    /// Steps cut back.
    pub cutbacks: usize,
    /// Set when the last solution lies past static divergence (only with `allow_unstable`).
    pub unstable: Option<Divergence>,
}

/// Where the stiffness ratio reaches zero.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Divergence {
    /// Dynamic pressure [Pa] and speed [m/s] of the zero.
    pub dynamic_pressure_pa: f64,
    pub speed_m_s: f64,
    /// The lowest stiffness at the point that revealed it.
    pub mode: LowestStiffness,
    /// True when the zero lies between two converged points (interpolated), false when extrapolated from the
    /// trend before Newton failed.
    pub bracketed: bool,
}

fn is_newton_failure(e: &AeroelasticError) -> bool {
    matches!(
        e,
        AeroelasticError::DidNotConverge { .. } | AeroelasticError::Singular { .. }
    )
}

/// The path parameter where the stiffness ratio of a stable point (l0, mu0 > 0) reaches zero if the aerodynamic
/// stiffness grows in proportion to lambda from there on: N = I - lambda B gives mu = 1 - lambda b, so the zero is
/// at l0 / (1 - mu0). Lambda is proportional to the dynamic pressure on a clamped wing's path and to the load
/// factor on a trim's, so at small deformation this is the linear divergence of the undeformed structure; unlike a
/// trend through a point past the zero, it needs no equilibrium of the unstable side.
fn tangent_zero(l0: f64, mu0: f64) -> Option<f64> {
    (mu0 > 0.0 && mu0 < 1.0).then(|| l0 / (1.0 - mu0))
}

/// The path parameter where the stiffness ratio, linear in it through (l0, mu0) and (l1, mu1), is zero.
fn zero_of(q0: f64, mu0: f64, q1: f64, mu1: f64) -> Option<f64> {
    let slope = (mu1 - mu0) / (q1 - q0);
    (slope < 0.0 && slope.is_finite()).then(|| q1 - mu1 / slope)
}

/// Follow `problem` from lambda = 0 to 1 (see the module docs). `progress` advances by one per converged point
/// (its length is reset by the Newton solves below it).
pub fn follow<E: Equilibrium>(
    problem: &mut E,
    options: ContinuationOptions,
    progress: &dyn Progress,
) -> Result<Path<E::State>, AeroelasticError> {
    if !(options.first_step > 0.0 && options.min_step > 0.0 && options.max_step >= options.min_step)
    {
        return Err(AeroelasticError::Input(format!(
            "continuation steps must be positive: first {}, smallest {}, largest {}",
            options.first_step, options.min_step, options.max_step
        )));
    }
    let mut points: Vec<PathPoint> = Vec::new();
    // the last two converged (lambda, state), the newer last
    let mut older: Option<(f64, E::State)> = None;
    let mut newer: (f64, E::State) = (0.0, problem.unloaded());
    let mut step = options.first_step.min(1.0);
    let mut cutbacks = 0;
    loop {
        let lambda = (newer.0 + step).min(1.0);
        let guess = match &older {
            Some((l0, s0)) => {
                problem.extrapolate(s0, &newer.1, (lambda - newer.0) / (newer.0 - l0))
            }
            None => newer.1.clone(),
        };
        let t0 = std::time::Instant::now();
        progress.set_message(&format!("lambda {lambda:.4}"));
        match problem.solve(lambda, &guess, progress) {
            Ok(sol) => {
                let condition = problem.condition(lambda);
                let lowest = sol.stiffness.lowest();
                let point = PathPoint {
                    condition,
                    iterations: sol.iterations,
                    evaluations: sol.evaluations,
                    lowest_stiffness: lowest.clone(),
                    structural_stiffness: sol
                        .structural
                        .as_ref()
                        .and_then(|k| k.lowest())
                        .map(|l| l.ratio),

                    summary: sol.summary.clone(),
                    seconds: t0.elapsed().as_secs_f64(),
                };
                let structural = sol.structural.as_ref().and_then(|k| k.lowest());
                if let Some(st) = structural.as_ref().filter(|l| l.ratio <= 0.0)
                    && options.check_stability
                    && !options.allow_unstable
                {
                    let last_stable = points.last().map(|p| p.condition);
                    return Err(AeroelasticError::StructuralInstability {
                        speed_m_s: condition.speed_m_s,
                        load_factor: condition.load_factor,
                        ratio: st.ratio,
                        mode_shape_summary: st.describe(),
                        tips_m: sol.summary.tip_deflection_m.clone(),
                        last_stable_speed_m_s: last_stable.map_or(0.0, |c| c.speed_m_s),
                    });
                }
                if let Some(low) = lowest
                    .as_ref()
                    .filter(|l| l.ratio <= 0.0 && options.check_stability)
                {
                    // past divergence: locate the zero between the last stable point and this one by the linear
                    // trend of mu in lambda, tightening the bracket with stable points just short of the zero
                    let (mut l0, mut mu0) = points
                        .last()
                        .and_then(|p| {
                            p.lowest_stiffness
                                .as_ref()
                                .map(|l| (p.condition.lambda, l.ratio))
                        })
                        .unwrap_or((0.0, 1.0));
                    let (mut l1, mut mu1) = (lambda, low.ratio);
                    let mut mode = low.clone();
                    for _ in 0..4 {
                        let Some(ld) = zero_of(l0, mu0, l1, mu1) else {
                            break;
                        };
                        if l1 - l0 <= 0.005 * ld || newer.0 != l0 {
                            break;
                        }
                        // from the last stable state itself: a secant predictor this close to a singular
                        // tangent can throw Newton onto another branch
                        let lt = l0 + 0.8 * (ld - l0);
                        let Ok(st) = problem.solve(lt, &newer.1, progress) else {
                            break;
                        };
                        let Some(lo) = st.stiffness.lowest() else {
                            break;
                        };
                        if lo.ratio >= mu0 {
                            // not the branch that was softening toward the zero
                            break;
                        }
                        if lo.ratio > 0.0 {
                            let pt = PathPoint {
                                condition: problem.condition(lt),
                                iterations: st.iterations,
                                evaluations: st.evaluations,
                                lowest_stiffness: Some(lo.clone()),
                                structural_stiffness: st
                                    .structural
                                    .as_ref()
                                    .and_then(|k| k.lowest())
                                    .map(|l| l.ratio),
                                summary: st.summary.clone(),
                                seconds: 0.0,
                            };
                            progress.note(&pt.describe());
                            points.push(pt);
                            newer = (lt, st.state);
                            (l0, mu0) = (lt, lo.ratio);
                            mode = lo;
                        } else {
                            (l1, mu1) = (lt, lo.ratio);
                        }
                    }
                    // the stable side's tangent prediction where it falls inside the bracket, else the trend
                    let ld = tangent_zero(l0, mu0)
                        .filter(|l| *l >= l0 && *l <= l1)
                        .or_else(|| zero_of(l0, mu0, l1, mu1))
                        .unwrap_or(l1);
                    let at = problem.condition(ld);
                    let div = Divergence {
                        dynamic_pressure_pa: at.dynamic_pressure_pa,
                        speed_m_s: at.speed_m_s,
                        mode,
                        bracketed: true,
                    };
                    if options.allow_unstable && lambda >= 1.0 {
                        points.push(point);
                        return Ok(Path {
                            points,
                            last: sol,
                            cutbacks,
                            unstable: Some(div),
                        });
                    }
                    if !options.allow_unstable {
                        return Err(AeroelasticError::StaticDivergence {
                            dynamic_pressure_pa: div.dynamic_pressure_pa,
                            speed_m_s: div.speed_m_s,
                            load_factor: at.load_factor,
                            mode_shape_summary: div.mode.describe(),
                            last_stable_speed_m_s: problem.condition(l0).speed_m_s,
                            structure_alone: points.last().and_then(|p| p.structural_stiffness),
                            bracketed: true,
                        });
                    }
                }
                if lambda < 1.0 || !points.is_empty() {
                    progress.note(&point.describe());
                }
                points.push(point);
                progress.inc(1);
                if lambda >= 1.0 {
                    return Ok(Path {
                        points,
                        last: sol,
                        cutbacks,
                        unstable: None,
                    });
                }
                if sol.iterations <= options.easy_iterations {
                    step = (step * options.growth).min(options.max_step);
                }
                older = Some(std::mem::replace(&mut newer, (lambda, sol.state)));
            }
            Err(e) if is_newton_failure(&e) => {
                step *= 0.5;
                cutbacks += 1;
                if step >= options.min_step {
                    continue;
                }
                // Newton gave up: divergence when the stiffness ratio was falling toward zero just ahead
                let tried = (newer.0 + 2.0 * step).min(1.0);
                let trend: Vec<(f64, f64)> = points
                    .iter()
                    .rev()
                    .take(2)
                    .filter_map(|p| {
                        p.lowest_stiffness
                            .as_ref()
                            .map(|l| (p.condition.lambda, l.ratio))
                    })
                    .collect();
                if let [(l1, mu1), (l0, mu0)] = trend[..]
                    && options.check_stability
                    && let Some(ld) = zero_of(l0, mu0, l1, mu1)
                    && mu1 < 0.2
                    && ld <= tried + 4.0 * (tried - l1)
                {
                    let ld = tangent_zero(l1, mu1).filter(|l| *l >= l1).unwrap_or(ld);
                    let mode = points
                        .last()
                        .and_then(|p| p.lowest_stiffness.clone())
                        .unwrap_or(LowestStiffness {
                            ratio: mu1,
                            content: Vec::new(),
                        });
                    let at = problem.condition(ld.max(l1));
                    return Err(AeroelasticError::StaticDivergence {
                        dynamic_pressure_pa: at.dynamic_pressure_pa,
                        speed_m_s: at.speed_m_s,
                        load_factor: at.load_factor,
                        mode_shape_summary: mode.describe(),
                        last_stable_speed_m_s: problem.condition(l1).speed_m_s,
                        structure_alone: points.last().and_then(|p| p.structural_stiffness),
                        bracketed: false,
                    });
                }
                let at = problem.condition(newer.0);
                return Err(AeroelasticError::ContinuationStalled {
                    speed_m_s: at.speed_m_s,
                    load_factor: at.load_factor,
                    lambda: newer.0,
                    stiffness_ratio: points
                        .last()
                        .and_then(|p| p.lowest_stiffness.as_ref().map(|l| l.ratio)),
                    reason: e.to_string(),
                });
            }
            Err(e) => return Err(e),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A one-coordinate wing in torsion: k theta - q a (theta + theta0) - c theta^3 ... = 0 with a linear
    /// structure (c = 0) diverges at q_D = k / a.
    struct Torsion {
        k: f64,
        a: f64,
        theta0: f64,
        q_target: f64,
        cubic: f64,
    }

    impl Equilibrium for Torsion {
        type State = f64;
        fn condition(&self, lambda: f64) -> Condition {
            Condition {
                lambda,
                speed_m_s: (2.0 * lambda * self.q_target).sqrt(),
                dynamic_pressure_pa: lambda * self.q_target,
                load_factor: 1.0,
            }
        }
        fn unloaded(&self) -> f64 {
            0.0
        }
        fn extrapolate(&self, older: &f64, newer: &f64, ratio: f64) -> f64 {
            newer + ratio * (newer - older)
        }
        fn solve(
            &mut self,
            lambda: f64,
            guess: &f64,
            _progress: &dyn Progress,
        ) -> Result<Solved<f64>, AeroelasticError> {
            let q = lambda * self.q_target;
            let r = |t: f64| q * self.a * (t + self.theta0) - self.k * t - self.cubic * t.powi(3);
            let dr = |t: f64| q * self.a - self.k - 3.0 * self.cubic * t * t;
            let mut t = *guess;
            for it in 0..8 {
                if r(t).abs() < 1e-12 {
                    let mut matrix = Mat::zeros(1, 1);
                    matrix[(0, 0)] = -dr(t) / self.k;
                    return Ok(Solved {
                        state: t,
                        iterations: it,
                        evaluations: it + 1,
                        stiffness: Stiffness {
                            matrix,
                            coordinates: vec!["torsion".into()],
                        },
                        structural: None,
                        summary: PathSummary {
                            tip_twist_deg: vec![t.to_degrees()],
                            ..Default::default()
                        },
                    });
                }
                t -= r(t) / dr(t);
            }
            Err(AeroelasticError::DidNotConverge {
                problem: "test",
                iterations: 8,
                worst: "torsion".into(),
                residual: r(t).abs(),
                tolerance: 1e-12,
            })
        }
    }

    #[test]
    fn follows_a_path_and_grows_its_step() {
        let mut p = Torsion {
            k: 1.0,
            a: 0.5,
            theta0: 0.01,
            q_target: 1.0,
            cubic: 0.0,
        };
        let path = follow(
            &mut p,
            ContinuationOptions::clamped(),
            &crate::progress::Silent,
        )
        .unwrap();
        assert!(
            (path.last.state - 0.01 * 0.5 / 0.5).abs() < 1e-10,
            "{}",
            path.last.state
        );
        assert!(
            path.points.len() >= 3 && path.points.len() <= 4,
            "{:?}",
            path.points.len()
        );
        let mu = path
            .points
            .last()
            .unwrap()
            .lowest_stiffness
            .as_ref()
            .unwrap()
            .ratio;
        assert!((mu - 0.5).abs() < 1e-12);
    }

    #[test]
    fn names_divergence_instead_of_returning_the_unstable_branch() {
        // q_D = 2; the target 3 has a linear equilibrium theta = q a theta0 / (k - q a) < 0: unstable
        let mut p = Torsion {
            k: 1.0,
            a: 0.5,
            theta0: 0.01,
            q_target: 3.0,
            cubic: 0.0,
        };
        let e = follow(
            &mut p,
            ContinuationOptions::clamped(),
            &crate::progress::Silent,
        )
        .unwrap_err();
        match e {
            AeroelasticError::StaticDivergence {
                dynamic_pressure_pa,
                ..
            } => assert!(
                (dynamic_pressure_pa - 2.0).abs() < 1e-9,
                "{dynamic_pressure_pa}"
            ),
            other => panic!("{other}"),
        }
        let mut opts = ContinuationOptions::clamped();
        opts.allow_unstable = true;
        let path = follow(&mut p, opts, &crate::progress::Silent).unwrap();
        let div = path.unstable.expect("labelled unstable");
        assert!((div.dynamic_pressure_pa - 2.0).abs() < 1e-9);
        assert!(path.last.state < 0.0);
    }
}
