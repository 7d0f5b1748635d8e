//! A deck's aerodynamic model (CAERO1 panels, AERO/AEROS, splines; `model::aero_deck`) as the lattice case the
//! rest of flexrom runs: the `flexrom aero` case text (one `[[surface]]` per CAERO1, flat plate, divisions as
//! Nastran has them), the `[[ride]]`-equivalent rigid-bar riding (each panel on the grids of its splines' SET1),
//! and the spline matrices of each panel (`aero::spline`).
//!
//! A case's `[[deck_surface]]` tables ([`DeckAirfoil`]) add camber lines and polars to named surfaces, and may
//! join consecutive CAERO1 that meet edge to edge into one lattice surface ([`surface_groups`]).
//!
//! One writer serves every use: [`lattice_case_toml`] writes the case text, which [`aero_case_from_deck`]
//! parses with the TOML case's own reader (so a deck's lattice and the exported file are the same case) and
//! `flexrom aero --export-case` writes out. A panel becomes the surface `caero<EID>` with its leading edge from
//! point 1 to point 4 and its trailing edge from 2 to 3 (basic frame = body frame `b`); equal divisions become
//! `panels_span` / `panels_chord`; spanwise AEFACT fractions become one outline segment per box strip (one
//! panel each, exactly the Nastran box edges); chordwise AEFACT fractions must be equal or full-cosine steps
//! (the lattice's chordwise spacings), anything else is refused by name. The splines' USAGE (FORCE, DISP, BOTH)
//! is read and not used (one map serves both directions). A panel whose boxes all belong to one AESURF is an
//! all-moving surface: its `[surface.hinge]` is the y axis of the AESURF's CID1 (positive deflection trailing edge
//! down, as Nastran's); one whose aft chordwise box rows over its whole span are an AESURF's boxes is a
//! trailing-edge flap on the same axis (`flap_chord_fraction`: the hinge on the box edge, the axis on it). AESURFs
//! over part of a panel's span, or boxes that are not its aft rows, are resolved (`model::aero_deck`) but not laid
//! into the lattice.

use crate::aero::spline::{RotationTerm, SplineError, SplineMatrix, beam_spline, plate_spline};
use crate::app::aero_case::AeroCase;
use crate::app::aeroelastic_case::Ride;
pub use crate::app::deck_surfaces::{DeckAirfoil, rides_of, surface_groups};
use crate::bdf::Location;
use crate::math::Vec3;
use crate::model::Model;
use crate::model::aero_deck::{AeroModel, AeroPanel, SplineKind, panel_frame};
use std::fmt::Write as _;
use std::path::Path;

/// Chordwise AEFACT fractions equal to a lattice spacing within this are taken as that spacing (AEFACT values
/// are written to 6-8 digits).
const SPACING_TOL: f64 = 1e-6;

