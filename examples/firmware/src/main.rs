//! cardray as firmware: renders the baked scene under QEMU and streams a binary PPM through
//! semihosting, one row of pixel memory at a time.
//!
//! The scene is `static` data baked at build time (`build.rs`) with a `renderer()` that makes
//! the scene's renderer (`minray::Renderer` or `whitted::Renderer`), so this file does not
//! depend on which kind it is. Figures go to the semihosting stderr as `key: value` lines:
//! instructions (QEMU's `-icount shift=0`, read back from SysTick or `minstret`) and the peak
//! stack (painted at start-up, scanned at the end). QEMU exits with status 0 after the last
//! row, non-zero on any failure or panic. With the `panic-never` feature the panic handler
//! calls a function that does not exist, so the firmware links only if no panic is
//! reachable. `docs/firmware.md` says more.
#![no_std]
#![no_main]

mod board;
mod console;
#[cfg(feature = "oled")]
mod oled;
#[cfg(all(feature = "oled", not(board = "lm3s6965evb")))]
compile_error!("feature `oled` drives the LM3S6965 board's display: build for thumbv7m-none-eabi");
mod stack;

#[cfg(not(feature = "oled"))]
use cardray::ScanlineSink;
use cardray::{Real, Rgb8, render_rows};

mod scene {
    // The bake writes every constant a firmware might want; this one uses a few.
    #![allow(missing_docs, dead_code)]
    include!(concat!(env!("OUT_DIR"), "/scene.rs"));
}

use scene::{BakedReal, HEIGHT, REPORT, WIDTH};

/// The exit status for a failure the firmware detected itself.
const EXIT_FAILURE: i32 = 1;
/// The exit status after a panic.
#[cfg(not(feature = "panic-never"))]
const EXIT_PANIC: i32 = 101;

/// The whole program; `board` calls it from the runtime's entry point.
fn run() -> ! {
    // Everything below the current stack frame gets a known pattern; the end of `run`
    // looks for the deepest word that lost it.
    let painted = stack::paint();
    let clock = board::Clock::start();

    // For minray scenes the focal length was computed at build time: no f64 `tan`.
    let renderer = match scene::renderer() {
        Ok(renderer) => renderer,
        Err(_) => fail(b"the baked scene or its settings were refused"),
    };
    #[cfg(not(feature = "oled"))]
    if console::write_stdout(HEADER.0.get(..HEADER.1).unwrap_or(&[])).is_err() {
        fail(b"writing the PPM header to the semihosting stdout failed");
    }

    let started = clock.instructions();
    let mut row = [Rgb8::new(0, 0, 0); WIDTH as usize];
    #[cfg(not(feature = "oled"))]
    let mut sink = PpmRows;
    // With feature `oled`, the rows go to the board's display instead of the PPM stream.
    #[cfg(feature = "oled")]
    let mut display = oled::Ssd0323::init();
    #[cfg(feature = "oled")]
    let mut sink = cardray::output::DrawTargetSink::new(&mut display);
    let stats = match render_rows(&renderer, &mut row, &mut sink) {
        Ok(stats) => stats,
        Err(_) => fail(b"rendering or writing a row failed"),
    };
    let instructions = clock.instructions().saturating_sub(started);
    let stack_bytes = stack::peak(painted);

    let pixels = u64::from(WIDTH) * u64::from(HEIGHT);
    let mut report = console::Report::open();
    report.text("target", env!("CARDRAY_TARGET").as_bytes());
    report.text("board", env!("CARDRAY_BOARD").as_bytes());
    report.text("scene", env!("CARDRAY_SCENE_NAME").as_bytes());
    report.text("real", BakedReal::NAME.as_bytes());
    report.number("width", u64::from(WIDTH));
    report.number("height", u64::from(HEIGHT));
    for (key, value) in REPORT {
        report.text(key, value.as_bytes());
    }
    report.text("sqrt", board::sqrt_name(BakedReal::NAME).as_bytes());
    report.number("pixels", pixels);
    report.number("camera_rays", stats.samples);
    // qemu.sh divides: instructions_per_pixel (no 64-bit division in the firmware).
    report.number("instructions", instructions);
    report.number("stack_bytes", stack_bytes as u64);
    report.number("stack_region_bytes", painted.region_bytes() as u64);
    #[cfg(feature = "oled")]
    {
        report.text("oled", b"drawn");
        oled::wait()
    }
    #[cfg(not(feature = "oled"))]
    board::exit(0)
}

