//! Lifting-surface geometry: corner points (with kinks), panel counts, spacing, camber and hinges -> panel grids.
//!
//! A surface is a chain of segments between stations k and k+1 given by their leading-edge and trailing-edge
//! points [m] (body frame). Spanwise stations run from the first to the last station (this order defines the
//! grid columns; list them so that chord x span points to the surface's "upper" side, e.g. left to right for a
//! wing). Chordwise rows run from the leading edge (xi = 0) to the trailing edge (xi = 1). A point is
//!   P(xi, eta) = LE(eta) + xi (TE(eta) - LE(eta)) + c(eta) z_c(xi) u(eta),
//! with u the unit normal to chord and span (the upper side) and z_c / c the camber line. Spacing: uniform, or
//! cosine (eta = (1 - cos(pi k / n)) / 2, clustered at both ends). An all-moving part rotates rigidly about its
//! hinge axis (from point a to b, right-hand rule: with the axis along +y a positive deflection puts the trailing
//! edge down).

use crate::aero::airfoil::CamberLine;
use crate::aero::lattice::SurfaceGrid;
use crate::math::{UnitQuaternion, Vec3};

/// Distribution of panel edges along a segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Spacing {
    /// Equal panels.
    Uniform,
    /// Full cosine: small panels at both ends.
    Cosine,
}

impl Spacing {
    /// Fractions 0 = s_0 < ... < s_n = 1 of `n` panels.
    pub fn fractions(self, n: usize) -> Vec<f64> {
        (0..=n)
            .map(|k| match self {
                Spacing::Uniform => k as f64 / n as f64,
                Spacing::Cosine => 0.5 * (1.0 - (std::f64::consts::PI * k as f64 / n as f64).cos()),
            })
            .collect()
    }
}

/// A hinge axis through two points [m] and the part of the surface that turns about it: every chordwise corner
/// row from `first_row` aft (0: the whole surface, an all-moving tail; `k > 0`: a trailing-edge flap hinged on
/// the corner row `k`, whose axis lies on that row). A positive deflection turns the moving part by the right-hand
/// rule about `b - a`.
#[derive(Debug, Clone, Copy)]
pub struct Hinge {
    /// First axis point [m].
    pub a: Vec3,
    /// Second axis point [m]; the axis direction is b - a.
    pub b: Vec3,
    /// First chordwise corner row (0 at the leading edge) that turns with the hinge.
    pub first_row: usize,
}

impl Hinge {
    /// Rotate `p` about the axis by `angle` [rad].
    pub fn rotate(&self, p: &Vec3, angle: f64) -> Vec3 {
        let axis = nalgebra::Unit::new_normalize(self.b - self.a);
        let q = UnitQuaternion::from_axis_angle(&axis, angle);
        self.a + q * (p - self.a)
    }
}

/// One lifting surface.
#[derive(Debug, Clone)]
pub struct SurfaceSpec {
    /// Name (for output).
    pub name: String,
    /// Leading-edge station points [m], at least two.
    pub leading_edge: Vec<Vec3>,
    /// Trailing-edge station points [m], one per leading-edge point.
    pub trailing_edge: Vec<Vec3>,
    /// Spanwise panels per segment (`leading_edge.len() - 1` entries).
    pub panels_span: Vec<usize>,
    /// Chordwise panels.
    pub panels_chord: usize,
    /// Spanwise spacing within each segment.
    pub spacing_span: Spacing,
    /// Chordwise spacing.
    pub spacing_chord: Spacing,
    /// Camber line (flat plate when `None`).
    pub camber: Option<CamberLine>,
    /// Hinge of an all-moving surface.
    pub hinge: Option<Hinge>,
}

impl SurfaceSpec {
    /// Whether this surface and `other` share a side edge: a first or last leading- and trailing-edge station
    /// pair of one within 1e-6 of the larger chord of the other's (in either order along the edge). Such surfaces
    /// are one lattice across the edge; deflected apart, their coincident edge vortices interact singularly.
    pub fn shares_side_edge(&self, other: &SurfaceSpec) -> bool {
        let edges = |s: &SurfaceSpec| {
            let n = s.leading_edge.len();
            [
                (s.leading_edge[0], s.trailing_edge[0]),
                (s.leading_edge[n - 1], s.trailing_edge[n - 1]),
            ]
        };
        let (ea, eb) = (edges(self), edges(other));
        let chord = ea
            .iter()
            .chain(&eb)
            .map(|(l, t)| (t - l).norm())
            .fold(0.0, f64::max);
        let tol = 1e-6 * chord.max(1e-9);
        ea.iter().any(|(la, ta)| {
            eb.iter().any(|(lb, tb)| {
                ((la - lb).norm() < tol && (ta - tb).norm() < tol)
                    || ((la - tb).norm() < tol && (ta - lb).norm() < tol)
            })
        })
    }
}

