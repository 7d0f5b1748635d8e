//! Biot-Savart law for straight vortex segments: the one kernel every influence in the lattice uses.
//!
//! A segment from `a` to `b` with circulation `gamma` [m^2/s] induces at `p` (Katz & Plotkin 2001, eq. 10.115)
//!   v = gamma / (4 pi) * (r1 x r2) / (|r1 x r2|^2 + rc^2 |r0|^2) * r0 . (r1/|r1| - r2/|r2|),
//! with r0 = b - a, r1 = p - a, r2 = p - b. `rc` [m] is a core radius (the distance to the segment line at which the
//! swirl is smoothed); rc -> 0 gives the singular line vortex, and a point on the segment's line induces nothing.
//! Positions in m, velocities in m/s, any right-handed frame (the result is in the frame of the inputs).
//!
//! [`Segments`] stores many segments as structure-of-arrays; [`add_induced_velocities`] sums them at many points,
//! in parallel over blocks of points (rayon), with the inner loop over points so it vectorizes (AVX2 when the CPU
//! has it, chosen at run time).

use crate::math::Vec3;
use crate::math::simd::{Kernel, dispatch, madd};
use crate::math::xyz::{Xyz, XyzBlock, XyzMut};
use rayon::prelude::*;

pub(crate) const FOUR_PI_INV: f64 = 1.0 / (4.0 * std::f64::consts::PI);
/// Squared length [m^2] below which a distance counts as zero (keeps 0/0 out of the kernel).
const TINY2: f64 = 1e-24;

/// Velocity [m/s] induced at `p` by the segment `a -> b` of circulation `gamma` with core radius `rc` [m].
pub fn segment_velocity(p: &Vec3, a: &Vec3, b: &Vec3, gamma: f64, rc: f64) -> Vec3 {
    let (r0, r0sq) = ((b - a).into(), (b - a).norm_squared());
    let r1 = (p - a).into();
    let (n1, n2) = (distance::<false>(r1), distance::<false>((p - b).into()));
    let (c, k) = segment_term::<false>(r0, r0sq, r1, n1, n2, rc * rc * r0sq);
    Vec3::from(c) * (gamma * FOUR_PI_INV * k)
}

/// |r| [m], kept away from zero (`TINY2`) so that a point on a segment end gives 0 and not 0/0.
#[inline(always)]
pub(crate) fn distance<const FMA: bool>(r: [f64; 3]) -> f64 {
    madd::<FMA>(
        r[0],
        r[0],
        madd::<FMA>(r[1], r[1], madd::<FMA>(r[2], r[2], TINY2)),
    )
    .sqrt()
}

/// The Biot-Savart term of one segment at one point, shared by every kernel: from r0 = b - a, its square length
/// `r0sq` [m^2], r1 = p - a [m], n1 = `distance(r1)`, n2 = `distance(p - b)` and `core` = rc^2 |r0|^2 [m^4],
/// returns (c, k) with c = r1 x r2 = r0 x r1 and v = gamma / (4 pi) k c [m/s];
/// k [1/m^2] = r0 . (r1/n1 - r2/n2) / (|c|^2 + core), using r0 . r2 = r0 . r1 - |r0|^2.
#[inline(always)]
pub(crate) fn segment_term<const FMA: bool>(
    r0: [f64; 3],
    r0sq: f64,
    r1: [f64; 3],
    n1: f64,
    n2: f64,
    core: f64,
) -> ([f64; 3], f64) {
    let m = madd::<FMA>;
    let cx = m(r0[1], r1[2], -r0[2] * r1[1]);
    let cy = m(r0[2], r1[0], -r0[0] * r1[2]);
    let cz = m(r0[0], r1[1], -r0[1] * r1[0]);
    let d1 = m(r0[0], r1[0], m(r0[1], r1[1], r0[2] * r1[2]));
    let d2 = d1 - r0sq;
    let c2 = m(cx, cx, m(cy, cy, m(cz, cz, core)));
    let denom = m(n1 * n2, c2, 1e-300);
    let k = m(d1, n2, -d2 * n1) / denom;
    // A point on the segment's line induces nothing. Rounding puts a point meant to be on it (a bound segment's own
    // midpoint) some 1e-16 of its coordinates off, where the cored kernel would return noise of order 1e-5 gamma;
    // closer than ON_LINE times the segment's length counts as on it.
    let on_line = c2 - core < ON_LINE * ON_LINE * r0sq * r0sq;
    ([cx, cy, cz], if on_line { 0.0 } else { k })
}

