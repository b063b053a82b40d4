//! Peak stack use, measured by painting: at start-up every word of the stack region below
//! the current frame is set to a pattern; at the end, the lowest word that no longer holds
//! it marks the deepest the stack went. Everything between that word and the top of the
//! stack counts as used (the runtime's start-up frames, `run`, the renderer's recursion and
//! the semihosting calls).
//!
//! With the OLED's registers (`oled.rs`), the firmware's only raw memory access: the stack
//! below the current frame is memory no Rust object owns, so it can only be reached through
//! pointers.

#![allow(unsafe_code)]

use core::ptr;

/// What painted words hold.
const PATTERN: u32 = 0xC0DE_CAFE;
/// Bytes left unpainted below the painting function's own frame (its own locals and any
/// spilled registers live there while it runs).
const MARGIN: usize = 256;

/// The stack region that was painted.
#[derive(Clone, Copy)]
pub(crate) struct Painted {
    /// Lowest address of the stack region (the end of `.bss`/heap).
    bottom: usize,
    /// One past the highest address (the initial stack pointer).
    top: usize,
}

impl Painted {
    /// The size of the whole stack region.
    pub(crate) fn region_bytes(self) -> usize {
        self.top - self.bottom
    }
}

/// Paints the free part of the stack and returns the region.
#[inline(never)]
pub(crate) fn paint() -> Painted {
    let (bottom, top) = crate::board::stack_region();
    let here = 0u32;
    let frame = ptr::addr_of!(here) as usize;
    let end = frame.saturating_sub(MARGIN) & !3;
    let mut word = (bottom + 3) & !3;
    while word < end {
        // SAFETY: `word` is 4-aligned and lies between the end of the program's statics and
        // MARGIN bytes below this function's frame: stack memory that no live frame uses.
        unsafe { ptr::write_volatile(word as *mut u32, PATTERN) };
        word += 4;
    }
    Painted { bottom, top }
}

/// The deepest the stack has gone since [`paint`], in bytes from its top.
#[inline(never)]
pub(crate) fn peak(painted: Painted) -> usize {
    let mut word = (painted.bottom + 3) & !3;
    while word < painted.top {
        // SAFETY: an aligned word of the stack region, read only; it is either still painted
        // or was written by some frame (this function's own frame is above the peak).
        if unsafe { ptr::read_volatile(word as *const u32) } != PATTERN {
            break;
        }
        word += 4;
    }
    painted.top - word
}
