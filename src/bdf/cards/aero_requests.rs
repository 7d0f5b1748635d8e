//! The analysis request cards of a Nastran aeroelastic deck: FLUTTER, FLFACT, MKAERO1 (SOL 145), TRIM and AESTAT
//! (SOL 144), GUST with the dynamic loads it names (TLOAD1, DLOAD) and TABLED1 (SOL 146). Ids are BDF ids; `model::aero_requests` resolves what a subcase asks
//! for and refuses what flexrom cannot run (a Mach number above 0, a K-method flutter solution, ...). Values in
//! the deck's units (SI for flexrom).

// `!(x > 0.0)` is meant: NaN must fail these checks too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::bdf::error::{BdfError, FieldProblem, Location};
use crate::bdf::reader::CardReader;

/// The analysis request cards of a deck, in input order per kind.
#[derive(Debug, Clone, Default)]
pub struct AeroRequestCards {
    pub flutter: Vec<Flutter>,
    pub flfact: Vec<Flfact>,
    pub mkaero1: Vec<Mkaero1>,
    pub trim: Vec<Trim>,
    pub aestat: Vec<Aestat>,
    pub gust: Vec<GustCard>,
    pub tabled1: Vec<Tabled1>,
    pub tload1: Vec<Tload1>,
    pub dload: Vec<DloadCard>,
}

impl AeroRequestCards {
    /// Append the cards of `other` (read after these).
    pub(crate) fn append(&mut self, other: AeroRequestCards) {
        let AeroRequestCards {
            flutter,
            flfact,
            mkaero1,
            trim,
            aestat,
            gust,
            tabled1,
            tload1,
            dload,
        } = other;
        self.flutter.extend(flutter);
        self.flfact.extend(flfact);
        self.mkaero1.extend(mkaero1);
        self.trim.extend(trim);
        self.aestat.extend(aestat);
        self.gust.extend(gust);
        self.tabled1.extend(tabled1);
        self.tload1.extend(tload1);
        self.dload.extend(dload);
    }
}

/// The flutter solution method of a FLUTTER card.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum FlutterMethod {
    /// PK: every density with every Mach number with every velocity.
    Pk,
    /// PKNL: the i-th density, Mach number and velocity together (matched points).
    Pknl,
    /// PKS / PKNLS: the sweep variants of PK / PKNL.
    Pks,
    Pknls,
    /// K / KE: reduced-frequency (artificial damping) methods.
    K,
    Ke,
}

impl FlutterMethod {
    /// The Nastran name.
    pub fn name(self) -> &'static str {
        match self {
            FlutterMethod::Pk => "PK",
            FlutterMethod::Pknl => "PKNL",
            FlutterMethod::Pks => "PKS",
            FlutterMethod::Pknls => "PKNLS",
            FlutterMethod::K => "K",
            FlutterMethod::Ke => "KE",
        }
    }
}

/// `FLUTTER SID METHOD DENS MACH RFREQ IMETH NVALUE EPS`: a flutter request: the method, the FLFACT ids of the
/// density ratios (to AERO RHOREF), the Mach numbers and the velocities [m/s] (PK, PKNL) or reduced frequencies
/// (K, KE); IMETH (L, S or TCUB: how Nastran interpolates its aerodynamic matrices in reduced frequency, which a
/// time-domain lattice does not need), NVALUE (the eigenvalues to print) and EPS (the PK convergence tolerance,
/// 1e-3 when blank) are kept.
#[derive(Debug, Clone)]
pub struct Flutter {
    pub id: u32,
    pub method: FlutterMethod,
    pub dens: u32,
    pub mach: u32,
    pub rfreq: u32,
    pub imeth: String,
    pub nvalue: Option<u32>,
    pub eps: f64,
    pub loc: Location,
}

