//! The clamped wing linearized about its static aeroelastic equilibrium q_0 (the large-deflection solve):
//!   M ddq + C dq' + K_T dq = G(s) dq,
//! with M the reduced-order model's mass matrix at q_0, C the modal damping, K_T the tangent of its elastic and
//! gravity forces at q_0 (the geometric stiffness of the deformed equilibrium: load-dependent stiffness), and G(s)
//! the generalized aerodynamic force per unit modal amplitude of a motion dq e^(st) about q_0.
//!
//! G(s) is the exact transfer of the lattice's time step (`aero::frozen`: wake frozen, discrete in time with the
//! step dt that `fly` takes): with z = e^(s dt),
//!   (A_0 + sum_r z^-r A_W,r P) dGamma = -(R_q + s R_qdot) dq,
//!   G(s) dq = (F_Gamma + c(z) F_rate) dGamma + F_W (z^-r P dGamma) + (F_q + s F_qdot) dq,
//! where P picks the trailing-edge circulations that wake row r carries, c(z) = (3 - 4/z + 1/z^2) / (2 dt) is the
//! second-order backward difference of the circulation rate the lattice uses, R_x and F_x the changes of the
//! boundary condition and of the generalized force (inviscid plus the viscous strip drag) with the modal
//! coordinates and rates at fixed circulations (central differences), and F_Gamma, F_rate, F_W the analytic
//! derivatives of the generalized force with respect to the circulations (the viscous drag's dependence on the
//! sections' lift is left out there: it is second order in the lift change). Frames: body `b` (= `g` for a clamped
//! wing); SI units, modal coordinates of the mass-normalized modes.

use crate::aero::UvlmSolver;
use crate::aero::frozen::LoadSensitivities;
use crate::aero::lattice::Lattice;
use crate::aeroelastic::AeroelasticError;
use crate::aeroelastic::air::{AircraftAir, BodyMotion};
use crate::aeroelastic::model::Aircraft;
use crate::aeroelastic::steady::SteadyPoint;
use crate::math::Vec3;
use faer::linalg::solvers::Solve;
use faer::{Mat, c64};

/// The clamped wing linearized about an equilibrium (see the module docs).
pub struct LinearizedWing {
    /// Stream speed [m/s].
    pub speed_m_s: f64,
    /// Dynamic pressure [Pa].
    pub dynamic_pressure_pa: f64,
    /// The lattice's time step [s] (the discrete wake's row spacing over U).
    pub dt_s: f64,
    /// The equilibrium's modal coordinates.
    pub q0: Vec<f64>,
    /// Mass matrix M (m x m) at q_0.
    pub mass: Mat<f64>,
    /// Damping matrix C (m x m).
    pub damping: Mat<f64>,
    /// Structural tangent stiffness K_T (m x m) at q_0 (elastic and gravity forces).
    pub stiffness: Mat<f64>,
    aero: AeroOperator,
}

/// The lattice part of G(s).
struct AeroOperator {
    a0: Mat<f64>,
    aw: Mat<f64>,
    ring_row: Vec<i32>,
    ring_te: Vec<usize>,
    /// R_q and R_qdot (panels x m each).
    rq: Mat<f64>,
    rqd: Mat<f64>,
    /// F_q and F_qdot (m x m each).
    fq: Mat<f64>,
    fqd: Mat<f64>,
    sens: LoadSensitivities,
}

