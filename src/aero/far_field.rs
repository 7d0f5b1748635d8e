//! Far-field acceleration of the wake's induced velocity: wake rings grouped in blocks, each block seen from far
//! away as one point doublet.
//!
//! A vortex ring of circulation Gamma and (right-hand, vertex-order) vector area A is, far away, a doublet of
//! moment m = Gamma A: v(r) = (3 (m . r) r / |r|^2 - m) / (4 pi |r|^3) (Katz & Plotkin 2001, sec. 3.5 and 10.4).
//! A block of B x B rings is replaced by one doublet with the summed moment at the |Gamma A|-weighted centroid when
//! the target points are farther than radius / theta from it (a target block of points and a source block are
//! compared by their bounding spheres); otherwise its rings are summed exactly as segments. The error of a far
//! block is of order theta^2 of that block's (already small) contribution. theta = 0 disables the approximation.

use crate::aero::biot_savart::{Segments, add_induced_velocities};
use crate::aero::wake::{SurfaceWake, push_ring_lattice};
use crate::math::Vec3;
use rayon::prelude::*;

/// Rings per block side.
const B: usize = 4;
/// Points per target block.
const TBLOCK: usize = 64;

/// One block of wake rings.
#[derive(Debug, Clone)]
struct Block {
    segs: Segments,
    centre: Vec3,
    moment: Vec3,
    radius: f64,
}

/// The wake (ring rows from `first_row` on) of every surface, grouped in blocks.
#[derive(Debug, Clone, Default)]
pub struct WakeBlocks {
    blocks: Vec<Block>,
}

impl WakeBlocks {
    /// Group the rings of rows `first_row..` of every wake.
    pub fn new(wakes: &[SurfaceWake], first_row: usize) -> Self {
        let mut blocks = Vec::new();
        for w in wakes {
            let (rows, ns) = (w.ring_rows(), w.n_span);
            let cols = ns + 1;
            let mut k0 = first_row;
            while k0 < rows {
                let k1 = (k0 + B).min(rows);
                let mut j0 = 0;
                while j0 < ns {
                    let j1 = (j0 + B).min(ns);
                    let (nr, nsb) = (k1 - k0, j1 - j0);
                    let mut pts = Vec::with_capacity((nr + 1) * (nsb + 1));
                    for k in k0..=k1 {
                        pts.extend_from_slice(&w.points[k * cols + j0..k * cols + j1 + 1]);
                    }
                    let mut gam = Vec::with_capacity(nr * nsb);
                    let (mut m, mut wsum, mut c) = (Vec3::zeros(), 0.0, Vec3::zeros());
                    for k in k0..k1 {
                        for j in j0..j1 {
                            let g = w.gamma[k * ns + j];
                            gam.push(g);
                            let [a, b, cc, d] = w.ring(k, j);
                            let area = 0.5 * (cc - a).cross(&(d - b));
                            m += g * area;
                            let wt = (g * area.norm()).abs();
                            wsum += wt;
                            c += wt * 0.25 * (a + b + cc + d);
                        }
                    }
                    let centre = if wsum > 0.0 {
                        c / wsum
                    } else {
                        pts.iter().sum::<Vec3>() / pts.len() as f64
                    };
                    let radius = pts.iter().map(|p| (p - centre).norm()).fold(0.0, f64::max);
                    let mut segs = Segments::new();
                    push_ring_lattice(&pts, nsb, &gam, 0, &mut segs);
                    blocks.push(Block {
                        segs,
                        centre,
                        moment: m,
                        radius,
                    });
                    j0 = j1;
                }
                k0 = k1;
            }
        }
        Self { blocks }
    }

    /// All blocks' exact segments in one set (for exact evaluation or for the free-wake source list).
    pub fn exact_segments(&self) -> Vec<&Segments> {
        self.blocks.iter().map(|b| &b.segs).collect()
    }

    /// Add to `out[i]` the velocity [m/s] induced at `points[i]`; far blocks as doublets when `theta > 0`.
    pub fn add_velocities(&self, points: &[Vec3], rc: f64, theta: f64, out: &mut [Vec3]) {
        if self.blocks.is_empty() || points.is_empty() {
            return;
        }
        if theta <= 0.0 {
            add_induced_velocities(points, &self.exact_segments(), rc, out);
            return;
        }
        let groups = compact_groups(points);
        let results: Vec<Vec<Vec3>> = groups
            .par_iter()
            .map(|idx| {
                let pts: Vec<Vec3> = idx.iter().map(|&i| points[i]).collect();
                let mut res = vec![Vec3::zeros(); pts.len()];
                self.group_velocities(&pts, rc, theta, &mut res);
                res
            })
            .collect();
        for (idx, res) in groups.iter().zip(results) {
            for (&i, v) in idx.iter().zip(res) {
                out[i] += v;
            }
        }
    }

