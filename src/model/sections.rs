//! Section properties of the PBEAML/PBARL shapes (MSC/NX library MSCBML0), from their
//! dimensions, in closed form.
//!
//! Axes: as in the library figures, element y along the figures' vertical axis ("height") and
//! element z along their horizontal axis ("width"). I1 = ∫ y² dA (about the horizontal axis:
//! bending in plane 1 uses the height), I2 = ∫ z² dA, I12 = ∫ y z dA with z to the right and y
//! up in the figure, all about the centroid.
//!
//! Dimensions (w = width along z, h = height along y, t = thickness):
//!
//! | type | DIM1 .. DIMn |
//! |---|---|
//! | ROD | radius |
//! | TUBE | outer radius, inner radius |
//! | TUBE2 | outer radius, wall t |
//! | I | h, bottom flange w, top flange w, web t, bottom flange t, top flange t |
//! | I1 | flange w minus web t (overhang of both sides), web t, web clear h, h |
//! | CHAN | flange w, h, web t, flange t (web on the left) |
//! | CHAN1 | flange overhang past the web, web t, web clear h, h |
//! | CHAN2 | leg t, base t, h, w (a U opening up) |
//! | T | flange w, h, flange t, web t (flange on top) |
//! | T1 | flange h, web length, flange t, web t (vertical flange, web to its right) |
//! | T2 | base w, h, base t, stem t (flange at the bottom) |
//! | BOX | w, h, top/bottom wall t, side wall t |
//! | BOX1 | w, h, top t, bottom t, left t, right t |
//! | BAR | w, h |
//! | CROSS | total arm length (both arms), vertical bar w, vertical bar h, arm t |
//! | H | web length between the bars, total bar w (both bars), bar h, web t |
//! | Z | flange overhang, web t, web clear h, h (top flange to the right, bottom to the left) |
//! | HEXA | horizontal run of the sloped corners, w, h |
//! | HAT | h, t, crown w (outer), brim w (each side) |
//! | HAT1 | base plate w, h, crown w, hat t, base plate t (a hat closed by a plate) |
//! | DBOX | w, h, left cell w (to the middle wall's centre), left t, middle t, right t, top-left t, bottom-left t, top-right t, bottom-right t |
//! | L | w, h, horizontal leg t, vertical leg t |
//!
//! A, I1, I2, I12 are exact for these outlines (sums over rectangles, the hexagon's two
//! triangles in closed form). Torsion constant J: exact for ROD, TUBE, TUBE2 (polar moment);
//! BAR: the Saint-Venant series `a b³ (1/3 - 0.21 (b/a)(1 - b⁴/(12 a⁴)))`, a ≥ b; HEXA: Saint-
//! Venant's solid-section approximation `A⁴ / (40 Ip)`; closed thin walls (BOX, BOX1, HAT1 with
//! its cell, DBOX with its two cells): Bredt-Batho on the wall centre lines, `4 Am² / ∮ ds/t`
//! (two cells: the shear flows of both, with the shared wall); open thin walls (I, I1, CHAN,
//! CHAN1, CHAN2, T, T1, T2, CROSS, H, Z, HAT, L): `Σ b t³ / 3` over the rectangles of the
//! outline (b the long, t the short side).

use super::property::{Section, Station};
use crate::bdf::cards::{ShapeStation, ShapeType};
use std::f64::consts::PI;

/// An axis-aligned rectangle of the outline, figure coordinates: horizontal `h0..h1` (element
/// z), vertical `v0..v1` (element y).
#[derive(Clone, Copy, Debug)]
struct Rect {
    h0: f64,
    h1: f64,
    v0: f64,
    v1: f64,
}

fn rect(h0: f64, h1: f64, v0: f64, v1: f64) -> Rect {
    Rect { h0, h1, v0, v1 }
}

/// Area, first and second moments about the figure origin.
#[derive(Default, Clone, Copy)]
struct Moments {
    a: f64,
    sh: f64,
    sv: f64,
    hh: f64,
    vv: f64,
    hv: f64,
}

