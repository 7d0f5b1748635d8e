//! `flexrom fly DECK`: the deck's gust request (`model::gust_request`: GUST with its TLOAD1/DLOAD and TABLED1)
//! flown in the time domain by the flight engine of `flexrom fly CASE.toml`: the deck's case (`deck_case`: the case
//! TOML beside the deck, which must give the `[time]` table, else the deck's own) at the GUST's flight speed V
//! [m/s] and the AERO density, with the gust as tabulated gust profiles frozen in the air.
//!
//! Nastran's gust angle WG T(t - tau - (x - X0) / V) at the aerodynamic x [m] and time t [s] is, in flexrom's
//! frozen gust of penetration xi = X0 - x + V t [m] (the air moving aft at V past the wing, or the aircraft
//! flying forward at V through still air; x0 the gust's `front_x_m`), the vertical velocity
//!   w(xi) = WG V T(xi / V - tau)  [m/s],
//! so each TLOAD1 gives one [`GustProfile::Tabulated`] of the points (V (t_i + tau), T(t_i)) with the amplitude
//! WG V S S_i (S S_i its DLOAD scale, 1 for a lone TLOAD1), along +z of the frame `g` (the aerodynamic frame of a
//! clamped wing at zero angle of attack; a tunnel angle alpha tilts the stream, whose x speed is then V cos alpha).

use crate::aero::flow::{Gust, GustProfile, SpanwiseShape};
use crate::app::aeroelastic_case::AeroelasticCase;
use crate::app::deck_analysis::{DeckAnalysisError, beside_case, deck_case};
use crate::math::Vec3;
use crate::model::gust_request::{GustRequest, gust_requests};
use std::path::Path;

/// The gusts of a request (see the module documentation): one tabulated profile per time function.
pub fn request_gusts(r: &GustRequest) -> Vec<Gust> {
    let v = r.speed_m_s;
    r.functions
        .iter()
        .map(|f| Gust {
            profile: GustProfile::Tabulated(
                f.points
                    .iter()
                    .map(|&(t, y)| (v * (t + f.delay_s), y))
                    .collect(),
            ),
            amplitude_m_s: r.wg * v * f.scale,
            length_m: 0.0,
            front_x_m: r.x0_m,
            direction: Vec3::z(),
            spanwise: SpanwiseShape::Uniform,
            semi_span_m: 1.0,
        })
        .collect()
}

/// The case of the deck at `deck_path` set to its one gust request: at the GUST's speed V (a default time step
/// follows it: U dt one panel length), the AERO density, with the request's gusts ([`request_gusts`]). The case
/// must have a `[time]` table (the case TOML beside the deck gives it) and no `[[gust]]` of its own.
pub fn deck_gust_case(
    deck_path: &Path,
    rom: Option<&Path>,
) -> Result<(AeroelasticCase, GustRequest), DeckAnalysisError> {
    let deck = crate::bdf::parse_files(&[deck_path])?;
    let mut requests = gust_requests(&deck)?;
    if requests.is_empty() {
        return Err(DeckAnalysisError::NoRequest {
            deck: deck_path.to_path_buf(),
            what: "gust response (GUST = in the case control, SOL 146)",
        });
    }
    if requests.len() > 1 {
        return Err(DeckAnalysisError::SeveralGusts {
            deck: deck_path.to_path_buf(),
            subcases: requests.iter().map(|r| r.subcase).collect(),
        });
    }
    let r = requests.remove(0);
    let mut case = deck_case(deck_path, rom)?;
    let at = || beside_case(deck_path).display().to_string();
    if case.time.is_none() {
        return Err(DeckAnalysisError::GustCase {
            case: at(),
            msg: format!(
                "flying GUST {} of {} needs the duration and time step of a [time] table: give a case TOML \
                 beside the deck with one",
                r.gust_id,
                deck_path.display()
            ),
        });
    }
    if !case.gusts.is_empty() {
        return Err(DeckAnalysisError::GustCase {
            case: at(),
            msg: format!(
                "the case has [[gust]] tables of its own: the deck's GUST {} is the gust of `flexrom fly DECK`",
                r.gust_id
            ),
        });
    }
    case.set_speed(r.speed_m_s);
    case.air.density_kg_m3 = r.density_kg_m3;
    case.gusts = request_gusts(&r);
    Ok((case, r))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_time_function_becomes_a_frozen_gust() {
        // T = 1 at t = 0.5 s, delay 0.1 s, V = 20 m/s: the peak at xi = 20 (0.5 + 0.1) = 12 m, w = WG V S = 1.2
        let d = crate::bdf::parse_str(
            "CEND\nGUST = 7\nBEGIN BULK\nAERO,0,,1.0,1.0\nGUST,7,8,0.02,-2.0,20.0\nDLOAD,8,1.5,2.0,11\n\
             TLOAD1,11,1,0.1,,9\nTABLED1,9,,,,,,,,+\n+,0.0,0.0,0.5,1.0,1.0,0.0,ENDT\nENDDATA\n",
            "gust.bdf",
        )
        .unwrap();
        let r = gust_requests(&d).unwrap().remove(0);
        let g = &request_gusts(&r)[0];
        // xi = X0 - x: the peak at x = -2 - 12 = -14 m
        let w = |x: f64| g.velocity(&Vec3::new(x, 0.0, 0.0));
        assert!((w(-14.0) - Vec3::new(0.0, 0.0, 1.2)).norm() < 1e-12);
        assert!((w(-9.0).z - 0.6).abs() < 1e-12);
        assert_eq!((w(0.0).z, w(-40.0).z), (0.0, 0.0));
    }
}
