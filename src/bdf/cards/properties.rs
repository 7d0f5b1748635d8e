//! Property and material cards: PBEAM, PBAR, PBEAML, PBARL, MAT1.

use crate::bdf::error::{BdfError, FieldProblem, Location};
use crate::bdf::reader::CardReader;

/// Section properties at one station of a beam (element frame: I1 about z, bending in plane 1
/// (x-y); I2 about y, bending in plane 2 (x-z); I12 = ∫ y z dA; J torsion constant; NSM in
/// mass per length).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Section {
    pub a: f64,
    pub i1: f64,
    pub i2: f64,
    pub i12: f64,
    pub j: f64,
    pub nsm: f64,
}

/// A station of a (possibly tapered) beam: its position as a fraction of the length from end A.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Station {
    pub xb: f64,
    pub section: Section,
}

/// `PBEAM PID MID A I1 I2 I12 J NSM; C1..F2; SO X/XB A I1 I2 I12 J NSM; ...; K1 K2 S1 S2 NSI(A)
/// NSI(B) CW(A) CW(B); M1(A) M2(A) M1(B) M2(B) N1(A) N2(A) N1(B) N2(B)`. Stations run from
/// end A (xb = 0) to end B (xb = 1); blank end-B values repeat end A, blank intermediate
/// values are interpolated. Shear factors K1, K2 (default 1.0; 0.0 = shear-rigid).
#[derive(Debug, Clone)]
pub struct PBeam {
    pub id: u32,
    pub mid: u32,
    pub stations: Vec<Station>,
    pub k1: f64,
    pub k2: f64,
    /// Non-structural mass moment of inertia per length at A and B.
    pub nsi: [f64; 2],
    /// Offsets of the NSM centre (M1, M2) and of the neutral axis (N1, N2) from the shear
    /// centre at A and B: [M1A, M2A, M1B, M2B, N1A, N2A, N1B, N2B].
    pub offsets: [f64; 8],
    pub loc: Location,
}

fn is_so(t: &str) -> bool {
    matches!(t.to_ascii_uppercase().as_str(), "YES" | "YESA" | "NO")
}

impl PBeam {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let id = r.id(1, "PID")?;
        let mid = r.id(2, "MID")?;
        let end_a = Section {
            a: r.real(3, "A")?,
            i1: r.real_or(4, "I1", 0.0)?,
            i2: r.real_or(5, "I2", 0.0)?,
            i12: r.real_or(6, "I12", 0.0)?,
            j: r.real_or(7, "J", 0.0)?,
            nsm: r.real_or(8, "NSM", 0.0)?,
        };
        let n = r.nfields();
        let mut i = 9;
        // The first continuation holds stress points of end A unless it opens a station.
        if i <= n && !is_so(r.text(i)) {
            for k in 0..8 {
                r.real_opt(i + k, "C1..F2")?;
            }
            i += 8;
        }
        let mut raw: Vec<(f64, [Option<f64>; 6])> = Vec::new();
        while i <= n && is_so(r.text(i)) {
            let so = r.text(i).to_ascii_uppercase();
            let xb = r.real(i + 1, "X/XB")?;
            let names = ["A", "I1", "I2", "I12", "J", "NSM"];
            let mut v = [None; 6];
            for (k, name) in names.iter().enumerate() {
                v[k] = r.real_opt(i + 2 + k, name)?;
            }
            if !(0.0..=1.0).contains(&xb) || raw.last().is_some_and(|(x, _)| *x >= xb) || xb == 0.0
            {
                return Err(r.error(
                    i + 1,
                    "X/XB",
                    FieldProblem::Invalid(format!("{xb} must increase within (0, 1]")),
                ));
            }
            raw.push((xb, v));
            i += 8;
            if so == "YES" {
                for k in 0..8 {
                    r.real_opt(i + k, "C1..F2")?;
                }
                i += 8;
            }
        }
        if let Some((xb, _)) = raw.last()
            && *xb != 1.0
        {
            return Err(r.error(
                i.saturating_sub(7),
                "X/XB",
                FieldProblem::Invalid("the last station must be end B (X/XB = 1.0)".into()),
            ));
        }
        // Footer: shear factors, NSI, warping, NSM and neutral-axis offsets.
        let k1 = r.real_or(i, "K1", 1.0)?;
        let k2 = r.real_or(i + 1, "K2", 1.0)?;
        r.real_opt(i + 2, "S1")?;
        r.real_opt(i + 3, "S2")?;
        let nsi_a = r.real_or(i + 4, "NSI(A)", 0.0)?;
        let nsi = [nsi_a, r.real_or(i + 5, "NSI(B)", nsi_a)?];
        r.real_opt(i + 6, "CW(A)")?;
        r.real_opt(i + 7, "CW(B)")?;
        let names = [
            "M1(A)", "M2(A)", "M1(B)", "M2(B)", "N1(A)", "N2(A)", "N1(B)", "N2(B)",
        ];
        let mut offsets = [0.0; 8];
        for (k, name) in names.iter().enumerate() {
            offsets[k] = r.real_or(i + 8 + k, name, 0.0)?;
        }
        offsets[2] = r.real_or(i + 10, "M1(B)", offsets[0])?;
        offsets[3] = r.real_or(i + 11, "M2(B)", offsets[1])?;
        offsets[6] = r.real_or(i + 14, "N1(B)", offsets[4])?;
        offsets[7] = r.real_or(i + 15, "N2(B)", offsets[5])?;
        r.no_fields_after(i + 15)?;
        if k1 < 0.0 || k2 < 0.0 {
            return Err(r.error(
                i,
                "K1",
                FieldProblem::Invalid("shear factors must be >= 0".into()),
            ));
        }

