//! Every PBARL/PBEAML section type against an independent calculation: the outline of the
//! shape (written here from the dimension table in `model::sections`, as a boundary polygon
//! with holes, not as flexrom's rectangles) integrated with Green's theorem for A, I1, I2, I12
//! about the centroid; J from the thin-wall or solid formula the library documents for the
//! type, evaluated here from the wall list (open walls Σ b t³/3, Bredt-Batho on the centre
//! lines for closed cells, the polar moment for round shapes, the Saint-Venant series for BAR
//! and A⁴/(40 Ip) for HEXA).

use flexrom::bdf::cards::ShapeType;
use flexrom::model::sections::shape_section;

type Pt = (f64, f64);

/// A, ∫h dA, ∫v dA, ∫h² dA, ∫v² dA, ∫h v dA of a closed polygon (counter-clockwise positive).
fn green(p: &[Pt]) -> [f64; 6] {
    let mut m = [0.0; 6];
    for i in 0..p.len() {
        let (x0, y0) = p[i];
        let (x1, y1) = p[(i + 1) % p.len()];
        let c = x0 * y1 - x1 * y0;
        m[0] += c / 2.0;
        m[1] += (x0 + x1) * c / 6.0;
        m[2] += (y0 + y1) * c / 6.0;
        m[3] += (x0 * x0 + x0 * x1 + x1 * x1) * c / 12.0;
        m[4] += (y0 * y0 + y0 * y1 + y1 * y1) * c / 12.0;
        m[5] += (x0 * y1 + 2.0 * x0 * y0 + 2.0 * x1 * y1 + x1 * y0) * c / 24.0;
    }
    m
}

/// (A, I1 = ∫v², I2 = ∫h², I12 = ∫hv) about the centroid of an outline and its holes.
fn polygon_props(outer: &[Pt], holes: &[Vec<Pt>]) -> (f64, f64, f64, f64) {
    let mut m = green(outer);
    // Holes are written counter-clockwise too: their integrals are subtracted.
    for h in holes {
        let g = green(h);
        for k in 0..6 {
            m[k] -= g[k];
        }
    }
    let (a, ch, cv) = (m[0], m[1] / m[0], m[2] / m[0]);
    (
        a,
        m[4] - a * cv * cv,
        m[3] - a * ch * ch,
        m[5] - a * ch * cv,
    )
}

fn rect(h0: f64, v0: f64, h1: f64, v1: f64) -> Vec<Pt> {
    vec![(h0, v0), (h1, v0), (h1, v1), (h0, v1)]
}

fn circle(r: f64) -> Vec<Pt> {
    let n = 20_000;
    (0..n)
        .map(|k| {
            let t = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            (r * t.cos(), r * t.sin())
        })
        .collect()
}

/// I-like outline (also I1): bottom flange wb x tb, top wt x tt, web tw, height h, centred.
fn i_outline(h: f64, wb: f64, wt: f64, tw: f64, tb: f64, tt: f64) -> Vec<Pt> {
    let (b, t, w) = (wb / 2.0, wt / 2.0, tw / 2.0);
    vec![
        (-b, 0.0),
        (b, 0.0),
        (b, tb),
        (w, tb),
        (w, h - tt),
        (t, h - tt),
        (t, h),
        (-t, h),
        (-t, h - tt),
        (-w, h - tt),
        (-w, tb),
        (-b, tb),
    ]
}

fn chan_outline(wf: f64, h: f64, tw: f64, tf: f64) -> Vec<Pt> {
    vec![
        (0.0, 0.0),
        (wf, 0.0),
        (wf, tf),
        (tw, tf),
        (tw, h - tf),
        (wf, h - tf),
        (wf, h),
        (0.0, h),
    ]
}

fn open_j(walls: &[(f64, f64)]) -> f64 {
    walls.iter().map(|(b, t)| b * t.powi(3) / 3.0).sum()
}

fn bredt_j(bm: f64, hm: f64, ds_over_t: f64) -> f64 {
    4.0 * (bm * hm).powi(2) / ds_over_t
}