/// Distance from a segment's line, as a fraction of the segment's length, below which a point counts as on the line
/// (see [`segment_term`]): far below any core radius in use, far above rounding.
const ON_LINE: f64 = 1e-10;

/// Velocity [m/s] induced at `p` by a closed polygon of vertices `v` (in order) with circulation `gamma`.
/// Positive `gamma` circulates in the vertex order (right-hand rule gives the induced velocity inside).
pub fn ring_velocity(p: &Vec3, v: &[Vec3], gamma: f64, rc: f64) -> Vec3 {
    let n = v.len();
    (0..n)
        .map(|k| segment_velocity(p, &v[k], &v[(k + 1) % n], gamma, rc))
        .sum()
}

/// Many vortex segments as structure-of-arrays: endpoints `a`, `b` [m] and circulation `g` [m^2/s].
#[derive(Debug, Clone, Default)]
pub struct Segments {
    ax: Vec<f64>,
    ay: Vec<f64>,
    az: Vec<f64>,
    bx: Vec<f64>,
    by: Vec<f64>,
    bz: Vec<f64>,
    g: Vec<f64>,
}

impl Segments {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }
    /// An empty set with room for `n` segments.
    pub fn with_capacity(n: usize) -> Self {
        let v = || Vec::with_capacity(n);
        Self {
            ax: v(),
            ay: v(),
            az: v(),
            bx: v(),
            by: v(),
            bz: v(),
            g: v(),
        }
    }
    /// Remove all segments, keeping the allocation.
    pub fn clear(&mut self) {
        for v in [
            &mut self.ax,
            &mut self.ay,
            &mut self.az,
            &mut self.bx,
            &mut self.by,
            &mut self.bz,
            &mut self.g,
        ] {
            v.clear();
        }
    }
    /// Append the segment `a -> b` with circulation `g`. Zero-circulation segments are skipped.
    pub fn push(&mut self, a: &Vec3, b: &Vec3, g: f64) {
        if g == 0.0 {
            return;
        }
        self.ax.push(a.x);
        self.ay.push(a.y);
        self.az.push(a.z);
        self.bx.push(b.x);
        self.by.push(b.y);
        self.bz.push(b.z);
        self.g.push(g);
    }
    /// Number of segments.
    pub fn len(&self) -> usize {
        self.g.len()
    }
    /// True when there are no segments.
    pub fn is_empty(&self) -> bool {
        self.g.is_empty()
    }
    /// Segment `k` as (a, b, gamma).
    pub fn get(&self, k: usize) -> (Vec3, Vec3, f64) {
        (
            Vec3::new(self.ax[k], self.ay[k], self.az[k]),
            Vec3::new(self.bx[k], self.by[k], self.bz[k]),
            self.g[k],
        )
    }
}

/// Points per block: the block's coordinates and sums stay in L1 cache while all segments stream past.
const BLOCK: usize = 64;

/// Add to `out[i]` the velocity [m/s] that all `sets` induce at `points[i]`, core radius `rc` [m].
pub fn add_induced_velocities(points: &[Vec3], sets: &[&Segments], rc: f64, out: &mut [Vec3]) {
    assert_eq!(points.len(), out.len(), "one output per point");
    let total: usize = sets.iter().map(|s| s.len()).sum();
    if total == 0 || points.is_empty() {
        return;
    }
    let rc2 = rc * rc;
    points
        .par_chunks(BLOCK)
        .zip(out.par_chunks_mut(BLOCK))
        .for_each(|(pts, res)| add_block(pts, sets, rc2, res));
}

