//! Far field of a cluster of vortex rings as a doublet multipole expansion to second order.
//!
//! A planar vortex ring of circulation Gamma induces, outside it, the velocity of a uniform doublet sheet of
//! strength Gamma over its area (Katz & Plotkin 2001, sec. 10.4); a point doublet of moment m at x induces
//!   v_c(p) = 1/(4 pi) m_a d_a d_c psi(p - x),   psi(r) = 1/|r|
//! (summation over repeated indices; this is v = (3 (m . r) r / |r|^2 - m) / (4 pi |r|^3)). Each ring is split
//! into two triangles (a, b, c) and (a, c, d), each a doublet sheet of moment Gamma A_t (vector area) about its
//! centroid g_t with normalised second area moment J_t = (1/12) sum_i (v_i - g_t)(v_i - g_t)^T. Expanding psi about
//! a centre c (r = p - c, s = x - c) to second order gives
//!   v_c = 1/(4 pi) [ M_a d_ac psi - Q_ab d_abc psi + 1/2 T_abd d_abdc psi ],
//! with the moments M_a = sum m_a, Q_ab = sum m_a s_b, T_abd = sum m_a (s_b s_d + J_bd). The truncation error is
//! of order (R / |r|)^3 of the cluster's contribution for a cluster of radius R (plain doublets: (R / |r|)^2, or
//! (R / |r|) when the centre is not the moment centroid). Moments of a parent are those of its children shifted to
//! the parent centre (exact). Positions in m, moments in m^2 * m^2/s (circulation times area), velocities in m/s.

use crate::aero::biot_savart::FOUR_PI_INV;
use crate::math::simd::{Kernel, dispatch, madd};
use crate::math::xyz::{Xyz, XyzBlock, XyzMut};
use crate::math::{Mat3, Vec3};

/// Moments of a cluster of doublets about `centre`.
#[derive(Debug, Clone, Copy)]
pub struct Expansion {
    /// Expansion centre [m].
    pub centre: Vec3,
    /// Summed moment M [m^4/s].
    pub m: Vec3,
    /// First moment Q_ab = sum m_a s_b [m^5/s].
    q: Mat3,
    /// Second moments: `t[a]` is the symmetric matrix T_a.. = sum m_a (s s^T + J) [m^6/s].
    t: [Mat3; 3],
}

/// Values per far cluster handed to [`add_far_velocities`]: centre (3), M (3), Q row-major (9), trace Q (1),
/// T_a (6 per a: xx, yy, zz, xy, xz, yz), 2 u + w (3) with u_d = T_aad and w_a = T_abb; all moments / (4 pi).
pub const RECORD: usize = 37;

/// The two triangle doublet sheets of ring `v` (circulation order) with circulation `gamma` [m^2/s]:
/// (moment [m^4/s], centroid [m], normalised second area moment [m^2]).
pub fn ring_doublets(v: &[Vec3; 4], gamma: f64) -> [(Vec3, Vec3, Mat3); 2] {
    let tri = |a: Vec3, b: Vec3, c: Vec3| {
        let g = (a + b + c) / 3.0;
        let j = [a, b, c]
            .iter()
            .map(|p| (p - g) * (p - g).transpose())
            .sum::<Mat3>()
            / 12.0;
        (0.5 * gamma * (b - a).cross(&(c - a)), g, j)
    };
    [tri(v[0], v[1], v[2]), tri(v[0], v[2], v[3])]
}

impl Expansion {
    /// No moments, about `centre`.
    pub fn zero(centre: Vec3) -> Self {
        Self {
            centre,
            m: Vec3::zeros(),
            q: Mat3::zeros(),
            t: [Mat3::zeros(); 3],
        }
    }

    /// Add a doublet sheet of moment `m` at `x` with normalised second area moment `j` (zero for a point).
    pub fn add_doublet(&mut self, m: &Vec3, x: &Vec3, j: &Mat3) {
        let s = x - self.centre;
        let ss = s * s.transpose() + j;
        self.m += m;
        self.q += m * s.transpose();
        for a in 0..3 {
            self.t[a] += m[a] * ss;
        }
    }

    /// Add the moments of `other`, shifted to this centre.
    pub fn add_shifted(&mut self, other: &Expansion) {
        let d = other.centre - self.centre;
        let dd = d * d.transpose();
        self.m += other.m;
        self.q += other.q + other.m * d.transpose();
        for a in 0..3 {
            let qa = other.q.row(a).transpose();
            self.t[a] += other.t[a] + qa * d.transpose() + d * qa.transpose() + other.m[a] * dd;
        }
    }