    fn group_velocities(&self, pts: &[Vec3], rc: f64, theta: f64, res: &mut [Vec3]) {
        let ct = pts.iter().sum::<Vec3>() / pts.len() as f64;
        let rt = pts.iter().map(|p| (p - ct).norm()).fold(0.0, f64::max);
        let mut near: Vec<&Segments> = Vec::new();
        let mut far: Vec<(Vec3, Vec3)> = Vec::new();
        for b in &self.blocks {
            if (b.centre - ct).norm() - rt > b.radius / theta {
                far.push((b.centre, b.moment));
            } else {
                near.push(&b.segs);
            }
        }
        add_serial(pts, &near, rc, res);
        let k = 1.0 / (4.0 * std::f64::consts::PI);
        for (p, r) in pts.iter().zip(res.iter_mut()) {
            let (mut vx, mut vy, mut vz) = (0.0, 0.0, 0.0);
            for (c, m) in &far {
                let (dx, dy, dz) = (p.x - c.x, p.y - c.y, p.z - c.z);
                let d2 = dx * dx + dy * dy + dz * dz;
                let inv = 1.0 / (d2 * d2.sqrt());
                let s = 3.0 * (m.x * dx + m.y * dy + m.z * dz) / d2;
                vx += (s * dx - m.x) * inv;
                vy += (s * dy - m.y) * inv;
                vz += (s * dz - m.z) * inv;
            }
            *r += Vec3::new(vx, vy, vz) * k;
        }
    }
}

/// Exact sum on one group of points, on the calling thread (the groups are already spread over threads).
fn add_serial(pts: &[Vec3], sets: &[&Segments], rc: f64, res: &mut [Vec3]) {
    crate::aero::biot_savart::add_induced_velocities_serial(pts, sets, rc, res);
}

/// Split point indices into spatially compact groups of at most `TBLOCK` (recursive halving along the widest axis).
fn compact_groups(points: &[Vec3]) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut stack = vec![(0..points.len()).collect::<Vec<usize>>()];
    while let Some(mut idx) = stack.pop() {
        if idx.len() <= TBLOCK {
            out.push(idx);
            continue;
        }
        let (mut lo, mut hi) = (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY));
        for &i in &idx {
            lo = lo.inf(&points[i]);
            hi = hi.sup(&points[i]);
        }
        let axis = (hi - lo).imax();
        idx.sort_by(|&a, &b| points[a][axis].total_cmp(&points[b][axis]));
        let right = idx.split_off(idx.len() / 2);
        stack.push(idx);
        stack.push(right);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A long wake sheet (80 rows x 40 columns, varying circulation): the far-field sum stays within 0.3 % of the
    /// exact sum (relative to the largest velocity) at points on and near the wing ahead of it, for theta = 0.25.
    #[test]
    fn far_field_matches_exact() {
        let ns = 40;
        let te: Vec<Vec3> = (0..=ns)
            .map(|j| Vec3::new(1.0, -4.0 + 8.0 * j as f64 / ns as f64, 0.0))
            .collect();
        let mut w = SurfaceWake::new(&te);
        for step in 0..80 {
            let v = vec![Vec3::new(0.1, 0.0, 0.002 * (step as f64).sin()); w.points.len()];
            w.convect(&v, 1.0);
            w.shed(&te, 1000);
            let g: Vec<f64> = (0..ns)
                .map(|j| {
                    (1.0 - ((j as f64 + 0.5) / ns as f64 * 2.0 - 1.0).powi(2)).sqrt()
                        * (1.0 + 0.1 * (0.3 * step as f64).cos())
                })
                .collect();
            w.set_first_row(&g);
        }
        let blocks = WakeBlocks::new(std::slice::from_ref(&w), 1);
        let points: Vec<Vec3> = (0..300)
            .map(|i| {
                Vec3::new(
                    0.1 + 0.9 * (i % 10) as f64 / 10.0,
                    -3.9 + 7.8 * (i / 10) as f64 / 30.0,
                    0.01,
                )
            })
            .collect();
        let mut exact = vec![Vec3::zeros(); points.len()];
        let mut approx = vec![Vec3::zeros(); points.len()];
        blocks.add_velocities(&points, 1e-9, 0.0, &mut exact);
        blocks.add_velocities(&points, 1e-9, 0.25, &mut approx);
        let vmax = exact.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let err = exact
            .iter()
            .zip(&approx)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max);
        println!("far-field relative error {:.2e}", err / vmax);
        assert!(err / vmax < 3e-3, "relative error {}", err / vmax);
    }
}
