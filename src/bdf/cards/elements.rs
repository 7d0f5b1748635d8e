//! Element cards: CBEAM, CBAR (beams), CONM2 (concentrated mass), RBE2, RBAR, RBAR1 (rigid).

use crate::bdf::error::{BdfError, FieldProblem, Location};
use crate::bdf::reader::{CardReader, Components, IntOrReal};

/// Which beam card an element came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum BeamCard {
    Cbar,
    Cbeam,
}

/// How the element's plane 1 is oriented.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Orientation {
    /// Orientation vector (X1, X2, X3), in the system given by the first OFFT letter.
    Vector([f64; 3]),
    /// Grid G0: the vector from GA to G0.
    Grid(u32),
}

/// Frame of the orientation vector and of the end offsets (OFFT, e.g. `GGG`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OffsetFrame {
    /// Displacement coordinate system of the end's grid (Nastran `G`).
    Global,
    /// Basic system (`B`).
    Basic,
    /// Element system (`O`, offsets only).
    Element,
}

/// `CBAR EID PID GA GB X1/G0 X2 X3 OFFT; PA PB W1A W2A W3A W1B W2B W3B` and
/// `CBEAM ... OFFT/BIT; PA PB W1A ... W3B; SA SB`: a two-node beam.
#[derive(Debug, Clone)]
pub struct Beam {
    pub card: BeamCard,
    pub id: u32,
    pub pid: u32,
    pub ga: u32,
    pub gb: u32,
    pub orientation: Orientation,
    /// Frames of the orientation vector, offset at A and offset at B.
    pub offt: [OffsetFrame; 3],
    /// Pin flags: released components at A and B (element frame).
    pub pa: Components,
    pub pb: Components,
    /// End offsets from the grid to the beam end.
    pub wa: [f64; 3],
    pub wb: [f64; 3],
    /// CBEAM SA, SB: scalar points of the warping degree of freedom at A and B (0 = none;
    /// flexrom does not model warping).
    pub warping: [u32; 2],
    pub loc: Location,
}

impl Beam {
    pub fn read(r: &CardReader, card: BeamCard) -> Result<Self, BdfError> {
        let id = r.id(1, "EID")?;
        let pid = r.id_opt(2, "PID")?.unwrap_or(id);
        let ga = r.id(3, "GA")?;
        let gb = r.id(4, "GB")?;
        if ga == gb {
            return Err(r.error(
                4,
                "GB",
                FieldProblem::Invalid(format!("GB equals GA ({ga})")),
            ));
        }
        let orientation = match r.int_or_real(5, "X1/G0")? {
            Some(IntOrReal::Int(g)) => {
                if g <= 0 {
                    return Err(r.error(
                        5,
                        "G0",
                        FieldProblem::Invalid("G0 must be a positive grid id".into()),
                    ));
                }
                for (i, n) in [(6, "X2"), (7, "X3")] {
                    if !r.text(i).is_empty() {
                        return Err(r.error(
                            i,
                            n,
                            FieldProblem::Invalid("must be blank when G0 is given".into()),
                        ));
                    }
                }
                Orientation::Grid(g as u32)
            }
            Some(IntOrReal::Real(x1)) => {
                Orientation::Vector([x1, r.real_or(6, "X2", 0.0)?, r.real_or(7, "X3", 0.0)?])
            }
            None => {
                if r.text(6).is_empty() && r.text(7).is_empty() {
                    return Err(r.error(
                        5,
                        "X1/G0",
                        FieldProblem::Invalid(
                            "orientation is required (BAROR/BEAMOR defaults are not supported)"
                                .into(),
                        ),
                    ));
                }
                Orientation::Vector([0.0, r.real_or(6, "X2", 0.0)?, r.real_or(7, "X3", 0.0)?])
            }
        };
        let offt = match (card, r.text(8)) {
            (_, "") => [OffsetFrame::Global; 3],
            (BeamCard::Cbeam, t) if !t.as_bytes()[0].is_ascii_alphabetic() => {
                // CBEAM field 9 may hold BIT (a real) instead of OFFT: offsets then default to GGG.
                r.real(8, "BIT")?;
                [OffsetFrame::Global; 3]
            }
            _ => parse_offt(r)?,
        };
        if let Orientation::Vector(v) = orientation
            && v.iter().all(|x| *x == 0.0)
        {
            return Err(r.error(
                5,
                "X1",
                FieldProblem::Invalid("orientation vector is zero".into()),
            ));
        }
        let w = |i: usize, n: [&'static str; 3]| -> Result<[f64; 3], BdfError> {
            Ok([
                r.real_or(i, n[0], 0.0)?,
                r.real_or(i + 1, n[1], 0.0)?,
                r.real_or(i + 2, n[2], 0.0)?,
            ])
        };
        let mut b = Beam {
            card,
            id,
            pid,
            ga,
            gb,
            orientation,
            offt,
            pa: r.components_or(9, "PA", Components::NONE)?,
            pb: r.components_or(10, "PB", Components::NONE)?,
            wa: w(11, ["W1A", "W2A", "W3A"])?,
            wb: w(14, ["W1B", "W2B", "W3B"])?,
            warping: [0, 0],
            loc: r.location(),
        };
        match card {
            BeamCard::Cbar => r.no_fields_after(16)?,
            BeamCard::Cbeam => {
                for (k, (i, n)) in [(17, "SA"), (18, "SB")].into_iter().enumerate() {
                    b.warping[k] = r.id_opt(i, n)?.unwrap_or(0);
                }
                r.no_fields_after(18)?
            }
        }
        Ok(b)
    }
}

