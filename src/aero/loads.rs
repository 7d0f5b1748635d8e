//! Panel loads: Kutta-Joukowski on every bound segment plus the unsteady (added-mass) term.
//!
//! For bound segment k with net circulation Gamma_k, vector l_k = b - a and midpoint m_k (Simpson, Palacios &
//! Murua 2013, "Induced-drag calculations in the unsteady vortex lattice method", AIAA J. 51(7)):
//!   F_k = rho Gamma_k (V_k x l_k),   V_k = v_air(m_k) - v_surface(m_k) + v_induced(m_k),
//! with v_induced from all bound segments and the whole wake (a segment does not induce on its own midpoint), summed
//! by `far_field` (distant blocks of bound or wake rings as doublets, the near field exact). Bound segments have
//! the bound core; the wake's segments (the tied first rows' sides and rears, and the older rings) the wake core
//! seen from the surfaces. Where the two differ, the tied rows, held in the bound tree, are re-cored by exact sums
//! of their wake segments.
//! A quarter-chord (spanwise) segment loads the panel whose leading ring segment it is; a chordwise segment is
//! shared half and half by its two panels. The unsteady term adds rho dGamma_u/dt A_u n_u per ring u (ring vector
//! area). Evaluated with local velocities this gives the induced drag without a Trefftz-plane analysis.
//! The same forces are also given at the panel corners ([`PanelLoads::corner_force`]): a segment force half at
//! each end vertex (same resultant and moment about its midpoint), an unsteady ring force a quarter at each ring
//! vertex, and each ring vertex, an affine combination of two corners of its chordwise line (a quarter panel
//! aft), passes its force to them with the same weights. The corner forces therefore have the resultant and the
//! moment of the panel loads about any point, and a structure that moves the corners receives their exact work.
//! Units: N, N m, m; the frame of the solver.

use crate::aero::AirField;
use crate::aero::biot_savart::add_induced_velocities;
use crate::aero::far_field::{RingTree, add_velocities};
use crate::aero::influence::{BoundTopology, ForceShare};
use crate::aero::lattice::Lattice;
use crate::math::Vec3;

/// Aerodynamic loads on every panel at one instant, in the solver frame, global panel order.
#[derive(Debug, Clone)]
pub struct PanelLoads {
    /// Time [s] of the loads.
    pub t_s: f64,
    /// Force on each panel [N].
    pub force: Vec<Vec3>,
    /// Moment of each panel's forces about its centroid [N m].
    pub moment: Vec<Vec3>,
    /// Panel centroids [m].
    pub centroid: Vec<Vec3>,
    /// Ring circulations [m^2/s].
    pub gamma: Vec<f64>,
    /// Rate of change of the ring circulations [m^2/s^2].
    pub dgamma_dt: Vec<f64>,
    /// The unsteady part rho dGamma/dt A n of each panel force [N] (already included in `force`).
    pub force_unsteady: Vec<Vec3>,
    /// The same loads as forces at the panel corners [N] (see the module docs), global corner order: surface by
    /// surface, each `(n_chord + 1) x (n_span + 1)` row-major as in [`crate::aero::SurfaceGrid`].
    pub corner_force: Vec<Vec3>,
}

impl PanelLoads {
    /// Sum of all panel forces [N].
    pub fn total_force(&self) -> Vec3 {
        self.force.iter().sum()
    }
    /// Total moment [N m] about `point` [m].
    pub fn total_moment_about(&self, point: &Vec3) -> Vec3 {
        self.force
            .iter()
            .zip(&self.centroid)
            .zip(&self.moment)
            .map(|((f, c), m)| m + (c - point).cross(f))
            .sum()
    }
}

/// Inputs of [`panel_loads`] beyond the lattice.
pub(crate) struct LoadInputs<'a> {
    pub topology: &'a BoundTopology,
    pub vertices: &'a [Vec3],
    pub seg_gamma: &'a [f64],
    /// The bound rings (with the tied wake row) and the rest of the wake.
    pub bound: &'a RingTree,
    pub wake: &'a RingTree,
    /// Far-field opening angle for both (0: exact).
    pub theta: f64,
    pub gamma: &'a [f64],
    pub dgamma_dt: &'a [f64],
    pub rho: f64,
    /// Core radius [m] of the bound segments.
    pub rc: f64,
    /// Core radius [m] of the wake's segments: `wake` and the tied rings' sides and rears.
    pub rc_wake: f64,
    pub t: f64,
}

