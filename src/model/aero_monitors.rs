//! The aerodynamic monitor points of a deck (MONPNT1 with its AECOMP), cross-referenced against its aerodynamic
//! model: the boxes of the component as (panel index, chordwise, spanwise) positions of the CAERO1 panels (box
//! `EID + i + n_chord j`, `model::aero_deck`), the point in the basic frame [m] and the axes of its CD system there,
//! and [`integrated_loads`], the forces [N] and moments [N m] about the point, in those axes, of forces applied at
//! points. Every missing reference (AECOMP, AELIST, CAERO1, box, coordinate system) is an error naming the card, its
//! name and where it is.

use crate::bdf::cards::ComponentList;
use crate::bdf::reader::Components;
use crate::bdf::{Deck, Location};
use crate::math::{Mat3, Vec3};
use crate::model::Model;
use crate::model::aero_deck::AeroModel;

/// Why a monitor point cannot be resolved.
#[derive(Debug, thiserror::Error)]
#[error("{loc}: {card} {name}: {msg}")]
pub struct AeroMonitorError {
    /// MONPNT1 or AECOMP.
    pub card: &'static str,
    /// Its name.
    pub name: String,
    /// Why.
    pub msg: String,
    /// Where it is.
    pub loc: Location,
}

/// A resolved MONPNT1.
#[derive(Debug, Clone)]
pub struct AeroMonitor {
    /// NAME.
    pub name: String,
    /// LABEL.
    pub label: String,
    /// The components asked for (1-3 forces, 4-6 moments).
    pub axes: Components,
    /// The AECOMP's name.
    pub component: String,
    /// The point (X, Y, Z of CP) [m], basic frame.
    pub point_b: Vec3,
    /// Columns: the CD system's unit axes at the point, basic components.
    pub frame_b: Mat3,
    /// The component's boxes, each once, sorted: (panel index in `AeroModel::panels`, chordwise, spanwise).
    pub boxes: Vec<(usize, usize, usize)>,
    /// The MONPNT1.
    pub loc: Location,
}

/// The deck's MONPNT1 cards resolved against `model` (its coordinate systems) and `aero` (its CAERO1 panels).
pub fn aero_monitors(
    deck: &Deck,
    model: &Model,
    aero: &AeroModel,
) -> Result<Vec<AeroMonitor>, AeroMonitorError> {
    let a = &deck.aero;
    let mut out = Vec::with_capacity(a.monpnt1.len());
    for m in &a.monpnt1 {
        let err = |card: &'static str, name: &str, msg: String, loc: &Location| AeroMonitorError {
            card,
            name: name.to_string(),
            msg,
            loc: loc.clone(),
        };
        if out.iter().any(|o: &AeroMonitor| o.name == m.name) {
            return Err(err("MONPNT1", &m.name, "is defined twice".into(), &m.loc));
        }
        let c = a
            .aecomp
            .iter()
            .find(|c| c.name == m.component)
            .ok_or_else(|| {
                err(
                    "MONPNT1",
                    &m.name,
                    format!(
                        "COMP = {}: no AECOMP {} in the deck",
                        m.component, m.component
                    ),
                    &m.loc,
                )
            })?;
        let mut boxes = Vec::new();
        for &id in &c.ids {
            match c.list {
                ComponentList::Caero => {
                    let (k, p) = aero
                        .panels
                        .iter()
                        .enumerate()
                        .find(|(_, p)| p.id == id)
                        .ok_or_else(|| {
                            err(
                                "AECOMP",
                                &c.name,
                                format!("CAERO {id}: no CAERO1 {id}"),
                                &c.loc,
                            )
                        })?;
                    for j in 0..p.n_span() {
                        for i in 0..p.n_chord() {
                            boxes.push((k, i, j));
                        }
                    }
                }
                ComponentList::Aelist => {
                    let list = a.aelist.iter().find(|l| l.id == id).ok_or_else(|| {
                        err(
                            "AECOMP",
                            &c.name,
                            format!("AELIST {id}: no AELIST {id}"),
                            &c.loc,
                        )
                    })?;
                    for &b in &list.ids {
                        let found = aero
                            .panels
                            .iter()
                            .enumerate()
                            .find_map(|(k, p)| p.box_position(b).map(|(i, j)| (k, i, j)));
                        boxes.push(found.ok_or_else(|| {
                            err(
                                "AECOMP",
                                &c.name,
                                format!("box {b} of AELIST {id} is in no CAERO1"),
                                &c.loc,
                            )
                        })?);
                    }
                }
            }
        }
        boxes.sort_unstable();
        boxes.dedup();
        let system = |cid: u32, field: &str| {
            model.coords.get(&cid).ok_or_else(|| {
                err(
                    "MONPNT1",
                    &m.name,
                    format!("{field} = {cid}: no coordinate system {cid}"),
                    &m.loc,
                )
            })
        };
        let point_b = system(m.cp, "CP")?.to_basic(&m.point);
        let frame_b = system(m.cd, "CD")?.basis_at(&point_b);
        out.push(AeroMonitor {
            name: m.name.clone(),
            label: m.label.clone(),
            axes: m.axes,
            component: m.component.clone(),
            point_b,
            frame_b,
            boxes,
            loc: m.loc.clone(),
        });
    }
    Ok(out)
}

