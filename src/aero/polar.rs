//! Airfoil polar tables (alpha, Re) -> (cl, cd, cm) and the viscous drag of chordwise strips.
//!
//! CSV with a header naming at least `alpha_deg, reynolds, cl, cd, cm` (other columns ignored, `#` lines are
//! comments). Bilinear interpolation: linear in alpha within each Reynolds number, then linear in Re (clamped to
//! the table). A strip's effective angle is the angle at which the polar's cl equals the strip's vortex-lattice
//! cl (inverse on the rising branch), so the profile drag matches the lift the strip actually carries; the drag
//! q c cd per unit span acts along the strip's local relative air velocity.

use crate::aero::AeroError;
use std::path::Path;

/// One Reynolds number's curve.
#[derive(Debug, Clone)]
struct Curve {
    re: f64,
    alpha: Vec<f64>,
    cl: Vec<f64>,
    cd: Vec<f64>,
    cm: Vec<f64>,
}

/// A polar table.
#[derive(Debug, Clone)]
pub struct Polar {
    curves: Vec<Curve>,
}

/// The rising branch of a polar at one Reynolds number: from its smallest lift coefficient to its largest
/// (the section's stall). Angles [rad].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RisingBranch {
    /// Angle of the branch's start [rad].
    pub alpha_min_rad: f64,
    /// Lift coefficient at the branch's start (the negative stall).
    pub cl_min: f64,
    /// Angle of the branch's end, the stall angle [rad].
    pub alpha_max_rad: f64,
    /// Lift coefficient at the branch's end: cl_max.
    pub cl_max: f64,
}

/// Interpolated section coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
    /// Quarter-chord moment coefficient.
    pub cm: f64,
}

