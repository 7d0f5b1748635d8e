//! Reading decks into a model and choosing the constraint set: shared by the subcommands.

use crate::bdf::Subcase;
use crate::model::Model;
use anyhow::{Context, bail};
use std::path::PathBuf;

/// Read and cross-reference the decks.
pub fn load_model(decks: &[PathBuf]) -> anyhow::Result<Model> {
    let deck = crate::bdf::parse_files(decks)?;
    Model::from_deck(&deck).context("the deck is inconsistent")
}

/// Case-control subcase `id` of the deck, or an error naming the subcases it has.
pub fn find_subcase(model: &Model, id: u32) -> anyhow::Result<&Subcase> {
    model.subcases.iter().find(|s| s.id == id).with_context(|| {
        format!(
            "--subcase {id}: no such subcase (the deck has {:?})",
            model.subcases.iter().map(|s| s.id).collect::<Vec<_>>()
        )
    })
}

/// The constraint set to use: `--spc`, else the subcase's SPC, else the only SPC set of the
/// deck. Prints the choice to stderr when it was not given explicitly.
pub fn choose_spc(
    model: &Model,
    spc: Option<u32>,
    subcase: Option<u32>,
) -> anyhow::Result<Option<u32>> {
    if let Some(s) = spc {
        if !model.loads.spc_sets.contains_key(&s) {
            bail!(
                "--spc {s}: the deck has no SPC/SPC1 set {s} (sets: {:?})",
                model.loads.spc_sets.keys().collect::<Vec<_>>()
            );
        }
        return Ok(Some(s));
    }
    if let Some(id) = subcase {
        return Ok(find_subcase(model, id)?.spc);
    }
    if let Some(sc) = model.subcases.first()
        && sc.spc.is_some()
    {
        eprintln!(
            "constraints: SPC = {} of subcase {}",
            sc.spc.unwrap_or_default(),
            sc.id
        );
        return Ok(sc.spc);
    }
    match model.loads.spc_sets.len() {
        0 => Ok(None),
        1 => {
            let s = *model.loads.spc_sets.keys().next().unwrap_or(&0);
            eprintln!("constraints: SPC set {s} (the only one in the deck)");
            Ok(Some(s))
        }
        _ => bail!(
            "the deck has several SPC sets {:?} and no subcase selects one: give --spc ID",
            model.loads.spc_sets.keys().collect::<Vec<_>>()
        ),
    }
}