fn parse_offt(r: &CardReader) -> Result<[OffsetFrame; 3], BdfError> {
    let t = r.string_opt(8, "OFFT")?.unwrap_or_default();
    let b = t.as_bytes();
    let bad = || {
        r.error(
            8,
            "OFFT",
            FieldProblem::Invalid(format!(
                "'{t}' is not one of GGG, BGG, GGO, BGO, GOG, BOG, GOO, BOO"
            )),
        )
    };
    if b.len() != 3 {
        return Err(bad());
    }
    let v = match b[0] {
        b'G' => OffsetFrame::Global,
        b'B' => OffsetFrame::Basic,
        _ => return Err(bad()),
    };
    let end = |c: u8| match c {
        b'G' => Ok(OffsetFrame::Global),
        b'O' => Ok(OffsetFrame::Element),
        _ => Err(bad()),
    };
    Ok([v, end(b[1])?, end(b[2])?])
}

/// `CONM2 EID G CID M X1 X2 X3; I11 I21 I22 I31 I32 I33`: a rigid mass at grid G with its
/// centre offset by X (in CID; CID = -1: X are basic coordinates of the centre, not offsets) and
/// inertia about its centre in CID (basic for -1), tensor [[I11,-I21,-I31],[-I21,I22,-I32],...].
#[derive(Debug, Clone)]
pub struct Conm2 {
    pub id: u32,
    pub g: u32,
    /// -1, 0 (basic) or a coordinate system id.
    pub cid: i64,
    pub mass: f64,
    pub x: [f64; 3],
    /// I11, I21, I22, I31, I32, I33.
    pub inertia: [f64; 6],
    pub loc: Location,
}

impl Conm2 {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let cid = r.int_or(3, "CID", 0)?;
        if cid < -1 {
            return Err(r.error(3, "CID", FieldProblem::Invalid("must be >= -1".into())));
        }
        let m = Conm2 {
            id: r.id(1, "EID")?,
            g: r.id(2, "G")?,
            cid,
            mass: r.real_or(4, "M", 0.0)?,
            x: [
                r.real_or(5, "X1", 0.0)?,
                r.real_or(6, "X2", 0.0)?,
                r.real_or(7, "X3", 0.0)?,
            ],
            inertia: [
                r.real_or(9, "I11", 0.0)?,
                r.real_or(10, "I21", 0.0)?,
                r.real_or(11, "I22", 0.0)?,
                r.real_or(12, "I31", 0.0)?,
                r.real_or(13, "I32", 0.0)?,
                r.real_or(14, "I33", 0.0)?,
            ],
            loc: r.location(),
        };
        if !r.text(8).is_empty() {
            return Err(r.error(8, "blank", FieldProblem::Unexpected(r.text(8).to_string())));
        }
        r.no_fields_after(14)?;
        Ok(m)
    }
}

/// `RBE2 EID GN CM GM1 GM2 ... ALPHA`: the components CM of every GMi follow grid GN rigidly.
#[derive(Debug, Clone)]
pub struct Rbe2 {
    pub id: u32,
    pub gn: u32,
    pub cm: Components,
    pub gm: Vec<u32>,
    pub loc: Location,
}

