//! The aerodynamic model of a deck, cross-referenced: CAERO1 panels with their corner points in the basic
//! frame `b` [m] and their division fractions, the reference values of AERO/AEROS, the splines with their box
//! ranges and grid sets resolved, the control surfaces (AESURF) with their boxes. Every missing reference
//! (PAERO1, AEFACT, CP, SET1, grid, AELIST, CAERO) and every box outside its panel is an error naming the card,
//! its id and where it is.
//!
//! Geometry as Nastran has it: point 1 is the inboard leading edge, point 4 the outboard one (both in system CP);
//! the chords X12 and X43 run along the x axis of the aerodynamic system ACSID (of AEROS, else AERO; basic when
//! blank), so points 2 = 1 + X12 x_a and 3 = 4 + X43 x_a. Boxes are numbered from the panel's EID, chordwise
//! first: box `EID + i + n_chord j` is chordwise box i of spanwise strip j.
// `!(x > 0.0)` is meant: NaN must fail these checks too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::Model;
use super::coords::{CoordSystem, coord_lookup};
use super::error::ModelError;
use super::ids::NodeIndex;
use super::references::referenced;
use crate::bdf::Deck;
use crate::bdf::Location;
use crate::bdf::cards::{Aelist, Divisions, SplineBoxes, SplineCard};
use crate::bdf::cards::{CoordKind, Set1};
use crate::math::{Mat3, Vec3};
use std::collections::HashMap;

/// Fractions of AEFACT divisions must start at 0 and end at 1 within this (written to 6-8 digits).
const FRACTION_TOL: f64 = 1e-6;

/// One CAERO1 panel in the basic frame.
#[derive(Debug, Clone)]
pub struct AeroPanel {
    /// EID (also the first box id).
    pub id: u32,
    /// Corner points 1 (inboard LE), 2 (inboard TE), 3 (outboard TE), 4 (outboard LE) [m], basic frame.
    pub corners: [Vec3; 4],
    /// Spanwise box edges as fractions of the 1-4 edge (0 = point 1, 1 = point 4), increasing.
    pub span_fractions: Vec<f64>,
    /// Chordwise box edges as fractions of the chord (0 = leading edge, 1 = trailing edge), increasing.
    pub chord_fractions: Vec<f64>,
    /// True when the span fractions are equal steps (NSPAN given).
    pub span_equal: bool,
    /// True when the chord fractions are equal steps (NCHORD given).
    pub chord_equal: bool,
    /// Interference group.
    pub igid: u32,
    pub loc: Location,
}

impl AeroPanel {
    /// Spanwise box count.
    pub fn n_span(&self) -> usize {
        self.span_fractions.len() - 1
    }
    /// Chordwise box count.
    pub fn n_chord(&self) -> usize {
        self.chord_fractions.len() - 1
    }
    /// Number of boxes.
    pub fn n_boxes(&self) -> usize {
        self.n_span() * self.n_chord()
    }
    /// The (chordwise, spanwise) position of box `box_id`, if it is one of this panel's.
    pub fn box_position(&self, box_id: u32) -> Option<(usize, usize)> {
        let k = box_id.checked_sub(self.id)? as usize;
        (k < self.n_boxes()).then(|| (k % self.n_chord(), k / self.n_chord()))
    }
    /// Corner point [m] (basic frame) at chord fraction `xi` and span fraction `eta`.
    pub fn point(&self, xi: f64, eta: f64) -> Vec3 {
        let [p1, p2, p3, p4] = self.corners;
        let le = p1 + eta * (p4 - p1);
        let te = p2 + eta * (p3 - p2);
        le + xi * (te - le)
    }
    /// The lattice corner grid [m] (basic frame): index `i * (n_span + 1) + j`, i chordwise from the leading
    /// edge, j spanwise from point 1 (the layout of `aero::SurfaceGrid`).
    pub fn corner_grid(&self) -> Vec<Vec3> {
        let mut out = Vec::with_capacity((self.n_chord() + 1) * (self.n_span() + 1));
        for &xi in &self.chord_fractions {
            for &eta in &self.span_fractions {
                out.push(self.point(xi, eta));
            }
        }
        out
    }
    /// The corner-grid indices (see [`Self::corner_grid`]) of the corners of box (i chordwise, j spanwise).
    pub fn box_corner_indices(&self, i: usize, j: usize) -> [usize; 4] {
        let w = self.n_span() + 1;
        [
            i * w + j,
            (i + 1) * w + j,
            (i + 1) * w + j + 1,
            i * w + j + 1,
        ]
    }
    /// Unit chordwise direction (1 -> 2, or 4 -> 3 when X12 is zero).
    pub fn chord_dir(&self) -> Vec3 {
        let [p1, p2, p3, p4] = self.corners;
        let c = if (p2 - p1).norm() > 0.0 {
            p2 - p1
        } else {
            p3 - p4
        };
        c.normalize()
    }
    /// Unit normal of the panel (chord x span: the upper side for a left-to-right panel).
    pub fn normal(&self) -> Vec3 {
        let [p1, _, _, p4] = self.corners;
        self.chord_dir().cross(&(p4 - p1)).normalize()
    }
}

