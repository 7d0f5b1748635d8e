//! The ROM file layout (schema version 2): a small JSON header that a reader can open (what the model is:
//! its modes and frequencies, sizes, units, provenance and fit diagnostics, and the name, size and checksum
//! of its tensor file) beside a MessagePack file (`rmp-serde`) of the large parts: grids, mass points, mode
//! components, monomials, stiffness tensors and strain-energy coefficients, every number an exact f64.
//!
//! Version 1 files, the whole model as one JSON document, are still read: [`parse_json`] tells the two apart by
//! the header's `tensors` entry. Encoding and decoding work on text and bytes; the application layer
//! (`app::rom_file`) reads and writes the files.

use super::model::{
    FitReport, MassPoint, Matrix, Provenance, ReducedModel, RetainedMode, RomGrid, StiffnessForm,
};
use super::monomials::Monomials;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// What the header's `format` entry says.
pub const FORMAT: &str =
    "flexrom reduced-order model: JSON header, tensors in the MessagePack file it names";

/// The encoding named in the header.
pub const ENCODING: &str = "MessagePack (rmp-serde, named fields), f64 numbers";

/// Why a ROM file's text or tensor bytes do not make a model.
#[derive(Debug, thiserror::Error)]
pub enum RomFormatError {
    /// The JSON is malformed or misses a field.
    #[error("not a flexrom ROM file: {0}")]
    Json(#[from] serde_json::Error),
    /// A schema version this build does not read.
    #[error("ROM schema version {found} (this flexrom reads {readable})")]
    Version { found: u32, readable: &'static str },
    /// The tensor file is not the one the header was written with.
    #[error(
        "the tensor file {file} does not belong to this header ({what}); fit again to rewrite both"
    )]
    Mismatch { file: String, what: String },
    /// The tensor bytes do not decode.
    #[error("the tensor file {file} is not a flexrom tensor file: {message}")]
    Tensors { file: String, message: String },
    /// The tensors could not be encoded.
    #[error("cannot encode the tensors: {0}")]
    Encode(String),
}

/// The sizes of a model (the header states them; the tensor file holds the numbers).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct RomSizes {
    pub modes: usize,
    pub grids: usize,
    pub mass_points: usize,
    /// Rows of the displacement field: 6 per grid, 3 per mass point.
    pub field_rows: usize,
    pub field_monomials: usize,
    pub stiffness_monomials: usize,
    pub energy_monomials: usize,
}

impl RomSizes {
    /// The sizes of `rom`.
    pub fn of(rom: &ReducedModel) -> Self {
        RomSizes {
            modes: rom.m(),
            grids: rom.grids.len(),
            mass_points: rom.mass_points.len(),
            field_rows: rom.rows(),
            field_monomials: rom.field_monomials.len(),
            stiffness_monomials: rom.stiffness_monomials.len(),
            energy_monomials: rom.energy_monomials.len(),
        }
    }
}

/// The tensor file a header refers to.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct TensorFile {
    /// File name, in the header's folder.
    pub file: String,
    pub encoding: String,
    /// Size in bytes.
    pub bytes: u64,
    /// FNV-1a 64-bit hash of the bytes (hex).
    pub fnv1a64: String,
    /// The parts it holds, in order.
    pub contents: Vec<String>,
}

/// The JSON header of a ROM file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RomHeader {
    pub format: String,
    pub schema_version: u32,
    pub provenance: Provenance,
    pub modes: Vec<RetainedMode>,
    pub sizes: RomSizes,
    /// Units of the quantities, by name.
    pub units: BTreeMap<String, String>,
    /// The form the static solve uses by default.
    pub stiffness_form: StiffnessForm,
    pub fit: FitReport,
    pub tensors: TensorFile,
}

/// The parts held by the tensor file, borrowed from a model (for writing).
#[derive(Serialize)]
struct TensorsRef<'a> {
    grids: &'a [RomGrid],
    mass_points: &'a [MassPoint],
    phi: &'a Matrix,
    field_monomials: &'a Monomials,
    phi_higher: &'a Matrix,
    stiffness_monomials: &'a Monomials,
    stiffness: &'a Matrix,
    energy_monomials: &'a Monomials,
    energy: &'a [f64],
}

/// The parts held by the tensor file (as read).
#[derive(Deserialize)]
struct Tensors {
    grids: Vec<RomGrid>,
    mass_points: Vec<MassPoint>,
    phi: Matrix,
    field_monomials: Monomials,
    phi_higher: Matrix,
    stiffness_monomials: Monomials,
    stiffness: Matrix,
    energy_monomials: Monomials,
    energy: Vec<f64>,
}

/// The names of [`Tensors`]' parts, in order (the header lists them).
const TENSOR_PARTS: [&str; 9] = [
    "grids",
    "mass_points",
    "phi",
    "field_monomials",
    "phi_higher",
    "stiffness_monomials",
    "stiffness",
    "energy_monomials",
    "energy",
];

/// The units the header states.
fn units() -> BTreeMap<String, String> {
    [
        (
            "q",
            "kg^(1/2) m: modal coordinates of the mass-normalized clamped modes (Phi^T M Phi = 1)",
        ),
        (
            "field rows",
            "per grid 3 translations [m] and a rotation vector [rad], then per mass point 3 translations [m] \
             (basic frame)",
        ),
        ("grids.x, mass_points.x", "m (basic frame, reference)"),
        ("mass_points.mass", "kg"),
        ("mass_points.inertia", "kg m^2 (about the point, basic frame)"),
        ("modes.frequency_hz", "Hz"),
        ("modes.omega2", "rad^2/s^2"),
        (
            "phi, phi_higher",
            "field-row unit per q (phi), per monomial of q (phi_higher)",
        ),
        (
            "stiffness, energy",
            "generalized force per monomial of q (stiffness); strain energy [J] per monomial of q (energy)",
        ),
        (
            "provenance.max_tip_deflection_m, provenance.reference_length_m",
            "m",
        ),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v.to_string()))
    .collect()
}

