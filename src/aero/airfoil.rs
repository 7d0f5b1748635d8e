//! Camber lines from airfoil coordinate files in Selig format.
//!
//! Selig format: an optional name line, then "x y" pairs from the trailing edge over the upper surface to the
//! leading edge and back along the lower surface. The camber line is the mean of the upper and lower surfaces,
//! measured from the chord line (leading-edge point to the mid trailing edge) and scaled by the chord:
//! z_c(xi) / c for xi = x / c in [0, 1] (dimensionless). Linear interpolation between points.

use crate::aero::AeroError;
use std::path::Path;

/// A camber line z_c / c tabulated on xi = x / c in [0, 1].
#[derive(Debug, Clone)]
pub struct CamberLine {
    xi: Vec<f64>,
    z: Vec<f64>,
}

impl CamberLine {
    /// Read a Selig-format file.
    pub fn from_selig_file(path: &Path) -> Result<Self, AeroError> {
        let text = std::fs::read_to_string(path).map_err(|source| AeroError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_selig_text(&text).map_err(|(line, message)| AeroError::DataFile {
            path: path.to_path_buf(),
            line,
            message,
        })
    }

    /// Parse Selig text; the error carries (1-based line, message).
    pub fn from_selig_text(text: &str) -> Result<Self, (usize, String)> {
        let mut pts = Vec::new();
        for (k, line) in text.lines().enumerate() {
            let f: Vec<&str> = line.split_whitespace().collect();
            if f.is_empty() {
                continue;
            }
            let parsed = (f.len() == 2).then(|| (f[0].parse::<f64>(), f[1].parse::<f64>()));
            match parsed {
                Some((Ok(x), Ok(y))) if x.is_finite() && y.is_finite() => pts.push((x, y)),
                _ if pts.is_empty() => {} // the name line
                _ => {
                    return Err((
                        k + 1,
                        format!("expected two numbers `x y`, got `{}`", line.trim()),
                    ));
                }
            }
        }
        if pts.len() < 5 {
            return Err((0, "fewer than 5 coordinate points".into()));
        }
        let ile = (0..pts.len())
            .min_by(|&a, &b| pts[a].0.total_cmp(&pts[b].0))
            .unwrap_or(0);
        if ile == 0 || ile == pts.len() - 1 {
            return Err((
                0,
                "leading edge (minimum x) at an end: not Selig order".into(),
            ));
        }
        let (xle, yle) = pts[ile];
        let te = (
            (pts[0].0 + pts[pts.len() - 1].0) / 2.0,
            (pts[0].1 + pts[pts.len() - 1].1) / 2.0,
        );
        let chord_vec = (te.0 - xle, te.1 - yle);
        let c = (chord_vec.0 * chord_vec.0 + chord_vec.1 * chord_vec.1).sqrt();
        if c <= 0.0 {
            return Err((0, "zero chord".into()));
        }
        let (ux, uy) = (chord_vec.0 / c, chord_vec.1 / c);
        // chord-line coordinates (xi along the chord, eta normal to it), both / c
        let local = |p: (f64, f64)| {
            let (dx, dy) = (p.0 - xle, p.1 - yle);
            ((dx * ux + dy * uy) / c, (-dx * uy + dy * ux) / c)
        };
        let mut upper: Vec<(f64, f64)> = pts[..=ile].iter().rev().map(|&p| local(p)).collect();
        let mut lower: Vec<(f64, f64)> = pts[ile..].iter().map(|&p| local(p)).collect();
        for s in [&mut upper, &mut lower] {
            s.sort_by(|a, b| a.0.total_cmp(&b.0));
            s.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12);
        }
        let n = 201;
        let xi: Vec<f64> = (0..n)
            .map(|k| 0.5 * (1.0 - (std::f64::consts::PI * k as f64 / (n - 1) as f64).cos()))
            .collect();
        let z = xi
            .iter()
            .map(|&x| 0.5 * (interp(&upper, x) + interp(&lower, x)))
            .collect();
        Ok(Self { xi, z })
    }

    /// A flat camber line (z = 0).
    pub fn flat() -> Self {
        Self {
            xi: vec![0.0, 1.0],
            z: vec![0.0, 0.0],
        }
    }

    /// Camber z_c / c at xi = x / c (clamped to [0, 1]).
    pub fn z(&self, xi: f64) -> f64 {
        let x = xi.clamp(0.0, 1.0);
        let k = self
            .xi
            .partition_point(|&v| v < x)
            .clamp(1, self.xi.len() - 1);
        let (x0, x1) = (self.xi[k - 1], self.xi[k]);
        let t = if x1 > x0 { (x - x0) / (x1 - x0) } else { 0.0 };
        self.z[k - 1] + t * (self.z[k] - self.z[k - 1])
    }

    /// Maximum camber z_c / c and its position xi.
    pub fn max_camber(&self) -> (f64, f64) {
        let k = (0..self.z.len())
            .max_by(|&a, &b| self.z[a].total_cmp(&self.z[b]))
            .unwrap_or(0);
        (self.z[k], self.xi[k])
    }
}

fn interp(pts: &[(f64, f64)], x: f64) -> f64 {
    let k = pts.partition_point(|p| p.0 < x).clamp(1, pts.len() - 1);
    let (a, b) = (pts[k - 1], pts[k]);
    let t = if b.0 > a.0 {
        ((x - a.0) / (b.0 - a.0)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    a.1 + t * (b.1 - a.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// NACA 4-digit camber: z = m/p^2 (2 p x - x^2) ahead of p; a symmetric thickness on top must cancel.
    #[test]
    fn naca_2412_camber_recovered() {
        let (m, p, t) = (0.02, 0.4, 0.12);
        let camber = |x: f64| {
            if x < p {
                m / (p * p) * (2.0 * p * x - x * x)
            } else {
                m / ((1.0 - p) * (1.0 - p)) * (1.0 - 2.0 * p + 2.0 * p * x - x * x)
            }
        };
        let thick = |x: f64| {
            5.0 * t
                * (0.2969 * x.sqrt() - 0.126 * x - 0.3516 * x * x + 0.2843 * x.powi(3)
                    - 0.1036 * x.powi(4))
        };
        let n = 120;
        let xs: Vec<f64> = (0..=n)
            .map(|k| 0.5 * (1.0 - (std::f64::consts::PI * k as f64 / n as f64).cos()))
            .collect();
        let mut text = String::from("NACA 2412 (vertical thickness)\n");
        for &x in xs.iter().rev() {
            text += &format!("{x} {}\n", camber(x) + thick(x));
        }
        for &x in xs.iter().skip(1) {
            text += &format!("{x} {}\n", camber(x) - thick(x));
        }
        let c = CamberLine::from_selig_text(&text).unwrap();
        for x in [0.1, 0.25, 0.4, 0.7, 0.95] {
            assert!(
                (c.z(x) - camber(x)).abs() < 2e-4,
                "x = {x}: {} vs {}",
                c.z(x),
                camber(x)
            );
        }
        let (zm, xm) = c.max_camber();
        assert!((zm - 0.02).abs() < 1e-4 && (xm - 0.4).abs() < 0.02);
    }

    #[test]
    fn garbage_line_is_an_error_with_line_number() {
        let e = CamberLine::from_selig_text("name\n1 0\n0.5 0.1\n0 0\n0.5 -0.1\n1 0\n0.3 x\n")
            .unwrap_err();
        assert_eq!(e.0, 7);
    }
}
