//! The JSON form of an [`Explanation`]: the tree as [`super::tree`] defines it, every number
//! in full (serde_json prints the shortest digits that read back as the same `f64`).

use super::Explanation;

/// `explanation` as pretty-printed JSON.
pub(super) fn render(explanation: &Explanation) -> String {
    // The tree holds only strings, numbers, booleans and arrays of them: it always serialises
    // (a non-finite number becomes `null`).
    serde_json::to_string_pretty(explanation).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}