impl Flutter {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let m = r.string(2, "METHOD")?;
        let method = match m.as_str() {
            "PK" => FlutterMethod::Pk,
            "PKNL" => FlutterMethod::Pknl,
            "PKS" => FlutterMethod::Pks,
            "PKNLS" => FlutterMethod::Pknls,
            "K" => FlutterMethod::K,
            "KE" => FlutterMethod::Ke,
            _ => {
                return Err(r.error(
                    2,
                    "METHOD",
                    FieldProblem::Invalid(format!("{m}: K, KE, PK, PKNL, PKS or PKNLS")),
                ));
            }
        };
        let imeth = r.string_opt(6, "IMETH")?.unwrap_or_else(|| "L".into());
        if !matches!(imeth.as_str(), "L" | "S" | "TCUB") {
            return Err(r.error(
                6,
                "IMETH",
                FieldProblem::Invalid(format!("{imeth}: L, S or TCUB")),
            ));
        }
        let nvalue = r.int_opt(7, "NVALUE")?;
        if nvalue.is_some_and(|n| n <= 0) {
            return Err(r.error(7, "NVALUE", FieldProblem::Invalid("must be > 0".into())));
        }
        let eps = r.real_or(8, "EPS", 1e-3)?;
        if !(eps > 0.0) {
            return Err(r.error(8, "EPS", FieldProblem::Invalid("must be positive".into())));
        }
        r.no_fields_after(8)?;
        Ok(Flutter {
            id: r.id(1, "SID")?,
            method,
            dens: r.id(3, "DENS")?,
            mach: r.id(4, "MACH")?,
            rfreq: r.id(5, "RFREQ")?,
            imeth,
            nvalue: nvalue.map(|n| n as u32),
            eps,
            loc: r.location(),
        })
    }
}

/// `FLFACT SID F1 F2 ...` or `FLFACT SID F1 THRU FNF NF FMID`: a list of flutter parameters (density ratios,
/// Mach numbers, velocities [m/s] or reduced frequencies). The THRU form spaces NF values from F1 to FNF so that
/// the middle one is FMID ((F1 + FNF) / 2 when blank: equal steps), by Nastran's formula
/// `Fi = (F1 (FNF - FMID)(NF - i) + FNF (FMID - F1)(i - 1)) / ((FNF - FMID)(NF - i) + (FMID - F1)(i - 1))`.
#[derive(Debug, Clone)]
pub struct Flfact {
    pub id: u32,
    pub values: Vec<f64>,
    pub loc: Location,
}

impl Flfact {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let id = r.id(1, "SID")?;
        let values = if r.text(3).eq_ignore_ascii_case("THRU") {
            let f1 = r.real(2, "F1")?;
            let fnf = r.real(4, "FNF")?;
            let nf = r.int(5, "NF")?;
            if !(2..=10_000).contains(&nf) {
                return Err(r.error(5, "NF", FieldProblem::Invalid("must be 2 to 10000".into())));
            }
            let fmid = r.real_or(6, "FMID", 0.5 * (f1 + fnf))?;
            let inside = (f1 < fmid && fmid < fnf) || (fnf < fmid && fmid < f1);
            if !inside {
                return Err(r.error(
                    6,
                    "FMID",
                    FieldProblem::Invalid(format!(
                        "FMID {fmid} must lie between F1 {f1} and FNF {fnf}"
                    )),
                ));
            }
            r.no_fields_after(6)?;
            (1..=nf)
                .map(|i| {
                    let (a, b) = ((fnf - fmid) * (nf - i) as f64, (fmid - f1) * (i - 1) as f64);
                    (f1 * a + fnf * b) / (a + b)
                })
                .collect()
        } else {
            let v = (2..=r.nfields())
                .filter(|&i| !r.text(i).is_empty())
                .map(|i| r.real(i, "Fi"))
                .collect::<Result<Vec<_>, _>>()?;
            if v.is_empty() {
                return Err(r.error(2, "F1", FieldProblem::Missing));
            }
            v
        };
        Ok(Flfact {
            id,
            values,
            loc: r.location(),
        })
    }
}

/// `MKAERO1 M1 ... M8; K1 ... K8`: the Mach numbers and reduced frequencies at which Nastran computes its
/// aerodynamic matrices. flexrom's lattice is incompressible and exact in the time domain: a Mach number other
/// than 0 is refused where an analysis uses the card; the reduced frequencies are kept, not used.
#[derive(Debug, Clone)]
pub struct Mkaero1 {
    pub machs: Vec<f64>,
    pub reduced_frequencies: Vec<f64>,
    pub loc: Location,
}

