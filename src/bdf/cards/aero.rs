//! Aerodynamic model cards of a Nastran aeroelastic deck: CAERO1, PAERO1, AERO, AEROS, AEFACT, SET1,
//! SPLINE1, SPLINE2, SPLINE4, AESURF, AELIST. Ids are BDF ids; the model stage (`model::aero`) resolves
//! coordinate systems, divisions, box ranges and grid sets. Lengths in the deck's units (SI for flexrom).

// `!(x > 0.0)` is meant: NaN must fail these checks too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::bdf::error::{BdfError, FieldProblem, Location};
use crate::bdf::reader::CardReader;

/// The aerodynamic cards of a deck, in input order per kind.
#[derive(Debug, Clone, Default)]
pub struct AeroCards {
    pub caero1: Vec<Caero1>,
    pub paero1: Vec<Paero1>,
    pub aero: Vec<Aero>,
    pub aeros: Vec<Aeros>,
    pub aefact: Vec<Aefact>,
    pub set1: Vec<Set1>,
    pub splines: Vec<Spline>,
    pub aesurf: Vec<Aesurf>,
    pub aelist: Vec<Aelist>,
    /// The analysis requests (FLUTTER, FLFACT, MKAERO1, TRIM, AESTAT, GUST, TLOAD1, DLOAD, TABLED1).
    pub requests: super::aero_requests::AeroRequestCards,
    /// The monitor points (MONPNT1) and their components (AECOMP).
    pub monpnt1: Vec<super::monitors::Monpnt1>,
    pub aecomp: Vec<super::monitors::Aecomp>,
}

impl AeroCards {
    /// True when the deck has no aerodynamic panel.
    pub fn is_empty(&self) -> bool {
        self.caero1.is_empty()
    }

    /// Append the cards of `other` (read after these).
    pub(crate) fn append(&mut self, other: AeroCards) {
        let AeroCards {
            caero1,
            paero1,
            aero,
            aeros,
            aefact,
            set1,
            splines,
            aesurf,
            aelist,
            requests,
            monpnt1,
            aecomp,
        } = other;
        self.caero1.extend(caero1);
        self.paero1.extend(paero1);
        self.aero.extend(aero);
        self.aeros.extend(aeros);
        self.aefact.extend(aefact);
        self.set1.extend(set1);
        self.splines.extend(splines);
        self.aesurf.extend(aesurf);
        self.aelist.extend(aelist);
        self.requests.append(requests);
        self.monpnt1.extend(monpnt1);
        self.aecomp.extend(aecomp);
    }
}

/// Aerodynamic cards flexrom reads past (the lattice has no bodies, no other panel kinds, no other splines,
/// and the doublet-lattice, divergence and monitor cards belong to analyses flexrom does not run from a deck):
/// each is named as a finding of the reading ([`crate::bdf::Scope::Reading`]; an error under `--strict`). The
/// request cards FLUTTER, FLFACT, MKAERO1, TRIM, AESTAT, GUST, TLOAD1, DLOAD and TABLED1 are read
/// (`aero_requests`), and the monitor point MONPNT1 with its AECOMP (`monitors`); MONPNT2, MONPNT3 and MONDSP1
/// (the monitors of structural loads and of displacements) are named here.
pub const READ_PAST: &[&str] = &[
    "CAERO2", "CAERO3", "CAERO4", "CAERO5", "PAERO2", "PAERO3", "PAERO4", "PAERO5", "SPLINE3",
    "SPLINE5", "SPLINE6", "SPLINE7", "MKAERO2", "AELINK", "AEPARM", "AESURFS", "DIVERG", "AELIST2",
    "SPLRELX", "MONPNT2", "MONPNT3", "MONDSP1", "UXVEC",
];

/// One of CAERO1's divisions: a count of equal boxes or the id of an AEFACT of fractions (0 to 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Divisions {
    /// `n` equal boxes.
    Equal(u32),
    /// Box edges at the fractions of AEFACT `id`.
    Aefact(u32),
}

