//! What differs between the four QEMU boards: the runtime's entry point, the instruction
//! clock, the stack region and the fault handlers.
//!
//! QEMU runs with `-icount shift=0`: every guest instruction advances virtual time by exactly
//! 1 ns, and timers run on virtual time. So an in-guest timer counts instructions,
//! deterministically, run after run:
//!
//! - Cortex-M: SysTick on the core clock, which QEMU derives from virtual time with the
//!   board's clock period (below); `ticks * period_ns` is the instruction count, to within
//!   one period. Its 24-bit counter wraps; the SysTick exception counts the wraps.
//! - RISC-V `virt`: `minstret`, which QEMU reads from the icount counter: exact.

/// Exits QEMU through semihosting with `code` as its exit status.
pub(crate) fn exit(code: i32) -> ! {
    semihosting::process::exit(code)
}

/// The square root the renderer uses on this target for the number format named `real`
/// (`Real::NAME`; the same choice as `cardray-core`'s `real.rs`, `fixed.rs` and
/// `fast.rs`, with the features Cargo.toml turns on).
pub(crate) fn sqrt_name(real: &str) -> &'static str {
    if real.starts_with("fast") {
        // micromath's first guess, then three Newton steps, in the format's arithmetic.
        "fast"
    } else if real.starts_with('Q') {
        // The fixed-point formats' own correctly rounded integer square root.
        "integer"
    } else if cfg!(all(
        target_arch = "arm",
        target_abi = "eabihf",
        not(feature = "libm-sqrt")
    )) && real == "f32"
    {
        "vsqrt.f32"
    } else if cfg!(all(feature = "vsqrt-f64", not(feature = "libm-sqrt"))) && real == "f64" {
        "vsqrt.f64"
    } else if cfg!(all(
        feature = "compact",
        not(target_abi = "eabihf"),
        not(feature = "libm-sqrt")
    )) && real == "f32"
    {
        // The core's `compact` (Cargo.toml): digit by digit, the same bits as libm.
        "digits"
    } else {
        "libm"
    }
}

#[cfg(target_arch = "arm")]
mod arch {
    use core::sync::atomic::{AtomicU32, Ordering};

    use cortex_m::peripheral::syst::SystClkSource;
    use cortex_m::peripheral::{SCB, SYST};
    use cortex_m_rt::{ExceptionFrame, entry, exception};

    /// The core clock's period in ns as `NUM / DEN`, as QEMU 7.2 models each board:
    /// nRF51 (micro:bit) 16 MHz; Stellaris LM3S6965 80 ns (its 200 MHz PLL / 16, the reset
    /// value of RCC.SYSDIV); MPS2 (AN386 and AN500 alike) 25 MHz. Checked on each board with a loop of exactly
    /// 2,000,000 instructions (`subs`/`bne`, 10^6 times), which measured 2,000,000.
    #[cfg(board = "microbit")]
    const PERIOD_NS: (u64, u64) = (125, 2);
    #[cfg(board = "lm3s6965evb")]
    const PERIOD_NS: (u64, u64) = (80, 1);
    #[cfg(any(board = "mps2-an386", board = "mps2-an500"))]
    const PERIOD_NS: (u64, u64) = (40, 1);

    const RELOAD: u32 = 0x00FF_FFFF;
    /// SysTick wraps since [`Clock::start`].
    static WRAPS: AtomicU32 = AtomicU32::new(0);

    #[entry]
    fn main() -> ! {
        crate::run()
    }

    #[exception]
    fn SysTick() {
        // Only this handler writes WRAPS (thumbv6m has no atomic read-modify-write).
        WRAPS.store(
            WRAPS.load(Ordering::Relaxed).wrapping_add(1),
            Ordering::Relaxed,
        );
    }

    #[exception]
    unsafe fn HardFault(_frame: &ExceptionFrame) -> ! {
        crate::console::raw_error(b"cardray-firmware: hard fault\n");
        super::exit(102)
    }

