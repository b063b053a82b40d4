//! Lines by byte offset: where each line of a text starts, found once, so that every lookup
//! is a binary search instead of a count of the newlines before it (a scene of 20,000
//! objects looks up some 10^5 lines; counting made loading quadratic in the file's size).

/// The byte offset at which each line of a text starts (the first at 0).
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct LineStarts {
    starts: Vec<usize>,
}

impl LineStarts {
    /// The line starts of `text`: offset 0 and the offset after each `\n`.
    pub(super) fn new(text: &str) -> Self {
        let starts = std::iter::once(0)
            .chain(
                text.bytes()
                    .enumerate()
                    .filter(|&(_, b)| b == b'\n')
                    .map(|(i, _)| i + 1),
            )
            .collect();
        Self { starts }
    }

    /// The 1-based line of byte `offset`: the number of lines that start at or before it
    /// (an offset past the end is on the last line).
    pub(super) fn line(&self, offset: usize) -> u32 {
        let line = self.starts.partition_point(|&start| start <= offset);
        u32::try_from(line).unwrap_or(u32::MAX)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_start_after_each_newline() {
        let lines = LineStarts::new("a\nb\nc");
        assert_eq!(lines.line(0), 1);
        assert_eq!(lines.line(1), 1); // the newline itself ends line 1
        assert_eq!(lines.line(2), 2);
        assert_eq!(lines.line(4), 3);
        assert_eq!(lines.line(99), 3);
        assert_eq!(LineStarts::new("").line(0), 1);
        assert_eq!(LineStarts::new("\n\n").line(2), 3);
    }

    #[test]
    fn agrees_with_counting_newlines_at_every_offset() {
        let text = "x = 1\r\n\n[[sphere]]\ncentre = [\n  1,\n]\n\u{e9}\n";
        let lines = LineStarts::new(text);
        for offset in 0..=text.len() + 2 {
            let counted = text.as_bytes()[..offset.min(text.len())]
                .iter()
                .filter(|&&b| b == b'\n')
                .count()
                + 1;
            assert_eq!(lines.line(offset) as usize, counted, "offset {offset}");
        }
    }
}
