//! Linear static solution `K x = f` (reference configuration, small displacements) in the same
//! shape as the nonlinear one, for comparison and as the small-load limit.

use super::{StaticSolution, StaticsError, StepRecord};
use crate::fe::assembly::{assemble, expand_linear, load_vector};
use crate::fe::structure::Structure;
use crate::math::rotation::quat_from_rotvec;
use crate::model::loads::LoadCase;
use faer::Col;
use faer::Side;
use faer::linalg::solvers::Solve;

/// Solve the linear statics of `s` under `load`: carried grids follow their master with the
/// linearised rigid motion `u = u_m + theta_m x arm`; rotations are the small rotation vectors
/// (rad, basic) turned into quaternions. Loads on carried grids and gravity act through the
/// reference arms ([`Structure::reference_loads`]).
pub fn solve_linear(s: &Structure, load: &LoadCase) -> Result<StaticSolution, StaticsError> {
    let sys = assemble(s)?;
    let f = load_vector(s, load);
    let rhs = Col::<f64>::from_fn(s.n_free(), |i| f[i]);
    let llt = sys
        .stiffness
        .sp_cholesky(Side::Lower)
        .map_err(|_| StaticsError::Singular { load_factor: 1.0 })?;
    let x = llt.solve(&rhs);
    let x: Vec<f64> = (0..s.n_free()).map(|i| x[i]).collect();
    if x.iter().any(|v| !v.is_finite()) {
        return Err(StaticsError::Singular { load_factor: 1.0 });
    }
    let kx = &sys.stiffness * faer::col::ColRef::from_slice(&x);
    let res = (0..s.n_free())
        .map(|i| (kx[i] - f[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    let fnorm = f.iter().map(|v| v * v).sum::<f64>().sqrt();
    let expanded = expand_linear(s, &x);
    Ok(StaticSolution {
        translations: expanded.iter().map(|e| e[0]).collect(),
        rotations: expanded.iter().map(|e| quat_from_rotvec(&e[1])).collect(),
        steps: vec![StepRecord {
            load_factor: 1.0,
            iterations: 1,
            residuals: vec![if fnorm > 0.0 { res / fnorm } else { res }],
            corrections: vec![1.0],
        }],
    })
}
