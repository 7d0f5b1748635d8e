//! The per-grid state of a static solution as written by `flexrom solve --json` and
//! `flexrom validate --json`: position, translation and rotation vector of every grid (m, rad,
//! basic frame), keyed by grid id.

use crate::math::Vec3;
use crate::model::Model;
use serde::Serialize;
use std::collections::BTreeMap;

/// State of one grid.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct GridState {
    pub position_m: [f64; 3],
    pub translation_m: [f64; 3],
    pub rotation_rad: [f64; 3],
}

/// States of every grid from translations and rotation vectors indexed like `model.grids`.
pub fn grid_states(
    model: &Model,
    translations: &[Vec3],
    rotations: &[Vec3],
) -> BTreeMap<String, GridState> {
    model
        .grids
        .iter()
        .enumerate()
        .map(|(i, g)| {
            let (u, r) = (translations[i], rotations[i]);
            let p = g.x + u;
            (
                g.id.0.to_string(),
                GridState {
                    position_m: [p.x, p.y, p.z],
                    translation_m: [u.x, u.y, u.z],
                    rotation_rad: [r.x, r.y, r.z],
                },
            )
        })
        .collect()
}
