//! The stall check of a steady or instantaneous aeroelastic solution: which chordwise strips carry a lattice lift
//! coefficient past their polar's cl_max.
//!
//! The vortex lattice is linear: its strips carry whatever lift the circulation gives, and the viscous strip model
//! (`aero::viscous`) clamps its effective angle at the end of the polar's rising branch. The check reads what the
//! strip model kept for every strip of a surface with a polar (its lattice cl, Reynolds number and effective
//! angle) and compares the cl with the rising branch of the polar at that Reynolds number
//! (`aero::polar::Polar::rising_branch`, blended over Re as the strip model interpolates): a strip whose cl is
//! above cl_max (or below the branch's negative end cl_min < 0) is stalled. The solution is flagged, not changed.
//!
//! The ratio of a strip is cl / cl_max for cl >= 0 and cl / cl_min for cl < 0 (how far along the rising branch
//! toward the end it approaches; above 1 past it). Stations: the y coordinate [m] of the strip's quarter-chord
//! point in the body frame `b` (deformed). Surfaces without a polar are not checked.

use crate::aero::polar::Polar;
use crate::aero::viscous::StripDrag;
use crate::aeroelastic::Aircraft;
use crate::aeroelastic::model::AeroLoads;
use serde::Serialize;

/// One strip in a stall report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StripStall {
    /// Surface name.
    pub surface: String,
    /// Spanwise strip index within the surface.
    pub strip: usize,
    /// Spanwise station y [m] of the strip's quarter-chord point, body frame `b`.
    pub y_m: f64,
    /// The strip's lattice lift coefficient.
    pub cl: f64,
    /// The polar's cl_max at the strip's Reynolds number.
    pub cl_max: f64,
    /// The polar's cl_min (the rising branch's start) at the strip's Reynolds number.
    pub cl_min: f64,
    /// cl / cl_max (cl >= 0) or cl / cl_min (cl < 0): above 1 past the branch's end.
    pub ratio: f64,
    /// The strip's effective angle of attack [deg] (the strip model's: clamped at the stall angle).
    pub alpha_eff_deg: f64,
    /// The polar's stall angle [deg] at the strip's Reynolds number.
    pub alpha_stall_deg: f64,
    /// The strip's Reynolds number.
    pub reynolds: f64,
}

/// The stalled strips of one surface on one side of its rising branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SurfaceStall {
    /// Surface name.
    pub surface: String,
    /// Whether these strips are past the branch's negative end cl_min (else past cl_max).
    pub negative: bool,
    /// Stalled strips (sections).
    pub sections: usize,
    /// The cl of the strip with the largest ratio among them.
    pub cl_peak: f64,
    /// The branch end (cl_max, or cl_min when `negative`) at that strip's Reynolds number.
    pub cl_end: f64,
    /// That strip's ratio.
    pub ratio: f64,
}

/// The stall check of one solution (JSON key `stall` of the trim and static reports).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct StallReport {
    /// Strips checked (those of the surfaces with a polar).
    pub strips_checked: usize,
    /// The stalled strips, surface by surface in lattice order, root to tip as the surface's strips run.
    pub stalled: Vec<StripStall>,
    /// The largest ratio of the solution (0 when nothing was checked): how close it is to stall when nothing
    /// stalls.
    pub max_cl_over_cl_max: f64,
    /// The strip with that ratio (stalled or not).
    pub closest: Option<StripStall>,
}

/// The ratio of a cl to the end of the rising branch it approaches (see the module doc).
fn ratio(cl: f64, cl_min: f64, cl_max: f64) -> f64 {
    let end = if cl >= 0.0 { cl_max } else { cl_min };
    if end * cl > 0.0 {
        cl / end
    } else if cl == 0.0 {
        0.0
    } else {
        // a branch that does not reach this sign of cl: the strip is past it
        f64::INFINITY
    }
}

/// The stall check of the strips `drag` (the strip model's output) of surfaces named `names` with polars
/// `polars` (both indexed by the strips' surface index).
pub fn check(names: &[&str], polars: &[Option<Polar>], drag: &[StripDrag]) -> StallReport {
    let mut rep = StallReport::default();
    for d in drag {
        let Some(Some(polar)) = polars.get(d.surface) else {
            continue;
        };
        let b = polar.rising_branch(d.reynolds);
        let r = ratio(d.cl, b.cl_min, b.cl_max);
        let strip = || StripStall {
            surface: names.get(d.surface).copied().unwrap_or("?").to_string(),
            strip: d.strip,
            y_m: d.point.y,
            cl: d.cl,
            cl_max: b.cl_max,
            cl_min: b.cl_min,
            ratio: r,
            alpha_eff_deg: d.alpha_rad.to_degrees(),
            alpha_stall_deg: b.alpha_max_rad.to_degrees(),
            reynolds: d.reynolds,
        };
        rep.strips_checked += 1;
        if r > 1.0 {
            rep.stalled.push(strip());
        }
        if rep.closest.is_none() || r > rep.max_cl_over_cl_max {
            rep.max_cl_over_cl_max = r;
            rep.closest = Some(strip());
        }
    }
    rep
}

/// The stall check of the loads `loads` of the aircraft `ac` (its surface names and polars).
pub fn of_loads(ac: &Aircraft<'_>, loads: &AeroLoads) -> StallReport {
    let names: Vec<&str> = ac
        .surfaces
        .surfaces()
        .iter()
        .map(|s| s.spec.name.as_str())
        .collect();
    check(&names, &ac.polars, &loads.drag)
}

