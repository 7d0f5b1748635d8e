//! The hinge moment of a hinged surface: the moment of the loads of its moving panels (the chordwise panel rows
//! from the hinge's first row aft: the whole surface for an all-moving one, the flap for a trailing-edge flap)
//! about the hinge axis, in the sense of a positive deflection (right-hand rule about `b - a`), so that a
//! restoring moment, the flap's lift pushing its trailing edge back up, is negative.
//!
//! Each panel's force acts where the solver puts it; its moment about the panel centroid ([`PanelLoads::moment`])
//! carries the offset, so the panel contributes `e . ((c - a) x F + M)`.

use super::geometry::SurfaceSpec;
use super::lattice::Lattice;
use super::loads::PanelLoads;

/// Hinge moment [N m] of surface `k` of `lattice` (its spec `spec`) under `loads` (the solver's loads on the
/// whole lattice, in the lattice's frame, whose hinge axis `spec.hinge` is in the same frame); `None` when the
/// surface has no hinge. The axis is taken where the spec puts it: for a lattice at rest or turned about that
/// axis only (the rigid cases of `flexrom aero`).
pub fn hinge_moment(
    spec: &SurfaceSpec,
    lattice: &Lattice,
    k: usize,
    loads: &PanelLoads,
) -> Option<f64> {
    let h = spec.hinge.as_ref()?;
    let s = &lattice.surfaces[k];
    let e = (h.b - h.a).normalize();
    let first = lattice.offsets[k] + h.first_row.min(s.n_chord) * s.n_span;
    let last = lattice.offsets[k] + s.n_chord * s.n_span;
    Some(
        (first..last)
            .map(|p| {
                let r = loads.centroid[p] - h.a;
                e.dot(&(r.cross(&loads.force[p]) + loads.moment[p]))
            })
            .sum(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::geometry::{Hinge, Spacing};
    use crate::aero::lattice::SurfaceState;
    use crate::math::Vec3;

    /// A unit upward force on every panel, at the centroid: the hinge moment is minus the sum of the moving
    /// panels' distances aft of the axis (right-hand rule about +y), and the rows ahead of a flap add nothing.
    #[test]
    fn moment_of_the_moving_rows_about_the_axis() {
        let mut spec = SurfaceSpec::rectangular("w", 1.0, 2.0, 4, 2, Spacing::Uniform);
        spec.hinge = Some(Hinge {
            a: Vec3::new(0.5, -1.0, 0.0),
            b: Vec3::new(0.5, 1.0, 0.0),
            first_row: 2,
        });
        let lattice = Lattice::new(&SurfaceState {
            surfaces: vec![spec.grid(0.0)],
        })
        .unwrap();
        let n = lattice.len();
        let s = &lattice.surfaces[0];
        let loads = PanelLoads {
            t_s: 0.0,
            force: vec![Vec3::new(0.0, 0.0, 1.0); n],
            moment: vec![Vec3::zeros(); n],
            centroid: s.centroids.clone(),
            gamma: vec![0.0; n],
            dgamma_dt: vec![0.0; n],
            force_unsteady: vec![Vec3::zeros(); n],
            corner_force: vec![],
        };
        // rows 2 and 3 (centroids 0.625 and 0.875), two panels each: -(0.125 + 0.375) * 2
        let h = hinge_moment(&spec, &lattice, 0, &loads).unwrap();
        assert!((h + 1.0).abs() < 1e-14, "{h}");
        // the whole surface about the same axis: rows 0 and 1 push the other way
        spec.hinge.as_mut().unwrap().first_row = 0;
        let h = hinge_moment(&spec, &lattice, 0, &loads).unwrap();
        assert!(h.abs() < 1e-14, "{h}");
        spec.hinge = None;
        assert!(hinge_moment(&spec, &lattice, 0, &loads).is_none());
    }
}
