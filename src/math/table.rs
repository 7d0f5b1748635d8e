//! Tabulated functions y(x): linear between the points, the end values held outside them.

/// y at `x` of the table `points` (x not decreasing, at least one point): linear between neighbouring points, the
/// first value below the first x and the last above the last x; at a repeated x (a jump) the value after it.
pub fn held_linear(points: &[(f64, f64)], x: f64) -> f64 {
    let Some(&(first_x, first_y)) = points.first() else {
        return 0.0;
    };
    if x <= first_x {
        return first_y;
    }
    for w in points.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        if x <= x1 {
            return if x1 > x0 {
                y0 + (y1 - y0) * (x - x0) / (x1 - x0)
            } else {
                y1
            };
        }
    }
    points[points.len() - 1].1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_inside_held_outside() {
        let p = [(0.0, 0.0), (0.5, 1.0), (1.0, 0.0)];
        assert_eq!(
            (
                held_linear(&p, -1.0),
                held_linear(&p, 0.25),
                held_linear(&p, 0.75),
                held_linear(&p, 2.0)
            ),
            (0.0, 0.5, 0.5, 0.0)
        );
        assert_eq!(held_linear(&[(0.0, 1.0), (0.0, 2.0)], 0.0), 1.0);
        assert_eq!(held_linear(&[], 3.0), 0.0);
    }
}