/// Why a deck's aerodynamic model cannot become a lattice case.
#[derive(Debug, thiserror::Error)]
pub enum DeckAeroError {
    /// The deck could not be read.
    #[error(transparent)]
    Bdf(#[from] crate::bdf::BdfError),
    /// The deck is inconsistent (names the card).
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
    /// A MONPNT1 or AECOMP cannot be resolved (names the card and where it is).
    #[error(transparent)]
    Monitor(#[from] crate::model::aero_monitors::AeroMonitorError),
    /// The deck has no CAERO1.
    #[error("the deck has no CAERO1 panel: no lattice to build")]
    NoPanels,
    /// A panel the lattice cannot represent, or a value the case needs is missing.
    #[error("{loc}: {card} {id}: {msg}")]
    Card {
        /// Where the card is.
        loc: Location,
        /// The card name.
        card: &'static str,
        /// Its id.
        id: u32,
        /// What is wrong.
        msg: String,
    },
    /// The case text written from the deck was refused by the case reader.
    #[error("the lattice case built from the deck: {0}")]
    Case(#[from] crate::aero::AeroError),
    /// A case's `[[deck_surface]]` names a surface the deck does not have.
    #[error(
        "deck_surface[{entry}].surfaces: {name:?} is not a surface of the deck (its CAERO1 panels are the surfaces \
         caero<EID>)"
    )]
    Surface {
        /// The index of the `[[deck_surface]]` table.
        entry: usize,
        /// The name.
        name: String,
    },
    /// A `[[deck_surface]]` join the lattice cannot make.
    #[error("deck_surface[{entry}]: join: {msg}")]
    Join {
        /// The index of the `[[deck_surface]]` table.
        entry: usize,
        /// Why.
        msg: String,
    },
    /// A spline cannot be built from its grids.
    #[error("{loc}: {card} {id}: {source}")]
    Spline {
        /// Where the spline card is.
        loc: Location,
        /// SPLINE1, SPLINE2 or SPLINE4.
        card: &'static str,
        /// Its id.
        id: u32,
        /// Why.
        source: SplineError,
    },
}

/// The flight condition written into the case's `[flow]` when the deck has none (AERO VELOCITY, RHOREF):
/// speed [m/s], density [kg/m^3], angle of attack [deg].
#[derive(Debug, Clone, Copy)]
pub struct DeckFlow {
    /// Speed [m/s] (used when AERO has no VELOCITY).
    pub speed_m_s: f64,
    /// Density [kg/m^3] (used when the deck has no AERO).
    pub density_kg_m3: f64,
    /// Angle of attack [deg].
    pub alpha_deg: f64,
}

/// The lattice surface name of panel `p`.
pub fn surface_name(p: &AeroPanel) -> String {
    format!("caero{}", p.id)
}

fn point(p: &Vec3) -> String {
    format!("[{:?}, {:?}, {:?}]", p.x, p.y, p.z)
}

/// The chordwise spacing of a panel (`"uniform"` or `"cosine"`), or the error naming it.
fn chord_spacing(p: &AeroPanel) -> Result<&'static str, DeckAeroError> {
    use crate::aero::geometry::Spacing;
    let n = p.n_chord();
    for (spacing, name) in [(Spacing::Uniform, "uniform"), (Spacing::Cosine, "cosine")] {
        let f = spacing.fractions(n);
        if p.chord_equal
            || f.iter()
                .zip(&p.chord_fractions)
                .all(|(a, b)| (a - b).abs() <= SPACING_TOL)
        {
            return Ok(name);
        }
    }
    Err(DeckAeroError::Card {
        loc: p.loc.clone(),
        card: "CAERO1",
        id: p.id,
        msg: format!(
            "chordwise divisions {:?} (LCHORD): the lattice has equal or full-cosine chordwise steps only",
            p.chord_fractions
        ),
    })
}

/// The `flexrom aero` case text of a deck's aerodynamic model (see the module documentation); `[flow]` from
/// AERO (VELOCITY, RHOREF), else `flow`; `[reference]` from AEROS (REFS, REFC, REFB), else the panels'
/// planform area, AERO's REFC and the panels' span (twice it with SYMXZ = 1).
pub fn lattice_case_toml(
    aero: &AeroModel,
    flow: &DeckFlow,
    title: &str,
) -> Result<String, DeckAeroError> {
    lattice_case_toml_with(aero, flow, title, &[])
}

