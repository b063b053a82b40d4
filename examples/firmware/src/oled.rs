//! The LM3S6965 evaluation board's OLED (feature `oled`, `thumbv7m-none-eabi` on QEMU's
//! `lm3s6965evb`): a 128 x 64 panel with 16 grey levels behind an SSD0323 controller, wired
//! to the SSI0 port (an ARM PL022) with GPIO C7 as its data/command line. No maintained
//! crate drives the SSD0323, so this file does, as an embedded-graphics `DrawTarget`:
//! [`cardray::output::DrawTargetSink`] draws each rendered row into it.
//!
//! The controller holds two pixels a byte, the left one in the high nibble (as QEMU's
//! `hw/display/ssd0323.c` shows them), and its memory cannot be read back over SSI, so the
//! driver keeps no frame buffer: [`Ssd0323::fill_contiguous`] with an even `x` and width
//! (every row the renderer hands over) writes exactly the pixels it is given. A pixel drawn
//! on its own (`draw_iter`) is written with the other pixel of its byte black.
//!
//! The registers are reached through raw pointers: with `stack.rs`, the firmware's only
//! raw memory access.

#![allow(unsafe_code)]

use core::convert::Infallible;
use core::ptr;

use cardray::Rgb8;
use cardray::output::{Dither, FromRgb8};
use embedded_graphics_core::Pixel;
use embedded_graphics_core::draw_target::DrawTarget;
use embedded_graphics_core::geometry::{Dimensions, OriginDimensions, Size};
use embedded_graphics_core::pixelcolor::raw::RawU4;
use embedded_graphics_core::pixelcolor::{PixelColor, Rgb888};
use embedded_graphics_core::primitives::{PointsIter, Rectangle};

/// The panel's size in pixels.
pub(crate) const WIDTH: u32 = 128;
pub(crate) const HEIGHT: u32 = 64;

/// System control: the run-mode clock gates of the peripherals (RCGC1: SSI0 is bit 4;
/// RCGC2: GPIO port C is bit 2).
const RCGC1: usize = 0x400F_E104;
const RCGC2: usize = 0x400F_E108;
/// GPIO port C: direction, digital enable, and the data register through the address mask
/// of pin 7 (a write to `base + (mask << 2)` changes only the masked pins).
const GPIOC_DIR: usize = 0x4000_6400;
const GPIOC_DEN: usize = 0x4000_651C;
const GPIOC_PIN7: usize = 0x4000_6000 + (0x80 << 2);
/// SSI0 (PL022): control 0 and 1, data, status and clock prescaler.
const SSI_CR0: usize = 0x4000_8000;
const SSI_CR1: usize = 0x4000_8004;
const SSI_DR: usize = 0x4000_8008;
const SSI_SR: usize = 0x4000_800C;
const SSI_CPSR: usize = 0x4000_8010;
/// SSI status bits: transmit FIFO not full, receive FIFO not empty, busy.
const SR_TNF: u32 = 1 << 1;
const SR_RNE: u32 = 1 << 2;
const SR_BSY: u32 = 1 << 4;

fn write(address: usize, value: u32) {
    // SAFETY: `address` is one of the memory-mapped registers above, which exist on the
    // LM3S6965 (and QEMU's lm3s6965evb) and take 32-bit writes.
    unsafe { ptr::write_volatile(address as *mut u32, value) }
}

fn read(address: usize) -> u32 {
    // SAFETY: as in `write`; reading these registers has no effect beyond the SSI receive
    // FIFO's pop, which is what `send` wants.
    unsafe { ptr::read_volatile(address as *const u32) }
}

/// A grey level 0 (black) to 15 (white), the panel's pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Grey4(u8);

impl Grey4 {
    /// `level` (0 to 15; higher values are white).
    pub(crate) const fn new(level: u8) -> Self {
        Self(if level > 15 { 15 } else { level })
    }

    /// The level, 0 to 15.
    pub(crate) const fn level(self) -> u8 {
        self.0
    }
}

impl PixelColor for Grey4 {
    type Raw = RawU4;
}

impl FromRgb8 for Grey4 {
    /// The luma of ITU-R BT.601 in integers, `(77 r + 150 g + 29 b + 128) / 256` (the weights
    /// sum to 256, so white stays 255), rounded to the nearest of the 16 levels:
    /// `(2 * 15 * luma + 255) / 510`. Undithered: the same picture gives the same levels as
    /// `oled.sh`'s check computes them from the host's render.
    fn from_rgb8(pixel: Rgb8, _x: u32, _y: u32, _dither: Dither) -> Self {
        let luma =
            (77 * u32::from(pixel.r) + 150 * u32::from(pixel.g) + 29 * u32::from(pixel.b) + 128)
                >> 8;
        Self::new(((2 * 15 * luma + 255) / 510) as u8)
    }
}

impl From<Grey4> for Rgb888 {
    fn from(grey: Grey4) -> Self {
        let v = grey.0 * 17;
        Rgb888::new(v, v, v)
    }
}

/// The SSD0323 on SSI0, set up for horizontal addressing over the whole panel.
pub(crate) struct Ssd0323 {
    _private: (),
}