    /// The values [`add_far_velocities`] reads.
    pub fn record(&self) -> [f64; RECORD] {
        let mut r = [0.0; RECORD];
        r[..3].copy_from_slice(self.centre.as_slice());
        let m = self.m * FOUR_PI_INV;
        r[3..6].copy_from_slice(m.as_slice());
        let q = self.q * FOUR_PI_INV;
        for a in 0..3 {
            for b in 0..3 {
                r[6 + 3 * a + b] = q[(a, b)];
            }
        }
        r[15] = q.trace();
        let mut uw = Vec3::zeros();
        for a in 0..3 {
            let t = self.t[a] * FOUR_PI_INV;
            let o = 16 + 6 * a;
            r[o..o + 6].copy_from_slice(&[
                t[(0, 0)],
                t[(1, 1)],
                t[(2, 2)],
                t[(0, 1)],
                t[(0, 2)],
                t[(1, 2)],
            ]);
            uw += 2.0 * t.row(a).transpose();
            uw[a] += t.trace();
        }
        r[34..37].copy_from_slice(uw.as_slice());
        r
    }
}

/// Add to `v[i]` the velocity [m/s] of every far cluster `records` (see [`Expansion::record`]) at `p[i]` [m].
pub fn add_far_velocities(records: &[[f64; RECORD]], p: Xyz<'_>, v: XyzMut<'_>) {
    dispatch(FarSum { records, p, v });
}

/// Points per pass of [`FarSum`]: their sums stay on the stack.
const CHUNK: usize = 32;

/// The kernel of [`add_far_velocities`].
struct FarSum<'a> {
    records: &'a [[f64; RECORD]],
    p: Xyz<'a>,
    v: XyzMut<'a>,
}

