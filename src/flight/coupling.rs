//! Aerodynamic coupling points carried by the structure through rigid bars: each point (a vortex-lattice corner,
//! a load point) is attached to one grid of the reduced-order model and moves with that grid's translation and
//! rotation,
//!   x(q) = x_g + u_g(q) + R_g(q) r,   R_g = exp(psi_g(q)),   r = x0 - x_g (the undeformed arm),
//! all in the body frame `b`. Its Jacobian is dx/dq = du_g/dq - skew(R_g r) T(psi_g) dpsi_g/dq (spins are spatial,
//! T the tangent operator of `math::rotation`), so a force f at the point does the virtual work of the generalized
//! force [f, x x f, (dx/dq)^T f] on w = [V, Omega, qdot], and the point's velocity relative to the air at rest in
//! `g`, in `b` components, is V + Omega x x + (dx/dq) qdot. Loads and motion go through the same Jacobian:
//! the transfer is work-conserving. Points sharing a grid share one evaluation of its six field rows. A point
//! may also move on its bar (an all-moving surface turning about a hinge carried by the grid): then r = x0(t) - x_g
//! with x0 its undeformed position and the velocity gains R_g dx0/dt.

use super::field_rows::FieldRows;
use super::point_jacobians::PointJacobians;
use crate::math::rotation::{exp_so3, tangent};
use crate::math::{Mat3, Vec3, skew};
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
    /// Per point: the index of its grid among `grids` and the undeformed arm r [m], `b`.
    points: Vec<(usize, Vec3)>,
    /// The distinct carrying grids: index into the ROM's grids and undeformed position x_g [m], `b`.
    grids: Vec<(usize, Vec3)>,
    /// Per distinct grid: its translation rows then rotation rows (6 rows), evaluated once for all its points.
    rows: FieldRows,
}