        // Resolve blank station values: end B repeats end A, intermediate ones interpolate.
        let a_vals = [end_a.a, end_a.i1, end_a.i2, end_a.i12, end_a.j, end_a.nsm];
        let b_vals = match raw.last() {
            Some((_, v)) => {
                let mut b = a_vals;
                for k in 0..6 {
                    if let Some(x) = v[k] {
                        b[k] = x;
                    }
                }
                b
            }
            None => a_vals,
        };
        let mk = |v: [f64; 6]| Section {
            a: v[0],
            i1: v[1],
            i2: v[2],
            i12: v[3],
            j: v[4],
            nsm: v[5],
        };
        let mut stations = vec![Station {
            xb: 0.0,
            section: end_a,
        }];
        for (idx, (xb, v)) in raw.iter().enumerate() {
            let vals = if idx + 1 == raw.len() {
                b_vals
            } else {
                let mut s = [0.0; 6];
                for k in 0..6 {
                    s[k] = v[k].unwrap_or(a_vals[k] + xb * (b_vals[k] - a_vals[k]));
                }
                s
            };
            stations.push(Station {
                xb: *xb,
                section: mk(vals),
            });
        }
        if raw.is_empty() {
            stations.push(Station {
                xb: 1.0,
                section: end_a,
            });
        }
        for s in &stations {
            if s.section.a <= 0.0 || s.section.i1 < 0.0 || s.section.i2 < 0.0 || s.section.j < 0.0 {
                return Err(r.error(
                    3,
                    "A",
                    FieldProblem::Invalid(format!(
                        "section at X/XB = {} needs A > 0 and I1, I2, J >= 0",
                        s.xb
                    )),
                ));
            }
        }
        Ok(PBeam {
            id,
            mid,
            stations,
            k1,
            k2,
            nsi,
            offsets,
            loc: r.location(),
        })
    }
}

/// `PBAR PID MID A I1 I2 J NSM; C1..F2; K1 K2 I12`: a uniform bar. K1, K2 blank = shear-rigid.
#[derive(Debug, Clone)]
pub struct PBar {
    pub id: u32,
    pub mid: u32,
    pub section: Section,
    pub k1: Option<f64>,
    pub k2: Option<f64>,
    pub loc: Location,
}

impl PBar {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let mut section = Section {
            a: r.real_or(3, "A", 0.0)?,
            i1: r.real_or(4, "I1", 0.0)?,
            i2: r.real_or(5, "I2", 0.0)?,
            i12: 0.0,
            j: r.real_or(6, "J", 0.0)?,
            nsm: r.real_or(7, "NSM", 0.0)?,
        };
        if !r.text(8).is_empty() {
            return Err(r.error(8, "blank", FieldProblem::Unexpected(r.text(8).to_string())));
        }
        for k in 9..=16 {
            r.real_opt(k, "C1..F2")?;
        }
        let k1 = r.real_opt(17, "K1")?;
        let k2 = r.real_opt(18, "K2")?;
        section.i12 = r.real_or(19, "I12", 0.0)?;
        r.no_fields_after(19)?;
        if section.i1 < 0.0
            || section.i2 < 0.0
            || section.i1 * section.i2 < section.i12 * section.i12
        {
            return Err(r.error(
                4,
                "I1",
                FieldProblem::Invalid("needs I1, I2 >= 0 and I1*I2 >= I12^2".into()),
            ));
        }
        // A zero shear factor means infinite shear stiffness, as a blank one does.
        let k = |v: Option<f64>| v.filter(|x| *x > 0.0);
        Ok(PBar {
            id: r.id(1, "PID")?,
            mid: r.id(2, "MID")?,
            section,
            k1: k(k1),
            k2: k(k2),
            loc: r.location(),
        })
    }
}

