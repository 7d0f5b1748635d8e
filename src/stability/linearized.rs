//! A wing or aircraft linearized about its steady aeroelastic state (the large-deflection equilibrium of a clamped
//! wing, or the trim of the free aircraft) as a first-order system with the lattice's exact transfer:
//!   s dX = A dX + B G(s) dX,
//! X the structural and flight state, A its linearization without the perturbation of the air loads (inertia,
//! the reduced-order model's tangent K_T at the deformed state: the load-dependent stiffness, gravity, thrust,
//! modal damping), B the inverse mass matrix into the accelerations, G(s) the generalized aerodynamic force of a
//! motion dX e^(st) per unit amplitude.
//! - Clamped wing: X = [q, qdot] (the modes of the reduced-order model).
//! - Free aircraft: X = [theta, q, V, Omega, qdot]: theta the small rotation of the body axes (`b`) from the trim
//!   attitude (rot_g_from_b = R_0 exp(theta x), so theta' = Omega about a trim without rotation), q the modal
//!   coordinates, V and Omega the body's velocity and angular rate in `b`, qdot the modal rates; the position is
//!   left out (uniform air and gravity: its modes are neutral). A rigid aircraft (the body's `rigid`) keeps only
//!   theta, V and Omega. No mean axes: the inertial coupling of the rigid and elastic motions is that of the flight
//!   equations (`flight::motion`), linearized by central differences.
//!
//! G(s) is the transfer of the lattice's time step (`aero::frozen`, discrete in time with the step dt that `fly`
//! takes): with z = e^(s dt),
//!   (A_0 + sum_r z^-r A_W,r P) dGamma = -R_x dX,
//!   G(s) dX = (F_Gamma + c(z) F_rate) dGamma + F_W (z^-r P dGamma) + F_x dX,
//! where P picks the trailing-edge circulations that wake row r carries, c(z) = (3 - 4/z + 1/z^2) / (2 dt) is the
//! second-order backward difference of the circulation rate the lattice uses, R_x and F_x the changes of the
//! boundary condition and of the generalized force (inviscid plus the viscous strip drag) with each state variable
//! at fixed circulations (central differences: the surfaces' positions through q, their velocities through V,
//! Omega and qdot), and F_Gamma, F_rate, F_W the analytic derivatives of the generalized force with respect to the
//! circulations (the viscous drag's dependence on the sections' lift is left out there: it is second order in the
//! lift change). Frames: body `b` (= `g` for a clamped wing); SI units, modal coordinates of the mass-normalized
//! modes.

use crate::aero::UvlmSolver;
use crate::aero::frozen::LoadSensitivities;
use crate::aero::lattice::Lattice;
use crate::aeroelastic::AeroelasticError;
use crate::aeroelastic::air::{AircraftAir, BodyMotion};
use crate::aeroelastic::model::Aircraft;
use crate::aeroelastic::steady::SteadyPoint;
use crate::flight::FlightState;
use crate::math::{UnitQuaternion, Vec3};
use faer::linalg::solvers::Solve;
use faer::{Mat, c64};

/// A group of state entries that make one coordinate (a mode, a rigid-body motion), with the energy weight of each
/// entry: the share of a root's shape in each group names its content.
#[derive(Debug, Clone)]
pub struct Coordinate {
    /// Its name ("mode 3 (torsion, 4.942 Hz)", "speed u", "pitch rate").
    pub name: String,
    /// Longitudinal (true) or lateral (false) rigid-body motion; None for an elastic mode.
    pub longitudinal: Option<bool>,
    /// (state index, weight) pairs.
    pub entries: Vec<(usize, f64)>,
}

/// What the state holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StateLayout {
    /// X = [q, qdot] of m modes.
    Clamped { modes: usize },
    /// X = [theta, q, V, Omega, qdot] of m modes (m = 0 for a rigid aircraft).
    Free { modes: usize },
}

/// The linearized system (see the module docs).
pub struct Linearized {
    /// Speed [m/s] of the stream (clamped) or of the flight.
    pub speed_m_s: f64,
    /// Dynamic pressure [Pa].
    pub dynamic_pressure_pa: f64,
    /// The lattice's time step [s] (the discrete wake's row spacing over U).
    pub dt_s: f64,
    /// What the state holds.
    pub layout: StateLayout,
    /// The equilibrium's modal coordinates.
    pub q0: Vec<f64>,
    /// The equilibrium's hinge deflections [rad].
    pub deflection: Vec<f64>,
    /// A (n x n).
    pub a: Mat<f64>,
    /// B (n x generalized forces).
    pub b: Mat<f64>,
    /// The structural tangent K_T (m x m) of the elastic coordinates at the equilibrium.
    pub stiffness: Mat<f64>,
    /// The coordinates of the state, for the content of a shape.
    pub coordinates: Vec<Coordinate>,
    /// The state entries that shapes are correlated on (MAC) when a branch is continued: the modal coordinates
    /// of a clamped wing (their rates repeat them times s), the whole state of the free aircraft.
    pub correlated: Vec<usize>,
    aero: AeroOperator,
}

