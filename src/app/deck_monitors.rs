//! The deck's MONPNT1 monitor points in an aeroelastic case: each point's AECOMP boxes found in the lattice built
//! from the deck (one lattice panel per CAERO1 box, `app::aero_case_deck`), and the integrated loads of those
//! panels about the point, resolved in its CD axes (`model::aero_monitors`), for every static, trim and flight
//! result.
//!
//! The loads are the lattice's (inviscid) panel loads on the deformed lattice, in the body frame `b` (the deck's
//! basic frame): each panel's force where the solver puts it, with its moment about the panel centroid, about the
//! point (fixed in `b`). Components the MONPNT1's AXES leave out are zero.

use crate::aero::PanelLoads;
use crate::bdf::reader::Components;
use crate::math::{Mat3, Vec3};
use crate::model::aero_deck::AeroModel;
use crate::model::aero_monitors::AeroMonitor;

/// A MONPNT1 laid onto the deck's lattice.
#[derive(Debug, Clone)]
pub struct DeckMonitor {
    /// NAME.
    pub name: String,
    /// LABEL.
    pub label: String,
    /// The AECOMP's name.
    pub component: String,
    /// The components asked for (1-3 forces, 4-6 moments).
    pub axes: Components,
    /// The point [m], `b`.
    pub point_b: Vec3,
    /// Columns: the CD axes, `b` components.
    pub frame_b: Mat3,
    /// The component's panels: global panel indices of the lattice's real surfaces.
    pub panels: Vec<usize>,
}

/// The monitors `monitors` of the deck `aero` on its lattice, whose surfaces are the panel groups `groups` in order
/// (one CAERO1 each, or consecutive CAERO1 joined spanwise), each laid out row-major, chordwise rows of all its
/// members' spanwise boxes.
pub fn lattice_monitors(
    aero: &AeroModel,
    groups: &[Vec<usize>],
    monitors: &[AeroMonitor],
) -> Vec<DeckMonitor> {
    // per deck panel: (first global panel of its surface, spanwise panels of the surface, its spanwise offset)
    let mut place = vec![(0usize, 0usize, 0usize); aero.panels.len()];
    let mut offset = 0;
    for g in groups {
        let ns: usize = g.iter().map(|&k| aero.panels[k].n_span()).sum();
        let mut j0 = 0;
        for &k in g {
            place[k] = (offset, ns, j0);
            j0 += aero.panels[k].n_span();
        }
        offset += ns * aero.panels[g[0]].n_chord();
    }
    monitors
        .iter()
        .map(|m| DeckMonitor {
            name: m.name.clone(),
            label: m.label.clone(),
            component: m.component.clone(),
            axes: m.axes,
            point_b: m.point_b,
            frame_b: m.frame_b,
            panels: m
                .boxes
                .iter()
                .map(|&(k, i, j)| {
                    let (o, ns, j0) = place[k];
                    o + i * ns + j0 + j
                })
                .collect(),
        })
        .collect()
}

/// The loads of one monitor, at one solution.
#[derive(Debug, Clone, serde::Serialize)]
pub struct MonitorPointLoads {
    /// NAME.
    pub name: String,
    /// LABEL.
    pub label: String,
    /// The AECOMP.
    pub component: String,
    /// Fx, Fy, Fz [N] and Mx, My, Mz [N m] about the point in its CD axes (components not asked for: 0).
    pub loads: [f64; 6],
}

/// The integrated loads of monitor `m` under the lattice's panel loads `loads` (`b`): [Fx, Fy, Fz, Mx, My, Mz]
/// [N, N m] about its point, in its CD axes.
pub fn monitor_loads(m: &DeckMonitor, loads: &PanelLoads) -> [f64; 6] {
    let (mut f, mut mo) = (Vec3::zeros(), Vec3::zeros());
    for &p in &m.panels {
        f += loads.force[p];
        mo += (loads.centroid[p] - m.point_b).cross(&loads.force[p]) + loads.moment[p];
    }
    let (f, mo) = (m.frame_b.transpose() * f, m.frame_b.transpose() * mo);
    let all = [f.x, f.y, f.z, mo.x, mo.y, mo.z];
    std::array::from_fn(|k| if m.axes.has(k + 1) { all[k] } else { 0.0 })
}

/// [`monitor_loads`] of every monitor, named (for the reports).
pub fn monitor_point_loads(monitors: &[DeckMonitor], loads: &PanelLoads) -> Vec<MonitorPointLoads> {
    monitors
        .iter()
        .map(|m| MonitorPointLoads {
            name: m.name.clone(),
            label: m.label.clone(),
            component: m.component.clone(),
            loads: monitor_loads(m, loads),
        })
        .collect()
}

/// The history columns of the monitors: `mp_<name>_<Fx|Fy|Fz|Mx|My|Mz>_<N|Nm>`.
pub fn history_columns(monitors: &[DeckMonitor]) -> Vec<String> {
    const C: [&str; 6] = ["Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm"];
    monitors
        .iter()
        .flat_map(|m| C.iter().map(move |c| format!("mp_{}_{c}", m.name)))
        .collect()
}
