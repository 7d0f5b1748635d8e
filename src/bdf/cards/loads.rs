//! Constraint and load cards: SPC, SPC1, FORCE, MOMENT, LOAD, GRAV.

use crate::bdf::error::{BdfError, FieldProblem, Location};
use crate::bdf::reader::{CardReader, Components};

/// One constrained grid of a set: components and enforced value (0 for SPC1).
#[derive(Debug, Clone, PartialEq)]
pub struct SpcEntry {
    pub grid: u32,
    pub components: Components,
    pub value: f64,
}

/// `SPC SID G1 C1 D1 G2 C2 D2` and `SPC1 SID C G1 G2 ... (THRU)`: single-point constraints of
/// set SID.
#[derive(Debug, Clone)]
pub struct Spc {
    pub sid: u32,
    pub entries: Vec<SpcEntry>,
    pub loc: Location,
}

impl Spc {
    pub fn read_spc(r: &CardReader) -> Result<Self, BdfError> {
        let sid = r.id(1, "SID")?;
        let mut entries = Vec::new();
        for (g, c, d) in [(2, 3, 4), (5, 6, 7)] {
            if g == 5 && (5..=7).all(|i| r.text(i).is_empty()) {
                break;
            }
            entries.push(SpcEntry {
                grid: r.id(g, if g == 2 { "G1" } else { "G2" })?,
                components: r.components_or(
                    c,
                    if c == 3 { "C1" } else { "C2" },
                    Components::NONE,
                )?,
                value: r.real_or(d, if d == 4 { "D1" } else { "D2" }, 0.0)?,
            });
        }
        r.no_fields_after(7)?;
        Ok(Spc {
            sid,
            entries,
            loc: r.location(),
        })
    }

    pub fn read_spc1(r: &CardReader) -> Result<Self, BdfError> {
        let sid = r.id(1, "SID")?;
        let c = r.components(2, "C")?;
        let grids = r.id_list(3, "Gi")?;
        if grids.is_empty() {
            return Err(r.error(3, "G1", FieldProblem::Missing));
        }
        Ok(Spc {
            sid,
            entries: grids
                .into_iter()
                .map(|grid| SpcEntry {
                    grid,
                    components: c,
                    value: 0.0,
                })
                .collect(),
            loc: r.location(),
        })
    }
}

/// Whether a nodal load is a force or a moment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum NodalLoadKind {
    Force,
    Moment,
}

/// `FORCE SID G CID F N1 N2 N3` (and MOMENT): load F * N at grid G, N in system CID.
#[derive(Debug, Clone)]
pub struct NodalLoad {
    pub sid: u32,
    pub kind: NodalLoadKind,
    pub grid: u32,
    pub cid: u32,
    pub scale: f64,
    pub n: [f64; 3],
    pub loc: Location,
}

impl NodalLoad {
    pub fn read(r: &CardReader, kind: NodalLoadKind) -> Result<Self, BdfError> {
        let cid = r.int_or(3, "CID", 0)?;
        if cid < 0 {
            return Err(r.error(3, "CID", FieldProblem::Invalid("must be >= 0".into())));
        }
        let l = NodalLoad {
            sid: r.id(1, "SID")?,
            kind,
            grid: r.id(2, "G")?,
            cid: cid as u32,
            scale: r.real(4, "F")?,
            n: [
                r.real_or(5, "N1", 0.0)?,
                r.real_or(6, "N2", 0.0)?,
                r.real_or(7, "N3", 0.0)?,
            ],
            loc: r.location(),
        };
        r.no_fields_after(7)?;
        Ok(l)
    }
}

/// `LOAD SID S S1 L1 S2 L2 ...`: the combination S * sum(Si * set Li).
#[derive(Debug, Clone)]
pub struct LoadCombination {
    pub sid: u32,
    pub scale: f64,
    pub terms: Vec<(f64, u32)>,
    pub loc: Location,
}

impl LoadCombination {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let sid = r.id(1, "SID")?;
        let scale = r.real(2, "S")?;
        let mut terms = Vec::new();
        let n = r.nfields();
        let mut i = 3;
        while i <= n {
            if r.text(i).is_empty() && r.text(i + 1).is_empty() {
                i += 2;
                continue;
            }
            let s = r.real(i, "Si")?;
            let l = r.id(i + 1, "Li")?;
            if l == sid {
                return Err(r.error(
                    i + 1,
                    "Li",
                    FieldProblem::Invalid("a LOAD cannot reference itself".into()),
                ));
            }
            terms.push((s, l));
            i += 2;
        }
        if terms.is_empty() {
            return Err(r.error(3, "S1", FieldProblem::Missing));
        }
        Ok(LoadCombination {
            sid,
            scale,
            terms,
            loc: r.location(),
        })
    }
}

/// `GRAV SID CID A N1 N2 N3 MB`: acceleration A * N (system CID) on all mass.
#[derive(Debug, Clone)]
pub struct Grav {
    pub sid: u32,
    pub cid: u32,
    pub a: f64,
    pub n: [f64; 3],
    pub loc: Location,
}

impl Grav {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let cid = r.int_or(2, "CID", 0)?;
        if cid < 0 {
            return Err(r.error(2, "CID", FieldProblem::Invalid("must be >= 0".into())));
        }
        let g = Grav {
            sid: r.id(1, "SID")?,
            cid: cid as u32,
            a: r.real(3, "A")?,
            n: [
                r.real_or(4, "N1", 0.0)?,
                r.real_or(5, "N2", 0.0)?,
                r.real_or(6, "N3", 0.0)?,
            ],
            loc: r.location(),
        };
        if g.n.iter().all(|x| *x == 0.0) {
            return Err(r.error(
                4,
                "N1",
                FieldProblem::Invalid("direction vector is zero".into()),
            ));
        }
        if r.int_or(7, "MB", 0)? != 0 {
            return Err(r.error(
                7,
                "MB",
                FieldProblem::Invalid("only MB = 0 (basic system) is supported".into()),
            ));
        }
        r.no_fields_after(7)?;
        Ok(g)
    }
}