/// `CAERO1 EID PID CP NSPAN NCHORD LSPAN LCHORD IGID; X1 Y1 Z1 X12 X4 Y4 Z4 X43`: a flat trapezoidal
/// panel of doublet-lattice / vortex-lattice boxes. Points 1 (leading edge, inboard) and 4 (leading edge,
/// outboard) are in system CP [m]; X12 and X43 are the chords [m] at points 1 and 4 along the aerodynamic x
/// axis. The boxes are numbered from EID, chordwise first.
#[derive(Debug, Clone)]
pub struct Caero1 {
    pub id: u32,
    pub pid: u32,
    pub cp: u32,
    /// Spanwise divisions (NSPAN, else LSPAN).
    pub span: Divisions,
    /// Chordwise divisions (NCHORD, else LCHORD).
    pub chord: Divisions,
    /// Interference group.
    pub igid: u32,
    /// Point 1 in CP [m].
    pub p1: [f64; 3],
    /// Chord at point 1 [m].
    pub x12: f64,
    /// Point 4 in CP [m].
    pub p4: [f64; 3],
    /// Chord at point 4 [m].
    pub x43: f64,
    pub loc: Location,
}

impl Caero1 {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let id = r.id(1, "EID")?;
        let divisions = |n: usize,
                         nname: &'static str,
                         l: usize,
                         lname: &'static str|
         -> Result<Divisions, BdfError> {
            let count = r.int_or(n, nname, 0)?;
            if count < 0 {
                return Err(r.error(n, nname, FieldProblem::Invalid("must be >= 0".into())));
            }
            if count > 0 {
                return Ok(Divisions::Equal(count as u32));
            }
            match r.id_opt(l, lname)? {
                Some(a) => Ok(Divisions::Aefact(a)),
                None => Err(r.error(
                    n,
                    nname,
                    FieldProblem::Invalid(format!("give {nname} > 0 or an AEFACT in {lname}")),
                )),
            }
        };
        let p = |i: usize, n: [&'static str; 3]| -> Result<[f64; 3], BdfError> {
            Ok([
                r.real_or(i, n[0], 0.0)?,
                r.real_or(i + 1, n[1], 0.0)?,
                r.real_or(i + 2, n[2], 0.0)?,
            ])
        };
        let cp = r.int_or(3, "CP", 0)?;
        if cp < 0 {
            return Err(r.error(3, "CP", FieldProblem::Invalid("must be >= 0".into())));
        }
        let c = Caero1 {
            id,
            pid: r.id(2, "PID")?,
            cp: cp as u32,
            span: divisions(4, "NSPAN", 6, "LSPAN")?,
            chord: divisions(5, "NCHORD", 7, "LCHORD")?,
            igid: r.int_or(8, "IGID", 1)?.max(0) as u32,
            p1: p(9, ["X1", "Y1", "Z1"])?,
            x12: r.real_or(12, "X12", 0.0)?,
            p4: p(13, ["X4", "Y4", "Z4"])?,
            x43: r.real_or(16, "X43", 0.0)?,
            loc: r.location(),
        };
        for (i, name, v) in [(12, "X12", c.x12), (16, "X43", c.x43)] {
            if v < 0.0 {
                return Err(r.error(i, name, FieldProblem::Invalid("must be >= 0".into())));
            }
        }
        if c.x12 == 0.0 && c.x43 == 0.0 {
            return Err(r.error(
                12,
                "X12",
                FieldProblem::Invalid("X12 and X43 are both zero: the panel has no chord".into()),
            ));
        }
        r.no_fields_after(16)?;
        Ok(c)
    }
}

/// `PAERO1 PID B1 B2 B3 B4 B5 B6`: the property of CAERO1 panels; B1..B6 are the CAERO2 bodies that
/// interfere with them (flexrom models no bodies: they are named as a finding).
#[derive(Debug, Clone)]
pub struct Paero1 {
    pub id: u32,
    pub bodies: Vec<u32>,
    pub loc: Location,
}

impl Paero1 {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let id = r.id(1, "PID")?;
        let mut bodies = Vec::new();
        for (i, name) in [
            (2, "B1"),
            (3, "B2"),
            (4, "B3"),
            (5, "B4"),
            (6, "B5"),
            (7, "B6"),
        ] {
            if let Some(b) = r.id_opt(i, name)? {
                bodies.push(b);
            }
        }
        r.no_fields_after(7)?;
        Ok(Paero1 {
            id,
            bodies,
            loc: r.location(),
        })
    }
}

