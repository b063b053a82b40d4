//! The functions the page's worker calls (`examples/web/worker.js`): plain `extern "C"`
//! exports over one state per instance, strings and pixels passed through two byte buffers
//! in the module's memory.
//!
//! The protocol: the worker asks for an input buffer of `n` bytes ([`cardray_input`]),
//! writes UTF-8 into it at the pointer returned, and calls a function; every function
//! leaves its result (RGBA rows, a message or a ray tree) in the output buffer, read at
//! [`cardray_output`] for [`cardray_output_len`] bytes, and returns a status: 0 done, 1
//! refused (the output is then the command's message). A pointer stays valid until the next
//! call, which may grow the memory. Number formats are numbered as `--real` lists them
//! (0 f64, 1 f32, 2 Q32.32, 3 Q16.16), constant sets 0 the scene's (else listing), 1 card,
//! 2 listing.

// `no_mangle` is an unsafe attribute: an exported name could clash with another symbol. The
// names below all start with `cardray_`, and nothing here dereferences a pointer: the
// buffers are `Vec`s this module owns, and the page writes and reads them from outside.
#![allow(unsafe_code)]

use std::cell::RefCell;

use cardray::minray;
use cardray_host::formats::Format;

use crate::{Choice, Scene, VariantChoice};

/// Status: the call did what it was asked.
const DONE: u32 = 0;
/// Status: refused; the output buffer holds the message.
const REFUSED: u32 = 1;

/// One instance's state.
#[derive(Debug, Default)]
struct State {
    input: Vec<u8>,
    output: Vec<u8>,
    scene: Option<Scene>,
    difference: crate::RowsDifference,
}

thread_local! {
    static STATE: RefCell<State> = RefCell::default();
}

/// The input buffer, `len` bytes long (zeroed), for the page to write into.
#[unsafe(no_mangle)]
pub extern "C" fn cardray_input(len: usize) -> *mut u8 {
    STATE.with_borrow_mut(|s| {
        s.input.clear();
        s.input.resize(len, 0);
        s.input.as_mut_ptr()
    })
}

/// The output buffer's first byte.
#[unsafe(no_mangle)]
pub extern "C" fn cardray_output() -> *const u8 {
    STATE.with_borrow(|s| s.output.as_ptr())
}

/// The output buffer's length in bytes.
#[unsafe(no_mangle)]
pub extern "C" fn cardray_output_len() -> usize {
    STATE.with_borrow(|s| s.output.len())
}

/// Reads the scene in the input buffer: its first `name_len` bytes are the file's name
/// (`minray.h`), the rest its text. Refused: the command's message, and no scene.
#[unsafe(no_mangle)]
pub extern "C" fn cardray_load(name_len: usize) -> u32 {
    STATE.with_borrow_mut(|s| {
        s.output.clear();
        s.scene = None;
        let input = std::mem::take(&mut s.input);
        let (name, text) = input.split_at(name_len.min(input.len()));
        let parsed = match (std::str::from_utf8(name), std::str::from_utf8(text)) {
            (Ok(name), Ok(text)) => Scene::parse(name, text),
            _ => Err("cardray: the scene is not UTF-8 text".to_owned()),
        };
        match parsed {
            Ok(scene) => {
                s.scene = Some(scene);
                DONE
            }
            Err(message) => refuse(s, message),
        }
    })
}

/// The loaded scene's picture width (0 without a scene).
#[unsafe(no_mangle)]
pub extern "C" fn cardray_width() -> u32 {
    STATE.with_borrow(|s| s.scene.as_ref().map_or(0, Scene::width))
}

/// The loaded scene's picture height (0 without a scene).
#[unsafe(no_mangle)]
pub extern "C" fn cardray_height() -> u32 {
    STATE.with_borrow(|s| s.scene.as_ref().map_or(0, Scene::height))
}

/// Renders `count` rows from row `first` in `format` and constant set `variant` into the
/// output buffer, as RGBA.
#[unsafe(no_mangle)]
pub extern "C" fn cardray_render(first: u32, count: u32, format: u32, variant: u32) -> u32 {
    STATE.with_borrow_mut(|s| {
        let result = choice(format, variant).and_then(|choice| {
            let scene = s.scene.as_ref().ok_or_else(no_scene)?;
            let mut rgba = Vec::new();
            scene.render_rows(choice, rows(first, count), &mut rgba)?;
            Ok(rgba)
        });
        finish(s, result)
    })
}

/// The difference view of `count` rows from row `first` (as [`cardray_render`]) against
/// f64, as RGBA; [`cardray_difference_pixels`] and [`cardray_difference_max`] say how far.
#[unsafe(no_mangle)]
pub extern "C" fn cardray_difference(first: u32, count: u32, format: u32, variant: u32) -> u32 {
    STATE.with_borrow_mut(|s| {
        let result = choice(format, variant).and_then(|choice| {
            let scene = s.scene.as_ref().ok_or_else(no_scene)?;
            let mut rgba = Vec::new();
            let difference = scene.difference_rows(choice, rows(first, count), &mut rgba)?;
            Ok((rgba, difference))
        });
        let result = result.map(|(rgba, difference)| {
            s.difference = difference;
            rgba
        });
        finish(s, result)
    })
}