/// The lattice part of G(s).
struct AeroOperator {
    a0: Mat<f64>,
    aw: Mat<f64>,
    ring_row: Vec<i32>,
    ring_te: Vec<usize>,
    /// R_x (panels x n) and F_x (generalized forces x n).
    rx: Mat<f64>,
    fx: Mat<f64>,
    sens: LoadSensitivities,
}

/// The fitted range of mode `p` of `rom` (its largest modal coordinate in the fit's cases; 1 when not recorded).
pub fn fitted_range(rom: &crate::rom::model::ReducedModel, p: usize) -> f64 {
    rom.fit
        .q_scale
        .get(p)
        .copied()
        .filter(|v| *v > 0.0)
        .unwrap_or(1.0)
}

/// Difference steps [state units] of the modal coordinates: a small fraction of each mode's fitted range.
fn modal_steps(ac: &Aircraft<'_>) -> Vec<f64> {
    (0..ac.modes())
        .map(|p| 1e-5 * fitted_range(ac.rom, p))
        .collect()
}

/// The state of layout `layout` perturbed by `dx` about `s0`.
fn perturbed(layout: StateLayout, s0: &FlightState, dx: &[f64]) -> FlightState {
    let mut s = s0.clone();
    match layout {
        StateLayout::Clamped { modes: m } => {
            for p in 0..m {
                s.q[p] += dx[p];
                s.qdot[p] += dx[m + p];
            }
        }
        StateLayout::Free { modes: m } => {
            let th = Vec3::new(dx[0], dx[1], dx[2]);
            s.rot_g_from_b = s0.rot_g_from_b * UnitQuaternion::from_scaled_axis(th);
            for p in 0..m {
                s.q[p] += dx[3 + p];
            }
            let w = 3 + m;
            s.velocity_b += Vec3::new(dx[w], dx[w + 1], dx[w + 2]);
            s.omega_b += Vec3::new(dx[w + 3], dx[w + 4], dx[w + 5]);
            for p in 0..m {
                s.qdot[p] += dx[w + 6 + p];
            }
        }
    }
    s
}

/// A vector function of a state perturbation.
type StateFunction<'a> = dyn Fn(&[f64]) -> Result<Vec<f64>, AeroelasticError> + Sync + 'a;

/// Central differences of `f` (vector valued) along each state variable with steps `h`.
fn differences(
    n: usize,
    h: &[f64],
    rows: usize,
    f: &StateFunction<'_>,
) -> Result<Mat<f64>, AeroelasticError> {
    use rayon::prelude::*;
    let cols: Vec<Vec<f64>> = (0..n)
        .into_par_iter()
        .map(|j| {
            if h[j] == 0.0 {
                return Ok(vec![0.0; rows]);
            }
            let mut dx = vec![0.0; n];
            dx[j] = h[j];
            let fp = f(&dx)?;
            dx[j] = -h[j];
            let fm = f(&dx)?;
            Ok(fp
                .iter()
                .zip(&fm)
                .map(|(a, b)| (a - b) / (2.0 * h[j]))
                .collect())
        })
        .collect::<Result<_, AeroelasticError>>()?;
    Ok(Mat::from_fn(rows, n, |i, j| cols[j][i]))
}

