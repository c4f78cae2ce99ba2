//! f64 lanes for the batched kernels: [`L2`] (two lanes: SSE2, the x86-64 baseline) and [`L4`]
//! (four lanes: AVX, entered only after run-time detection). Elsewhere both are plain arrays.
//!
//! Every operation is the IEEE operation of each lane (no fused multiply-add), so a lane
//! rounds exactly as scalar code does. Comparisons keep Rust's NaN semantics: `<`, `>`, `>=`
//! false on NaN, `!=` true.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// What the kernels need of a lane type. A mask is a value of the same type with all bits set
/// where true (see [`Mask`]).
pub trait Lanes: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self> {
    /// The number of lanes.
    const N: usize;
    fn splat(x: f64) -> Self;
    /// Lane k = `f(k)`.
    fn gather(f: impl FnMut(usize) -> f64) -> Self;
    /// The lanes, in the first `N` places.
    fn to_array(self) -> [f64; 4];
    fn sqrt(self) -> Self;
    fn abs(self) -> Self;
    fn lt(self, o: Self) -> Mask<Self>;
    fn gt(self, o: Self) -> Mask<Self>;
    fn ge(self, o: Self) -> Mask<Self>;
    fn ne(self, o: Self) -> Mask<Self>;
    fn bit_and(self, o: Self) -> Self;
    fn bit_or(self, o: Self) -> Self;
    /// !self & o.
    fn bit_andnot(self, o: Self) -> Self;
    /// All bits set in every lane (`true`).
    fn ones() -> Self;
    /// Whether every lane of a mask is set.
    fn all_set(self) -> bool;
}

/// A lane mask.
#[derive(Clone, Copy, Debug)]
pub struct Mask<X>(X);

impl<X: Lanes> Mask<X> {
    #[inline(always)]
    pub fn gather(mut f: impl FnMut(usize) -> bool) -> Self {
        Mask(X::gather(|k| if f(k) { f64::from_bits(u64::MAX) } else { 0.0 }))
    }
    #[inline(always)]
    pub fn and(self, o: Self) -> Self {
        Mask(self.0.bit_and(o.0))
    }
    #[inline(always)]
    pub fn or(self, o: Self) -> Self {
        Mask(self.0.bit_or(o.0))
    }
    #[inline(always)]
    pub fn all(self) -> bool {
        self.0.all_set()
    }
}

impl<X: Lanes> std::ops::Not for Mask<X> {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        Mask(self.0.bit_andnot(X::ones()))
    }
}

/// `m ? a : b`, lane by lane, on the bits (no branch).
#[inline(always)]
pub fn select<X: Lanes>(m: Mask<X>, a: X, b: X) -> X {
    m.0.bit_and(a).bit_or(m.0.bit_andnot(b))
}

#[cfg(target_arch = "x86_64")]
pub use x86::{L2, L4};

#[cfg(not(target_arch = "x86_64"))]
pub use portable::{L2, L4};