impl Moments {
    fn of_rect(r: &Rect) -> Moments {
        let (w, h) = (r.h1 - r.h0, r.v1 - r.v0);
        let a = w * h;
        let (ch, cv) = ((r.h0 + r.h1) / 2.0, (r.v0 + r.v1) / 2.0);
        Moments {
            a,
            sh: a * ch,
            sv: a * cv,
            hh: h * w.powi(3) / 12.0 + a * ch * ch,
            vv: w * h.powi(3) / 12.0 + a * cv * cv,
            hv: a * ch * cv,
        }
    }

    fn add(self, o: Moments) -> Moments {
        Moments {
            a: self.a + o.a,
            sh: self.sh + o.sh,
            sv: self.sv + o.sv,
            hh: self.hh + o.hh,
            vv: self.vv + o.vv,
            hv: self.hv + o.hv,
        }
    }

    /// (A, I1 = ∫ v², I2 = ∫ h², I12 = ∫ h v), about the centroid.
    fn central(self) -> (f64, f64, f64, f64) {
        let (ch, cv) = (self.sh / self.a, self.sv / self.a);
        (
            self.a,
            self.vv - self.a * cv * cv,
            self.hh - self.a * ch * ch,
            self.hv - self.a * ch * cv,
        )
    }
}

fn union(rects: &[Rect]) -> (f64, f64, f64, f64) {
    rects
        .iter()
        .map(Moments::of_rect)
        .fold(Moments::default(), Moments::add)
        .central()
}

/// Σ b t³ / 3 over the rectangles (b the long side, t the short one).
fn open_torsion(rects: &[Rect]) -> f64 {
    rects
        .iter()
        .map(|r| {
            let (w, h) = (r.h1 - r.h0, r.v1 - r.v0);
            w.max(h) * w.min(h).powi(3) / 3.0
        })
        .sum()
}

/// Saint-Venant series for a solid rectangle.
fn solid_rect_torsion(w: f64, h: f64) -> f64 {
    let (a, b) = (w.max(h), w.min(h));
    a * b.powi(3) * (1.0 / 3.0 - 0.21 * (b / a) * (1.0 - b.powi(4) / (12.0 * a.powi(4))))
}

/// Bredt-Batho for one cell of centre-line width `bm` and height `hm` with walls top, bottom,
/// left, right of thickness `t`.
fn bredt(bm: f64, hm: f64, t: [f64; 4]) -> f64 {
    let am = bm * hm;
    4.0 * am * am / (bm / t[0] + bm / t[1] + hm / t[2] + hm / t[3])
}