/// Reference values and flags of AERO and AEROS.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroReference {
    /// Reference chord [m] (AEROS REFC, else AERO REFC).
    pub chord_m: f64,
    /// Reference span [m] (AEROS REFB; the whole span of a half model).
    pub span_m: Option<f64>,
    /// Reference area [m^2] (AEROS REFS).
    pub area_m2: Option<f64>,
    /// AERO VELOCITY [m/s].
    pub velocity_m_s: Option<f64>,
    /// AERO RHOREF [kg/m^3].
    pub density_kg_m3: Option<f64>,
    /// SYMXZ = 1: symmetric about the x-z plane (a half model; the lattice adds the mirror image).
    pub symmetric_xz: bool,
    /// SYMXY != 0: a ground-effect or antisymmetric condition (not modelled by the lattice).
    pub symxy: i64,
    /// SYMXZ as given (-1: antisymmetric, not modelled by the lattice).
    pub symxz: i64,
}

/// The kind of a resolved spline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SplineKind {
    /// Infinite-plate spline (SPLINE1, SPLINE4) with the attachment flexibility DZ.
    Plate { dz: f64 },
    /// Beam spline (SPLINE2): the beam axis (unit vector, basic frame) and the rotations attached: about the
    /// spline x axis (DTHX >= 0) and about the beam axis (DTHY >= 0).
    Beam {
        axis: Vec3,
        rotation_x: bool,
        rotation_y: bool,
    },
}

/// A spline: its panel, the boxes it covers and the grids it reads.
#[derive(Debug, Clone)]
pub struct AeroSpline {
    pub id: u32,
    pub card: SplineCard,
    pub kind: SplineKind,
    /// Index of the panel in [`AeroModel::panels`].
    pub panel: usize,
    /// The boxes covered, as (chordwise, spanwise) positions in the panel.
    pub boxes: Vec<(usize, usize)>,
    /// The structural grids (indices into `Model::grids`), in SET1 order.
    pub grids: Vec<NodeIndex>,
    /// The grid ids, in the same order.
    pub grid_ids: Vec<u32>,
    pub loc: Location,
}

impl AeroSpline {
    /// The panel corner-grid indices (see [`AeroPanel::corner_grid`]) of the corners of its boxes, each once,
    /// increasing.
    pub fn corner_indices(&self, panel: &AeroPanel) -> Vec<usize> {
        let mut c: Vec<usize> = self
            .boxes
            .iter()
            .flat_map(|&(i, j)| panel.box_corner_indices(i, j))
            .collect();
        c.sort_unstable();
        c.dedup();
        c
    }
}

/// A control surface (AESURF).
#[derive(Debug, Clone)]
pub struct ControlSurface {
    pub id: u32,
    pub label: String,
    /// The hinge-line system CID1 (basic frame): its y axis is the hinge line.
    pub hinge_system: CoordSystem,
    /// The boxes, as (panel index, chordwise, spanwise).
    pub boxes: Vec<(usize, usize, usize)>,
    /// Deflection limits [rad].
    pub limits_rad: [f64; 2],
    pub loc: Location,
}

/// The cross-referenced aerodynamic model.
#[derive(Debug, Clone)]
pub struct AeroModel {
    pub panels: Vec<AeroPanel>,
    pub reference: AeroReference,
    pub splines: Vec<AeroSpline>,
    pub control_surfaces: Vec<ControlSurface>,
}

fn invalid(card: &'static str, id: u32, loc: &Location, msg: String) -> ModelError {
    ModelError::Invalid {
        card,
        id,
        msg,
        loc: loc.clone(),
    }
}

/// Equal fractions k / n.
fn equal(n: u32) -> Vec<f64> {
    (0..=n).map(|k| k as f64 / n as f64).collect()
}