impl LinearizedWing {
    /// Linearize the clamped wing `ac` about the equilibrium `point` that `solver` was left at (its steady
    /// solution, wake laid for time step `dt` [s]) in the tunnel stream `wind_g` [m/s].
    pub fn new(
        ac: &Aircraft<'_>,
        solver: &UvlmSolver,
        point: &SteadyPoint,
        wind_g: Vec3,
        dt: f64,
    ) -> Result<Self, AeroelasticError> {
        if !ac.body.clamped {
            return Err(AeroelasticError::Input(
                "the linearized wing is for a clamped wing (set the body clamped)".into(),
            ));
        }
        let m = ac.modes();
        let frozen = solver.frozen();
        let state = &point.state;
        let motion = BodyMotion::of(state);
        let air = AircraftAir {
            before: motion,
            after: motion,
            wind_g,
            gusts: &[],
        };
        let q0 = state.q.clone();
        let zero = vec![0.0; m];
        let defl = &point.deflection;
        let speed = wind_g.norm();
        let chord = crate::aeroelastic::steady::largest_chord(ac).max(1e-6);
        // difference steps: a small fraction of each mode's fitted range; rates in proportion (the loads are
        // linear in the surface velocities but for the viscous drag)
        let h: Vec<f64> = (0..m)
            .map(|p| {
                1e-5 * ac
                    .rom
                    .fit
                    .q_scale
                    .get(p)
                    .copied()
                    .filter(|v| *v > 0.0)
                    .unwrap_or(1.0)
            })
            .collect();
        let hd: Vec<f64> = h.iter().map(|v| v * speed / chord).collect();
        let n = frozen.len();
        let gamma0 = frozen.gamma().to_vec();
        let zeros_n = vec![0.0; n];
        // residual and modal force at a moved state
        let at = |q: &[f64], qd: &[f64]| -> Result<(Vec<f64>, Vec<f64>), AeroelasticError> {
            let ls = ac.surfaces.state(q, qd, defl, &[]);
            let r = frozen.residual(&ls.surfaces, &air)?;
            let panel = frozen.loads(&ls.surfaces, &gamma0, &zeros_n, None, &air)?;
            let lat = Lattice::new(&ls.surfaces)?;
            let loads = ac.aero_loads(&lat, &ls, panel, &air, state.t_s);
            Ok((r, loads.generalized[6..6 + m].to_vec()))
        };
        let mut rq = Mat::<f64>::zeros(n, m);
        let mut rqd = Mat::<f64>::zeros(n, m);
        let mut fq = Mat::<f64>::zeros(m, m);
        let mut fqd = Mat::<f64>::zeros(m, m);
        for j in 0..m {
            for (rate, step) in [(false, h[j]), (true, hd[j])] {
                let shifted = |sign: f64| {
                    let (mut q, mut qd) = (q0.clone(), zero.clone());
                    if rate {
                        qd[j] += sign * step;
                    } else {
                        q[j] += sign * step;
                    }
                    at(&q, &qd)
                };
                let (rp, fp) = shifted(1.0)?;
                let (rm, fm) = shifted(-1.0)?;
                let (r_out, f_out) = if rate {
                    (&mut rqd, &mut fqd)
                } else {
                    (&mut rq, &mut fq)
                };
                for i in 0..n {
                    r_out[(i, j)] = (rp[i] - rm[i]) / (2.0 * step);
                }
                for i in 0..m {
                    f_out[(i, j)] = (fp[i] - fm[i]) / (2.0 * step);
                }
            }
        }
        // the generalized force's derivative by the corner forces (linear in them), then by the circulations
        let ls0 = ac.surfaces.state(&q0, &zero, defl, &[]);
        let corners: usize = ls0.surfaces.surfaces.iter().map(|g| g.corners.len()).sum();
        let real = ac.surfaces.real_corners();
        let mut corner_weights = vec![vec![Vec3::zeros(); corners]; m];
        let mut unit = vec![Vec3::zeros(); corners];
        for c in 0..real {
            for d in 0..3 {
                unit[c][d] = 1.0;
                let g = ac.surfaces.generalized_force(&ls0, &unit);
                for i in 0..m {
                    corner_weights[i][c][d] = g[6 + i];
                }
                unit[c][d] = 0.0;
            }
        }
        let weights = frozen.vertex_weights(&corner_weights);
        let sens = frozen.load_sensitivities(&weights, &air);
        let rings = frozen.wake_rings();
        let (mass, damping, stiffness) = structure(ac, point, &h)?;
        Ok(Self {
            speed_m_s: speed,
            dynamic_pressure_pa: 0.5 * ac.air.density_kg_m3 * speed * speed,
            dt_s: dt,
            q0,
            mass,
            damping,
            stiffness,
            aero: AeroOperator {
                a0: frozen.bound_influence(),
                aw: frozen.wake_influence(),
                ring_row: rings.iter().map(|r| r.row as i32).collect(),
                ring_te: rings.iter().map(|r| r.te_unknown).collect(),
                rq,
                rqd,
                fq,
                fqd,
                sens,
            },
        })
    }