/// The points at one (q, qdot).
#[derive(Debug, Clone)]
pub struct CoupledState {
    /// Positions x(q) [m], `b`.
    pub position: Vec<Vec3>,
    /// dx/dq per point, 3 x m row-major.
    pub jacobian: PointJacobians,
    /// Velocities of the points relative to the body frame [m/s], `b`: (dx/dq) qdot, plus R_g rdot for a moving
    /// arm.
    pub elastic_velocity: Vec<Vec3>,
    /// Rotation R_g(q) of each point's grid (maps the undeformed to the deformed directions), `b`.
    pub rotation: Vec<Mat3>,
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

/// For each of `points` [m, `b`], the nearest of the `candidates` grids (indices into `rom.grids`; all grids when
/// empty).
pub fn nearest_grids(
    rom: &ReducedModel,
    points: &[Vec3],
    candidates: &[usize],
) -> Result<Vec<usize>, CouplingError> {
    let positions: Vec<Vec3> = rom.grids.iter().map(|g| Vec3::from(g.x)).collect();
    nearest_of(&positions, points, candidates)
}

/// The rule of [`nearest_grids`] on any grid set (the reduced-order model's or the finite-element structure's):
/// for each of `points` [m, `b`], the index of the nearest of the `candidates` among the grid positions
/// `positions` [m, `b`] (all of them when empty; ties go to the first candidate).
pub fn nearest_of(
    positions: &[Vec3],
    points: &[Vec3],
    candidates: &[usize],
) -> Result<Vec<usize>, CouplingError> {
    let all: Vec<usize>;
    let cand = if candidates.is_empty() {
        all = (0..positions.len()).collect();
        &all
    } else {
        candidates
    };
    if let Some(&index) = cand.iter().find(|&&g| g >= positions.len()) {
        return Err(CouplingError::GridIndex {
            index,
            grids: positions.len(),
        });
    }
    points
        .iter()
        .map(|p| {
            cand.iter()
                .copied()
                .min_by(|&a, &b| {
                    (positions[a] - p)
                        .norm()
                        .total_cmp(&(positions[b] - p).norm())
                })
                .ok_or(CouplingError::NoGrid)
        })
        .collect()
}

impl CouplingPoints {
    /// Attach each of `points` [m, `b`, undeformed] to the nearest of the `candidates` grids (indices into
    /// `rom.grids`; all grids when empty). Returns the points and, per point, the chosen grid index.
    pub fn attach_to_nearest(
        rom: &ReducedModel,
        points: &[Vec3],
        candidates: &[usize],
    ) -> Result<(Self, Vec<usize>), CouplingError> {
        let chosen = nearest_grids(rom, points, candidates)?;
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
        let mut slot = vec![usize::MAX; rom.grids.len()];
        let mut grids = Vec::new();
        let mut out = Vec::with_capacity(points.len());
        for (p, &g) in points.iter().zip(grid) {
            if slot[g] == usize::MAX {
                slot[g] = grids.len();
                grids.push((g, Vec3::from(rom.grids[g].x)));
            }
            out.push((slot[g], p - grids[slot[g]].1));
        }
        let rows: Vec<usize> = grids.iter().flat_map(|&(g, _)| 6 * g..6 * g + 6).collect();
        Ok(CouplingPoints {
            m: rom.m(),
            points: out,
            grids,
            rows: FieldRows::new(rom, &rows),
        })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// True when there are no points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Undeformed positions [m] of the points, `b`.
    pub fn undeformed(&self) -> Vec<Vec3> {
        self.points
            .iter()
            .map(|(g, r)| self.grids[*g].1 + r)
            .collect()
    }

    /// Index into the ROM's grids of the grid that carries point `k`.
    pub fn grid_of(&self, k: usize) -> usize {
        self.grids[self.points[k].0].0
    }

    /// Positions, Jacobians and elastic velocities at (q, qdot), the points on their undeformed arms.
    pub fn state(&self, q: &[f64], qdot: &[f64]) -> CoupledState {
        self.evaluate(q, qdot, None)
    }

    /// As [`CouplingPoints::state`], with the points' undeformed positions `x0` [m] moving at `x0_rate` [m/s]
    /// (`b`; e.g. an all-moving surface turning about its hinge on the carrying bar): arm r = x0 - x_g.
    pub fn state_moving(
        &self,
        q: &[f64],
        qdot: &[f64],
        x0: &[Vec3],
        x0_rate: &[Vec3],
    ) -> CoupledState {
        self.evaluate(q, qdot, Some((x0, x0_rate)))
    }

    fn evaluate(
        &self,
        q: &[f64],
        qdot: &[f64],
        moving: Option<(&[Vec3], &[Vec3])>,
    ) -> CoupledState {
        let m = self.m;
        let f = self.rows.evaluate(q, qdot);
        // per grid: translation u, rotation R, tangent T, the rotation rows' Jacobian
        let per_grid: Vec<(Vec3, Mat3, Mat3)> = (0..self.grids.len())
            .map(|g| {
                let row = 6 * g;
                let u = Vec3::from_fn(|i, _| f.value[row + i]);
                let psi = Vec3::from_fn(|i, _| f.value[row + 3 + i]);
                (u, exp_so3(&psi), tangent(&psi))
            })
            .collect();
        let n = self.len();
        let mut position = Vec::with_capacity(n);
        let mut jacobian = PointJacobians::with_capacity(m, n);
        let mut elastic_velocity = Vec::with_capacity(n);
        let mut rotation = Vec::with_capacity(n);
        for (k, &(g, r0)) in self.points.iter().enumerate() {
            let (xg, (u, rot, tan)) = (self.grids[g].1, &per_grid[g]);
            let (r, rdot) = match moving {
                Some((x0, rate)) => (x0[k] - xg, rate[k]),
                None => (r0, Vec3::zeros()),
            };
            let rr = rot * r;
            let lever = -skew(&rr) * tan;
            let row = 6 * g;
            let jac = jacobian.push_zeroed();
            for i in 0..3 {
                for p in 0..m {
                    let spin: f64 = (0..3)
                        .map(|j| lever[(i, j)] * f.jacobian[(row + 3 + j, p)])
                        .sum();
                    jac[i * m + p] = f.jacobian[(row + i, p)] + spin;
                }
            }
            let v =
                Vec3::from_fn(|i, _| (0..m).map(|p| jac[i * m + p] * qdot[p]).sum()) + rot * rdot;
            position.push(xg + u + rr);
            elastic_velocity.push(v);
            rotation.push(*rot);
        }
        CoupledState {
            position,
            jacobian,
            elastic_velocity,
            rotation,
        }
    }

    /// Generalized force on w = [V, Omega, qdot] of forces `f[k]` [N, `b`] at the points in state `s`:
    /// [sum f, sum x x f, sum (dx/dq)^T f].
    pub fn generalized_force(&self, s: &CoupledState, f: &[Vec3]) -> Vec<f64> {
        let m = self.m;
        let mut out = vec![0.0; 6 + m];
        for ((x, jac), fk) in s.position.iter().zip(s.jacobian.iter()).zip(f) {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_of_picks_the_nearest_candidate_and_names_a_bad_index() {
        let grids = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
        ];
        let pts = [Vec3::new(0.3, 0.4, 0.0), Vec3::new(-0.2, 1.7, 0.1)];
        assert_eq!(nearest_of(&grids, &pts, &[]).unwrap(), vec![0, 2]);
        assert_eq!(nearest_of(&grids, &pts, &[1, 2]).unwrap(), vec![1, 2]);
        assert_eq!(
            nearest_of(&grids, &pts, &[5]),
            Err(CouplingError::GridIndex { index: 5, grids: 3 })
        );
    }
}
