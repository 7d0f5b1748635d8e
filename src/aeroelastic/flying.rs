//! The structure the coupled time loop (`time_loop`) flies: one interface for the reduced-order model's flexible
//! body ([`RomFlight`]) and for the deck's corotational finite-element structure
//! (`full_order::flight::FullFlight`).
//!
//! A structure advances its own state over a time step under an aerodynamic generalized force that varies
//! linearly between the step's ends (its own coordinates: `[V, Omega, qdot]` of the ROM, the free DOFs of the
//! finite-element structure), with the motors' thrust and its structural damping; it gives the lattice's corner
//! positions and velocities relative to the body frame `b` at a state, the generalized force of the lattice loads
//! (inviscid corner forces plus the viscous strip drag), the rigid motion of `b` (which the air field and the
//! outputs use) and the mechanical energy. Frames: body `b`, inertial `g` (z up); SI units.

use crate::aero::lattice::{Lattice, SurfaceState};
use crate::aero::{AirField, PanelLoads};
use crate::aeroelastic::AeroelasticError;
use crate::aeroelastic::model::{AeroLoads, Aircraft};
use crate::aeroelastic::surfaces::LatticeState;
use crate::flight::{FirstStage, FlightState, MotionError};

/// What the coupled time loop needs of a structure (see the module docs).
pub trait FlyingStructure: Send + Sync {
    /// The structure's state at one instant.
    type State: Clone + Send + Sync;
    /// The lattice at a state, with what the load transfer back to the structure needs.
    type Lattice: Send + Sync;
    /// Terms of a new state that do not depend on the loads, prepared beside its lattice step for the next step.
    type Prepared: Send;

    /// The rigid motion of the body frame at `s` (position and attitude in `g`, velocity and rate in `b`) and,
    /// for the ROM, its modal coordinates (empty for the finite-element structure).
    fn flight<'s>(&self, s: &'s Self::State) -> &'s FlightState;

    /// Advance `s0` by `dt` [s] under the aerodynamic generalized force varying linearly from `force0` (at the
    /// start) to `force1` (at the end), the motors' thrust `thrust_n` [N, one per motor] and the structural
    /// damping. `prepared` holds the terms of `s0` from [`FlyingStructure::prepare`] (or of an earlier
    /// sub-iteration of the same step); the structure may keep what it reuses there. Returns the new state and the
    /// mean power [W] over the step of the aerodynamic force, thrust and damping.
    fn advance(
        &mut self,
        s0: &Self::State,
        dt: f64,
        force0: &[f64],
        force1: &[f64],
        thrust_n: &[f64],
        prepared: &mut Option<Self::Prepared>,
    ) -> Result<(Self::State, [f64; 3]), AeroelasticError>;

    /// Check a new state: `Err((quantity, why))` names what diverged (non-finite, or beyond the model's range:
    /// `range_factor` times the ROM's fitted range of its modal coordinates).
    fn check(&self, s: &Self::State, range_factor: f64) -> Result<(), (String, String)>;

    /// Number of real lifting surfaces (the hinge deflections come one per surface).
    fn surface_count(&self) -> usize;

    /// The lattice at `s` with hinge deflections `delta` [rad] and rates `rate` [rad/s], one per surface.
    fn lattice(&self, s: &Self::State, delta: &[f64], rate: &[f64]) -> Self::Lattice;

    /// The corner positions and velocities relative to `b` of a lattice.
    fn surfaces<'l>(&self, l: &'l Self::Lattice) -> &'l SurfaceState;

    /// The state-only terms of `s` for the next step (beside the lattice step; `None` when nothing is reused).
    fn prepare(&self, s: &Self::State) -> Option<Self::Prepared>;

    /// The loads of the lattice solution `panel` on `lattice` (the solver's lattice of `l`) with the viscous drag
    /// in the air field `air` at time `t` [s]; `generalized` in the structure's coordinates.
    fn loads(
        &self,
        lattice: &Lattice,
        l: &Self::Lattice,
        panel: PanelLoads,
        air: &dyn AirField,
        t: f64,
    ) -> AeroLoads;

    /// Kinetic + strain + gravitational potential energy [J] at `s`.
    fn energy(&self, s: &Self::State) -> Result<f64, AeroelasticError>;
}

/// The reduced-order model's flexible body in the coupled time loop: the flight equations
/// (`flight::FreeFlexibleBody`) by fourth-order Runge-Kutta, the aerodynamic force linear in time between the
/// step's ends, thrust (follower, at the stage geometry) and modal damping at every stage; the work integrated
/// with the Runge-Kutta weights of the stage powers Q . w.
#[derive(Clone, Copy)]
pub struct RomFlight<'a, 'r> {
    /// The aeroelastic aircraft.
    pub ac: &'a Aircraft<'r>,
}

impl RomFlight<'_, '_> {
    /// The generalized forces on `[V, Omega, qdot]` at the flight state `st` beside the aerodynamic one: the
    /// motors' thrust `thrust_n` [N, one per motor; follower, at the state's geometry] and the modal damping.
    pub fn structural_forces(&self, st: &FlightState, thrust_n: &[f64]) -> [Vec<f64>; 2] {
        let (_, qt) = self.ac.motors.forces(&st.q, thrust_n);
        [qt, self.ac.damping_force(&st.qdot)]
    }
}

