//! The number formats and maths a scene is computed in, chosen at run time.
//!
//! `--real f64|f32|q32.32|q16.16` names a [`Format`] and `--math exact|fast` a [`Maths`];
//! [`with_format`] calls a job generic over the number type with the type the two stand for
//! (`Fast<Q16_16>` for Q16.16 with fast maths). Render, bake, chart and analyze all choose
//! their type here, so this is the one host module that names the core's number types.
//! [`HostReal`] also says how `cardray bake` writes each type's numbers as Rust source.

use std::fmt;

use cardray::{Fast, Q16_16, Q32_32, Real, num};
#[cfg(feature = "cli")]
use clap::ValueEnum;
#[cfg(feature = "cli")]
use clap::builder::PossibleValue;

/// A number format (`--real`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Format {
    /// IEEE double: the original program's format, byte-identical to the C.
    F64,
    /// IEEE single: microcontrollers with a single-precision FPU (the default of a bake).
    #[default]
    F32,
    /// [`cardray::Q32_32`]: 64-bit fixed point, 32 fraction bits.
    Q32_32,
    /// [`cardray::Q16_16`]: 32-bit fixed point, 16 fraction bits, for FPU-less parts.
    Q16_16,
}

impl Format {
    /// Every format, cheapest first on an FPU-less part (the order `cardray analyze` tries).
    pub const ALL: [Self; 4] = [Self::Q16_16, Self::Q32_32, Self::F32, Self::F64];

    /// Every format in the order the command line lists them.
    pub const LISTED: [Self; 4] = [Self::F64, Self::F32, Self::Q32_32, Self::Q16_16];

    /// The core's name of the format (`Real::NAME`: `f64`, `Q16.16`).
    pub const fn name(self) -> &'static str {
        match self {
            Self::F64 => "f64",
            Self::F32 => "f32",
            Self::Q32_32 => "Q32.32",
            Self::Q16_16 => "Q16.16",
        }
    }

    /// The command line's name (`--real f64|f32|q32.32|q16.16`).
    pub const fn arg(self) -> &'static str {
        match self {
            Self::F64 => "f64",
            Self::F32 => "f32",
            Self::Q32_32 => "q32.32",
            Self::Q16_16 => "q16.16",
        }
    }

    /// A short name for chart labels (`Q16`).
    pub const fn short(self) -> &'static str {
        match self {
            Self::F64 => "f64",
            Self::F32 => "f32",
            Self::Q32_32 => "Q32",
            Self::Q16_16 => "Q16",
        }
    }
}

impl Format {
    /// The largest magnitude the format holds (for messages): `f64::MAX`, `f32::MAX`, and
    /// just under 2^31 and 2^15 for the fixed-point formats (whose raw integer's largest
    /// value is their infinity).
    pub fn largest(self) -> f64 {
        match self {
            Self::F64 => f64::MAX,
            Self::F32 => f64::from(f32::MAX),
            Self::Q32_32 => Q32_32::from_bits(i64::MAX - 1).to_f64(),
            Self::Q16_16 => Q16_16::from_bits(i32::MAX - 1).to_f64(),
        }
    }

    /// Whether `value` is a finite number the format holds (rather than rounding it to
    /// infinity).
    pub fn holds(self, value: f64) -> bool {
        struct Holds(f64);
        impl InFormat for Holds {
            type Output = bool;
            fn call<R: HostReal>(self) -> bool {
                R::from_f64(self.0).is_finite()
            }
        }
        value.is_finite() && with_format(self, Maths::Exact, Holds(value))
    }
}

/// Why the file's finite number `value` became infinite in a render: the formats that do
/// not hold it, with their ranges (`1e39 does not fit f32 (+-3.4e38), Q32.32 (+-2.1e9) or
/// Q16.16 (+-32768)`), or `None` if every format holds it. A format's error about a
/// non-finite number the file wrote as finite comes from one of these.
pub fn misfit(value: f64) -> Option<String> {
    let out: Vec<String> = Format::LISTED
        .into_iter()
        .filter(|f| value.is_finite() && !f.holds(value))
        .map(|f| format!("{} (±{})", f.name(), short_number(f.largest())))
        .collect();
    let list = match out.as_slice() {
        [] => return None,
        [one] => one.clone(),
        [rest @ .., last] => format!("{} or {last}", rest.join(", ")),
    };
    Some(format!("{} does not fit {list}", short_number(value)))
}