/// Whether this CPU runs [`L4`] code (checked once per force evaluation; std caches it).
#[inline(always)]
pub fn wide_lanes() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::{Lanes, Mask};
    use std::arch::x86_64::*;
    use std::ops::{Add, Div, Mul, Neg, Sub};

    /// Two lanes in an SSE2 register (SSE2 is part of the x86-64 baseline).
    #[derive(Clone, Copy, Debug)]
    #[repr(transparent)]
    pub struct L2(__m128d);

    /// Four lanes in an AVX register. Only code entered through a `#[target_feature(enable =
    /// "avx")]` function, after [`super::wide_lanes`] said yes, may make or use one: that is
    /// what every `SAFETY` comment below relies on.
    #[derive(Clone, Copy, Debug)]
    #[repr(transparent)]
    pub struct L4(__m256d);

    macro_rules! ops {
        ($t:ident, $add:ident, $sub:ident, $mul:ident, $div:ident, $xor:ident, $set1:ident) => {
            impl Add for $t {
                type Output = $t;
                #[inline(always)]
                fn add(self, o: $t) -> $t {
                    // SAFETY: see the type's documentation.
                    $t(unsafe { $add(self.0, o.0) })
                }
            }
            impl Sub for $t {
                type Output = $t;
                #[inline(always)]
                fn sub(self, o: $t) -> $t {
                    // SAFETY: see the type's documentation.
                    $t(unsafe { $sub(self.0, o.0) })
                }
            }
            impl Mul for $t {
                type Output = $t;
                #[inline(always)]
                fn mul(self, o: $t) -> $t {
                    // SAFETY: see the type's documentation.
                    $t(unsafe { $mul(self.0, o.0) })
                }
            }
            impl Div for $t {
                type Output = $t;
                #[inline(always)]
                fn div(self, o: $t) -> $t {
                    // SAFETY: see the type's documentation.
                    $t(unsafe { $div(self.0, o.0) })
                }
            }
            impl Neg for $t {
                type Output = $t;
                #[inline(always)]
                fn neg(self) -> $t {
                    // SAFETY: see the type's documentation.
                    $t(unsafe { $xor(self.0, $set1(-0.0)) })
                }
            }
        };
    }
    ops!(L2, _mm_add_pd, _mm_sub_pd, _mm_mul_pd, _mm_div_pd, _mm_xor_pd, _mm_set1_pd);
    ops!(L4, _mm256_add_pd, _mm256_sub_pd, _mm256_mul_pd, _mm256_div_pd, _mm256_xor_pd, _mm256_set1_pd);

    impl Lanes for L2 {
        const N: usize = 2;
        #[inline(always)]
        fn splat(x: f64) -> L2 {
            // SAFETY: SSE2 is part of the x86-64 baseline.
            L2(unsafe { _mm_set1_pd(x) })
        }
        #[inline(always)]
        fn gather(mut f: impl FnMut(usize) -> f64) -> L2 {
            let (a, b) = (f(0), f(1));
            // SAFETY: SSE2 is part of the x86-64 baseline.
            L2(unsafe { _mm_set_pd(b, a) })
        }
        #[inline(always)]
        fn to_array(self) -> [f64; 4] {
            let mut out = [0.0; 4];
            // SAFETY: `out` has room for the two doubles stored; SSE2 is baseline.
            unsafe { _mm_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
        #[inline(always)]
        fn sqrt(self) -> L2 {
            // SAFETY: SSE2 is part of the x86-64 baseline.
            L2(unsafe { _mm_sqrt_pd(self.0) })
        }
        #[inline(always)]
        fn abs(self) -> L2 {
            // SAFETY: SSE2 is part of the x86-64 baseline.
            L2(unsafe { _mm_andnot_pd(_mm_set1_pd(-0.0), self.0) })
        }
        #[inline(always)]
        fn lt(self, o: L2) -> Mask<L2> {
            // SAFETY: SSE2 is part of the x86-64 baseline.
            Mask(L2(unsafe { _mm_cmplt_pd(self.0, o.0) }))
        }
        #[inline(always)]
        fn gt(self, o: L2) -> Mask<L2> {
            // SAFETY: SSE2 is part of the x86-64 baseline.
            Mask(L2(unsafe { _mm_cmpgt_pd(self.0, o.0) }))
        }
        #[inline(always)]
        fn ge(self, o: L2) -> Mask<L2> {
            // SAFETY: SSE2 is part of the x86-64 baseline.
            Mask(L2(unsafe { _mm_cmpge_pd(self.0, o.0) }))
        }
        #[inline(always)]
        fn ne(self, o: L2) -> Mask<L2> {
            // SAFETY: SSE2 is part of the x86-64 baseline (cmpneq is unordered: true on NaN).
            Mask(L2(unsafe { _mm_cmpneq_pd(self.0, o.0) }))
        }
        #[inline(always)]
        fn bit_and(self, o: L2) -> L2 {
            // SAFETY: SSE2 is part of the x86-64 baseline.
            L2(unsafe { _mm_and_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn bit_or(self, o: L2) -> L2 {
            // SAFETY: SSE2 is part of the x86-64 baseline.
            L2(unsafe { _mm_or_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn bit_andnot(self, o: L2) -> L2 {
            // SAFETY: SSE2 is part of the x86-64 baseline.
            L2(unsafe { _mm_andnot_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn ones() -> L2 {
            // SAFETY: SSE2 is part of the x86-64 baseline.
            L2(unsafe { _mm_castsi128_pd(_mm_set1_epi64x(-1)) })
        }
        #[inline(always)]
        fn all_set(self) -> bool {
            // SAFETY: SSE2 is part of the x86-64 baseline.
            unsafe { _mm_movemask_pd(self.0) == 0b11 }
        }
    }

    impl Lanes for L4 {
        const N: usize = 4;
        #[inline(always)]
        fn splat(x: f64) -> L4 {
            // SAFETY: see the type's documentation.
            L4(unsafe { _mm256_set1_pd(x) })
        }
        #[inline(always)]
        fn gather(mut f: impl FnMut(usize) -> f64) -> L4 {
            let (a, b, c, d) = (f(0), f(1), f(2), f(3));
            // SAFETY: see the type's documentation.
            L4(unsafe { _mm256_set_pd(d, c, b, a) })
        }
        #[inline(always)]
        fn to_array(self) -> [f64; 4] {
            let mut out = [0.0; 4];
            // SAFETY: `out` has room for the four doubles stored; AVX: see the type's documentation.
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
        #[inline(always)]
        fn sqrt(self) -> L4 {
            // SAFETY: see the type's documentation.
            L4(unsafe { _mm256_sqrt_pd(self.0) })
        }
        #[inline(always)]
        fn abs(self) -> L4 {
            // SAFETY: see the type's documentation.
            L4(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
        }
        #[inline(always)]
        fn lt(self, o: L4) -> Mask<L4> {
            // SAFETY: see the type's documentation (ordered, quiet: false on NaN, as `<`).
            Mask(L4(unsafe { _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, o.0) }))
        }
        #[inline(always)]
        fn gt(self, o: L4) -> Mask<L4> {
            // SAFETY: see the type's documentation (ordered: false on NaN, as `>`).
            Mask(L4(unsafe { _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, o.0) }))
        }
        #[inline(always)]
        fn ge(self, o: L4) -> Mask<L4> {
            // SAFETY: see the type's documentation (ordered: false on NaN, as `>=`).
            Mask(L4(unsafe { _mm256_cmp_pd::<_CMP_GE_OQ>(self.0, o.0) }))
        }
        #[inline(always)]
        fn ne(self, o: L4) -> Mask<L4> {
            // SAFETY: see the type's documentation (unordered: true on NaN, as `!=`).
            Mask(L4(unsafe { _mm256_cmp_pd::<_CMP_NEQ_UQ>(self.0, o.0) }))
        }
        #[inline(always)]
        fn bit_and(self, o: L4) -> L4 {
            // SAFETY: see the type's documentation.
            L4(unsafe { _mm256_and_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn bit_or(self, o: L4) -> L4 {
            // SAFETY: see the type's documentation.
            L4(unsafe { _mm256_or_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn bit_andnot(self, o: L4) -> L4 {
            // SAFETY: see the type's documentation.
            L4(unsafe { _mm256_andnot_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn ones() -> L4 {
            // SAFETY: see the type's documentation.
            L4(unsafe { _mm256_castsi256_pd(_mm256_set1_epi64x(-1)) })
        }
        #[inline(always)]
        fn all_set(self) -> bool {
            // SAFETY: see the type's documentation.
            unsafe { _mm256_movemask_pd(self.0) == 0b1111 }
        }
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod portable {
    use super::{Lanes, Mask};
    use std::ops::{Add, Div, Mul, Neg, Sub};

    macro_rules! portable {
        ($t:ident, $n:literal) => {
            /// Plain f64 lanes (no SIMD on this target).
            #[derive(Clone, Copy, Debug)]
            pub struct $t([f64; $n]);

            impl Add for $t {
                type Output = $t;
                fn add(self, o: $t) -> $t {
                    $t(std::array::from_fn(|k| self.0[k] + o.0[k]))
                }
            }
            impl Sub for $t {
                type Output = $t;
                fn sub(self, o: $t) -> $t {
                    $t(std::array::from_fn(|k| self.0[k] - o.0[k]))
                }
            }
            impl Mul for $t {
                type Output = $t;
                fn mul(self, o: $t) -> $t {
                    $t(std::array::from_fn(|k| self.0[k] * o.0[k]))
                }
            }
            impl Div for $t {
                type Output = $t;
                fn div(self, o: $t) -> $t {
                    $t(std::array::from_fn(|k| self.0[k] / o.0[k]))
                }
            }
            impl Neg for $t {
                type Output = $t;
                fn neg(self) -> $t {
                    $t(self.0.map(|x| -x))
                }
            }
            impl $t {
                fn bits(self, o: $t, f: impl Fn(u64, u64) -> u64) -> $t {
                    $t(std::array::from_fn(|k| f64::from_bits(f(self.0[k].to_bits(), o.0[k].to_bits()))))
                }
                fn mask(f: impl Fn(usize) -> bool) -> Mask<$t> {
                    Mask::gather(f)
                }
            }
            impl Lanes for $t {
                const N: usize = $n;
                fn splat(x: f64) -> $t {
                    $t([x; $n])
                }
                fn gather(f: impl FnMut(usize) -> f64) -> $t {
                    $t(std::array::from_fn(f))
                }
                fn to_array(self) -> [f64; 4] {
                    std::array::from_fn(|k| if k < $n { self.0[k] } else { 0.0 })
                }
                fn sqrt(self) -> $t {
                    $t(self.0.map(f64::sqrt))
                }
                fn abs(self) -> $t {
                    $t(self.0.map(f64::abs))
                }
                fn lt(self, o: $t) -> Mask<$t> {
                    $t::mask(|k| self.0[k] < o.0[k])
                }
                fn gt(self, o: $t) -> Mask<$t> {
                    $t::mask(|k| self.0[k] > o.0[k])
                }
                fn ge(self, o: $t) -> Mask<$t> {
                    $t::mask(|k| self.0[k] >= o.0[k])
                }
                fn ne(self, o: $t) -> Mask<$t> {
                    $t::mask(|k| self.0[k] != o.0[k])
                }
                fn bit_and(self, o: $t) -> $t {
                    self.bits(o, |a, b| a & b)
                }
                fn bit_or(self, o: $t) -> $t {
                    self.bits(o, |a, b| a | b)
                }
                fn bit_andnot(self, o: $t) -> $t {
                    self.bits(o, |a, b| !a & b)
                }
                fn ones() -> $t {
                    $t([f64::from_bits(u64::MAX); $n])
                }
                fn all_set(self) -> bool {
                    self.0.iter().all(|x| x.to_bits() == u64::MAX)
                }
            }
        };
    }
    portable!(L2, 2);
    portable!(L4, 4);
}