impl Linearized {
    /// Linearize `ac` about the steady state `point` (a clamped wing's equilibrium or the free aircraft's trim)
    /// that `solver` was left at (its steady solution, wake laid for time step `dt` [s]), in the uniform wind
    /// `wind_g` [m/s] (the tunnel stream of a clamped wing, zero in free flight).
    pub fn new(
        ac: &Aircraft<'_>,
        solver: &UvlmSolver,
        point: &SteadyPoint,
        wind_g: Vec3,
        dt: f64,
    ) -> Result<Self, AeroelasticError> {
        let m = ac.modes();
        let layout = if ac.body.clamped {
            StateLayout::Clamped { modes: m }
        } else if ac.body.rigid {
            StateLayout::Free { modes: 0 }
        } else {
            StateLayout::Free { modes: m }
        };
        let frozen = solver.frozen();
        let s0 = {
            let mut s = point.state.clone();
            s.qdot = vec![0.0; m];
            s
        };
        let motion = BodyMotion::of(&s0);
        let speed = (wind_g - s0.velocity_b).norm().max(s0.velocity_b.norm());
        let chord = crate::aeroelastic::steady::largest_chord(ac).max(1e-6);
        let hq = modal_steps(ac);
        let h_speed = 1e-6 * speed.max(1.0);
        let h_rate = h_speed / chord;
        let (n, nq, me) = match layout {
            StateLayout::Clamped { modes } => (2 * modes, modes, modes),
            StateLayout::Free { modes } => (9 + 2 * modes, 6 + modes, modes),
        };
        // steps per state variable, and which rows of the generalized force the system keeps
        let mut h = vec![0.0; n];
        let (row0, aero_cols): (usize, Vec<bool>) = match layout {
            StateLayout::Clamped { modes } => {
                for p in 0..modes {
                    h[p] = hq[p];
                    h[modes + p] = hq[p] * speed / chord;
                }
                (6, vec![true; n])
            }
            StateLayout::Free { modes } => {
                // the attitude [rad]
                h[..3].fill(1e-6);
                for p in 0..modes {
                    h[3 + p] = hq[p];
                    h[9 + modes + p] = hq[p] * speed / chord;
                }
                let w = 3 + modes;
                for k in 0..3 {
                    h[w + k] = h_speed;
                    h[w + 3 + k] = h_rate;
                }
                // the attitude moves no surface in uniform air
                (0, (0..n).map(|j| j >= 3).collect())
            }
        };
        let n_panels = frozen.len();
        let gamma0 = frozen.gamma().to_vec();
        let zeros_n = vec![0.0; n_panels];
        let defl = &point.deflection;
        let lattice_at = |dx: &[f64]| -> Result<(Vec<f64>, Vec<f64>), AeroelasticError> {
            let s = perturbed(layout, &s0, dx);
            let mo = BodyMotion::of(&s);
            let air = AircraftAir {
                before: mo,
                after: mo,
                wind_g,
                gusts: &[],
            };
            let ls = ac.surfaces.state(&s.q, &s.qdot, defl, &[]);
            let r = frozen.residual(&ls.surfaces, &air)?;
            let panel = frozen.loads(&ls.surfaces, &gamma0, &zeros_n, None, &air)?;
            let lat = Lattice::new(&ls.surfaces)?;
            let loads = ac.aero_loads(&lat, &ls, panel, &air, s.t_s);
            Ok((r, loads.generalized[row0..row0 + nq].to_vec()))
        };
        let h_aero: Vec<f64> = h
            .iter()
            .zip(&aero_cols)
            .map(|(v, a)| if *a { *v } else { 0.0 })
            .collect();
        let both = differences(n, &h_aero, n_panels + nq, &|dx| {
            let (r, f) = lattice_at(dx)?;
            Ok(r.into_iter().chain(f).collect())
        })?;
        let rx = Mat::from_fn(n_panels, n, |i, j| both[(i, j)]);
        let fx = Mat::from_fn(nq, n, |i, j| both[(n_panels + i, j)]);
        // the generalized force's derivative by the corner forces (linear in them), then by the circulations
        let ls0 = ac.surfaces.state(&s0.q, &s0.qdot, defl, &[]);
        let corners: usize = ls0.surfaces.surfaces.iter().map(|g| g.corners.len()).sum();
        let real = ac.surfaces.real_corners();
        let mut corner_weights = vec![vec![Vec3::zeros(); corners]; nq];
        let mut unit = vec![Vec3::zeros(); corners];
        for c in 0..real {
            for d in 0..3 {
                unit[c][d] = 1.0;
                let g = ac.surfaces.generalized_force(&ls0, &unit);
                for (i, cw) in corner_weights.iter_mut().enumerate() {
                    cw[c][d] = g[row0 + i];
                }
                unit[c][d] = 0.0;
            }
        }
        let air0 = AircraftAir {
            before: motion,
            after: motion,
            wind_g,
            gusts: &[],
        };
        let weights = frozen.vertex_weights(&corner_weights);
        let sens = frozen.load_sensitivities(&weights, &air0);
        let rings = frozen.wake_rings();
        // the structure and flight equations: M dw' = du/dX dX (+ the air's perturbation), with the trim's air
        // loads held (their change is G)
        let applied_air = point.loads.generalized.clone();
        let thrust = point.thrust_n.clone();
        let unbalanced = |dx: &[f64]| -> Result<Vec<f64>, AeroelasticError> {
            let s = perturbed(layout, &s0, dx);
            let (_, qt) = ac.motors.forces(&s.q, &thrust);
            let qd = ac.damping_force(&s.qdot);
            let applied: Vec<f64> = (0..6 + m).map(|i| applied_air[i] + qt[i] + qd[i]).collect();
            let (u, _) = ac.body.unbalanced_force(&s, &applied)?;
            Ok(u[row0..row0 + nq].to_vec())
        };
        let du = differences(n, &h, nq, &unbalanced)?;
        let (_, mass_all) = ac.body.unbalanced_force(&s0, &[])?;
        let mass = Mat::from_fn(nq, nq, |i, j| mass_all[(row0 + i, row0 + j)]);
        let minv = mass.partial_piv_lu().solve(Mat::<f64>::identity(nq, nq));
        let mdu = &minv * &du;
        let mut a = Mat::<f64>::zeros(n, n);
        let mut b = Mat::<f64>::zeros(n, nq);
        // the rows of the accelerations: from `w0` on; the kinematic rows before
        let w0 = n - nq;
        for i in 0..nq {
            for j in 0..n {
                a[(w0 + i, j)] = mdu[(i, j)];
            }
            for j in 0..nq {
                b[(w0 + i, j)] = minv[(i, j)];
            }
        }
        match layout {
            StateLayout::Clamped { modes } => {
                for p in 0..modes {
                    a[(p, modes + p)] = 1.0;
                }
            }
            StateLayout::Free { modes } => {
                let w = 3 + modes;
                for k in 0..3 {
                    a[(k, w + 3 + k)] = 1.0;
                }
                for p in 0..modes {
                    a[(3 + p, w + 6 + p)] = 1.0;
                }
            }
        }
        // K_T of the elastic coordinates: -du/dq of the modal rows
        let (q_col, q_row) = match layout {
            StateLayout::Clamped { .. } => (0, 0),
            StateLayout::Free { modes } => (3, 6.min(nq - modes)),
        };
        let stiffness = Mat::from_fn(me, me, |i, j| -du[(q_row + i, q_col + j)]);
        let labels = crate::aeroelastic::mode_labels::mode_labels(ac.rom, chord);
        let coordinates = coordinates(layout, &mass, &stiffness, &labels);
        let correlated = match layout {
            StateLayout::Clamped { modes } => (0..modes).collect(),
            StateLayout::Free { .. } => (0..n).collect(),
        };
        Ok(Self {
            speed_m_s: speed,
            dynamic_pressure_pa: 0.5 * ac.air.density_kg_m3 * speed * speed,
            dt_s: dt,
            layout,
            q0: s0.q.clone(),
            deflection: point.deflection.clone(),
            a,
            b,
            stiffness,
            coordinates,
            correlated,
            aero: AeroOperator {
                a0: frozen.bound_influence(),
                aw: frozen.wake_influence(),
                ring_row: rings.iter().map(|r| r.row as i32).collect(),
                ring_te: rings.iter().map(|r| r.te_unknown).collect(),
                rx,
                fx,
                sens,
            },
        })
    }

