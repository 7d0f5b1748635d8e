//! Section properties of the PBEAML/PBARL shapes (MSC library MSCBML0), from their dimensions.
//!
//! Element frame of the section as in the library's figures (MSC/NX): element y along the
//! figures' vertical axis, element z along their horizontal axis. Below, "width" runs along z
//! and "height" along y. BAR and BOX: DIM1 is the width, DIM2 the height. I: DIM1 height, DIM2/DIM3 bottom/top
//! flange widths, DIM4 web thickness, DIM5/DIM6 bottom/top flange thicknesses. T: DIM1 flange
//! width, DIM2 height, DIM3 flange thickness, DIM4 web thickness. L: DIM1 width, DIM2 height,
//! DIM3 horizontal-leg and DIM4 vertical-leg thickness. CHAN: DIM1 flange width, DIM2 height,
//! DIM3 web and DIM4 flange thickness. I1 = ∫ y² dA (about z: bending in plane 1 uses the
//! height), I2 = ∫ z² dA (about y), I12 = ∫ y z dA with z = horizontal to the right and
//! y = up in the figure, all about the centroid. Torsion: exact for ROD/TUBE, Saint-Venant series
//! approximation a b³ (1/3 - 0.21 (b/a)(1 - b⁴/12a⁴)) for BAR, Bredt's thin-wall formula on the
//! wall centre line for BOX, and Σ b t³/3 over the walls for the open shapes.

use super::property::Section;
use crate::bdf::cards::ShapeType;
use std::f64::consts::PI;

/// A rectangle of width `w` (figure horizontal, element z) and height `h` (figure vertical,
/// element y) centred at (yc, zc) in figure coordinates (horizontal, vertical).
#[derive(Clone, Copy)]
struct Rect {
    w: f64,
    h: f64,
    yc: f64,
    zc: f64,
}

fn rect_union(rects: &[Rect]) -> (f64, f64, f64, f64) {
    let a: f64 = rects.iter().map(|r| r.w * r.h).sum();
    let yc = rects.iter().map(|r| r.w * r.h * r.yc).sum::<f64>() / a;
    let zc = rects.iter().map(|r| r.w * r.h * r.zc).sum::<f64>() / a;
    let (mut i_horiz, mut i_vert, mut i12) = (0.0, 0.0, 0.0);
    for r in rects {
        let ar = r.w * r.h;
        let (dy, dz) = (r.yc - yc, r.zc - zc);
        i_horiz += r.h * r.w.powi(3) / 12.0 + ar * dy * dy;
        i_vert += r.w * r.h.powi(3) / 12.0 + ar * dz * dz;
        i12 += ar * dy * dz;
    }
    // Element y is the figure's vertical axis: I1 = ∫ y² dA = ∫ vertical², I2 = ∫ horizontal².
    (a, i_vert, i_horiz, i12)
}

fn open_torsion(rects: &[Rect]) -> f64 {
    rects
        .iter()
        .map(|r| {
            let (b, t) = (r.w.max(r.h), r.w.min(r.h));
            b * t.powi(3) / 3.0
        })
        .sum()
}

fn solid_rect_torsion(w: f64, h: f64) -> f64 {
    let (a, b) = (w.max(h), w.min(h));
    a * b.powi(3) * (1.0 / 3.0 - 0.21 * (b / a) * (1.0 - b.powi(4) / (12.0 * a.powi(4))))
}

/// Dimensions that do not form their shape (e.g. walls thicker than the section).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{shape:?} dimensions {dims:?}: {what}")]
pub struct ShapeError {
    pub shape: ShapeType,
    /// The DIMi values as given (m).
    pub dims: Vec<f64>,
    /// Which condition they break.
    pub what: &'static str,
}

