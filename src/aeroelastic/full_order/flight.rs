//! The deck's corotational finite-element structure in the coupled time loop (`time_loop::CoupledLoop`): the
//! structure moves in an inertial frame by the Lie-group generalized-alpha scheme of [`crate::dynamics`], its
//! rigid-body motion carried by the same equations (no SPC: free flight; with the SPC set: a clamped wing), and
//! the lattice rides on its grids through the rigid bars or the spline maps of [`RidingLattice`] (corner
//! velocities from the grids' velocities through either).
//!
//! Frames. The structure's coordinates are an inertial frame `s` that coincides with the body frame `b` at the
//! start (the deck's basic frame at the trim or the static solution), related to the inertial `g` of the flight
//! state by the start's rigid motion: x_g = P0 + R0 x_s (P0, R0 = rot_g_from_b at the start). The body frame is
//! carried by a named reference grid r (default: the ROM's clamp grid) rigidly: with the grid's position p_r and
//! rotation R_r (from the reference configuration), A = R_r R_r(0)^T turns `b` in `s` and the body origin is
//! o = p_r - A p_r(0), so x_s = o + A x_b (at the start A = I, o = 0). The flight state (`FlightState`) is
//! P = P0 + R0 o, rot_g_from_b = R0 A, V = A^T (u'_r + omega_r x (o - p_r)), Omega = A^T omega_r; no modal
//! coordinates. Gravity is R0^T g_g in `s`, dead on the lumped masses.
//!
//! The lattice is laid in `b` with the corners' velocities relative to `b`, A^T (v - V_o - omega_r x (x - o)),
//! so the vortex lattice, its air field and the outputs are those of the ROM's flight. Its corner forces turn
//! back into `s` (A F) and act as nodal loads, force and moment about the carrying grid (the work-conjugate of
//! the corner velocities, [`RidingLattice::nodal_loads`]): the aerodynamic generalized force over the free DOFs.
//! The motors' thrust is a follower force on the grid that carries each motor (the full-order trim's rule).
//!
//! One time step holds the aerodynamic force linear in time between the step's ends and the thrust constant;
//! the structure's Newton steps (with its own step-size control) cover it. The work of the aerodynamic loads,
//! thrust and damping is integrated by the trapezoidal rule of the powers at the step's ends (Q . v over the
//! free DOFs; the damping's -a0 v.M v - a1 v.K v). SI units.

use super::riding::{RidingLattice, RidingState};
use crate::aero::lattice::{Lattice, SurfaceGrid, SurfaceState};
use crate::aero::polar::Polar;
use crate::aero::viscous::ViscousAir;
use crate::aero::{AirField, PanelLoads};
use crate::aeroelastic::AeroelasticError;
use crate::aeroelastic::Motor;
use crate::aeroelastic::flying::FlyingStructure;
use crate::aeroelastic::model::{AeroLoads, corner_loads};
use crate::aeroelastic::surfaces::image;
use crate::aeroelastic::time_loop::Start;
use crate::dynamics::{DynamicState, DynamicsError, DynamicsOptions, StructuralDynamics};
use crate::fe::structure::Structure;
use crate::flight::FlightState;
use crate::math::{Mat3, UnitQuaternion, Vec3};
use crate::model::NodeIndex;
use crate::statics::{PointLoad, PreparedLoads, State};

/// The state of the full-order structure in flight.
#[derive(Debug, Clone)]
pub struct FullFlightState {
    /// The rigid motion of the body frame carried by the reference grid (no modal coordinates).
    pub flight: FlightState,
    /// The structure's state in the frame `s` (see the module docs).
    pub dynamic: DynamicState,
    /// The body frame in `s`.
    pub frame: BodyFrame,
}

/// The body frame in `s` at one state: x_s = origin + rot x_b.
#[derive(Debug, Clone, Copy)]
pub struct BodyFrame {
    /// Body origin o [m], `s`.
    pub origin: Vec3,
    /// A = rot_s_from_b.
    pub rot: Mat3,
}

/// The lattice on the full-order structure at one state.
#[derive(Debug, Clone)]
pub struct FullLattice {
    /// Corner positions and velocities relative to the body frame, `b` (the real surfaces, then the images).
    pub surfaces: SurfaceState,
    /// The corners in `s` (real surfaces first), for the load transfer.
    pub riding: RidingState,
    /// The structure's configuration the lattice rides on.
    pub configuration: State,
    /// The body frame.
    pub frame: BodyFrame,
}