    /// The modal coordinates and the body's small rotation theta [rad] (zero for a clamped wing) of the real
    /// motion Re(x e^(i phi)) of a state vector `x` about the equilibrium.
    pub fn displacement(&self, x: &[c64], phi: f64) -> (Vec<f64>, Vec3) {
        let e = c64::new(phi.cos(), phi.sin());
        let re = |i: usize| (x[i] * e).re;
        match self.layout {
            StateLayout::Clamped { modes } => (
                (0..modes).map(|p| self.q0[p] + re(p)).collect(),
                Vec3::zeros(),
            ),
            StateLayout::Free { modes } => {
                let mut q = self.q0.clone();
                for p in 0..modes {
                    q[p] += re(3 + p);
                }
                (q, Vec3::new(re(0), re(1), re(2)))
            }
        }
    }

    /// Number of state variables.
    pub fn states(&self) -> usize {
        self.a.nrows()
    }

    /// Number of elastic modes in the state.
    pub fn modes(&self) -> usize {
        self.stiffness.nrows()
    }

    /// G(s) (generalized forces x states, complex): the generalized aerodynamic force of a motion dX e^(st)
    /// about the steady state per unit amplitude, `s` [1/s] (see the module docs).
    pub fn aerodynamic_matrix(&self, s: c64) -> Mat<c64> {
        let a = &self.aero;
        let (n, nx, nq) = (a.a0.nrows(), a.rx.ncols(), a.fx.nrows());
        let z = (s * self.dt_s).exp();
        let zinv = z.inv();
        let rows = a.ring_row.iter().copied().max().unwrap_or(0) as usize;
        let mut zpow = vec![c64::new(1.0, 0.0)];
        for r in 1..=rows {
            zpow.push(zpow[r - 1] * zinv);
        }
        let mut mat = Mat::<c64>::from_fn(n, n, |i, j| c64::new(a.a0[(i, j)], 0.0));
        for (k, (&r, &te)) in a.ring_row.iter().zip(&a.ring_te).enumerate() {
            let w = zpow[r as usize];
            for i in 0..n {
                mat[(i, te)] += w * a.aw[(i, k)];
            }
        }
        let rhs = Mat::<c64>::from_fn(n, nx, |i, j| c64::new(-a.rx[(i, j)], 0.0));
        let dg = mat.partial_piv_lu().solve(&rhs);
        let c = (c64::new(3.0, 0.0) - zinv * 4.0 + zinv * zinv) / (2.0 * self.dt_s);
        // the loads' circulation operator L (nq x n), applied to dGamma
        let mut l = Mat::<c64>::from_fn(nq, n, |i, u| {
            c64::new(a.sens.gamma[(i, u)], 0.0) + c * a.sens.rate[(i, u)]
        });
        for (k, (&r, &te)) in a.ring_row.iter().zip(&a.ring_te).enumerate() {
            let w = zpow[r as usize];
            for i in 0..nq {
                l[(i, te)] += w * a.sens.wake[(i, k)];
            }
        }
        let mut g = &l * &dg;
        for i in 0..nq {
            for j in 0..nx {
                g[(i, j)] += c64::new(a.fx[(i, j)], 0.0);
            }
        }
        g
    }