impl Polar {
    /// Read a polar CSV file.
    pub fn from_csv_file(path: &Path) -> Result<Self, AeroError> {
        let text = std::fs::read_to_string(path).map_err(|source| AeroError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_csv_text(&text).map_err(|(line, message)| AeroError::DataFile {
            path: path.to_path_buf(),
            line,
            message,
        })
    }

    /// Parse polar CSV text; errors carry (1-based line, message).
    pub fn from_csv_text(text: &str) -> Result<Self, (usize, String)> {
        let mut header: Option<Vec<String>> = None;
        let mut idx = [0usize; 5];
        let mut rows: Vec<[f64; 5]> = Vec::new();
        for (k, line) in text.lines().enumerate() {
            let l = line.trim();
            if l.is_empty() || l.starts_with('#') {
                continue;
            }
            let f: Vec<&str> = l.split(',').map(|s| s.trim()).collect();
            match &header {
                None => {
                    let h: Vec<String> = f.iter().map(|s| s.to_string()).collect();
                    for (n, name) in ["alpha_deg", "reynolds", "cl", "cd", "cm"]
                        .iter()
                        .enumerate()
                    {
                        idx[n] = h
                            .iter()
                            .position(|c| c == name)
                            .ok_or((k + 1, format!("header lacks column `{name}`")))?;
                    }
                    header = Some(h);
                }
                Some(h) => {
                    if f.len() != h.len() {
                        return Err((k + 1, format!("{} fields, header has {}", f.len(), h.len())));
                    }
                    let mut r = [0.0; 5];
                    for n in 0..5 {
                        r[n] = f[idx[n]]
                            .parse::<f64>()
                            .map_err(|_| (k + 1, format!("`{}` is not a number", f[idx[n]])))?;
                    }
                    rows.push(r);
                }
            }
        }
        rows.sort_by(|a, b| a[1].total_cmp(&b[1]).then(a[0].total_cmp(&b[0])));
        let mut curves: Vec<Curve> = Vec::new();
        for r in rows {
            if curves.last().is_none_or(|c| c.re != r[1]) {
                curves.push(Curve {
                    re: r[1],
                    alpha: vec![],
                    cl: vec![],
                    cd: vec![],
                    cm: vec![],
                });
            }
            let c = curves.last_mut().expect("pushed above");
            c.alpha.push(r[0].to_radians());
            c.cl.push(r[2]);
            c.cd.push(r[3]);
            c.cm.push(r[4]);
        }
        if curves.is_empty() || curves.iter().any(|c| c.alpha.len() < 2) {
            return Err((
                0,
                "needs at least two angles for every Reynolds number".into(),
            ));
        }
        Ok(Self { curves })
    }

    fn bracket(&self, re: f64) -> (usize, usize, f64) {
        let n = self.curves.len();
        if n == 1 || re <= self.curves[0].re {
            return (0, 0, 0.0);
        }
        if re >= self.curves[n - 1].re {
            return (n - 1, n - 1, 0.0);
        }
        let k = self.curves.partition_point(|c| c.re < re).clamp(1, n - 1);
        let (a, b) = (self.curves[k - 1].re, self.curves[k].re);
        (k - 1, k, (re - a) / (b - a))
    }

    /// Coefficients at angle `alpha` [rad] and Reynolds number `re`.
    pub fn at(&self, alpha: f64, re: f64) -> Coefficients {
        let (i, j, t) = self.bracket(re);
        let (a, b) = (self.curves[i].at(alpha), self.curves[j].at(alpha));
        Coefficients {
            cl: a.cl + t * (b.cl - a.cl),
            cd: a.cd + t * (b.cd - a.cd),
            cm: a.cm + t * (b.cm - a.cm),
        }
    }

    /// The rising branch of the polar at Reynolds number `re`, blended over Re as [`Polar::at`] interpolates.
    /// At a fixed Re the blended coefficient is linear in alpha between the angles of the (one or two) curves it
    /// blends, so its extremes lie at those angles: the branch ends at the first largest cl (cl_max, the stall
    /// of the section) and starts at the smallest cl at or before it.
    pub fn rising_branch(&self, re: f64) -> RisingBranch {
        let (i, j, _) = self.bracket(re);
        let mut angles: Vec<f64> = self.curves[i].alpha.clone();
        if j != i {
            angles.extend_from_slice(&self.curves[j].alpha);
            angles.sort_by(f64::total_cmp);
            angles.dedup();
        }
        let cl: Vec<f64> = angles.iter().map(|&a| self.at(a, re).cl).collect();
        // the first of equal largest values (`max_by` would give the last)
        let kmax = (1..cl.len()).fold(0, |k, n| if cl[n] > cl[k] { n } else { k });
        let kmin = (1..=kmax).fold(0, |k, n| if cl[n] < cl[k] { n } else { k });
        RisingBranch {
            alpha_min_rad: angles[kmin],
            cl_min: cl[kmin],
            alpha_max_rad: angles[kmax],
            cl_max: cl[kmax],
        }
    }

    /// The angle [rad] on the rising branch ([`Polar::rising_branch`]) where cl(alpha, re) = `cl`, clamped to the
    /// branch ends (a `cl` above cl_max gives the stall angle). At a fixed Reynolds number the coefficient is
    /// linear between the angles of the two curves it blends: the search halves the bracket at those angles until
    /// none is left inside, then solves the linear piece. A NaN `cl` gives NaN.
    pub fn alpha_for_cl(&self, cl: f64, re: f64) -> f64 {
        let (i, j, _) = self.bracket(re);
        let c = &self.curves[i];
        let b = self.rising_branch(re);
        let (mut lo, mut hi) = (b.alpha_min_rad, b.alpha_max_rad);
        let (mut cl_lo, mut cl_hi) = (b.cl_min, b.cl_max);
        if cl <= cl_lo {
            return lo;
        }
        if cl >= cl_hi {
            return hi;
        }
        // the middle one of a curve's angles strictly inside (lo, hi)
        let inside = |c: &Curve, lo: f64, hi: f64| {
            let a = c.alpha.partition_point(|&x| x <= lo);
            let b = c.alpha.partition_point(|&x| x < hi);
            (a < b).then(|| c.alpha[(a + b) / 2])
        };
        while let Some(mid) = inside(c, lo, hi).or_else(|| inside(&self.curves[j], lo, hi)) {
            let cl_mid = self.at(mid, re).cl;
            if cl_mid < cl {
                (lo, cl_lo) = (mid, cl_mid);
            } else {
                (hi, cl_hi) = (mid, cl_mid);
            }
        }
        lo + (cl - cl_lo) / (cl_hi - cl_lo) * (hi - lo)
    }
}

impl Curve {
    fn at(&self, alpha: f64) -> Coefficients {
        let n = self.alpha.len();
        let k = self.alpha.partition_point(|&a| a < alpha).clamp(1, n - 1);
        let t = ((alpha - self.alpha[k - 1]) / (self.alpha[k] - self.alpha[k - 1])).clamp(0.0, 1.0);
        let l = |v: &[f64]| v[k - 1] + t * (v[k] - v[k - 1]);
        Coefficients {
            cl: l(&self.cl),
            cd: l(&self.cd),
            cm: l(&self.cm),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: &str = "# test\nalpha_deg,reynolds,cl,cd,cm,confidence\n0,1e5,0.1,0.01,0,1\n10,1e5,1.1,0.03,0,1\n0,2e5,0.2,0.02,0,1\n10,2e5,1.2,0.04,0,1\n";

    #[test]
    fn bilinear_and_inverse() {
        let p = Polar::from_csv_text(T).unwrap();
        let c = p.at(5f64.to_radians(), 1.5e5);
        assert!((c.cl - 0.65).abs() < 1e-12 && (c.cd - 0.025).abs() < 1e-12);
        let a = p.alpha_for_cl(0.6, 1e5);
        assert!((a.to_degrees() - 5.0).abs() < 1e-9);
    }

    /// Two curves with different angles, at Reynolds numbers on the lower curve, between the two (blended) and on
    /// and above the upper one: the inverse returns an angle whose coefficient is the one asked for (to rounding),
    /// and the branch ends beyond its range.
    #[test]
    fn inverse_between_curves_with_different_angles() {
        let text = "alpha_deg,reynolds,cl,cd,cm\n\
                    -4,1e5,-0.2,0.02,0\n0,1e5,0.2,0.01,0\n3,1e5,0.55,0.012,0\n8,1e5,1.0,0.02,0\n12,1e5,0.8,0.05,0\n\
                    -6,3e5,-0.3,0.02,0\n1,3e5,0.4,0.01,0\n5,3e5,0.85,0.012,0\n9,3e5,1.2,0.02,0\n14,3e5,0.9,0.06,0\n";
        let p = Polar::from_csv_text(text).unwrap();
        for re in [1e5, 1.3e5, 2e5, 2.9e5, 3e5, 4e5] {
            let (lo, hi) = (p.alpha_for_cl(-10.0, re), p.alpha_for_cl(10.0, re));
            // the rising branch of the blended curve: the lower curve's at its number; between the two it starts
            // at -6 deg (the lower curve is held at its -4 deg value below its range) and ends at the lower
            // curve's peak (8 deg) while its weight is above 2/3 (blended cl 1 + 0.1 t at 8 deg against
            // 0.95 + 0.25 t at 9 deg, t the upper curve's weight), at the upper one's (9 deg) beyond
            let ends = match re {
                1e5 => (-4.0, 8.0),
                1.3e5 => (-6.0, 8.0),
                _ => (-6.0, 9.0),
            };
            let near = |a: f64, deg: f64| (a.to_degrees() - deg).abs() < 1e-12;
            assert!(
                near(lo, ends.0) && near(hi, ends.1),
                "re {re}: {lo} .. {hi} rad"
            );
            for k in 1..40 {
                let cl = p.at(lo, re).cl + (p.at(hi, re).cl - p.at(lo, re).cl) * k as f64 / 40.0;
                let a = p.alpha_for_cl(cl, re);
                assert!((lo..=hi).contains(&a));
                assert!(
                    (p.at(a, re).cl - cl).abs() < 1e-13,
                    "re {re}, cl {cl}: {}",
                    p.at(a, re).cl
                );
            }
        }
    }

    /// A synthetic polar with a rising branch, a peak and a falling branch at two Reynolds numbers whose peaks lie
    /// at different angles (1e5: cl 1.0 at 8 deg; 3e5: cl 1.3 at 10 deg). On a curve's own number the branch ends
    /// are its table entries; between the two the blended curve at weight t of the upper one is
    /// 1 + 0.1 t at 8 deg and 0.9 + 0.4 t at 10 deg, so its cl_max is at 8 deg for t < 1/3 and at 10 deg beyond
    /// (exact to rounding: 1e-12). Against a fine scan of the blended coefficient (0.001 deg steps) the branch end
    /// is its largest value (to 1e-12: the extremes are at table angles, which the scan contains) and the inverse
    /// clamps there.
    #[test]
    fn rising_branch_peak_blended_over_reynolds() {
        let text = "alpha_deg,reynolds,cl,cd,cm\n\
                    -4,1e5,-0.2,0.02,0\n0,1e5,0.2,0.01,0\n8,1e5,1.0,0.02,0\n12,1e5,0.8,0.05,0\n16,1e5,0.7,0.1,0\n\
                    -4,3e5,-0.3,0.02,0\n0,3e5,0.3,0.01,0\n10,3e5,1.3,0.02,0\n14,3e5,1.0,0.06,0\n16,3e5,0.9,0.1,0\n";
        let p = Polar::from_csv_text(text).unwrap();
        let near = |a: f64, b: f64| (a - b).abs() < 1e-12;
        for (re, cl_max, alpha_deg) in [
            (0.5e5, 1.0, 8.0),
            (1e5, 1.0, 8.0),
            (1.5e5, 1.025, 8.0),
            (2e5, 1.1, 10.0),
            (2.5e5, 1.2, 10.0),
            (3e5, 1.3, 10.0),
            (5e5, 1.3, 10.0),
        ] {
            let b = p.rising_branch(re);
            assert!(
                near(b.cl_max, cl_max) && near(b.alpha_max_rad.to_degrees(), alpha_deg),
                "re {re}: {b:?}"
            );
            assert!(near(b.alpha_min_rad.to_degrees(), -4.0));
            let scan = (-6000..=18000)
                .map(|k| p.at((k as f64 * 1e-3).to_radians(), re).cl)
                .fold(f64::NEG_INFINITY, f64::max);
            assert!(near(scan, b.cl_max), "re {re}: scan {scan}, {}", b.cl_max);
            assert!(near(p.alpha_for_cl(b.cl_max + 0.2, re), b.alpha_max_rad));
            let a = p.alpha_for_cl(0.9 * b.cl_max, re);
            assert!(a < b.alpha_max_rad && near(p.at(a, re).cl, 0.9 * b.cl_max));
        }
    }

    #[test]
    fn bad_number_names_the_line() {
        let e = Polar::from_csv_text("alpha_deg,reynolds,cl,cd,cm\n0,1e5,x,0,0\n").unwrap_err();
        assert_eq!(e.0, 2);
    }
}
