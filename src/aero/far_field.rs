//! Hierarchical (Barnes-Hut) far-field summation of the velocity induced by structured vortex-ring lattices (the
//! wake, and the bound rings seen from the loads' segment midpoints and from a free wake).
//!
//! Each lattice is cut into a quadtree of ring rectangles: leaves of at most 4 x 4 rings (a [`Patches`] entry,
//! summed exactly segment by segment), each inner node halving its rectangle along the directions in which it is
//! long (so nodes stay about square on the lattice). Every node holds the second-order doublet expansion of its
//! rings about their |Gamma A|-weighted centre (`multipole`) and a radius R bounding its ring vertices about that
//! centre. Target points are split into compact groups of at most 32; a group (centre c_t, radius r_t) walks every
//! tree from the roots and takes a node as its expansion when |centre - c_t| - r_t > R / theta, else opens it; the
//! leaves it reaches are summed exactly. The error of an accepted node is of order theta^3 of its own
//! contribution; theta = 0 sums everything exactly. Cost per group: the exact near field (leaves within about
//! R_leaf / theta) plus O(log N) expansions per distant region, instead of O(N) segments.

use crate::aero::multipole::{Expansion, RECORD, add_far_velocities, ring_doublets};
use crate::aero::patches::{MAX_POINTS, MAX_SIDE, Patches, RingLattice};
use crate::aero::wake::SurfaceWake;
use crate::math::xyz::XyzBlock;
use crate::math::{Mat3, Vec3};
use rayon::prelude::*;

/// One quadtree node: a rectangle of rings of one lattice.
#[derive(Debug, Clone)]
struct Node {
    /// The node's expansion (see `multipole`), centre first.
    far: [f64; RECORD],
    /// Radius [m] about the expansion centre bounding every ring vertex.
    radius: f64,
    /// Children (first `n_children` used), or none for a leaf.
    children: [u32; 4],
    n_children: u8,
    /// Patch index of a leaf.
    patch: u32,
    /// No segment with circulation below this node: skipped.
    empty: bool,
}

/// A node under construction: its expansion, |Gamma A| sum (centre weight) and bounding radius.
struct Built {
    index: u32,
    expansion: Expansion,
    weight: f64,
    radius: f64,
}

/// Ring lattices as quadtrees of blocks (see the module docs).
#[derive(Debug, Clone, Default)]
pub struct RingTree {
    patches: Patches,
    nodes: Vec<Node>,
    roots: Vec<u32>,
}