/// The outline of a rectangle-built shape, or `None` for the round shapes and HEXA.
fn rectangles(shape: ShapeType, d: &[f64]) -> Option<Vec<Rect>> {
    use ShapeType as S;
    let r = match shape {
        S::I => {
            let (h, wb, wt, tw, tb, tt) = (d[0], d[1], d[2], d[3], d[4], d[5]);
            vec![
                rect(-wb / 2.0, wb / 2.0, 0.0, tb),
                rect(-wt / 2.0, wt / 2.0, h - tt, h),
                rect(-tw / 2.0, tw / 2.0, tb, h - tt),
            ]
        }
        S::I1 => {
            let (b, tw, hw, h) = (d[0] + d[1], d[1], d[2], d[3]);
            let tf = (h - hw) / 2.0;
            vec![
                rect(-b / 2.0, b / 2.0, 0.0, tf),
                rect(-b / 2.0, b / 2.0, h - tf, h),
                rect(-tw / 2.0, tw / 2.0, tf, h - tf),
            ]
        }
        S::Chan => {
            let (wf, h, tw, tf) = (d[0], d[1], d[2], d[3]);
            vec![
                rect(0.0, tw, tf, h - tf),
                rect(0.0, wf, 0.0, tf),
                rect(0.0, wf, h - tf, h),
            ]
        }
        S::Chan1 => {
            let (b, tw, hw, h) = (d[0] + d[1], d[1], d[2], d[3]);
            let tf = (h - hw) / 2.0;
            vec![
                rect(0.0, tw, tf, h - tf),
                rect(0.0, b, 0.0, tf),
                rect(0.0, b, h - tf, h),
            ]
        }
        S::Chan2 => {
            let (tl, tb, h, w) = (d[0], d[1], d[2], d[3]);
            vec![
                rect(0.0, w, 0.0, tb),
                rect(0.0, tl, tb, h),
                rect(w - tl, w, tb, h),
            ]
        }
        S::T => {
            let (wf, h, tf, tw) = (d[0], d[1], d[2], d[3]);
            vec![
                rect(-wf / 2.0, wf / 2.0, h - tf, h),
                rect(-tw / 2.0, tw / 2.0, 0.0, h - tf),
            ]
        }
        S::T1 => {
            let (hf, lw, tf, tw) = (d[0], d[1], d[2], d[3]);
            vec![
                rect(0.0, tf, -hf / 2.0, hf / 2.0),
                rect(tf, tf + lw, -tw / 2.0, tw / 2.0),
            ]
        }
        S::T2 => {
            let (wb, h, tb, ts) = (d[0], d[1], d[2], d[3]);
            vec![
                rect(-wb / 2.0, wb / 2.0, 0.0, tb),
                rect(-ts / 2.0, ts / 2.0, tb, h),
            ]
        }
        S::Box => {
            let (w, h, ttb, ts) = (d[0], d[1], d[2], d[3]);
            vec![
                rect(0.0, w, 0.0, ttb),
                rect(0.0, w, h - ttb, h),
                rect(0.0, ts, ttb, h - ttb),
                rect(w - ts, w, ttb, h - ttb),
            ]
        }
        S::Box1 => {
            let (w, h, tt, tb, tl, tr) = (d[0], d[1], d[2], d[3], d[4], d[5]);
            vec![
                rect(0.0, tl, 0.0, h),
                rect(w - tr, w, 0.0, h),
                rect(tl, w - tr, h - tt, h),
                rect(tl, w - tr, 0.0, tb),
            ]
        }
        S::Bar => vec![rect(0.0, d[0], 0.0, d[1])],
        S::Cross => {
            let (arms, wv, hv, ta) = (d[0] / 2.0, d[1] / 2.0, d[2] / 2.0, d[3] / 2.0);
            vec![
                rect(-wv, wv, -hv, hv),
                rect(-wv - arms, -wv, -ta, ta),
                rect(wv, wv + arms, -ta, ta),
            ]
        }
        S::H => {
            let (web, bars, hb, tw) = (d[0] / 2.0, d[1] / 2.0, d[2] / 2.0, d[3] / 2.0);
            vec![
                rect(-web - bars, -web, -hb, hb),
                rect(web, web + bars, -hb, hb),
                rect(-web, web, -tw, tw),
            ]
        }
        S::Z => {
            let (o, tw, hw, h) = (d[0], d[1], d[2], d[3]);
            let tf = (h - hw) / 2.0;
            vec![
                rect(0.0, tw, tf, h - tf),
                rect(0.0, tw + o, h - tf, h),
                rect(-o, tw, 0.0, tf),
            ]
        }
        S::Hat => {
            let (h, t, wc, wb) = (d[0], d[1], d[2] / 2.0, d[3]);
            vec![
                rect(-wc, wc, h - t, h),
                rect(-wc, -wc + t, 0.0, h - t),
                rect(wc - t, wc, 0.0, h - t),
                rect(-wc - wb, -wc, 0.0, t),
                rect(wc, wc + wb, 0.0, t),
            ]
        }
        S::Hat1 => {
            let (w, h, wc, t, tp) = (d[0] / 2.0, d[1], d[2] / 2.0, d[3], d[4]);
            vec![
                rect(-w, w, 0.0, tp),
                rect(-w, -wc, tp, tp + t),
                rect(wc, w, tp, tp + t),
                rect(-wc, -wc + t, tp, h - t),
                rect(wc - t, wc, tp, h - t),
                rect(-wc, wc, h - t, h),
            ]
        }
        S::Dbox => {
            let (w, h, wl, tl, tm, tr) = (d[0], d[1], d[2], d[3], d[4] / 2.0, d[5]);
            let (ttl, tbl, ttr, tbr) = (d[6], d[7], d[8], d[9]);
            vec![
                rect(0.0, tl, 0.0, h),
                rect(wl - tm, wl + tm, 0.0, h),
                rect(w - tr, w, 0.0, h),
                rect(tl, wl - tm, h - ttl, h),
                rect(tl, wl - tm, 0.0, tbl),
                rect(wl + tm, w - tr, h - ttr, h),
                rect(wl + tm, w - tr, 0.0, tbr),
            ]
        }
        S::L => {
            let (w, h, th, tv) = (d[0], d[1], d[2], d[3]);
            vec![rect(0.0, w, 0.0, th), rect(0.0, tv, th, h)]
        }
        S::Rod | S::Tube | S::Tube2 | S::Hexa => return None,
    };
    Some(r)
}

