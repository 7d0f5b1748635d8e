//! Mass properties of a model in the basic frame: total mass, centre of gravity and the inertia
//! tensor about it (positive diagonal, off-diagonal = -Σ m x y), from CONM2 (with offsets and
//! their own inertia) and the beams' distributed mass rho A + NSM along the beam axis (varying
//! along tapered elements; the section's own rotational inertia is not included).

use super::Model;
use crate::math::{Mat3, Vec3};

/// Mass properties (kg, m, kg m^2; basic frame).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MassProperties {
    pub total_kg: f64,
    pub cg_m: [f64; 3],
    /// Inertia tensor about the CG: [[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]].
    pub inertia_cg_kgm2: [[f64; 3]; 3],
    /// Mass of the concentrated masses (CONM2).
    pub point_mass_kg: f64,
    /// Mass of the beams (rho A + NSM).
    pub beam_mass_kg: f64,
}

pub(super) fn mass_properties(model: &Model) -> MassProperties {
    // Collect (mass, position, own inertia about its centre) items.
    let mut items: Vec<(f64, Vec3, Mat3)> = Vec::new();
    let mut point_mass = 0.0;
    for m in &model.masses {
        items.push((m.mass, model.grids[m.node.0].x + m.offset, m.inertia));
        point_mass += m.mass;
    }
    let mut beam_mass = 0.0;
    let gauss3 = crate::math::quadrature::gauss_legendre_unit(3);
    for b in &model.beams {
        let p = &model.beam_properties[b.property];
        let (xa, xb) = model.beam_ends(b);
        let len = (xb - xa).norm();
        for k in 0..p.stations.len() - 1 {
            let (s0, s1) = (p.stations[k].xb, p.stations[k + 1].xb);
            // Three Gauss points: exact for the cubic integrands of a linearly varying mass.
            for &(g, w) in &gauss3 {
                let s = s0 + g * (s1 - s0);
                let dm = p.mass_per_length_at(s) * len * (s1 - s0) * w;
                if dm != 0.0 {
                    items.push((dm, xa + (xb - xa) * s, Mat3::zeros()));
                    beam_mass += dm;
                }
            }
        }
    }
    // The beam integrands (linear mass per length times a quadratic in s) are cubic, so the
    // three Gauss points per segment give the line's CG and second moments exactly.
    let total: f64 = items.iter().map(|(m, _, _)| m).sum();
    let cg = if total > 0.0 {
        items.iter().fold(Vec3::zeros(), |a, (m, x, _)| a + x * *m) / total
    } else {
        Vec3::zeros()
    };
    let mut inertia = Mat3::zeros();
    for (m, x, own) in &items {
        let r = x - cg;
        inertia += own + (Mat3::identity() * r.norm_squared() - r * r.transpose()) * *m;
    }
    let to_arr = |v: &Mat3| {
        [
            [v[(0, 0)], v[(0, 1)], v[(0, 2)]],
            [v[(1, 0)], v[(1, 1)], v[(1, 2)]],
            [v[(2, 0)], v[(2, 1)], v[(2, 2)]],
        ]
    };
    MassProperties {
        total_kg: total,
        cg_m: [cg.x, cg.y, cg.z],
        inertia_cg_kgm2: to_arr(&inertia),
        point_mass_kg: point_mass,
        beam_mass_kg: beam_mass,
    }
}
