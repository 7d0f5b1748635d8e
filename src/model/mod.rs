//! Deck -> [`Model`]: the cross-referencing stage. Coordinate systems are resolved, every grid
//! position is in the basic frame, every reference is checked, ids become dense indices
//! ([`NodeIndex`]). Masses are in kg after PARAM WTMASS. Frames: basic (`b`) throughout;
//! each grid keeps its displacement basis (CD) as a matrix whose columns are the CD axes in
//! basic components.
//!
//! This is the boundary between the file format and the mechanics: the cards are converted once
//! into the model's own types ([`Section`], [`DofSet`], [`BeamKind`], ...), one resolver per
//! card family (grids, beam properties, beams, point masses, rigid elements, loads and
//! constraints, case control), and no stage above this one reads a card.
//! The aerodynamic model (CAERO1, splines, AESURF) is cross-referenced on request, against a built model:
//! [`AeroModel::from_deck`] (`aero_deck`).

pub mod aero_deck;
pub mod aero_monitors;
pub mod aero_requests;
mod beams;
mod coords;
mod dof_set;
mod error;
mod grids;
pub mod gust_request;
mod id_spaces;
mod ids;
pub mod loads;
mod mass;
mod point_masses;
mod property;
mod references;
mod rigid;
pub mod sections;
pub mod unmodelled;
mod unread_points;
mod warnings;

pub use aero_deck::AeroModel;
pub use beams::{BeamElement, BeamKind};
pub use coords::CoordSystem;
pub use dof_set::DofSet;
pub use error::ModelError;
pub use grids::GridPoint;
pub use ids::{GridId, IdIndex, NodeIndex};
pub use mass::MassProperties;
pub use point_masses::PointMass;
pub use property::{BeamProperty, Material, Section, Station};
pub use rigid::RigidLink;

use crate::bdf::{CardList, Deck, Issue, Location, Subcase};
use crate::math::Vec3;
use rayon::prelude::*;
use rustc_hash::FxHashMap;
use std::collections::{BTreeMap, HashMap};

/// The cross-referenced structural model.
#[derive(Debug, Clone)]
pub struct Model {
    pub grids: Vec<GridPoint>,
    /// Position of every grid id in [`Model::grids`] (see [`Model::node`]).
    pub grid_index: IdIndex,
    pub coords: FxHashMap<u32, CoordSystem>,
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
    /// The deck's structural cards flexrom does not model (card name -> count; see [`unmodelled`]):
    /// the analyses leave their stiffness and mass out.
    pub unmodelled_structure: BTreeMap<String, usize>,
}

/// The position of every id in `items`, or the error naming the first id given twice (and
/// where it was given first).
fn check_unique<'a>(
    card: &'static str,
    items: impl Iterator<Item = (u32, &'a Location)> + Clone,
) -> Result<IdIndex, ModelError> {
    let (count, max_id) = items
        .clone()
        .fold((0usize, 0u32), |(n, m), (id, _)| (n + 1, m.max(id)));
    let mut seen = IdIndex::for_ids(count, max_id);
    for (i, (id, loc)) in items.clone().enumerate() {
        if let Some(j) = seen.insert(id, i) {
            let first = items.clone().nth(j).map(|(_, l)| l.clone());
            return Err(ModelError::Duplicate {
                card,
                id,
                loc: loc.clone(),
                first: first.unwrap_or_else(|| loc.clone()),
            });
        }
    }
    Ok(seen)
}

/// Items at or above this count are resolved in parallel.
const PARALLEL_ITEMS: usize = 8192;

/// `f` of every item, in order, in parallel for long lists; the error is the one of the first
/// item that fails, as a sequential loop would report it.
fn resolve_all<T: Sync, U: Send>(
    items: &[T],
    f: impl Fn(&T) -> Result<U, ModelError> + Sync,
) -> Result<Vec<U>, ModelError> {
    resolve_pieces(&[items], f)
}

/// [`resolve_all`] of the cards of a [`CardList`], piece after piece.
fn resolve_list<T: Sync, U: Send>(
    cards: &CardList<T>,
    f: impl Fn(&T) -> Result<U, ModelError> + Sync,
) -> Result<Vec<U>, ModelError> {
    let pieces: Vec<&[T]> = cards.pieces().collect();
    resolve_pieces(&pieces, f)
}

