//! Panel grids and the vortex-ring lattice laid on them.
//!
//! Input: for each surface, the panel corners (and their velocities) as a row-major grid of
//! (n_chord + 1) x (n_span + 1) points, row 0 at the leading edge, row n_chord at the trailing edge, the column index
//! running spanwise. Output: vortex rings whose leading segment lies on the panel's quarter-chord line (the last row
//! ends a quarter panel behind the trailing edge), collocation points at the panel's three-quarter chord, unit
//! normals n = d1 x d2 / |d1 x d2| (d1, d2 the panel diagonals), so that n is "up" for a grid whose rows run aft
//! and columns run to the right. A positive ring circulation induces -n inside the ring and, in a flow along the
//! rows, lifts along +n (Katz & Plotkin 2001, sec. 12.3). Frame: whatever frame the caller gives (the solver
//! frame); metres and m/s.

use crate::aero::AeroError;
use crate::math::Vec3;

/// Panel corners of one lifting surface and their velocities, row-major `(n_chord + 1) x (n_span + 1)`.
#[derive(Debug, Clone)]
pub struct SurfaceGrid {
    /// Chordwise panel count.
    pub n_chord: usize,
    /// Spanwise panel count.
    pub n_span: usize,
    /// Corner positions [m] in the solver frame; index `i * (n_span + 1) + j`, i chordwise (0 at the LE).
    pub corners: Vec<Vec3>,
    /// Corner velocities [m/s] relative to the solver frame (zero for a rigid surface fixed in that frame).
    pub velocities: Vec<Vec3>,
}

impl SurfaceGrid {
    /// A grid at rest.
    pub fn at_rest(n_chord: usize, n_span: usize, corners: Vec<Vec3>) -> Self {
        let velocities = vec![Vec3::zeros(); corners.len()];
        Self {
            n_chord,
            n_span,
            corners,
            velocities,
        }
    }
    fn corner(&self, i: usize, j: usize) -> Vec3 {
        self.corners[i * (self.n_span + 1) + j]
    }
    fn velocity(&self, i: usize, j: usize) -> Vec3 {
        self.velocities[i * (self.n_span + 1) + j]
    }
}

/// The state of every surface at one instant: what the flight simulator hands the solver each step.
#[derive(Debug, Clone)]
pub struct SurfaceState {
    /// One grid per surface, in the solver's surface order.
    pub surfaces: Vec<SurfaceGrid>,
}

/// Vortex-ring geometry of one surface (derived from a [`SurfaceGrid`]).
#[derive(Debug, Clone)]
pub struct SurfaceLattice {
    /// Chordwise ring count.
    pub n_chord: usize,
    /// Spanwise ring count.
    pub n_span: usize,
    /// Ring vertices [m], `(n_chord + 1) x (n_span + 1)`, row-major.
    pub vertices: Vec<Vec3>,
    /// Ring-vertex velocities [m/s].
    pub vertex_velocities: Vec<Vec3>,
    /// Collocation points [m] (three-quarter chord), `n_chord x n_span`.
    pub collocation: Vec<Vec3>,
    /// Velocity [m/s] of the surface at each collocation point.
    pub collocation_velocities: Vec<Vec3>,
    /// Unit panel normals.
    pub normals: Vec<Vec3>,
    /// Vector area [m^2] of each ring (area times its normal).
    pub ring_areas: Vec<Vec3>,
    /// Panel centroids [m] (mean of the four corners).
    pub centroids: Vec<Vec3>,
    /// Panel areas [m^2].
    pub panel_areas: Vec<f64>,
    /// Panel corners [m] (copy of the input grid, for output and strip data).
    pub corners: Vec<Vec3>,
}

impl SurfaceLattice {
    /// Build the ring lattice of one surface. Fails on a grid of the wrong size or with non-finite values.
    pub fn from_grid(index: usize, g: &SurfaceGrid) -> Result<Self, AeroError> {
        let (nc, ns) = (g.n_chord, g.n_span);
        let npts = (nc + 1) * (ns + 1);
        if nc == 0 || ns == 0 {
            return Err(AeroError::State(format!(
                "surface {index}: needs at least one panel each way"
            )));
        }
        if g.corners.len() != npts || g.velocities.len() != npts {
            return Err(AeroError::State(format!(
                "surface {index}: expected {npts} corners and velocities for {nc} x {ns} panels, got {} and {}",
                g.corners.len(),
                g.velocities.len()
            )));
        }
        if g.corners
            .iter()
            .chain(&g.velocities)
            .any(|p| !p.iter().all(|c| c.is_finite()))
        {
            return Err(AeroError::State(format!(
                "surface {index}: non-finite corner position or velocity"
            )));
        }
        // ring row i sits a quarter panel aft of panel row i; the last row a quarter panel behind the TE
        let quarter = |i: usize, j: usize, f: &dyn Fn(usize, usize) -> Vec3| -> Vec3 {
            if i < nc {
                f(i, j) + 0.25 * (f(i + 1, j) - f(i, j))
            } else {
                f(nc, j) + 0.25 * (f(nc, j) - f(nc - 1, j))
            }
        };
        let pos = |i, j| g.corner(i, j);
        let vel = |i, j| g.velocity(i, j);
        let mut vertices = Vec::with_capacity(npts);
        let mut vertex_velocities = Vec::with_capacity(npts);
        for i in 0..=nc {
            for j in 0..=ns {
                vertices.push(quarter(i, j, &pos));
                vertex_velocities.push(quarter(i, j, &vel));
            }
        }
        let n = nc * ns;
        let mut lat = SurfaceLattice {
            n_chord: nc,
            n_span: ns,
            vertices,
            vertex_velocities,
            collocation: Vec::with_capacity(n),
            collocation_velocities: Vec::with_capacity(n),
            normals: Vec::with_capacity(n),
            ring_areas: Vec::with_capacity(n),
            centroids: Vec::with_capacity(n),
            panel_areas: Vec::with_capacity(n),
            corners: g.corners.clone(),
        };
        let w = ns + 1;
        for i in 0..nc {
            for j in 0..ns {
                let three_q = |f: &dyn Fn(usize, usize) -> Vec3| {
                    let lead = 0.5 * (f(i, j) + f(i, j + 1));
                    let trail = 0.5 * (f(i + 1, j) + f(i + 1, j + 1));
                    lead + 0.75 * (trail - lead)
                };
                lat.collocation.push(three_q(&pos));
                lat.collocation_velocities.push(three_q(&vel));
                let d = (pos(i + 1, j + 1) - pos(i, j)).cross(&(pos(i, j + 1) - pos(i + 1, j)));
                let area = 0.5 * d.norm();
                if area <= 0.0 || !area.is_finite() {
                    return Err(AeroError::State(format!(
                        "surface {index}: panel ({i}, {j}) has zero area"
                    )));
                }
                lat.normals.push(d / d.norm());
                lat.panel_areas.push(area);
                lat.centroids
                    .push(0.25 * (pos(i, j) + pos(i, j + 1) + pos(i + 1, j) + pos(i + 1, j + 1)));
                let v = &lat.vertices;
                let dr = (v[(i + 1) * w + j + 1] - v[i * w + j])
                    .cross(&(v[i * w + j + 1] - v[(i + 1) * w + j]));
                lat.ring_areas.push(0.5 * dr);
            }
        }
        Ok(lat)
    }