/// (dims, outline, holes, J) of every shape, from the dimension table.
#[allow(clippy::type_complexity)]
fn case(shape: ShapeType) -> (Vec<f64>, Vec<Pt>, Vec<Vec<Pt>>, f64) {
    use ShapeType as S;
    let none = Vec::new();
    match shape {
        S::Rod => {
            let r = 0.02;
            (
                vec![r],
                circle(r),
                none,
                std::f64::consts::PI * r.powi(4) / 2.0,
            )
        }
        S::Tube | S::Tube2 => {
            let (ro, ri): (f64, f64) = (0.03, 0.022);
            let d = if shape == S::Tube {
                vec![ro, ri]
            } else {
                vec![ro, ro - ri]
            };
            let j = std::f64::consts::PI * (ro.powi(4) - ri.powi(4)) / 2.0;
            (d, circle(ro), vec![circle(ri)], j)
        }
        S::I => {
            let d = [0.2, 0.12, 0.08, 0.008, 0.014, 0.01];
            let j = open_j(&[(d[1], d[4]), (d[2], d[5]), (d[0] - d[4] - d[5], d[3])]);
            (
                d.to_vec(),
                i_outline(d[0], d[1], d[2], d[3], d[4], d[5]),
                none,
                j,
            )
        }
        S::I1 => {
            let d = [0.09, 0.006, 0.15, 0.18];
            let (b, tf) = (d[0] + d[1], (d[3] - d[2]) / 2.0);
            let j = open_j(&[(b, tf), (b, tf), (d[2], d[1])]);
            (d.to_vec(), i_outline(d[3], b, b, d[1], tf, tf), none, j)
        }
        S::Chan => {
            let d = [0.06, 0.15, 0.006, 0.01];
            let j = open_j(&[(d[0], d[3]), (d[0], d[3]), (d[1] - 2.0 * d[3], d[2])]);
            (d.to_vec(), chan_outline(d[0], d[1], d[2], d[3]), none, j)
        }
        S::Chan1 => {
            let d = [0.05, 0.007, 0.13, 0.15];
            let (b, tf) = (d[0] + d[1], (d[3] - d[2]) / 2.0);
            let j = open_j(&[(b, tf), (b, tf), (d[2], d[1])]);
            (d.to_vec(), chan_outline(b, d[3], d[1], tf), none, j)
        }
        S::Chan2 => {
            let (tl, tb, h, w) = (0.008, 0.01, 0.07, 0.12);
            let o = vec![
                (0.0, 0.0),
                (w, 0.0),
                (w, h),
                (w - tl, h),
                (w - tl, tb),
                (tl, tb),
                (tl, h),
                (0.0, h),
            ];
            let j = open_j(&[(w, tb), (h - tb, tl), (h - tb, tl)]);
            (vec![tl, tb, h, w], o, none, j)
        }
        S::T | S::T2 => {
            let (wf, h, tf, tw) = (0.1, 0.12, 0.012, 0.008);
            let (f, s) = (wf / 2.0, tw / 2.0);
            let o = if shape == S::T {
                vec![
                    (-s, 0.0),
                    (s, 0.0),
                    (s, h - tf),
                    (f, h - tf),
                    (f, h),
                    (-f, h),
                    (-f, h - tf),
                    (-s, h - tf),
                ]
            } else {
                vec![
                    (-f, 0.0),
                    (f, 0.0),
                    (f, tf),
                    (s, tf),
                    (s, h),
                    (-s, h),
                    (-s, tf),
                    (-f, tf),
                ]
            };
            (
                vec![wf, h, tf, tw],
                o,
                none,
                open_j(&[(wf, tf), (h - tf, tw)]),
            )
        }
        S::T1 => {
            let (hf, lw, tf, tw) = (0.1, 0.08, 0.01, 0.006);
            let o = vec![
                (0.0, -hf / 2.0),
                (tf, -hf / 2.0),
                (tf, -tw / 2.0),
                (tf + lw, -tw / 2.0),
                (tf + lw, tw / 2.0),
                (tf, tw / 2.0),
                (tf, hf / 2.0),
                (0.0, hf / 2.0),
            ];
            (vec![hf, lw, tf, tw], o, none, open_j(&[(hf, tf), (lw, tw)]))
        }
        S::Box | S::Box1 => {
            let (w, h) = (0.08, 0.12);
            let (tt, tb, tl, tr) = if shape == S::Box {
                (0.006, 0.006, 0.004, 0.004)
            } else {
                (0.006, 0.008, 0.004, 0.005)
            };
            let d = if shape == S::Box {
                vec![w, h, tt, tl]
            } else {
                vec![w, h, tt, tb, tl, tr]
            };
            let (bm, hm) = (w - tl / 2.0 - tr / 2.0, h - tt / 2.0 - tb / 2.0);
            let j = bredt_j(bm, hm, bm / tt + bm / tb + hm / tl + hm / tr);
            (
                d,
                rect(0.0, 0.0, w, h),
                vec![rect(tl, tb, w - tr, h - tt)],
                j,
            )
        }
        S::Bar => {
            let (w, h): (f64, f64) = (0.03, 0.05);
            let (a, b) = (h, w);
            let j = a * b.powi(3) * (1.0 / 3.0 - 0.21 * b / a * (1.0 - (b / a).powi(4) / 12.0));
            (vec![w, h], rect(0.0, 0.0, w, h), none, j)
        }
        S::Cross => {
            let (arms, wv, hv, ta) = (0.1, 0.01, 0.12, 0.008);
            let (e, x, y, t) = (wv / 2.0 + arms / 2.0, wv / 2.0, hv / 2.0, ta / 2.0);
            let o = vec![
                (-x, -y),
                (x, -y),
                (x, -t),
                (e, -t),
                (e, t),
                (x, t),
                (x, y),
                (-x, y),
                (-x, t),
                (-e, t),
                (-e, -t),
                (-x, -t),
            ];
            let j = open_j(&[(hv, wv), (arms / 2.0, ta), (arms / 2.0, ta)]);
            (vec![arms, wv, hv, ta], o, none, j)
        }
        S::H => {
            let (web, bars, hb, tw) = (0.08, 0.02, 0.12, 0.006);
            let (e, x, y, t) = (web / 2.0 + bars / 2.0, web / 2.0, hb / 2.0, tw / 2.0);
            let o = vec![
                (-e, -y),
                (-x, -y),
                (-x, -t),
                (x, -t),
                (x, -y),
                (e, -y),
                (e, y),
                (x, y),
                (x, t),
                (-x, t),
                (-x, y),
                (-e, y),
            ];
            let j = open_j(&[(hb, bars / 2.0), (hb, bars / 2.0), (web, tw)]);
            (vec![web, bars, hb, tw], o, none, j)
        }
        S::Z => {
            let (o, tw, hw, h) = (0.05, 0.006, 0.13, 0.15);
            let tf = (h - hw) / 2.0;
            let p = vec![
                (-o, 0.0),
                (tw, 0.0),
                (tw, h - tf),
                (tw + o, h - tf),
                (tw + o, h),
                (0.0, h),
                (0.0, tf),
                (-o, tf),
            ];
            let j = open_j(&[(o + tw, tf), (o + tw, tf), (hw, tw)]);
            (vec![o, tw, hw, h], p, none, j)
        }
        S::Hexa => {
            let (c, w, h) = (0.02, 0.1, 0.06);
            let o = vec![
                (-w / 2.0 + c, -h / 2.0),
                (w / 2.0 - c, -h / 2.0),
                (w / 2.0, 0.0),
                (w / 2.0 - c, h / 2.0),
                (-w / 2.0 + c, h / 2.0),
                (-w / 2.0, 0.0),
            ];
            let (a, i1, i2, _) = polygon_props(&o, &[]);
            (vec![c, w, h], o, none, a.powi(4) / (40.0 * (i1 + i2)))
        }
        S::Hat => {
            let (h, t, wc, wb) = (0.06, 0.004, 0.08, 0.03);
            let a = wc / 2.0;
            let o = vec![
                (-a - wb, 0.0),
                (-a + t, 0.0),
                (-a + t, h - t),
                (a - t, h - t),
                (a - t, 0.0),
                (a + wb, 0.0),
                (a + wb, t),
                (a, t),
                (a, h),
                (-a, h),
                (-a, t),
                (-a - wb, t),
            ];
            let j = open_j(&[(wc, t), (h - t, t), (h - t, t), (wb, t), (wb, t)]);
            (vec![h, t, wc, wb], o, none, j)
        }
        S::Hat1 => {
            let (w, h, wc, t, tp) = (0.14, 0.07, 0.08, 0.004, 0.006);
            let (a, b) = (w / 2.0, wc / 2.0);
            let o = vec![
                (-a, 0.0),
                (a, 0.0),
                (a, tp + t),
                (b, tp + t),
                (b, h),
                (-b, h),
                (-b, tp + t),
                (-a, tp + t),
            ];
            let hole = rect(-b + t, tp, b - t, h - t);
            let (bm, hm) = (wc - t, h - t / 2.0 - tp / 2.0);
            let j = bredt_j(bm, hm, bm / t + bm / tp + 2.0 * hm / t);
            (vec![w, h, wc, t, tp], o, vec![hole], j)
        }
        S::Dbox => {
            let d = [
                0.3, 0.1, 0.12, 0.006, 0.005, 0.007, 0.008, 0.009, 0.006, 0.005,
            ];
            let (w, h, wl, tl, tm, tr) = (d[0], d[1], d[2], d[3], d[4], d[5]);
            let holes = vec![
                rect(tl, d[7], wl - tm / 2.0, h - d[6]),
                rect(wl + tm / 2.0, d[9], w - tr, h - d[8]),
            ];
            // Two cells with the shared middle wall: shear flows for a unit twist.
            let (b1, b2) = (wl - tl / 2.0, w - tr / 2.0 - wl);
            let (h1, h2) = (h - (d[6] + d[7]) / 2.0, h - (d[8] + d[9]) / 2.0);
            let s = h1.min(h2) / tm;
            let f1 = b1 / d[6] + b1 / d[7] + h1 / tl + s;
            let f2 = b2 / d[8] + b2 / d[9] + h2 / tr + s;
            // [f1 -s; -s f2] q = 2 A, J = 2 A . q
            let (a1, a2) = (2.0 * b1 * h1, 2.0 * b2 * h2);
            let det = f1 * f2 - s * s;
            let (q1, q2) = ((f2 * a1 + s * a2) / det, (s * a1 + f1 * a2) / det);
            (d.to_vec(), rect(0.0, 0.0, w, h), holes, a1 * q1 + a2 * q2)
        }
        S::L => {
            let (w, h, th, tv) = (0.08, 0.1, 0.008, 0.006);
            let o = vec![(0.0, 0.0), (w, 0.0), (w, th), (tv, th), (tv, h), (0.0, h)];
            (
                vec![w, h, th, tv],
                o,
                none,
                open_j(&[(w, th), (h - th, tv)]),
            )
        }
    }
}

