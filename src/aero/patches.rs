//! Pieces ("patches") of structured vortex-ring lattices, summed exactly with the vertex distances shared.
//!
//! A structured ring lattice ([`RingLattice`]: the bound rings of a surface, or a wake) has point rows of
//! `n_span + 1` points and ring (k, j) circulating (k, j) -> (k, j+1) -> (k+1, j+1) -> (k+1, j); a segment shared
//! by two rings carries the difference of their circulations. A patch is a rectangle of at most
//! [`MAX_SIDE`] x [`MAX_SIDE`] rings stored as its vertices and its segments (vertex index pairs, net circulation
//! inside the patch). Summed at a point p, the distance |p - v| to each vertex is computed once and shared by the
//! up to four segments meeting there (one square root per vertex instead of two per segment); the per-segment term
//! is the one of `biot_savart` (same formula and core radius). Patches of one lattice sum to the whole lattice
//! (a segment on a patch border appears in both patches with each side's circulation). Positions in m,
//! circulations in m^2/s, velocities in m/s, the frame of the inputs.

use crate::aero::biot_savart::{FOUR_PI_INV, distance, segment_term};
use crate::math::Vec3;
use crate::math::simd::{Kernel, dispatch, madd};
use crate::math::xyz::{Xyz, XyzBlock, XyzMut};

/// Rings per patch side at most.
pub const MAX_SIDE: usize = 4;
/// Vertices per patch at most.
const MAX_VERTS: usize = (MAX_SIDE + 1) * (MAX_SIDE + 1);
/// Target points per call of [`Patches::add_velocities`] at most.
pub const MAX_POINTS: usize = 32;

/// A structured ring lattice (borrowed): `points` row-major `rows x (n_span + 1)` [m], ring circulations `gamma`
/// row-major `(rows - 1) x n_span` [m^2/s]; rings before `first_row` count as absent.
#[derive(Debug, Clone, Copy)]
pub struct RingLattice<'a> {
    /// Lattice points [m].
    pub points: &'a [Vec3],
    /// Rings per row.
    pub n_span: usize,
    /// Ring circulations [m^2/s].
    pub gamma: &'a [f64],
    /// First ring row present.
    pub first_row: usize,
}

impl RingLattice<'_> {
    /// Number of ring rows (present or not).
    pub fn ring_rows(&self) -> usize {
        self.gamma.len() / self.n_span.max(1)
    }
    /// Point (k, j).
    pub fn point(&self, k: usize, j: usize) -> Vec3 {
        self.points[k * (self.n_span + 1) + j]
    }
    /// Circulation of ring (k, j) [m^2/s], 0 before `first_row`.
    pub fn gamma(&self, k: usize, j: usize) -> f64 {
        if k >= self.first_row {
            self.gamma[k * self.n_span + j]
        } else {
            0.0
        }
    }
    /// Corner points of ring (k, j) in circulation order.
    pub fn ring(&self, k: usize, j: usize) -> [Vec3; 4] {
        [
            self.point(k, j),
            self.point(k, j + 1),
            self.point(k + 1, j + 1),
            self.point(k + 1, j),
        ]
    }
}

/// Many patches: vertices and segments as structure-of-arrays, patch `p` owning vertices
/// `vstart[p]..vstart[p + 1]` and segments `sstart[p]..sstart[p + 1]` (endpoints as patch-local vertex indices).
#[derive(Debug, Clone)]
pub struct Patches {
    vx: Vec<f64>,
    vy: Vec<f64>,
    vz: Vec<f64>,
    seg_a: Vec<u8>,
    seg_b: Vec<u8>,
    seg_g: Vec<f64>,
    vstart: Vec<usize>,
    sstart: Vec<usize>,
}

impl Default for Patches {
    fn default() -> Self {
        Self {
            vx: Vec::new(),
            vy: Vec::new(),
            vz: Vec::new(),
            seg_a: Vec::new(),
            seg_b: Vec::new(),
            seg_g: Vec::new(),
            vstart: vec![0],
            sstart: vec![0],
        }
    }
}