#[cfg(feature = "oled")]
const _: () = assert!(
    WIDTH <= oled::WIDTH && HEIGHT <= oled::HEIGHT,
    "the OLED is 128 x 64 pixels: bake the scene with CARDRAY_SIZE=128 CARDRAY_HEIGHT=64"
);

#[cfg(not(feature = "oled"))]
/// The PPM header, `P6\n{WIDTH} {HEIGHT}\n255\n`, made at compile time: the bytes and how
/// many of them are used.
const HEADER: ([u8; 32], usize) = {
    let mut bytes = [0u8; 32];
    let mut len = 0;
    let parts: [&[u8]; 3] = [b"P6\n", b" ", b"\n255\n"];
    let sides = [WIDTH, HEIGHT];
    let mut part = 0;
    while part < parts.len() {
        let mut i = 0;
        while i < parts[part].len() {
            bytes[len] = parts[part][i];
            len += 1;
            i += 1;
        }
        if part < sides.len() {
            // The side's decimal digits, most significant first.
            let side = sides[part];
            let mut power = 1;
            while power <= side / 10 {
                power *= 10;
            }
            while power > 0 {
                bytes[len] = b'0' + (side / power % 10) as u8;
                len += 1;
                power /= 10;
            }
        }
        part += 1;
    }
    (bytes, len)
};

#[cfg(not(feature = "oled"))]
/// Rows of the picture to the PPM stream, a few pixels at a time (no second row buffer),
/// each part through [`console::write_stdout`].
struct PpmRows;

#[cfg(not(feature = "oled"))]
impl ScanlineSink for PpmRows {
    type Error = ();

    // Out of line: its byte buffer is on the stack only while a row is written, not under
    // the renderer's recursion (inlined into the render loop, it sat in `run`'s frame).
    #[inline(never)]
    fn write_scanline(&mut self, _y: u32, row: &[Rgb8]) -> Result<(), ()> {
        const PIXELS: usize = 32;
        let mut bytes = [0u8; 3 * PIXELS];
        for pixels in row.chunks(PIXELS) {
            let mut used = 0;
            for (pixel, slot) in pixels.iter().zip(bytes.chunks_exact_mut(3)) {
                if let [r, g, b] = slot {
                    (*r, *g, *b) = (pixel.r, pixel.g, pixel.b);
                    used += 3;
                }
            }
            console::write_stdout(bytes.get(..used).ok_or(())?)?;
        }
        Ok(())
    }
}

/// Reports `message` on stderr and exits QEMU with failure.
fn fail(message: &[u8]) -> ! {
    console::error(b"cardray-firmware: ", message);
    board::exit(EXIT_FAILURE)
}

#[cfg(not(feature = "panic-never"))]
#[panic_handler]
fn panic(info: &core::panic::PanicInfo<'_>) -> ! {
    let mut digits = [0; console::DIGITS];
    match info.location() {
        Some(location) => console::error_parts(&[
            b"cardray-firmware: panicked at ",
            location.file().as_bytes(),
            b":",
            console::decimal(u64::from(location.line()), &mut digits),
            b"\n",
        ]),
        None => console::raw_error(b"cardray-firmware: panicked\n"),
    }
    board::exit(EXIT_PANIC)
}

#[cfg(feature = "panic-never")]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
    unsafe extern "C" {
        // Defined nowhere: if any panic survives optimisation, linking fails with this name.
        fn cardray_firmware_has_a_reachable_panic() -> !;
    }
    // SAFETY: never runs; the program links only if this call was optimised away.
    unsafe { cardray_firmware_has_a_reachable_panic() }
}
