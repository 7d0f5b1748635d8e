//! The aerodynamic monitor-point cards: MONPNT1 (the integrated loads of a component's boxes about a point) and
//! AECOMP (the component: lists of CAERO1 boxes). Ids and names as the deck gives them; `model::aero_monitors`
//! resolves the boxes and the frames. MONPNT2, MONPNT3 and MONDSP1 are read past by name (`aero::READ_PAST`).

use crate::bdf::error::{BdfError, FieldProblem, Location};
use crate::bdf::reader::{CardReader, Components};

/// `MONPNT1 NAME LABEL; AXES COMP CP X Y Z CD`: a monitor point: the aerodynamic loads of the boxes of the AECOMP
/// named COMP, the force components and the moments about the point (X, Y, Z) [m] of system CP, resolved in system
/// CD (CP when blank), those of AXES (`123456`: the forces 1-3, the moments 4-6).
#[derive(Debug, Clone)]
pub struct Monpnt1 {
    pub name: String,
    /// The label (fields 2 to 8 of the first line, as written).
    pub label: String,
    pub axes: Components,
    pub component: String,
    pub cp: u32,
    pub point: [f64; 3],
    pub cd: u32,
    pub loc: Location,
}

impl Monpnt1 {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let label = (2..=8)
            .map(|i| r.text(i))
            .filter(|t| !t.is_empty())
            .collect::<Vec<_>>()
            .join(" ");
        let cp = r.id_opt(11, "CP")?.unwrap_or(0);
        let m = Monpnt1 {
            name: r.string(1, "NAME")?,
            label,
            axes: r.components(9, "AXES")?,
            component: r.string(10, "COMP")?,
            cp,
            point: [
                r.real_or(12, "X", 0.0)?,
                r.real_or(13, "Y", 0.0)?,
                r.real_or(14, "Z", 0.0)?,
            ],
            cd: r.id_opt(15, "CD")?.unwrap_or(cp),
            loc: r.location(),
        };
        r.no_fields_after(15)?;
        Ok(m)
    }
}

/// How an AECOMP lists its boxes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ComponentList {
    /// AELIST ids: lists of box ids.
    Aelist,
    /// CAERO1 ids: every box of each panel.
    Caero,
}

/// `AECOMP NAME LISTTYPE LISTID1 LISTID2 ...`: an aerodynamic component, the boxes of AELISTs or of whole CAERO1
/// panels (LISTTYPE AELIST or CAERO; SET1, the structural grids of a structural monitor, is refused).
#[derive(Debug, Clone)]
pub struct Aecomp {
    pub name: String,
    pub list: ComponentList,
    pub ids: Vec<u32>,
    pub loc: Location,
}

impl Aecomp {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let t = r.string(2, "LISTTYPE")?;
        let list = match t.as_str() {
            "AELIST" => ComponentList::Aelist,
            "CAERO" => ComponentList::Caero,
            "SET1" => {
                return Err(r.error(
                    2,
                    "LISTTYPE",
                    FieldProblem::Invalid(
                        "SET1: a component of structural grids; flexrom monitors the aerodynamic boxes of \
                         AELIST or CAERO lists only"
                            .into(),
                    ),
                ));
            }
            _ => {
                return Err(r.error(
                    2,
                    "LISTTYPE",
                    FieldProblem::Invalid(format!("{t}: AELIST, CAERO or SET1")),
                ));
            }
        };
        let ids = r.id_list(3, "LISTIDi")?;
        if ids.is_empty() {
            return Err(r.error(3, "LISTID1", FieldProblem::Missing));
        }
        Ok(Aecomp {
            name: r.string(1, "NAME")?,
            list,
            ids,
            loc: r.location(),
        })
    }
}