    /// Number of panels (rings).
    pub fn len(&self) -> usize {
        self.n_chord * self.n_span
    }
    /// True for a surface without panels (never built by [`SurfaceLattice::from_grid`]).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Trailing-edge ring vertices (the last vertex row), `n_span + 1` points.
    pub fn trailing_vertices(&self) -> &[Vec3] {
        &self.vertices[self.n_chord * (self.n_span + 1)..]
    }
    /// Velocities of the trailing-edge ring vertices.
    pub fn trailing_vertex_velocities(&self) -> &[Vec3] {
        &self.vertex_velocities[self.n_chord * (self.n_span + 1)..]
    }
}

/// All surfaces' lattices, with a global panel numbering (surface by surface, row-major inside).
#[derive(Debug, Clone)]
pub struct Lattice {
    /// The surfaces in order.
    pub surfaces: Vec<SurfaceLattice>,
    /// Global index of each surface's first panel.
    pub offsets: Vec<usize>,
}

impl Lattice {
    /// Build the lattice of every surface of `state`.
    pub fn new(state: &SurfaceState) -> Result<Self, AeroError> {
        let surfaces: Vec<SurfaceLattice> = state
            .surfaces
            .iter()
            .enumerate()
            .map(|(k, g)| SurfaceLattice::from_grid(k, g))
            .collect::<Result<_, _>>()?;
        let mut offsets = Vec::with_capacity(surfaces.len());
        let mut acc = 0;
        for s in &surfaces {
            offsets.push(acc);
            acc += s.len();
        }
        Ok(Self { surfaces, offsets })
    }
    /// Total number of panels.
    pub fn len(&self) -> usize {
        self.surfaces.iter().map(|s| s.len()).sum()
    }
    /// True without panels.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// All collocation points, in global panel order.
    pub fn collocation(&self) -> Vec<Vec3> {
        self.surfaces
            .iter()
            .flat_map(|s| s.collocation.iter().copied())
            .collect()
    }
    /// All unit normals, in global panel order.
    pub fn normals(&self) -> Vec<Vec3> {
        self.surfaces
            .iter()
            .flat_map(|s| s.normals.iter().copied())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn flat(nc: usize, ns: usize) -> SurfaceGrid {
        let mut c = Vec::new();
        for i in 0..=nc {
            for j in 0..=ns {
                c.push(Vec3::new(
                    i as f64 / nc as f64,
                    2.0 * j as f64 / ns as f64,
                    0.0,
                ));
            }
        }
        SurfaceGrid::at_rest(nc, ns, c)
    }

    #[test]
    fn rings_quarter_chord_and_collocation_three_quarter() {
        let l = SurfaceLattice::from_grid(0, &flat(4, 2)).unwrap();
        assert_relative_eq!(l.vertices[0].x, 0.0625, epsilon = 1e-15);
        assert_relative_eq!(l.trailing_vertices()[0].x, 1.0625, epsilon = 1e-15);
        assert_relative_eq!(
            l.collocation[0],
            Vec3::new(0.1875, 0.5, 0.0),
            epsilon = 1e-15
        );
        assert_relative_eq!(l.normals[3], Vec3::new(0.0, 0.0, 1.0), epsilon = 1e-15);
        let total: f64 = l.panel_areas.iter().sum();
        assert_relative_eq!(total, 2.0, epsilon = 1e-14);
        assert_relative_eq!(l.ring_areas[0].z, 0.25, epsilon = 1e-14);
    }

    #[test]
    fn bad_sizes_are_errors_not_panics() {
        let mut g = flat(2, 2);
        g.corners.pop();
        assert!(SurfaceLattice::from_grid(0, &g).is_err());
        let mut g = flat(2, 2);
        g.corners[3].x = f64::NAN;
        assert!(SurfaceLattice::from_grid(0, &g).is_err());
    }
}
