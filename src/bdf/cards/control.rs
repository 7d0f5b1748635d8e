//! Control cards in the bulk data: PARAM, EIGRL.

use crate::bdf::error::{BdfError, FieldProblem, Location};
use crate::bdf::field::{Value, classify};
use crate::bdf::reader::CardReader;

/// `PARAM N V1 V2`: a named parameter. Only WTMASS has an effect in flexrom; the others are
/// kept and reported.
#[derive(Debug, Clone)]
pub struct Param {
    pub name: String,
    pub value: ParamValue,
    pub loc: Location,
}

/// The value of a PARAM.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum ParamValue {
    Int(i64),
    Real(f64),
    Text(String),
    Blank,
}

impl Param {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let name = r.string(1, "N")?;
        let t = r.text(2);
        let value = if t.is_empty() {
            ParamValue::Blank
        } else {
            match classify(t) {
                Some(Value::Int(i)) => ParamValue::Int(i),
                Some(Value::Real(x)) => ParamValue::Real(x),
                Some(Value::Text) => ParamValue::Text(t.to_ascii_uppercase()),
                None => return Err(r.error(2, "V1", FieldProblem::NotANumber(t.to_string()))),
            }
        };
        if name == "WTMASS" {
            match value {
                ParamValue::Real(x) if x > 0.0 => {}
                _ => {
                    return Err(r.error(
                        2,
                        "V1",
                        FieldProblem::Invalid("WTMASS must be a positive real".into()),
                    ));
                }
            }
        }
        Ok(Param {
            name,
            value,
            loc: r.location(),
        })
    }
}

/// `EIGRL SID V1 V2 ND MSGLVL MAXSET SHFSCL NORM`: real eigenvalue extraction request
/// (frequency range V1..V2 in Hz, number of roots ND).
#[derive(Debug, Clone)]
pub struct Eigrl {
    pub sid: u32,
    pub v1_hz: Option<f64>,
    pub v2_hz: Option<f64>,
    pub nd: Option<u32>,
    pub norm: String,
    pub loc: Location,
}

impl Eigrl {
    pub fn read(r: &CardReader) -> Result<Self, BdfError> {
        let nd = r.int_opt(4, "ND")?;
        if nd.is_some_and(|n| n <= 0) {
            return Err(r.error(4, "ND", FieldProblem::Invalid("must be > 0".into())));
        }
        let e = Eigrl {
            sid: r.id(1, "SID")?,
            v1_hz: r.real_opt(2, "V1")?,
            v2_hz: r.real_opt(3, "V2")?,
            nd: nd.map(|n| n as u32),
            norm: r.string_opt(8, "NORM")?.unwrap_or_else(|| "MASS".into()),
            loc: r.location(),
        };
        r.int_opt(5, "MSGLVL")?;
        r.int_opt(6, "MAXSET")?;
        r.real_opt(7, "SHFSCL")?;
        Ok(e)
    }
}
