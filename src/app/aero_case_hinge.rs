//! The `[surface.hinge]` table of a `flexrom aero` case checked: the hinge axis, its deflection schedule and, for
//! a trailing-edge flap (`flap_chord_fraction`), the chordwise corner row it turns from, with its axis on that row.

use crate::aero::AeroError;
use crate::aero::geometry::{Hinge, SurfaceSpec};
use crate::app::aero_case::{DeflectionSchedule, vec3};
use crate::app::aero_case_toml::{RawHinge, RawSurface};

/// The chordwise corner row of a flap hinged at `1 - fraction` of the chord: it must be a panel edge of the
/// surface's chordwise spacing (within 1e-9 of the chord), so that the flap is whole panels.
pub(crate) fn flap_row(
    key: &dyn Fn(&str) -> String,
    s: &RawSurface,
    fraction: f64,
) -> Result<usize, AeroError> {
    let k = key("hinge.flap_chord_fraction");
    if !(fraction > 0.0 && fraction < 1.0) {
        return Err(AeroError::config(
            k,
            format!(
                "{fraction}: must lie strictly between 0 and 1 (the aft part of the chord that turns)"
            ),
        ));
    }
    let xi = s.spacing_chord.fractions(s.panels_chord);
    let at = 1.0 - fraction;
    match xi.iter().position(|x| (x - at).abs() < 1e-9) {
        Some(i) => Ok(i),
        None => {
            let edges: Vec<String> = xi[1..xi.len() - 1]
                .iter()
                .map(|x| format!("{:.6}", 1.0 - x))
                .collect();
            Err(AeroError::config(
                k,
                format!(
                    "{fraction}: the hinge at {at:.6} of the chord is not a chordwise panel edge; the flap \
                     fractions that are: [{}]",
                    edges.join(", ")
                ),
            ))
        }
    }
}

/// A flap's axis must lie on its hinge row (every corner of that row within 1e-6 of the largest chord from the
/// axis line), or the flap would come apart from the surface ahead of it when it turns. An all-moving surface
/// (row 0) may turn about any axis.
pub(crate) fn check_flap_axis(
    key: &dyn Fn(&str) -> String,
    spec: &SurfaceSpec,
    h: &Hinge,
) -> Result<(), AeroError> {
    if h.first_row == 0 {
        return Ok(());
    }
    let g = spec.grid(0.0);
    let w = g.n_span + 1;
    let chord = spec
        .leading_edge
        .iter()
        .zip(&spec.trailing_edge)
        .map(|(l, t)| (t - l).norm())
        .fold(0.0, f64::max);
    let e = (h.b - h.a).normalize();
    let worst = g.corners[h.first_row * w..(h.first_row + 1) * w]
        .iter()
        .map(|p| {
            let d = p - h.a;
            (d - e * e.dot(&d)).norm()
        })
        .fold(0.0, f64::max);
    if worst > 1e-6 * chord {
        return Err(AeroError::config(
            key("hinge.axis_a_m"),
            format!(
                "the flap's axis is {worst:.3e} m from its hinge line (chordwise corner row {}): a flap turns \
                 about the line where it meets the surface ahead of it",
                h.first_row
            ),
        ));
    }
    Ok(())
}

/// A surface's `hinge` table checked: the hinge axis and its deflection schedule (`key` names the surface's keys).
pub(crate) fn hinge_from_raw(
    key: &dyn Fn(&str) -> String,
    h: &RawHinge,
) -> Result<(Hinge, DeflectionSchedule), AeroError> {
    let (a, b) = (vec3(h.axis_a_m), vec3(h.axis_b_m));
    if !((b - a).norm() > 0.0) {
        return Err(AeroError::config(
            key("hinge.axis_b_m"),
            "must differ from axis_a_m",
        ));
    }
    let sched = if h.history_t_s.is_empty() && h.history_deflection_deg.is_empty() {
        DeflectionSchedule {
            t_s: vec![0.0],
            rad: vec![h.deflection_deg.to_radians()],
        }
    } else {
        if h.history_t_s.len() != h.history_deflection_deg.len() || h.history_t_s.is_empty() {
            return Err(AeroError::config(
                key("hinge.history_deflection_deg"),
                "needs one value per history_t_s entry",
            ));
        }
        if h.history_t_s.windows(2).any(|w| !(w[1] > w[0])) {
            return Err(AeroError::config(
                key("hinge.history_t_s"),
                "times must increase",
            ));
        }
        DeflectionSchedule {
            t_s: h.history_t_s.clone(),
            rad: h
                .history_deflection_deg
                .iter()
                .map(|d| d.to_radians())
                .collect(),
        }
    };
    Ok((Hinge { a, b, first_row: 0 }, sched))
}
