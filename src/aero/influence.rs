//! Bound-lattice topology and the aerodynamic influence matrix.
//!
//! The unknowns are the ring circulations of every surface (global panel order). The first wake ring row of each
//! surface is tied to its trailing-edge rings (Kutta condition: gamma_wake,0 = gamma_TE), so it belongs to the
//! bound system: per surface the "extended" vertex grid has `n_chord + 2` rows, the last being the first wake
//! point row behind the trailing-edge ring vertices. Each unique segment of that grid stores which unknowns
//! (with sign) it carries; the trailing-edge segment cancels exactly and is left out.
//!
//! Influence matrix: A[i][u] = n_i . v_u(c_i), the normalwash at collocation point i of ring u (plus its tied
//! wake ring) with unit circulation, assembled row by row in parallel (rayon) from the unit normalwash of the
//! ~2 N unique segments (half the work of summing 4 segments per ring). Cost O(N^2) per assembly.

use crate::aero::biot_savart::{Segments, unit_normalwash};
use crate::aero::far_field::RingTree;
use crate::aero::lattice::Lattice;
use crate::aero::patches::RingLattice;
use crate::math::Vec3;
use faer::Mat;
use rayon::prelude::*;

/// Where a bound segment's Kutta-Joukowski force goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ForceShare {
    /// A wake segment: force-free.
    None,
    /// All of it to one panel (global index).
    One(usize),
    /// Half to each of two panels.
    Halves(usize, usize),
}

/// The unique segments of the bound system and how they relate to the unknowns and panels.
#[derive(Debug, Clone)]
pub struct BoundTopology {
    /// Per surface, the index of its first vertex in the extended vertex array.
    pub vertex_offsets: Vec<usize>,
    /// Endpoint vertex indices (extended array) of each segment.
    pub seg_vertices: Vec<[usize; 2]>,
    /// Up to two (unknown, sign) pairs per segment; sign 0 marks an unused slot.
    pub seg_unknowns: Vec<[(usize, f64); 2]>,
    /// Force destination of each segment.
    pub seg_force: Vec<ForceShare>,
    /// Whether each segment belongs to the wake (the tied wake ring's sides and rear).
    pub seg_wake: Vec<bool>,
    /// Number of unknowns.
    pub n_unknowns: usize,
}

impl BoundTopology {
    /// The topology of `lat` (only its sizes are used).
    pub fn new(lat: &Lattice) -> Self {
        let mut t = BoundTopology {
            vertex_offsets: Vec::new(),
            seg_vertices: Vec::new(),
            seg_unknowns: Vec::new(),
            seg_force: Vec::new(),
            seg_wake: Vec::new(),
            n_unknowns: lat.len(),
        };
        let mut voff = 0;
        for (s, surf) in lat.surfaces.iter().enumerate() {
            let (nc, ns, off) = (surf.n_chord, surf.n_span, lat.offsets[s]);
            let w = ns + 1;
            let u = |i: usize, j: usize| off + i.min(nc - 1) * ns + j;
            t.vertex_offsets.push(voff);
            // spanwise segments: rows 0..nc-1 are bound, row nc (TE) cancels, row nc+1 closes the tied wake ring
            for r in (0..=nc + 1).filter(|&r| r != nc) {
                for j in 0..ns {
                    let a = voff + r * w + j;
                    let (slots, force) = if r == 0 {
                        ([(u(0, j), 1.0), (0, 0.0)], ForceShare::One(u(0, j)))
                    } else if r < nc {
                        (
                            [(u(r, j), 1.0), (u(r - 1, j), -1.0)],
                            ForceShare::One(u(r, j)),
                        )
                    } else {
                        ([(u(nc - 1, j), -1.0), (0, 0.0)], ForceShare::None)
                    };
                    t.seg_vertices.push([a, a + 1]);
                    t.seg_unknowns.push(slots);
                    t.seg_force.push(force);
                    t.seg_wake.push(r == nc + 1);
                }
            }
            // chordwise segments: rows 0..nc-1 bound, row nc the sides of the tied wake ring
            for r in 0..=nc {
                for j in 0..=ns {
                    let a = voff + r * w + j;
                    let left = (j > 0).then(|| u(r, j - 1));
                    let right = (j < ns).then(|| u(r, j));
                    let slots = [
                        left.map_or((0, 0.0), |k| (k, 1.0)),
                        right.map_or((0, 0.0), |k| (k, -1.0)),
                    ];
                    let force = if r == nc {
                        ForceShare::None
                    } else {
                        match (left, right) {
                            (Some(l), Some(rr)) => ForceShare::Halves(l, rr),
                            (Some(k), None) | (None, Some(k)) => ForceShare::One(k),
                            (None, None) => ForceShare::None,
                        }
                    };
                    t.seg_vertices.push([a, a + w]);
                    t.seg_unknowns.push(slots);
                    t.seg_force.push(force);
                    t.seg_wake.push(r == nc);
                }
            }
            voff += (nc + 2) * w;
        }
        t
    }

