//! 256-bit AVX lanes, [`F64x4`] and [`F32x8`], for x86-64 CPUs found at run time to have AVX2.
//!
//! `wide` picks its registers when the crate is compiled, so in a portable build its `f64x4`
//! is two SSE2 halves even on a CPU with AVX. These two types have `wide`'s names and
//! semantics for what the packets use (IEEE `+ - * /` and square root, ordered comparisons
//! giving all-ones masks, `blend`, `move_mask`, negation as `0 - x` as `wide` does it), each
//! operation one AVX instruction. They are used only inside [`Avx2::run`], which executes its
//! closure in a function compiled for AVX and AVX2 (never FMA: no contraction, every lane
//! rounds as the scalar code does); an [`Avx2`] exists only once the CPU and the operating
//! system are found to support AVX2 ([`cpufeatures`], which checks the YMM state too).
//!
//! This module and `num::hw_sqrt` are cardray's only `unsafe` code: `core::arch`'s AVX
//! intrinsics are `unsafe` outside functions compiled for AVX, and so is calling such a
//! function. The soundness argument is the one above: the lane types are crate-private and
//! reached only through `Avx2::run`, and an `Avx2` is made only by [`Avx2::detect`].
#![allow(unsafe_code)]

use core::arch::x86_64::*;
use core::ops::{Add, BitAnd, BitAndAssign, BitOr, BitOrAssign, Div, Mul, Neg, Not, Sub};

cpufeatures::new!(cpu_avx2, "avx", "avx2");

/// Proof that this CPU runs AVX2: the key to [`Avx2::run`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx2(());

impl Avx2 {
    /// `Some` if the CPU and the operating system support AVX and AVX2 (detected once).
    #[inline]
    pub(crate) fn detect() -> Option<Self> {
        cpu_avx2::get().then_some(Self(()))
    }

    /// `f()`, run in code compiled for AVX and AVX2, so the lane operations inlined into it
    /// are single instructions.
    #[inline(always)]
    pub(crate) fn run<O>(self, f: impl FnOnce() -> O) -> O {
        // SAFETY: `self` exists only when `detect` found AVX and AVX2.
        unsafe { run_avx2(f) }
    }
}

#[target_feature(enable = "avx,avx2")]
fn run_avx2<O>(f: impl FnOnce() -> O) -> O {
    f()
}

