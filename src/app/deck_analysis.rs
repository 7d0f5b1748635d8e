//! The analyses a Nastran aeroelastic deck asks for (`model::aero_requests`) run by flexrom's own: `flexrom
//! stability DECK` (FMETHOD: the stability sweep of `stability_run` at each FLFACT density over its velocities,
//! reported as Nastran's flutter summary), `flexrom trim DECK` (TRIM: the clamped static aeroelastic solution
//! at the TRIM's dynamic pressure and angle of attack) and `flexrom fly DECK` (GUST: the time response to the
//! deck's gust, `app::deck_gust`).
//!
//! The case: a case TOML beside the deck (the deck's name with `.toml`), read by the case reader
//! ([`AeroelasticCase::from_file`]), adds what the deck lacks (the ROM, the wake length, tips, monitors); it must
//! name the deck in its `deck` key. Without one the case is the deck's own: its lattice, riding and symmetry plane
//! from its CAERO1 panels (`aero = "deck"`), clamped, no gravity, no structural damping, the ROM from `--rom`,
//! read by the same reader from the text [`deck_case_toml`] writes. The request then sets the flight condition
//! (speed, density, angle of attack) whatever the TOML's `[flight]` holds.

use crate::app::aeroelastic_case::{AeroelasticCase, CaseError};
use crate::app::stability_run::{StabilityError, stability};
use crate::bdf::Deck;
use crate::model::aero_requests::{
    AeroRequestError, FlutterRequest, TrimRequest, flutter_requests, trim_requests,
};
use crate::rom::model::ReducedModel;
use crate::stability::sweep::StabilityReport;
use std::path::{Path, PathBuf};

/// Why a deck's analysis could not be run.
#[derive(Debug, thiserror::Error)]
pub enum DeckAnalysisError {
    /// The deck could not be read.
    #[error(transparent)]
    Bdf(#[from] crate::bdf::BdfError),
    /// The request cannot be run (names the card).
    #[error(transparent)]
    Request(#[from] AeroRequestError),
    /// The case (beside the deck, or the deck's own) could not be built.
    #[error(transparent)]
    Case(#[from] CaseError),
    /// The stability sweep failed.
    #[error(transparent)]
    Stability(#[from] StabilityError),
    /// The deck asks for no analysis of this kind.
    #[error("{deck}: the deck asks for no {what}")]
    NoRequest {
        /// The deck.
        deck: PathBuf,
        /// "flutter analysis (FMETHOD =)", ...
        what: &'static str,
    },
    /// Several subcases ask for a trim; flexrom solves one.
    #[error(
        "{deck}: subcases {subcases:?} each ask for a TRIM: flexrom solves one trim per run; keep one subcase"
    )]
    SeveralTrims {
        /// The deck.
        deck: PathBuf,
        /// Their ids.
        subcases: Vec<u32>,
    },
    /// No ROM: neither `--rom` nor a case TOML beside the deck.
    #[error(
        "{deck}: the deck's analysis needs a ROM: give --rom FILE (flexrom fit {deck} --out FILE) or a case TOML \
         beside the deck ({beside}) with a `rom` key"
    )]
    NoRom {
        /// The deck.
        deck: String,
        /// The case file looked for.
        beside: String,
    },
    /// The case TOML beside the deck reads other decks.
    #[error("{case}: the case beside {deck} must name it in its `deck` key (it reads {decks:?})")]
    OtherDeck {
        /// The case file.
        case: String,
        /// The deck.
        deck: String,
        /// The decks the case names.
        decks: Vec<PathBuf>,
    },
    /// Several subcases ask for a gust response; flexrom flies one.
    #[error(
        "{deck}: subcases {subcases:?} each ask for a GUST: flexrom flies one gust per run; keep one subcase"
    )]
    SeveralGusts {
        /// The deck.
        deck: PathBuf,
        /// Their ids.
        subcases: Vec<u32>,
    },
    /// The deck's gust cannot be flown with the case (no time run, a gust of its own).
    #[error("{case}: {msg}")]
    GustCase {
        /// The case file (beside the deck, or where it would be).
        case: String,
        /// Why.
        msg: String,
    },
    /// The case beside a trim deck is a free aircraft's.
    #[error(
        "{0}: the case beside the deck is not clamped (flight.clamped): the deck's TRIM runs a clamped wing only"
    )]
    NotClamped(String),
}

/// True when `path` is a deck rather than a case TOML (any extension but `.toml`).
pub fn is_deck(path: &Path) -> bool {
    !path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
}

