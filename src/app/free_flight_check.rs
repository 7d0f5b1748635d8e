//! The free-flight check of a reduced-order model: the linearized free vibration of its mass
//! points with its modes (six rigid-body zeros first, from [`crate::flight::FreeFlexibleBody`])
//! against the free-free modes of the full finite-element model (no SPC, lumped mass like the
//! mass points). Frequencies in Hz; the ROM's are Rayleigh-Ritz upper bounds of the full ones.
//!
//! A free-free mode above the highest retained clamped frequency lies outside the band the retained
//! modes span: the ROM cannot represent it (X-HALE, 12 modes: free-free modes 11 and 12 at 18 and 25 Hz,
//! 26 % and 34 % high), so it is marked [`Verdict::NotRepresented`] and not held to
//! [`FREE_FLIGHT_THRESHOLD`].

use crate::app::rom_validation::Verdict;
use crate::fe::assembly::assemble;
use crate::fe::beam::MassKind;
use crate::fe::modes::lowest_modes;
use crate::fe::structure::{Structure, StructureOptions};
use crate::flight::FreeFlexibleBody;
use crate::model::Model;
use crate::rom::ReducedModel;
use serde::Serialize;

/// Largest relative difference of a represented free-flight frequency from the full model's.
pub const FREE_FLIGHT_THRESHOLD: f64 = 0.01;

/// One elastic free-flight mode of the comparison.
#[derive(Debug, Clone, Serialize)]
pub struct FreeFlightMode {
    /// Elastic mode number (1 = the lowest after the six rigid-body modes).
    pub mode: usize,
    pub rom_hz: f64,
    pub full_model_hz: f64,
    /// `rom_hz / full_model_hz - 1`.
    pub difference_relative: f64,
    /// The full model's mode lies within the band of the retained clamped modes.
    pub represented: bool,
    /// Pass or warn against [`FREE_FLIGHT_THRESHOLD`], or not represented.
    pub verdict: Verdict,
}

/// The ROM's mass model in free flight against the full model's free-free modes.
#[derive(Debug, Clone, Serialize)]
pub struct FreeFlight {
    /// Free vibration frequencies of the ROM flying free (Hz), rigid-body zeros first.
    pub rom_hz: Vec<f64>,
    /// The lowest `6 + m` free-free frequencies of the full model (Hz).
    pub full_model_hz: Vec<f64>,
    /// The highest retained clamped frequency (Hz): modes above it are not represented.
    pub retained_up_to_hz: f64,
    /// The elastic modes side by side, with their verdicts.
    pub modes: Vec<FreeFlightMode>,
    /// Why a part could not be computed.
    pub notes: Vec<String>,
}

/// The elastic modes of `rom_hz` and `full_model_hz` (rigid-body zeros first in both) side by side:
/// represented when the full model's frequency is at most `retained_up_to_hz`.
pub fn compare_modes(
    rom_hz: &[f64],
    full_model_hz: &[f64],
    retained_up_to_hz: f64,
) -> Vec<FreeFlightMode> {
    rom_hz
        .iter()
        .zip(full_model_hz)
        .skip(6)
        .enumerate()
        .map(|(k, (&a, &b))| {
            let difference_relative = a / b - 1.0;
            let represented = b <= retained_up_to_hz;
            let verdict = if !represented {
                Verdict::NotRepresented
            } else if difference_relative.abs() <= FREE_FLIGHT_THRESHOLD {
                Verdict::Pass
            } else {
                Verdict::Warn
            };
            FreeFlightMode {
                mode: k + 1,
                rom_hz: a,
                full_model_hz: b,
                difference_relative,
                represented,
                verdict,
            }
        })
        .collect()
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
    let retained_up_to_hz = rom.modes.iter().map(|m| m.frequency_hz).fold(0.0, f64::max);
    FreeFlight {
        modes: compare_modes(&rom_hz, &full_model_hz, retained_up_to_hz),
        rom_hz,
        full_model_hz,
        retained_up_to_hz,
        notes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modes_above_the_retained_band_are_marked_and_not_judged() {
        let rigid = [0.0; 6];
        let rom: Vec<f64> = rigid.iter().copied().chain([1.0, 2.05, 23.2]).collect();
        let full: Vec<f64> = rigid.iter().copied().chain([1.0, 2.0, 18.4]).collect();
        let m = compare_modes(&rom, &full, 9.0);
        let v: Vec<Verdict> = m.iter().map(|m| m.verdict).collect();
        assert_eq!(v, [Verdict::Pass, Verdict::Warn, Verdict::NotRepresented]);
        assert_eq!(m[2].mode, 3);
    }
}