/// `AERO ACSID VELOCITY REFC RHOREF SYMXZ SYMXY`: the aerodynamic system, the velocity [m/s], the
/// reference chord [m] and density [kg/m^3] of the unsteady analyses, and the symmetry flags.
#[derive(Debug, Clone)]
pub struct Aero {
    pub acsid: u32,
    pub velocity: Option<f64>,
    pub refc: f64,
    pub rhoref: f64,
    pub symxz: i64,
    pub symxy: i64,
    pub loc: Location,
}

impl Aero {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let a = Aero {
            acsid: nonnegative(r, 1, "ACSID")?,
            velocity: r.real_opt(2, "VELOCITY")?,
            refc: r.real_or(3, "REFC", 1.0)?,
            rhoref: r.real_or(4, "RHOREF", 1.0)?,
            symxz: r.int_or(5, "SYMXZ", 0)?,
            symxy: r.int_or(6, "SYMXY", 0)?,
            loc: r.location(),
        };
        for (i, name, v) in [(3, "REFC", a.refc), (4, "RHOREF", a.rhoref)] {
            if !(v > 0.0) {
                return Err(r.error(i, name, FieldProblem::Invalid("must be positive".into())));
            }
        }
        r.no_fields_after(6)?;
        Ok(a)
    }
}

/// `AEROS ACSID RCSID REFC REFB REFS SYMXZ SYMXY`: the static aeroelastic reference values: chord [m],
/// span [m] (the whole span, also of a half model), area [m^2] (of the modelled half with SYMXZ), the
/// symmetry flags (SYMXZ = 1: symmetric about the x-z plane, the lattice's symmetry plane).
#[derive(Debug, Clone)]
pub struct Aeros {
    pub acsid: u32,
    pub rcsid: u32,
    pub refc: f64,
    pub refb: f64,
    pub refs: f64,
    pub symxz: i64,
    pub symxy: i64,
    pub loc: Location,
}

impl Aeros {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let a = Aeros {
            acsid: nonnegative(r, 1, "ACSID")?,
            rcsid: nonnegative(r, 2, "RCSID")?,
            refc: r.real_or(3, "REFC", 1.0)?,
            refb: r.real_or(4, "REFB", 1.0)?,
            refs: r.real_or(5, "REFS", 1.0)?,
            symxz: r.int_or(6, "SYMXZ", 0)?,
            symxy: r.int_or(7, "SYMXY", 0)?,
            loc: r.location(),
        };
        for (i, name, v) in [
            (3, "REFC", a.refc),
            (4, "REFB", a.refb),
            (5, "REFS", a.refs),
        ] {
            if !(v > 0.0) {
                return Err(r.error(i, name, FieldProblem::Invalid("must be positive".into())));
            }
        }
        r.no_fields_after(7)?;
        Ok(a)
    }
}

/// `AEFACT SID D1 D2 ...`: a list of reals (CAERO1 division fractions).
#[derive(Debug, Clone)]
pub struct Aefact {
    pub id: u32,
    pub values: Vec<f64>,
    pub loc: Location,
}

impl Aefact {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let id = r.id(1, "SID")?;
        let values = (2..=r.nfields())
            .filter(|&i| !r.text(i).is_empty())
            .map(|i| r.real(i, "D"))
            .collect::<Result<Vec<_>, _>>()?;
        if values.is_empty() {
            return Err(r.error(2, "D1", FieldProblem::Missing));
        }
        Ok(Aefact {
            id,
            values,
            loc: r.location(),
        })
    }
}

/// `SET1 SID G1 G2 ... (THRU)`: a set of grid ids (the grids of a spline).
#[derive(Debug, Clone)]
pub struct Set1 {
    pub id: u32,
    pub ids: Vec<u32>,
    pub loc: Location,
}

/// `AELIST SID E1 E2 ... (THRU)`: a list of aerodynamic box ids (a control surface's or a SPLINE4's).
#[derive(Debug, Clone)]
pub struct Aelist {
    pub id: u32,
    pub ids: Vec<u32>,
    pub loc: Location,
}

/// The id and the id list (THRU expanded, the SKIN keyword of SET1 skipped) of SET1 and AELIST.
fn id_set(r: &CardReader) -> Result<(u32, Vec<u32>), BdfError> {
    let id = r.id(1, "SID")?;
    let from = if r.text(2).eq_ignore_ascii_case("SKIN") {
        3
    } else {
        2
    };
    let ids = r.id_list(from, "ID")?;
    if ids.is_empty() {
        return Err(r.error(2, "ID1", FieldProblem::Missing));
    }
    Ok((id, ids))
}