/// The full-order structure flying in the coupled time loop (see the module docs).
pub struct FullFlight<'a, 's, 'm> {
    structure: &'s Structure<'m>,
    lattice: &'a RidingLattice,
    polars: &'a [Option<Polar>],
    air: ViscousAir,
    dynamics: StructuralDynamics<'s, 'm>,
    reference: usize,
    /// p_r(0) [m, `s`] and R_r(0).
    reference0: (Vec3, UnitQuaternion<f64>),
    /// P0 [m, `g`] and R0 = rot_g_from_b at the start.
    frame0: (Vec3, UnitQuaternion<f64>),
    /// Per motor: the carrying grid, the arm from it [m, reference], the unit direction (reference).
    motors: Vec<(usize, Vec3, Vec3)>,
}

fn dynamics_error(e: DynamicsError, t_s: f64) -> AeroelasticError {
    AeroelasticError::Diverged {
        t_s,
        step: 0,
        quantity: "the full-order structure".into(),
        why: e.to_string(),
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl<'a, 's, 'm> FullFlight<'a, 's, 'm> {
    /// The structure `structure` (without SPC to fly free, with it clamped) carrying `lattice` (built on it),
    /// `polars` (one per real surface), motors `motors` ([`Motor::grid`] indexes the model's grids), the body
    /// frame carried by the model grid `reference` (index into `model.grids`), starting at `configuration`
    /// (relative to the reference configuration, in the body frame: the trim's or the static solution's) with
    /// the rigid motion `flight0` (position and attitude in `g`, velocity and rate in `b`; its `t_s` the start
    /// time), integrated with `options` (their gravity is replaced by `gravity_g` [m/s^2, `g`] turned into `s`).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        structure: &'s Structure<'m>,
        lattice: &'a RidingLattice,
        polars: &'a [Option<Polar>],
        air: ViscousAir,
        motors: &[Motor],
        reference: usize,
        configuration: State,
        flight0: &FlightState,
        gravity_g: Vec3,
        options: DynamicsOptions,
    ) -> Result<Self, AeroelasticError> {
        let input = |m: String| Err(AeroelasticError::Input(m));
        let n_grids = structure.model.grids.len();
        if reference >= n_grids {
            return input(format!(
                "reference grid index {reference} is not in the model ({n_grids} grids)"
            ));
        }
        if polars.len() != lattice.len() {
            return input(format!(
                "{} polars for {} surfaces",
                polars.len(),
                lattice.len()
            ));
        }
        let (p0, r0) = (flight0.position_g, flight0.rot_g_from_b);
        let options = DynamicsOptions {
            gravity: (r0.inverse() * gravity_g).into(),
            ..options
        };
        let mut dynamics = StructuralDynamics::new(structure, options)
            .map_err(|e| dynamics_error(e, flight0.t_s))?;
        let mut mo = Vec::with_capacity(motors.len());
        for m in motors {
            if m.grid >= n_grids || !(m.direction.norm() > 0.0) {
                return input(format!(
                    "motor {}: grid index {} not in the model or zero thrust direction",
                    m.name, m.grid
                ));
            }
            let (c, _) = structure.carried(NodeIndex(m.grid));
            mo.push((
                c.0,
                m.point_m - structure.model.grids[c.0].x,
                m.direction.normalize(),
            ));
        }
        let node = &configuration.nodes[reference];
        let reference0 = (
            structure.model.grids[reference].x + node.translation,
            node.rotation,
        );
        let n = structure.n_free();
        // the start configuration first (rigid velocities depend on it), then its velocities; the start is an
        // equilibrium (trim or static solution) moving rigidly: zero accelerations
        dynamics
            .set_state(
                flight0.t_s,
                configuration.clone(),
                vec![0.0; n],
                Some(vec![0.0; n]),
                &PreparedLoads::default(),
            )
            .map_err(|e| dynamics_error(e, flight0.t_s))?;
        let v = dynamics.rigid_velocity(flight0.velocity_b, flight0.omega_b, Vec3::zeros());
        dynamics
            .set_state(
                flight0.t_s,
                configuration,
                v,
                Some(vec![0.0; n]),
                &PreparedLoads::default(),
            )
            .map_err(|e| dynamics_error(e, flight0.t_s))?;
        Ok(Self {
            structure,
            lattice,
            polars,
            air,
            dynamics,
            reference,
            reference0,
            frame0: (p0, r0),
            motors: mo,
        })
    }

    /// The structure.
    pub fn structure(&self) -> &'s Structure<'m> {
        self.structure
    }

    /// The reference grid carrying the body frame (index into the model's grids).
    pub fn reference_grid(&self) -> usize {
        self.reference
    }

    /// The state at the start (the dynamics' current state with its flight state).
    pub fn initial_state(&self) -> FullFlightState {
        self.state_of(self.dynamics.state().clone())
    }

    /// The steady start of the coupled loop from the state [`FullFlight::initial_state`]: the lattice solution
    /// `panel` of the solver (left at the steady solve) with hinge deflections `deflection` [rad] and motor
    /// thrusts `thrust_n` [N], its loads with the viscous drag in the air field `air`.
    pub fn start(
        &self,
        lattice: &Lattice,
        panel: PanelLoads,
        air: &dyn AirField,
        deflection: Vec<f64>,
        thrust_n: Vec<f64>,
    ) -> Start<Self> {
        let state = self.initial_state();
        let l = self.lattice(&state, &deflection, &[]);
        let loads = self.loads(lattice, &l, panel, air, state.flight.t_s);
        Start {
            state,
            lattice: l,
            loads,
            deflection,
            thrust_n,
        }
    }

    /// Disturb the steady start `start` (of [`FullFlight::start`]) as the ROM's flight does its modal
    /// coordinates: its configuration moved by the free-DOF field `dx` (translations [m] and spatial rotation
    /// vectors [rad], DOF frames; composed as a Newton increment is, `u += du`, `R = exp(dw) R`) and `dv` [m/s,
    /// rad/s, same frames] added to its velocities. Its loads and lattice stay the steady start's (the ROM's
    /// disturbance leaves them too); the accelerations become those the equations of motion give under these
    /// loads, the held thrust and gravity ([`StructuralDynamics::set_state`]; zero at an undisturbed equilibrium).
    pub fn disturb(
        &mut self,
        start: &mut Start<Self>,
        dx: &[f64],
        dv: &[f64],
    ) -> Result<(), AeroelasticError> {
        let s = self.structure;
        let n = s.n_free();
        if dx.len() != n || dv.len() != n {
            return Err(AeroelasticError::Input(format!(
                "a disturbance of {} and {} values for {n} free DOFs",
                dx.len(),
                dv.len()
            )));
        }
        let d = &start.state.dynamic;
        let t = d.time;
        let mut configuration = d.configuration.clone();
        configuration.apply_increment(s, dx, 1.0);
        let velocity: Vec<f64> = d.velocity.iter().zip(dv).map(|(v, w)| v + w).collect();
        let mut loads = self.point_loads(&start.loads.generalized);
        loads.extend(self.thrust_loads(&start.thrust_n));
        self.dynamics
            .set_state(t, configuration, velocity, None, &PreparedLoads { loads })
            .map_err(|e| dynamics_error(e, t))?;
        start.state = self.state_of(self.dynamics.state().clone());
        Ok(())
    }

    /// The body frame at configuration `q`.
    pub fn body_frame(&self, q: &State) -> BodyFrame {
        let n = &q.nodes[self.reference];
        let p = self.structure.model.grids[self.reference].x + n.translation;
        let rot = (n.rotation * self.reference0.1.inverse())
            .to_rotation_matrix()
            .into_inner();
        BodyFrame {
            origin: p - rot * self.reference0.0,
            rot,
        }
    }

    /// Translational and angular velocity of every model grid [m/s, rad/s, `s`] (a carried grid's own from its
    /// carrier's rigid bar).
    fn grid_velocities(&self, d: &DynamicState) -> Vec<[Vec3; 2]> {
        let s = self.structure;
        (0..s.model.grids.len())
            .map(|g| {
                let (c, _) = s.carried(NodeIndex(g));
                let [v, w] = s.dofs().gather(c, &d.velocity);
                if c.0 == g {
                    [v, w]
                } else {
                    let nc = &d.configuration.nodes[c.0];
                    let ng = &d.configuration.nodes[g];
                    let xc = s.model.grids[c.0].x + nc.translation;
                    let xg = s.model.grids[g].x + ng.translation;
                    [v + w.cross(&(xg - xc)), w]
                }
            })
            .collect()
    }

    /// The flight state of the structure's state `d`.
    fn state_of(&self, dynamic: DynamicState) -> FullFlightState {
        let (flight, frame) = self.flight_of(&dynamic);
        FullFlightState {
            flight,
            dynamic,
            frame,
        }
    }

    /// The flight state (body frame's rigid motion) of the structure's state `d`, and the body frame.
    fn flight_of(&self, d: &DynamicState) -> (FlightState, BodyFrame) {
        let f = self.body_frame(&d.configuration);
        let s = self.structure;
        let r = NodeIndex(self.reference);
        let (c, _) = s.carried(r);
        let [vc, w] = s.dofs().gather(c, &d.velocity);
        let n = &d.configuration.nodes[c.0];
        let xc = s.model.grids[c.0].x + n.translation;
        // velocity of the body origin o, rigidly with the reference grid's carrier
        let vo = vc + w.cross(&(f.origin - xc));
        let (p0, r0) = self.frame0;
        let a = UnitQuaternion::from_matrix(&f.rot);
        let mut out = FlightState::at_rest(0);
        out.t_s = d.time;
        out.position_g = p0 + r0 * f.origin;
        out.rot_g_from_b = r0 * a;
        out.velocity_b = f.rot.transpose() * vo;
        out.omega_b = f.rot.transpose() * w;
        (out, f)
    }

    /// The motors' follower thrusts `thrust_n` [N] as loads on their carrying grids.
    fn thrust_loads(&self, thrust_n: &[f64]) -> Vec<PointLoad> {
        self.motors
            .iter()
            .zip(thrust_n)
            .map(|(&(node, arm, dir), &t)| PointLoad {
                node,
                arm,
                force: dir * t,
                moment: Vec3::zeros(),
                follower: true,
            })
            .collect()
    }

    /// The power [W] of the thrust loads at the structure's state `d`.
    fn thrust_power(&self, loads: &[PointLoad], d: &DynamicState) -> f64 {
        let s = self.structure;
        loads
            .iter()
            .map(|l| {
                let n = &d.configuration.nodes[l.node];
                let [v, w] = s.dofs().gather(NodeIndex(l.node), &d.velocity);
                let f = n.rotation * l.force;
                f.dot(&(v + w.cross(&(n.rotation * l.arm))))
            })
            .sum()
    }

    /// The nodal loads over the free DOFs (DOF frames) as dead point loads on their grids (basic).
    fn point_loads(&self, nodal: &[f64]) -> Vec<PointLoad> {
        let s = self.structure;
        (0..s.model.grids.len())
            .filter(|&g| s.dofs().has_free(NodeIndex(g)))
            .map(|g| {
                let [force, moment] = s.dofs().gather(NodeIndex(g), nodal);
                PointLoad {
                    node: g,
                    arm: Vec3::zeros(),
                    force,
                    moment,
                    follower: false,
                }
            })
            .collect()
    }
}

impl FlyingStructure for FullFlight<'_, '_, '_> {
    type State = FullFlightState;
    type Lattice = FullLattice;
    type Prepared = ();

    fn flight<'x>(&self, s: &'x FullFlightState) -> &'x FlightState {
        &s.flight
    }

    fn advance(
        &mut self,
        s0: &FullFlightState,
        dt: f64,
        force0: &[f64],
        force1: &[f64],
        thrust_n: &[f64],
        _prepared: &mut Option<()>,
    ) -> Result<(FullFlightState, [f64; 3]), AeroelasticError> {
        let t0 = s0.dynamic.time;
        let err = |e| dynamics_error(e, t0 + dt);
        self.dynamics.restore(s0.dynamic.clone()).map_err(err)?;
        let (p0, p1) = (self.point_loads(force0), self.point_loads(force1));
        let thrust = self.thrust_loads(thrust_n);
        let at = |tau: f64| -> PreparedLoads {
            let mut loads: Vec<PointLoad> = p0
                .iter()
                .zip(&p1)
                .map(|(a, b)| PointLoad {
                    force: a.force + (b.force - a.force) * tau,
                    moment: a.moment + (b.moment - a.moment) * tau,
                    ..*a
                })
                .collect();
            loads.extend_from_slice(&thrust);
            PreparedLoads { loads }
        };
        let start_loads = at(0.0);
        let damping0 = self.dynamics.damping_power(&start_loads).map_err(err)?;
        self.dynamics.restore(s0.dynamic.clone()).map_err(err)?;
        self.dynamics
            .step(dt, &mut |t| at(((t - t0) / dt).clamp(0.0, 1.0)))
            .map_err(err)?;
        let damping1 = self.dynamics.damping_power(&at(1.0)).map_err(err)?;
        let dynamic = self.dynamics.state().clone();
        let power = [
            0.5 * (dot(force0, &s0.dynamic.velocity) + dot(force1, &dynamic.velocity)),
            0.5 * (self.thrust_power(&thrust, &s0.dynamic) + self.thrust_power(&thrust, &dynamic)),
            0.5 * (damping0 + damping1),
        ];
        Ok((self.state_of(dynamic), power))
    }

    fn check(&self, s: &FullFlightState, _range_factor: f64) -> Result<(), (String, String)> {
        let d = &s.dynamic;
        let finite = d.velocity.iter().all(|v| v.is_finite())
            && d.configuration
                .nodes
                .iter()
                .all(|n| n.translation.iter().all(|v| v.is_finite()));
        if !finite {
            return Err(("the full-order structure".into(), "is not finite".into()));
        }
        let f = &s.flight;
        if !(f
            .position_g
            .iter()
            .chain(f.velocity_b.iter())
            .chain(f.omega_b.iter())
            .all(|v| v.is_finite()))
        {
            return Err(("the rigid-body state".into(), "is not finite".into()));
        }
        Ok(())
    }

    fn surface_count(&self) -> usize {
        self.lattice.len()
    }

    fn lattice(&self, s: &FullFlightState, delta: &[f64], rate: &[f64]) -> FullLattice {
        let d = &s.dynamic;
        let vel = self.grid_velocities(d);
        let riding = self
            .lattice
            .moving_state(&d.configuration, Some(&vel), delta, rate);
        let frame = s.frame;
        let at = frame.rot.transpose();
        // the body frame's motion in `s`: origin velocity and rate
        let (vo, w) = {
            let f = &s.flight;
            (frame.rot * f.velocity_b, frame.rot * f.omega_b)
        };
        let mut grids: Vec<SurfaceGrid> = riding
            .surfaces
            .surfaces
            .iter()
            .take(self.lattice.len())
            .map(|g| SurfaceGrid {
                n_chord: g.n_chord,
                n_span: g.n_span,
                corners: g.corners.iter().map(|x| at * (x - frame.origin)).collect(),
                velocities: g
                    .corners
                    .iter()
                    .zip(&g.velocities)
                    .map(|(x, v)| at * (v - vo - w.cross(&(x - frame.origin))))
                    .collect(),
            })
            .collect();
        if self.lattice.symmetry_plane() {
            let images: Vec<SurfaceGrid> = grids.iter().map(image).collect();
            grids.extend(images);
        }
        FullLattice {
            surfaces: SurfaceState { surfaces: grids },
            riding,
            configuration: d.configuration.clone(),
            frame,
        }
    }

    fn surfaces<'l>(&self, l: &'l FullLattice) -> &'l SurfaceState {
        &l.surfaces
    }

    fn prepare(&self, _s: &FullFlightState) -> Option<()> {
        None
    }

    fn loads(
        &self,
        lattice: &Lattice,
        l: &FullLattice,
        panel: PanelLoads,
        air: &dyn AirField,
        t: f64,
    ) -> AeroLoads {
        let (drag, corner_force) = corner_loads(lattice, &panel, self.polars, self.air, air, t);
        let force_s: Vec<Vec3> = corner_force.iter().map(|f| l.frame.rot * f).collect();
        let generalized =
            self.lattice
                .nodal_loads(self.structure, &l.configuration, &l.riding, &force_s);
        AeroLoads::of_corners(
            panel,
            drag,
            corner_force,
            generalized,
            &l.surfaces,
            self.lattice.len(),
            self.lattice.real_corners(),
        )
    }

    fn energy(&self, s: &FullFlightState) -> Result<f64, AeroelasticError> {
        // the dynamics' diagnostics read its current state: evaluate on a copy set to `s`
        let mut d = StructuralDynamics::new(self.structure, *self.dynamics.options())
            .map_err(|e| dynamics_error(e, s.flight.t_s))?;
        d.restore(s.dynamic.clone())
            .map_err(|e| dynamics_error(e, s.flight.t_s))?;
        let e = d.energies().map_err(|e| dynamics_error(e, s.flight.t_s))?;
        Ok(e.total())
    }
}
