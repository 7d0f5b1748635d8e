//! Monomials of the modal coordinates: the unique products `q_i q_j (q_k (q_l))` with
//! `i <= j <= k <= l`, of degree 2 to 4, whose number of distinct indices is at most
//! `max_distinct` (3 by default: the load cases excite single modes, pairs and triples, so
//! products of four different modes are not identifiable from them).
//!
//! Evaluation gives the values, and contractions with a weight vector give gradients and
//! Hessians without storing per-monomial derivative tables.

use serde::{Deserialize, Serialize};

/// Highest degree a monomial list may hold (the quartic mode components).
pub const MAX_DEGREE: usize = 4;

/// An ordered list of monomials.
///
/// Evaluation runs over flat per-degree index arrays built once from `terms` (at construction and when read
/// from a file), so a gradient or Hessian costs a few multiplications per monomial and no allocation besides
/// its result.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(try_from = "MonomialsFile", into = "MonomialsFile")]
pub struct Monomials {
    /// Number of modal coordinates.
    pub m: usize,
    /// Index tuples (sorted ascending), e.g. `[0, 0, 2]` for `q0^2 q2`.
    pub terms: Vec<Vec<u16>>,
    flat: ByDegree,
}

impl PartialEq for Monomials {
    fn eq(&self, other: &Self) -> bool {
        self.m == other.m && self.terms == other.terms
    }
}

/// A monomial tuple read from a file that is not a monomial of the set (see [`Monomials::from_terms`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MonomialsError {
    /// The tuple's degree is 0 or above [`MAX_DEGREE`].
    #[error("monomial {index} has degree {degree} (1 to {max} allowed)", max = MAX_DEGREE)]
    Degree { index: usize, degree: usize },
    /// The tuple's indices are not sorted or not below the number of coordinates `m`.
    #[error("monomial {index} {term:?}: indices must be sorted and below {m}")]
    Indices {
        index: usize,
        term: Vec<u16>,
        m: usize,
    },
}

/// The file form: the coordinates count and the index tuples.
#[derive(Clone, Serialize, Deserialize)]
struct MonomialsFile {
    m: usize,
    terms: Vec<Vec<u16>>,
}

impl TryFrom<MonomialsFile> for Monomials {
    type Error = MonomialsError;
    fn try_from(f: MonomialsFile) -> Result<Self, MonomialsError> {
        Monomials::from_terms(f.m, f.terms)
    }
}

impl From<Monomials> for MonomialsFile {
    fn from(m: Monomials) -> Self {
        MonomialsFile {
            m: m.m,
            terms: m.terms,
        }
    }
}

/// Monomial positions and index tuples grouped by degree.
#[derive(Debug, Clone, Default)]
struct ByDegree {
    d1: Vec<(u32, [u16; 1])>,
    d2: Vec<(u32, [u16; 2])>,
    d3: Vec<(u32, [u16; 3])>,
    d4: Vec<(u32, [u16; 4])>,
}

impl ByDegree {
    fn new(terms: &[Vec<u16>]) -> Self {
        let mut f = ByDegree::default();
        for (a, t) in terms.iter().enumerate() {
            let a = a as u32;
            match t.len() {
                1 => f.d1.push((a, [t[0]])),
                2 => f.d2.push((a, [t[0], t[1]])),
                3 => f.d3.push((a, [t[0], t[1], t[2]])),
                4 => f.d4.push((a, [t[0], t[1], t[2], t[3]])),
                _ => {}
            }
        }
        f
    }
}

/// `q[t_k]` for each position k of a term.
#[inline(always)]
fn gather<const D: usize>(q: &[f64], t: &[u16; D]) -> [f64; D] {
    std::array::from_fn(|k| q[t[k] as usize])
}

/// The product of all entries of `v` but position `skip`.
#[inline(always)]
fn product_without<const D: usize>(v: &[f64; D], skip: usize) -> f64 {
    let mut p = 1.0;
    for (k, x) in v.iter().enumerate() {
        if k != skip {
            p *= x;
        }
    }
    p
}

/// The product of all entries of `v` but positions `x` and `y`.
#[inline(always)]
fn product_without2<const D: usize>(v: &[f64; D], x: usize, y: usize) -> f64 {
    let mut p = 1.0;
    for (k, e) in v.iter().enumerate() {
        if k != x && k != y {
            p *= e;
        }
    }
    p
}

fn values_d<const D: usize>(list: &[(u32, [u16; D])], q: &[f64], out: &mut [f64]) {
    for (a, t) in list {
        out[*a as usize] = gather(q, t).iter().product();
    }
}

fn gradient_d<const D: usize>(list: &[(u32, [u16; D])], q: &[f64], w: &[f64], g: &mut [f64]) {
    for (a, t) in list {
        let wa = w[*a as usize];
        if wa == 0.0 {
            continue;
        }
        let v = gather(q, t);
        for j in 0..D {
            g[t[j] as usize] += wa * product_without(&v, j);
        }
    }
}

