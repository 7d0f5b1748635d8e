//! The vortex-lattice solver's settings: air density, wake model and truncation, core radii, the shed vortex's
//! position, the far-field opening angle and the circulation solve's tolerance (SI units).

/// How wake points move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WakeModel {
    /// With the undisturbed air (free stream and gusts): a flat, prescribed wake.
    Prescribed,
    /// With the local velocity, including the velocity every vortex induces (roll-up).
    Free,
}

/// Solver settings.
#[derive(Debug, Clone)]
pub struct SolverSettings {
    /// Air density [kg/m^3].
    pub density_kg_m3: f64,
    /// Wake convection model.
    pub wake: WakeModel,
    /// Ring rows kept per surface; older rows are dropped (wake truncation).
    pub max_wake_rows: usize,
    /// Core radius [m] of the bound segments (and, unless `wake_on_surface_core_radius_m` is set, of the wake's)
    /// at the collocation points and the bound segments' midpoints. It must exceed the rounding
    /// noise of coincident segments (surfaces sharing an edge, e.g. two half wings meeting at the centreline:
    /// a point within d of a segment sees v ~ Gamma d / (2 pi rc^2), which for d ~ 1e-17 m and rc = 1e-9 m is
    /// as large as the real velocities and breaks the mirror symmetry) and stay far below the panel size
    /// (relative error (rc / distance)^2, 1e-6 at 1 mm).
    pub bound_core_radius_m: f64,
    /// Core radius [m] for velocities at wake points in a free wake (smooths the roll-up).
    pub wake_core_radius_m: f64,
    /// Core radius [m] of the wake's vortex lines (every wake segment, including the sides and rear of the
    /// first, tied row) at the surfaces' collocation points and load points. With the bound core, a surface
    /// that meets another's wake sheet (a tail in the wing's wake) sees each discrete line as a singular vortex:
    /// its loads then jump as it passes a line, and a coupled iteration can stall. A core of a fraction of the
    /// wake's line spacing smooths that while changing the velocity a line induces at distance d by only
    /// (rc / d)^2. None (the default): the bound core (sharp lines). See [`Self::wake_on_surface_core`].
    pub wake_on_surface_core_radius_m: Option<f64>,
    /// Fraction of its step's travel by which the newest wake row moves in its first step. The default 0 keeps
    /// the newest shed vortex on the trailing-edge ring's rear segment, a quarter panel behind the trailing edge:
    /// for wake rows as long as the panels (U dt = panel chord) that is the 0.2-0.3 U dt of Katz & Plotkin
    /// (2001, sec. 13.8), and it brings the 2-D indicial and harmonic responses within 1-2 % of Wagner and
    /// Theodorsen (tests/aero_unsteady.rs); 0.25 or 1 shed it further aft and lead those responses by 5-17 %.
    pub shed_fraction: f64,
    /// Far-field opening angle theta (see `far_field`): a block of wake rings, or of bound rings seen from the
    /// loads' segment midpoints and from a free wake, acts as one doublet on points farther than its radius /
    /// theta. 0 sums every segment exactly. The influence matrix is always exact.
    pub far_field_theta: f64,
    /// Relative residual (2-norm) to which the circulations are solved on a moved geometry (GMRES preconditioned
    /// with an older factorization). The circulation error is up to the condition number of the influence matrix
    /// (1e3-1e4) times this: 1e-11 serves time marching; Newton's finite differences on steady solutions need
    /// about 1e-13.
    pub solve_tolerance: f64,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            density_kg_m3: 1.225,
            wake: WakeModel::Prescribed,
            max_wake_rows: 200,
            bound_core_radius_m: 1e-6,
            wake_core_radius_m: 1e-3,
            wake_on_surface_core_radius_m: None,
            shed_fraction: 0.0,
            far_field_theta: 0.25,
            solve_tolerance: 1e-11,
        }
    }
}

impl SolverSettings {
    /// The core radius [m] of the wake's lines at the surfaces' points: `wake_on_surface_core_radius_m`, or the
    /// bound core when that is not set.
    pub fn wake_on_surface_core(&self) -> f64 {
        self.wake_on_surface_core_radius_m
            .unwrap_or(self.bound_core_radius_m)
    }
}