/// The coupled loop's error of a failure of the flight equations: a non-finite state is a divergence at its time
/// (the loop fills in the step), anything else the motion error itself.
pub(crate) fn motion_error(e: MotionError) -> AeroelasticError {
    match e {
        MotionError::NonFinite { t_s } => AeroelasticError::Diverged {
            t_s,
            step: 0,
            quantity: "the flight state".into(),
            why: "became non-finite (the structure or the loads diverged)".into(),
        },
        other => AeroelasticError::Motion(other),
    }
}

impl FlyingStructure for RomFlight<'_, '_> {
    type State = FlightState;
    type Lattice = LatticeState;
    type Prepared = FirstStage;

    fn flight<'s>(&self, s: &'s FlightState) -> &'s FlightState {
        s
    }

    fn advance(
        &mut self,
        s0: &FlightState,
        dt: f64,
        qa0: &[f64],
        qa1: &[f64],
        thrust: &[f64],
        first: &mut Option<FirstStage>,
    ) -> Result<(FlightState, [f64; 3]), AeroelasticError> {
        let ac = self.ac;
        let weights = [1.0, 2.0, 2.0, 1.0];
        // stage powers of the aerodynamic force, thrust and damping
        let mut stage_power = [[0.0f64; 3]; 4];
        // the applied force at a stage's state, and its powers
        let stage_force = |st: &FlightState| -> (Vec<f64>, [f64; 3]) {
            let tau = ((st.t_s - s0.t_s) / dt).clamp(0.0, 1.0);
            let w = st.speeds();
            let [qt, qd] = self.structural_forces(st, thrust);
            let mut f = vec![0.0; w.len()];
            let mut sp = [0.0; 3];
            for i in 0..w.len() {
                let qa = qa0[i] + tau * (qa1[i] - qa0[i]);
                f[i] = qa + qt[i] + qd[i];
                sp[0] += qa * w[i];
                sp[1] += qt[i] * w[i];
                sp[2] += qd[i] * w[i];
            }
            (f, sp)
        };
        // a retry of the step reuses the first stage's rates without calling for its force: that stage's power
        // (at the step's start, where the force is qa0 whatever qa1 is) is taken here instead
        let mut stage = if first.as_ref().is_some_and(FirstStage::has_rates) {
            stage_power[0] = stage_force(s0).1;
            1
        } else {
            0
        };
        let s1 = ac
            .body
            .step_rk4_reusing(s0, dt, first, &mut |st| {
                let (f, sp) = stage_force(st);
                stage_power[stage.min(3)] = sp;
                stage += 1;
                f
            })
            .map_err(motion_error)?;
        let power: [f64; 3] = std::array::from_fn(|j| {
            (0..4)
                .map(|st| weights[st] / 6.0 * stage_power[st][j])
                .sum()
        });
        Ok((s1, power))
    }

    fn check(&self, s: &FlightState, range_factor: f64) -> Result<(), (String, String)> {
        let scale = &self.ac.rom.fit.q_scale;
        for (p, q) in s.q.iter().enumerate() {
            if !q.is_finite() {
                return Err((
                    format!("modal coordinate q{}", p + 1),
                    "is not finite".into(),
                ));
            }
            let range = scale.get(p).copied().unwrap_or(f64::INFINITY);
            if q.abs() > range_factor * range {
                return Err((
                    format!("modal coordinate q{}", p + 1),
                    format!(
                        "= {q:.4e} is beyond {range_factor}x the ROM's fitted range ({range:.4e}): the response \
                         diverges or leaves the model's validity"
                    ),
                ));
            }
        }
        if !(s
            .position_g
            .iter()
            .chain(s.velocity_b.iter())
            .chain(s.omega_b.iter())
            .all(|v| v.is_finite()))
        {
            return Err(("the rigid-body state".into(), "is not finite".into()));
        }
        Ok(())
    }

    fn surface_count(&self) -> usize {
        self.ac.surfaces.len()
    }

    fn lattice(&self, s: &FlightState, delta: &[f64], rate: &[f64]) -> LatticeState {
        self.ac.surfaces.state(&s.q, &s.qdot, delta, rate)
    }

    fn surfaces<'l>(&self, l: &'l LatticeState) -> &'l SurfaceState {
        &l.surfaces
    }

    fn prepare(&self, s: &FlightState) -> Option<FirstStage> {
        self.ac.body.first_stage(s).ok()
    }

    fn loads(
        &self,
        lattice: &Lattice,
        l: &LatticeState,
        panel: PanelLoads,
        air: &dyn AirField,
        t: f64,
    ) -> AeroLoads {
        self.ac.aero_loads(lattice, l, panel, air, t)
    }

    fn energy(&self, s: &FlightState) -> Result<f64, AeroelasticError> {
        let inv = self
            .ac
            .body
            .invariants(s)
            .map_err(AeroelasticError::Motion)?;
        let pot = self
            .ac
            .body
            .potential_energy(s)
            .map_err(AeroelasticError::Motion)?;
        Ok(inv.kinetic_j + inv.strain_j + pot)
    }
}
