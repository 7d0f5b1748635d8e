//! The vortex lattice linearized about a solved state with its wake frozen: what a stability analysis needs of
//! the time step that `solver` takes.
//!
//! About a steady solution (bound circulations Gamma_0, wake rings of ring rows r >= 1 with their circulations
//! and positions) the discrete-time lattice with a prescribed wake is, to first order in a motion of the surfaces
//! (positions and velocities of the corners) and in the circulations:
//!   A_0 dGamma + A_W dGamma_W + R_x dx = 0,
//!   dF = F_Gamma dGamma + F_rate dGamma_dot + F_W dGamma_W + F_x dx,
//! with A_0 the influence matrix of the bound and tied rings, A_W the normalwash of each wake ring at the
//! collocation points, R_x and F_x the change of the boundary condition's residual and of the loads with the
//! surface state at fixed circulations (geometry, normals, surface velocities; by differences of
//! [`FrozenLattice::residual`] and [`FrozenLattice::loads`] on moved states), and F_Gamma, F_rate, F_W the
//! derivatives of the loads with respect to the circulations at the solved geometry
//! ([`FrozenLattice::load_sensitivities`], analytic): for the Kutta-Joukowski force of carrying segment k,
//! F_k = rho Gamma_k (V_k x l_k), the change is rho dGamma_k (V_k x l_k) + rho Gamma_k (dV_k x l_k), dV_k the
//! velocity induced by the changed rings; the unsteady term is rho dGamma_dot A_u per ring.
//! A wake ring shed r steps ago carries the trailing-edge circulation of that step (Kelvin, the Kutta condition):
//! in a harmonic motion dGamma_W(r) = z^-r dGamma_TE with z = exp(s dt).
//! The wake's geometry is quasi-steady: on a moved surface every wake point is translated with the trailing-edge
//! point of its spanwise station (the steady wake laid from the moved trailing edge along the air, so that the
//! steady limit s = 0 is the derivative of the nonlinear steady lattice); the delay with which a real wake
//! follows the edge, z^-r in the positions, is left out: its effect is of the order of the solved circulation
//! times the edge's motion, nil about an unloaded wing. All sums are exact (no far field), so the differences are
//! smooth. Frame: the solver's; SI units.

use crate::aero::AeroError;
use crate::aero::AirField;
use crate::aero::biot_savart::{Segments, segment_velocity, unit_normalwash};
use crate::aero::far_field::{RingTree, add_velocities};
use crate::aero::influence::BoundTopology;
use crate::aero::lattice::{Lattice, SurfaceState};
use crate::aero::loads::{LoadInputs, PanelLoads, panel_loads, segment_velocities};
use crate::aero::settings::SolverSettings;
use crate::aero::wake::SurfaceWake;
use crate::math::Vec3;
use faer::Mat;
use rayon::prelude::*;

/// One wake ring of ring row r >= 1.
#[derive(Debug, Clone, Copy)]
pub struct WakeRing {
    /// Surface index.
    pub surface: usize,
    /// Ring row (steps since it was shed).
    pub row: usize,
    /// Global index of the trailing-edge ring whose circulation it carries.
    pub te_unknown: usize,
    /// Corner points [m] in circulation order.
    pub vertices: [Vec3; 4],
}

/// The derivatives of a set of outputs (linear in the vertex forces) with respect to the circulations.
#[derive(Debug, Clone)]
pub struct LoadSensitivities {
    /// d output / d Gamma of the bound rings (outputs x panels).
    pub gamma: Mat<f64>,
    /// d output / d (dGamma/dt) of the bound rings (outputs x panels).
    pub rate: Mat<f64>,
    /// d output / d Gamma of the wake rings of [`FrozenLattice::wake_rings`] (outputs x wake rings).
    pub wake: Mat<f64>,
}

/// The lattice at a solved state with its wake frozen (see the module docs).
#[derive(Clone)]
pub struct FrozenLattice {
    settings: SolverSettings,
    topology: BoundTopology,
    lattice: Lattice,
    wakes: Vec<SurfaceWake>,
    wake_tree: RingTree,
    gamma: Vec<f64>,
    rings: Vec<WakeRing>,
    t: f64,
}