fn add_block(pts: &[Vec3], sets: &[&Segments], rc2: f64, res: &mut [Vec3]) {
    let p = XyzBlock::<BLOCK>::from_vecs(pts.iter().copied());
    let mut v = XyzBlock::<BLOCK>::zeros(pts.len());
    for s in sets {
        dispatch(SegmentSum {
            p: p.view(),
            s,
            rc2,
            v: v.view_mut(),
        });
    }
    for (i, r) in res.iter_mut().enumerate() {
        *r += v.get(i);
    }
}

/// Adds to `v[i]` the velocity [m/s] that the segments `s` induce at `p[i]` [m], core radius squared `rc2` [m^2].
struct SegmentSum<'a> {
    p: Xyz<'a>,
    s: &'a Segments,
    rc2: f64,
    v: XyzMut<'a>,
}

impl Kernel for SegmentSum<'_> {
    type Output = ();
    #[inline(always)]
    fn run<const FMA: bool>(self) {
        let Self { p, s, rc2, mut v } = self;
        let n = p.len();
        let (px, py, pz) = (&p.x[..n], &p.y[..n], &p.z[..n]);
        let mut sums = XyzBlock::<BLOCK>::copy_of(&v);
        let w = sums.view_mut();
        let (vx, vy, vz) = (&mut w.x[..n], &mut w.y[..n], &mut w.z[..n]);
        for k in 0..s.len() {
            let (ax, ay, az) = (s.ax[k], s.ay[k], s.az[k]);
            let (bx, by, bz) = (s.bx[k], s.by[k], s.bz[k]);
            let (r0x, r0y, r0z) = (bx - ax, by - ay, bz - az);
            let r0sq = r0x * r0x + r0y * r0y + r0z * r0z;
            let core = rc2 * r0sq;
            let g = s.g[k] * FOUR_PI_INV;
            for i in 0..n {
                let r1 = [px[i] - ax, py[i] - ay, pz[i] - az];
                let n2 = distance::<FMA>([px[i] - bx, py[i] - by, pz[i] - bz]);
                let ([cx, cy, cz], k) =
                    segment_term::<FMA>([r0x, r0y, r0z], r0sq, r1, distance::<FMA>(r1), n2, core);
                let gk = g * k;
                vx[i] = madd::<FMA>(gk, cx, vx[i]);
                vy[i] = madd::<FMA>(gk, cy, vy[i]);
                vz[i] = madd::<FMA>(gk, cz, vz[i]);
            }
        }
        sums.store(&mut v);
    }
}

/// Set `out[k]` to `n . v_k(p)`: the velocity [m/s per unit circulation] that segment `k` of `segs` (its stored
/// circulation ignored) induces at `p`, projected on `n`. One row of an influence matrix, before rings are summed.
pub fn unit_normalwash(p: &Vec3, n: &Vec3, segs: &Segments, rc: f64, out: &mut [f64]) {
    assert_eq!(out.len(), segs.len(), "one output per segment");
    dispatch(UnitNormalwash {
        p,
        nrm: n,
        s: segs,
        rc2: rc * rc,
        out,
    });
}

/// Sets `out[k]` to `nrm . v_k(p)` for every segment `k` of `s` at unit circulation, core radius squared `rc2`.
struct UnitNormalwash<'a> {
    p: &'a Vec3,
    nrm: &'a Vec3,
    s: &'a Segments,
    rc2: f64,
    out: &'a mut [f64],
}

