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
