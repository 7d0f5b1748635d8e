//! Words for the retained modes of a reduced-order model, so that a residual or a vanishing stiffness can be named
//! by what it moves: "mode 3 (torsion, 4.12 Hz)".
//!
//! A mode's kind is the largest of its squared grid motions summed over the ROM's grids: vertical translation
//! (z, "bending"), chordwise translation (x, "in-plane bending"), spanwise translation (y, "axial"), and the
//! rotation about the body y axis times a characteristic chord c ("torsion": the nose-up twist of a wing along
//! y moves its leading and trailing edges by about c theta / 2 each). Body frame `b`, SI units.

use crate::rom::model::ReducedModel;

/// The kind of a mode (see the module docs).
pub fn mode_kind(rom: &ReducedModel, p: usize, chord_m: f64) -> &'static str {
    let mut parts = [0.0_f64; 4];
    for g in 0..rom.grids.len() {
        let r = 6 * g;
        let v = |k: usize| rom.phi.at(r + k, p);
        parts[0] += v(2).powi(2);
        parts[1] += v(0).powi(2);
        parts[2] += v(1).powi(2);
        parts[3] += (chord_m * v(4)).powi(2);
    }
    let names = ["bending", "in-plane bending", "axial", "torsion"];
    let k = (0..4).fold(0, |a, b| if parts[b] > parts[a] { b } else { a });
    names[k]
}

/// "mode N (kind, f Hz)" for every retained mode; `chord_m` [m] is the characteristic chord of the torsion test.
pub fn mode_labels(rom: &ReducedModel, chord_m: f64) -> Vec<String> {
    (0..rom.m())
        .map(|p| {
            format!(
                "mode {} ({}, {:.3} Hz)",
                p + 1,
                mode_kind(rom, p, chord_m),
                rom.modes[p].frequency_hz
            )
        })
        .collect()
}