impl Mkaero1 {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let list = |from: usize, name: &'static str| -> Result<Vec<f64>, BdfError> {
            (from..from + 8)
                .filter(|&i| !r.text(i).is_empty())
                .map(|i| r.real(i, name))
                .collect()
        };
        let machs = list(1, "Mi")?;
        let reduced_frequencies = list(9, "Ki")?;
        if machs.is_empty() {
            return Err(r.error(1, "M1", FieldProblem::Missing));
        }
        if reduced_frequencies.is_empty() {
            return Err(r.error(9, "K1", FieldProblem::Missing));
        }
        for i in 1..=16 {
            let v = r.real_opt(i, if i <= 8 { "Mi" } else { "Ki" })?;
            if v.is_some_and(|v| !(v >= 0.0)) {
                return Err(r.error(
                    i,
                    if i <= 8 { "Mi" } else { "Ki" },
                    FieldProblem::Invalid("must be >= 0".into()),
                ));
            }
        }
        r.no_fields_after(16)?;
        Ok(Mkaero1 {
            machs,
            reduced_frequencies,
            loc: r.location(),
        })
    }
}

/// One fixed trim variable of a TRIM card: its label (an AESTAT or AESURF label) and value (radians for angles
/// and deflections, rad/s or the nondimensional rates of Nastran for ROLL/PITCH/YAW, m/s^2 for URDDi).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrimVariable {
    pub label: String,
    pub value: f64,
}

/// `TRIM ID MACH Q LABEL1 UX1 LABEL2 UX2 AEQR; LABEL3 UX3 ...`: a static aeroelastic trim condition: the Mach
/// number, the dynamic pressure Q [Pa], the fixed trim variables (label and value pairs), and AEQR (1 when blank:
/// the elastic aircraft; 0: the rigid one).
#[derive(Debug, Clone)]
pub struct Trim {
    pub id: u32,
    pub mach: f64,
    pub q_pa: f64,
    pub fixed: Vec<TrimVariable>,
    pub aeqr: f64,
    pub loc: Location,
}

impl Trim {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let id = r.id(1, "ID")?;
        let mach = r.real_or(2, "MACH", 0.0)?;
        if !(mach >= 0.0) {
            return Err(r.error(2, "MACH", FieldProblem::Invalid("must be >= 0".into())));
        }
        let q_pa = r.real(3, "Q")?;
        if !(q_pa > 0.0) {
            return Err(r.error(3, "Q", FieldProblem::Invalid("must be positive".into())));
        }
        let aeqr = r.real_or(8, "AEQR", 1.0)?;
        if !(0.0..=1.0).contains(&aeqr) {
            return Err(r.error(8, "AEQR", FieldProblem::Invalid("must be in [0, 1]".into())));
        }
        // (label field, value field): 4/5, 6/7, then the continuations from field 9 in pairs
        let mut pairs = vec![(4, 5), (6, 7)];
        let mut i = 9;
        while i <= r.nfields() {
            pairs.push((i, i + 1));
            i += 2;
        }
        let mut fixed = Vec::new();
        for (l, v) in pairs {
            let label = r.string_opt(l, "LABELi")?;
            let value = r.real_opt(v, "UXi")?;
            match (label, value) {
                (None, None) => {}
                (Some(label), Some(value)) => {
                    if fixed.iter().any(|f: &TrimVariable| f.label == label) {
                        return Err(r.error(
                            l,
                            "LABELi",
                            FieldProblem::Invalid(format!("{label} is fixed twice")),
                        ));
                    }
                    fixed.push(TrimVariable { label, value });
                }
                (Some(label), None) => {
                    return Err(r.error(
                        v,
                        "UXi",
                        FieldProblem::Invalid(format!("{label} has no value")),
                    ));
                }
                (None, Some(_)) => return Err(r.error(l, "LABELi", FieldProblem::Missing)),
            }
        }
        Ok(Trim {
            id,
            mach,
            q_pa,
            fixed,
            aeqr,
            loc: r.location(),
        })
    }
}