impl FrozenLattice {
    pub(crate) fn new(
        settings: SolverSettings,
        topology: BoundTopology,
        lattice: Lattice,
        wakes: Vec<SurfaceWake>,
        gamma: Vec<f64>,
        t: f64,
    ) -> Self {
        let mut rings = Vec::new();
        for (s, (w, surf)) in wakes.iter().zip(&lattice.surfaces).enumerate() {
            let off = lattice.offsets[s] + (surf.n_chord - 1) * surf.n_span;
            for r in 1..w.ring_rows() {
                for j in 0..w.n_span {
                    rings.push(WakeRing {
                        surface: s,
                        row: r,
                        te_unknown: off + j,
                        vertices: w.ring(r, j),
                    });
                }
            }
        }
        let wake_tree = RingTree::of_wakes(&wakes, 1);
        Self {
            settings,
            topology,
            lattice,
            wakes,
            wake_tree,
            gamma,
            rings,
            t,
        }
    }

    /// Bound panels (unknowns).
    pub fn len(&self) -> usize {
        self.lattice.len()
    }
    /// True without panels.
    pub fn is_empty(&self) -> bool {
        self.lattice.is_empty()
    }
    /// The solved bound circulations Gamma_0 [m^2/s].
    pub fn gamma(&self) -> &[f64] {
        &self.gamma
    }
    /// The wake rings of rows 1 on, in the order of [`LoadSensitivities::wake`] and
    /// [`FrozenLattice::wake_influence`].
    pub fn wake_rings(&self) -> &[WakeRing] {
        &self.rings
    }
    /// Their solved circulations [m^2/s].
    pub fn wake_gamma(&self) -> Vec<f64> {
        self.rings
            .iter()
            .map(|r| {
                let w = &self.wakes[r.surface];
                let j = (r.te_unknown - self.lattice.offsets[r.surface]) % w.n_span;
                w.gamma[r.row * w.n_span + j]
            })
            .collect()
    }
    /// The lattice at the solved state.
    pub fn lattice(&self) -> &Lattice {
        &self.lattice
    }

    /// The lattice of surface state `state`, its extended vertex array and its wakes (translated with the
    /// trailing edge, see the module docs).
    fn geometry(
        &self,
        state: &SurfaceState,
    ) -> Result<(Lattice, Vec<Vec3>, Vec<SurfaceWake>), AeroError> {
        let lat = Lattice::new(state)?;
        if lat.surfaces.len() != self.lattice.surfaces.len() || lat.len() != self.lattice.len() {
            return Err(AeroError::State(
                "the surface state does not match the frozen lattice".into(),
            ));
        }
        let mut wakes = self.wakes.clone();
        for ((w, s), s0) in wakes
            .iter_mut()
            .zip(&lat.surfaces)
            .zip(&self.lattice.surfaces)
        {
            let shift: Vec<Vec3> = s
                .trailing_vertices()
                .iter()
                .zip(s0.trailing_vertices())
                .map(|(a, b)| a - b)
                .collect();
            let width = w.n_span + 1;
            for (k, p) in w.points.iter_mut().enumerate() {
                *p += shift[k % width];
            }
        }
        let rows: Vec<&[Vec3]> = wakes
            .iter()
            .map(|w| &w.points[w.n_span + 1..2 * (w.n_span + 1)])
            .collect();
        let v = self.topology.extended_vertices(&lat, &rows);
        Ok((lat, v, wakes))
    }

    /// The wakes `wakes` with ring circulations `wake_gamma` (order of [`FrozenLattice::wake_rings`], None: the
    /// solved ones) as a tree of ring rows 1 on.
    fn wake_tree_of(&self, mut wakes: Vec<SurfaceWake>, wake_gamma: Option<&[f64]>) -> RingTree {
        if let Some(gamma) = wake_gamma {
            for (r, g) in self.rings.iter().zip(gamma) {
                let w = &mut wakes[r.surface];
                let j = (r.te_unknown - self.lattice.offsets[r.surface]) % w.n_span;
                w.gamma[r.row * w.n_span + j] = *g;
            }
        }
        RingTree::of_wakes(&wakes, 1)
    }

    /// The boundary condition's residual A(x) Gamma_0 + n . (v_air - v_surface + v_wake) at each collocation
    /// point [m/s] of the surfaces in `state` (positions and velocities) with the solved circulations: zero at
    /// the solved state.
    pub fn residual(
        &self,
        state: &SurfaceState,
        air: &dyn AirField,
    ) -> Result<Vec<f64>, AeroError> {
        let (lat, v, wakes) = self.geometry(state)?;
        let wake_tree = self.wake_tree_of(wakes, None);
        let colloc = lat.collocation();
        let normals = lat.normals();
        let rc = self.settings.bound_core_radius_m;
        let rc_ws = self.settings.wake_on_surface_core();
        let a = self
            .topology
            .influence_matrix(&v, &colloc, &normals, rc, rc_ws);
        let mut vc: Vec<Vec3> = colloc.iter().map(|c| air.velocity(c, self.t)).collect();
        let mut at = 0;
        for s in &lat.surfaces {
            for u in &s.collocation_velocities {
                vc[at] -= u;
                at += 1;
            }
        }
        add_velocities(&[&wake_tree], &colloc, rc_ws, 0.0, &mut vc);
        Ok((0..lat.len())
            .map(|i| {
                let ag: f64 = (0..lat.len()).map(|u| a[(i, u)] * self.gamma[u]).sum();
                ag + vc[i].dot(&normals[i])
            })
            .collect())
    }