/// The three orders of the module formula with r = p - c:
///   M_a d_ac psi = (3 (M . r) r - r^2 M) / r^5,
///   -Q_ab d_abc psi = 15 (r . Q r) r / r^7 - 3 (tr Q r + Q r + Q^T r) / r^5,
///   T_abd d_abdc psi = 105 tau r / r^9 - 15 (((2u + w) . r) r + y + 2 z) / r^7 + 3 (2u + w) / r^5,
/// with y_c = r . T_c r, z = sum_a r_a T_a r, tau = r . y.
impl Kernel for FarSum<'_> {
    type Output = ();
    #[inline(always)]
    fn run<const FMA: bool>(self) {
        let Self { records, p, v } = self;
        let all = p.len();
        for start in (0..all).step_by(CHUNK) {
            let end = (start + CHUNK).min(all);
            let n = end - start;
            let (px, py, pz) = (&p.x[start..end], &p.y[start..end], &p.z[start..end]);
            let mut out = XyzMut {
                x: &mut v.x[start..end],
                y: &mut v.y[start..end],
                z: &mut v.z[start..end],
            };
            let mut sums = XyzBlock::<CHUNK>::copy_of(&out);
            let w = sums.view_mut();
            let (vx, vy, vz) = (&mut w.x[..n], &mut w.y[..n], &mut w.z[..n]);
            let m = madd::<FMA>;
            // a . (x, y, z)
            let dot = |a: f64, b: f64, c: f64, x: f64, y: f64, z: f64| m(a, x, m(b, y, c * z));
            for c in records {
                let sym = |o: usize, x: f64, y: f64, z: f64| {
                    [
                        dot(c[o], c[o + 3], c[o + 4], x, y, z),
                        dot(c[o + 3], c[o + 1], c[o + 5], x, y, z),
                        dot(c[o + 4], c[o + 5], c[o + 2], x, y, z),
                    ]
                };
                for i in 0..n {
                    let (x, y, z) = (px[i] - c[0], py[i] - c[1], pz[i] - c[2]);
                    let r2 = dot(x, y, z, x, y, z);
                    let ir = 1.0 / r2.sqrt();
                    let ir2 = ir * ir;
                    let ir5 = ir2 * ir2 * ir;
                    let ir7 = ir5 * ir2;
                    // order 0
                    let mr3 = 3.0 * dot(c[3], c[4], c[5], x, y, z);
                    let mut ox = m(mr3, x, -r2 * c[3]);
                    let mut oy = m(mr3, y, -r2 * c[4]);
                    let mut oz = m(mr3, z, -r2 * c[5]);
                    // order 1
                    let qr = [
                        dot(c[6], c[7], c[8], x, y, z),
                        dot(c[9], c[10], c[11], x, y, z),
                        dot(c[12], c[13], c[14], x, y, z),
                    ];
                    let qtr = [
                        dot(c[6], c[9], c[12], x, y, z),
                        dot(c[7], c[10], c[13], x, y, z),
                        dot(c[8], c[11], c[14], x, y, z),
                    ];
                    let rqr = dot(qr[0], qr[1], qr[2], x, y, z);
                    ox -= 3.0 * m(c[15], x, qr[0] + qtr[0]);
                    oy -= 3.0 * m(c[15], y, qr[1] + qtr[1]);
                    oz -= 3.0 * m(c[15], z, qr[2] + qtr[2]);
                    // order 2 (halved)
                    let t0 = sym(16, x, y, z);
                    let t1 = sym(22, x, y, z);
                    let t2 = sym(28, x, y, z);
                    let yv = [
                        dot(t0[0], t0[1], t0[2], x, y, z),
                        dot(t1[0], t1[1], t1[2], x, y, z),
                        dot(t2[0], t2[1], t2[2], x, y, z),
                    ];
                    let zv = [
                        dot(t0[0], t1[0], t2[0], x, y, z),
                        dot(t0[1], t1[1], t2[1], x, y, z),
                        dot(t0[2], t1[2], t2[2], x, y, z),
                    ];
                    let tau = dot(yv[0], yv[1], yv[2], x, y, z);
                    ox = m(1.5, c[34], ox);
                    oy = m(1.5, c[35], oy);
                    oz = m(1.5, c[36], oz);
                    // coefficient of r / r^7: 15 r . Q r - 7.5 (2u + w) . r + 52.5 tau / r^2
                    let o7 = m(
                        52.5 * tau,
                        ir2,
                        m(15.0, rqr, -7.5 * dot(c[34], c[35], c[36], x, y, z)),
                    );
                    let sx = m(o7, x, -7.5 * m(2.0, zv[0], yv[0]));
                    let sy = m(o7, y, -7.5 * m(2.0, zv[1], yv[1]));
                    let sz = m(o7, z, -7.5 * m(2.0, zv[2], yv[2]));
                    vx[i] += m(ox, ir5, sx * ir7);
                    vy[i] += m(oy, ir5, sy * ir7);
                    vz[i] += m(oz, ir5, sz * ir7);
                }
            }
            sums.store(&mut out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::biot_savart::ring_velocity;

    fn far(e: &Expansion, p: &Vec3) -> Vec3 {
        let mut v = XyzBlock::<1>::zeros(1);
        add_far_velocities(
            &[e.record()],
            XyzBlock::<1>::from_vecs([*p].into_iter()).view(),
            v.view_mut(),
        );
        v.get(0)
    }

    /// A curved, non-uniform 3 x 3 ring cluster (radius about 0.2 m) seen from 1, 2 and 4 m: the expansion
    /// about an off-centre point matches the exact ring sum to (R / d)^3 of its size (error ratio about 8 per
    /// doubling, below 1e-2 relative at d = 5 R), and the moments built from two sub-clusters shifted to the same
    /// centre give the same velocities as the moments built directly.
    #[test]
    fn second_order_expansion_converges_cubically() {
        let pt = |k: usize, j: usize| {
            let (k, j) = (k as f64 * 0.13, j as f64 * 0.12);
            Vec3::new(k + 0.02 * j, j, 0.1 * k * k - 0.05 * j)
        };
        let rings: Vec<([Vec3; 4], f64)> = (0..3)
            .flat_map(|k| {
                (0..3).map(move |j| {
                    let ring = [pt(k, j), pt(k, j + 1), pt(k + 1, j + 1), pt(k + 1, j)];
                    (ring, 1.0 + 0.4 * k as f64 - 0.3 * j as f64)
                })
            })
            .collect();
        let centre = Vec3::new(0.22, 0.15, 0.03);
        let mut whole = Expansion::zero(centre);
        let mut parts = [
            Expansion::zero(Vec3::new(0.1, 0.1, 0.0)),
            Expansion::zero(Vec3::new(0.3, 0.2, 0.1)),
        ];
        for (u, (ring, g)) in rings.iter().enumerate() {
            for (m, x, j) in ring_doublets(ring, *g) {
                whole.add_doublet(&m, &x, &j);
                parts[u % 2].add_doublet(&m, &x, &j);
            }
        }
        let mut merged = Expansion::zero(centre);
        merged.add_shifted(&parts[0]);
        merged.add_shifted(&parts[1]);
        let dir = Vec3::new(0.3, -0.5, 0.8).normalize();
        let mut errs = Vec::new();
        for d in [1.0, 2.0, 4.0] {
            let p = centre + d * dir;
            let exact: Vec3 = rings
                .iter()
                .map(|(r, g)| ring_velocity(&p, r, *g, 0.0))
                .sum();
            let approx = far(&whole, &p);
            let err = (approx - exact).norm() / exact.norm();
            assert!((far(&merged, &p) - approx).norm() <= 1e-12 * exact.norm());
            errs.push(err);
        }
        println!("relative errors {errs:?}");
        assert!(errs[0] < 1e-2, "{errs:?}");
        assert!(
            errs[0] / errs[1] > 6.0 && errs[1] / errs[2] > 6.0,
            "{errs:?}"
        );
    }
}
