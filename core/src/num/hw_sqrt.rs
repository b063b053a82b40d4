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
//! `core::arch::arm` has no square root intrinsic), so it is one line of inline assembly. On
//! a single-precision FPU (the Cortex-M4F) rustc offers no floating-point register class
//! (`sreg` needs `vfp2`), so the value passes through a core register and `s0`, which is
//! declared clobbered; with feature `vsqrt-f64` (a double-precision FPU) it stays in the
//! FPU's registers.
#![allow(unsafe_code)]

/// The correctly rounded square root of `x`, by the FPU.
#[cfg(not(feature = "vsqrt-f64"))]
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

/// The correctly rounded square root of `x`, by the FPU, on a CPU with a double-precision
/// FPU (feature `vsqrt-f64`, which needs one): there the compiler knows the floating-point
/// registers as an operand class (`vfp2`), so the value needs no moves through a core
/// register (Cortex-M7, minray 128², listing, `f32`: 2,422.5 to 2,339.8 instructions a
/// pixel, 248 bytes less flash).
#[cfg(feature = "vsqrt-f64")]
#[inline]
pub(crate) fn sqrtf(x: f32) -> f32 {
    let root: f32;
    // SAFETY: the assembly reads `x` and writes `root`, both in floating-point registers, and
    // sets only FPSCR's cumulative exception bits; no memory, no stack, a pure function.
    unsafe {
        core::arch::asm!(
            "vsqrt.f32 {root}, {x}",
            x = in(sreg) x,
            root = lateout(sreg) root,
            options(pure, nomem, nostack),
        );
    }
    root
}

/// The correctly rounded square root of `x`, by a double-precision FPU. The feature needs a
/// CPU with one, so the compiler knows its registers as an operand class (`vfp2`): no moves
/// through core registers (Cortex-M7, minray 128², listing, `f64`: 2,189.4 to 2,071.8
/// instructions a pixel, 184 bytes less flash).
#[cfg(feature = "vsqrt-f64")]
#[inline]
pub(crate) fn sqrt(x: f64) -> f64 {
    let root: f64;
    // SAFETY: as for `sqrtf`: the assembly reads `x` and writes `root` in floating-point
    // registers and touches no memory and no stack.
    unsafe {
        core::arch::asm!(
            "vsqrt.f64 {root}, {x}",
            x = in(dreg_low16) x,
            root = lateout(dreg_low16) root,
            options(pure, nomem, nostack),
        );
    }
    root
}