/// `AESTAT ID LABEL`: a rigid-body trim variable (ANGLEA, SIDES, ROLL, PITCH, YAW, URDD1 ... URDD6, or a user
/// label).
#[derive(Debug, Clone)]
pub struct Aestat {
    pub id: u32,
    pub label: String,
    pub loc: Location,
}

impl Aestat {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let label = r.string(2, "LABEL")?;
        r.no_fields_after(2)?;
        Ok(Aestat {
            id: r.id(1, "ID")?,
            label,
            loc: r.location(),
        })
    }
}

/// `GUST SID DLOAD WG X0 V`: a vertical gust: the dynamic load DLOAD whose time function shapes it, its scale WG
/// (gust velocity over flight velocity [rad]), the aerodynamic x [m] of the reference point where the gust starts
/// (X0) and the flight velocity V [m/s].
#[derive(Debug, Clone)]
pub struct GustCard {
    pub id: u32,
    pub dload: u32,
    pub wg: f64,
    pub x0_m: f64,
    pub v_m_s: f64,
    pub loc: Location,
}

impl GustCard {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let g = GustCard {
            id: r.id(1, "SID")?,
            dload: r.id(2, "DLOAD")?,
            wg: r.real(3, "WG")?,
            x0_m: r.real_or(4, "X0", 0.0)?,
            v_m_s: r.real(5, "V")?,
            loc: r.location(),
        };
        if !(g.v_m_s > 0.0) {
            return Err(r.error(5, "V", FieldProblem::Invalid("must be positive".into())));
        }
        r.no_fields_after(5)?;
        Ok(g)
    }
}

/// The DELAY field of a TLOAD1: a time delay tau [s] (a real, 0 when blank) or the id of a DELAY card (an
/// integer; not read by flexrom: refused where a gust uses it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Delay {
    Time(f64),
    Card(u32),
}

/// `TLOAD1 SID EXCITEID DELAY TYPE TID US0 VS0`: a transient dynamic load P(t) = A F(t - tau) with F the table TID
/// (a TABLED1..4 id), A from the EXCITEID (DAREA) set, the delay tau (see [`Delay`]) and the excitation TYPE (0 or
/// LOAD when blank; 1 DISP, 2 VELO, 3 ACCE: kept by name). The initial conditions US0 and VS0 (enforced motion)
/// are refused when given.
#[derive(Debug, Clone)]
pub struct Tload1 {
    pub id: u32,
    pub excite_id: u32,
    pub delay: Delay,
    /// LOAD, DISP, VELO or ACCE.
    pub excitation: &'static str,
    pub table_id: u32,
    pub loc: Location,
}

impl Tload1 {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        use crate::bdf::reader::IntOrReal;
        let delay = match r.int_or_real(3, "DELAY")? {
            None => Delay::Time(0.0),
            Some(IntOrReal::Real(t)) => Delay::Time(t),
            Some(IntOrReal::Int(0)) => Delay::Time(0.0),
            Some(IntOrReal::Int(n)) if n > 0 => Delay::Card(n as u32),
            Some(IntOrReal::Int(n)) => {
                return Err(r.error(
                    3,
                    "DELAY",
                    FieldProblem::Invalid(format!("{n}: a DELAY id must be positive")),
                ));
            }
        };
        let excitation = match r.text(4).to_ascii_uppercase().as_str() {
            "" | "0" | "L" | "LO" | "LOA" | "LOAD" => "LOAD",
            "1" | "D" | "DI" | "DIS" | "DISP" => "DISP",
            "2" | "V" | "VE" | "VEL" | "VELO" => "VELO",
            "3" | "A" | "AC" | "ACC" | "ACCE" => "ACCE",
            t => {
                return Err(r.error(
                    4,
                    "TYPE",
                    FieldProblem::Invalid(format!("{t}: LOAD (0), DISP (1), VELO (2) or ACCE (3)")),
                ));
            }
        };
        for (i, name) in [(6, "US0"), (7, "VS0")] {
            if !r.text(i).is_empty() {
                return Err(r.error(
                    i,
                    name,
                    FieldProblem::Invalid(
                        "initial conditions of an enforced motion are not read by flexrom".into(),
                    ),
                ));
            }
        }
        r.no_fields_after(7)?;
        Ok(Tload1 {
            id: r.id(1, "SID")?,
            excite_id: r.id(2, "EXCITEID")?,
            delay,
            excitation,
            table_id: r.id(5, "TID")?,
            loc: r.location(),
        })
    }
}