impl AeroModel {
    /// Cross-reference the aerodynamic cards of `deck` against `model` (its grids and coordinate systems);
    /// `None` when the deck has no CAERO1.
    pub fn from_deck(deck: &Deck, model: &Model) -> Result<Option<AeroModel>, ModelError> {
        let a = &deck.aero;
        if a.caero1.is_empty() {
            return Ok(None);
        }
        let coords = &model.coords;
        let unique = |card: &'static str, items: Vec<(u32, &Location)>| {
            super::check_unique(card, items.into_iter())
        };
        unique("CAERO1", a.caero1.iter().map(|c| (c.id, &c.loc)).collect())?;
        unique("PAERO1", a.paero1.iter().map(|c| (c.id, &c.loc)).collect())?;
        unique("AEFACT", a.aefact.iter().map(|c| (c.id, &c.loc)).collect())?;
        unique("SET1", a.set1.iter().map(|c| (c.id, &c.loc)).collect())?;
        unique("AELIST", a.aelist.iter().map(|c| (c.id, &c.loc)).collect())?;
        unique("spline", a.splines.iter().map(|c| (c.id, &c.loc)).collect())?;
        unique("AESURF", a.aesurf.iter().map(|c| (c.id, &c.loc)).collect())?;
        for (card, n, loc) in [
            ("AERO", a.aero.len(), a.aero.get(1).map(|c| &c.loc)),
            ("AEROS", a.aeros.len(), a.aeros.get(1).map(|c| &c.loc)),
        ] {
            if n > 1 {
                return Err(invalid(
                    card,
                    0,
                    loc.expect("second card"),
                    format!("a second {card}: a deck has one"),
                ));
            }
        }
        let aero = a.aero.first();
        let aeros = a.aeros.first();
        let (acsid, acs_card, acs_loc) = match (aeros, aero) {
            (Some(s), _) => (s.acsid, "AEROS", &s.loc),
            (None, Some(s)) => (s.acsid, "AERO", &s.loc),
            (None, None) => (0, "CAERO1", &a.caero1[0].loc),
        };
        let acs = coord_lookup(coords, acs_card, 0, "ACSID", acsid, acs_loc)?;
        if acs.kind != CoordKind::Rectangular {
            return Err(invalid(
                acs_card,
                0,
                acs_loc,
                format!("ACSID {acsid} must be a rectangular system"),
            ));
        }
        let x_a: Vec3 = acs.axes.column(0).into();

