//! The lifting surfaces carried by the structure: the vortex-lattice corners on rigid bars.
//!
//! Each surface either rides on the structure, every panel corner attached through a rigid bar to the nearest
//! of its candidate grids of the reduced-order model (`flight::CouplingPoints`: the grid's translation moves the
//! corner, its rotation turns the bar, so beam bending and twist bend and twist the surface), or rides on the body
//! (rigid). An all-moving surface turns about its hinge line on its bar: its undeformed corners are
//!   x0(delta) = a + R(e, delta) (x0(0) - a),   dx0/dt = delta_dot e x (x0(delta) - a),
//! with e the unit hinge axis from a to b (`aero::geometry::Hinge`). Corner forces (`aero::PanelLoads::
//! corner_force`) go back through the same bars: Q = [sum F, sum x x F, sum (dx/dq)^T F] on w = [V, Omega, qdot],
//! the exact work of the corner forces on the moving lattice. With a symmetry plane y = 0 (a half model of a
//! symmetric wing, e.g. clamped in a wind tunnel), each surface has a mirror image in the lattice that moves as
//! the image of the structure's motion and whose loads do not act on the structure. Frame `b`, SI units.
//!
//! A carried surface may instead ride through a spline map (`SurfaceSpline`, e.g. a deck's SPLINE1/SPLINE4/
//! SPLINE2 of its CAERO1 panel): each corner moves by the rotation-aware form of G on the ROM's recovered grid
//! translations and rotation vectors (G to first order, the arms turned by the grids' rotations:
//! `flight::coupling`), so the loads go back through its Jacobian (G^T at small motion) and the transfer still
//! conserves work. The same builder attaches both kinds.

use crate::aero::geometry::SurfaceSpec;
use crate::aero::lattice::{SurfaceGrid, SurfaceState};
use crate::aero::spline::{RotationTerm, SplineMatrix};
use crate::aeroelastic::AeroelasticError;
use crate::flight::coupling::{CoupledState, nearest_grids};
use crate::flight::{CouplingPoints, PointRide};
use crate::math::{Mat3, UnitQuaternion, Vec3};
use crate::rom::model::ReducedModel;

/// Where a surface rides.
#[derive(Debug, Clone, PartialEq)]
pub enum Carrier {
    /// On the body frame (rigid).
    Body,
    /// On the nearest of these grids (indices into the ROM's grids) through rigid bars.
    Grids(Vec<usize>),
}

/// A spline map of a surface's corners: `g` (`3 n_corners x 6 n_grids`, basic frame = `b`) from the 6
/// displacements and rotations of each of `grids` (indices into the ROM's grids, in `g`'s column order) to the 3
/// displacements of every corner of the surface's corner grid at zero deflection (`SurfaceSpec::grid` order).
#[derive(Debug, Clone)]
pub struct SurfaceSpline {
    /// The grids, the columns of `g` in blocks of 6.
    pub grids: Vec<usize>,
    /// The map.
    pub g: SplineMatrix,
}

/// One lifting surface and where it rides.
#[derive(Debug, Clone)]
pub struct CarriedSurface {
    /// Geometry (corners at zero deflection, hinge).
    pub spec: SurfaceSpec,
    /// Where it rides.
    pub carrier: Carrier,
    /// With [`Carrier::Grids`]: the corners ride through this spline instead of rigid bars (the corner's
    /// reported carrier, `CouplingPoints::grid_of`, is then its nearest spline grid).
    pub spline: Option<SurfaceSpline>,
}

/// The lattice at one instant, with what the loads need to go back to the structure.
#[derive(Debug, Clone)]
pub struct LatticeState {
    /// Corner positions and velocities relative to `b` of every lattice surface (the real ones, then their
    /// images with a symmetry plane).
    pub surfaces: SurfaceState,
    /// The carried corners (positions and Jacobians), for the generalized force.
    pub coupled: CoupledState,
}

/// All surfaces of an aircraft or wing, attached to its reduced-order model.
#[derive(Debug, Clone)]
pub struct AeroSurfaces {
    surfaces: Vec<CarriedSurface>,
    /// Corner grids at zero deflection (`b`, undeformed), one per surface.
    rest: Vec<SurfaceGrid>,
    /// Per surface, the range of its corners among the coupling points (`None` for a rigid surface).
    carried: Vec<Option<std::ops::Range<usize>>>,
    points: CouplingPoints,
    m: usize,
    symmetry_plane: bool,
}

fn mirror(v: &Vec3) -> Vec3 {
    Vec3::new(v.x, -v.y, v.z)
}