/// The last difference view's pixels that differ from f64 (saturating at `u32::MAX`).
#[unsafe(no_mangle)]
pub extern "C" fn cardray_difference_pixels() -> u32 {
    STATE.with_borrow(|s| u32::try_from(s.difference.pixels_off).unwrap_or(u32::MAX))
}

/// The last difference view's largest channel difference.
#[unsafe(no_mangle)]
pub extern "C" fn cardray_difference_max() -> u32 {
    STATE.with_borrow(|s| u32::from(s.difference.max))
}

/// Pixel `(x, y)`'s ray tree in `format` and `variant`, as `cardray explain` prints it,
/// into the output buffer (UTF-8 text).
#[unsafe(no_mangle)]
pub extern "C" fn cardray_explain(x: u32, y: u32, format: u32, variant: u32) -> u32 {
    STATE.with_borrow_mut(|s| {
        let result = choice(format, variant).and_then(|choice| {
            let scene = s.scene.as_ref().ok_or_else(no_scene)?;
            scene.explain(choice, (x, y)).map(String::into_bytes)
        });
        finish(s, result)
    })
}

/// Rows `first .. first + count`, without overflowing.
fn rows(first: u32, count: u32) -> std::ops::Range<u32> {
    first..first.saturating_add(count)
}

fn no_scene() -> String {
    "cardray: no scene loaded".to_owned()
}

/// The page's numbers for format and constant set.
fn choice(format: u32, variant: u32) -> Result<Choice, String> {
    let format = usize::try_from(format)
        .ok()
        .and_then(|i| Format::LISTED.get(i).copied())
        .ok_or_else(|| format!("cardray: no number format {format}"))?;
    let variant = match variant {
        0 => VariantChoice::Scene,
        1 => VariantChoice::Named(minray::Variant::Card),
        2 => VariantChoice::Named(minray::Variant::Listing),
        _ => return Err(format!("cardray: no constant set {variant}")),
    };
    Ok(Choice { format, variant })
}

/// The output buffer holds `result`'s bytes, or its message.
fn finish(s: &mut State, result: Result<Vec<u8>, String>) -> u32 {
    match result {
        Ok(bytes) => {
            s.output = bytes;
            DONE
        }
        Err(message) => refuse(s, message),
    }
}

fn refuse(s: &mut State, message: String) -> u32 {
    s.output = message.into_bytes();
    REFUSED
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The input buffer filled as the page fills it.
    fn write_input(bytes: &[u8]) {
        cardray_input(bytes.len());
        STATE.with_borrow_mut(|s| s.input.copy_from_slice(bytes));
    }

    fn output() -> Vec<u8> {
        STATE.with_borrow(|s| s.output.clone())
    }

    fn load(name: &str, text: &str) -> u32 {
        write_input(format!("{name}{text}").as_bytes());
        cardray_load(name.len())
    }

    #[test]
    fn load_render_and_refuse_through_the_buffers() {
        let text = include_str!("../../../scenes/minray.h");
        assert_eq!(load("minray.h", text), DONE);
        assert_eq!((cardray_width(), cardray_height()), (512, 512));
        assert_eq!(cardray_render(510, 5, 0, 0), DONE);
        assert_eq!(
            cardray_output_len(),
            2 * 512 * 4,
            "rows past the end are left out"
        );
        assert_eq!(cardray_difference(100, 1, 0, 2), DONE);
        assert_eq!(
            (cardray_difference_pixels(), cardray_difference_max()),
            (0, 0)
        );
        assert_eq!(cardray_explain(256, 200, 1, 0), DONE);
        let tree = String::from_utf8(output()).unwrap();
        assert!(
            tree.trim_end()
                .lines()
                .last()
                .unwrap()
                .starts_with("pixel (256, 200) = "),
            "{tree}"
        );
        assert_eq!(cardray_explain(512, 0, 0, 0), REFUSED);
        assert_eq!(cardray_render(0, 1, 4, 0), REFUSED);
        assert_eq!(output(), b"cardray: no number format 4");
        assert_eq!(cardray_render(0, 1, 0, 3), REFUSED);

        assert_eq!(
            load(
                "minray.h",
                &text.replace("#define SIZE 512", "#define SIZE x")
            ),
            REFUSED
        );
        let message = String::from_utf8(output()).unwrap();
        assert!(message.starts_with("cardray: minray.h:7: "), "{message}");
        assert_eq!(cardray_width(), 0);
        assert_eq!(cardray_render(0, 1, 0, 0), REFUSED);
        assert_eq!(output(), b"cardray: no scene loaded");
    }

    #[test]
    fn text_that_is_not_utf8_is_refused() {
        write_input(b"minray.h\xff\xfe");
        assert_eq!(cardray_load(8), REFUSED);
        assert_eq!(output(), b"cardray: the scene is not UTF-8 text");
    }
}