impl Patches {
    /// No patches.
    pub fn new() -> Self {
        Self::default()
    }
    /// Number of patches.
    pub fn len(&self) -> usize {
        self.vstart.len() - 1
    }
    /// True without patches.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Number of segments (with non-zero net circulation) of patch `p`.
    pub fn segment_count(&self, p: usize) -> usize {
        self.sstart[p + 1] - self.sstart[p]
    }
    /// Vertices [m] of patch `p`.
    pub fn vertices(&self, p: usize) -> impl Iterator<Item = Vec3> + '_ {
        (self.vstart[p]..self.vstart[p + 1]).map(|v| Vec3::new(self.vx[v], self.vy[v], self.vz[v]))
    }

    /// Room for `patches` more patches of `vertices` vertices and `segments` segments in all (no reallocation
    /// while they are pushed or appended).
    pub fn reserve(&mut self, patches: usize, vertices: usize, segments: usize) {
        self.vx.reserve(vertices);
        self.vy.reserve(vertices);
        self.vz.reserve(vertices);
        self.seg_g.reserve(segments);
        self.seg_a.reserve(segments);
        self.seg_b.reserve(segments);
        self.vstart.reserve(patches);
        self.sstart.reserve(patches);
    }

    /// Room for `patches` more patches of at most [`MAX_SIDE`] x [`MAX_SIDE`] rings.
    pub fn reserve_blocks(&mut self, patches: usize) {
        self.reserve(
            patches,
            patches * MAX_VERTS,
            patches * 2 * MAX_SIDE * (MAX_SIDE + 1),
        );
    }

    /// Numbers of vertices and of segments in all patches.
    pub fn sizes(&self) -> (usize, usize) {
        (self.vx.len(), self.seg_g.len())
    }

    /// Append every patch of `other` (their indices shift by the patches already here).
    pub fn append(&mut self, other: &Patches) {
        let (v0, s0) = (self.vx.len(), self.seg_g.len());
        self.vx.extend_from_slice(&other.vx);
        self.vy.extend_from_slice(&other.vy);
        self.vz.extend_from_slice(&other.vz);
        self.seg_a.extend_from_slice(&other.seg_a);
        self.seg_b.extend_from_slice(&other.seg_b);
        self.seg_g.extend_from_slice(&other.seg_g);
        self.vstart.extend(other.vstart[1..].iter().map(|v| v + v0));
        self.sstart.extend(other.sstart[1..].iter().map(|v| v + s0));
    }

    /// Append the patch of rings `rows` x `cols` of `lat` (at most [`MAX_SIDE`] each way) and return its index.
    /// Segments with zero net circulation are left out.
    pub fn push(
        &mut self,
        lat: &RingLattice<'_>,
        rows: std::ops::Range<usize>,
        cols: std::ops::Range<usize>,
    ) -> usize {
        assert!(
            rows.len() <= MAX_SIDE && cols.len() <= MAX_SIDE,
            "patch too large"
        );
        let w = cols.len() + 1;
        for k in rows.start..=rows.end {
            for j in cols.start..=cols.end {
                let p = lat.point(k, j);
                self.vx.push(p.x);
                self.vy.push(p.y);
                self.vz.push(p.z);
            }
        }
        // circulation of ring (k, j) seen from inside the patch: zero outside it
        let g = |k: usize, j: usize| {
            if rows.contains(&k) && cols.contains(&j) {
                lat.gamma(k, j)
            } else {
                0.0
            }
        };
        let local = |k: usize, j: usize| ((k - rows.start) * w + j - cols.start) as u8;
        let mut add = |a: u8, b: u8, net: f64| {
            if net != 0.0 {
                self.seg_a.push(a);
                self.seg_b.push(b);
                self.seg_g.push(net);
            }
        };
        for k in rows.start..=rows.end {
            for j in cols.clone() {
                let before = if k > 0 { g(k - 1, j) } else { 0.0 };
                add(local(k, j), local(k, j + 1), g(k, j) - before);
            }
        }
        for k in rows.clone() {
            for j in cols.start..=cols.end {
                let left = if j > 0 { g(k, j - 1) } else { 0.0 };
                add(local(k, j), local(k + 1, j), left - g(k, j));
            }
        }
        self.vstart.push(self.vx.len());
        self.sstart.push(self.seg_g.len());
        self.len() - 1
    }

    /// Add to `v[i]` the velocity [m/s] that the patches `ids` induce at point `p[i]` [m] (at most
    /// [`MAX_POINTS`] points), core radius squared `rc2` [m^2].
    pub fn add_velocities(&self, ids: &[u32], p: Xyz<'_>, rc2: f64, v: XyzMut<'_>) {
        assert!(p.len() <= MAX_POINTS, "too many points");
        dispatch(PatchSum {
            patches: self,
            ids,
            p,
            rc2,
            v,
        });
    }
}

/// The kernel of [`Patches::add_velocities`].
struct PatchSum<'a> {
    patches: &'a Patches,
    ids: &'a [u32],
    p: Xyz<'a>,
    rc2: f64,
    v: XyzMut<'a>,
}