impl AeroSurfaces {
    /// Attach `surfaces` to `rom`; `symmetry_plane` adds the mirror image in y = 0 of every surface to the lattice.
    pub fn new(
        rom: &ReducedModel,
        surfaces: Vec<CarriedSurface>,
        symmetry_plane: bool,
    ) -> Result<Self, AeroelasticError> {
        if surfaces.is_empty() {
            return Err(AeroelasticError::Input("no lifting surface".into()));
        }
        let rest: Vec<SurfaceGrid> = surfaces.iter().map(|s| s.spec.grid(0.0)).collect();
        let mut pts = Vec::new();
        let mut rides = Vec::new();
        let mut carried = Vec::with_capacity(surfaces.len());
        for (s, g) in surfaces.iter().zip(&rest) {
            match &s.carrier {
                Carrier::Body => carried.push(None),
                Carrier::Grids(cand) => {
                    if cand.is_empty() {
                        return Err(AeroelasticError::Input(format!(
                            "surface {}: an empty grid list to ride on",
                            s.spec.name
                        )));
                    }
                    let coupling = |source| AeroelasticError::Coupling {
                        what: format!("surface {}", s.spec.name),
                        source,
                    };
                    match &s.spline {
                        None => {
                            let chosen = nearest_grids(rom, &g.corners, cand).map_err(coupling)?;
                            rides.extend(chosen.into_iter().map(PointRide::Bar));
                        }
                        Some(sp) => {
                            let nearest =
                                nearest_grids(rom, &g.corners, &sp.grids).map_err(coupling)?;
                            rides.extend(spline_rides(&s.spec.name, sp, nearest, g.corners.len())?);
                        }
                    }
                    carried.push(Some(pts.len()..pts.len() + g.corners.len()));
                    pts.extend_from_slice(&g.corners);
                }
            }
        }
        let points = CouplingPoints::attach_rides(rom, &pts, &rides).map_err(|source| {
            AeroelasticError::Coupling {
                what: "the lattice".into(),
                source,
            }
        })?;
        Ok(Self {
            surfaces,
            rest,
            carried,
            points,
            m: rom.m(),
            symmetry_plane,
        })
    }

    /// The surfaces, in lattice order.
    pub fn surfaces(&self) -> &[CarriedSurface] {
        &self.surfaces
    }

    /// Number of real surfaces (the lattice has twice as many with a symmetry plane).
    pub fn len(&self) -> usize {
        self.surfaces.len()
    }

    /// True without surfaces (never built by [`AeroSurfaces::new`]).
    pub fn is_empty(&self) -> bool {
        self.surfaces.is_empty()
    }

    /// True when the lattice holds mirror images in y = 0.
    pub fn symmetry_plane(&self) -> bool {
        self.symmetry_plane
    }

    /// The coupling points of the carried corners.
    pub fn points(&self) -> &CouplingPoints {
        &self.points
    }

    /// Index of the surface called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.surfaces.iter().position(|s| s.spec.name == name)
    }

    /// Undeformed corners and their velocities of surface `k` at hinge deflection `delta` [rad] turning at
    /// `rate` [rad/s] (no hinge: the rest corners at rest).
    fn hinged(&self, k: usize, delta: f64, rate: f64) -> (Vec<Vec3>, Vec<Vec3>) {
        hinged_corners(&self.surfaces[k].spec, &self.rest[k].corners, delta, rate)
    }

    /// The lattice at modal state (q, qdot) with hinge deflections `delta` [rad] and rates `delta_rate`
    /// [rad/s], one per surface (ignored without a hinge).
    pub fn state(
        &self,
        q: &[f64],
        qdot: &[f64],
        delta: &[f64],
        delta_rate: &[f64],
    ) -> LatticeState {
        let n = self.points.len();
        let mut x0 = Vec::with_capacity(n);
        let mut x0_rate = Vec::with_capacity(n);
        let mut rigid: Vec<Option<(Vec<Vec3>, Vec<Vec3>)>> = Vec::with_capacity(self.len());
        for k in 0..self.len() {
            let d = delta.get(k).copied().unwrap_or(0.0);
            let r = delta_rate.get(k).copied().unwrap_or(0.0);
            let (x, v) = self.hinged(k, d, r);
            if self.carried[k].is_some() {
                x0.extend(x);
                x0_rate.extend(v);
                rigid.push(None);
            } else {
                rigid.push(Some((x, v)));
            }
        }
        let coupled = self.points.state_moving(q, qdot, &x0, &x0_rate);
        let mut grids = Vec::with_capacity(if self.symmetry_plane { 2 } else { 1 } * self.len());
        for (k, r) in rigid.into_iter().enumerate() {
            let rest = &self.rest[k];
            let (corners, velocities) = match (r, &self.carried[k]) {
                (Some((x, v)), _) => (x, v),
                (None, Some(range)) => (
                    coupled.position[range.clone()].to_vec(),
                    coupled.elastic_velocity[range.clone()].to_vec(),
                ),
                (None, None) => unreachable!("a surface is either carried or rigid"),
            };
            grids.push(SurfaceGrid {
                n_chord: rest.n_chord,
                n_span: rest.n_span,
                corners,
                velocities,
            });
        }
        if self.symmetry_plane {
            let images: Vec<SurfaceGrid> = grids.iter().map(image).collect();
            grids.extend(images);
        }
        LatticeState {
            surfaces: SurfaceState { surfaces: grids },
            coupled,
        }
    }

    /// Generalized force [N, N m, modal] on w = [V, Omega, qdot] of the lattice corner forces `corner_force`
    /// (global corner order of the lattice; image corners ignored) in lattice state `s`.
    pub fn generalized_force(&self, s: &LatticeState, corner_force: &[Vec3]) -> Vec<f64> {
        let mut carried = vec![Vec3::zeros(); self.points.len()];
        let mut out = vec![0.0; 6 + self.m];
        let mut at = 0;
        for (k, g) in s.surfaces.surfaces.iter().take(self.len()).enumerate() {
            let nc = g.corners.len();
            let f = &corner_force[at..at + nc];
            match &self.carried[k] {
                Some(range) => carried[range.clone()].copy_from_slice(f),
                None => {
                    for (x, fk) in g.corners.iter().zip(f) {
                        let mo = x.cross(fk);
                        for i in 0..3 {
                            out[i] += fk[i];
                            out[3 + i] += mo[i];
                        }
                    }
                }
            }
            at += nc;
        }
        let gf = self.points.generalized_force(&s.coupled, &carried);
        for (o, v) in out.iter_mut().zip(gf) {
            *o += v;
        }
        out
    }

    /// Number of lattice corners of the real surfaces (the first ones in the global corner order).
    pub fn real_corners(&self) -> usize {
        self.rest.iter().map(|g| g.corners.len()).sum()
    }
}