/// [`resolve_all`] of one sequence of items given as consecutive pieces.
fn resolve_pieces<T: Sync, U: Send>(
    pieces: &[&[T]],
    f: impl Fn(&T) -> Result<U, ModelError> + Sync,
) -> Result<Vec<U>, ModelError> {
    let total: usize = pieces.iter().map(|p| p.len()).sum();
    if total < PARALLEL_ITEMS {
        return pieces.iter().flat_map(|p| p.iter()).map(&f).collect();
    }
    // Where each piece starts in the whole sequence.
    let starts: Vec<usize> = pieces
        .iter()
        .scan(0, |at, p| {
            let start = *at;
            *at += p.len();
            Some(start)
        })
        .collect();
    // Written in place, in order (an indexed collect: no per-thread lists joined afterwards);
    // the results then become the items in the same allocation, or the first error in order.
    let mut results = Vec::with_capacity(total);
    crate::math::huge_pages::advise(&mut results);
    (0..total)
        .into_par_iter()
        .map(|k| {
            // The last piece starting at or before k holds item k (starts[0] = 0 <= k).
            let p = starts.partition_point(|&s| s <= k) - 1;
            f(&pieces[p][k - starts[p]])
        })
        .collect_into_vec(&mut results);
    results.into_iter().collect()
}

impl Model {
    /// Cross-reference a deck.
    pub fn from_deck(deck: &Deck) -> Result<Model, ModelError> {
        let wtmass = deck.wtmass();
        let mut warnings = deck.warnings.clone();
        let mut issues = deck.issues.clone();
        // The grids (index, coordinate systems, positions) and the element id spaces and
        // properties do not depend on each other: side by side. Errors are reported in the
        // order of a sequential pass (the grids' first).
        let (grid_side, element_side) = rayon::join(
            || -> Result<_, ModelError> {
                let grid_index = grids::index(deck)?;
                let coords = coords::resolve(deck, &grid_index)?;
                let grids = grids::resolve(deck, &coords)?;
                Ok((grid_index, coords, grids))
            },
            || -> Result<_, ModelError> {
                let mut element_issues = Vec::new();
                id_spaces::check_elements(deck, &mut element_issues)?;
                let mats = check_unique("MAT1", deck.mat1s.iter().map(|m| (m.id, &m.loc)))?;
                check_unique(
                    "property",
                    deck.pbeams
                        .iter()
                        .map(|p| (p.id, &p.loc))
                        .chain(deck.pbars.iter().map(|p| (p.id, &p.loc)))
                        .chain(deck.pshapes.iter().map(|p| (p.id, &p.loc))),
                )?;
                let mut property_warnings = Vec::new();
                let (beam_properties, prop_index) =
                    property::resolve(deck, &mats, wtmass, &mut property_warnings)?;
                Ok((
                    element_issues,
                    beam_properties,
                    prop_index,
                    property_warnings,
                ))
            },
        );
        let (grid_index, coords, grids) = grid_side?;
        let (element_issues, beam_properties, prop_index, property_warnings) = element_side?;
        issues.extend(element_issues);
        id_spaces::check_unsupported_grids(&deck.unsupported, &grid_index, &mut issues);
        warnings.extend(property_warnings);
        let beams = beams::resolve(deck, &grids, &grid_index, &beam_properties, &prop_index)?;
        let masses = point_masses::resolve(deck, &grids, &grid_index, &coords, wtmass)?;
        let rigid = rigid::resolve(deck, &grid_index)?;

        let loads = loads::LoadData::from_deck(deck, &grid_index, &coords, &grids, &mut issues)?;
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
            unmodelled_structure: deck
                .unsupported_counts
                .iter()
                .filter(|(name, _)| unmodelled::is_unmodelled_structure(name))
                .map(|(name, n)| (name.clone(), *n))
                .collect(),
        })
    }

    /// Dense index of a grid id.
    pub fn node(&self, id: GridId) -> Option<NodeIndex> {
        self.grid_index.get(id.0).map(NodeIndex)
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