/// The case TOML looked for beside `deck`: the deck's name with `.toml`.
pub fn beside_case(deck: &Path) -> PathBuf {
    deck.with_extension("toml")
}

/// The case text of a deck without a case TOML beside it (see the module documentation): the ROM `rom`, the
/// lattice of the deck's CAERO1 panels, clamped, no gravity, no damping; the flight condition a placeholder
/// (speed and density positive: the request sets both).
pub fn deck_case_toml(deck: &Path, rom: &Path) -> String {
    let name = deck
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let title = deck
        .file_stem()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    format!(
        "title = {title:?}\nrom = {:?}\naero = \"deck\"\ndeck = [{name:?}]\n\n[flight]\nspeed_m_s = 1.0\n\
         density_kg_m3 = 1.0\ngravity = false\nclamped = true\nalpha_deg = 0.0\n\n[damping]\nratio = 0.0\n",
        rom.display().to_string()
    )
}

/// The case of `deck`: the case TOML beside it, else the deck's own (see the module documentation); `rom`
/// overrides the ROM.
pub fn deck_case(deck: &Path, rom: Option<&Path>) -> Result<AeroelasticCase, DeckAnalysisError> {
    let beside = beside_case(deck);
    if beside.is_file() {
        let case = AeroelasticCase::from_file(&beside, rom)?;
        let same = |p: &Path| match (p.canonicalize(), deck.canonicalize()) {
            (Ok(a), Ok(b)) => a == b,
            _ => p == deck,
        };
        if !case.decks.iter().any(|p| same(p)) {
            return Err(DeckAnalysisError::OtherDeck {
                case: beside.display().to_string(),
                deck: deck.display().to_string(),
                decks: case.decks.clone(),
            });
        }
        return Ok(case);
    }
    let rom = rom.ok_or_else(|| DeckAnalysisError::NoRom {
        deck: deck.display().to_string(),
        beside: beside.display().to_string(),
    })?;
    Ok(AeroelasticCase::from_text(
        &beside,
        &deck_case_toml(deck, rom),
        Some(rom),
    )?)
}

/// The stability sweep of one density of a flutter request.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DensityRun {
    /// Density ratio to AERO RHOREF.
    pub density_ratio: f64,
    /// Air density [kg/m^3].
    pub density_kg_m3: f64,
    /// The sweep over the request's velocities.
    pub report: StabilityReport,
}

/// A flutter request and its sweeps.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DeckFlutter {
    /// The request.
    pub request: FlutterRequest,
    /// One sweep per density.
    pub runs: Vec<DensityRun>,
}

/// The deck's flutter requests (or the refusal naming the card), or [`DeckAnalysisError::NoRequest`].
pub fn deck_flutter_requests(
    deck_path: &Path,
    deck: &Deck,
) -> Result<Vec<FlutterRequest>, DeckAnalysisError> {
    let r = flutter_requests(deck)?;
    if r.is_empty() {
        return Err(DeckAnalysisError::NoRequest {
            deck: deck_path.to_path_buf(),
            what: "flutter analysis (FMETHOD = in the case control, SOL 145)",
        });
    }
    Ok(r)
}

/// Run every flutter request of the deck at `deck_path` with `case` and `rom`: at each density of the request
/// the stability sweep over its velocities ([`stability`]).
pub fn run_deck_flutter(
    deck_path: &Path,
    case: &AeroelasticCase,
    rom: &ReducedModel,
) -> Result<Vec<DeckFlutter>, DeckAnalysisError> {
    let deck = crate::bdf::parse_files(&[deck_path])?;
    let requests = deck_flutter_requests(deck_path, &deck)?;
    let mut out = Vec::new();
    for request in requests {
        let mut runs = Vec::new();
        for r in &request.runs {
            let mut c = case.clone();
            c.air.density_kg_m3 = r.density_kg_m3;
            c.title = format!(
                "{}: FLUTTER {}, density ratio {}",
                case.title, request.flutter_id, r.density_ratio
            );
            runs.push(DensityRun {
                density_ratio: r.density_ratio,
                density_kg_m3: r.density_kg_m3,
                report: stability(&c, rom, &r.velocities_m_s)?,
            });
        }
        out.push(DeckFlutter { request, runs });
    }
    Ok(out)
}

/// One row of the flutter summary: a branch at a velocity, in Nastran's columns.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SummaryRow {
    /// Reduced frequency k = omega (REFC / 2) / V.
    pub kfreq: f64,
    /// 1 / k (infinite for a real root).
    pub inv_kfreq: f64,
    /// Velocity [m/s].
    pub velocity_m_s: f64,
    /// Damping g = 2 Re(s) / Im(s) (positive: unstable); for a real root (Im s = 0), Re(s) (REFC / 2) / V.
    pub damping: f64,
    /// Frequency [Hz].
    pub frequency_hz: f64,
    /// The root s = (Re, Im) [1/s, rad/s].
    pub eigenvalue: [f64; 2],
}

