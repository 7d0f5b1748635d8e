//! Reading decks into a model and choosing the constraint set: shared by the subcommands.
//!
//! Reading is lenient: what flexrom reads past but does not model is an [`Issue`] of the model.
//! [`read_model`] (for `inspect`) refuses none of them; [`load_model`] (for the analyses)
//! refuses those that stop every analysis and prints the others as warnings; [`find_subcase`]
//! and [`choose_spc`] refuse those of the chosen subcase. With `--strict` (see [`set_strict`])
//! every issue is an error, as flexrom refused such decks before.

use crate::bdf::{Issue, Subcase};
use crate::fe::modes::ModesError;
use crate::model::{Model, unmodelled};
use crate::statics::StaticsError;
use anyhow::{Context, bail};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

static STRICT: AtomicBool = AtomicBool::new(false);

/// Make every [`Issue`] an error (the `--strict` flag of every command).
pub fn set_strict(on: bool) {
    STRICT.store(on, Ordering::Relaxed);
}

/// True under `--strict`.
pub fn strict() -> bool {
    STRICT.load(Ordering::Relaxed)
}

/// Read and cross-reference the decks; under `--strict` the first issue is an error.
pub fn read_model(decks: &[PathBuf]) -> anyhow::Result<(crate::bdf::Deck, Model)> {
    let deck = crate::bdf::parse_files(decks)?;
    let model = Model::from_deck(&deck).context("the deck is inconsistent")?;
    if strict()
        && let Some(i) = model.issues.first()
    {
        bail!("{i} (--strict)");
    }
    Ok((deck, model))
}

fn refuse(what: &str, blocking: &[&Issue]) -> anyhow::Result<()> {
    if blocking.is_empty() {
        return Ok(());
    }
    let list: Vec<String> = blocking.iter().map(|i| format!("  {i}")).collect();
    bail!(
        "{what} needs what flexrom does not model ({} finding(s)):\n{}",
        blocking.len(),
        list.join("\n")
    )
}

/// Read and cross-reference the decks for an analysis: findings that stop every analysis are
/// an error naming each; the others are printed to stderr as warnings, and so are the structural
/// cards the analysis leaves out.
pub fn load_model(decks: &[PathBuf]) -> anyhow::Result<Model> {
    let (_, model) = read_model(decks)?;
    if let Some(cards) = unmodelled::summary(&model.unmodelled_structure) {
        eprintln!(
            "warning: flexrom does not model the deck's {cards}: the analysis leaves their \
             stiffness and mass out"
        );
    }
    let blocking: Vec<&Issue> = model.issues.iter().filter(|i| i.blocks(None)).collect();
    refuse("the analysis", &blocking)?;
    for i in model
        .issues
        .iter()
        .filter(|i| i.scope == crate::bdf::Scope::Reading)
    {
        eprintln!("warning: {i}");
    }
    Ok(model)
}

/// The deck's unmodelled structural cards as the likely cause of a mechanism, or None when it
/// has none.
pub fn unmodelled_cause(model: &Model) -> Option<String> {
    unmodelled::summary(&model.unmodelled_structure).map(|cards| {
        format!("likely cause: the deck's cards {cards}, which flexrom does not model (their stiffness and mass are left out)")
    })
}

/// `err`, with [`unmodelled_cause`] added when `err` is a singular stiffness or a failed
/// eigensolution (what a structure held only by unmodelled cards gives).
pub fn name_unmodelled(model: &Model, err: anyhow::Error) -> anyhow::Error {
    let singular = err.chain().any(|e| {
        matches!(
            e.downcast_ref::<StaticsError>(),
            Some(StaticsError::Singular { .. })
        ) || e.downcast_ref::<ModesError>().is_some()
    });
    match unmodelled_cause(model) {
        Some(cause) if singular => err.context(cause),
        _ => err,
    }
}

/// Case-control subcase `id` of the deck, or an error naming the subcases it has, or the
/// findings that stop its analysis (a LOAD, SPC or MPC set flexrom cannot build).
pub fn find_subcase(model: &Model, id: u32) -> anyhow::Result<&Subcase> {
    let s = model
        .subcases
        .iter()
        .find(|s| s.id == id)
        .with_context(|| {
            format!(
                "--subcase {id}: no such subcase (the deck has {:?})",
                model.subcases.iter().map(|s| s.id).collect::<Vec<_>>()
            )
        })?;
    let blocking: Vec<&Issue> = model.issues.iter().filter(|i| i.blocks(Some(id))).collect();
    refuse(&format!("subcase {id}"), &blocking)?;
    Ok(s)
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
        find_subcase(model, sc.id)?;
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