/// The bound segments with a force share and, with `all` false, a nonzero circulation (the carrying ones),
/// their midpoints [m] and the local velocity V_k [m/s] there (air minus surface velocity plus the velocity
/// induced by every bound and wake ring; see the module docs): the velocities the Kutta-Joukowski forces use.
pub(crate) fn segment_velocities(
    lat: &Lattice,
    inp: &LoadInputs<'_>,
    air: &dyn AirField,
    all: bool,
) -> (Vec<usize>, Vec<Vec3>, Vec<Vec3>) {
    let topo = inp.topology;
    // vertex velocities in the extended array (wake rows: force-free, never used)
    let mut vvel = Vec::with_capacity(inp.vertices.len());
    for s in &lat.surfaces {
        vvel.extend_from_slice(&s.vertex_velocities);
        vvel.extend(std::iter::repeat_n(Vec3::zeros(), s.n_span + 1));
    }
    let carrying: Vec<usize> = (0..topo.seg_vertices.len())
        .filter(|&k| topo.seg_force[k] != ForceShare::None && (all || inp.seg_gamma[k] != 0.0))
        .collect();
    let mids: Vec<Vec3> = carrying
        .iter()
        .map(|&k| {
            let [a, b] = topo.seg_vertices[k];
            0.5 * (inp.vertices[a] + inp.vertices[b])
        })
        .collect();
    let mut vel: Vec<Vec3> = carrying
        .iter()
        .zip(&mids)
        .map(|(&k, m)| {
            let [a, b] = topo.seg_vertices[k];
            air.velocity(m, inp.t) - 0.5 * (vvel[a] + vvel[b])
        })
        .collect();
    if inp.rc_wake == inp.rc {
        add_velocities(&[inp.bound, inp.wake], &mids, inp.rc, inp.theta, &mut vel);
    } else {
        add_velocities(&[inp.bound], &mids, inp.rc, inp.theta, &mut vel);
        add_velocities(&[inp.wake], &mids, inp.rc_wake, inp.theta, &mut vel);
        // the bound tree holds the tied rings with the bound core: their wake segments move to the wake's
        let wake_tied = topo.wake_segments(inp.vertices, inp.seg_gamma, 1.0);
        let undo_tied = topo.wake_segments(inp.vertices, inp.seg_gamma, -1.0);
        add_induced_velocities(&mids, &[&wake_tied], inp.rc_wake, &mut vel);
        add_induced_velocities(&mids, &[&undo_tied], inp.rc, &mut vel);
    }
    (carrying, mids, vel)
}