/// The spline rides of a surface's `corners` corners from its map `sp`, each reporting its `nearest` grid; the
/// map's shape is checked against the corners and grids (the error names the surface `name`).
fn spline_rides(
    name: &str,
    sp: &SurfaceSpline,
    nearest: Vec<usize>,
    corners: usize,
) -> Result<Vec<PointRide>, AeroelasticError> {
    let (rows, cols) = sp.g.g.shape();
    if rows != 3 * corners || cols != 6 * sp.grids.len() {
        return Err(AeroelasticError::Input(format!(
            "surface {name}: a {rows} x {cols} spline map for {corners} corners and {} grids (needs {} x {})",
            sp.grids.len(),
            3 * corners,
            6 * sp.grids.len()
        )));
    }
    let terms_fit = sp.g.rotations.len() == corners
        && sp
            .g
            .rotations
            .iter()
            .flatten()
            .all(|t| t.grid < sp.grids.len());
    if !terms_fit {
        return Err(AeroelasticError::Input(format!(
            "surface {name}: the spline's rotation terms do not match its {corners} corners and {} grids",
            sp.grids.len()
        )));
    }
    Ok(nearest
        .into_iter()
        .enumerate()
        .map(|(c, near)| PointRide::Spline {
            nearest: near,
            translation: sp
                .grids
                .iter()
                .enumerate()
                .map(|(j, &grid)| (grid, Mat3::from_fn(|a, b| sp.g.g[(3 * c + a, 6 * j + b)])))
                .filter(|(_, b)| b.iter().any(|&w| w != 0.0))
                .collect(),
            rotation: sp.g.rotations[c]
                .iter()
                .map(|t| RotationTerm {
                    grid: sp.grids[t.grid],
                    ..*t
                })
                .collect(),
        })
        .collect())
}

/// Undeformed corners `rest` [m, `b`; chordwise rows of `rest.len() / (panels_chord + 1)` corners] of the
/// surface `spec` turned about its hinge line by `delta` [rad] at `rate` [rad/s], with their velocities [m/s]
/// (no hinge, or at rest with zero deflection: `rest` at rest). The rows from the hinge's `first_row` aft turn
/// (all of them for an all-moving surface): x0(delta) = a + R(e, delta) (x0(0) - a),
/// dx0/dt = rate e x (x0(delta) - a); the rows ahead of a flap's hinge stay.
pub fn hinged_corners(
    spec: &SurfaceSpec,
    rest: &[Vec3],
    delta: f64,
    rate: f64,
) -> (Vec<Vec3>, Vec<Vec3>) {
    match &spec.hinge {
        Some(h) if delta != 0.0 || rate != 0.0 => {
            let axis = nalgebra::Unit::new_normalize(h.b - h.a);
            let rot = UnitQuaternion::from_axis_angle(&axis, delta);
            let first = h.first_row * (rest.len() / (spec.panels_chord + 1));
            let mut x = rest.to_vec();
            let mut v = vec![Vec3::zeros(); rest.len()];
            for (p, w) in x[first..].iter_mut().zip(&mut v[first..]) {
                *p = h.a + rot * (*p - h.a);
                *w = axis.cross(&(*p - h.a)) * rate;
            }
            (x, v)
        }
        _ => (rest.to_vec(), vec![Vec3::zeros(); rest.len()]),
    }
}

/// The mirror image in y = 0 of a corner grid, its columns reversed so that its normals still point up.
pub fn image(g: &SurfaceGrid) -> SurfaceGrid {
    let w = g.n_span + 1;
    let mut corners = Vec::with_capacity(g.corners.len());
    let mut velocities = Vec::with_capacity(g.corners.len());
    for i in 0..=g.n_chord {
        for j in (0..w).rev() {
            corners.push(mirror(&g.corners[i * w + j]));
            velocities.push(mirror(&g.velocities[i * w + j]));
        }
    }
    SurfaceGrid {
        n_chord: g.n_chord,
        n_span: g.n_span,
        corners,
        velocities,
    }
}
