//! 3-vectors of many points as structure-of-arrays (an x, a y and a z array of one length): the layout the
//! vectorized kernels loop over. Units and frame are those of the values stored (positions [m] of target points,
//! velocities [m/s] summed at them).

use crate::math::Vec3;

/// Borrowed x, y, z arrays of one length (kernels check the lengths they read).
#[derive(Debug, Clone, Copy)]
pub struct Xyz<'a> {
    /// x components.
    pub x: &'a [f64],
    /// y components.
    pub y: &'a [f64],
    /// z components.
    pub z: &'a [f64],
}

impl Xyz<'_> {
    /// Number of points.
    #[inline(always)]
    pub fn len(&self) -> usize {
        self.x.len()
    }
    /// True without points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Mutably borrowed x, y, z arrays of one length (the sums a kernel adds into; kernels check the lengths they
/// write).
#[derive(Debug)]
pub struct XyzMut<'a> {
    /// x components.
    pub x: &'a mut [f64],
    /// y components.
    pub y: &'a mut [f64],
    /// z components.
    pub z: &'a mut [f64],
}

/// Up to `N` 3-vectors in fixed arrays (on the stack): a block of target points, or the sums at them.
#[derive(Debug, Clone)]
pub struct XyzBlock<const N: usize> {
    x: [f64; N],
    y: [f64; N],
    z: [f64; N],
    len: usize,
}

impl<const N: usize> XyzBlock<N> {
    /// `len` (at most `N`) zero vectors.
    pub fn zeros(len: usize) -> Self {
        assert!(len <= N, "at most {N} points in a block");
        Self {
            x: [0.0; N],
            y: [0.0; N],
            z: [0.0; N],
            len,
        }
    }
    /// The vectors `v` (at most `N`).
    pub fn from_vecs(v: impl ExactSizeIterator<Item = Vec3>) -> Self {
        let mut b = Self::zeros(v.len());
        for (i, p) in v.enumerate() {
            (b.x[i], b.y[i], b.z[i]) = (p.x, p.y, p.z);
        }
        b
    }
    /// A copy of `v` (at most `N` vectors). A kernel adds into such a copy on its own stack, then [`Self::store`]s
    /// it: sums that cannot overlap the kernel's inputs let the compiler vectorize its loops (sums reached through
    /// a borrowed `XyzMut` inside the kernel's arguments might, as far as it knows).
    #[inline]
    pub fn copy_of(v: &XyzMut<'_>) -> Self {
        let n = v.x.len();
        let mut b = Self::zeros(n);
        b.x[..n].copy_from_slice(v.x);
        b.y[..n].copy_from_slice(&v.y[..n]);
        b.z[..n].copy_from_slice(&v.z[..n]);
        b
    }
    /// Write the vectors into `v` (of the same length).
    #[inline]
    pub fn store(&self, v: &mut XyzMut<'_>) {
        let n = self.len;
        v.x.copy_from_slice(&self.x[..n]);
        v.y.copy_from_slice(&self.y[..n]);
        v.z.copy_from_slice(&self.z[..n]);
    }
    /// Number of vectors.
    pub fn len(&self) -> usize {
        self.len
    }
    /// True without vectors.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// The vectors as arrays.
    pub fn view(&self) -> Xyz<'_> {
        let n = self.len;
        Xyz {
            x: &self.x[..n],
            y: &self.y[..n],
            z: &self.z[..n],
        }
    }
    /// The vectors as mutable arrays.
    pub fn view_mut(&mut self) -> XyzMut<'_> {
        let n = self.len;
        XyzMut {
            x: &mut self.x[..n],
            y: &mut self.y[..n],
            z: &mut self.z[..n],
        }
    }
    /// Vector `i`.
    pub fn get(&self, i: usize) -> Vec3 {
        assert!(i < self.len, "vector {i} of {}", self.len);
        Vec3::new(self.x[i], self.y[i], self.z[i])
    }
}