/// A number for a message, short at every magnitude: up to four significant digits from
/// 0.001 to 10^6 (`181`, `356.3`, `0.01562`), otherwise in scientific form (`1e308`,
/// `3.4e38`, `2.1e-9`), never the 309 digits of `{:.0}`.
pub fn short_number(value: f64) -> String {
    let magnitude = value.abs();
    if value == 0.0 || !value.is_finite() {
        return format!("{value}");
    }
    if (1e-3..1e6).contains(&magnitude) {
        // Four significant digits: decimals for what the integer part leaves.
        let digits = magnitude.log10().floor() as i32 + 1;
        let decimals = (4 - digits).max(0) as usize;
        let text = format!("{value:.decimals$}");
        let text = if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            text
        };
        return text;
    }
    let text = format!("{value:.1e}");
    text.replace(".0e", "e")
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(feature = "cli")]
impl ValueEnum for Format {
    fn value_variants<'a>() -> &'a [Self] {
        &Self::LISTED
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        let value = PossibleValue::new(self.arg());
        Some(match self {
            Self::F64 | Self::F32 => value,
            Self::Q32_32 => value.help("Fixed point, 32 integer and 32 fraction bits (`i64`)"),
            Self::Q16_16 => value
                .help("Fixed point, 16 integer and 16 fraction bits (`i32`): for FPU-less parts"),
        })
    }
}

/// Parses the command line's names, in any case (`CARDRAY_REAL` of the firmware's build).
impl std::str::FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::LISTED
            .into_iter()
            .find(|r| r.arg().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                format!("unknown number format `{s}`: known are f32, f64, q16.16 and q32.32")
            })
    }
}

/// Square roots and trigonometry (`--math`): libm's correctly rounded ones, or micromath's
/// approximations refined by Newton steps ([`cardray::Fast`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Maths {
    /// The format's own correctly rounded functions.
    #[default]
    Exact,
    /// [`cardray::Fast`] with its default three Newton steps (firmware needs the core's
    /// `fast-math` feature).
    Fast,
}

impl Maths {
    /// Both, exact first.
    pub const ALL: [Self; 2] = [Self::Exact, Self::Fast];

    /// `exact` or `fast`, as the command line spells it.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Exact => "exact",
            Self::Fast => "fast",
        }
    }
}

#[cfg(feature = "cli")]
impl ValueEnum for Maths {
    fn value_variants<'a>() -> &'a [Self] {
        &Self::ALL
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        Some(PossibleValue::new(self.name()))
    }
}

/// Parses `exact` or `fast` (`CARDRAY_MATH` of the firmware's build).
impl std::str::FromStr for Maths {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| format!("unknown maths `{s}`: known are exact and fast"))
    }
}

/// `f64`, `Q16.16, fast maths`: a format and maths in a render's summary line.
pub fn describe(format: Format, maths: Maths) -> String {
    match maths {
        Maths::Exact => format.name().to_owned(),
        Maths::Fast => format!("{}, fast maths", format.name()),
    }
}

/// The core's name of the type `format` and `maths` stand for (`fast Q16.16`): what the
/// firmware reports as its `real`.
pub fn real_name(format: Format, maths: Maths) -> &'static str {
    struct NameOf;
    impl InFormat for NameOf {
        type Output = &'static str;
        fn call<R: HostReal>(self) -> &'static str {
            R::NAME
        }
    }
    with_format(format, maths, NameOf)
}

/// Something to do in a number format chosen at run time: [`with_format`] calls
/// [`InFormat::call`] with the matching type.
pub trait InFormat {
    /// What the call returns.
    type Output;
    /// Does it in `R`.
    fn call<R: HostReal>(self) -> Self::Output;
}

/// Calls `job` with the Rust type of `format` and `maths`.
pub fn with_format<J: InFormat>(format: Format, maths: Maths, job: J) -> J::Output {
    match (format, maths) {
        (Format::F64, Maths::Exact) => job.call::<f64>(),
        (Format::F32, Maths::Exact) => job.call::<f32>(),
        (Format::Q32_32, Maths::Exact) => job.call::<Q32_32>(),
        (Format::Q16_16, Maths::Exact) => job.call::<Q16_16>(),
        (Format::F64, Maths::Fast) => job.call::<Fast<f64>>(),
        (Format::F32, Maths::Fast) => job.call::<Fast<f32>>(),
        (Format::Q32_32, Maths::Fast) => job.call::<Fast<Q32_32>>(),
        (Format::Q16_16, Maths::Fast) => job.call::<Fast<Q16_16>>(),
    }
}

/// A number type the host computes in: shared between render threads, and written by
/// `cardray bake` as constant expressions that read back as exactly the same value.
pub trait HostReal: Real + Sync {
    /// The Rust type, as a generated file names it (`f32`, `cardray::Q16_16`,
    /// `cardray::Fast<f32>`).
    fn rust_type() -> String;
    /// A constant expression that is exactly this value in [`HostReal::rust_type`].
    fn literal(self) -> String;
}

impl HostReal for f32 {
    fn rust_type() -> String {
        "f32".to_owned()
    }
    fn literal(self) -> String {
        float_literal(self, self.is_nan(), self.is_infinite(), "f32")
    }
}

impl HostReal for f64 {
    fn rust_type() -> String {
        "f64".to_owned()
    }
    fn literal(self) -> String {
        float_literal(self, self.is_nan(), self.is_infinite(), "f64")
    }
}

