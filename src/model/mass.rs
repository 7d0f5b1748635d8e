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

/// Items per chunk of the partial sums: fixed, so the sums do not depend on the thread count.
const CHUNK: usize = 4096;

/// `f` of consecutive chunks of `items`, summed in order (the chunks in parallel).
fn sum_chunks<T: Sync, S: Send + std::iter::Sum<S>>(
    items: &[T],
    f: impl Fn(&[T]) -> S + Sync + Send,
) -> S {
    use rayon::prelude::*;
    let parts: Vec<S> = items.par_chunks(CHUNK).map(f).collect();
    parts.into_iter().sum()
}

/// The mass items of one beam: `visit(dm, x)` at three Gauss points per station segment (exact
/// for the cubic integrands of a linearly varying mass per length).
fn beam_items(
    model: &Model,
    b: &super::BeamElement,
    gauss3: &[(f64, f64)],
    mut visit: impl FnMut(f64, Vec3),
) {
    let p = &model.beam_properties[b.property];
    let (xa, xb) = model.beam_ends(b);
    let len = (xb - xa).norm();
    for k in 0..p.stations.len() - 1 {
        let (s0, s1) = (p.stations[k].xb, p.stations[k + 1].xb);
        for &(g, w) in gauss3 {
            let s = s0 + g * (s1 - s0);
            let dm = p.mass_per_length_at(s) * len * (s1 - s0) * w;
            if dm != 0.0 {
                visit(dm, xa + (xb - xa) * s);
            }
        }
    }
}

/// Mass, first moment.
#[derive(Clone, Copy)]
struct Moments(f64, Vec3);

impl std::iter::Sum for Moments {
    fn sum<I: Iterator<Item = Moments>>(it: I) -> Self {
        it.fold(Moments(0.0, Vec3::zeros()), |a, b| {
            Moments(a.0 + b.0, a.1 + b.1)
        })
    }
}

/// Inertia about the point `c` of a mass `m` at `x` with its own inertia `own`.
fn about(c: &Vec3, m: f64, x: &Vec3, own: &Mat3) -> Mat3 {
    let r = x - c;
    own + (Mat3::identity() * r.norm_squared() - r * r.transpose()) * m
}

pub(super) fn mass_properties(model: &Model) -> MassProperties {
    let gauss3 = crate::math::quadrature::gauss_legendre_unit(3);
    let point_x = |m: &super::PointMass| model.grids[m.node.0].x + m.offset;
    // First pass: mass and first moment, point masses and beams apart.
    let points: Moments = sum_chunks(&model.masses, |ms| {
        ms.iter()
            .map(|m| Moments(m.mass, point_x(m) * m.mass))
            .sum()
    });
    let beams: Moments = sum_chunks(&model.beams, |bs| {
        let mut acc = Moments(0.0, Vec3::zeros());
        for b in bs {
            beam_items(model, b, &gauss3, |dm, x| {
                acc.0 += dm;
                acc.1 += x * dm;
            });
        }
        acc
    });
    let total = points.0 + beams.0;
    let cg = if total > 0.0 {
        (points.1 + beams.1) / total
    } else {
        Vec3::zeros()
    };
    // Second pass: the inertia about the CG (no cancellation of large moments about the origin).
    let inertia = sum_chunks(&model.masses, |ms| {
        ms.iter()
            .map(|m| about(&cg, m.mass, &point_x(m), &m.inertia))
            .sum::<Mat3>()
    }) + sum_chunks(&model.beams, |bs| {
        let mut acc = Mat3::zeros();
        let zero = Mat3::zeros();
        for b in bs {
            beam_items(model, b, &gauss3, |dm, x| acc += about(&cg, dm, &x, &zero));
        }
        acc
    });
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
        point_mass_kg: points.0,
        beam_mass_kg: beams.0,
    }
}