impl RingTree {
    /// The tree of `lattices` (rings from each one's `first_row` on).
    pub fn new(lattices: &[RingLattice<'_>]) -> Self {
        // one tree per lattice, in parallel, then joined
        let parts: Vec<RingTree> = lattices
            .par_iter()
            .map(|lat| {
                let mut t = Self::default();
                let (k0, k1) = (lat.first_row, lat.ring_rows());
                // a quadtree has fewer inner nodes than leaves
                let leaves =
                    (k1.saturating_sub(k0)).div_ceil(MAX_SIDE) * lat.n_span.div_ceil(MAX_SIDE);
                t.nodes.reserve(2 * leaves);
                t.patches.reserve_blocks(leaves);
                if k0 < k1 && lat.n_span > 0 {
                    let root = t.build(lat, k0..k1, 0..lat.n_span);
                    t.roots.push(root.index);
                }
                t
            })
            .collect();
        let mut t = Self::default();
        let (mut verts, mut segs) = (0, 0);
        for part in &parts {
            let (v, s) = part.patches.sizes();
            (verts, segs) = (verts + v, segs + s);
        }
        t.patches
            .reserve(parts.iter().map(|p| p.patches.len()).sum(), verts, segs);
        t.nodes.reserve(parts.iter().map(|p| p.nodes.len()).sum());
        t.roots.reserve(parts.len());
        for part in parts {
            let (n0, p0) = (t.nodes.len() as u32, t.patches.len() as u32);
            t.patches.append(&part.patches);
            t.roots.extend(part.roots.iter().map(|r| r + n0));
            t.nodes.extend(part.nodes.into_iter().map(|mut node| {
                if node.n_children == 0 {
                    node.patch += p0;
                } else {
                    for c in &mut node.children[..node.n_children as usize] {
                        *c += n0;
                    }
                }
                node
            }));
        }
        t
    }

    /// The tree of ring rows `first_row..` of every wake.
    pub fn of_wakes(wakes: &[SurfaceWake], first_row: usize) -> Self {
        let lattices: Vec<RingLattice<'_>> = wakes
            .iter()
            .map(|w| RingLattice {
                points: &w.points,
                n_span: w.n_span,
                gamma: &w.gamma,
                first_row,
            })
            .collect();
        Self::new(&lattices)
    }

    /// True without rings.
    pub fn is_empty(&self) -> bool {
        self.roots.is_empty()
    }

    fn build(
        &mut self,
        lat: &RingLattice<'_>,
        rows: std::ops::Range<usize>,
        cols: std::ops::Range<usize>,
    ) -> Built {
        if rows.len() <= MAX_SIDE && cols.len() <= MAX_SIDE {
            return self.leaf(lat, rows, cols);
        }
        // halve along each direction that is long (by size on the lattice, at least half the other one)
        let extent = |a: Vec3, b: Vec3| (b - a).norm();
        let along_rows = extent(
            lat.point(rows.start, cols.start),
            lat.point(rows.end, cols.start),
        )
        .max(extent(
            lat.point(rows.start, cols.end),
            lat.point(rows.end, cols.end),
        ));
        let along_cols = extent(
            lat.point(rows.start, cols.start),
            lat.point(rows.start, cols.end),
        )
        .max(extent(
            lat.point(rows.end, cols.start),
            lat.point(rows.end, cols.end),
        ));
        let mut split_r = rows.len() > MAX_SIDE && along_rows >= 0.5 * along_cols;
        let mut split_c = cols.len() > MAX_SIDE && along_cols >= 0.5 * along_rows;
        if !split_r && !split_c {
            split_r = rows.len() > MAX_SIDE;
            split_c = !split_r;
        }
        // the one or two halves of a range (no allocation: this runs for every node of every step's trees)
        let halves = |r: &std::ops::Range<usize>, split: bool| {
            let mid = if split {
                r.start + r.len().div_ceil(2 * MAX_SIDE) * MAX_SIDE
            } else {
                r.end
            };
            [r.start..mid, mid..r.end]
                .into_iter()
                .filter(|h| !h.is_empty())
        };
        let mut kid_slots: [Option<Built>; 4] = [None, None, None, None];
        let mut n_kids = 0;
        for r in halves(&rows, split_r) {
            for c in halves(&cols, split_c) {
                kid_slots[n_kids] = Some(self.build(lat, r.clone(), c));
                n_kids += 1;
            }
        }
        let kids = || kid_slots[..n_kids].iter().flatten();
        let weight: f64 = kids().map(|k| k.weight).sum();
        let centre = if weight > 0.0 {
            kids().map(|k| k.weight * k.expansion.centre).sum::<Vec3>() / weight
        } else {
            kids().map(|k| k.expansion.centre).sum::<Vec3>() / n_kids as f64
        };
        let mut expansion = Expansion::zero(centre);
        let mut children = [0u32; 4];
        for (slot, k) in children.iter_mut().zip(kids()) {
            expansion.add_shifted(&k.expansion);
            *slot = k.index;
        }
        let radius = kids()
            .map(|k| (k.expansion.centre - centre).norm() + k.radius)
            .fold(0.0, f64::max);
        let empty = kids().all(|k| self.nodes[k.index as usize].empty);
        self.nodes.push(Node {
            far: expansion.record(),
            radius,
            children,
            n_children: n_kids as u8,
            patch: 0,
            empty,
        });
        Built {
            index: (self.nodes.len() - 1) as u32,
            expansion,
            weight,
            radius,
        }
    }

    fn leaf(
        &mut self,
        lat: &RingLattice<'_>,
        rows: std::ops::Range<usize>,
        cols: std::ops::Range<usize>,
    ) -> Built {
        // two triangle sheets per ring, at most MAX_SIDE^2 rings (on the stack: a leaf is built per block of
        // rings of every step's trees)
        let mut store = [(Vec3::zeros(), Vec3::zeros(), Mat3::zeros()); 2 * MAX_SIDE * MAX_SIDE];
        let mut n = 0;
        for k in rows.clone() {
            for j in cols.clone() {
                for sheet in ring_doublets(&lat.ring(k, j), lat.gamma(k, j)) {
                    store[n] = sheet;
                    n += 1;
                }
            }
        }
        let sheets = &store[..n];
        let weight: f64 = sheets.iter().map(|(m, _, _)| m.norm()).sum();
        let centre = if weight > 0.0 {
            sheets.iter().map(|(m, x, _)| m.norm() * x).sum::<Vec3>() / weight
        } else {
            sheets.iter().map(|(_, x, _)| x).sum::<Vec3>() / sheets.len() as f64
        };
        let mut expansion = Expansion::zero(centre);
        for (m, x, j) in sheets {
            expansion.add_doublet(m, x, j);
        }
        let patch = self.patches.push(lat, rows, cols);
        let radius = self
            .patches
            .vertices(patch)
            .map(|v| (v - centre).norm())
            .fold(0.0, f64::max);
        self.nodes.push(Node {
            far: expansion.record(),
            radius,
            children: [0; 4],
            n_children: 0,
            patch: patch as u32,
            empty: self.patches.segment_count(patch) == 0,
        });
        Built {
            index: (self.nodes.len() - 1) as u32,
            expansion,
            weight,
            radius,
        }
    }
}

/// Add to `out[i]` the velocity [m/s] that the rings of all `trees` induce at `points[i]` [m], core radius `rc`
/// [m] on the exactly summed segments, far nodes as doublets for `theta > 0` (see the module docs). Parallel over
/// groups of points (rayon).
pub fn add_velocities(trees: &[&RingTree], points: &[Vec3], rc: f64, theta: f64, out: &mut [Vec3]) {
    assert_eq!(points.len(), out.len(), "one output per point");
    if points.is_empty() || trees.iter().all(|t| t.is_empty()) {
        return;
    }
    let (order, bounds) = compact_groups(points);
    let mut res = vec![Vec3::zeros(); points.len()];
    let mut parts = Vec::with_capacity(bounds.len());
    let mut rest = res.as_mut_slice();
    for w in bounds.windows(2) {
        let (head, tail) = rest.split_at_mut(w[1] - w[0]);
        parts.push((&order[w[0]..w[1]], head));
        rest = tail;
    }
    parts.into_par_iter().for_each(|(idx, r)| {
        SCRATCH.with_borrow_mut(|s| s.group(trees, points, idx, rc * rc, theta, r))
    });
    for (&i, v) in order.iter().zip(&res) {
        out[i] += v;
    }
}

/// Points per SIMD vector (AVX2, f64) and more: group sizes are rounded up to a multiple of it.
const PAD: usize = 8;

thread_local! {
    /// Each thread's work space, kept from one group and one call to the next (no allocation once grown).
    static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::new(Scratch::default());
}

/// Per-thread work space of one target group.
#[derive(Default)]
struct Scratch {
    stack: Vec<(u32, u32)>,
    near: Vec<Vec<u32>>,
    far: Vec<[f64; RECORD]>,
}

impl Scratch {
    /// Velocities at the points `points[idx]` (one group) into `res`.
    fn group(
        &mut self,
        trees: &[&RingTree],
        points: &[Vec3],
        idx: &[usize],
        rc2: f64,
        theta: f64,
        res: &mut [Vec3],
    ) {
        let n = idx.len();
        // padded to whole SIMD vectors with copies of the last point (results discarded): no scalar tail loops
        let n_pad = n.next_multiple_of(PAD).min(MAX_POINTS);
        let p = XyzBlock::<MAX_POINTS>::from_vecs((0..n_pad).map(|l| points[idx[l.min(n - 1)]]));
        let ct = idx.iter().map(|&i| points[i]).sum::<Vec3>() / n as f64;
        let rt = idx
            .iter()
            .map(|&i| (points[i] - ct).norm())
            .fold(0.0, f64::max);
        // walk: near leaves per tree, far nodes of all trees
        self.far.clear();
        self.near.resize(trees.len(), Vec::new());
        self.stack.clear();
        for (t, tree) in trees.iter().enumerate() {
            self.near[t].clear();
            self.stack.extend(tree.roots.iter().map(|&r| (t as u32, r)));
        }
        while let Some((t, i)) = self.stack.pop() {
            let nd = &trees[t as usize].nodes[i as usize];
            if nd.empty {
                continue;
            }
            let centre = Vec3::new(nd.far[0], nd.far[1], nd.far[2]);
            if theta > 0.0 && (centre - ct).norm() - rt > nd.radius / theta {
                self.far.push(nd.far);
            } else if nd.n_children == 0 {
                self.near[t as usize].push(nd.patch);
            } else {
                let kids = &nd.children[..nd.n_children as usize];
                self.stack.extend(kids.iter().map(|&c| (t, c)));
            }
        }
        let mut v = XyzBlock::<MAX_POINTS>::zeros(n_pad);
        for (tree, near) in trees.iter().zip(&self.near) {
            tree.patches
                .add_velocities(near, p.view(), rc2, v.view_mut());
        }
        add_far_velocities(&self.far, p.view(), v.view_mut());
        for (l, r) in res.iter_mut().enumerate() {
            *r = v.get(l);
        }
    }
}

/// Split the points into spatially compact groups of at most `MAX_POINTS` (recursive halving along the widest
/// axis): returns a permutation of the point indices and the group boundaries in it.
fn compact_groups(points: &[Vec3]) -> (Vec<usize>, Vec<usize>) {
    let mut order: Vec<usize> = (0..points.len()).collect();
    // halving leaves groups of more than MAX_POINTS / 2 points, and a stack of at most one pending half per level
    let mut bounds = Vec::with_capacity(2 * points.len().div_ceil(MAX_POINTS) + 1);
    bounds.push(0);
    let mut stack =
        Vec::with_capacity(2 * (usize::BITS - points.len().leading_zeros()) as usize + 2);
    stack.push((0, points.len()));
    while let Some((a, b)) = stack.pop() {
        if b - a <= MAX_POINTS {
            bounds.push(b);
            continue;
        }
        let idx = &mut order[a..b];
        let (mut lo, mut hi) = (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY));
        for &i in idx.iter() {
            lo = lo.inf(&points[i]);
            hi = hi.sup(&points[i]);
        }
        let axis = (hi - lo).imax();
        let mid = idx.len() / 2;
        idx.select_nth_unstable_by(mid, |&p, &q| points[p][axis].total_cmp(&points[q][axis]));
        // right half first on the stack, so the left one is finished first and `bounds` grows in order
        stack.push((a + mid, b));
        stack.push((a, a + mid));
    }
    (order, bounds)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Largest |far field (theta = 0.25) - exact sum| at `points`, relative to the largest exact velocity.
    fn relative_error(tree: &RingTree, points: &[Vec3], rc: f64) -> f64 {
        let mut exact = vec![Vec3::zeros(); points.len()];
        let mut approx = vec![Vec3::zeros(); points.len()];
        add_velocities(&[tree], points, rc, 0.0, &mut exact);
        add_velocities(&[tree], points, rc, 0.25, &mut approx);
        let vmax = exact.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let err = exact
            .iter()
            .zip(&approx)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max);
        err / vmax
    }
    use crate::aero::biot_savart::ring_velocity;

    /// A long wake sheet (80 rows x 40 columns, varying circulation): the far-field sum stays within 0.03 % of the
    /// exact sum (relative to the largest velocity) at points on and near the wing ahead of it, for theta = 0.25
    /// (measured 5e-5; the one-level plain-doublet blocks this replaced gave 1.3e-3).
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
        let tree = RingTree::of_wakes(std::slice::from_ref(&w), 1);
        let points: Vec<Vec3> = (0..300)
            .map(|i| {
                Vec3::new(
                    0.1 + 0.9 * (i % 10) as f64 / 10.0,
                    -3.9 + 7.8 * (i / 10) as f64 / 30.0,
                    0.01,
                )
            })
            .collect();
        let e = relative_error(&tree, &points, 1e-9);
        println!("far-field relative error {e:.2e}");
        assert!(e < 3e-4, "relative error {e}");
    }

    /// A wavy, skewed lattice of 13 x 22 rings (sizes not multiples of the leaf side) and a wake-like lattice with
    /// its first row absent: with theta = 0 the tree sums every ring exactly once (equal to the direct ring sum to
    /// rounding, 1e-12 of the largest velocity); with theta = 0.25 the velocities at the first lattice's own
    /// segment midpoints (the loads' targets, in the sheet) stay within 1e-3 of the largest one (measured 7e-6).
    #[test]
    fn tree_sums_every_ring_once() {
        let grid = |rows: usize, ns: usize, x0: f64| -> Vec<Vec3> {
            (0..=rows)
                .flat_map(|k| {
                    (0..=ns).map(move |j| {
                        let (k, j) = (k as f64, j as f64);
                        Vec3::new(
                            x0 + 0.1 * k + 0.01 * j,
                            0.1 * j,
                            0.02 * (0.7 * k).sin() * (0.3 * j).cos(),
                        )
                    })
                })
                .collect()
        };
        let (p1, p2) = (grid(13, 22, 0.0), grid(9, 22, 1.35));
        let g1: Vec<f64> = (0..13 * 22)
            .map(|u| 1.0 + 0.5 * (0.37 * u as f64).sin())
            .collect();
        let g2: Vec<f64> = (0..9 * 22)
            .map(|u| 0.8 - 0.3 * (0.21 * u as f64).cos())
            .collect();
        let lats = [
            RingLattice {
                points: &p1,
                n_span: 22,
                gamma: &g1,
                first_row: 0,
            },
            RingLattice {
                points: &p2,
                n_span: 22,
                gamma: &g2,
                first_row: 1,
            },
        ];
        let tree = RingTree::new(&lats);
        let l = &lats[0];
        let mut mids = Vec::new();
        for k in 0..=13 {
            for j in 0..22 {
                mids.push(0.5 * (l.point(k, j) + l.point(k, j + 1)));
            }
        }
        for k in 0..13 {
            for j in 0..=22 {
                mids.push(0.5 * (l.point(k, j) + l.point(k + 1, j)));
            }
        }
        let off: Vec<Vec3> = (0..50)
            .map(|i| {
                Vec3::new(
                    0.05 * i as f64,
                    1.1 - 0.03 * i as f64,
                    0.2 - 0.01 * i as f64,
                )
            })
            .collect();
        let rc = 1e-6;
        let mut exact = vec![Vec3::zeros(); off.len()];
        add_velocities(&[&tree], &off, rc, 0.0, &mut exact);
        let direct: Vec<Vec3> = off
            .iter()
            .map(|p| {
                let mut v = Vec3::zeros();
                for lat in &lats {
                    for k in lat.first_row..lat.ring_rows() {
                        for j in 0..lat.n_span {
                            v += ring_velocity(p, &lat.ring(k, j), lat.gamma(k, j), rc);
                        }
                    }
                }
                v
            })
            .collect();
        let vmax = direct.iter().map(|v| v.norm()).fold(0.0, f64::max);
        for (a, b) in exact.iter().zip(&direct) {
            assert!((a - b).norm() <= 1e-12 * vmax, "{a:?} vs {b:?}");
        }
        let e = relative_error(&tree, &mids, rc);
        println!("in-sheet far-field relative error {e:.2e}");
        assert!(e < 1e-3, "relative error {e}");
    }
}