    /// The panel loads of the surfaces in `state` with bound circulations `gamma`, their rates `dgamma_dt` and
    /// the wake rings' circulations `wake_gamma` (None: the solved ones), all sums exact.
    pub fn loads(
        &self,
        state: &SurfaceState,
        gamma: &[f64],
        dgamma_dt: &[f64],
        wake_gamma: Option<&[f64]>,
        air: &dyn AirField,
    ) -> Result<PanelLoads, AeroError> {
        let (lat, v, wakes) = self.geometry(state)?;
        let tree = self.wake_tree_of(wakes, wake_gamma);
        let wake = &tree;
        let seg_gamma = self.topology.segment_gamma(gamma);
        let bound = self.topology.ring_tree(&lat, &v, gamma);
        Ok(panel_loads(
            &lat,
            &LoadInputs {
                topology: &self.topology,
                vertices: &v,
                seg_gamma: &seg_gamma,
                bound: &bound,
                wake,
                theta: 0.0,
                gamma,
                dgamma_dt,
                rho: self.settings.density_kg_m3,
                rc: self.settings.bound_core_radius_m,
                rc_wake: self.settings.wake_on_surface_core(),
                t: self.t,
            },
            air,
        ))
    }

    /// The influence matrix A_0 (panels x panels) at the solved state.
    pub fn bound_influence(&self) -> Mat<f64> {
        let colloc = self.lattice.collocation();
        let normals = self.lattice.normals();
        let v = self.solved_vertices();
        self.topology.influence_matrix(
            &v,
            &colloc,
            &normals,
            self.settings.bound_core_radius_m,
            self.settings.wake_on_surface_core(),
        )
    }

    fn solved_vertices(&self) -> Vec<Vec3> {
        let rows: Vec<&[Vec3]> = self
            .wakes
            .iter()
            .map(|w| &w.points[w.n_span + 1..2 * (w.n_span + 1)])
            .collect();
        self.topology.extended_vertices(&self.lattice, &rows)
    }

    /// A_W (panels x wake rings): the normalwash at each collocation point of each wake ring of
    /// [`FrozenLattice::wake_rings`] with unit circulation.
    pub fn wake_influence(&self) -> Mat<f64> {
        let n = self.len();
        let nw = self.rings.len();
        let colloc = self.lattice.collocation();
        let normals = self.lattice.normals();
        let mut segs = Segments::with_capacity(4 * nw);
        for r in &self.rings {
            let v = &r.vertices;
            for k in 0..4 {
                segs.push(&v[k], &v[(k + 1) % 4], 1.0);
            }
        }
        let rc = self.settings.wake_on_surface_core();
        let mut rows = vec![0.0; n * nw];
        if nw > 0 {
            rows.par_chunks_mut(nw).enumerate().for_each_init(
                || vec![0.0; 4 * nw],
                |w, (i, row)| {
                    unit_normalwash(&colloc[i], &normals[i], &segs, rc, w);
                    for (k, out) in row.iter_mut().enumerate() {
                        *out = w[4 * k] + w[4 * k + 1] + w[4 * k + 2] + w[4 * k + 3];
                    }
                },
            );
        }
        Mat::from_fn(n, nw, |i, k| rows[i * nw + k])
    }