/// [`lattice_case_toml`] with the camber lines and polars of `airfoils` in their surfaces' tables (a surface named
/// by several: the last one's file of each kind). Every named surface must be a panel's (else
/// [`DeckAeroError::Surface`]).
pub fn lattice_case_toml_with(
    aero: &AeroModel,
    flow: &DeckFlow,
    title: &str,
    airfoils: &[DeckAirfoil],
) -> Result<String, DeckAeroError> {
    if aero.panels.is_empty() {
        return Err(DeckAeroError::NoPanels);
    }
    let names: Vec<String> = aero.panels.iter().map(surface_name).collect();
    for (i, a) in airfoils.iter().enumerate() {
        if let Some(n) = a.surfaces.iter().find(|n| !names.contains(n)) {
            return Err(DeckAeroError::Surface {
                entry: i,
                name: n.clone(),
            });
        }
    }
    let r = &aero.reference;
    let area = r.area_m2.unwrap_or_else(|| {
        aero.panels
            .iter()
            .map(|p| {
                let [p1, p2, p3, p4] = p.corners;
                0.5 * ((p3 - p1).cross(&(p4 - p2))).norm()
            })
            .sum()
    });
    let span = r.span_m.unwrap_or_else(|| {
        let ys = aero
            .panels
            .iter()
            .flat_map(|p| p.corners.iter().map(|c| c.y));
        let (lo, hi) = ys.fold((f64::MAX, f64::MIN), |(a, b), y| (a.min(y), b.max(y)));
        if r.symmetric_xz {
            2.0 * hi.abs().max(lo.abs())
        } else {
            hi - lo
        }
    });
    let mut t = String::new();
    let _ = writeln!(
        t,
        "# The vortex lattice flexrom built from the deck's CAERO1 panels (flat plates; basic frame = body frame)."
    );
    let _ = writeln!(t, "title = {:?}", title);
    let _ = writeln!(t, "\n[flow]");
    let _ = writeln!(
        t,
        "speed_m_s = {:?}",
        r.velocity_m_s.unwrap_or(flow.speed_m_s)
    );
    let _ = writeln!(
        t,
        "density_kg_m3 = {:?}",
        r.density_kg_m3.unwrap_or(flow.density_kg_m3)
    );
    let _ = writeln!(t, "alpha_deg = {:?}", flow.alpha_deg);
    let _ = writeln!(t, "\n[reference]");
    let _ = writeln!(
        t,
        "area_m2 = {area:?}\nchord_m = {:?}\nspan_m = {span:?}",
        r.chord_m
    );
    let _ = writeln!(t, "\n[run]\nmode = \"steady\"");
    for group in surface_groups(aero, airfoils)? {
        let k = group[0];
        let p = &aero.panels[k];
        let spacing = chord_spacing(p)?;
        let members: Vec<&AeroPanel> = group.iter().map(|&m| &aero.panels[m]).collect();
        let (mut le, mut te, mut counts) = (Vec::new(), Vec::new(), Vec::new());
        if members.iter().all(|m| m.span_equal) {
            for (n, m) in members.iter().enumerate() {
                let [p1, p2, p3, p4] = m.corners;
                if n == 0 {
                    le.push(p1);
                    te.push(p2);
                }
                le.push(p4);
                te.push(p3);
                counts.push(m.n_span());
            }
        } else {
            // one segment per box strip (one panel each): exactly the Nastran box edges
            for (n, m) in members.iter().enumerate() {
                let from = usize::from(n > 0);
                le.extend(m.span_fractions[from..].iter().map(|&e| m.point(0.0, e)));
                te.extend(m.span_fractions[from..].iter().map(|&e| m.point(1.0, e)));
                counts.extend(std::iter::repeat_n(1, m.n_span()));
            }
        }
        let counts = if counts.len() == 1 {
            counts[0].to_string()
        } else {
            format!(
                "[{}]",
                counts
                    .iter()
                    .map(|c| c.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        let list = |v: &[Vec3]| v.iter().map(point).collect::<Vec<_>>().join(", ");
        let _ = writeln!(t, "\n[[surface]]");
        let _ = writeln!(t, "name = {:?}", surface_name(p));
        let _ = writeln!(t, "leading_edge_m = [{}]", list(&le));
        let _ = writeln!(t, "trailing_edge_m = [{}]", list(&te));
        let _ = writeln!(t, "panels_span = {counts}");
        let _ = writeln!(t, "panels_chord = {}", p.n_chord());
        let _ = writeln!(t, "spacing_span = \"uniform\"");
        let _ = writeln!(t, "spacing_chord = \"{spacing}\"");
        let name = &names[k];
        let files = |f: fn(&DeckAirfoil) -> &Option<std::path::PathBuf>| {
            airfoils
                .iter()
                .filter(|a| a.surfaces.contains(name))
                .filter_map(|a| f(a).as_ref())
                .next_back()
        };
        if let Some(c) = files(|a| &a.camber_file) {
            let _ = writeln!(t, "camber_file = {:?}", c.display().to_string());
        }
        if let Some(c) = files(|a| &a.polar_file) {
            let _ = writeln!(t, "polar_file = {:?}", c.display().to_string());
        }
        // the same control over the same rows of every panel of the surface (one panel unless joined)
        let hinged = aero.hinged_control(k).filter(|(c, row)| {
            group[1..].iter().all(|&m| {
                aero.hinged_control(m)
                    .is_some_and(|(cm, rm)| cm.id == c.id && rm == *row)
            })
        });
        if let Some((c, row)) = hinged {
            let a = c.hinge_system.origin;
            let y: Vec3 = c.hinge_system.axes.column(1).into();
            if row == 0 {
                let _ = writeln!(t, "# all-moving: AESURF {} {}", c.id, c.label);
            } else {
                let _ = writeln!(
                    t,
                    "# trailing-edge flap, the aft {} of {} chordwise boxes: AESURF {} {}",
                    p.n_chord() - row,
                    p.n_chord(),
                    c.id,
                    c.label
                );
            }
            let _ = writeln!(t, "[surface.hinge]");
            let _ = writeln!(t, "axis_a_m = {}", point(&a));
            let _ = writeln!(t, "axis_b_m = {}", point(&(a + y)));
            if row > 0 {
                // the lattice's own chordwise fraction of the hinge row (the deck's is that within SPACING_TOL)
                let xi = if spacing == "cosine" {
                    crate::aero::geometry::Spacing::Cosine
                } else {
                    crate::aero::geometry::Spacing::Uniform
                }
                .fractions(p.n_chord())[row];
                let _ = writeln!(t, "flap_chord_fraction = {:?}", 1.0 - xi);
            }
        }
    }
    Ok(t)
}

/// The aero case of a deck's aerodynamic model (the text of [`lattice_case_toml`] read as a case file in
/// `dir`).
pub fn aero_case_from_deck(
    aero: &AeroModel,
    flow: &DeckFlow,
    title: &str,
    dir: &Path,
) -> Result<AeroCase, DeckAeroError> {
    let text = lattice_case_toml(aero, flow, title)?;
    Ok(AeroCase::from_toml(&text, dir, title)?)
}

/// The `[[ride]]`-equivalent of a deck: per panel with splines, (its surface name, the grid ids of its
/// splines' sets); each corner then rides the nearest of them through a rigid bar.
pub fn deck_rides(aero: &AeroModel) -> Vec<Ride> {
    rides_of(
        aero,
        &(0..aero.panels.len()).map(|k| vec![k]).collect::<Vec<_>>(),
    )
}

/// The spline map of one panel: the structural grids it reads and `G` from their 6 displacements and rotations
/// each to the 3 displacements of every corner of the panel's corner grid (`AeroPanel::corner_grid` order;
/// basic frame). A corner covered by several splines takes the mean of their rows; a corner no spline covers
/// does not move (zero rows).
#[derive(Debug, Clone)]
pub struct PanelSpline {
    /// Index of the panel in `AeroModel::panels`.
    pub panel: usize,
    /// The grids (indices into `Model::grids`), the columns of `g` in blocks of 6.
    pub grids: Vec<usize>,
    /// The map.
    pub g: SplineMatrix,
    /// Corners no spline covers.
    pub uncovered: usize,
}

/// The spline map of every panel that has splines (see [`PanelSpline`]).
pub fn panel_splines(aero: &AeroModel, model: &Model) -> Result<Vec<PanelSpline>, DeckAeroError> {
    let mut out = Vec::new();
    for (k, panel) in aero.panels.iter().enumerate() {
        let splines: Vec<_> = aero.splines_of(k).collect();
        if splines.is_empty() {
            continue;
        }
        let corners = panel.corner_grid();
        let mut grids: Vec<usize> = Vec::new();
        for s in &splines {
            for g in &s.grids {
                if !grids.contains(&g.0) {
                    grids.push(g.0);
                }
            }
        }
        let col_of = |g: usize| grids.iter().position(|&x| x == g).expect("grid listed");
        let mut g = nalgebra::DMatrix::<f64>::zeros(3 * corners.len(), 6 * grids.len());
        let mut count = vec![0usize; corners.len()];
        let mut rotations: Vec<Vec<RotationTerm>> = vec![Vec::new(); corners.len()];
        let (origin, axes) = panel_frame(panel);
        for s in &splines {
            let idx = s.corner_indices(panel);
            let pts: Vec<Vec3> = idx.iter().map(|&c| corners[c]).collect();
            let gx: Vec<Vec3> = s.grids.iter().map(|n| model.grids[n.0].x).collect();
            let m = match s.kind {
                SplineKind::Plate { dz } => plate_spline(&gx, &pts, &origin, &axes, dz),
                SplineKind::Beam {
                    axis,
                    rotation_x,
                    rotation_y,
                } => beam_spline(&gx, &pts, &axis, &panel.chord_dir(), rotation_x, rotation_y),
            }
            .map_err(|source| DeckAeroError::Spline {
                loc: s.loc.clone(),
                card: s.card.name(),
                id: s.id,
                source,
            })?;
            for (row, &c) in idx.iter().enumerate() {
                count[c] += 1;
                rotations[c].extend(m.rotations[row].iter().map(|t| RotationTerm {
                    grid: col_of(s.grids[t.grid].0),
                    ..*t
                }));
                for (col, gn) in s.grids.iter().enumerate() {
                    let to = col_of(gn.0);
                    for a in 0..3 {
                        for b in 0..6 {
                            g[(3 * c + a, 6 * to + b)] += m.g[(3 * row + a, 6 * col + b)];
                        }
                    }
                }
            }
        }
        for (c, &n) in count.iter().enumerate() {
            if n > 1 {
                for a in 0..3 {
                    let mut row = g.row_mut(3 * c + a);
                    row /= n as f64;
                }
                for t in &mut rotations[c] {
                    t.weight /= n as f64;
                }
            }
        }
        out.push(PanelSpline {
            panel: k,
            grids,
            g: SplineMatrix { g, rotations },
            uncovered: count.iter().filter(|&&n| n == 0).count(),
        });
    }
    Ok(out)
}

/// A panel's spline map by grid id: the lattice surface it moves, the ids of its grids (the columns of `g` in
/// blocks of 6) and the map (see [`PanelSpline`]; basic frame).
#[derive(Debug, Clone)]
pub struct DeckSpline {
    /// The surface name (`caero<EID>`).
    pub surface: String,
    /// The grid ids.
    pub grid_ids: Vec<u32>,
    /// The map from the grids' 6 displacements and rotations each to the corners' 3 displacements.
    pub g: SplineMatrix,
    /// The spline cards behind the map, each named with its place in the deck (`SPLINE2 2001 (file:line)`),
    /// with the grid ids of its set.
    pub cards: Vec<(String, Vec<u32>)>,
}

impl DeckSpline {
    /// The spline card (named as in [`DeckSpline::cards`]) whose set holds grid `id`.
    pub fn card_of(&self, id: u32) -> &str {
        self.cards
            .iter()
            .find(|(_, ids)| ids.contains(&id))
            .map_or("its spline", |(name, _)| name.as_str())
    }
}

/// The spline maps of a deck's panels by grid id ([`panel_splines`] with the grids named by id). Every corner
/// of a panel with splines must lie in some spline's boxes (else the CAERO1 is named: its free corners would
/// not follow the structure).
pub fn deck_splines(aero: &AeroModel, model: &Model) -> Result<Vec<DeckSpline>, DeckAeroError> {
    panel_splines(aero, model)?
        .into_iter()
        .map(|ps| {
            let panel = &aero.panels[ps.panel];
            if ps.uncovered > 0 {
                return Err(DeckAeroError::Card {
                    loc: panel.loc.clone(),
                    card: "CAERO1",
                    id: panel.id,
                    msg: format!(
                        "{} of its {} lattice corners lie in no spline's boxes: a splined surface needs every \
                         corner covered (give the remaining boxes a SPLINE1/SPLINE2/SPLINE4, or ride on rigid \
                         bars: coupling = \"rigid\")",
                        ps.uncovered,
                        ps.g.n_points()
                    ),
                });
            }
            let cards = aero
                .splines_of(ps.panel)
                .map(|s| {
                    (
                        format!("{} {} ({})", s.card.name(), s.id, s.loc),
                        s.grid_ids.clone(),
                    )
                })
                .collect();
            Ok(DeckSpline {
                surface: surface_name(panel),
                grid_ids: ps.grids.iter().map(|&g| model.grids[g].id.0).collect(),
                g: ps.g,
                cards,
            })
        })
        .collect()
}

/// The lattice of an aeroelastic case file `case_path` whose `aero` is `"deck"` (or absent): from the CAERO1
/// panels of its decks (the `deck` key's `decks`, else the provenance of the ROM at `rom_path`), in the air of
/// its `[flight]`; with the deck's riding ([`deck_rides`]), symmetry plane (AEROS/AERO SYMXZ = 1) and, when
/// `splines`, the panels' spline maps ([`deck_splines`]; else none).
pub(crate) fn case_lattice(
    case_path: &Path,
    decks: &[std::path::PathBuf],
    rom_path: &Path,
    flight: &crate::app::aeroelastic_case_toml::RawFlight,
    airfoils: &[DeckAirfoil],
    splines: bool,
) -> Result<DeckLattice, crate::app::aeroelastic_case::CaseError> {
    use crate::app::aeroelastic_case::CaseError;
    let deck_error = |message: String| CaseError::DeckLattice {
        path: case_path.to_path_buf(),
        message,
    };
    let rom = if decks.is_empty() {
        Some(crate::app::rom_file::read_rom(rom_path)?)
    } else {
        None
    };
    let paths = crate::app::full_order_run::decks_of(case_path, decks, rom_path, rom.as_ref())?;
    let (aero, model, monitors) =
        read_deck_aero_monitors(&paths).map_err(|e| deck_error(e.to_string()))?;
    let r = &aero.reference;
    if r.symxz == -1 || r.symxy != 0 {
        return Err(deck_error(format!(
            "{}: AEROS/AERO SYMXZ = {}, SYMXY = {}: the lattice models a symmetric half model (SYMXZ = 1) or the \
             whole aircraft (SYMXZ = 0) in free air (SYMXY = 0) only",
            paths[0].display(),
            r.symxz,
            r.symxy
        )));
    }
    let flow = DeckFlow {
        speed_m_s: flight.speed_m_s,
        density_kg_m3: flight.density_kg_m3,
        alpha_deg: flight.alpha_deg,
    };
    let title = paths
        .first()
        .and_then(|p| p.file_stem())
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "deck".into());
    let dir = case_path.parent().unwrap_or(Path::new("."));
    if splines && airfoils.iter().any(|a| a.join) {
        return Err(CaseError::Config {
            path: case_path.to_path_buf(),
            key: "deck_surface".into(),
            message: "join = true makes several CAERO1 one lattice surface, and coupling = \"spline\" carries \
                      each CAERO1's own corners through its spline: join with rigid bars only"
                .into(),
        });
    }
    let groups = surface_groups(&aero, airfoils).map_err(|e| deck_error(e.to_string()))?;
    let case = lattice_case_toml_with(&aero, &flow, &title, airfoils)
        .and_then(|text| Ok(AeroCase::from_toml(&text, dir, &title)?))
        .map_err(|e| deck_error(format!("{}: {e}", paths[0].display())))?;
    let symmetric = aero.reference.symmetric_xz;
    let maps = if splines {
        deck_splines(&aero, &model).map_err(|e| deck_error(e.to_string()))?
    } else {
        Vec::new()
    };
    if splines && maps.is_empty() {
        return Err(CaseError::Config {
            path: case_path.to_path_buf(),
            key: "coupling".into(),
            message: format!(
                "\"spline\" carries the lattice through the deck's splines, and {} has no SPLINE1, SPLINE2 or \
                 SPLINE4 on its CAERO1 panels",
                paths[0].display()
            ),
        });
    }
    let monitors = crate::app::deck_monitors::lattice_monitors(&aero, &groups, &monitors);
    Ok((case, rides_of(&aero, &groups), symmetric, maps, monitors))
}

/// What [`case_lattice`] gives an aeroelastic case: the lattice case, the riding (surface, grid ids), whether
/// the deck is a half model (SYMXZ = 1), the spline maps (with spline coupling) and the MONPNT1 monitor points on
/// the lattice.
pub(crate) type DeckLattice = (
    AeroCase,
    Vec<Ride>,
    bool,
    Vec<DeckSpline>,
    Vec<crate::app::deck_monitors::DeckMonitor>,
);

/// Read decks and cross-reference their structure and aerodynamic model (no CAERO1: [`DeckAeroError::NoPanels`]).
pub fn read_deck_aero(paths: &[std::path::PathBuf]) -> Result<(AeroModel, Model), DeckAeroError> {
    read_deck_aero_monitors(paths).map(|(aero, model, _)| (aero, model))
}

/// [`read_deck_aero`] with the deck's MONPNT1 monitor points resolved against the panels
/// (`model::aero_monitors`).
pub fn read_deck_aero_monitors(
    paths: &[std::path::PathBuf],
) -> Result<
    (
        AeroModel,
        Model,
        Vec<crate::model::aero_monitors::AeroMonitor>,
    ),
    DeckAeroError,
> {
    let deck = crate::bdf::parse_files(paths)?;
    let model = Model::from_deck(&deck)?;
    let aero = AeroModel::from_deck(&deck, &model)?.ok_or(DeckAeroError::NoPanels)?;
    let monitors = crate::model::aero_monitors::aero_monitors(&deck, &model, &aero)?;
    Ok((aero, model, monitors))
}

/// Two flat CAERO1 panels of 2 x 2 boxes, one behind the other's span: the unit tests' deck.
#[cfg(test)]
pub(crate) const TEST_DECK: &str = "\
GRID,1,,0.,0.,0.
GRID,2,,0.,1.,0.
PAERO1,100
CAERO1,1000,100,0,2,2,,,1,+
+,-0.5,0.,0.,1.,-0.5,1.,0.,1.
CAERO1,2000,100,0,2,2,,,1,+
+,2.,0.,0.,1.,2.,1.,0.,1.
";

#[cfg(test)]
mod tests {
    use super::*;

    /// The test deck's aerodynamic model and a flow for it.
    fn fixture() -> (AeroModel, DeckFlow) {
        let deck = crate::bdf::parse_str(TEST_DECK, "t.bdf").unwrap();
        let model = Model::from_deck(&deck).unwrap();
        let aero = AeroModel::from_deck(&deck, &model).unwrap().unwrap();
        let flow = DeckFlow {
            speed_m_s: 10.0,
            density_kg_m3: 1.2,
            alpha_deg: 0.0,
        };
        (aero, flow)
    }

    fn text(airfoils: &[DeckAirfoil]) -> Result<String, DeckAeroError> {
        let (aero, flow) = fixture();
        lattice_case_toml_with(&aero, &flow, "t", airfoils)
    }

    #[test]
    fn airfoils_go_into_their_surfaces_tables() {
        let a = DeckAirfoil {
            surfaces: vec!["caero2000".into()],
            camber_file: Some("c.dat".into()),
            polar_file: Some("p.csv".into()),
            join: false,
        };
        let t = text(std::slice::from_ref(&a)).unwrap();
        let second = t.find("name = \"caero2000\"").unwrap();
        let (first, rest) = t.split_at(second);
        assert!(!first.contains("_file"), "{first}");
        assert!(rest.contains("camber_file = \"c.dat\""), "{rest}");
        assert!(rest.contains("polar_file = \"p.csv\""), "{rest}");
        // without airfoils: the plain writer's text
        assert_eq!(text(&[]).unwrap(), {
            let (aero, flow) = fixture();
            lattice_case_toml(&aero, &flow, "t").unwrap()
        });
        let bad = DeckAirfoil {
            surfaces: vec!["caero2000".into(), "wing".into()],
            ..a.clone()
        };
        let e = text(&[DeckAirfoil::default(), bad])
            .unwrap_err()
            .to_string();
        assert!(e.contains("deck_surface[1].surfaces: \"wing\""), "{e}");
    }
}