impl Kernel for PatchSum<'_> {
    type Output = ();
    #[inline(always)]
    fn run<const FMA: bool>(self) {
        let Self {
            patches: this,
            ids,
            p,
            rc2,
            mut v,
        } = self;
        let n = p.len();
        let (px, py, pz) = (&p.x[..n], &p.y[..n], &p.z[..n]);
        let mut sums = XyzBlock::<MAX_POINTS>::copy_of(&v);
        let s = sums.view_mut();
        let (vx, vy, vz) = (&mut s.x[..n], &mut s.y[..n], &mut s.z[..n]);
        // dist[v * MAX_POINTS + i] = |p_i - vertex v| of the current patch
        let mut dist = [0.0; MAX_VERTS * MAX_POINTS];
        for &p in ids {
            let p = p as usize;
            let v0 = this.vstart[p];
            for (l, v) in (v0..this.vstart[p + 1]).enumerate() {
                let (ax, ay, az) = (this.vx[v], this.vy[v], this.vz[v]);
                let d = &mut dist[l * MAX_POINTS..][..n];
                for i in 0..n {
                    d[i] = distance::<FMA>([px[i] - ax, py[i] - ay, pz[i] - az]);
                }
            }
            for s in this.sstart[p]..this.sstart[p + 1] {
                let (ia, ib) = (this.seg_a[s] as usize, this.seg_b[s] as usize);
                let (ax, ay, az) = (this.vx[v0 + ia], this.vy[v0 + ia], this.vz[v0 + ia]);
                let (bx, by, bz) = (this.vx[v0 + ib], this.vy[v0 + ib], this.vz[v0 + ib]);
                let r0 = [bx - ax, by - ay, bz - az];
                let r0sq = r0[0] * r0[0] + r0[1] * r0[1] + r0[2] * r0[2];
                let core = rc2 * r0sq;
                let g = this.seg_g[s] * FOUR_PI_INV;
                let n1 = &dist[ia * MAX_POINTS..][..n];
                let n2 = &dist[ib * MAX_POINTS..][..n];
                for i in 0..n {
                    let r1 = [px[i] - ax, py[i] - ay, pz[i] - az];
                    let ([cx, cy, cz], k) = segment_term::<FMA>(r0, r0sq, r1, n1[i], n2[i], core);
                    let gk = g * k;
                    vx[i] = madd::<FMA>(gk, cx, vx[i]);
                    vy[i] = madd::<FMA>(gk, cy, vy[i]);
                    vz[i] = madd::<FMA>(gk, cz, vz[i]);
                }
            }
        }
        sums.store(&mut v);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::biot_savart::ring_velocity;
    use approx::assert_relative_eq;

    /// A 7 x 6 ring lattice (skewed, non-planar, first row absent) cut into patches of at most 4 x 4 rings:
    /// the patches' sum equals the direct sum of every ring at points on, near and away from the lattice
    /// (to rounding: 1e-13 of the largest velocity).
    #[test]
    fn patches_equal_sum_of_rings() {
        const RC: f64 = 1e-3;
        let (rows, ns) = (7, 6);
        let points: Vec<Vec3> = (0..=rows)
            .flat_map(|k| {
                (0..=ns).map(move |j| {
                    let (k, j) = (k as f64, j as f64);
                    Vec3::new(
                        0.3 * k + 0.05 * j,
                        0.4 * j,
                        0.02 * k * j + 0.1 * (0.5 * k).sin(),
                    )
                })
            })
            .collect();
        let gamma: Vec<f64> = (0..rows * ns)
            .map(|u| 1.0 + (0.7 * u as f64).cos())
            .collect();
        let lat = RingLattice {
            points: &points,
            n_span: ns,
            gamma: &gamma,
            first_row: 1,
        };
        let mut patches = Patches::new();
        for k0 in (0..rows).step_by(MAX_SIDE) {
            for j0 in (0..ns).step_by(MAX_SIDE) {
                patches.push(
                    &lat,
                    k0..(k0 + MAX_SIDE).min(rows),
                    j0..(j0 + MAX_SIDE).min(ns),
                );
            }
        }
        let targets: Vec<Vec3> = (0..MAX_POINTS)
            .map(|i| {
                let t = i as f64;
                Vec3::new(0.09 * t, 0.08 * t, 0.3 * (0.4 * t).sin())
            })
            .collect();
        let p = XyzBlock::<MAX_POINTS>::from_vecs(targets.iter().copied());
        let mut v = XyzBlock::<MAX_POINTS>::zeros(MAX_POINTS);
        let ids: Vec<u32> = (0..patches.len() as u32).collect();
        patches.add_velocities(&ids, p.view(), RC * RC, v.view_mut());
        let want: Vec<Vec3> = targets
            .iter()
            .map(|p| {
                let mut v = Vec3::zeros();
                for k in 1..rows {
                    for j in 0..ns {
                        v += ring_velocity(p, &lat.ring(k, j), lat.gamma(k, j), RC);
                    }
                }
                v
            })
            .collect();
        let vmax = want.iter().map(|v| v.norm()).fold(0.0, f64::max);
        for (i, w) in want.iter().enumerate() {
            assert_relative_eq!(v.get(i), *w, epsilon = 1e-13 * vmax);
        }
    }
}