macro_rules! avx_lanes {
    (
        $name:ident, $reg:ty, $real:ty, $bits:ty, $n:literal,
        $set1:ident, $loadu:ident, $storeu:ident, $add:ident, $sub:ident, $mul:ident,
        $div:ident, $sqrt:ident, $and:ident, $andnot:ident, $or:ident, $xor:ident,
        $cmp:ident, $blendv:ident, $movemask:ident, $zero:ident
    ) => {
        #[doc = concat!("", stringify!($n), " `", stringify!($real), "` lanes in one AVX register.")]
        #[derive(Clone, Copy, Debug)]
        pub(crate) struct $name($reg);

        // SAFETY (every `unsafe` below): an AVX intrinsic on registers, no memory but the
        // arrays passed; these run only inside `Avx2::run` (see the module's comment).
        impl $name {
            #[inline(always)]
            pub(crate) fn splat(value: $real) -> Self {
                Self(unsafe { $set1(value) })
            }
            #[inline(always)]
            pub(crate) fn to_array(self) -> [$real; $n] {
                let mut out = [0.0; $n];
                unsafe { $storeu(out.as_mut_ptr(), self.0) };
                out
            }
            #[inline(always)]
            pub(crate) fn sqrt(self) -> Self {
                Self(unsafe { $sqrt(self.0) })
            }
            #[inline(always)]
            pub(crate) fn abs(self) -> Self {
                let sign = Self::splat(<$real>::from_bits(1 << (<$bits>::BITS - 1)));
                Self(unsafe { $andnot(sign.0, self.0) })
            }
            #[inline(always)]
            pub(crate) fn cmp_eq(self, other: Self) -> Self {
                Self(unsafe { $cmp::<_CMP_EQ_OQ>(self.0, other.0) })
            }
            #[inline(always)]
            pub(crate) fn cmp_gt(self, other: Self) -> Self {
                Self(unsafe { $cmp::<_CMP_GT_OQ>(self.0, other.0) })
            }
            #[inline(always)]
            pub(crate) fn cmp_ge(self, other: Self) -> Self {
                Self(unsafe { $cmp::<_CMP_GE_OQ>(self.0, other.0) })
            }
            #[inline(always)]
            pub(crate) fn cmp_lt(self, other: Self) -> Self {
                Self(unsafe { $cmp::<_CMP_LT_OQ>(self.0, other.0) })
            }
            #[inline(always)]
            pub(crate) fn cmp_le(self, other: Self) -> Self {
                Self(unsafe { $cmp::<_CMP_LE_OQ>(self.0, other.0) })
            }
            /// `t` where the mask `self` is set, else `f`.
            #[inline(always)]
            pub(crate) fn blend(self, t: Self, f: Self) -> Self {
                Self(unsafe { $blendv(f.0, t.0, self.0) })
            }
            /// The sign bits, lane 0 the lowest.
            #[inline(always)]
            pub(crate) fn move_mask(self) -> i32 {
                unsafe { $movemask(self.0) }
            }
        }

        impl From<[$real; $n]> for $name {
            #[inline(always)]
            fn from(values: [$real; $n]) -> Self {
                Self(unsafe { $loadu(values.as_ptr()) })
            }
        }

        avx_lanes!(@op $name, Add, add, $add);
        avx_lanes!(@op $name, Sub, sub, $sub);
        avx_lanes!(@op $name, Mul, mul, $mul);
        avx_lanes!(@op $name, Div, div, $div);
        avx_lanes!(@op $name, BitAnd, bitand, $and);
        avx_lanes!(@op $name, BitOr, bitor, $or);

        impl BitAndAssign for $name {
            #[inline(always)]
            fn bitand_assign(&mut self, other: Self) {
                *self = *self & other;
            }
        }

        impl BitOrAssign for $name {
            #[inline(always)]
            fn bitor_assign(&mut self, other: Self) {
                *self = *self | other;
            }
        }

        impl Neg for $name {
            type Output = Self;
            /// `0 - x`, as `wide` negates.
            #[inline(always)]
            fn neg(self) -> Self {
                Self(unsafe { $sub($zero(), self.0) })
            }
        }

        impl Not for $name {
            type Output = Self;
            #[inline(always)]
            fn not(self) -> Self {
                let ones = Self::splat(<$real>::from_bits(<$bits>::MAX));
                Self(unsafe { $xor(self.0, ones.0) })
            }
        }
    };
    (@op $name:ident, $trait:ident, $method:ident, $intrinsic:ident) => {
        impl $trait for $name {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                Self(unsafe { $intrinsic(self.0, other.0) })
            }
        }
    };
}

avx_lanes!(
    F64x4,
    __m256d,
    f64,
    u64,
    4,
    _mm256_set1_pd,
    _mm256_loadu_pd,
    _mm256_storeu_pd,
    _mm256_add_pd,
    _mm256_sub_pd,
    _mm256_mul_pd,
    _mm256_div_pd,
    _mm256_sqrt_pd,
    _mm256_and_pd,
    _mm256_andnot_pd,
    _mm256_or_pd,
    _mm256_xor_pd,
    _mm256_cmp_pd,
    _mm256_blendv_pd,
    _mm256_movemask_pd,
    _mm256_setzero_pd
);
avx_lanes!(
    F32x8,
    __m256,
    f32,
    u32,
    8,
    _mm256_set1_ps,
    _mm256_loadu_ps,
    _mm256_storeu_ps,
    _mm256_add_ps,
    _mm256_sub_ps,
    _mm256_mul_ps,
    _mm256_div_ps,
    _mm256_sqrt_ps,
    _mm256_and_ps,
    _mm256_andnot_ps,
    _mm256_or_ps,
    _mm256_xor_ps,
    _mm256_cmp_ps,
    _mm256_blendv_ps,
    _mm256_movemask_ps,
    _mm256_setzero_ps
);