/// FNV-1a, 64 bits: a cheap check that a tensor file is the one its header was written with.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The tensor file's name for a header file name: `rom.json` -> `rom.tensors.msgpack`.
pub fn tensor_file_name(header_file_name: &str) -> String {
    let stem = header_file_name
        .strip_suffix(".json")
        .unwrap_or(header_file_name);
    format!("{stem}.tensors.msgpack")
}

/// Encode `rom` as a header (pretty JSON) naming `tensor_file`, and the tensor bytes.
pub fn encode(rom: &ReducedModel, tensor_file: &str) -> Result<(String, Vec<u8>), RomFormatError> {
    let tensors = rmp_serde::to_vec_named(&TensorsRef {
        grids: &rom.grids,
        mass_points: &rom.mass_points,
        phi: &rom.phi,
        field_monomials: &rom.field_monomials,
        phi_higher: &rom.phi_higher,
        stiffness_monomials: &rom.stiffness_monomials,
        stiffness: &rom.stiffness,
        energy_monomials: &rom.energy_monomials,
        energy: &rom.energy,
    })
    .map_err(|e| RomFormatError::Encode(e.to_string()))?;
    let header = RomHeader {
        format: FORMAT.to_string(),
        schema_version: super::model::SCHEMA_VERSION,
        provenance: rom.provenance.clone(),
        modes: rom.modes.clone(),
        sizes: RomSizes::of(rom),
        units: units(),
        stiffness_form: rom.stiffness_form,
        fit: rom.fit.clone(),
        tensors: TensorFile {
            file: tensor_file.to_string(),
            encoding: ENCODING.to_string(),
            bytes: tensors.len() as u64,
            fnv1a64: format!("{:016x}", fnv1a64(&tensors)),
            contents: TENSOR_PARTS.iter().map(|s| s.to_string()).collect(),
        },
    };
    let mut text = serde_json::to_string_pretty(&header)?;
    text.push('\n');
    Ok((text, tensors))
}

/// What a ROM file's JSON holds.
#[derive(Debug)]
pub enum RomJson {
    /// A header (schema version 2): the tensors are in the file it names.
    Header(Box<RomHeader>),
    /// The whole model in one document (schema version 1).
    Whole(Box<ReducedModel>),
}

/// Parse a ROM file's JSON: a header, or a whole model of schema version 1.
pub fn parse_json(text: &str) -> Result<RomJson, RomFormatError> {
    #[derive(Deserialize)]
    struct Probe {
        schema_version: u32,
        tensors: Option<serde::de::IgnoredAny>,
    }
    let probe: Probe = serde_json::from_str(text)?;
    let current = super::model::SCHEMA_VERSION;
    match (probe.schema_version, probe.tensors.is_some()) {
        (v, true) if v == current => Ok(RomJson::Header(Box::new(serde_json::from_str(text)?))),
        (1, false) => Ok(RomJson::Whole(Box::new(serde_json::from_str(text)?))),
        (found, _) => Err(RomFormatError::Version {
            found,
            readable: "1, one JSON document, and 2, a JSON header with a tensor file",
        }),
    }
}

/// The model of `header` with the tensors `bytes` (checked against the header's size and checksum).
pub fn decode(header: RomHeader, bytes: &[u8]) -> Result<ReducedModel, RomFormatError> {
    let file = header.tensors.file.clone();
    let mismatch = |what: String| RomFormatError::Mismatch {
        file: file.clone(),
        what,
    };
    if bytes.len() as u64 != header.tensors.bytes {
        return Err(mismatch(format!(
            "{} bytes, the header says {}",
            bytes.len(),
            header.tensors.bytes
        )));
    }
    let hash = format!("{:016x}", fnv1a64(bytes));
    if hash != header.tensors.fnv1a64 {
        return Err(mismatch(format!(
            "checksum {hash}, the header says {}",
            header.tensors.fnv1a64
        )));
    }
    let t: Tensors = rmp_serde::from_slice(bytes).map_err(|e| RomFormatError::Tensors {
        file: file.clone(),
        message: e.to_string(),
    })?;
    let rom = ReducedModel {
        schema_version: header.schema_version,
        provenance: header.provenance,
        modes: header.modes,
        grids: t.grids,
        mass_points: t.mass_points,
        phi: t.phi,
        field_monomials: t.field_monomials,
        phi_higher: t.phi_higher,
        stiffness_monomials: t.stiffness_monomials,
        stiffness: t.stiffness,
        energy_monomials: t.energy_monomials,
        energy: t.energy,
        stiffness_form: header.stiffness_form,
        fit: header.fit,
    };
    let sizes = RomSizes::of(&rom);
    if sizes != header.sizes {
        return Err(mismatch(format!(
            "sizes {sizes:?}, the header says {:?}",
            header.sizes
        )));
    }
    Ok(rom)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tensor_file_names() {
        assert_eq!(tensor_file_name("rom.json"), "rom.tensors.msgpack");
        assert_eq!(tensor_file_name("rom"), "rom.tensors.msgpack");
        assert_eq!(tensor_file_name("a.rom.json"), "a.rom.tensors.msgpack");
    }

    #[test]
    fn fnv1a64_reference_values() {
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
    }

    #[test]
    fn unknown_versions_are_refused() {
        let e = parse_json(r#"{"schema_version": 7}"#).unwrap_err();
        assert!(e.to_string().contains("schema version 7"), "{e}");
    }
}