/// `DLOAD SID S S1 L1 S2 L2 ...`: a combination of dynamic loads: S (S1 L1 + S2 L2 + ...) with Li the SIDs of
/// TLOAD1/TLOAD2/RLOAD1/RLOAD2 cards.
#[derive(Debug, Clone)]
pub struct DloadCard {
    pub id: u32,
    pub scale: f64,
    /// (Si, Li).
    pub loads: Vec<(f64, u32)>,
    pub loc: Location,
}

impl DloadCard {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let mut loads = Vec::new();
        let mut i = 3;
        while i <= r.nfields() {
            if !(r.text(i).is_empty() && r.text(i + 1).is_empty()) {
                loads.push((r.real(i, "Si")?, r.id(i + 1, "Li")?));
            }
            i += 2;
        }
        if loads.is_empty() {
            return Err(r.error(3, "S1", FieldProblem::Missing));
        }
        Ok(DloadCard {
            id: r.id(1, "SID")?,
            scale: r.real(2, "S")?,
            loads,
            loc: r.location(),
        })
    }
}

/// `TABLED1 TID XAXIS YAXIS; X1 Y1 X2 Y2 ... ENDT`: a tabulated function y(x) for dynamic loads (x the time
/// [s]), linear in both axes (LOG axes, SKIP pairs and an extrapolation flag are refused by name). The x values
/// must not decrease.
#[derive(Debug, Clone)]
pub struct Tabled1 {
    pub id: u32,
    pub points: Vec<(f64, f64)>,
    pub loc: Location,
}

impl Tabled1 {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let id = r.id(1, "TID")?;
        for (i, name) in [(2, "XAXIS"), (3, "YAXIS")] {
            if let Some(a) = r.string_opt(i, name)?
                && a != "LINEAR"
            {
                return Err(r.error(
                    i,
                    name,
                    FieldProblem::Invalid(format!("{a}: flexrom reads LINEAR tables only")),
                ));
            }
        }
        if !r.text(4).is_empty() {
            return Err(r.error(
                4,
                "EXTRAP",
                FieldProblem::Invalid(format!(
                    "{}: extrapolation flags are not read by flexrom (the end values are held outside the table)",
                    r.text(4)
                )),
            ));
        }
        for i in 5..=8 {
            if !r.text(i).is_empty() {
                return Err(r.error(i, "blank", FieldProblem::Unexpected(r.text(i).to_string())));
            }
        }
        let mut points: Vec<(f64, f64)> = Vec::new();
        let mut i = 9;
        let mut ended = false;
        while i <= r.nfields() {
            let t = r.text(i);
            if t.eq_ignore_ascii_case("ENDT") {
                ended = true;
                r.no_fields_after(i)?;
                break;
            }
            if t.eq_ignore_ascii_case("SKIP") || r.text(i + 1).eq_ignore_ascii_case("SKIP") {
                return Err(r.error(
                    i,
                    "xi",
                    FieldProblem::Invalid("SKIP pairs are not read by flexrom".into()),
                ));
            }
            let x = r.real(i, "xi")?;
            let y = r.real(i + 1, "yi")?;
            if let Some(&(xp, _)) = points.last()
                && x < xp
            {
                return Err(r.error(
                    i,
                    "xi",
                    FieldProblem::Invalid(format!("x {x} is below the previous {xp}")),
                ));
            }
            points.push((x, y));
            i += 2;
        }
        if !ended {
            return Err(r.error(i, "ENDT", FieldProblem::Missing));
        }
        if points.len() < 2 {
            return Err(r.error(
                9,
                "x1",
                FieldProblem::Invalid("a table needs two points".into()),
            ));
        }
        Ok(Tabled1 {
            id,
            points,
            loc: r.location(),
        })
    }

    /// y at `x`, linear between the points, the end values outside them ([`crate::math::table::held_linear`]).
    pub fn at(&self, x: f64) -> f64 {
        crate::math::table::held_linear(&self.points, x)
    }
}
