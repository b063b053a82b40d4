//! Checks, on the target itself, that the renderer's `f32` square root (`<f32 as Real>::sqrt`:
//! the FPU's `VSQRT.F32` on the Cortex-M4F, libm elsewhere) equals `libm::sqrtf` bit for bit.
//!
//! Inputs: zeros, infinities, NaN, the extreme subnormals and normals; for both signs and
//! every exponent (subnormals included), 512 mantissas (0, 1, the largest, the middle and
//! 508 pseudo-random ones); and every `f32` in `[1, 4)`, two binades, 2^24 values, which is
//! every mantissa under both exponent parities. NaN results must both be NaN (the payload
//! is not part of any picture: the renderer never takes the root of a negative number).
//! Prints `key: value` lines and exits QEMU with 0 when all agree.
#![no_std]
#![no_main]

// The renderer's board support and console, of which this check uses a part.
#[path = "../board.rs"]
#[allow(dead_code, unused_imports)]
mod board;
#[path = "../console.rs"]
#[allow(dead_code)]
mod console;

use cardray::Real;

/// Mismatches reported one by one before only counting.
const SHOWN: u64 = 8;

struct Check {
    checked: u64,
    mismatches: u64,
}

impl Check {
    fn one(&mut self, x: f32) {
        let ours = <f32 as Real>::sqrt(core::hint::black_box(x));
        let reference = libm::sqrtf(x);
        self.checked += 1;
        if ours.to_bits() == reference.to_bits() || (ours.is_nan() && reference.is_nan()) {
            return;
        }
        self.mismatches += 1;
        if self.mismatches <= SHOWN {
            let mut digits = [[0; console::DIGITS]; 3];
            let [input, ours_digits, libm_digits] = &mut digits;
            console::error_parts(&[
                b"mismatch: input bits ",
                console::decimal(u64::from(x.to_bits()), input),
                b" ours ",
                console::decimal(u64::from(ours.to_bits()), ours_digits),
                b" libm ",
                console::decimal(u64::from(reference.to_bits()), libm_digits),
                b"\n",
            ]);
        }
    }
}

fn run() -> ! {
    let mut check = Check {
        checked: 0,
        mismatches: 0,
    };
    for bits in [
        0x0000_0000, // +0
        0x8000_0000, // -0
        0x7f80_0000, // +inf
        0xff80_0000, // -inf
        0x7fc0_0000, // NaN
        0x0000_0001, // smallest subnormal
        0x007f_ffff, // largest subnormal
        0x0080_0000, // smallest normal
        0x7f7f_ffff, // largest normal
        0x3f80_0000, // 1
    ] {
        check.one(f32::from_bits(bits));
    }
    let mut state = 0x2545_f491_u32; // xorshift32
    for sign in [0u32, 1] {
        for exponent in 0..=255u32 {
            for i in 0..512u32 {
                state ^= state << 13;
                state ^= state >> 17;
                state ^= state << 5;
                let mantissa = match i {
                    0 => 0,
                    1 => 1,
                    2 => 0x007f_ffff,
                    3 => 0x0040_0000,
                    _ => state & 0x007f_ffff,
                };
                check.one(f32::from_bits(sign << 31 | exponent << 23 | mantissa));
            }
        }
    }
    for bits in 0x3f80_0000u32..0x4080_0000 {
        check.one(f32::from_bits(bits));
    }

    let mut report = console::Report::open();
    report.text("target", env!("CARDRAY_TARGET").as_bytes());
    report.text("sqrt", board::sqrt_name("f32").as_bytes());
    report.number("inputs", check.checked);
    report.number("mismatches", check.mismatches);
    report.text(
        "sqrt_matches_libm",
        if check.mismatches == 0 { b"yes" } else { b"no" },
    );
    board::exit(if check.mismatches == 0 { 0 } else { 1 })
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
    console::raw_error(b"sqrt-check: panicked\n");
    board::exit(101)
}