    /// The device interrupts' part of the vector table. No device interrupt is ever
    /// enabled; 32 entries is the size of the smallest of the three boards' tables (the
    /// nRF51's), every one the default handler.
    #[unsafe(link_section = ".vector_table.interrupts")]
    #[unsafe(no_mangle)]
    static __INTERRUPTS: [unsafe extern "C" fn(); 32] = [default_interrupt; 32];

    unsafe extern "C" fn default_interrupt() {
        crate::console::raw_error(b"cardray-firmware: unexpected interrupt\n");
        super::exit(103)
    }

    #[exception]
    unsafe fn DefaultHandler(_irq: i16) {
        crate::console::raw_error(b"cardray-firmware: unexpected interrupt\n");
        super::exit(103)
    }

    /// Counts instructions with SysTick.
    pub(crate) struct Clock;

    impl Clock {
        pub(crate) fn start() -> Self {
            if let Some(p) = cortex_m::Peripherals::take() {
                let mut syst = p.SYST;
                syst.set_clock_source(SystClkSource::Core);
                syst.set_reload(RELOAD);
                syst.clear_current();
                syst.enable_interrupt();
                syst.enable_counter();
                // The cleared counter reads 0 until its first tick reloads it; from then on
                // `RELOAD - current` counts the ticks of the period.
                while SYST::get_current() == 0 {}
            }
            Self
        }

        /// Instructions since [`Clock::start`] (to within one clock period).
        ///
        /// Never inlined: both readings are then calls of this one function, which
        /// `scripts/firmware-profile.sh` finds by its symbol to cut the same window from
        /// QEMU's trace (the debug information of an inlined copy can be lost to LTO).
        #[inline(never)]
        pub(crate) fn instructions(&self) -> u64 {
            loop {
                let before = WRAPS.load(Ordering::Relaxed);
                // A wrap that happened but whose exception has not run yet.
                let pending = SCB::is_pendst_pending();
                let current = SYST::get_current();
                if WRAPS.load(Ordering::Relaxed) == before {
                    let wraps = u64::from(before) + u64::from(pending);
                    let ticks = wraps * (u64::from(RELOAD) + 1) + u64::from(RELOAD - current);
                    return ticks * PERIOD_NS.0 / PERIOD_NS.1;
                }
            }
        }
    }

    unsafe extern "C" {
        /// cortex-m-rt's symbols: the end of the statics (the stack's lowest address) and
        /// the initial stack pointer.
        static _stack_end: u32;
        static _stack_start: u32;
    }

    pub(crate) fn stack_region() -> (usize, usize) {
        (
            (&raw const _stack_end) as usize,
            (&raw const _stack_start) as usize,
        )
    }
}

#[cfg(target_arch = "riscv32")]
mod arch {
    #[riscv_rt::entry]
    fn main() -> ! {
        crate::run()
    }

    /// riscv-rt sends unhandled exceptions and interrupts to `abort`, which by default
    /// loops forever; a run must never hang, so this one exits QEMU with failure.
    #[unsafe(no_mangle)]
    extern "C" fn abort() -> ! {
        crate::console::raw_error(b"cardray-firmware: unhandled trap\n");
        super::exit(102)
    }

    /// Counts instructions with `minstret`.
    pub(crate) struct Clock;

    impl Clock {
        pub(crate) fn start() -> Self {
            Self
        }

        /// Instructions retired so far (minus nothing: callers take differences).
        pub(crate) fn instructions(&self) -> u64 {
            riscv::register::minstret::read64()
        }
    }

    unsafe extern "C" {
        /// riscv-rt's symbols: the lowest address of the stack region and the initial
        /// stack pointer.
        static __estack: u32;
        static _stack_start: u32;
    }

    pub(crate) fn stack_region() -> (usize, usize) {
        (
            (&raw const __estack) as usize,
            (&raw const _stack_start) as usize,
        )
    }
}

pub(crate) use arch::{Clock, stack_region};