fn hessian_d<const D: usize>(
    list: &[(u32, [u16; D])],
    q: &[f64],
    w: &[f64],
    m: usize,
    h: &mut [f64],
) {
    for (a, t) in list {
        let wa = w[*a as usize];
        if wa == 0.0 {
            continue;
        }
        let v = gather(q, t);
        for x in 0..D {
            for y in x + 1..D {
                let val = wa * product_without2(&v, x, y);
                let (i, j) = (t[x] as usize, t[y] as usize);
                h[i * m + j] += val;
                h[j * m + i] += val;
            }
        }
    }
}

fn directional_hessian_d<const D: usize>(
    list: &[(u32, [u16; D])],
    q: &[f64],
    v: &[f64],
    m: usize,
    out: &mut [f64],
) {
    for (a, t) in list {
        let x = gather(q, t);
        for i in 0..D {
            for j in 0..D {
                if i != j {
                    out[*a as usize * m + t[i] as usize] +=
                        product_without2(&x, i, j) * v[t[j] as usize];
                }
            }
        }
    }
}

/// The derivatives of every monomial at one (q, v) (see [`Monomials::derivatives_along`]).
#[derive(Debug, Clone, Default)]
pub struct MonomialDerivatives {
    /// q^a.
    pub value: Vec<f64>,
    /// sum_pr d2(q^a)/dq_p dq_r v_p v_r.
    pub second: Vec<f64>,
    /// Per monomial, one (index p, partial) per factor position (the first `degree[a]` entries): the partial
    /// d(q^a)/dq_p is the sum of the entries with index p (a repeated factor appears once per repetition).
    pub partials: Vec<[(u16, f64); MAX_DEGREE]>,
    /// Degree of each monomial (the number of valid entries of `partials`).
    pub degree: Vec<u8>,
}

fn derivatives_d<const D: usize>(
    list: &[(u32, [u16; D])],
    q: &[f64],
    v: &[f64],
    out: &mut MonomialDerivatives,
) {
    for (a, t) in list {
        let a = *a as usize;
        let x = gather(q, t);
        let w = gather(v, t);
        out.value[a] = x.iter().product();
        let mut second = 0.0;
        for i in 0..D {
            for j in i + 1..D {
                second += 2.0 * w[i] * w[j] * product_without2(&x, i, j);
            }
        }
        out.second[a] = second;
        for i in 0..D {
            out.partials[a][i] = (t[i], product_without(&x, i));
        }
        out.degree[a] = D as u8;
    }
}

fn jacobian_d<const D: usize>(list: &[(u32, [u16; D])], q: &[f64], m: usize, jac: &mut [f64]) {
    for (a, t) in list {
        let v = gather(q, t);
        for j in 0..D {
            jac[*a as usize * m + t[j] as usize] += product_without(&v, j);
        }
    }
}

impl Monomials {
    /// All monomials of the given degrees (1 to [`MAX_DEGREE`]) with at most `max_distinct` distinct indices, in
    /// degree order then lexicographic order.
    pub fn new(m: usize, degrees: std::ops::RangeInclusive<usize>, max_distinct: usize) -> Self {
        fn build(
            m: usize,
            d: usize,
            start: usize,
            cur: &mut Vec<u16>,
            max_distinct: usize,
            out: &mut Vec<Vec<u16>>,
        ) {
            if cur.len() == d {
                let distinct = 1 + cur.windows(2).filter(|w| w[0] != w[1]).count();
                if distinct <= max_distinct {
                    out.push(cur.clone());
                }
                return;
            }
            for i in start..m {
                cur.push(i as u16);
                build(m, d, i, cur, max_distinct, out);
                cur.pop();
            }
        }
        assert!(
            *degrees.start() >= 1 && *degrees.end() <= MAX_DEGREE,
            "monomial degrees 1 to {MAX_DEGREE}"
        );
        let mut terms = Vec::new();
        for d in degrees {
            build(
                m,
                d,
                0,
                &mut Vec::with_capacity(d),
                max_distinct,
                &mut terms,
            );
        }
        let flat = ByDegree::new(&terms);
        Monomials { m, terms, flat }
    }

    /// Monomials from their index tuples (as read from a file): every tuple sorted, of degree 1 to
    /// [`MAX_DEGREE`], with indices below `m`; otherwise a message naming the first bad tuple.
    pub fn from_terms(m: usize, terms: Vec<Vec<u16>>) -> Result<Self, MonomialsError> {
        for (a, t) in terms.iter().enumerate() {
            if t.is_empty() || t.len() > MAX_DEGREE {
                return Err(MonomialsError::Degree {
                    index: a,
                    degree: t.len(),
                });
            }
            if t.iter().any(|&i| i as usize >= m) || t.windows(2).any(|w| w[0] > w[1]) {
                return Err(MonomialsError::Indices {
                    index: a,
                    term: t.clone(),
                    m,
                });
            }
        }
        let flat = ByDegree::new(&terms);
        Ok(Monomials { m, terms, flat })
    }