impl Set1 {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let (id, ids) = id_set(r)?;
        Ok(Set1 {
            id,
            ids,
            loc: r.location(),
        })
    }
}

impl Aelist {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let (id, ids) = id_set(r)?;
        Ok(Aelist {
            id,
            ids,
            loc: r.location(),
        })
    }
}

/// Which spline card.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum SplineCard {
    /// SPLINE1: infinite-plate spline over a box range.
    Spline1,
    /// SPLINE2: beam spline over a box range.
    Spline2,
    /// SPLINE4: infinite-plate spline over the boxes of an AELIST.
    Spline4,
}

impl SplineCard {
    /// The card name.
    pub fn name(self) -> &'static str {
        match self {
            SplineCard::Spline1 => "SPLINE1",
            SplineCard::Spline2 => "SPLINE2",
            SplineCard::Spline4 => "SPLINE4",
        }
    }
}

/// The boxes a spline covers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum SplineBoxes {
    /// Box ids `first..=last` of the CAERO (SPLINE1, SPLINE2).
    Range(u32, u32),
    /// The box ids of an AELIST (SPLINE4).
    List(u32),
}

/// `SPLINE1 EID CAERO BOX1 BOX2 SETG DZ METH USAGE`, `SPLINE4 EID CAERO AELIST _ SETG DZ METH USAGE` and
/// `SPLINE2 EID CAERO ID1 ID2 SETG DZ DTOR CID; DTHX DTHY _ USAGE`: a linear map from the displacements of
/// the grids of SET1 SETG to those of the boxes of CAERO. DZ is the linear attachment flexibility (plate
/// splines: a smoothing of the interpolation, 0 = interpolating); DTOR, CID, DTHX and DTHY are the beam
/// spline's torsional-to-bending stiffness ratio, axis system (its y axis is the beam axis) and the rotational
/// attachment flexibilities about its x and y axes (a negative value: that rotation is not attached).
#[derive(Debug, Clone)]
pub struct Spline {
    pub id: u32,
    pub card: SplineCard,
    pub caero: u32,
    pub boxes: SplineBoxes,
    pub setg: u32,
    pub dz: f64,
    /// SPLINE2: DTOR (1.0 when blank).
    pub dtor: f64,
    /// SPLINE2: CID (0 when blank: the axis from the panel's span).
    pub cid: u32,
    /// SPLINE2: DTHX and DTHY (0.0 when blank: rigidly attached).
    pub dthx: f64,
    pub dthy: f64,
    /// USAGE (FORCE, DISP or BOTH; BOTH when blank).
    pub usage: String,
    pub loc: Location,
}

impl Spline {
    pub fn read(r: &CardReader, card: SplineCard) -> Result<Self, BdfError> {
        let id = r.id(1, "EID")?;
        let caero = r.id(2, "CAERO")?;
        let boxes = match card {
            SplineCard::Spline4 => {
                if !r.text(4).is_empty() {
                    return Err(r.error(4, "blank", FieldProblem::Unexpected(r.text(4).into())));
                }
                SplineBoxes::List(r.id(3, "AELIST")?)
            }
            _ => {
                let (a, b) = (r.id(3, "BOX1")?, r.id(4, "BOX2")?);
                if b < a {
                    return Err(r.error(
                        4,
                        "BOX2",
                        FieldProblem::Invalid(format!("BOX2 {b} is below BOX1 {a}")),
                    ));
                }
                SplineBoxes::Range(a, b)
            }
        };
        let setg = r.id(5, "SETG")?;
        let dz = r.real_or(6, "DZ", 0.0)?;
        if dz < 0.0 {
            return Err(r.error(6, "DZ", FieldProblem::Invalid("must be >= 0".into())));
        }
        let (mut dtor, mut cid, mut dthx, mut dthy) = (1.0, 0, 0.0, 0.0);
        let usage_field;
        match card {
            SplineCard::Spline2 => {
                dtor = r.real_or(7, "DTOR", 1.0)?;
                cid = nonnegative(r, 8, "CID")?;
                dthx = r.real_or(9, "DTHX", 0.0)?;
                dthy = r.real_or(10, "DTHY", 0.0)?;
                if !r.text(11).is_empty() {
                    return Err(r.error(11, "blank", FieldProblem::Unexpected(r.text(11).into())));
                }
                usage_field = 12;
                r.no_fields_after(12)?;
            }
            _ => {
                if let Some(m) = r.string_opt(7, "METH")?
                    && m != "IPS"
                {
                    return Err(r.error(
                        7,
                        "METH",
                        FieldProblem::Invalid(format!(
                            "METH {m}: flexrom has the infinite-plate spline (IPS) only"
                        )),
                    ));
                }
                usage_field = 8;
                // NELEM, MELEM (finite-plate meshes) are read past.
                r.no_fields_after(10)?;
            }
        }
        let usage = r
            .string_opt(usage_field, "USAGE")?
            .unwrap_or_else(|| "BOTH".into());
        if !matches!(usage.as_str(), "FORCE" | "DISP" | "BOTH") {
            return Err(r.error(
                usage_field,
                "USAGE",
                FieldProblem::Invalid(format!("USAGE {usage}: FORCE, DISP or BOTH")),
            ));
        }
        Ok(Spline {
            id,
            card,
            caero,
            boxes,
            setg,
            dz,
            dtor,
            cid,
            dthx,
            dthy,
            usage,
            loc: r.location(),
        })
    }
}