/// Compute the loads of every panel (see the module docs).
pub(crate) fn panel_loads(lat: &Lattice, inp: &LoadInputs<'_>, air: &dyn AirField) -> PanelLoads {
    let n = lat.len();
    let topo = inp.topology;
    let (carrying, mids, vel) = segment_velocities(lat, inp, air, false);

    let mut centroid = Vec::with_capacity(n);
    let mut force_unsteady = Vec::with_capacity(n);
    let mut ring_centre = Vec::with_capacity(n);
    for s in &lat.surfaces {
        centroid.extend_from_slice(&s.centroids);
        let w = s.n_span + 1;
        for i in 0..s.n_chord {
            for j in 0..s.n_span {
                let v = &s.vertices;
                ring_centre.push(
                    0.25 * (v[i * w + j]
                        + v[i * w + j + 1]
                        + v[(i + 1) * w + j]
                        + v[(i + 1) * w + j + 1]),
                );
            }
        }
    }
    let mut vertex_force = vec![Vec3::zeros(); inp.vertices.len()];
    let mut u = 0;
    for (s, surf) in lat.surfaces.iter().enumerate() {
        let voff = topo.vertex_offsets[s];
        for (r, area) in surf.ring_areas.iter().enumerate() {
            let f = inp.rho * inp.dgamma_dt[u] * area;
            force_unsteady.push(f);
            for v in ring_vertices(r, surf.n_span) {
                vertex_force[voff + v] += 0.25 * f;
            }
            u += 1;
        }
    }
    let mut force = force_unsteady.clone();
    let mut moment: Vec<Vec3> = (0..n)
        .map(|p| (ring_centre[p] - centroid[p]).cross(&force_unsteady[p]))
        .collect();
    for ((&k, m), v) in carrying.iter().zip(&mids).zip(&vel) {
        let [a, b] = topo.seg_vertices[k];
        let l = inp.vertices[b] - inp.vertices[a];
        let f = inp.rho * inp.seg_gamma[k] * v.cross(&l);
        vertex_force[a] += 0.5 * f;
        vertex_force[b] += 0.5 * f;
        let mut add = |p: usize, f: Vec3| {
            force[p] += f;
            moment[p] += (m - centroid[p]).cross(&f);
        };
        match topo.seg_force[k] {
            ForceShare::One(p) => add(p, f),
            ForceShare::Halves(p, q) => {
                add(p, 0.5 * f);
                add(q, 0.5 * f);
            }
            ForceShare::None => {}
        }
    }
    PanelLoads {
        t_s: inp.t,
        force,
        moment,
        centroid,
        gamma: inp.gamma.to_vec(),
        dgamma_dt: inp.dgamma_dt.to_vec(),
        corner_force: corner_forces(lat, topo, &vertex_force),
        force_unsteady,
    }
}

/// The four vertices (indices into a surface's ring-vertex grid of `n_span + 1` columns) of its ring `r` (row-major,
/// `n_span` rings per row), each of which takes a quarter of the ring's unsteady force.
pub(crate) fn ring_vertices(r: usize, n_span: usize) -> [usize; 4] {
    let (i, j, w) = (r / n_span, r % n_span, n_span + 1);
    [
        i * w + j,
        i * w + j + 1,
        (i + 1) * w + j,
        (i + 1) * w + j + 1,
    ]
}

/// Forces at the ring vertices (extended vertex array of `topo`) passed to the panel corners: ring vertex (i, j)
/// sits at c(i, j) + (c(i + 1, j) - c(i, j)) / 4 for i < n_chord and at c(n, j) + (c(n, j) - c(n - 1, j)) / 4 on
/// the last row, so its force goes to those corners with weights (3/4, 1/4) and (5/4, -1/4).
fn corner_forces(lat: &Lattice, topo: &BoundTopology, vertex_force: &[Vec3]) -> Vec<Vec3> {
    let total: usize = lat
        .surfaces
        .iter()
        .map(|s| (s.n_chord + 1) * (s.n_span + 1))
        .sum();
    let mut out = vec![Vec3::zeros(); total];
    vertex_to_corner(lat, topo, |v, c, w| out[c] += w * vertex_force[v]);
    out
}

/// The linear map from ring-vertex forces to panel-corner forces of [`corner_forces`], as its entries: `each(v,
/// c, w)` for ring vertex `v` (extended vertex array of `topo`), corner `c` (global corner order) and weight `w`.
/// The wake point rows of the extended array carry no force and are not listed.
pub(crate) fn vertex_to_corner(
    lat: &Lattice,
    topo: &BoundTopology,
    mut each: impl FnMut(usize, usize, f64),
) {
    let mut at = 0;
    for (s, surf) in lat.surfaces.iter().enumerate() {
        let (nc, w) = (surf.n_chord, surf.n_span + 1);
        let voff = topo.vertex_offsets[s];
        for i in 0..=nc {
            for j in 0..w {
                let v = voff + i * w + j;
                let c = at + i * w + j;
                if i < nc {
                    each(v, c, 0.75);
                    each(v, c + w, 0.25);
                } else {
                    each(v, c, 1.25);
                    each(v, c - w, -0.25);
                }
            }
        }
        at += (nc + 1) * w;
    }
}