/// Closed-cell torsion constants (Bredt-Batho); `None` for open and solid shapes.
fn closed_torsion(shape: ShapeType, d: &[f64]) -> Option<f64> {
    match shape {
        ShapeType::Box => {
            let (w, h, ttb, ts) = (d[0], d[1], d[2], d[3]);
            Some(bredt(w - ts, h - ttb, [ttb, ttb, ts, ts]))
        }
        ShapeType::Box1 => {
            let (w, h, tt, tb, tl, tr) = (d[0], d[1], d[2], d[3], d[4], d[5]);
            let (bm, hm) = (w - (tl + tr) / 2.0, h - (tt + tb) / 2.0);
            Some(bredt(bm, hm, [tt, tb, tl, tr]))
        }
        ShapeType::Hat1 => {
            // The cell: crown, the two webs and the base plate between them.
            let (h, wc, t, tp) = (d[1], d[2], d[3], d[4]);
            Some(bredt(wc - t, h - t / 2.0 - tp / 2.0, [t, tp, t, t]))
        }
        ShapeType::Dbox => {
            let (w, h, wl, tl, tm, tr) = (d[0], d[1], d[2], d[3], d[4], d[5]);
            let (ttl, tbl, ttr, tbr) = (d[6], d[7], d[8], d[9]);
            // Centre lines: left wall at tl/2, middle wall at wl, right wall at w - tr/2.
            let (b1, b2) = (wl - tl / 2.0, w - tr / 2.0 - wl);
            let (h1, h2) = (h - (ttl + tbl) / 2.0, h - (ttr + tbr) / 2.0);
            let (a1, a2) = (b1 * h1, b2 * h2);
            let shared = h1.min(h2) / tm;
            let d1 = b1 / ttl + b1 / tbl + h1 / tl + shared;
            let d2 = b2 / ttr + b2 / tbr + h2 / tr + shared;
            let det = d1 * d2 - shared * shared;
            Some(4.0 * (a1 * a1 * d2 + 2.0 * a1 * a2 * shared + a2 * a2 * d1) / det)
        }
        _ => None,
    }
}

/// Dimensions that do not form the shape (walls meeting or overlapping), as a message.
fn check_dims(shape: ShapeType, d: &[f64]) -> Result<(), &'static str> {
    use ShapeType as S;
    let ok = match shape {
        S::Rod | S::Bar | S::Hexa => shape != S::Hexa || 2.0 * d[0] < d[1],
        S::Tube => d[1] < d[0],
        S::Tube2 => d[1] <= d[0],
        S::I => d[4] + d[5] < d[0] && d[3] <= d[1].min(d[2]),
        S::I1 | S::Chan1 | S::Z => d[2] < d[3],
        S::Chan => 2.0 * d[3] < d[1] && d[2] < d[0],
        S::Chan2 => 2.0 * d[0] < d[3] && d[1] < d[2],
        S::T | S::T2 => d[2] < d[1] && d[3] <= d[0],
        S::T1 => d[3] <= d[0],
        S::Box => 2.0 * d[2] < d[1] && 2.0 * d[3] < d[0],
        S::Box1 => d[2] + d[3] < d[1] && d[4] + d[5] < d[0],
        S::Cross | S::H => d[3] <= d[2],
        S::Hat => 2.0 * d[1] < d[2] && d[1] < d[0],
        S::Hat1 => d[2] <= d[0] && 2.0 * d[3] < d[2] && d[3] + d[4] < d[1],
        S::Dbox => {
            d[2] < d[0]
                && d[3] + d[4] / 2.0 < d[2]
                && d[2] + d[4] / 2.0 + d[5] < d[0]
                && d[6] + d[7] < d[1]
                && d[8] + d[9] < d[1]
        }
        S::L => d[2] < d[1] && d[3] < d[0],
    };
    if ok {
        Ok(())
    } else {
        Err("walls meet or overlap (see the library figure)")
    }
}

