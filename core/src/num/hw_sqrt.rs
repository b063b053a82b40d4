//! The FPU's square root, `VSQRT.F32`, on Arm hard-float targets (Cortex-M4F, M7, M33 ...).
//!
//! `libm::sqrtf` is a software routine of a few dozen instructions there; the FPU computes
//! the same correctly rounded function in one. `examples/firmware/src/bin/sqrt-check.rs`
//! compares the two bit for bit under QEMU, since the host cannot run the instruction.
//!
//! This module is the only `unsafe` code in cardray: Rust has no safe way to reach the
//! instruction from `no_std` code (`f32::sqrt` lives in `std`, and `core::arch::arm` has no
//! square root intrinsic), so it is one line of inline assembly. The `sreg` register class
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