    /// The extended vertex array: each surface's ring vertices followed by `wake_row1[s]`, the point row that
    /// closes its first (tied) wake ring.
    pub fn extended_vertices(&self, lat: &Lattice, wake_row1: &[&[Vec3]]) -> Vec<Vec3> {
        let mut v = Vec::with_capacity(self.vertex_offsets.last().copied().unwrap_or(0) + 1);
        for (s, surf) in lat.surfaces.iter().enumerate() {
            v.extend_from_slice(&surf.vertices);
            v.extend_from_slice(wake_row1[s]);
        }
        v
    }

    /// Net circulation [m^2/s] of every segment for the unknowns `gamma`.
    pub fn segment_gamma(&self, gamma: &[f64]) -> Vec<f64> {
        self.seg_unknowns
            .iter()
            .map(|sl| {
                sl.iter()
                    .map(|&(u, s)| if s == 0.0 { 0.0 } else { s * gamma[u] })
                    .sum()
            })
            .collect()
    }

    /// The bound rings with circulations `gamma` (per surface its ring rows plus the tied first wake ring row,
    /// vertices from `vertices`, the extended array) as a far-field tree.
    pub fn ring_tree(&self, lat: &Lattice, vertices: &[Vec3], gamma: &[f64]) -> RingTree {
        let ring_gamma: Vec<Vec<f64>> = lat
            .surfaces
            .iter()
            .zip(&lat.offsets)
            .map(|(s, &off)| {
                let own = &gamma[off..off + s.len()];
                let te = &own[(s.n_chord - 1) * s.n_span..];
                own.iter().chain(te).copied().collect()
            })
            .collect();
        let lattices: Vec<RingLattice<'_>> = lat
            .surfaces
            .iter()
            .zip(&self.vertex_offsets)
            .zip(&ring_gamma)
            .map(|((s, &voff), g)| RingLattice {
                points: &vertices[voff..voff + (s.n_chord + 2) * (s.n_span + 1)],
                n_span: s.n_span,
                gamma: g,
                first_row: 0,
            })
            .collect();
        RingTree::new(&lattices)
    }

    /// The wake segments (the tied rings' sides and rear) of the extended `vertices` [m] with their net
    /// circulations from `seg_gamma` [m^2/s] (see [`Self::segment_gamma`]), scaled by `scale`.
    pub fn wake_segments(&self, vertices: &[Vec3], seg_gamma: &[f64], scale: f64) -> Segments {
        let carrying = |k: &usize| self.seg_wake[*k] && seg_gamma[*k] != 0.0;
        let mut segs = Segments::with_capacity((0..seg_gamma.len()).filter(carrying).count());
        for (k, [a, b]) in self.seg_vertices.iter().enumerate() {
            if carrying(&k) {
                segs.push(&vertices[*a], &vertices[*b], scale * seg_gamma[k]);
            }
        }
        segs
    }