/// Dimensions that do not form their shape (a wrong count, walls thicker than the section, ...).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{} dimensions {dims:?}: {what}", shape.name())]
pub struct ShapeError {
    /// The library shape.
    pub shape: ShapeType,
    /// The DIMi values as given (m).
    pub dims: Vec<f64>,
    /// Which condition they break.
    pub what: String,
}

/// Section properties of a shape; `d` has `shape.ndim()` entries (all > 0). An error when the
/// dimensions do not form the shape.
pub fn shape_section(shape: ShapeType, d: &[f64], nsm: f64) -> Result<Section, ShapeError> {
    let fail = |what: String| ShapeError {
        shape,
        dims: d.to_vec(),
        what,
    };
    if d.len() != shape.ndim() {
        return Err(fail(format!(
            "{} needs {} dimensions, found {}",
            shape.name(),
            shape.ndim(),
            d.len()
        )));
    }
    check_dims(shape, d).map_err(|m| fail(m.to_string()))?;
    let (a, i1, i2, i12, j) = match rectangles(shape, d) {
        Some(rs) => {
            let (a, i1, i2, i12) = union(&rs);
            let j = match shape {
                ShapeType::Bar => solid_rect_torsion(d[0], d[1]),
                _ => closed_torsion(shape, d).unwrap_or_else(|| open_torsion(&rs)),
            };
            (a, i1, i2, i12, j)
        }
        None => round_or_hexa(shape, d),
    };
    Ok(Section {
        a,
        i1,
        i2,
        i12,
        j,
        nsm,
    })
}

/// ROD, TUBE, TUBE2 and HEXA: (A, I1, I2, I12, J).
fn round_or_hexa(shape: ShapeType, d: &[f64]) -> (f64, f64, f64, f64, f64) {
    let ring = |ro: f64, ri: f64| {
        let i = PI * (ro.powi(4) - ri.powi(4)) / 4.0;
        (PI * (ro * ro - ri * ri), i, i, 0.0, 2.0 * i)
    };
    match shape {
        ShapeType::Rod => ring(d[0], 0.0),
        ShapeType::Tube => ring(d[0], d[1]),
        ShapeType::Tube2 => ring(d[0], d[0] - d[1]),
        _ => {
            // Hexagon with vertices (±(W - c), ±H) and (±W, 0): a central rectangle and two
            // triangles, about its centre (the centroid).
            let (c, w, h) = (d[0], d[1] / 2.0, d[2] / 2.0);
            let x0 = w - c;
            let a = 4.0 * x0 * h + 2.0 * c * h;
            let ivv = 4.0 * x0 * h.powi(3) / 3.0 + h.powi(3) * c / 3.0;
            let ihh = 4.0 * h * x0.powi(3) / 3.0
                + 4.0 * h * (x0 * x0 * c / 2.0 + x0 * c * c / 3.0 + c.powi(3) / 12.0);
            (a, ivv, ihh, 0.0, a.powi(4) / (40.0 * (ivv + ihh)))
        }
    }
}

/// Sub-stations inserted per tapered segment of a PBEAML: the dimensions vary linearly along
/// the element, the properties (A quadratic, I up to quartic in the dimensions) do not, so
/// each tapered segment is sampled at this many equal intervals.
pub const TAPER_SUBDIVISIONS: usize = 8;