    /// A + B G (n x n, complex) for a given G.
    pub fn system_matrix(&self, g: &Mat<c64>) -> Mat<c64> {
        let n = self.states();
        let bc = Mat::<c64>::from_fn(n, self.b.ncols(), |i, j| c64::new(self.b[(i, j)], 0.0));
        let mut out = &bc * g;
        for i in 0..n {
            for j in 0..n {
                out[(i, j)] += c64::new(self.a[(i, j)], 0.0);
            }
        }
        out
    }

    /// The steady aerodynamic stiffness of the elastic coordinates, -dQ_q/dq of G(0) (m x m, real): the
    /// aerodynamic part of the static tangent.
    pub fn steady_aerodynamic_stiffness(&self) -> Mat<f64> {
        let g = self.aerodynamic_matrix(c64::new(0.0, 0.0));
        let m = self.modes();
        let (row, col) = match self.layout {
            StateLayout::Clamped { .. } => (0, 0),
            StateLayout::Free { .. } => (6, 3),
        };
        Mat::from_fn(m, m, |i, j| -g[(row + i, col + j)].re)
    }
}

/// The coordinates of a layout (energy weights: kinetic for rates and speeds, strain for modal coordinates).
fn coordinates(
    layout: StateLayout,
    mass: &Mat<f64>,
    k: &Mat<f64>,
    labels: &[String],
) -> Vec<Coordinate> {
    let mut out = Vec::new();
    let mode = |p: usize| {
        labels
            .get(p)
            .cloned()
            .unwrap_or_else(|| format!("mode {}", p + 1))
    };
    match layout {
        StateLayout::Clamped { modes } => {
            for p in 0..modes {
                out.push(Coordinate {
                    name: mode(p),
                    longitudinal: None,
                    entries: vec![(p, k[(p, p)].abs()), (modes + p, mass[(p, p)].abs())],
                });
            }
        }
        StateLayout::Free { modes } => {
            let w = 3 + modes;
            let rigid = [
                ("speed u", true, 0),
                ("side speed v", false, 1),
                ("heave w", true, 2),
                ("roll", false, 3),
                ("pitch", true, 4),
                ("yaw", false, 5),
            ];
            for (name, longitudinal, r) in rigid {
                let mut entries = vec![(w + r, mass[(r, r)].abs())];
                if r >= 3 {
                    // the attitude angle, weighed lightly: it names a root whose rates vanish (a neutral heading)
                    entries.push((r - 3, 1e-9 * mass[(r, r)].abs()));
                }
                out.push(Coordinate {
                    name: name.into(),
                    longitudinal: Some(longitudinal),
                    entries,
                });
            }
            for p in 0..modes {
                out.push(Coordinate {
                    name: mode(p),
                    longitudinal: None,
                    entries: vec![
                        (3 + p, k[(p, p)].abs()),
                        (w + 6 + p, mass[(6 + p, 6 + p)].abs()),
                    ],
                });
            }
        }
    }
    out
}
