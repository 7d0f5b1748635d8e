//! Viscous (profile) drag of chordwise strips from airfoil polars.
//!
//! Strip j of a surface spans the panel columns j of every chordwise row. Its relative air velocity v is taken at
//! the quarter-chord point x_qc = LE + (TE - LE) / 4 of the strip's mid line (the air velocity there minus the
//! surface velocity at the first collocation point) and projected on the plane normal to the strip's span. Its
//! lift coefficient is that of the lattice forces on the strip along v x span, its Reynolds number
//! rho |v| c / mu, and the polar gives cd at the angle where its cl equals the strip's (see `polar`). The drag
//! q S cd acts along v at x_qc. As forces at the panel corners, x_qc is 3/8 of each leading-edge corner plus
//! 1/8 of each trailing-edge corner of the strip, so the corner forces carry the same resultant and moment.
//! Each strip keeps its cl, Re and effective angle: the lattice is linear, so a cl past the polar's cl_max is
//! not limited (the stall check of `aeroelastic::stall` flags it).
//! Frame: the solver frame; N, m.

use crate::aero::lattice::Lattice;
use crate::aero::polar::Polar;
use crate::aero::{AirField, PanelLoads};
use crate::math::Vec3;

/// The air properties of the viscous drag.
#[derive(Debug, Clone, Copy)]
pub struct ViscousAir {
    /// Density [kg/m^3].
    pub density_kg_m3: f64,
    /// Dynamic viscosity [Pa s].
    pub viscosity_pa_s: f64,
}

/// The drag of one strip.
#[derive(Debug, Clone, Copy)]
pub struct StripDrag {
    /// Surface index.
    pub surface: usize,
    /// Spanwise strip index within the surface.
    pub strip: usize,
    /// Application point x_qc [m].
    pub point: Vec3,
    /// Drag force [N].
    pub force: Vec3,
    /// The strip's lift coefficient from the lattice forces (linear: it is not limited by the polar's stall).
    pub cl: f64,
    /// The strip's Reynolds number rho |v| c / mu.
    pub reynolds: f64,
    /// The effective angle of attack [rad]: where the polar's cl equals `cl` on its rising branch, clamped to
    /// the branch ends (the stall angle for a `cl` above the polar's cl_max).
    pub alpha_rad: f64,
}

/// Viscous drag of every strip of the surfaces that have a polar (`polars[k]` for surface k).
pub fn strip_drag(
    lat: &Lattice,
    loads: &PanelLoads,
    polars: &[Option<Polar>],
    air_props: ViscousAir,
    air: &dyn AirField,
    t: f64,
) -> Vec<StripDrag> {
    let rho = air_props.density_kg_m3;
    let mut out = Vec::new();
    for (k, surf) in lat.surfaces.iter().enumerate() {
        let Some(Some(polar)) = polars.get(k) else {
            continue;
        };
        let (nc, ns) = (surf.n_chord, surf.n_span);
        let w = ns + 1;
        let off = lat.offsets[k];
        for j in 0..ns {
            let le = 0.5 * (surf.corners[j] + surf.corners[j + 1]);
            let te = 0.5 * (surf.corners[nc * w + j] + surf.corners[nc * w + j + 1]);
            let chord = (te - le).norm();
            let sh = (surf.corners[j + 1] - surf.corners[j]).normalize();
            let area: f64 = (0..nc).map(|i| surf.panel_areas[i * ns + j]).sum();
            let x_qc = le + 0.25 * (te - le);
            let v = air.velocity(&x_qc, t) - surf.collocation_velocities[j];
            let vp = v - sh * v.dot(&sh);
            let speed = vp.norm();
            if !(speed > 0.0) {
                continue;
            }
            let qs = 0.5 * rho * speed * speed;
            let lift_dir = vp.cross(&sh).normalize();
            let f_strip: Vec3 = (0..nc).map(|i| loads.force[off + i * ns + j]).sum();
            let cl = f_strip.dot(&lift_dir) / (qs * area);
            let re = rho * speed * chord / air_props.viscosity_pa_s;
            let alpha = polar.alpha_for_cl(cl, re);
            let cd = polar.at(alpha, re).cd;
            out.push(StripDrag {
                surface: k,
                strip: j,
                point: x_qc,
                force: vp * (qs * area * cd / speed),
                cl,
                reynolds: re,
                alpha_rad: alpha,
            });
        }
    }
    out
}

/// Add the strip drags to forces at the panel corners (global corner order of [`PanelLoads::corner_force`]).
pub fn add_to_corners(lat: &Lattice, drag: &[StripDrag], corner_force: &mut [Vec3]) {
    let mut offsets = Vec::with_capacity(lat.surfaces.len());
    let mut at = 0;
    for s in &lat.surfaces {
        offsets.push(at);
        at += (s.n_chord + 1) * (s.n_span + 1);
    }
    for d in drag {
        let s = &lat.surfaces[d.surface];
        let (nc, w) = (s.n_chord, s.n_span + 1);
        let base = offsets[d.surface];
        for (c, wgt) in [
            (d.strip, 0.375),
            (d.strip + 1, 0.375),
            (nc * w + d.strip, 0.125),
            (nc * w + d.strip + 1, 0.125),
        ] {
            corner_force[base + c] += wgt * d.force;
        }
    }
}

/// Total force [N] and moment [N m] about `point` of strip drags.
pub fn totals(drag: &[StripDrag], point: &Vec3) -> (Vec3, Vec3) {
    drag.iter()
        .fold((Vec3::zeros(), Vec3::zeros()), |(f, m), d| {
            (f + d.force, m + (d.point - point).cross(&d.force))
        })
}
