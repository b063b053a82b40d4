//! The FPU's square root, `VSQRT.F32`, on Arm hard-float targets (Cortex-M4F, M7, M33 ...),
//! and `VSQRT.F64` on those with a double-precision FPU (the Cortex-M7's FPv5-D16; feature
//! `vsqrt-f64`, which needs `-C target-cpu=cortex-m7` or another CPU with double precision:
//! elsewhere the assembler refuses the instruction).
//!
//! `libm::sqrtf` is a software routine of a few dozen instructions there; the FPU computes
//! the same correctly rounded function in one. `examples/firmware/src/bin/sqrt-check.rs`
//! compares the two bit for bit under QEMU, since the host cannot run the instruction.
//!
//! This module and `simd::avx` are the only `unsafe` code in cardray. Rust has no safe way
//! to reach the instruction from `no_std` code (`f32::sqrt` lives in `std`, and
//! `core::arch::arm` has no square root intrinsic), so it is one line of inline assembly. The `sreg` register class
//! is not available for this target in rustc, so the value passes through a core register
//! and `s0`, which is declared clobbered.
#![allow(unsafe_code)]

/// The correctly rounded square root of `x`, by the FPU.
#[inline]
pub(crate) fn sqrtf(x: f32) -> f32 {
    let root: f32;
    // SAFETY: the assembly reads `x`, writes `root` and the declared scratch register `s0`,
    // and sets only FPSCR's cumulative exception bits. It touches no memory and no stack,
    // and its result depends only on its input (`pure`).
    unsafe {
        core::arch::asm!(
            "vmov s0, {x}",
            "vsqrt.f32 s0, s0",
            "vmov {root}, s0",
            x = in(reg) x,
            root = lateout(reg) root,
            out("s0") _,
            options(pure, nomem, nostack),
        );
    }
    root
}

/// The correctly rounded square root of `x`, by a double-precision FPU.
#[cfg(feature = "vsqrt-f64")]
#[inline]
pub(crate) fn sqrt(x: f64) -> f64 {
    let bits = x.to_bits();
    let (low, high): (u32, u32);
    // SAFETY: as for `sqrtf`, with the scratch register `d0`: the assembly reads the two
    // halves of `x`, writes the two halves of the root and touches no memory and no stack.
    unsafe {
        core::arch::asm!(
            "vmov d0, {lo}, {hi}",
            "vsqrt.f64 d0, d0",
            "vmov {low}, {high}, d0",
            lo = in(reg) bits as u32,
            hi = in(reg) (bits >> 32) as u32,
            low = lateout(reg) low,
            high = lateout(reg) high,
            out("d0") _,
            options(pure, nomem, nostack),
        );
    }
    f64::from_bits(u64::from(high) << 32 | u64::from(low))
}