    /// The influence matrix A (n x n) for collocation points `colloc`, normals `normals`; core radius `rc` [m]
    /// on the bound segments and `rc_wake` [m] on the tied wake rings' sides and rears.
    pub fn influence_matrix(
        &self,
        vertices: &[Vec3],
        colloc: &[Vec3],
        normals: &[Vec3],
        rc: f64,
        rc_wake: f64,
    ) -> Mat<f64> {
        let n = self.n_unknowns;
        // the normalwash of the bound segments first, then the wake's: segment k's is at `pos[k]`; the rows
        // sum them in segment order
        let (wake, bound): (Vec<usize>, Vec<usize>) = if rc_wake == rc {
            // one set: the same normalwash, rounding included, as a matrix of one core
            (Vec::new(), (0..self.seg_vertices.len()).collect())
        } else {
            (0..self.seg_vertices.len()).partition(|&k| self.seg_wake[k])
        };
        let n_bound = bound.len();
        let order: Vec<usize> = bound.into_iter().chain(wake).collect();
        let mut pos = vec![0; order.len()];
        for (i, &k) in order.iter().enumerate() {
            pos[k] = i;
        }
        let unit = |range: &[usize]| {
            let mut s = Segments::with_capacity(range.len());
            for &k in range {
                let [a, b] = self.seg_vertices[k];
                s.push(&vertices[a], &vertices[b], 1.0);
            }
            s
        };
        let (unit_bound, unit_wake) = (unit(&order[..n_bound]), unit(&order[n_bound..]));
        let nseg = order.len();
        let mut rows = vec![0.0; n * n];
        rows.par_chunks_mut(n).enumerate().for_each_init(
            || vec![0.0; nseg],
            |w, (i, row)| {
                let (wb, ww) = w.split_at_mut(n_bound);
                unit_normalwash(&colloc[i], &normals[i], &unit_bound, rc, wb);
                unit_normalwash(&colloc[i], &normals[i], &unit_wake, rc_wake, ww);
                for (sl, &at) in self.seg_unknowns.iter().zip(&pos) {
                    for &(u, s) in sl {
                        if s != 0.0 {
                            row[u] += s * w[at];
                        }
                    }
                }
            },
        );
        Mat::from_fn(n, n, |i, j| rows[i * n + j])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::biot_savart::ring_velocity;
    use crate::aero::lattice::{SurfaceGrid, SurfaceState};
    use approx::assert_relative_eq;

    /// The lattice of [`state`], its topology and its extended vertices with a tied wake row 0.2 m aft.
    fn with_tied_row() -> (Lattice, BoundTopology, Vec<Vec3>) {
        let lat = Lattice::new(&state()).unwrap();
        let topo = BoundTopology::new(&lat);
        let wake1: Vec<Vec3> = lat.surfaces[0]
            .trailing_vertices()
            .iter()
            .map(|p| p + Vec3::new(0.2, 0.0, 0.01))
            .collect();
        let v = topo.extended_vertices(&lat, &[&wake1]);
        (lat, topo, v)
    }

    fn state() -> SurfaceState {
        let (nc, ns) = (3, 4);
        let mut c = Vec::new();
        for i in 0..=nc {
            for j in 0..=ns {
                c.push(Vec3::new(
                    0.3 * i as f64 + 0.05 * j as f64,
                    j as f64 * 0.4,
                    0.02 * (i * j) as f64,
                ));
            }
        }
        SurfaceState {
            surfaces: vec![SurfaceGrid::at_rest(nc, ns, c)],
        }
    }

    /// Each matrix entry equals the direct sum of the ring (plus, on the TE row, the tied wake ring).
    #[test]
    fn influence_matrix_equals_ring_sums() {
        let (lat, topo, v) = with_tied_row();
        let s = &lat.surfaces[0];
        let a = topo.influence_matrix(&v, &s.collocation, &s.normals, 0.0, 0.0);
        let w = s.n_span + 1;
        for i in 0..lat.len() {
            for u in 0..lat.len() {
                let (r, j) = (u / s.n_span, u % s.n_span);
                let ring = |r: usize| {
                    [
                        v[r * w + j],
                        v[r * w + j + 1],
                        v[(r + 1) * w + j + 1],
                        v[(r + 1) * w + j],
                    ]
                };
                let mut vel = ring_velocity(&s.collocation[i], &ring(r), 1.0, 0.0);
                if r == s.n_chord - 1 {
                    vel += ring_velocity(&s.collocation[i], &ring(r + 1), 1.0, 0.0);
                }
                assert_relative_eq!(a[(i, u)], vel.dot(&s.normals[i]), epsilon = 1e-12);
            }
        }
    }

    /// With a wake core, the tied ring's sides and rear use it and the bound segments keep theirs: each entry
    /// equals the direct segment sum (the TE ring's rear and the tied ring's front cancel and are left out).
    #[test]
    fn influence_matrix_cores_the_tied_wake_segments() {
        use crate::aero::biot_savart::segment_velocity;
        let (lat, topo, v) = with_tied_row();
        let s = &lat.surfaces[0];
        let (rc, rc_w) = (1e-6, 0.15);
        let a = topo.influence_matrix(&v, &s.collocation, &s.normals, rc, rc_w);
        let sharp = topo.influence_matrix(&v, &s.collocation, &s.normals, rc, rc);
        let w = s.n_span + 1;
        let mut differs = 0.0_f64;
        for i in 0..lat.len() {
            let p = &s.collocation[i];
            for u in 0..lat.len() {
                let (r, j) = (u / s.n_span, u % s.n_span);
                let corner = |r: usize, jj: usize| v[r * w + jj];
                // ring r: front, right side, rear, left side (the rear left out on the trailing edge row)
                let seg = |a: Vec3, b: Vec3, c: f64| segment_velocity(p, &a, &b, 1.0, c);
                let mut vel = seg(corner(r, j), corner(r, j + 1), rc)
                    + seg(corner(r, j + 1), corner(r + 1, j + 1), rc)
                    + seg(corner(r + 1, j), corner(r, j), rc);
                if r + 1 < s.n_chord {
                    vel += seg(corner(r + 1, j + 1), corner(r + 1, j), rc);
                } else {
                    vel += seg(corner(r + 1, j + 1), corner(r + 2, j + 1), rc_w)
                        + seg(corner(r + 2, j + 1), corner(r + 2, j), rc_w)
                        + seg(corner(r + 2, j), corner(r + 1, j), rc_w);
                }
                assert_relative_eq!(a[(i, u)], vel.dot(&s.normals[i]), epsilon = 1e-12);
                differs = differs.max((a[(i, u)] - sharp[(i, u)]).abs());
            }
        }
        assert!(
            differs > 1e-3,
            "the wake core changes the matrix: {differs}"
        );
    }

    /// The bound-ring tree summed exactly equals the direct sum of every ring plus the tied wake ring.
    #[test]
    fn ring_tree_holds_bound_and_tied_rings() {
        let (lat, topo, v) = with_tied_row();
        let s = &lat.surfaces[0];
        let gamma: Vec<f64> = (0..lat.len()).map(|u| 1.0 + 0.3 * u as f64).collect();
        let tree = topo.ring_tree(&lat, &v, &gamma);
        let p = Vec3::new(0.4, 0.5, 0.2);
        let mut got = [Vec3::zeros()];
        crate::aero::far_field::add_velocities(&[&tree], &[p], 0.0, 0.0, &mut got);
        let w = s.n_span + 1;
        let mut want = Vec3::zeros();
        for r in 0..=s.n_chord {
            for j in 0..s.n_span {
                let ring = [
                    v[r * w + j],
                    v[r * w + j + 1],
                    v[(r + 1) * w + j + 1],
                    v[(r + 1) * w + j],
                ];
                let g = gamma[r.min(s.n_chord - 1) * s.n_span + j];
                want += ring_velocity(&p, &ring, g, 0.0);
            }
        }
        assert_relative_eq!(got[0], want, epsilon = 1e-12);
    }
}
