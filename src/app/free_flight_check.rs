//! The free-flight check of a reduced-order model: the linearized free vibration of its mass
//! points with its modes (six rigid-body zeros first, from [`crate::flight::FreeFlexibleBody`])
//! against the free-free modes of the full finite-element model (no SPC, lumped mass like the
//! mass points). Frequencies in Hz; the ROM's are Rayleigh-Ritz upper bounds of the full ones.

use crate::fe::assembly::assemble;
use crate::fe::beam::MassKind;
use crate::fe::modes::lowest_modes;
use crate::fe::structure::{Structure, StructureOptions};
use crate::flight::FreeFlexibleBody;
use crate::model::Model;
use crate::rom::ReducedModel;
use serde::Serialize;

/// The ROM's mass model in free flight against the full model's free-free modes.
#[derive(Debug, Clone, Serialize)]
pub struct FreeFlight {
    /// Free vibration frequencies of the ROM flying free (Hz), rigid-body zeros first.
    pub rom_hz: Vec<f64>,
    /// The lowest `6 + m` free-free frequencies of the full model (Hz).
    pub full_model_hz: Vec<f64>,
    /// Why a part could not be computed.
    pub notes: Vec<String>,
}

/// The free-flight check of `rom` against `model` (the deck it was fitted on); a part that cannot
/// be computed is left empty with a note.
pub fn free_flight(model: &Model, rom: &ReducedModel) -> FreeFlight {
    let mut notes = Vec::new();
    let rom_hz = FreeFlexibleBody::new(rom)
        .free_vibration_frequencies_hz()
        .unwrap_or_else(|e| {
            notes.push(format!("ROM: {e}"));
            Vec::new()
        });
    let full = Structure::new(
        model,
        StructureOptions {
            spc_set: None,
            mass: MassKind::Lumped,
        },
    )
    .map_err(anyhow::Error::from)
    .and_then(|s| Ok(assemble(&s)?))
    .and_then(|sys| Ok(lowest_modes(&sys.stiffness, &sys.mass, 6 + rom.m())?));
    let full_model_hz = match full {
        Ok(m) => m.frequencies_hz(),
        Err(e) => {
            notes.push(format!("full model free-free modes: {e}"));
            Vec::new()
        }
    };
    FreeFlight {
        rom_hz,
        full_model_hz,
        notes,
    }
}