/// Stations of a PBEAML/PBARL in section properties: the card's stations, and inside every
/// segment whose dimensions change, [`TAPER_SUBDIVISIONS`] - 1 more from the linearly
/// interpolated dimensions (NSM interpolates linearly, as it is per length).
pub fn shape_stations(shape: ShapeType, st: &[ShapeStation]) -> Result<Vec<Station>, ShapeError> {
    let mut out = Vec::with_capacity(st.len());
    for (k, s) in st.iter().enumerate() {
        if k > 0 {
            let p = &st[k - 1];
            if p.dims != s.dims {
                for m in 1..TAPER_SUBDIVISIONS {
                    let f = m as f64 / TAPER_SUBDIVISIONS as f64;
                    let dims: Vec<f64> = p
                        .dims
                        .iter()
                        .zip(&s.dims)
                        .map(|(a, b)| a + f * (b - a))
                        .collect();
                    let nsm = p.nsm + f * (s.nsm - p.nsm);
                    out.push(Station {
                        xb: p.xb + f * (s.xb - p.xb),
                        section: shape_section(shape, &dims, nsm)?,
                    });
                }
            }
        }
        out.push(Station {
            xb: s.xb,
            section: shape_section(shape, &s.dims, s.nsm)?,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn closed_forms() {
        let s = shape_section(ShapeType::Bar, &[0.1, 0.2], 0.0).unwrap();
        assert_relative_eq!(s.a, 0.02);
        assert_relative_eq!(s.i1, 0.1 * 0.008 / 12.0);
        assert_relative_eq!(s.i2, 0.2 * 0.001 / 12.0);
        let s = shape_section(ShapeType::Rod, &[0.05], 1.5).unwrap();
        assert_relative_eq!(s.j, PI * 0.05f64.powi(4) / 2.0);
        assert_eq!(s.nsm, 1.5);
        let s = shape_section(ShapeType::I, &[0.3, 0.2, 0.2, 0.01, 0.02, 0.02], 0.0).unwrap();
        assert_relative_eq!(s.a, 2.0 * 0.2 * 0.02 + 0.01 * 0.26);
        let i1 = (0.2 * 0.3f64.powi(3) - 0.19 * 0.26f64.powi(3)) / 12.0;
        assert_relative_eq!(s.i1, i1, max_relative = 1e-12);
        assert_relative_eq!(s.i12, 0.0, epsilon = 1e-18);
        let s = shape_section(ShapeType::L, &[0.1, 0.1, 0.01, 0.01], 0.0).unwrap();
        assert_relative_eq!(s.i1, s.i2, max_relative = 1e-12);
        assert!(s.i12 < 0.0, "legs along +y and +z: negative product");
        let b = shape_section(ShapeType::Box, &[0.1, 0.2, 0.01, 0.02], 0.0).unwrap();
        assert_relative_eq!(b.a, 0.02 - 0.06 * 0.18);
        assert!(shape_section(ShapeType::Tube, &[0.1, 0.2], 0.0).is_err());
        // A regular hexagon (side s): A = 3 sqrt(3)/2 s², I = 5 sqrt(3)/16 s⁴ about both axes.
        let sd = 0.1;
        let h = shape_section(
            ShapeType::Hexa,
            &[sd / 2.0, 2.0 * sd, 3f64.sqrt() * sd],
            0.0,
        )
        .unwrap();
        assert_relative_eq!(h.a, 1.5 * 3f64.sqrt() * sd * sd, max_relative = 1e-12);
        assert_relative_eq!(
            h.i1,
            5.0 * 3f64.sqrt() / 16.0 * sd.powi(4),
            max_relative = 1e-12
        );
        assert_relative_eq!(h.i2, h.i1, max_relative = 1e-12);
    }

    #[test]
    fn taper_is_sampled_from_the_dimensions() {
        let st = [
            ShapeStation {
                xb: 0.0,
                dims: vec![0.02],
                nsm: 0.0,
            },
            ShapeStation {
                xb: 1.0,
                dims: vec![0.01],
                nsm: 0.0,
            },
        ];
        let s = shape_stations(ShapeType::Rod, &st).unwrap();
        assert_eq!(s.len(), TAPER_SUBDIVISIONS + 1);
        let mid = &s[TAPER_SUBDIVISIONS / 2];
        assert_relative_eq!(mid.xb, 0.5);
        assert_relative_eq!(mid.section.a, PI * 0.015f64.powi(2), max_relative = 1e-12);
    }
}