        let aefact = |caero: &crate::bdf::cards::Caero1,
                      sid: u32,
                      what: &'static str|
         -> Result<Vec<f64>, ModelError> {
            let f = referenced(
                a.aefact.iter().find(|f| f.id == sid),
                "CAERO1",
                caero.id,
                what,
                sid,
                &caero.loc,
            )?;
            let v = &f.values;
            let ok = v.len() >= 2
                && v[0].abs() <= FRACTION_TOL
                && (v[v.len() - 1] - 1.0).abs() <= FRACTION_TOL
                && v.windows(2).all(|w| w[1] > w[0]);
            if !ok {
                return Err(invalid(
                    "AEFACT",
                    sid,
                    &f.loc,
                    format!(
                        "the divisions of CAERO1 {} must increase from 0 to 1 (found {v:?})",
                        caero.id
                    ),
                ));
            }
            let mut v = v.clone();
            let n = v.len();
            v[0] = 0.0;
            v[n - 1] = 1.0;
            Ok(v)
        };
        let mut panels = Vec::with_capacity(a.caero1.len());
        for c in &a.caero1 {
            referenced(
                a.paero1.iter().find(|p| p.id == c.pid),
                "CAERO1",
                c.id,
                "PAERO1",
                c.pid,
                &c.loc,
            )?;
            let cp = coord_lookup(coords, "CAERO1", c.id, "CP", c.cp, &c.loc)?;
            let (span_fractions, span_equal) = match c.span {
                Divisions::Equal(n) => (equal(n), true),
                Divisions::Aefact(id) => (aefact(c, id, "AEFACT (LSPAN)")?, false),
            };
            let (chord_fractions, chord_equal) = match c.chord {
                Divisions::Equal(n) => (equal(n), true),
                Divisions::Aefact(id) => (aefact(c, id, "AEFACT (LCHORD)")?, false),
            };
            let p1 = cp.to_basic(&c.p1);
            let p4 = cp.to_basic(&c.p4);
            let panel = AeroPanel {
                id: c.id,
                corners: [p1, p1 + c.x12 * x_a, p4 + c.x43 * x_a, p4],
                span_fractions,
                chord_fractions,
                span_equal,
                chord_equal,
                igid: c.igid,
                loc: c.loc.clone(),
            };
            let span = (p4 - p1) - x_a * (p4 - p1).dot(&x_a);
            if !(span.norm() > 0.0) {
                return Err(invalid(
                    "CAERO1",
                    c.id,
                    &c.loc,
                    "points 1 and 4 lie on one chordwise line: the panel has no span".into(),
                ));
            }
            panels.push(panel);
        }
        // Box ids are unique across the panels.
        let mut order: Vec<usize> = (0..panels.len()).collect();
        order.sort_by_key(|&k| panels[k].id);
        for w in order.windows(2) {
            let (p, q) = (&panels[w[0]], &panels[w[1]]);
            let last = p.id as u64 + p.n_boxes() as u64 - 1;
            if last >= q.id as u64 {
                return Err(invalid(
                    "CAERO1",
                    q.id,
                    &q.loc,
                    format!(
                        "its box ids {}..{} overlap those of CAERO1 {} ({}..{last})",
                        q.id,
                        q.id as u64 + q.n_boxes() as u64 - 1,
                        p.id,
                        p.id
                    ),
                ));
            }
        }
        let panel_of = |id: u32| panels.iter().position(|p| p.id == id);
        let set_grids = |s: &Set1| -> Result<(Vec<NodeIndex>, Vec<u32>), ModelError> {
            let mut g = Vec::with_capacity(s.ids.len());
            for &id in &s.ids {
                g.push(NodeIndex(referenced(
                    model.grid_index.get(id),
                    "SET1",
                    s.id,
                    "GRID",
                    id,
                    &s.loc,
                )?));
            }
            Ok((g, s.ids.clone()))
        };
        let aelist = |card: &'static str,
                      id: u32,
                      sid: u32,
                      loc: &Location|
         -> Result<&Aelist, ModelError> {
            referenced(
                a.aelist.iter().find(|l| l.id == sid),
                card,
                id,
                "AELIST",
                sid,
                loc,
            )
        };
        let mut splines = Vec::with_capacity(a.splines.len());
        for s in &a.splines {
            let card = match s.card {
                SplineCard::Spline1 => "SPLINE1",
                SplineCard::Spline2 => "SPLINE2",
                SplineCard::Spline4 => "SPLINE4",
            };
            let k = referenced(panel_of(s.caero), card, s.id, "CAERO1", s.caero, &s.loc)?;
            let p = &panels[k];
            let ids: Vec<u32> = match s.boxes {
                SplineBoxes::Range(b1, b2) => (b1..=b2).collect(),
                SplineBoxes::List(sid) => aelist(card, s.id, sid, &s.loc)?.ids.clone(),
            };
            let mut boxes = Vec::with_capacity(ids.len());
            for b in ids {
                boxes.push(p.box_position(b).ok_or_else(|| {
                    invalid(
                        card,
                        s.id,
                        &s.loc,
                        format!(
                            "box {b} is not one of CAERO1 {}'s boxes ({}..{})",
                            p.id,
                            p.id,
                            p.id as u64 + p.n_boxes() as u64 - 1
                        ),
                    )
                })?);
            }
            let set = referenced(
                a.set1.iter().find(|x| x.id == s.setg),
                card,
                s.id,
                "SET1",
                s.setg,
                &s.loc,
            )?;
            let (grids, grid_ids) = set_grids(set)?;
            let kind = match s.card {
                SplineCard::Spline2 => {
                    let axis = if s.cid == 0 {
                        // The panel's span direction, normal to the chord.
                        let c = p.chord_dir();
                        let span = p.corners[3] - p.corners[0];
                        (span - c * span.dot(&c)).normalize()
                    } else {
                        let cs = coord_lookup(coords, card, s.id, "CID", s.cid, &s.loc)?;
                        if cs.kind != CoordKind::Rectangular {
                            return Err(invalid(
                                card,
                                s.id,
                                &s.loc,
                                format!("CID {} must be a rectangular system", s.cid),
                            ));
                        }
                        cs.axes.column(1).into()
                    };
                    SplineKind::Beam {
                        axis,
                        rotation_x: s.dthx >= 0.0,
                        rotation_y: s.dthy >= 0.0,
                    }
                }
                _ => SplineKind::Plate { dz: s.dz },
            };
            splines.push(AeroSpline {
                id: s.id,
                card: s.card,
                kind,
                panel: k,
                boxes,
                grids,
                grid_ids,
                loc: s.loc.clone(),
            });
        }
        let mut control_surfaces = Vec::with_capacity(a.aesurf.len());
        for c in &a.aesurf {
            let hinge_system =
                coord_lookup(coords, "AESURF", c.id, "CID1", c.cid1, &c.loc)?.clone();
            let mut boxes = Vec::new();
            let lists = std::iter::once((c.cid1, c.alid1)).chain(c.cid2.zip(c.alid2));
            for (cid, alid) in lists {
                coord_lookup(coords, "AESURF", c.id, "CID", cid, &c.loc)?;
                for &b in &aelist("AESURF", c.id, alid, &c.loc)?.ids {
                    let found = panels
                        .iter()
                        .enumerate()
                        .find_map(|(k, p)| p.box_position(b).map(|(i, j)| (k, i, j)));
                    boxes.push(found.ok_or_else(|| {
                        invalid(
                            "AESURF",
                            c.id,
                            &c.loc,
                            format!("box {b} of AELIST {alid} is in no CAERO1"),
                        )
                    })?);
                }
            }
            control_surfaces.push(ControlSurface {
                id: c.id,
                label: c.label.clone(),
                hinge_system,
                boxes,
                limits_rad: c.limits_rad,
                loc: c.loc.clone(),
            });
        }
        let reference = AeroReference {
            chord_m: aeros
                .map(|s| s.refc)
                .or(aero.map(|s| s.refc))
                .unwrap_or(1.0),
            span_m: aeros.map(|s| s.refb),
            area_m2: aeros.map(|s| s.refs),
            velocity_m_s: aero.and_then(|s| s.velocity),
            density_kg_m3: aero.map(|s| s.rhoref),
            symxz: aeros
                .map(|s| s.symxz)
                .or(aero.map(|s| s.symxz))
                .unwrap_or(0),
            symmetric_xz: aeros.map(|s| s.symxz).or(aero.map(|s| s.symxz)) == Some(1),
            symxy: aeros
                .map(|s| s.symxy)
                .or(aero.map(|s| s.symxy))
                .unwrap_or(0),
        };
        Ok(Some(AeroModel {
            panels,
            reference,
            splines,
            control_surfaces,
        }))
    }

    /// The splines of panel `k`.
    pub fn splines_of(&self, k: usize) -> impl Iterator<Item = &AeroSpline> {
        self.splines.iter().filter(move |s| s.panel == k)
    }

    /// The control surface that moves panel `k` as a whole: the first AESURF whose boxes hold every box of the
    /// panel (an all-moving surface, turning about the y axis of its CID1). `None` when no AESURF covers it all.
    pub fn all_moving_control(&self, k: usize) -> Option<&ControlSurface> {
        self.hinged_control(k)
            .filter(|(_, row)| *row == 0)
            .map(|(c, _)| c)
    }

    /// The control surface that turns the aft part of panel `k` and the first chordwise box row it turns: the
    /// first AESURF whose boxes in the panel are exactly every box from some chordwise row `r` aft, over the
    /// whole span of the panel (`r = 0`: an all-moving surface; `r > 0`: a trailing-edge flap hinged on the box
    /// edge at `chord_fractions[r]`). `None` when no AESURF moves such a set of the panel's boxes (a part-span
    /// control, or boxes that are not the aft rows).
    pub fn hinged_control(&self, k: usize) -> Option<(&ControlSurface, usize)> {
        let p = &self.panels[k];
        let (nc, ns) = (p.n_chord(), p.n_span());
        self.control_surfaces.iter().find_map(|c| {
            let mut own: Vec<(usize, usize)> = c
                .boxes
                .iter()
                .filter(|b| b.0 == k)
                .map(|b| (b.1, b.2))
                .collect();
            own.sort_unstable();
            own.dedup();
            if own.is_empty() || !own.len().is_multiple_of(ns) {
                return None;
            }
            let row = nc - own.len() / ns;
            let aft = (row..nc).flat_map(|i| (0..ns).map(move |j| (i, j)));
            own.iter().copied().eq(aft).then_some((c, row))
        })
    }

    /// Per panel, the grid ids of its splines' sets (each once, in order of appearance): the grids its corners
    /// ride on through rigid bars.
    pub fn riding_grids(&self) -> Vec<Vec<u32>> {
        (0..self.panels.len())
            .map(|k| {
                let mut seen = HashMap::new();
                let mut out = Vec::new();
                for id in self.splines_of(k).flat_map(|s| s.grid_ids.iter()) {
                    if seen.insert(*id, ()).is_none() {
                        out.push(*id);
                    }
                }
                out
            })
            .collect()
    }
}

