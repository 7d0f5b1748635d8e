//! Kernels written once and compiled twice: for any x86-64 CPU and for one with AVX2 and FMA, the second chosen at
//! run time when the CPU has them.
//!
//! A kernel is a value holding its arguments that implements [`Kernel`]: its `run::<FMA>` is the one body, marked
//! `#[inline(always)]`, and [`dispatch`] runs it with `FMA = true` inside a function compiled with the AVX2 and
//! FMA target features (where the loops over f64 arrays vectorize four wide and [`madd`] is one instruction), or
//! with `FMA = false` elsewhere. Both variants compute the same formulas; they may differ by rounding (a fused
//! multiply-add rounds once).

/// A computation compiled for both instruction sets; see the module docs.
pub trait Kernel {
    /// What the kernel returns.
    type Output;
    /// The kernel's body; `FMA` is true only when compiled with the AVX2 and FMA target features. Implementations
    /// mark it `#[inline(always)]` so that it is compiled inside [`dispatch`]'s target-feature function.
    fn run<const FMA: bool>(self) -> Self::Output;
}

/// Run `kernel` with the CPU's vector instructions: AVX2 and FMA when the CPU has them (detected once, then a
/// cached flag), the baseline otherwise.
#[inline]
pub fn dispatch<K: Kernel>(kernel: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    {
        if has_avx2_fma() {
            // SAFETY: the CPU supports AVX2 and FMA (checked just above).
            return unsafe { run_avx2_fma(kernel) };
        }
    }
    kernel.run::<false>()
}

/// True when the CPU has AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[inline]
pub fn has_avx2_fma() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn run_avx2_fma<K: Kernel>(kernel: K) -> K::Output {
    kernel.run::<true>()
}

/// a * b + c; one fused multiply-add when `FMA` (kernels pass their own `FMA`: inside code compiled with the FMA
/// target feature it is one instruction; elsewhere `mul_add` may be a slow library call, so the plain product and
/// sum are used).
#[inline(always)]
pub fn madd<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA { a.mul_add(b, c) } else { a * b + c }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Dot<'a>(&'a [f64], &'a [f64]);

    impl Kernel for Dot<'_> {
        type Output = f64;
        #[inline(always)]
        fn run<const FMA: bool>(self) -> f64 {
            self.0
                .iter()
                .zip(self.1)
                .fold(0.0, |s, (a, b)| madd::<FMA>(*a, *b, s))
        }
    }

    #[test]
    fn dispatched_kernel_matches_baseline() {
        let a: Vec<f64> = (0..37).map(|i| 0.25 * i as f64).collect();
        let b: Vec<f64> = (0..37).map(|i| 1.0 - 0.5 * i as f64).collect();
        // exact in binary: every product and partial sum is a multiple of 1/8 below 2^53
        assert_eq!(dispatch(Dot(&a, &b)), Dot(&a, &b).run::<false>());
    }
}