/// Cross-section shapes of PBEAML/PBARL: the MSC/NX section library (group MSCBML0). The
/// meaning of each DIMi is documented with its formulas in `model::sections`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum ShapeType {
    Rod,
    Tube,
    Tube2,
    I,
    I1,
    Chan,
    Chan1,
    Chan2,
    T,
    T1,
    T2,
    Box,
    Box1,
    Bar,
    Cross,
    H,
    Z,
    Hexa,
    Hat,
    Hat1,
    Dbox,
    L,
}

impl ShapeType {
    /// Every shape with its library name and number of dimensions.
    pub const ALL: [(ShapeType, &'static str, usize); 22] = [
        (ShapeType::Rod, "ROD", 1),
        (ShapeType::Tube, "TUBE", 2),
        (ShapeType::Tube2, "TUBE2", 2),
        (ShapeType::I, "I", 6),
        (ShapeType::I1, "I1", 4),
        (ShapeType::Chan, "CHAN", 4),
        (ShapeType::Chan1, "CHAN1", 4),
        (ShapeType::Chan2, "CHAN2", 4),
        (ShapeType::T, "T", 4),
        (ShapeType::T1, "T1", 4),
        (ShapeType::T2, "T2", 4),
        (ShapeType::Box, "BOX", 4),
        (ShapeType::Box1, "BOX1", 6),
        (ShapeType::Bar, "BAR", 2),
        (ShapeType::Cross, "CROSS", 4),
        (ShapeType::H, "H", 4),
        (ShapeType::Z, "Z", 4),
        (ShapeType::Hexa, "HEXA", 3),
        (ShapeType::Hat, "HAT", 4),
        (ShapeType::Hat1, "HAT1", 5),
        (ShapeType::Dbox, "DBOX", 10),
        (ShapeType::L, "L", 4),
    ];

    /// The shape of a library name (upper case).
    pub fn parse(t: &str) -> Option<Self> {
        Self::ALL.iter().find(|e| e.1 == t).map(|e| e.0)
    }

    /// The library name (`"CHAN1"`).
    pub fn name(self) -> &'static str {
        Self::ALL.iter().find(|e| e.0 == self).map_or("?", |e| e.1)
    }

    /// Number of DIMi of the shape.
    pub fn ndim(self) -> usize {
        Self::ALL.iter().find(|e| e.0 == self).map_or(0, |e| e.2)
    }
}

/// A station of a PBEAML/PBARL: position and dimensions.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ShapeStation {
    pub xb: f64,
    pub dims: Vec<f64>,
    pub nsm: f64,
}

/// `PBEAML PID MID GROUP TYPE; DIM1(A) ... NSM(A) SO X/XB DIM1 ... NSM ...` and
/// `PBARL PID MID GROUP TYPE; DIM1 ... DIMn NSM`: sections by shape and dimensions.
#[derive(Debug, Clone)]
pub struct PShape {
    pub id: u32,
    pub mid: u32,
    pub shape: ShapeType,
    pub stations: Vec<ShapeStation>,
    /// True for PBARL (a CBAR property), false for PBEAML.
    pub bar: bool,
    pub loc: Location,
}