    pub fn len(&self) -> usize {
        self.terms.len()
    }

    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// Values of every monomial at `q`.
    pub fn values(&self, q: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.len()];
        let f = &self.flat;
        values_d(&f.d1, q, &mut out);
        values_d(&f.d2, q, &mut out);
        values_d(&f.d3, q, &mut out);
        values_d(&f.d4, q, &mut out);
        out
    }

    /// `sum_a w[a] * d(q^a)/dq_p` for every p.
    pub fn weighted_gradient(&self, q: &[f64], w: &[f64]) -> Vec<f64> {
        let mut g = vec![0.0; self.m];
        let f = &self.flat;
        gradient_d(&f.d1, q, w, &mut g);
        gradient_d(&f.d2, q, w, &mut g);
        gradient_d(&f.d3, q, w, &mut g);
        gradient_d(&f.d4, q, w, &mut g);
        g
    }

    /// `sum_a w[a] * d2(q^a)/dq_p dq_r` as a row-major m x m matrix.
    pub fn weighted_hessian(&self, q: &[f64], w: &[f64]) -> Vec<f64> {
        let m = self.m;
        let mut h = vec![0.0; m * m];
        let f = &self.flat;
        hessian_d(&f.d2, q, w, m, &mut h);
        hessian_d(&f.d3, q, w, m, &mut h);
        hessian_d(&f.d4, q, w, m, &mut h);
        h
    }

    /// Jacobian of all monomials: row-major `len x m`, `d(q^a)/dq_p`.
    pub fn jacobian(&self, q: &[f64]) -> Vec<f64> {
        let m = self.m;
        let mut jac = vec![0.0; self.len() * m];
        let f = &self.flat;
        jacobian_d(&f.d1, q, m, &mut jac);
        jacobian_d(&f.d2, q, m, &mut jac);
        jacobian_d(&f.d3, q, m, &mut jac);
        jacobian_d(&f.d4, q, m, &mut jac);
        jac
    }

    /// Directional derivative of the Jacobian along `v`: row-major `len x m`,
    /// `sum_r d2(q^a)/dq_p dq_r v_r` (the rate of the Jacobian when q moves with velocity v).
    pub fn directional_hessian(&self, q: &[f64], v: &[f64]) -> Vec<f64> {
        let m = self.m;
        let mut out = vec![0.0; self.len() * m];
        let f = &self.flat;
        directional_hessian_d(&f.d2, q, v, m, &mut out);
        directional_hessian_d(&f.d3, q, v, m, &mut out);
        directional_hessian_d(&f.d4, q, v, m, &mut out);
        out
    }

    /// Values, first partials and second directional derivatives of every monomial at `q` along `v`, into
    /// `out` (resized; no allocation once it has the size): what a field `Phi_h * monomials(q)` needs for its
    /// value, Jacobian and Jacobian rate with one pass over `Phi_h` (see `flight::field_rows`).
    pub fn derivatives_along(&self, q: &[f64], v: &[f64], out: &mut MonomialDerivatives) {
        let n = self.len();
        out.value.resize(n, 0.0);
        out.second.resize(n, 0.0);
        out.partials.resize(n, [(0, 0.0); MAX_DEGREE]);
        out.degree.resize(n, 0);
        let f = &self.flat;
        derivatives_d(&f.d1, q, v, out);
        derivatives_d(&f.d2, q, v, out);
        derivatives_d(&f.d3, q, v, out);
        derivatives_d(&f.d4, q, v, out);
    }

    /// Degree of monomial `a`.
    pub fn degree(&self, a: usize) -> usize {
        self.terms[a].len()
    }

    /// `prod_k scale[i_k]` for each monomial: coefficients fitted in scaled coordinates
    /// `q / scale` are divided by this to give coefficients in `q`.
    pub fn scale_factors(&self, scale: &[f64]) -> Vec<f64> {
        self.terms
            .iter()
            .map(|t| t.iter().map(|&i| scale[i as usize]).product())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts() {
        let full = Monomials::new(4, 2..=4, 4);
        // C(m+d-1, d): 10 + 20 + 35
        assert_eq!(full.len(), 65);
        let three = Monomials::new(4, 2..=4, 3);
        assert_eq!(three.len(), 65 - 1); // only q0 q1 q2 q3 has four distinct indices
        let m10 = Monomials::new(10, 2..=4, 3);
        assert_eq!(m10.len(), 55 + 220 + (715 - 210));
        assert_eq!(Monomials::new(1, 2..=4, 3).len(), 3);
        assert_eq!(
            Monomials::new(3, 1..=1, 3).terms,
            vec![vec![0], vec![1], vec![2]]
        );
    }

    /// `derivatives_along` agrees with the values, the Jacobian and the directional Hessian contracted once more.
    #[test]
    fn derivatives_along_match_the_jacobian_and_hessian() {
        let mono = Monomials::new(4, 1..=4, 3);
        let q = [0.3, -0.7, 1.1, 0.45];
        let v = [-0.2, 0.9, 0.35, -1.3];
        let mut d = MonomialDerivatives::default();
        mono.derivatives_along(&q, &v, &mut d);
        let (vals, jac, dh) = (
            mono.values(&q),
            mono.jacobian(&q),
            mono.directional_hessian(&q, &v),
        );
        for a in 0..mono.len() {
            assert!((d.value[a] - vals[a]).abs() < 1e-15);
            let mut row = [0.0; 4];
            for &(p, x) in &d.partials[a][..d.degree[a] as usize] {
                row[p as usize] += x;
            }
            for p in 0..4 {
                assert!((row[p] - jac[a * 4 + p]).abs() < 1e-14, "{a} {p}");
            }
            let second: f64 = (0..4).map(|p| dh[a * 4 + p] * v[p]).sum();
            assert!((d.second[a] - second).abs() < 1e-13, "{a}");
        }
    }

    /// The file form round-trips and rebuilds the evaluation arrays; malformed tuples are errors, not panics.
    #[test]
    fn file_form_round_trips_and_is_checked() {
        let mono = Monomials::new(3, 2..=4, 3);
        let text = serde_json::to_string(&mono).unwrap();
        let back: Monomials = serde_json::from_str(&text).unwrap();
        assert_eq!(back, mono);
        let q = [0.2, -0.4, 0.9];
        assert_eq!(back.values(&q), mono.values(&q));
        for bad in [
            r#"{"m":2,"terms":[[0,2]]}"#,
            r#"{"m":2,"terms":[[1,0]]}"#,
            r#"{"m":2,"terms":[[0,0,0,0,0]]}"#,
            r#"{"m":2,"terms":[[]]}"#,
        ] {
            let e = serde_json::from_str::<Monomials>(bad)
                .unwrap_err()
                .to_string();
            assert!(e.contains("monomial 0"), "{bad}: {e}");
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let mono = Monomials::new(3, 2..=4, 3);
        let q = [0.3, -0.7, 1.1];
        let w: Vec<f64> = (0..mono.len())
            .map(|a| ((a * 37) % 11) as f64 - 5.0)
            .collect();
        let f = |q: &[f64]| -> f64 { mono.values(q).iter().zip(&w).map(|(v, w)| v * w).sum() };
        let g = mono.weighted_gradient(&q, &w);
        let h = mono.weighted_hessian(&q, &w);
        let jac = mono.jacobian(&q);
        let eps = 1e-6;
        for p in 0..3 {
            let mut qp = q;
            let mut qm = q;
            qp[p] += eps;
            qm[p] -= eps;
            let fd = (f(&qp) - f(&qm)) / (2.0 * eps);
            assert!(
                (fd - g[p]).abs() < 1e-6 * (1.0 + fd.abs()),
                "grad {p}: {fd} vs {}",
                g[p]
            );
            let gp = mono.weighted_gradient(&qp, &w);
            let gm = mono.weighted_gradient(&qm, &w);
            for r in 0..3 {
                let fd2 = (gp[r] - gm[r]) / (2.0 * eps);
                assert!((fd2 - h[r * 3 + p]).abs() < 1e-5 * (1.0 + fd2.abs()));
            }
            let gj: f64 = (0..mono.len()).map(|a| w[a] * jac[a * 3 + p]).sum();
            assert!((gj - g[p]).abs() < 1e-12 * (1.0 + g[p].abs()));
        }
        // directional Hessian: the rate of the Jacobian along v, by a central difference
        let v = [0.4, 0.1, -0.8];
        let dh = mono.directional_hessian(&q, &v);
        let qp: Vec<f64> = q.iter().zip(&v).map(|(a, b)| a + eps * b).collect();
        let qm: Vec<f64> = q.iter().zip(&v).map(|(a, b)| a - eps * b).collect();
        let (jp, jm) = (mono.jacobian(&qp), mono.jacobian(&qm));
        for k in 0..dh.len() {
            let fd = (jp[k] - jm[k]) / (2.0 * eps);
            assert!(
                (fd - dh[k]).abs() < 1e-6 * (1.0 + fd.abs()),
                "{k}: {fd} vs {}",
                dh[k]
            );
        }
    }
}