/// The loads of `forces` ((application point [m], force [N]), basic frame) about `point_b` [m], resolved in the
/// axes `frame_b` (columns, basic components): [Fx, Fy, Fz, Mx, My, Mz] [N, N m], the components outside `axes`
/// zero.
pub fn integrated_loads(
    point_b: &Vec3,
    frame_b: &Mat3,
    axes: Components,
    forces: impl IntoIterator<Item = (Vec3, Vec3)>,
) -> [f64; 6] {
    let (mut f, mut m) = (Vec3::zeros(), Vec3::zeros());
    for (x, p) in forces {
        f += p;
        m += (x - point_b).cross(&p);
    }
    let (f, m) = (frame_b.transpose() * f, frame_b.transpose() * m);
    let all = [f.x, f.y, f.z, m.x, m.y, m.z];
    std::array::from_fn(|k| if axes.has(k + 1) { all[k] } else { 0.0 })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn resolve(bulk: &str) -> Result<Vec<AeroMonitor>, String> {
        let text = format!(
            "CEND\nBEGIN BULK\nGRID,1,,0.0,0.0,0.0\nCORD2R,5,,0.0,1.0,0.0,0.0,1.0,1.0,+\n+,1.0,1.0,0.0\n\
             AERO,0,,1.0,1.0\nPAERO1,1000\nCAERO1,101,1000,,4,2,,,1,+\n+,0.0,0.0,0.0,1.0,0.0,4.0,0.0,1.0\n\
             CAERO1,201,1000,,2,2,,,1,+\n+,0.0,4.0,0.0,1.0,0.0,6.0,0.0,1.0\n{bulk}ENDDATA\n"
        );
        let deck = crate::bdf::parse_str(&text, "mon.bdf").map_err(|e| e.to_string())?;
        let model = Model::from_deck(&deck).map_err(|e| e.to_string())?;
        let aero = AeroModel::from_deck(&deck, &model)
            .map_err(|e| e.to_string())?
            .unwrap();
        aero_monitors(&deck, &model, &aero).map_err(|e| e.to_string())
    }

    #[test]
    fn components_map_to_the_panels_boxes() {
        // CAERO1 101: 4 spanwise x 2 chordwise, boxes 101 + i + 2 j; CAERO1 201: 2 x 2
        let m = resolve(
            "AELIST,7,101,102,107,203\nAECOMP,HALF,AELIST,7\nAECOMP,WING,CAERO,101,201\n\
             MONPNT1,ROOT,wing root,,,,,,,+\n+,123456,WING,,0.25,0.0,0.0\n\
             MONPNT1,PART,,,,,,,,+\n+,35,HALF,5,0.0,0.0,0.0,0\n",
        )
        .unwrap();
        assert_eq!(m.len(), 2);
        assert_eq!(m[0].boxes.len(), 8 + 4);
        assert_eq!(m[0].boxes[..3], [(0, 0, 0), (0, 0, 1), (0, 0, 2)]);
        assert_eq!(m[0].label, "wing root");
        // 101 -> (0, 0, 0), 102 -> (0, 1, 0), 107 -> (0, 0, 3), 203 -> (1, 0, 1)
        assert_eq!(m[1].boxes, vec![(0, 0, 0), (0, 0, 3), (0, 1, 0), (1, 0, 1)]);
        // CP 5: origin (0, 1, 0), its x along basic x, z along basic z: the point (0, 1, 0); CD 0
        assert!((m[1].point_b - Vec3::new(0.0, 1.0, 0.0)).norm() < 1e-12);
        assert_eq!(m[1].frame_b, Mat3::identity());
        assert!(m[1].axes.has(3) && m[1].axes.has(5) && !m[1].axes.has(1));
        for (bulk, words) in [
            (
                "MONPNT1,ROOT,,,,,,,,+\n+,3,NONE\n",
                &["mon.bdf:12", "MONPNT1 ROOT", "no AECOMP NONE"][..],
            ),
            (
                "AECOMP,W,AELIST,9\nMONPNT1,ROOT,,,,,,,,+\n+,3,W\n",
                &["AECOMP W", "no AELIST 9"],
            ),
            (
                "AELIST,9,150\nAECOMP,W,AELIST,9\nMONPNT1,ROOT,,,,,,,,+\n+,3,W\n",
                &["AECOMP W", "box 150 of AELIST 9"],
            ),
            (
                "AECOMP,W,CAERO,301\nMONPNT1,ROOT,,,,,,,,+\n+,3,W\n",
                &["no CAERO1 301"],
            ),
            (
                "AECOMP,W,CAERO,101\nMONPNT1,ROOT,,,,,,,,+\n+,3,W,9\n",
                &["CP = 9"],
            ),
            ("AECOMP,W,SET1,1\n", &["mon.bdf:12", "LISTTYPE", "SET1"]),
        ] {
            let e = resolve(bulk).unwrap_err();
            for w in words {
                assert!(e.contains(w), "{w}: {e}");
            }
        }
    }

    #[test]
    fn loads_about_the_point_by_hand() {
        // 10 N up at (1, 2, 0) and 4 N up at (1, -1, 0) about (0, 0, 0): Fz 14, Mx = 2*10 - 1*4 = 16,
        // My = -(1*10 + 1*4) = -14; only 3, 4 and 5 asked; in axes turned 90 deg about z (x' = y, y' = -x)
        let f = [
            (Vec3::new(1.0, 2.0, 0.0), Vec3::new(0.0, 0.0, 10.0)),
            (Vec3::new(1.0, -1.0, 0.0), Vec3::new(0.0, 0.0, 4.0)),
        ];
        let axes = Components::parse("345").unwrap();
        let l = integrated_loads(&Vec3::zeros(), &Mat3::identity(), axes, f);
        assert_eq!(l, [0.0, 0.0, 14.0, 16.0, -14.0, 0.0]);
        let turned = Mat3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        let l = integrated_loads(&Vec3::zeros(), &turned, Components::ALL, f);
        assert_eq!(l, [0.0, 0.0, 14.0, -14.0, -16.0, 0.0]);
    }
}