/// The summary rows of a sweep point: growth rate `re` [1/s], angular frequency `im` [rad/s] at `v` [m/s] with
/// the reference chord `refc` [m].
pub fn summary_row(re: f64, im: f64, v: f64, refc: f64) -> SummaryRow {
    let b = 0.5 * refc;
    let w = im.abs();
    let k = w * b / v;
    SummaryRow {
        kfreq: k,
        inv_kfreq: if k > 0.0 { 1.0 / k } else { f64::INFINITY },
        velocity_m_s: v,
        damping: if w > 0.0 { 2.0 * re / w } else { re * b / v },
        frequency_hz: w / (2.0 * std::f64::consts::PI),
        eigenvalue: [re, im],
    }
}

/// A number as Nastran prints it: `1.2345E+01`.
fn e4(x: f64) -> String {
    if !x.is_finite() {
        return format!("{:>11}", if x > 0.0 { "INF" } else { "NAN" });
    }
    let s = format!("{:.4e}", x);
    let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
    let e: i32 = e.parse().unwrap_or(0);
    format!("{m:>7}E{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
}

/// The flutter summary of the runs in Nastran's layout: per density, per branch (POINT), one line per velocity
/// with KFREQ, 1./KFREQ, VELOCITY [m/s], DAMPING (g), FREQUENCY [Hz] and the COMPLEX EIGENVALUE s [1/s].
pub fn flutter_summary(f: &DeckFlutter) -> String {
    let mut t = String::new();
    let q = &f.request;
    for run in &f.runs {
        for (p, b) in run.report.branches.iter().enumerate() {
            t.push_str(&format!(
                "                                  FLUTTER  SUMMARY  (FLUTTER {}, SUBCASE {})\n\
                 \x20 POINT = {:>3}    METHOD = {:<4}   MACH NUMBER = 0.0000    DENSITY RATIO = {}    DENSITY = {} KG/M**3\n\
                 \x20 BRANCH: {}\n\n\
                 \x20     KFREQ       1./KFREQ       VELOCITY       DAMPING      FREQUENCY        COMPLEX   EIGENVALUE\n",
                q.flutter_id,
                q.subcase,
                p + 1,
                q.method.name(),
                e4(run.density_ratio),
                e4(run.density_kg_m3),
                b.name
            ));
            for pt in &b.points {
                let r = summary_row(
                    pt.growth_rate_1_s,
                    pt.frequency_rad_s,
                    pt.speed_m_s,
                    q.reference_chord_m,
                );
                t.push_str(&format!(
                    "   {}    {}    {}    {}    {}    {}  {}\n",
                    e4(r.kfreq),
                    e4(r.inv_kfreq),
                    e4(r.velocity_m_s),
                    e4(r.damping),
                    e4(r.frequency_hz),
                    e4(r.eigenvalue[0]),
                    e4(r.eigenvalue[1])
                ));
            }
            t.push('\n');
        }
        for o in &run.report.onsets {
            t.push_str(&format!(
                "  {} near V = {:.4} m/s, {:.4} Hz ({}) at density ratio {}\n",
                o.kind,
                o.speed_m_s,
                o.frequency_rad_s / (2.0 * std::f64::consts::PI),
                o.branch,
                run.density_ratio
            ));
        }
        t.push('\n');
    }
    t
}

/// The flutter summary as CSV: one row per density, branch and velocity.
pub fn flutter_summary_csv(f: &[DeckFlutter]) -> String {
    let mut t = String::from(
        "flutter,subcase,density_ratio,density_kg_m3,point,velocity_m_s,kfreq,inv_kfreq,damping_g,frequency_hz,\
         eigenvalue_re_1_s,eigenvalue_im_rad_s,branch\n",
    );
    for d in f {
        for run in &d.runs {
            for (p, b) in run.report.branches.iter().enumerate() {
                for pt in &b.points {
                    let r = summary_row(
                        pt.growth_rate_1_s,
                        pt.frequency_rad_s,
                        pt.speed_m_s,
                        d.request.reference_chord_m,
                    );
                    t.push_str(&format!(
                        "{},{},{},{},{},{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},\"{}\"\n",
                        d.request.flutter_id,
                        d.request.subcase,
                        run.density_ratio,
                        run.density_kg_m3,
                        p + 1,
                        r.velocity_m_s,
                        r.kfreq,
                        r.inv_kfreq,
                        r.damping,
                        r.frequency_hz,
                        r.eigenvalue[0],
                        r.eigenvalue[1],
                        b.name
                    ));
                }
            }
        }
    }
    t
}

/// Write the runs into `out` (whole files or none): flutter_summary.txt ([`flutter_summary`]),
/// flutter_summary.csv ([`flutter_summary_csv`]), flutter.json, and per request and density the files of
/// `stability_run::write_outputs` in `flutter<ID>_density<K>/` (K from 1 in the FLFACT's order).
pub fn write_deck_flutter(runs: &[DeckFlutter], out: &Path) -> Result<(), StabilityError> {
    std::fs::create_dir_all(out).map_err(|source| StabilityError::Write {
        path: out.display().to_string(),
        source,
    })?;
    let write = |name: &str, text: &[u8]| {
        let p = out.join(name);
        crate::output::write_atomic(&p, text).map_err(|source| StabilityError::Write {
            path: p.display().to_string(),
            source,
        })
    };
    let text: String = runs.iter().map(flutter_summary).collect();
    write("flutter_summary.txt", text.as_bytes())?;
    write("flutter_summary.csv", flutter_summary_csv(runs).as_bytes())?;
    let json = serde_json::to_string_pretty(runs).unwrap_or_default();
    write("flutter.json", json.as_bytes())?;
    for f in runs {
        for (k, r) in f.runs.iter().enumerate() {
            let dir = out.join(format!("flutter{}_density{}", f.request.flutter_id, k + 1));
            crate::app::stability_run::write_outputs(&r.report, &dir)?;
        }
    }
    Ok(())
}

/// The case of the deck at `deck_path` set to its one TRIM request (see `model::aero_requests::trim_requests`):
/// clamped, at the TRIM's speed sqrt(2 Q / RHOREF) [m/s], the AERO density and the ANGLEA angle of attack.
pub fn deck_trim_case(
    deck_path: &Path,
    rom: Option<&Path>,
) -> Result<(AeroelasticCase, TrimRequest), DeckAnalysisError> {
    let deck = crate::bdf::parse_files(&[deck_path])?;
    let mut requests = trim_requests(&deck)?;
    if requests.is_empty() {
        return Err(DeckAnalysisError::NoRequest {
            deck: deck_path.to_path_buf(),
            what: "static aeroelastic trim (TRIM = in the case control, SOL 144)",
        });
    }
    if requests.len() > 1 {
        return Err(DeckAnalysisError::SeveralTrims {
            deck: deck_path.to_path_buf(),
            subcases: requests.iter().map(|r| r.subcase).collect(),
        });
    }
    let t = requests.remove(0);
    let mut case = deck_case(deck_path, rom)?;
    if !case.clamped {
        return Err(DeckAnalysisError::NotClamped(
            case.path.display().to_string(),
        ));
    }
    case.set_speed(t.speed_m_s);
    case.air.density_kg_m3 = t.density_kg_m3;
    case.alpha_rad = t.alpha_rad;
    Ok((case, t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_columns() {
        // s = -0.5 + 20i 1/s at 40 m/s, chord 1 m: k = 20 * 0.5 / 40, g = 2 (-0.5) / 20
        let r = summary_row(-0.5, 20.0, 40.0, 1.0);
        assert_eq!((r.kfreq, r.inv_kfreq, r.damping), (0.25, 4.0, -0.05));
        assert!((r.frequency_hz - 20.0 / (2.0 * std::f64::consts::PI)).abs() < 1e-15);
        let real = summary_row(0.8, 0.0, 40.0, 1.0);
        assert_eq!((real.kfreq, real.damping), (0.0, 0.01));
        assert!(real.inv_kfreq.is_infinite());
        assert_eq!(e4(12.345), " 1.2345E+01");
        assert_eq!(e4(-0.0012345), "-1.2345E-03");
        assert!(is_deck(Path::new("a.bdf")) && !is_deck(Path::new("a.TOML")));
    }

    #[test]
    fn deck_case_text_reads_back() {
        let t = deck_case_toml(Path::new("dir/wing.bdf"), Path::new("/tmp/w.rom.json"));
        assert!(
            t.contains("deck = [\"wing.bdf\"]") && t.contains("clamped = true"),
            "{t}"
        );
        let v: toml::Value = toml::from_str(&t).unwrap();
        assert_eq!(v["rom"].as_str(), Some("/tmp/w.rom.json"));
    }
}