impl SurfaceSpec {
    /// A flat rectangular wing in the x-y plane: leading edge on x = 0, span centred on y = 0.
    pub fn rectangular(
        name: &str,
        chord: f64,
        span: f64,
        n_chord: usize,
        n_span: usize,
        spacing_span: Spacing,
    ) -> Self {
        Self {
            name: name.into(),
            leading_edge: vec![
                Vec3::new(0.0, -span / 2.0, 0.0),
                Vec3::new(0.0, span / 2.0, 0.0),
            ],
            trailing_edge: vec![
                Vec3::new(chord, -span / 2.0, 0.0),
                Vec3::new(chord, span / 2.0, 0.0),
            ],
            panels_span: vec![n_span],
            panels_chord: n_chord,
            spacing_span,
            spacing_chord: Spacing::Uniform,
            camber: None,
            hinge: None,
        }
    }

    /// Total spanwise panels.
    pub fn n_span(&self) -> usize {
        self.panels_span.iter().sum()
    }

    /// Planform area [m^2] (sum of the segment trapezoids projected on their own plane).
    pub fn area(&self) -> f64 {
        (0..self.leading_edge.len() - 1)
            .map(|k| {
                let (l0, l1, t0, t1) = (
                    self.leading_edge[k],
                    self.leading_edge[k + 1],
                    self.trailing_edge[k],
                    self.trailing_edge[k + 1],
                );
                0.5 * (t1 - l0).cross(&(l1 - t0)).norm()
            })
            .sum()
    }

    /// Panel-corner grid at hinge deflection `deflection` [rad] (ignored without a hinge); velocities zero.
    pub fn grid(&self, deflection: f64) -> SurfaceGrid {
        let xi = self.spacing_chord.fractions(self.panels_chord);
        let nseg = self.leading_edge.len() - 1;
        let seg_dir = |k: usize| (self.leading_edge[k + 1] - self.leading_edge[k]).normalize();
        // spanwise stations: (LE point, TE point, span direction)
        let mut stations: Vec<(Vec3, Vec3, Vec3)> = Vec::new();
        for k in 0..nseg {
            let fr = self.spacing_span.fractions(self.panels_span[k]);
            for (m, &e) in fr.iter().enumerate() {
                if k > 0 && m == 0 {
                    continue;
                }
                let le =
                    self.leading_edge[k] + e * (self.leading_edge[k + 1] - self.leading_edge[k]);
                let te =
                    self.trailing_edge[k] + e * (self.trailing_edge[k + 1] - self.trailing_edge[k]);
                let dir = if m == 0 && k > 0 {
                    (seg_dir(k - 1) + seg_dir(k)).normalize()
                } else if m + 1 == fr.len() && k + 1 < nseg {
                    (seg_dir(k) + seg_dir(k + 1)).normalize()
                } else {
                    seg_dir(k)
                };
                stations.push((le, te, dir));
            }
        }
        let ns = stations.len() - 1;
        let mut corners = vec![Vec3::zeros(); (self.panels_chord + 1) * (ns + 1)];
        for (j, (le, te, dir)) in stations.iter().enumerate() {
            let chord = te - le;
            let up = chord.cross(dir).normalize();
            for (i, &x) in xi.iter().enumerate() {
                let z = self.camber.as_ref().map_or(0.0, |c| c.z(x));
                let mut p = le + x * chord + chord.norm() * z * up;
                if let Some(h) = self.hinge.as_ref().filter(|h| i >= h.first_row) {
                    p = h.rotate(&p, deflection);
                }
                corners[i * (ns + 1) + j] = p;
            }
        }
        SurfaceGrid::at_rest(self.panels_chord, ns, corners)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn kinked_surface_shares_the_kink_station() {
        let s = SurfaceSpec {
            name: "w".into(),
            leading_edge: vec![
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
                Vec3::new(0.0, 2.0, 0.2),
            ],
            trailing_edge: vec![
                Vec3::new(0.2, 0.0, 0.0),
                Vec3::new(0.2, 1.0, 0.0),
                Vec3::new(0.2, 2.0, 0.2),
            ],
            panels_span: vec![3, 4],
            panels_chord: 2,
            spacing_span: Spacing::Cosine,
            spacing_chord: Spacing::Uniform,
            camber: None,
            hinge: None,
        };
        let g = s.grid(0.0);
        assert_eq!(g.n_span, 7);
        assert_relative_eq!(g.corners[3], Vec3::new(0.0, 1.0, 0.0), epsilon = 1e-15);
        assert_relative_eq!(
            g.corners[2 * 8 + 7],
            Vec3::new(0.2, 2.0, 0.2),
            epsilon = 1e-15
        );
        assert_relative_eq!(
            s.area(),
            0.2 + 0.2 * (1.0f64 + 0.04).sqrt(),
            epsilon = 1e-12
        );
    }

    #[test]
    fn hinge_deflection_puts_trailing_edge_down() {
        let mut s = SurfaceSpec::rectangular("t", 0.1, 0.5, 2, 2, Spacing::Uniform);
        s.hinge = Some(Hinge {
            a: Vec3::new(0.03, -1.0, 0.0),
            b: Vec3::new(0.03, 1.0, 0.0),
            first_row: 0,
        });
        let g = s.grid(0.1);
        let te = g.corners[2 * 3];
        assert_relative_eq!(te.z, -(0.07 * 0.1f64.sin()), epsilon = 1e-14);
        assert!(g.corners[0].z > 0.0);
    }
}
