//! Gauss-Legendre quadrature on an interval, for integrating element quantities along a beam.
//!
//! The n-point rule integrates polynomials of degree `2n - 1` exactly. Nodes are the roots of the
//! Legendre polynomial `P_n`, found by Newton iteration from Chebyshev-like starting values;
//! weights `w_i = 2 / ((1 - x_i^2) P_n'(x_i)^2)` on `[-1, 1]`.

/// Nodes and weights of the `n`-point Gauss-Legendre rule on `[0, 1]` (weights sum to 1),
/// nodes in increasing order. `n >= 1`.
pub fn gauss_legendre_unit(n: usize) -> Vec<(f64, f64)> {
    let n = n.max(1);
    let mut rule = Vec::with_capacity(n);
    for i in 0..n {
        // i-th root of P_n in decreasing order, refined by Newton's method.
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        for _ in 0..100 {
            let (p, d) = legendre(n, x);
            let dx = p / d;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        let (_, dp) = legendre(n, x);
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        rule.push((0.5 * (1.0 - x), 0.5 * w));
    }
    rule
}

/// Composite rule on `[0, 1]`: `segments` equal sub-intervals, each with an `n`-point
/// Gauss-Legendre rule. Weights sum to 1.
pub fn composite_gauss_unit(n: usize, segments: usize) -> Vec<(f64, f64)> {
    let base = gauss_legendre_unit(n);
    let segments = segments.max(1);
    let h = 1.0 / segments as f64;
    (0..segments)
        .flat_map(|s| base.iter().map(move |&(x, w)| ((s as f64 + x) * h, w * h)))
        .collect()
}

/// `P_n(x)` and `P_n'(x)` by the three-term recurrence.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    if n == 0 {
        return (1.0, 0.0);
    }
    let d = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn integrates_polynomials_of_degree_2n_minus_1_exactly() {
        for n in 1..=10 {
            let rule = gauss_legendre_unit(n);
            for deg in 0..(2 * n) {
                let q: f64 = rule.iter().map(|&(x, w)| w * x.powi(deg as i32)).sum();
                assert_relative_eq!(q, 1.0 / (deg as f64 + 1.0), max_relative = 1e-14);
            }
            // and not degree 2n, so the test can fail
            let q: f64 = rule.iter().map(|&(x, w)| w * x.powi(2 * n as i32)).sum();
            assert!((q - 1.0 / (2.0 * n as f64 + 1.0)).abs() > 1e-12);
        }
    }

    #[test]
    fn eight_point_nodes_match_the_known_value() {
        // largest node of the 8-point rule on [-1, 1] is 0.9602898564975363
        let rule = gauss_legendre_unit(8);
        assert_relative_eq!(
            2.0 * rule[0].0 - 1.0,
            -0.960_289_856_497_536_3,
            epsilon = 1e-15
        );
    }

    #[test]
    fn composite_rule_integrates_a_smooth_rational_function() {
        let rule = composite_gauss_unit(8, 4);
        let q: f64 = rule.iter().map(|&(x, w)| w / (1.0 + 0.9 * x)).sum();
        assert_relative_eq!(q, (1.9f64).ln() / 0.9, max_relative = 1e-13);
    }
}