impl Rbe2 {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let id = r.id(1, "EID")?;
        let gn = r.id(2, "GN")?;
        let cm = r.components(3, "CM")?;
        // Trailing reals are ALPHA (and TREF): thermal data without effect here.
        let mut last = r.nfields();
        let mut reals = 0;
        while last >= 4 && reals < 2 && r.real_opt(last, "ALPHA").is_ok_and(|v| v.is_some()) {
            last -= 1;
            reals += 1;
            while last >= 4 && r.text(last).is_empty() {
                last -= 1;
            }
        }
        let mut gm = Vec::new();
        let mut i = 4;
        while i <= last {
            let t = r.text(i);
            if t.is_empty() {
                i += 1;
                continue;
            }
            if crate::bdf::field::is_thru(t) {
                let lo = *gm.last().ok_or_else(|| {
                    r.error(
                        i,
                        "GMi",
                        FieldProblem::Invalid("THRU without a first id".into()),
                    )
                })?;
                let hi = r.id(i + 1, "GMi")?;
                if hi < lo || hi - lo > 10_000_000 {
                    return Err(r.error(
                        i + 1,
                        "GMi",
                        FieldProblem::Invalid(format!("bad THRU range {lo} to {hi}")),
                    ));
                }
                gm.extend(lo + 1..=hi);
                i += 2;
                continue;
            }
            gm.push(r.id(i, "GMi")?);
            i += 1;
        }
        if gm.is_empty() {
            return Err(r.error(4, "GM1", FieldProblem::Missing));
        }
        if let Some(k) = gm.iter().position(|&g| g == gn) {
            return Err(r.error(
                4 + k,
                "GMi",
                FieldProblem::Invalid(format!("dependent grid {gn} equals the independent grid")),
            ));
        }
        Ok(Rbe2 {
            id,
            gn,
            cm,
            gm,
            loc: r.location(),
        })
    }
}

/// `RBAR EID GA GB CNA CNB CMA CMB ALPHA` and `RBAR1 EID GA GB CB ALPHA`: a rigid bar. Stored
/// uniformly: independent components at A and B, dependent components at A and B.
#[derive(Debug, Clone)]
pub struct Rbar {
    pub id: u32,
    pub ga: u32,
    pub gb: u32,
    pub cna: Components,
    pub cnb: Components,
    pub cma: Components,
    pub cmb: Components,
    /// `RBAR1` (true) or `RBAR`.
    pub rbar1: bool,
    pub loc: Location,
}

impl Rbar {
    /// EID, GA and GB of an RBAR or RBAR1 (fields 1-3); GB must differ from GA.
    fn read_ends(r: &CardReader) -> Result<(u32, u32, u32), BdfError> {
        let id = r.id(1, "EID")?;
        let ga = r.id(2, "GA")?;
        let gb = r.id(3, "GB")?;
        if ga == gb {
            return Err(r.error(
                3,
                "GB",
                FieldProblem::Invalid(format!("GB equals GA ({ga})")),
            ));
        }
        Ok((id, ga, gb))
    }

    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let (id, ga, gb) = Self::read_ends(r)?;
        let mut cna = r.components_or(4, "CNA", Components::NONE)?;
        let cnb = r.components_or(5, "CNB", Components::NONE)?;
        let mut cma = r.components_or(6, "CMA", Components::NONE)?;
        let mut cmb = r.components_or(7, "CMB", Components::NONE)?;
        r.real_opt(8, "ALPHA")?;
        r.no_fields_after(8)?;
        if cna.is_empty() && cnb.is_empty() {
            cna = Components::ALL;
        }
        if (cna.0.count_ones() + cnb.0.count_ones()) != 6 {
            return Err(r.error(
                4,
                "CNA",
                FieldProblem::Invalid("CNA and CNB together must list six components".into()),
            ));
        }
        if cma.is_empty() && cmb.is_empty() {
            cma = Components(!cna.0 & 0x3f);
            cmb = Components(!cnb.0 & 0x3f);
        }
        if cma.0 & cna.0 != 0 || cmb.0 & cnb.0 != 0 {
            return Err(r.error(
                6,
                "CMA",
                FieldProblem::Invalid(
                    "a component cannot be both independent and dependent".into(),
                ),
            ));
        }
        Ok(Rbar {
            id,
            ga,
            gb,
            cna,
            cnb,
            cma,
            cmb,
            rbar1: false,
            loc: r.location(),
        })
    }

    pub fn read_rbar1(r: &CardReader) -> Result<Self, BdfError> {
        let (id, ga, gb) = Self::read_ends(r)?;
        let cb = r.components_or(4, "CB", Components::ALL)?;
        r.real_opt(5, "ALPHA")?;
        r.no_fields_after(5)?;
        Ok(Rbar {
            id,
            ga,
            gb,
            cna: Components::ALL,
            cnb: Components::NONE,
            cma: Components::NONE,
            cmb: cb,
            rbar1: true,
            loc: r.location(),
        })
    }
}