#[test]
fn every_library_section_matches_its_outline_and_torsion_formula() {
    for (shape, name, ndim) in ShapeType::ALL {
        let (dims, outline, holes, j) = case(shape);
        assert_eq!(dims.len(), ndim, "{name}");
        let s = shape_section(shape, &dims, 0.0).unwrap_or_else(|e| panic!("{name}: {e}"));
        let (a, i1, i2, i12) = polygon_props(&outline, &holes);
        // Polygons of the round shapes have 20 000 sides: 1e-6; the others are exact.
        let tol = if matches!(shape, ShapeType::Rod | ShapeType::Tube | ShapeType::Tube2) {
            1e-6
        } else {
            1e-10
        };
        let scale = i1.max(i2);
        let close = |x: f64, y: f64, s: f64| (x - y).abs() <= tol * s;
        assert!(close(s.a, a, a), "{name}: A {} vs outline {a}", s.a);
        assert!(
            close(s.i1, i1, scale),
            "{name}: I1 {} vs outline {i1}",
            s.i1
        );
        assert!(
            close(s.i2, i2, scale),
            "{name}: I2 {} vs outline {i2}",
            s.i2
        );
        assert!(
            close(s.i12, i12, scale),
            "{name}: I12 {} vs outline {i12}",
            s.i12
        );
        assert!(close(s.j, j, j), "{name}: J {} vs formula {j}", s.j);
        assert!(
            s.i1 * s.i2 >= s.i12 * s.i12,
            "{name}: not positive definite"
        );
    }
}

#[test]
fn sections_that_do_not_close_are_refused() {
    // BOX walls meeting in the middle, an I whose flanges fill its height, a HEXA whose corners
    // cross.
    for (shape, d) in [
        (ShapeType::Box, vec![0.1, 0.1, 0.05, 0.01]),
        (ShapeType::I, vec![0.1, 0.1, 0.1, 0.01, 0.05, 0.05]),
        (ShapeType::Hexa, vec![0.06, 0.1, 0.05]),
        (
            ShapeType::Dbox,
            vec![0.3, 0.1, 0.35, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01],
        ),
    ] {
        assert!(shape_section(shape, &d, 0.0).is_err(), "{shape:?} {d:?}");
    }
}
