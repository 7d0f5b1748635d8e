//! Deck -> [`Model`]: the cross-referencing stage. Coordinate systems are resolved, every grid
//! position is in the basic frame, every reference is checked, ids become dense indices
//! ([`NodeIndex`]). Masses are in kg after PARAM WTMASS. Frames: basic (`b`) throughout;
//! each grid keeps its displacement basis (CD) as a matrix whose columns are the CD axes in
//! basic components.

mod coords;
mod error;
mod id_spaces;
mod ids;
pub mod loads;
mod mass;
pub mod sections;
mod warnings;

pub use coords::CoordSystem;
pub use error::ModelError;
pub use ids::{GridId, NodeIndex};
pub use mass::MassProperties;

use crate::bdf::cards::{BeamCard, OffsetFrame, Orientation, Section, Station};
use crate::bdf::{Components, Deck, Issue, Location, Subcase};
use crate::math::{Mat3, Vec3};
use std::collections::HashMap;

/// A grid point.
#[derive(Debug, Clone)]
pub struct GridPoint {
    pub id: GridId,
    /// Position in the basic frame (m).
    pub x: Vec3,
    /// Displacement basis: columns are the CD system's axes at this grid, in basic components.
    pub cd_basis: Mat3,
    /// CD system id (0 = basic).
    pub cd: u32,
    /// Permanent single-point constraints (in the CD frame).
    pub ps: Components,
}

/// Material of a beam (MAT1): moduli in Pa, density in kg/m^3 (after WTMASS).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    pub id: u32,
    pub e: f64,
    pub g: f64,
    pub nu: f64,
    pub rho: f64,
}

/// Beam section properties along the element, from PBEAM, PBAR, PBEAML or PBARL. NSM is in
/// kg/m after WTMASS. `k1`, `k2`: shear area factors (None = shear-rigid).
#[derive(Debug, Clone, PartialEq)]
pub struct BeamProperty {
    pub id: u32,
    pub card: &'static str,
    /// Stations from end A (xb = 0) to end B (xb = 1); properties vary linearly in between.
    pub stations: Vec<Station>,
    pub k1: Option<f64>,
    pub k2: Option<f64>,
    pub material: Material,
}