/// The plane frame of a panel: origin at point 1, columns chordwise, spanwise (in the plane, normal to the
/// chord) and normal unit vectors (basic frame).
pub fn panel_frame(p: &AeroPanel) -> (Vec3, Mat3) {
    let x = p.chord_dir();
    let z = p.normal();
    let y = z.cross(&x);
    (p.corners[0], Mat3::from_columns(&[x, y, z]))
}

#[cfg(test)]
mod tests {
    use super::*;

    const DECK: &str = "\
GRID,1,,0.,0.,0.
GRID,2,,0.,1.,0.
GRID,3,,0.,2.,0.
PAERO1,100
AEFACT,7,0.,0.25,1.
CAERO1,1000,100,0,,2,7,,1,+
+,-0.5,0.,0.,1.,-0.5,2.,0.,1.
SET1,10,1,THRU,3
SPLINE1,2000,1000,1000,1003,10
AELIST,20,1001,1003
AESURF,1,FLAP,0,20
AEROS,0,0,1.,4.,2.,1
";

    fn aero(text: &str) -> Result<Option<AeroModel>, ModelError> {
        let deck = crate::bdf::parse_str(text, "t.bdf").unwrap();
        let model = Model::from_deck(&deck).unwrap();
        AeroModel::from_deck(&deck, &model)
    }