impl PShape {
    pub fn read(r: &CardReader, bar: bool) -> Result<Self, BdfError> {
        let id = r.id(1, "PID")?;
        let mid = r.id(2, "MID")?;
        let group = r
            .string_opt(3, "GROUP")?
            .unwrap_or_else(|| "MSCBML0".into());
        if group != "MSCBML0" {
            return Err(r.error(
                3,
                "GROUP",
                FieldProblem::Invalid(format!("user section library '{group}' is not supported")),
            ));
        }
        let ty = r.string(4, "TYPE")?;
        let shape = ShapeType::parse(&ty).ok_or_else(|| {
            r.error(
                4,
                "TYPE",
                FieldProblem::Invalid(format!(
                    "'{ty}' is not a section type of the MSC/NX library (ROD, TUBE, TUBE2, I, \
                     I1, CHAN, CHAN1, CHAN2, T, T1, T2, BOX, BOX1, BAR, CROSS, H, Z, HEXA, HAT, \
                     HAT1, DBOX, L)"
                )),
            )
        })?;
        for k in 5..=8 {
            if !r.text(k).is_empty() {
                r.real(k, "F0")?; // PBARL F0 preload / unused fields
            }
        }
        let nd = shape.ndim();
        let dim_names: [&'static str; 10] = [
            "DIM1", "DIM2", "DIM3", "DIM4", "DIM5", "DIM6", "DIM7", "DIM8", "DIM9", "DIM10",
        ];
        let read_dims = |at: usize, fallback: Option<&[f64]>| -> Result<Vec<f64>, BdfError> {
            let mut d = Vec::with_capacity(nd);
            for k in 0..nd {
                let v = match (r.real_opt(at + k, dim_names[k])?, fallback) {
                    (Some(v), _) => v,
                    (None, Some(f)) => f[k],
                    (None, None) => {
                        return Err(r.error(at + k, dim_names[k], FieldProblem::Missing));
                    }
                };
                if v <= 0.0 {
                    return Err(r.error(
                        at + k,
                        dim_names[k],
                        FieldProblem::Invalid("dimensions must be > 0".into()),
                    ));
                }
                d.push(v);
            }
            Ok(d)
        };
        let dims_a = read_dims(9, None)?;
        let nsm_a = r.real_or(9 + nd, "NSM", 0.0)?;
        let mut stations = vec![ShapeStation {
            xb: 0.0,
            dims: dims_a.clone(),
            nsm: nsm_a,
        }];
        let mut i = 10 + nd;
        let n = r.nfields();
        if bar {
            r.no_fields_after(9 + nd)?;
        } else {
            while i <= n {
                let so = r.string_opt(i, "SO")?.unwrap_or_else(|| "YES".into());
                if so != "YES" && so != "NO" {
                    return Err(r.error(
                        i,
                        "SO",
                        FieldProblem::Invalid(format!("'{so}' must be YES or NO")),
                    ));
                }
                let xb = r.real(i + 1, "X/XB")?;
                if xb <= stations.last().map(|s| s.xb).unwrap_or(0.0) || xb > 1.0 {
                    return Err(r.error(
                        i + 1,
                        "X/XB",
                        FieldProblem::Invalid(format!("{xb} must increase within (0, 1]")),
                    ));
                }
                let dims = read_dims(i + 2, Some(&dims_a))?;
                let nsm = r.real_or(i + 2 + nd, "NSM", nsm_a)?;
                stations.push(ShapeStation { xb, dims, nsm });
                i += 3 + nd;
            }
            match stations.last() {
                Some(s) if s.xb == 1.0 => {}
                Some(s) if s.xb > 0.0 => {
                    return Err(r.error(
                        i.saturating_sub(nd + 2),
                        "X/XB",
                        FieldProblem::Invalid("the last station must be end B (X/XB = 1.0)".into()),
                    ));
                }
                _ => stations.push(ShapeStation {
                    xb: 1.0,
                    dims: dims_a,
                    nsm: nsm_a,
                }),
            }
        }
        if bar {
            stations.push(ShapeStation {
                xb: 1.0,
                dims: stations[0].dims.clone(),
                nsm: nsm_a,
            });
        }
        Ok(PShape {
            id,
            mid,
            shape,
            stations,
            bar,
            loc: r.location(),
        })
    }
}

/// `MAT1 MID E G NU RHO A TREF GE; ST SC SS MCSID`: isotropic material. A blank one of E, G, NU
/// follows from E = 2 (1 + NU) G; blank G and NU (or E and NU) are both 0.
#[derive(Debug, Clone)]
pub struct Mat1 {
    pub id: u32,
    pub e: f64,
    pub g: f64,
    pub nu: f64,
    pub rho: f64,
    pub loc: Location,
}

impl Mat1 {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let id = r.id(1, "MID")?;
        let e = r.real_opt(2, "E")?;
        let g = r.real_opt(3, "G")?;
        let nu = r.real_opt(4, "NU")?;
        let rho = r.real_or(5, "RHO", 0.0)?;
        for (k, n) in [
            (6, "A"),
            (7, "TREF"),
            (8, "GE"),
            (9, "ST"),
            (10, "SC"),
            (11, "SS"),
        ] {
            r.real_opt(k, n)?;
        }
        r.int_opt(12, "MCSID")?;
        r.no_fields_after(12)?;
        let (e, g, nu) = match (e, g, nu) {
            (None, None, _) => {
                return Err(r.error(
                    2,
                    "E",
                    FieldProblem::Invalid("E and G cannot both be blank".into()),
                ));
            }
            (Some(e), Some(g), Some(nu)) => (e, g, nu),
            (Some(e), Some(g), None) => (e, g, if g != 0.0 { e / (2.0 * g) - 1.0 } else { 0.0 }),
            (Some(e), None, Some(nu)) => (e, e / (2.0 * (1.0 + nu)), nu),
            (None, Some(g), Some(nu)) => (2.0 * (1.0 + nu) * g, g, nu),
            (Some(e), None, None) => (e, 0.0, 0.0),
            (None, Some(g), None) => (0.0, g, 0.0),
        };
        if e < 0.0 || g < 0.0 || rho < 0.0 {
            return Err(r.error(
                2,
                "E",
                FieldProblem::Invalid("E, G and RHO must be >= 0".into()),
            ));
        }
        Ok(Mat1 {
            id,
            e,
            g,
            nu,
            rho,
            loc: r.location(),
        })
    }
}
