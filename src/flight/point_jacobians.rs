//! The 3 x m Jacobians dx_k/dq of a set of points (mass points, coupling points) in one array: point k's
//! Jacobian is `jac[k]`, row-major (`3 * m` numbers: row i, column p at `i * m + p`) [m per unit modal
//! coordinate, or rad for rotation vectors], in the frame of the points (`b`). One allocation for all the points
//! of an evaluation instead of one per point.

/// Jacobians of points, 3 x m each (see the module docs).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PointJacobians {
    m: usize,
    data: Vec<f64>,
}

impl PointJacobians {
    /// No points yet, room for `points` Jacobians of `m` columns.
    pub fn with_capacity(m: usize, points: usize) -> Self {
        Self {
            m,
            data: Vec::with_capacity(3 * m * points),
        }
    }

    /// Append a zero Jacobian and return it to fill.
    pub fn push_zeroed(&mut self) -> &mut [f64] {
        let start = self.data.len();
        self.data.resize(start + 3 * self.m, 0.0);
        &mut self.data[start..]
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        if self.m == 0 {
            0
        } else {
            self.data.len() / (3 * self.m)
        }
    }

    /// True without points.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// The Jacobians in point order.
    pub fn iter(&self) -> std::slice::ChunksExact<'_, f64> {
        self.data.chunks_exact(3 * self.m.max(1))
    }
}

impl std::ops::Index<usize> for PointJacobians {
    type Output = [f64];
    fn index(&self, k: usize) -> &[f64] {
        &self.data[3 * self.m * k..3 * self.m * (k + 1)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_are_stored_in_order() {
        let mut j = PointJacobians::with_capacity(2, 2);
        j.push_zeroed()
            .copy_from_slice(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        j.push_zeroed()[5] = 7.0;
        assert_eq!(j.len(), 2);
        assert_eq!(&j[0], &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(&j[1], &[0.0, 0.0, 0.0, 0.0, 0.0, 7.0]);
        assert_eq!(j.iter().count(), 2);
        assert!(PointJacobians::default().is_empty());
    }
}