impl StallReport {
    /// Number of stalled strips (sections).
    pub fn stalled_sections(&self) -> usize {
        self.stalled.len()
    }

    /// The stalled strips by surface and side, in the order they first appear.
    pub fn by_surface(&self) -> Vec<SurfaceStall> {
        let mut out: Vec<SurfaceStall> = Vec::new();
        for s in &self.stalled {
            let negative = s.cl < 0.0;
            let k = match out
                .iter()
                .position(|o| o.surface == s.surface && o.negative == negative)
            {
                Some(k) => k,
                None => {
                    out.push(SurfaceStall {
                        surface: s.surface.clone(),
                        negative,
                        sections: 0,
                        cl_peak: 0.0,
                        cl_end: 0.0,
                        ratio: 0.0,
                    });
                    out.len() - 1
                }
            };
            let o = &mut out[k];
            o.sections += 1;
            if s.ratio > o.ratio {
                o.ratio = s.ratio;
                o.cl_peak = s.cl;
                o.cl_end = if negative { s.cl_min } else { s.cl_max };
            }
        }
        out
    }

    /// One line per surface (and side) with stalled strips ("stall: N sections of surface S past cl_max (cl up to
    /// .., cl_max ..)"), or one line saying how close the solution is when nothing stalls.
    pub fn lines(&self) -> Vec<String> {
        let by = self.by_surface();
        if by.is_empty() {
            return vec![match &self.closest {
                Some(c) => format!(
                    "stall: none (largest cl / cl_max {:.3}: surface {} strip {} at y {:.3} m, cl {:.3}, cl_max {:.3})",
                    self.max_cl_over_cl_max, c.surface, c.strip, c.y_m, c.cl, c.cl_max
                ),
                None => "stall: not checked (no surface has a polar)".into(),
            }];
        }
        by.iter()
            .map(|s| {
                let (end, up) = if s.negative {
                    ("cl_min", "down")
                } else {
                    ("cl_max", "up")
                };
                format!(
                    "stall: {} section{} of surface {} past {end} (cl {up} to {:.3}, {end} {:.3})",
                    s.sections,
                    if s.sections == 1 { "" } else { "s" },
                    s.surface,
                    s.cl_peak,
                    s.cl_end
                )
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    /// One curve: cl rises 0.1 per degree from -0.4 at -6 deg to 1.2 at 10 deg, then falls.
    const POLAR: &str = "alpha_deg,reynolds,cl,cd,cm\n\
                         -10,1e5,-0.3,0.05,0\n-6,1e5,-0.4,0.02,0\n10,1e5,1.2,0.03,0\n14,1e5,0.9,0.08,0\n";

    fn strip(surface: usize, strip: usize, cl: f64) -> StripDrag {
        StripDrag {
            surface,
            strip,
            point: Vec3::new(0.0, 0.5 * strip as f64, 0.0),
            force: Vec3::zeros(),
            cl,
            reynolds: 1e5,
            alpha_rad: 0.0,
        }
    }

    /// Strips below, at and past cl_max and past the negative end are flagged as they should be, the ratio and
    /// the closest strip named, and surfaces without a polar left out. Exact values: the branch ends are table
    /// entries, so the ratios are a single division each (compared to 1e-15).
    #[test]
    fn flags_the_strips_past_the_branch_ends() {
        let p = Polar::from_csv_text(POLAR).unwrap();
        let polars = vec![Some(p), None];
        let drag = vec![
            strip(0, 0, 1.5),
            strip(0, 1, 1.2),
            strip(0, 2, 0.6),
            strip(0, 3, -0.45),
            strip(1, 0, 9.0),
        ];
        let r = check(&["wing", "fin"], &polars, &drag);
        assert_eq!(r.strips_checked, 4);
        let idx: Vec<usize> = r.stalled.iter().map(|s| s.strip).collect();
        assert_eq!(idx, vec![0, 3]);
        assert!((r.max_cl_over_cl_max - 1.25).abs() < 1e-15);
        let c = r.closest.as_ref().unwrap();
        assert_eq!((c.surface.as_str(), c.strip), ("wing", 0));
        assert!((c.cl_max - 1.2).abs() < 1e-15 && (c.alpha_stall_deg - 10.0).abs() < 1e-12);
        assert!((r.stalled[1].ratio - 1.125).abs() < 1e-15);
        let by = r.by_surface();
        assert_eq!(by.len(), 2);
        assert_eq!((by[0].sections, by[0].negative), (1, false));
        assert!((by[0].cl_peak - 1.5).abs() < 1e-15 && (by[0].cl_end - 1.2).abs() < 1e-15);
        assert_eq!(
            r.lines(),
            vec![
                "stall: 1 section of surface wing past cl_max (cl up to 1.500, cl_max 1.200)",
                "stall: 1 section of surface wing past cl_min (cl down to -0.450, cl_min -0.400)"
            ]
        );
        // nothing stalled: the closest strip is still reported
        let r = check(&["wing"], &polars[..1], &drag[1..3]);
        assert!(r.stalled.is_empty());
        assert!((r.max_cl_over_cl_max - 1.0).abs() < 1e-15);
        assert!(r.lines()[0].starts_with("stall: none (largest cl / cl_max 1.000"));
    }
}
