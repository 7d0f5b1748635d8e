//! Steady solutions of the vortex lattice: a long steady wake in one ring row per surface, either as a fixed
//! length along the air or as the state the time-marching solver reaches after a long steady flight.

use super::{AirField, UvlmSolver, check_dt};
use crate::aero::AeroError;
use crate::aero::far_field::RingTree;
use crate::aero::lattice::{Lattice, SurfaceState};
use crate::aero::loads::PanelLoads;
use crate::aero::wake::SurfaceWake;
use crate::math::Vec3;
use std::sync::Arc;

impl UvlmSolver {
    /// Steady solution for the surfaces in `state` (their velocities are ignored: a steady flow has none)
    /// with a wake of one long ring row per surface, from the trailing-edge ring vertices along the local air
    /// velocity for a distance `wake_length_m`. Replaces the wake; leaves the circulation history at this
    /// solution (a later `step` continues from it as from a suddenly established steady flow).
    pub fn solve_steady(
        &mut self,
        state: &SurfaceState,
        air: &dyn AirField,
        wake_length_m: f64,
    ) -> Result<PanelLoads, AeroError> {
        let t = self.time;
        let far = |p: &Vec3| {
            let v = air.velocity(p, t);
            p + v * (wake_length_m / v.norm().max(1e-300))
        };
        let loads = self.steady(state, air, &far)?;
        // continue time stepping from here with a fresh wake at the trailing edge carrying this circulation
        self.wakes = self
            .lattice
            .surfaces
            .iter()
            .map(|s| SurfaceWake::new(s.trailing_vertices()))
            .collect();
        self.wake_tree = Arc::default();
        Ok(loads)
    }

    /// Steady solution as the state of the time-marching solver after a long steady flight with time step `dt`
    /// [s]: the wake is `max_wake_rows` ring rows shed every `dt` and carried by the air (the newest row of zero
    /// length on the trailing-edge ring's rear segment, as `step` leaves it with a shed fraction of 0), every row
    /// carrying the trailing-edge circulation. Solved as one steady system (equal rings in a row are one long
    /// ring), so a later `step` in the same flow continues without a starting transient. With another shed
    /// fraction f the rows behind the first lag by f U dt after one step; their shed segments carry nothing in a
    /// steady flow (equal circulations), so only the wake's far end moves, by f U dt.
    pub fn solve_steady_start(
        &mut self,
        state: &SurfaceState,
        air: &dyn AirField,
        dt: f64,
    ) -> Result<PanelLoads, AeroError> {
        check_dt(dt)?;
        let t = self.time;
        let rows = self.settings.max_wake_rows.max(2);
        let span = (rows - 1) as f64 * dt;
        let far = |p: &Vec3| p + air.velocity(p, t) * span;
        let loads = self.steady(state, air, &far)?;
        self.wakes = self
            .lattice
            .surfaces
            .iter()
            .zip(&self.lattice.offsets)
            .map(|(s, off)| {
                let te = s.trailing_vertices();
                let mut points = te.to_vec();
                for k in 0..rows {
                    points.extend(te.iter().map(|p| p + air.velocity(p, t) * (k as f64 * dt)));
                }
                let te_gamma =
                    &self.gamma[off + (s.n_chord - 1) * s.n_span..off + s.n_chord * s.n_span];
                let gamma = (0..rows).flat_map(|_| te_gamma.iter().copied()).collect();
                SurfaceWake {
                    n_span: s.n_span,
                    points,
                    gamma,
                }
            })
            .collect();
        self.wake_tree = Arc::new(RingTree::of_wakes(&self.wakes, 1));
        Ok(loads)
    }