/// Section properties of a shape; `dims` has `shape.ndim()` entries; returns an error
/// when the dimensions do not form the shape (e.g. walls thicker than the section).
pub fn shape_section(shape: ShapeType, d: &[f64], nsm: f64) -> Result<Section, ShapeError> {
    let need = |ok: bool, what: &'static str| {
        if ok {
            Ok(())
        } else {
            Err(ShapeError {
                shape,
                dims: d.to_vec(),
                what,
            })
        }
    };
    let (a, i1, i2, i12, j) = match shape {
        ShapeType::Rod => {
            let r = d[0];
            let i = PI * r.powi(4) / 4.0;
            (PI * r * r, i, i, 0.0, 2.0 * i)
        }
        ShapeType::Tube => {
            let (ro, ri) = (d[0], d[1]);
            need(ri < ro, "inner radius must be below the outer radius")?;
            let i = PI * (ro.powi(4) - ri.powi(4)) / 4.0;
            (PI * (ro * ro - ri * ri), i, i, 0.0, 2.0 * i)
        }
        ShapeType::Bar => {
            let (w, h) = (d[0], d[1]);
            (
                w * h,
                w * h.powi(3) / 12.0,
                h * w.powi(3) / 12.0,
                0.0,
                solid_rect_torsion(w, h),
            )
        }
        ShapeType::Box => {
            let (w, h, t_tb, t_s) = (d[0], d[1], d[2], d[3]);
            need(
                2.0 * t_tb < h && 2.0 * t_s < w,
                "walls thicker than half the section",
            )?;
            let (wi, hi) = (w - 2.0 * t_s, h - 2.0 * t_tb);
            let am = (w - t_s) * (h - t_tb);
            let ds_t = 2.0 * (w - t_s) / t_tb + 2.0 * (h - t_tb) / t_s;
            (
                w * h - wi * hi,
                (w * h.powi(3) - wi * hi.powi(3)) / 12.0,
                (h * w.powi(3) - hi * wi.powi(3)) / 12.0,
                0.0,
                4.0 * am * am / ds_t,
            )
        }
        ShapeType::I => {
            let (h, wb, wt, tw, tb, tt) = (d[0], d[1], d[2], d[3], d[4], d[5]);
            need(tb + tt < h, "flanges thicker than the height")?;
            let rs = [
                Rect {
                    w: wb,
                    h: tb,
                    yc: 0.0,
                    zc: tb / 2.0,
                },
                Rect {
                    w: wt,
                    h: tt,
                    yc: 0.0,
                    zc: h - tt / 2.0,
                },
                Rect {
                    w: tw,
                    h: h - tb - tt,
                    yc: 0.0,
                    zc: tb + (h - tb - tt) / 2.0,
                },
            ];
            let (a, i1, i2, i12) = rect_union(&rs);
            (a, i1, i2, i12, open_torsion(&rs))
        }
        ShapeType::T => {
            let (wf, h, tf, tw) = (d[0], d[1], d[2], d[3]);
            need(tf < h, "flange thicker than the height")?;
            let rs = [
                Rect {
                    w: wf,
                    h: tf,
                    yc: 0.0,
                    zc: h - tf / 2.0,
                },
                Rect {
                    w: tw,
                    h: h - tf,
                    yc: 0.0,
                    zc: (h - tf) / 2.0,
                },
            ];
            let (a, i1, i2, i12) = rect_union(&rs);
            (a, i1, i2, i12, open_torsion(&rs))
        }
        ShapeType::L => {
            let (w, h, th, tv) = (d[0], d[1], d[2], d[3]);
            need(th < h && tv < w, "legs thicker than the section")?;
            let rs = [
                Rect {
                    w,
                    h: th,
                    yc: w / 2.0,
                    zc: th / 2.0,
                },
                Rect {
                    w: tv,
                    h: h - th,
                    yc: tv / 2.0,
                    zc: th + (h - th) / 2.0,
                },
            ];
            let (a, i1, i2, i12) = rect_union(&rs);
            (a, i1, i2, i12, open_torsion(&rs))
        }
        ShapeType::Chan => {
            let (wf, h, tw, tf) = (d[0], d[1], d[2], d[3]);
            need(2.0 * tf < h && tw < wf, "walls thicker than the section")?;
            let rs = [
                Rect {
                    w: tw,
                    h: h - 2.0 * tf,
                    yc: tw / 2.0,
                    zc: h / 2.0,
                },
                Rect {
                    w: wf,
                    h: tf,
                    yc: wf / 2.0,
                    zc: tf / 2.0,
                },
                Rect {
                    w: wf,
                    h: tf,
                    yc: wf / 2.0,
                    zc: h - tf / 2.0,
                },
            ];
            let (a, i1, i2, i12) = rect_union(&rs);
            (a, i1, i2, i12, open_torsion(&rs))
        }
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
        // Symmetric I: areas and I2 by hand.
        let s = shape_section(ShapeType::I, &[0.3, 0.2, 0.2, 0.01, 0.02, 0.02], 0.0).unwrap();
        assert_relative_eq!(s.a, 2.0 * 0.2 * 0.02 + 0.01 * 0.26);
        let i2 = (0.2 * 0.3f64.powi(3) - 0.19 * 0.26f64.powi(3)) / 12.0;
        assert_relative_eq!(s.i1, i2, max_relative = 1e-12);
        assert_relative_eq!(s.i12, 0.0, epsilon = 1e-18);
        // Equal-leg L has I1 = I2 and a negative-free, nonzero product.
        let s = shape_section(ShapeType::L, &[0.1, 0.1, 0.01, 0.01], 0.0).unwrap();
        assert_relative_eq!(s.i1, s.i2, max_relative = 1e-12);
        assert!(
            s.i12 < 0.0,
            "legs along +y and +z from the corner give a negative product about the centroid"
        );
        // BOX equals BAR minus the hole.
        let b = shape_section(ShapeType::Box, &[0.1, 0.2, 0.01, 0.02], 0.0).unwrap();
        assert_relative_eq!(b.a, 0.02 - 0.06 * 0.18);
        assert!(shape_section(ShapeType::Tube, &[0.1, 0.2], 0.0).is_err());
    }
}
