//! Aerodynamic coupling points carried by the structure through rigid bars: each point (a vortex-lattice corner,
//! a load point) is attached to one grid of the reduced-order model and moves with that grid's translation and
//! rotation,
//!   x(q) = x_g + u_g(q) + R_g(q) r,   R_g = exp(psi_g(q)),   r = x0 - x_g (the undeformed arm),
//! all in the body frame `b`. Its Jacobian is dx/dq = du_g/dq - skew(R_g r) T(psi_g) dpsi_g/dq (spins are spatial,
//! T the tangent operator of `math::rotation`), so a force f at the point does the virtual work of the generalized
//! force [f, x x f, (dx/dq)^T f] on w = [V, Omega, qdot], and the point's velocity relative to the air at rest in
//! `g`, in `b` components, is V + Omega x x + (dx/dq) qdot. Loads and motion go through the same Jacobian:
//! the transfer is work-conserving.

use super::field_rows::FieldRows;
use crate::math::rotation::{exp_so3, tangent};
use crate::math::{Vec3, skew};
use crate::rom::model::ReducedModel;

/// Why points could not be attached.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CouplingError {
    #[error("no grid to attach to: the model has none or the candidate list is empty")]
    NoGrid,
    #[error("grid index {index} is beyond the model's {grids} grids")]
    GridIndex { index: usize, grids: usize },
    #[error("{points} points but {grids} grid indices")]
    Count { points: usize, grids: usize },
}

/// Points attached to grids of a reduced-order model.
#[derive(Debug, Clone)]
pub struct CouplingPoints {
    m: usize,
    /// Carrying grid position x_g [m] and arm r [m] of each point, `b`.
    carrier: Vec<(Vec3, Vec3)>,
    /// Per point: its grid's translation rows then rotation rows (6 rows).
    rows: FieldRows,
}

/// The points at one (q, qdot).
#[derive(Debug, Clone)]
pub struct CoupledState {
    /// Positions x(q) [m], `b`.
    pub position: Vec<Vec3>,
    /// dx/dq per point, 3 x m row-major.
    pub jacobian: Vec<Vec<f64>>,
    /// Velocities of the points relative to the body frame, (dx/dq) qdot [m/s], `b`.
    pub elastic_velocity: Vec<Vec3>,
}

fn check_indices(rom: &ReducedModel, grid: &[usize]) -> Result<(), CouplingError> {
    match grid.iter().find(|&&g| g >= rom.grids.len()) {
        Some(&index) => Err(CouplingError::GridIndex {
            index,
            grids: rom.grids.len(),
        }),
        None => Ok(()),
    }
}

impl CouplingPoints {
    /// Attach each of `points` [m, `b`, undeformed] to the nearest of the `candidates` grids (indices into
    /// `rom.grids`; all grids when empty). Returns the points and, per point, the chosen grid index.
    pub fn attach_to_nearest(
        rom: &ReducedModel,
        points: &[Vec3],
        candidates: &[usize],
    ) -> Result<(Self, Vec<usize>), CouplingError> {
        let all: Vec<usize>;
        let cand = if candidates.is_empty() {
            all = (0..rom.grids.len()).collect();
            &all
        } else {
            candidates
        };
        check_indices(rom, cand)?;
        let gx = |g: usize| Vec3::from(rom.grids[g].x);
        let mut chosen = Vec::with_capacity(points.len());
        for p in points {
            let g = cand
                .iter()
                .copied()
                .min_by(|&a, &b| (gx(a) - p).norm().total_cmp(&(gx(b) - p).norm()))
                .ok_or(CouplingError::NoGrid)?;
            chosen.push(g);
        }
        Ok((Self::attach(rom, points, &chosen)?, chosen))
    }

    /// Attach point k of `points` [m, `b`, undeformed] to grid `grid[k]` (an index into `rom.grids`).
    pub fn attach(
        rom: &ReducedModel,
        points: &[Vec3],
        grid: &[usize],
    ) -> Result<Self, CouplingError> {
        if points.len() != grid.len() {
            return Err(CouplingError::Count {
                points: points.len(),
                grids: grid.len(),
            });
        }
        check_indices(rom, grid)?;
        let mut rows = Vec::with_capacity(6 * points.len());
        let mut carrier = Vec::with_capacity(points.len());
        for (p, &g) in points.iter().zip(grid) {
            let xg = Vec3::from(rom.grids[g].x);
            carrier.push((xg, p - xg));
            rows.extend(6 * g..6 * g + 6);
        }
        Ok(CouplingPoints {
            m: rom.m(),
            carrier,
            rows: FieldRows::new(rom, &rows),
        })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.carrier.len()
    }

    /// True when there are no points.
    pub fn is_empty(&self) -> bool {
        self.carrier.is_empty()
    }

    /// Positions, Jacobians and elastic velocities at (q, qdot).
    pub fn state(&self, q: &[f64], qdot: &[f64]) -> CoupledState {
        let m = self.m;
        let f = self.rows.evaluate(q, qdot);
        let mut position = Vec::with_capacity(self.len());
        let mut jacobian = Vec::with_capacity(self.len());
        let mut elastic_velocity = Vec::with_capacity(self.len());
        for (k, (xg, r)) in self.carrier.iter().enumerate() {
            let row = 6 * k;
            let u = Vec3::from_fn(|i, _| f.value[row + i]);
            let psi = Vec3::from_fn(|i, _| f.value[row + 3 + i]);
            let rr = exp_so3(&psi) * r;
            let lever = -skew(&rr) * tangent(&psi);
            let mut jac = vec![0.0; 3 * m];
            for i in 0..3 {
                for p in 0..m {
                    let rot: f64 = (0..3)
                        .map(|j| lever[(i, j)] * f.jacobian[(row + 3 + j, p)])
                        .sum();
                    jac[i * m + p] = f.jacobian[(row + i, p)] + rot;
                }
            }
            let v = Vec3::from_fn(|i, _| (0..m).map(|p| jac[i * m + p] * qdot[p]).sum());
            position.push(xg + u + rr);
            jacobian.push(jac);
            elastic_velocity.push(v);
        }
        CoupledState {
            position,
            jacobian,
            elastic_velocity,
        }
    }

    /// Generalized force on w = [V, Omega, qdot] of forces `f[k]` [N, `b`] at the points in state `s`:
    /// [sum f, sum x x f, sum (dx/dq)^T f].
    pub fn generalized_force(&self, s: &CoupledState, f: &[Vec3]) -> Vec<f64> {
        let m = self.m;
        let mut out = vec![0.0; 6 + m];
        for ((x, jac), fk) in s.position.iter().zip(&s.jacobian).zip(f) {
            let mo = x.cross(fk);
            for i in 0..3 {
                out[i] += fk[i];
                out[3 + i] += mo[i];
            }
            for p in 0..m {
                out[6 + p] += (0..3).map(|i| jac[i * m + p] * fk[i]).sum::<f64>();
            }
        }
        out
    }
}