/// `AESURF ID LABEL CID1 ALID1 CID2 ALID2 EFF LDW; CREFC CREFS PLLIM PULIM HMLLIM HMULIM TQLLIM TQULIM`: a
/// control surface: its label, the hinge-line system CID1 (its y axis is the hinge line), the AELIST of its
/// boxes (a second pair CID2/ALID2 optional), and its deflection limits PLLIM/PULIM [rad] (±pi/2 when blank).
#[derive(Debug, Clone)]
pub struct Aesurf {
    pub id: u32,
    pub label: String,
    pub cid1: u32,
    pub alid1: u32,
    pub cid2: Option<u32>,
    pub alid2: Option<u32>,
    pub eff: f64,
    pub crefc: f64,
    pub crefs: f64,
    pub limits_rad: [f64; 2],
    pub loc: Location,
}

impl Aesurf {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let half_pi = std::f64::consts::FRAC_PI_2;
        let label = r.string(2, "LABEL")?;
        let a = Aesurf {
            id: r.id(1, "ID")?,
            label,
            cid1: nonnegative(r, 3, "CID1")?,
            alid1: r.id(4, "ALID1")?,
            cid2: r.id_opt(5, "CID2")?,
            alid2: r.id_opt(6, "ALID2")?,
            eff: r.real_or(7, "EFF", 1.0)?,
            crefc: r.real_or(9, "CREFC", 1.0)?,
            crefs: r.real_or(10, "CREFS", 1.0)?,
            limits_rad: [
                r.real_or(11, "PLLIM", -half_pi)?,
                r.real_or(12, "PULIM", half_pi)?,
            ],
            loc: r.location(),
        };
        if a.cid2.is_some() != a.alid2.is_some() {
            return Err(r.error(
                6,
                "ALID2",
                FieldProblem::Invalid("give CID2 and ALID2 together".into()),
            ));
        }
        if !(a.limits_rad[0] < a.limits_rad[1]) {
            return Err(r.error(
                12,
                "PULIM",
                FieldProblem::Invalid(format!(
                    "PULIM {} must exceed PLLIM {}",
                    a.limits_rad[1], a.limits_rad[0]
                )),
            ));
        }
        if let Some(l) = r.string_opt(8, "LDW")?
            && l != "LDW"
            && l != "NOLDW"
        {
            return Err(r.error(
                8,
                "LDW",
                FieldProblem::Invalid(format!("{l}: LDW or NOLDW")),
            ));
        }
        r.no_fields_after(16)?;
        Ok(a)
    }
}

/// A coordinate-system id field (>= 0, 0 when blank).
fn nonnegative(r: &CardReader, i: usize, name: &'static str) -> Result<u32, BdfError> {
    let v = r.int_or(i, name, 0)?;
    if v < 0 || v > u32::MAX as i64 {
        return Err(r.error(i, name, FieldProblem::Invalid("must be >= 0".into())));
    }
    Ok(v as u32)
}
