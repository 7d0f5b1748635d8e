//! `flexrom inspect`: what is in a deck.

use clap::Args;
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `flexrom inspect`.
#[derive(Debug, Args)]
pub struct InspectArgs {
    /// BDF files forming one deck (e.g. a model and its separate constraint file).
    #[arg(required = true)]
    pub decks: Vec<PathBuf>,
    /// Print one JSON document on stdout instead of the text report.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Counts {
    grids: usize,
    beams: usize,
    point_masses: usize,
    rigid_elements: usize,
    coordinate_systems: usize,
    beam_properties: usize,
    spc_sets: usize,
    load_sets: usize,
}

#[derive(Serialize)]
struct Report<'a> {
    files: Vec<String>,
    cards: &'a std::collections::BTreeMap<String, usize>,
    unsupported: &'a std::collections::BTreeMap<String, usize>,
    counts: Counts,
    mass: crate::model::MassProperties,
    subcases: Vec<crate::bdf::Subcase>,
    case_control_ignored: &'a [String],
    sol: Option<&'a str>,
    warnings: Vec<String>,
    /// What the deck holds that flexrom reads past, with what each one stops.
    issues: &'a [crate::bdf::Issue],
    /// Part superelements (counted, not read).
    parts: &'a [crate::bdf::Part],
}

/// Run `flexrom inspect`.
pub fn run(args: &InspectArgs) -> anyhow::Result<()> {
    let (deck, model) = super::deck::read_model(&args.decks)?;
    let mut mass = model.mass_properties();
    // Print a massless deck as 0, not -0.
    mass.total_kg += 0.0;
    for v in mass
        .cg_m
        .iter_mut()
        .chain(mass.inertia_cg_kgm2.iter_mut().flatten())
    {
        *v += 0.0;
    }
    let mut warnings = model.warnings.clone();
    warnings.extend(model.issues.iter().map(|i| match i.scope {
        crate::bdf::Scope::Reading => i.to_string(),
        crate::bdf::Scope::Analysis => format!("{i} [an analysis refuses this]"),
        crate::bdf::Scope::Subcase(id) => format!("{i} [an analysis of subcase {id} refuses this]"),
    }));
    let mut first: std::collections::HashMap<&str, &crate::bdf::Location> = Default::default();
    for c in &deck.unsupported {
        first.entry(c.name.as_str()).or_insert(&c.loc);
    }
    for (name, n) in &deck.unsupported_counts {
        let at = first
            .get(name.as_str())
            .map(|l| format!(" (first at {l})"))
            .unwrap_or_default();
        warnings.push(format!(
            "{n} {name} card(s) not supported by flexrom{at}: kept, but they have no effect"
        ));
    }
    if !deck.case_control.ignored.is_empty() {
        warnings.push(format!(
            "case control commands without effect: {}",
            deck.case_control.ignored.join(", ")
        ));
    }
    let mut load_ids: Vec<u32> = model
        .loads
        .nodal_sets
        .keys()
        .chain(model.loads.grav_sets.keys())
        .chain(model.loads.combinations.keys())
        .copied()
        .collect();
    load_ids.sort_unstable();
    load_ids.dedup();
    let report = Report {
        files: deck.files.iter().map(|f| f.display().to_string()).collect(),
        cards: &deck.card_counts,
        unsupported: &deck.unsupported_counts,
        counts: Counts {
            grids: model.grids.len(),
            beams: model.beams.len(),
            point_masses: model.masses.len(),
            rigid_elements: model.rigid.len(),
            coordinate_systems: model.coords.len() - 1,
            beam_properties: model.beam_properties.len(),
            spc_sets: model.loads.spc_sets.len(),
            load_sets: load_ids.len(),
        },
        mass,
        subcases: model.subcases.clone(),
        case_control_ignored: &deck.case_control.ignored,
        sol: deck.case_control.sol.as_deref(),
        warnings,
        issues: &model.issues,
        parts: &deck.parts,
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    println!("deck: {}", report.files.join(", "));
    println!("\ncards ({} in all):", deck.card_total());
    for (name, n) in report.cards {
        let mark = if report.unsupported.contains_key(name) {
            "  (unsupported)"
        } else {
            ""
        };
        println!("  {name:<10} {n:>9}{mark}");
    }
    let c = &report.counts;
    println!(
        "\nmodel: {} grids, {} beams, {} point masses, {} rigid elements, {} coordinate systems, {} SPC sets, {} load sets",
        c.grids,
        c.beams,
        c.point_masses,
        c.rigid_elements,
        c.coordinate_systems,
        c.spc_sets,
        load_ids.len()
    );
    if report.subcases.is_empty() {
        println!("subcases: none (bulk data only)");
    }
    for s in &report.subcases {
        let opt = |v: Option<u32>| v.map(|x| x.to_string()).unwrap_or_else(|| "-".into());
        println!(
            "subcase {:>4}: LOAD = {:<6} SPC = {:<6} {}",
            s.id,
            opt(s.load),
            opt(s.spc),
            s.label.as_deref().or(s.title.as_deref()).unwrap_or("")
        );
        let requests: Vec<String> = [
            ("TRIM", s.trim),
            ("FMETHOD", s.fmethod),
            ("GUST", s.gust),
            ("DLOAD", s.dload),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.map(|v| format!("{k} = {v}")))
        .chain(s.analysis.iter().map(|a| format!("ANALYSIS = {a}")))
        .collect();
        if !requests.is_empty() {
            println!(
                "              aeroelastic requests: {}",
                requests.join(", ")
            );
        }
    }
    let m = &report.mass;
    println!(
        "\nmass properties (basic frame{}):",
        if model.wtmass != 1.0 {
            format!(", WTMASS = {}", model.wtmass)
        } else {
            String::new()
        }
    );
    println!(
        "  total mass   {:.6} kg  (point masses {:.6}, beams {:.6})",
        m.total_kg, m.point_mass_kg, m.beam_mass_kg
    );
    println!(
        "  CG           [{:+.6}, {:+.6}, {:+.6}] m",
        m.cg_m[0], m.cg_m[1], m.cg_m[2]
    );
    println!("  inertia about CG (kg m^2):");
    for row in &m.inertia_cg_kgm2 {
        println!("    [{:+.6e} {:+.6e} {:+.6e}]", row[0], row[1], row[2]);
    }
    for w in &report.warnings {
        println!("warning: {w}");
    }
    Ok(())
}