impl BeamProperty {
    /// The section at fraction `s` (0 = end A, 1 = end B) of the length, interpolated linearly
    /// between stations.
    pub fn section_at(&self, s: f64) -> Section {
        let st = &self.stations;
        let k = st
            .windows(2)
            .position(|w| s <= w[1].xb)
            .unwrap_or(st.len() - 2);
        let (a, b) = (&st[k], &st[k + 1]);
        let t = if b.xb > a.xb {
            ((s - a.xb) / (b.xb - a.xb)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let l = |x: f64, y: f64| x + t * (y - x);
        let (p, q) = (a.section, b.section);
        Section {
            a: l(p.a, q.a),
            i1: l(p.i1, q.i1),
            i2: l(p.i2, q.i2),
            i12: l(p.i12, q.i12),
            j: l(p.j, q.j),
            nsm: l(p.nsm, q.nsm),
        }
    }

    /// Mass per length at fraction `s` (kg/m): rho A + NSM.
    pub fn mass_per_length_at(&self, s: f64) -> f64 {
        let sec = self.section_at(s);
        self.material.rho * sec.a + sec.nsm
    }

    /// True when the section changes along the element.
    pub fn is_tapered(&self) -> bool {
        self.stations
            .windows(2)
            .any(|w| w[0].section != w[1].section)
    }
}

/// A two-node beam (CBEAM or CBAR) with everything in the basic frame.
#[derive(Debug, Clone)]
pub struct BeamElement {
    pub id: u32,
    pub card: BeamCard,
    pub nodes: [NodeIndex; 2],
    /// Orientation vector (plane 1 = element x-y plane), basic components.
    pub orientation: Vec3,
    /// Rigid offsets from grid A / B to the beam ends, basic components (m).
    pub offset_a: Vec3,
    pub offset_b: Vec3,
    /// Released (pinned) components at A and B, element frame.
    pub pin_a: Components,
    pub pin_b: Components,
    /// Index into [`Model::beam_properties`].
    pub property: usize,
}

/// A concentrated mass (CONM2), in the basic frame, kg and kg m^2.
#[derive(Debug, Clone)]
pub struct PointMass {
    pub id: u32,
    pub node: NodeIndex,
    pub mass: f64,
    /// Offset from the grid to the mass centre, basic components (m).
    pub offset: Vec3,
    /// Inertia tensor about the mass centre, basic components.
    pub inertia: Mat3,
}

/// A rigid element: the listed components of the dependent grids follow the independent grid
/// rigidly (RBE2, RBAR, RBAR1).
#[derive(Debug, Clone)]
pub struct RigidLink {
    pub id: u32,
    pub card: &'static str,
    pub independent: NodeIndex,
    /// Dependent grids and their dependent components.
    pub dependent: Vec<(NodeIndex, Components)>,
    /// Components are in the basic frame (RBAR1) rather than the dependent grid's CD frame.
    pub components_in_basic: bool,
}

/// The cross-referenced structural model.
#[derive(Debug, Clone)]
pub struct Model {
    pub grids: Vec<GridPoint>,
    pub grid_index: HashMap<GridId, NodeIndex>,
    pub coords: HashMap<u32, CoordSystem>,
    pub beams: Vec<BeamElement>,
    pub beam_properties: Vec<BeamProperty>,
    pub masses: Vec<PointMass>,
    pub rigid: Vec<RigidLink>,
    pub loads: loads::LoadData,
    pub subcases: Vec<Subcase>,
    /// Mass scale factor PARAM WTMASS (already applied to every mass in the model).
    pub wtmass: f64,
    /// Requested number of modes per EIGRL set id.
    pub eigrl: HashMap<u32, Option<u32>>,
    pub warnings: Vec<String>,
    /// What the deck holds that flexrom reads past (from the reader and from cross-referencing):
    /// see [`Issue`]; the analysis commands refuse the ones their analysis needs.
    pub issues: Vec<Issue>,
}

fn check_unique<'a>(
    card: &'static str,
    items: impl Iterator<Item = (u32, &'a Location)>,
) -> Result<HashMap<u32, usize>, ModelError> {
    let mut seen: HashMap<u32, usize> = HashMap::new();
    let mut locs: Vec<&Location> = Vec::new();
    for (i, (id, loc)) in items.enumerate() {
        if let Some(&j) = seen.get(&id) {
            return Err(ModelError::Duplicate {
                card,
                id,
                loc: loc.clone(),
                first: locs[j].clone(),
            });
        }
        seen.insert(id, i);
        locs.push(loc);
    }
    Ok(seen)
}

impl Model {
    /// Cross-reference a deck.
    pub fn from_deck(deck: &Deck) -> Result<Model, ModelError> {
        let wtmass = deck.wtmass();
        let mut warnings = deck.warnings.clone();
        let mut issues = deck.issues.clone();
        check_unique("GRID", deck.grids.iter().map(|g| (g.id, &g.loc)))?;
        let (coords, positions) = coords::resolve(deck)?;
        let mut grids = Vec::with_capacity(deck.grids.len());
        let mut grid_index = HashMap::with_capacity(deck.grids.len());
        for (i, g) in deck.grids.iter().enumerate() {
            let cs = coords.get(&g.cd).ok_or(ModelError::MissingReference {
                card: "GRID",
                id: g.id,
                what: "coordinate system (CD)",
                target: g.cd,
                loc: g.loc.clone(),
            })?;
            let x = positions[i];
            grids.push(GridPoint {
                id: GridId(g.id),
                x,
                cd_basis: cs.basis_at(&x),
                cd: g.cd,
                ps: g.ps,
            });
            grid_index.insert(GridId(g.id), NodeIndex(i));
        }
        let node = |card: &'static str,
                    id: u32,
                    what: &'static str,
                    g: u32,
                    loc: &Location|
         -> Result<NodeIndex, ModelError> {
            grid_index
                .get(&GridId(g))
                .copied()
                .ok_or(ModelError::MissingReference {
                    card,
                    id,
                    what,
                    target: g,
                    loc: loc.clone(),
                })
        };

        id_spaces::check_elements(deck, &mut issues)?;
        id_spaces::check_unsupported_grids(&deck.unsupported, &grid_index, &mut issues);
        let mats = check_unique("MAT1", deck.mat1s.iter().map(|m| (m.id, &m.loc)))?;
        check_unique(
            "property",
            deck.pbeams
                .iter()
                .map(|p| (p.id, &p.loc))
                .chain(deck.pbars.iter().map(|p| (p.id, &p.loc)))
                .chain(deck.pshapes.iter().map(|p| (p.id, &p.loc))),
        )?;
        let material = |card: &'static str,
                        pid: u32,
                        mid: u32,
                        loc: &Location|
         -> Result<Material, ModelError> {
            let m = &deck.mat1s[*mats.get(&mid).ok_or(ModelError::MissingReference {
                card,
                id: pid,
                what: "material",
                target: mid,
                loc: loc.clone(),
            })?];
            Ok(Material {
                id: m.id,
                e: m.e,
                g: m.g,
                nu: m.nu,
                rho: m.rho * wtmass,
            })
        };
        let scale_nsm = |st: &[Station]| -> Vec<Station> {
            st.iter()
                .map(|s| Station {
                    xb: s.xb,
                    section: Section {
                        nsm: s.section.nsm * wtmass,
                        ..s.section
                    },
                })
                .collect()
        };
        let mut beam_properties = Vec::new();
        let mut prop_index: HashMap<u32, usize> = HashMap::new();
        for p in &deck.pbeams {
            let k = |v: f64| (v > 0.0).then_some(v);
            prop_index.insert(p.id, beam_properties.len());
            if p.offsets.iter().any(|v| *v != 0.0) {
                warnings.push(format!(
                    "{}: PBEAM {}: NSM and neutral-axis offsets (M1..N2) are ignored",
                    p.loc, p.id
                ));
            }
            beam_properties.push(BeamProperty {
                id: p.id,
                card: "PBEAM",
                stations: scale_nsm(&p.stations),
                k1: k(p.k1),
                k2: k(p.k2),
                material: material("PBEAM", p.id, p.mid, &p.loc)?,
            });
        }
        for p in &deck.pbars {
            prop_index.insert(p.id, beam_properties.len());
            let st = [
                Station {
                    xb: 0.0,
                    section: p.section,
                },
                Station {
                    xb: 1.0,
                    section: p.section,
                },
            ];
            beam_properties.push(BeamProperty {
                id: p.id,
                card: "PBAR",
                stations: scale_nsm(&st),
                k1: p.k1,
                k2: p.k2,
                material: material("PBAR", p.id, p.mid, &p.loc)?,
            });
        }
        for p in &deck.pshapes {
            let card = if p.bar { "PBARL" } else { "PBEAML" };
            let st = sections::shape_stations(p.shape, &p.stations).map_err(|msg| {
                ModelError::Invalid {
                    card,
                    id: p.id,
                    msg,
                    loc: p.loc.clone(),
                }
            })?;
            prop_index.insert(p.id, beam_properties.len());
            // Nastran derives shear factors for the library shapes; flexrom treats them as
            // shear-rigid unless given otherwise (stated in the inspect warnings).
            beam_properties.push(BeamProperty {
                id: p.id,
                card,
                stations: scale_nsm(&st),
                k1: None,
                k2: None,
                material: material(card, p.id, p.mid, &p.loc)?,
            });
        }

        let frame_vec = |f: OffsetFrame, v: &[f64; 3], g: NodeIndex| -> Vec3 {
            let v = Vec3::new(v[0], v[1], v[2]);
            match f {
                OffsetFrame::Basic => v,
                _ => grids[g.0].cd_basis * v,
            }
        };
        let mut beams = Vec::with_capacity(deck.beams.len());
        for b in &deck.beams {
            let card_name = match b.card {
                BeamCard::Cbar => "CBAR",
                BeamCard::Cbeam => "CBEAM",
            };
            let na = node(card_name, b.id, "grid (GA)", b.ga, &b.loc)?;
            let nb = node(card_name, b.id, "grid (GB)", b.gb, &b.loc)?;
            let property = *prop_index.get(&b.pid).ok_or(ModelError::MissingReference {
                card: card_name,
                id: b.id,
                what: "property",
                target: b.pid,
                loc: b.loc.clone(),
            })?;
            let pcard = beam_properties[property].card;
            if (b.card == BeamCard::Cbar) != matches!(pcard, "PBAR" | "PBARL") {
                return Err(ModelError::Invalid {
                    card: card_name,
                    id: b.id,
                    msg: format!("property {} is a {pcard}", b.pid),
                    loc: b.loc.clone(),
                });
            }
            let offset_a = frame_vec(b.offt[1], &b.wa, na);
            let offset_b = frame_vec(b.offt[2], &b.wb, nb);
            let invalid = |msg: String| ModelError::Invalid {
                card: card_name,
                id: b.id,
                msg,
                loc: b.loc.clone(),
            };
            let ea = grids[na.0].x + offset_a;
            let eb = grids[nb.0].x + offset_b;
            let axis = eb - ea;
            if axis.norm() <= 0.0 {
                return Err(invalid("the beam has zero length".into()));
            }
            let orientation = match b.orientation {
                Orientation::Vector(v) => frame_vec(b.offt[0], &v, na),
                Orientation::Grid(g0) => {
                    let n0 = node(card_name, b.id, "orientation grid (G0)", g0, &b.loc)?;
                    grids[n0.0].x - grids[na.0].x
                }
            };
            if orientation.cross(&axis).norm() <= 1e-9 * orientation.norm() * axis.norm() {
                return Err(invalid(
                    "the orientation vector is parallel to the beam axis".into(),
                ));
            }
            if matches!(b.offt[1], OffsetFrame::Element)
                || matches!(b.offt[2], OffsetFrame::Element)
            {
                return Err(invalid(
                    "offsets in the element system (OFFT with 'O') are not supported".into(),
                ));
            }
            beams.push(BeamElement {
                id: b.id,
                card: b.card,
                nodes: [na, nb],
                orientation,
                offset_a,
                offset_b,
                pin_a: b.pa,
                pin_b: b.pb,
                property,
            });
        }

        let mut masses = Vec::with_capacity(deck.conm2s.len());
        for m in &deck.conm2s {
            let n = node("CONM2", m.id, "grid", m.g, &m.loc)?;
            let gx = grids[n.0].x;
            let x = Vec3::new(m.x[0], m.x[1], m.x[2]);
            let [i11, i21, i22, i31, i32, i33] = m.inertia;
            let local = Mat3::new(i11, -i21, -i31, -i21, i22, -i32, -i31, -i32, i33);
            let (offset, inertia) = match m.cid {
                -1 => (x - gx, local),
                cid => {
                    let cs = coords
                        .get(&(cid as u32))
                        .ok_or(ModelError::MissingReference {
                            card: "CONM2",
                            id: m.id,
                            what: "coordinate system",
                            target: cid as u32,
                            loc: m.loc.clone(),
                        })?;
                    let q = cs.basis_at(&gx);
                    (q * x, q * local * q.transpose())
                }
            };
            if m.mass < 0.0 {
                return Err(ModelError::Invalid {
                    card: "CONM2",
                    id: m.id,
                    msg: "negative mass".into(),
                    loc: m.loc.clone(),
                });
            }
            masses.push(PointMass {
                id: m.id,
                node: n,
                mass: m.mass * wtmass,
                offset,
                inertia: inertia * wtmass,
            });
        }

        let mut rigid = Vec::new();
        for r in &deck.rbe2s {
            let indep = node("RBE2", r.id, "independent grid (GN)", r.gn, &r.loc)?;
            let mut dep = Vec::with_capacity(r.gm.len());
            for &g in &r.gm {
                dep.push((node("RBE2", r.id, "dependent grid (GM)", g, &r.loc)?, r.cm));
            }
            rigid.push(RigidLink {
                id: r.id,
                card: "RBE2",
                independent: indep,
                dependent: dep,
                components_in_basic: false,
            });
        }
        for r in &deck.rbars {
            let card = if r.rbar1 { "RBAR1" } else { "RBAR" };
            let a = node(card, r.id, "grid (GA)", r.ga, &r.loc)?;
            let b = node(card, r.id, "grid (GB)", r.gb, &r.loc)?;
            let (indep, dep) = if r.cna == Components::ALL && r.cma.is_empty() {
                (a, (b, r.cmb))
            } else if r.cnb == Components::ALL && r.cmb.is_empty() {
                (b, (a, r.cma))
            } else {
                return Err(ModelError::Invalid {
                    card,
                    id: r.id,
                    msg: format!(
                        "independent components split over both grids (CNA={}, CNB={}) are not supported",
                        r.cna, r.cnb
                    ),
                    loc: r.loc.clone(),
                });
            };
            rigid.push(RigidLink {
                id: r.id,
                card,
                independent: indep,
                dependent: vec![dep],
                components_in_basic: r.rbar1,
            });
        }

        let loads = loads::LoadData::from_deck(deck, &grid_index, &coords, &grids)?;
        let subcases = deck.case_control.effective_subcases();
        issues.extend(warnings::check_sets(deck, &loads));
        let mut eigrl = HashMap::new();
        check_unique("EIGRL", deck.eigrls.iter().map(|e| (e.sid, &e.loc)))?;
        for e in &deck.eigrls {
            eigrl.insert(e.sid, e.nd);
        }
        if !deck.pshapes.is_empty() {
            warnings.push(
                "PBEAML/PBARL sections are treated as shear-rigid (no shear factors derived)"
                    .into(),
            );
        }
        Ok(Model {
            grids,
            grid_index,
            coords,
            beams,
            beam_properties,
            masses,
            rigid,
            loads,
            subcases,
            wtmass,
            eigrl,
            warnings,
            issues,
        })
    }

    /// Dense index of a grid id.
    pub fn node(&self, id: GridId) -> Option<NodeIndex> {
        self.grid_index.get(&id).copied()
    }

    /// Mass properties of the whole model (basic frame).
    pub fn mass_properties(&self) -> MassProperties {
        mass::mass_properties(self)
    }

    /// Beam end positions (grid + offset) in the basic frame.
    pub fn beam_ends(&self, b: &BeamElement) -> (Vec3, Vec3) {
        (
            self.grids[b.nodes[0].0].x + b.offset_a,
            self.grids[b.nodes[1].0].x + b.offset_b,
        )
    }
}

#[cfg(test)]
mod tests;