/// `{:?}` prints the shortest decimal that round-trips, always with a `.` or an exponent
/// (`1.0`, `0.05`, `1e30`), so it is a float literal, never an integer one; the
/// non-finite values (which validated scenes do not hold) get their constants' names.
fn float_literal<F: fmt::Debug + PartialOrd + Default>(
    value: F,
    nan: bool,
    infinite: bool,
    ty: &str,
) -> String {
    if nan {
        format!("{ty}::NAN")
    } else if infinite && value > F::default() {
        format!("{ty}::INFINITY")
    } else if infinite {
        format!("{ty}::NEG_INFINITY")
    } else {
        format!("{value:?}")
    }
}

/// Fixed point is written as its raw integer, which is exact.
impl HostReal for Q16_16 {
    fn rust_type() -> String {
        "cardray::Q16_16".to_owned()
    }
    fn literal(self) -> String {
        format!("cardray::Q16_16::from_bits({})", self.to_bits())
    }
}

impl HostReal for Q32_32 {
    fn rust_type() -> String {
        "cardray::Q32_32".to_owned()
    }
    fn literal(self) -> String {
        format!("cardray::Q32_32::from_bits({})", self.to_bits())
    }
}

impl<T: HostReal + num::FastMath> HostReal for Fast<T> {
    fn rust_type() -> String {
        format!("cardray::Fast<{}>", T::rust_type())
    }
    fn literal(self) -> String {
        format!("cardray::Fast({})", self.0.literal())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_and_name_the_core_types() {
        assert_eq!("f32".parse(), Ok(Format::F32));
        assert_eq!("f64".parse(), Ok(Format::F64));
        assert!("f16".parse::<Format>().is_err());
        assert_eq!("q16.16".parse(), Ok(Format::Q16_16));
        assert_eq!("Q32.32".parse(), Ok(Format::Q32_32));
        assert_eq!("fast".parse(), Ok(Maths::Fast));
        assert!("quick".parse::<Maths>().is_err());
        assert_eq!(Format::default().arg(), "f32");
        for format in Format::ALL {
            assert_eq!(real_name(format, Maths::Exact), format.name());
            assert_eq!(
                real_name(format, Maths::Fast),
                format!("fast {}", format.name())
            );
        }
        assert_eq!(describe(Format::Q16_16, Maths::Fast), "Q16.16, fast maths");
    }

    #[test]
    fn ranges_and_misfits_name_the_formats() {
        assert_eq!(Format::F64.largest(), f64::MAX);
        assert_eq!(Format::F32.largest(), f64::from(f32::MAX));
        assert_eq!(Format::Q16_16.largest(), (i32::MAX - 1) as f64 / 65536.0);
        assert_eq!(Format::Q32_32.largest(), 2147483648.0); // 2^31 - 2^-31, rounded
        assert!(Format::Q32_32.holds(2147483647.0) && !Format::Q32_32.holds(2147483648.0));
        assert!(Format::Q16_16.holds(-32767.5) && !Format::Q16_16.holds(40000.0));
        assert_eq!(misfit(25.0), None);
        assert_eq!(misfit(f64::INFINITY), None);
        assert_eq!(
            misfit(1e39).unwrap(),
            "1e39 does not fit f32 (±3.4e38), Q32.32 (±2.1e9) or Q16.16 (±32768)"
        );
        assert_eq!(
            misfit(-40000.0).unwrap(),
            "-40000 does not fit Q16.16 (±32768)"
        );
        assert_eq!(
            misfit(3e9).unwrap(),
            "3e9 does not fit Q32.32 (±2.1e9) or Q16.16 (±32768)"
        );
    }

    #[test]
    fn short_numbers_stay_short() {
        assert_eq!(short_number(1e308), "1e308");
        assert_eq!(short_number(181.019), "181");
        assert_eq!(short_number(356.3), "356.3");
        assert_eq!(short_number(1.0 / 64.0), "0.01562");
        assert_eq!(short_number(2.5e-9), "2.5e-9");
        assert_eq!(short_number(123456.0), "123456");
        assert_eq!(short_number(1234567.0), "1.2e6");
        assert_eq!(short_number(0.0), "0");
        assert_eq!(short_number(-7.0), "-7");
        assert_eq!(short_number(f64::INFINITY), "inf");
        assert!(short_number(f64::MAX).len() <= 8);
    }

    #[test]
    fn literals_are_exact() {
        assert_eq!(0.1_f32.literal(), "0.1");
        assert_eq!(f64::NEG_INFINITY.literal(), "f64::NEG_INFINITY");
        assert_eq!(
            Q16_16::from_f64(6.0).literal(),
            "cardray::Q16_16::from_bits(393216)"
        );
        assert_eq!(
            Fast(Q16_16::from_f64(-0.5)).literal(),
            "cardray::Fast(cardray::Q16_16::from_bits(-32768))"
        );
        assert_eq!(<Fast<f32>>::rust_type(), "cardray::Fast<f32>");
    }
}