    /// Number of modes.
    pub fn modes(&self) -> usize {
        self.q0.len()
    }

    /// G(s) (m x m, complex): the generalized aerodynamic force of a modal motion dq e^(st) about the equilibrium
    /// per unit amplitude, `s` [1/s] (see the module docs).
    pub fn aerodynamic_matrix(&self, s: c64) -> Mat<c64> {
        let a = &self.aero;
        let (n, m) = (a.a0.nrows(), self.modes());
        let z = (s * self.dt_s).exp();
        let zinv = z.inv();
        let mut zpow = vec![c64::new(1.0, 0.0)];
        let rows = a.ring_row.iter().copied().max().unwrap_or(0) as usize;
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
        let rhs = Mat::<c64>::from_fn(n, m, |i, j| {
            -(c64::new(a.rq[(i, j)], 0.0) + s * a.rqd[(i, j)])
        });
        let dg = mat.partial_piv_lu().solve(&rhs);
        let c = (c64::new(3.0, 0.0) - zinv * 4.0 + zinv * zinv) / (2.0 * self.dt_s);
        let mut g =
            Mat::<c64>::from_fn(m, m, |i, j| c64::new(a.fq[(i, j)], 0.0) + s * a.fqd[(i, j)]);
        for j in 0..m {
            for i in 0..m {
                let mut acc = c64::new(0.0, 0.0);
                for u in 0..n {
                    acc += (c64::new(a.sens.gamma[(i, u)], 0.0) + c * a.sens.rate[(i, u)])
                        * dg[(u, j)];
                }
                for (k, (&r, &te)) in a.ring_row.iter().zip(&a.ring_te).enumerate() {
                    acc += zpow[r as usize] * dg[(te, j)] * a.sens.wake[(i, k)];
                }
                g[(i, j)] += acc;
            }
        }
        g
    }

    /// The steady aerodynamic stiffness -G(0) (m x m, real): the aerodynamic part of the static tangent.
    pub fn steady_aerodynamic_stiffness(&self) -> Mat<f64> {
        let g = self.aerodynamic_matrix(c64::new(0.0, 0.0));
        Mat::from_fn(self.modes(), self.modes(), |i, j| -g[(i, j)].re)
    }
}

/// M, C and K_T (m x m each).
type Structure = (Mat<f64>, Mat<f64>, Mat<f64>);

/// M, C and K_T of the clamped wing at the equilibrium `point` (differences of the unbalanced force, steps `h`).
fn structure(
    ac: &Aircraft<'_>,
    point: &SteadyPoint,
    h: &[f64],
) -> Result<Structure, AeroelasticError> {
    let m = ac.modes();
    let mut s = point.state.clone();
    s.qdot = vec![0.0; m];
    let force = |s: &crate::flight::FlightState| -> Result<(Vec<f64>, Mat<f64>), AeroelasticError> {
        let (f, mass) = ac.body.unbalanced_force(s, &[])?;
        let d = ac.damping_force(&s.qdot);
        Ok((f.iter().zip(&d).map(|(a, b)| a + b).collect(), mass))
    };
    let (_, mass_all) = force(&s)?;
    let mass = Mat::from_fn(m, m, |i, j| mass_all[(6 + i, 6 + j)]);
    let mut k = Mat::<f64>::zeros(m, m);
    let mut c = Mat::<f64>::zeros(m, m);
    for j in 0..m {
        for (rate, step) in [(false, h[j]), (true, h[j] * 1e2)] {
            let mut sp = s.clone();
            let mut sm = s.clone();
            if rate {
                sp.qdot[j] += step;
                sm.qdot[j] -= step;
            } else {
                sp.q[j] += step;
                sm.q[j] -= step;
            }
            let (fp, _) = force(&sp)?;
            let (fm, _) = force(&sm)?;
            let out = if rate { &mut c } else { &mut k };
            for i in 0..m {
                out[(i, j)] = -(fp[6 + i] - fm[6 + i]) / (2.0 * step);
            }
        }
    }
    Ok((mass, c, k))
}