impl Ssd0323 {
    /// Turns on the clocks of SSI0 and GPIO port C, makes C7 an output, sets up SSI0 as an
    /// SPI master sending 8-bit frames, and sends the controller's set-up commands.
    pub(crate) fn init() -> Self {
        write(RCGC1, read(RCGC1) | 1 << 4);
        write(RCGC2, read(RCGC2) | 1 << 2);
        write(GPIOC_DIR, read(GPIOC_DIR) | 0x80);
        write(GPIOC_DEN, read(GPIOC_DEN) | 0x80);
        write(SSI_CR1, 0); // disabled while it is set up; master
        write(SSI_CPSR, 2); // the smallest prescaler (even, at least 2)
        write(SSI_CR0, 7); // SPI frames of 8 bits, clock polarity and phase 0
        write(SSI_CR1, 1 << 1); // enabled
        let display = Self { _private: () };
        display.commands(&[
            0xAE, // display off while it is set up
            0xA0, 0x50, // re-map: horizontal address increment, COM split and swap
            0xA1, 0x00, // display start line 0
            0xA2, 0x00, // display offset 0
            0xA4, // normal display
            0xA8, 0x3F, // multiplex ratio: 64 rows
            0x81, 0x33, // contrast
            0x15, 0x00, 0x3F, // columns (two pixels each) 0 to 63
            0x75, 0x00, 0x3F, // rows 0 to 63
            0xAF, // display on
        ]);
        display
    }

    /// Sends `bytes` as commands (C7 low).
    fn commands(&self, bytes: &[u8]) {
        self.send(false, bytes);
    }

    /// Sends `bytes` with C7 high (`data`: display memory) or low (commands). The line
    /// changes only when the previous bytes have left: the SSI is idle.
    fn send(&self, data: bool, bytes: &[u8]) {
        while read(SSI_SR) & SR_BSY != 0 {
            drain();
        }
        write(GPIOC_PIN7, if data { 0x80 } else { 0 });
        for &byte in bytes {
            while read(SSI_SR) & SR_TNF == 0 {
                drain();
            }
            write(SSI_DR, u32::from(byte));
            // Every frame sent brings one received; a full receive FIFO stalls the port.
            drain();
        }
        while read(SSI_SR) & SR_BSY != 0 {
            drain();
        }
        drain();
    }

    /// Sets the window that the next data bytes fill: columns `x0 / 2` to `x1 / 2` (two
    /// pixels each), rows `y0` to `y1`.
    fn window(&self, x0: u32, y0: u32, x1: u32, y1: u32) {
        self.commands(&[
            0x15,
            (x0 / 2) as u8,
            (x1 / 2) as u8,
            0x75,
            y0 as u8,
            y1 as u8,
        ]);
    }
}

/// Empties the SSI receive FIFO (the OLED sends nothing back; the frames are discarded).
fn drain() {
    while read(SSI_SR) & SR_RNE != 0 {
        let _ = read(SSI_DR);
    }
}

impl OriginDimensions for Ssd0323 {
    fn size(&self) -> Size {
        Size::new(WIDTH, HEIGHT)
    }
}

impl DrawTarget for Ssd0323 {
    type Color = Grey4;
    type Error = Infallible;

    fn draw_iter<I>(&mut self, pixels: I) -> Result<(), Infallible>
    where
        I: IntoIterator<Item = Pixel<Grey4>>,
    {
        for Pixel(point, colour) in pixels {
            let (Ok(x), Ok(y)) = (u32::try_from(point.x), u32::try_from(point.y)) else {
                continue;
            };
            if x >= WIDTH || y >= HEIGHT {
                continue;
            }
            let byte = if x.is_multiple_of(2) {
                colour.level() << 4
            } else {
                colour.level()
            };
            self.window(x, y, x, y);
            self.send(true, &[byte]);
        }
        Ok(())
    }

    fn fill_contiguous<I>(&mut self, area: &Rectangle, colours: I) -> Result<(), Infallible>
    where
        I: IntoIterator<Item = Grey4>,
    {
        let inside = area.intersection(&self.bounding_box());
        let whole_bytes = area.top_left.x % 2 == 0 && area.size.width.is_multiple_of(2);
        if inside != *area || !whole_bytes || area.size.width == 0 || area.size.height == 0 {
            // Off the panel or not whole bytes: pixel by pixel.
            return self.draw_iter(
                area.points()
                    .zip(colours)
                    .map(|(point, colour)| Pixel(point, colour)),
            );
        }
        let (x0, y0) = (area.top_left.x as u32, area.top_left.y as u32);
        let (x1, y1) = (x0 + area.size.width - 1, y0 + area.size.height - 1);
        self.window(x0, y0, x1, y1);
        // Pairs of pixels into bytes, sent a few at a time.
        let mut bytes = [0u8; 16];
        let mut used = 0;
        let mut high = None;
        for colour in colours {
            match high.take() {
                None => high = Some(colour.level()),
                Some(left) => {
                    if let Some(slot) = bytes.get_mut(used) {
                        *slot = left << 4 | colour.level();
                        used += 1;
                    }
                    if used == bytes.len() {
                        self.send(true, &bytes);
                        used = 0;
                    }
                }
            }
        }
        self.send(true, bytes.get(..used).unwrap_or(&[]));
        Ok(())
    }
}

/// After the picture: waits for the capture (`oled.sh` takes QEMU's screendump through its
/// monitor, then quits QEMU).
pub(crate) fn wait() -> ! {
    loop {
        cortex_m::asm::wfi();
    }
}