    #[test]
    fn panel_boxes_and_corners() {
        let a = aero(DECK).unwrap().unwrap();
        let p = &a.panels[0];
        assert_eq!((p.n_chord(), p.n_span()), (2, 2));
        assert_eq!(p.span_fractions, vec![0.0, 0.25, 1.0]);
        // box 1003 = chordwise box 1 of strip 1
        assert_eq!(p.box_position(1003), Some((1, 1)));
        assert_eq!(p.box_position(1004), None);
        let g = p.corner_grid();
        // trailing edge, outboard: (0.5, 2, 0)
        assert!((g[2 * 3 + 2] - Vec3::new(0.5, 2.0, 0.0)).norm() < 1e-15);
        assert!((p.normal() - Vec3::z()).norm() < 1e-15);
        assert_eq!(a.splines[0].boxes.len(), 4);
        assert_eq!(a.control_surfaces[0].boxes, vec![(0, 1, 0), (0, 1, 1)]);
        assert!(a.reference.symmetric_xz);
        assert_eq!(a.reference.area_m2, Some(2.0));
        assert_eq!(a.riding_grids(), vec![vec![1, 2, 3]]);
    }

    #[test]
    fn an_aesurf_over_all_boxes_moves_the_panel() {
        // AELIST 20 holds boxes 1001 and 1003 of the four: a flap, not an all-moving panel
        let a = aero(DECK).unwrap().unwrap();
        assert!(a.all_moving_control(0).is_none());
        let all = DECK.replace("AELIST,20,1001,1003", "AELIST,20,1000,THRU,1003");
        let a = aero(&all).unwrap().unwrap();
        assert_eq!(
            a.all_moving_control(0).map(|c| c.label.as_str()),
            Some("FLAP")
        );
    }

    #[test]
    fn missing_references_name_the_card() {
        for (from, to, want) in [
            (
                "PAERO1,100",
                "PAERO1,101",
                "CAERO1 1000 references PAERO1 100",
            ),
            (
                "AEFACT,7,",
                "AEFACT,8,",
                "CAERO1 1000 references AEFACT (LSPAN) 7",
            ),
            (
                "CAERO1,1000,100,0,",
                "CAERO1,1000,100,9,",
                "CAERO1 1000 references CP 9",
            ),
            ("SET1,10,", "SET1,11,", "SPLINE1 2000 references SET1 10"),
            ("THRU,3", "THRU,4", "SET1 10 references GRID 4"),
            (
                "1000,1003,10",
                "1000,1004,10",
                "box 1004 is not one of CAERO1 1000's boxes",
            ),
            (
                "SPLINE1,2000,1000,",
                "SPLINE1,2000,1001,",
                "references CAERO1 1001",
            ),
            (
                "AELIST,20,1001,1003",
                "AELIST,20,1001,1009",
                "box 1009 of AELIST 20",
            ),
        ] {
            let text = DECK.replace(from, to);
            assert_ne!(text, DECK, "{from}");
            let e = aero(&text).unwrap_err().to_string();
            assert!(e.contains(want), "{e}");
            assert!(e.contains("t.bdf:"), "{e}");
        }
    }
}