impl Kernel for UnitNormalwash<'_> {
    type Output = ();
    #[inline(always)]
    fn run<const FMA: bool>(self) {
        let Self {
            p,
            nrm,
            s,
            rc2,
            out,
        } = self;
        let m = s.len();
        let (ax, ay, az) = (&s.ax[..m], &s.ay[..m], &s.az[..m]);
        let (bx, by, bz) = (&s.bx[..m], &s.by[..m], &s.bz[..m]);
        let out = &mut out[..m];
        let (px, py, pz) = (p.x, p.y, p.z);
        let (nx, ny, nz) = (
            nrm.x * FOUR_PI_INV,
            nrm.y * FOUR_PI_INV,
            nrm.z * FOUR_PI_INV,
        );
        for k in 0..m {
            let r0 = [bx[k] - ax[k], by[k] - ay[k], bz[k] - az[k]];
            let r0sq = r0[0] * r0[0] + r0[1] * r0[1] + r0[2] * r0[2];
            let r1 = [px - ax[k], py - ay[k], pz - az[k]];
            let n2 = distance::<FMA>([px - bx[k], py - by[k], pz - bz[k]]);
            let ([cx, cy, cz], f) =
                segment_term::<FMA>(r0, r0sq, r1, distance::<FMA>(r1), n2, rc2 * r0sq);
            out[k] = f * (nx * cx + ny * cy + nz * cz);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Closed form for a finite straight segment (Katz & Plotkin eq. 2.68b form):
    /// |v| = gamma / (4 pi h) (cos beta1 - cos beta2), perpendicular to the plane of the segment and the point.
    #[test]
    fn finite_segment_matches_closed_form() {
        let a = Vec3::new(0.0, -1.0, 0.0);
        let b = Vec3::new(0.0, 2.0, 0.0);
        let p = Vec3::new(0.5, 0.3, 0.0);
        let h = 0.5;
        let cos1 = (0.3 - -1.0) / ((1.3f64).powi(2) + h * h).sqrt();
        let cos2 = (0.3 - 2.0) / ((1.7f64).powi(2) + h * h).sqrt();
        let mag = 2.0 / (4.0 * std::f64::consts::PI * h) * (cos1 - cos2);
        let v = segment_velocity(&p, &a, &b, 2.0, 0.0);
        // segment along +y, point at +x: y x x = -z
        assert_relative_eq!(v, Vec3::new(0.0, 0.0, -mag), epsilon = 1e-14);
    }

    /// A long segment tends to the 2-D line vortex gamma / (2 pi h).
    #[test]
    fn long_segment_is_line_vortex() {
        let v = segment_velocity(
            &Vec3::new(0.0, 0.0, 0.2),
            &Vec3::new(0.0, -1e5, 0.0),
            &Vec3::new(0.0, 1e5, 0.0),
            1.0,
            0.0,
        );
        assert_relative_eq!(
            v.x,
            1.0 / (2.0 * std::f64::consts::PI * 0.2),
            max_relative = 1e-9
        );
    }

    /// Centre of a square ring of side s: |v| = 2 sqrt(2) gamma / (pi s), along the ring axis.
    #[test]
    fn square_ring_centre() {
        let s = 0.7;
        let v = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(s, 0.0, 0.0),
            Vec3::new(s, s, 0.0),
            Vec3::new(0.0, s, 0.0),
        ];
        let w = ring_velocity(&Vec3::new(s / 2.0, s / 2.0, 0.0), &v, 1.0, 0.0);
        assert_relative_eq!(
            w,
            Vec3::new(0.0, 0.0, 2.0 * 2f64.sqrt() / (std::f64::consts::PI * s)),
            epsilon = 1e-13
        );
    }

    #[test]
    fn point_on_segment_line_induces_nothing_and_is_finite() {
        let a = Vec3::new(0.0, 0.0, 0.0);
        let b = Vec3::new(1.0, 0.0, 0.0);
        for p in [Vec3::new(0.5, 0.0, 0.0), Vec3::new(2.0, 0.0, 0.0), a, b] {
            let v = segment_velocity(&p, &a, &b, 1.0, 0.0);
            assert!(v.norm() == 0.0, "{p:?}: {v:?}");
        }
        let v = segment_velocity(&a, &a, &a, 1.0, 0.0);
        assert!(v.norm() == 0.0);
    }

    /// Skew segments away from the origin, at their own rounded midpoints with a tiny core: exactly nothing (the
    /// cored kernel would return rounding noise up to 1.7e-5 gamma here); a point 1e-8 of the length off the line
    /// still sees the line vortex, gamma / (2 pi h) at the middle of a segment much longer than h.
    #[test]
    fn own_midpoint_induces_nothing_and_near_points_are_kept() {
        for i in 0..1000 {
            let t = i as f64 * 0.7137;
            let a = Vec3::new(
                0.1419 + 0.01 * t.sin(),
                2.0 + 0.9 * (0.3 * t).cos(),
                0.16143 * t.cos(),
            );
            let b = a + Vec3::new(
                0.05 * (1.3 * t).sin(),
                0.123 + 0.01 * t.cos(),
                0.0171 * (0.7 * t).sin(),
            );
            let mid = 0.5 * (a + b);
            assert_eq!(
                segment_velocity(&mid, &a, &b, 1.0, 1e-6).norm(),
                0.0,
                "segment {i}"
            );
            let len = (b - a).norm();
            let normal = (b - a).cross(&Vec3::new(1.0, 0.0, 0.0)).normalize();
            let h = 1e-8 * len;
            let v = segment_velocity(&(mid + h * normal), &a, &b, 1.0, 0.0).norm();
            let line = 1.0 / (2.0 * std::f64::consts::PI * h);
            assert!(
                (v / line - 1.0).abs() < 1e-6,
                "segment {i}: {v:e} vs {line:e}"
            );
        }
    }

    /// The core radius smooths the swirl near the line: v(h) = gamma h / (2 pi (h^2 + rc^2)) for a long segment.
    #[test]
    fn core_radius_regularises() {
        let rc = 0.1;
        let h = 0.05;
        let v = segment_velocity(
            &Vec3::new(0.0, 0.0, h),
            &Vec3::new(0.0, -1e4, 0.0),
            &Vec3::new(0.0, 1e4, 0.0),
            1.0,
            rc,
        );
        assert_relative_eq!(
            v.x,
            h / (2.0 * std::f64::consts::PI * (h * h + rc * rc)),
            max_relative = 1e-6
        );
    }

    #[test]
    fn unit_normalwash_matches_scalar() {
        let mut s = Segments::new();
        for k in 0..11 {
            let a = Vec3::new(0.2 * k as f64, 0.1, 0.0);
            s.push(&a, &(a + Vec3::new(0.0, 0.5, 0.1)), 7.0);
        }
        let p = Vec3::new(0.33, 0.2, 0.05);
        let n = Vec3::new(0.1, 0.2, 0.97).normalize();
        let mut out = vec![0.0; s.len()];
        unit_normalwash(&p, &n, &s, 0.0, &mut out);
        for (k, o) in out.iter().enumerate() {
            let (a, b, _) = s.get(k);
            assert_relative_eq!(
                *o,
                segment_velocity(&p, &a, &b, 1.0, 0.0).dot(&n),
                epsilon = 1e-13
            );
        }
    }

    #[test]
    fn batched_sum_equals_scalar_sum() {
        let mut s = Segments::new();
        let mut segs = Vec::new();
        for k in 0..37 {
            let a = Vec3::new(0.1 * k as f64, (k as f64 * 0.7).sin(), 0.05 * k as f64);
            let b = a + Vec3::new(0.3, 0.2 * (k as f64).cos(), -0.1);
            let g = 1.0 + 0.1 * k as f64;
            s.push(&a, &b, g);
            segs.push((a, b, g));
        }
        let points: Vec<Vec3> = (0..150)
            .map(|i| Vec3::new(0.03 * i as f64, 0.5, -0.2 + 0.01 * i as f64))
            .collect();
        let mut out = vec![Vec3::zeros(); points.len()];
        add_induced_velocities(&points, &[&s], 1e-3, &mut out);
        for (p, o) in points.iter().zip(&out) {
            let want: Vec3 = segs
                .iter()
                .map(|(a, b, g)| segment_velocity(p, a, b, *g, 1e-3))
                .sum();
            assert_relative_eq!(*o, want, epsilon = 1e-12);
        }
    }
}