    /// The steady solve of `state` with one wake ring row per surface from the trailing-edge ring vertices to
    /// `far(vertex)`; leaves the circulation history at the solution.
    fn steady(
        &mut self,
        state: &SurfaceState,
        air: &dyn AirField,
        far: &dyn Fn(&Vec3) -> Vec3,
    ) -> Result<PanelLoads, AeroError> {
        self.check_layout(state)?;
        let t = self.time;
        let mut still = state.clone();
        for g in &mut still.surfaces {
            g.velocities.iter_mut().for_each(|v| *v = Vec3::zeros());
        }
        self.lattice = Lattice::new(&still)?;
        self.wakes = self
            .lattice
            .surfaces
            .iter()
            .map(|s| {
                let te = s.trailing_vertices();
                let far: Vec<Vec3> = te.iter().map(far).collect();
                let mut w = SurfaceWake::new(&far);
                w.shed(te, 1);
                w
            })
            .collect();
        let row1: Vec<&[Vec3]> = self
            .wakes
            .iter()
            .map(|w| &w.points[w.n_span + 1..])
            .collect();
        let vertices = self.topology.extended_vertices(&self.lattice, &row1);
        let colloc = self.lattice.collocation();
        let normals = self.lattice.normals();
        let rhs: Vec<f64> = colloc
            .iter()
            .zip(&normals)
            .map(|(c, n)| -air.velocity(c, t).dot(n))
            .collect();
        let gamma = self.solve(&vertices, &colloc, &normals, &rhs, t)?;
        self.apply_kutta(&gamma);
        let zero = vec![0.0; gamma.len()];
        let loads = self.loads_of(
            &vertices,
            &gamma,
            &zero,
            (&RingTree::default(), 0.0),
            air,
            t,
        );
        self.gamma_hist = [gamma.clone(), gamma.clone()];
        self.gamma = gamma;
        self.new_state();
        Ok(loads)
    }
}

#[cfg(test)]
mod tests {
    use crate::aero::lattice::{SurfaceGrid, SurfaceState};
    use crate::aero::solver::{SolverSettings, UniformFlow, UvlmSolver};
    use crate::math::Vec3;

    /// A flat rectangular surface: leading edge at x = `x0`, chord `c`, span from `-b/2` to `b/2`, height `z`.
    fn plate(x0: f64, c: f64, b: f64, z: f64, nc: usize, ns: usize) -> SurfaceGrid {
        let mut corners = Vec::new();
        for i in 0..=nc {
            for j in 0..=ns {
                let x = x0 + c * i as f64 / nc as f64;
                corners.push(Vec3::new(x, -0.5 * b + b * j as f64 / ns as f64, z));
            }
        }
        SurfaceGrid::at_rest(nc, ns, corners)
    }

    /// A 16 m/s stream at 4 deg, a wing (chord 0.2 m, span 2 m, 4 x 8 panels) and 0.4 m behind its trailing edge
    /// a tail (chord 0.1 m, span 0.6 m, 3 x 3 panels) 5 mm above the wing's trailing edge line along the stream.
    fn wing_and_tail() -> (UniformFlow, SurfaceState) {
        let (u, a) = (16.0_f64, 4.0_f64.to_radians());
        let air = UniformFlow(Vec3::new(u * a.cos(), 0.0, u * a.sin()));
        let tail_z = (0.6 - 0.2) * a.tan() + 0.005;
        let state = SurfaceState {
            surfaces: vec![
                plate(0.0, 0.2, 2.0, 0.0, 4, 8),
                plate(0.6, 0.1, 0.6, tail_z, 3, 3),
            ],
        };
        (air, state)
    }

    /// A wing at 4 deg and a tail whose chord its wake sheet crosses (the wing's centre trailing line passes 4.1,
    /// 1.8 and 0.5 mm from the tail's centre collocation points): the steady start is a fixed point of the time
    /// step, with the newest shed row at the trailing edge or half a step aft, with sharp wake lines and with a
    /// wake core (every wake segment cored alike in the influence matrix, the right-hand side and the loads).
    /// Without the loads' re-cored tied rings a pair of lines of the trailing-edge circulation, one sharp and one
    /// cored, would sit on the wing's trailing edge: the largest panel force would change by 5e-3.
    #[test]
    fn steady_start_is_a_fixed_point_with_a_cored_wake() {
        let (air, state) = wing_and_tail();
        let dt = 0.0125;
        // shed fraction 0: the step's tied row has zero length; 0.5: half a step's travel
        for shed in [0.0, 0.5] {
            let mut worst = Vec::new();
            for core in [1e-6, 0.01] {
                let mut solver = UvlmSolver::new(&state, settings(core, shed), 0.0).unwrap();
                let start = solver.solve_steady_start(&state, &air, dt).unwrap();
                let next = solver.step(&state, &air, dt).unwrap();
                let scale = start.force.iter().map(|f| f.norm()).fold(0.0, f64::max);
                let change = start
                    .force
                    .iter()
                    .zip(&next.force)
                    .map(|(f0, f1)| (f1 - f0).norm() / scale)
                    .fold(0.0, f64::max);
                worst.push((start.total_force(), change));
            }
            for (core, (_, change)) in [1e-6, 0.01].iter().zip(&worst) {
                assert!(
                    *change < 1e-10,
                    "shed {shed}, core {core}: loads change by {change:.3e} of the largest"
                );
            }
            // the core does change the tail's loads, and only a little
            let (f_sharp, f_cored) = (worst[0].0, worst[1].0);
            let rel = (f_cored - f_sharp).norm() / f_sharp.norm();
            assert!(rel > 1e-6 && rel < 1e-2, "total force changes by {rel:.3e}");
        }
    }