    /// The derivatives of outputs y_i = sum_v weights[i][v] . f_v, linear in the inviscid forces f_v at the ring
    /// vertices (extended vertex array; the corner forces and what the structure takes from them are linear
    /// maps of these), with respect to the bound circulations, their rates and the wake rings' circulations, at
    /// the solved state in the air field `air` (see the module docs).
    pub fn load_sensitivities(
        &self,
        weights: &[Vec<Vec3>],
        air: &dyn AirField,
    ) -> LoadSensitivities {
        let nq = weights.len();
        let n = self.len();
        let nw = self.rings.len();
        let topo = &self.topology;
        let v = self.solved_vertices();
        let rho = self.settings.density_kg_m3;
        let (rc, rc_w) = (
            self.settings.bound_core_radius_m,
            self.settings.wake_on_surface_core(),
        );
        let seg_gamma = topo.segment_gamma(&self.gamma);
        let bound = topo.ring_tree(&self.lattice, &v, &self.gamma);
        let zeros = vec![0.0; n];
        let inp = LoadInputs {
            topology: topo,
            vertices: &v,
            seg_gamma: &seg_gamma,
            bound: &bound,
            wake: &self.wake_tree,
            theta: 0.0,
            gamma: &self.gamma,
            dgamma_dt: &zeros,
            rho,
            rc,
            rc_wake: rc_w,
            t: self.t,
        };
        // every segment with a force share: with Gamma_0 = 0 (an unloaded wing) its own-force derivative counts
        let (carrying, mids, vel) = segment_velocities(&self.lattice, &inp, air, true);
        let nk = carrying.len();
        // w_ik = d y_i / d F_k (half to each end vertex), the direct term and b_ik = rho Gamma_k (l_k x w_ik)
        let mut direct = vec![0.0; nq * nk];
        let mut b = vec![Vec3::zeros(); nq * nk];
        for (c, &k) in carrying.iter().enumerate() {
            let [va, vb] = topo.seg_vertices[k];
            let l = v[vb] - v[va];
            let vxl = vel[c].cross(&l);
            for i in 0..nq {
                let w = 0.5 * (weights[i][va] + weights[i][vb]);
                direct[i * nk + c] = rho * w.dot(&vxl);
                b[i * nk + c] = rho * seg_gamma[k] * l.cross(&w);
            }
        }
        let mut gamma = Mat::<f64>::zeros(nq, n);
        for (c, &k) in carrying.iter().enumerate() {
            for &(u, s) in &topo.seg_unknowns[k] {
                if s != 0.0 {
                    for i in 0..nq {
                        gamma[(i, u)] += s * direct[i * nk + c];
                    }
                }
            }
        }
        // sum_k b_ik . v(m_k) of a unit segment a -> b of core rc
        let induced = |a: &Vec3, bb: &Vec3, core: f64, out: &mut [f64]| {
            for (c, m) in mids.iter().enumerate() {
                let u = segment_velocity(m, a, bb, 1.0, core);
                for i in 0..nq {
                    out[i] += b[i * nk + c].dot(&u);
                }
            }
        };
        let per_segment: Vec<Vec<f64>> = (0..topo.seg_vertices.len())
            .into_par_iter()
            .map(|k| {
                let mut out = vec![0.0; nq];
                if topo.seg_unknowns[k].iter().any(|&(_, s)| s != 0.0) {
                    let [a, bb] = topo.seg_vertices[k];
                    let core = if topo.seg_wake[k] { rc_w } else { rc };
                    induced(&v[a], &v[bb], core, &mut out);
                }
                out
            })
            .collect();
        for (k, e) in per_segment.iter().enumerate() {
            for &(u, s) in &topo.seg_unknowns[k] {
                if s != 0.0 {
                    for i in 0..nq {
                        gamma[(i, u)] += s * e[i];
                    }
                }
            }
        }
        let per_ring: Vec<Vec<f64>> = self
            .rings
            .par_iter()
            .map(|r| {
                let mut out = vec![0.0; nq];
                for k in 0..4 {
                    induced(&r.vertices[k], &r.vertices[(k + 1) % 4], rc_w, &mut out);
                }
                out
            })
            .collect();
        let wake = Mat::from_fn(nq, nw, |i, k| per_ring[k][i]);
        // the unsteady term: rho dGamma_u/dt A_u, a quarter at each ring vertex
        let mut rate = Mat::<f64>::zeros(nq, n);
        let mut u = 0;
        for (s, surf) in self.lattice.surfaces.iter().enumerate() {
            let voff = topo.vertex_offsets[s];
            for (r, area) in surf.ring_areas.iter().enumerate() {
                for vtx in crate::aero::loads::ring_vertices(r, surf.n_span) {
                    for i in 0..nq {
                        rate[(i, u)] += 0.25 * rho * weights[i][voff + vtx].dot(area);
                    }
                }
                u += 1;
            }
        }
        LoadSensitivities { gamma, rate, wake }
    }

    /// The weights of [`FrozenLattice::load_sensitivities`] for outputs linear in the panel-corner forces:
    /// `corner_weights[i][c]` = d y_i / d (force at corner c), global corner order.
    pub fn vertex_weights(&self, corner_weights: &[Vec<Vec3>]) -> Vec<Vec<Vec3>> {
        let nv = self.solved_vertices().len();
        corner_weights
            .iter()
            .map(|cw| {
                let mut out = vec![Vec3::zeros(); nv];
                crate::aero::loads::vertex_to_corner(&self.lattice, &self.topology, |v, c, w| {
                    out[v] += w * cw[c];
                });
                out
            })
            .collect()
    }
}