    fn settings(core: f64, shed: f64) -> SolverSettings {
        SolverSettings {
            max_wake_rows: 40,
            far_field_theta: 0.0,
            wake_on_surface_core_radius_m: Some(core),
            shed_fraction: shed,
            solve_tolerance: 1e-14,
            ..SolverSettings::default()
        }
    }

    /// The panel forces of a time step equal Kutta-Joukowski on every bound segment with the velocity summed
    /// directly, segment by segment: bound segments with the bound core, the tied rows' sides and rears and every
    /// older wake ring with the wake core (exact sums, far-field angle 0). They agree to 1e-16 of the largest
    /// panel force; loads that left the tied rows sharp differ by 9e-4, loads that cored the bound segments
    /// too by 1.2e-3.
    #[test]
    fn step_loads_equal_direct_sums_with_both_cores() {
        use crate::aero::biot_savart::{ring_velocity, segment_velocity};
        use crate::aero::influence::ForceShare;
        let (air, state) = wing_and_tail();
        let (dt, rc_w) = (0.0125, 0.01);
        let settings = settings(rc_w, 0.5);
        let (rho, rc_b) = (settings.density_kg_m3, settings.bound_core_radius_m);
        let mut solver = UvlmSolver::new(&state, settings, 0.0).unwrap();
        solver.solve_steady_start(&state, &air, dt).unwrap();
        solver.step(&state, &air, dt).unwrap();
        // a second step with a slightly moved tail, so that the newest wake row carries shed circulation
        let mut moved = state.clone();
        moved.surfaces[1]
            .corners
            .iter_mut()
            .for_each(|c| c.z += 0.002);
        let loads = solver.step(&moved, &air, dt).unwrap();

        let (topo, lat) = (&solver.topology, &solver.lattice);
        let row1: Vec<&[Vec3]> = solver
            .wakes
            .iter()
            .map(|w| &w.points[w.n_span + 1..2 * (w.n_span + 1)])
            .collect();
        let v = topo.extended_vertices(lat, &row1);
        let seg_gamma = topo.segment_gamma(&solver.gamma);
        let induced = |p: &Vec3| {
            let mut sum = Vec3::zeros();
            for (k, [i, j]) in topo.seg_vertices.iter().enumerate() {
                let rc = if topo.seg_wake[k] { rc_w } else { rc_b };
                sum += segment_velocity(p, &v[*i], &v[*j], seg_gamma[k], rc);
            }
            for w in &solver.wakes {
                let n = w.n_span + 1;
                let rows = w.points.len() / n;
                for r in 1..rows - 1 {
                    for j in 0..w.n_span {
                        let ring = [
                            w.points[r * n + j],
                            w.points[r * n + j + 1],
                            w.points[(r + 1) * n + j + 1],
                            w.points[(r + 1) * n + j],
                        ];
                        sum += ring_velocity(p, &ring, w.gamma[r * w.n_span + j], rc_w);
                    }
                }
            }
            sum
        };
        // the unsteady (added-mass) term does not involve the cores: taken as the loads give it
        let mut force = loads.force_unsteady.clone();
        for (k, [i, j]) in topo.seg_vertices.iter().enumerate() {
            if topo.seg_force[k] == ForceShare::None || seg_gamma[k] == 0.0 {
                continue;
            }
            let mid = 0.5 * (v[*i] + v[*j]);
            let f = rho * seg_gamma[k] * (air.0 + induced(&mid)).cross(&(v[*j] - v[*i]));
            match topo.seg_force[k] {
                ForceShare::One(p) => force[p] += f,
                ForceShare::Halves(p, q) => {
                    force[p] += 0.5 * f;
                    force[q] += 0.5 * f;
                }
                ForceShare::None => {}
            }
        }
        let scale = force.iter().map(|f| f.norm()).fold(0.0, f64::max);
        let worst = force
            .iter()
            .zip(&loads.force)
            .map(|(want, got)| (want - got).norm() / scale)
            .fold(0.0, f64::max);
        assert!(
            worst < 1e-10,
            "panel forces off the direct sums by {worst:.3e} of the largest"
        );
    }
}
