//! How deeply a TOML text nests, found by one pass over its characters before toml reads
//! it. toml limits arrays, inline tables and dotted keys to 80 levels each, but not their
//! product: 79 inline tables each keyed by 79 dotted parts nest 6,241 tables deep, and
//! reading (and dropping) them recurses until a 256 KB stack overflows. A scene nests about
//! 5 deep (`[[object]]`, `transform = [{ rotate = { axis = [...] } }]`), so a file deeper
//! than [`MAX_DEPTH`] is refused with its line instead.

/// The deepest nesting a scene file may have: table headers' parts, dotted keys' parts,
/// arrays and inline tables together.
pub(super) const MAX_DEPTH: usize = 64;

/// Where a text first nests deeper than [`MAX_DEPTH`] (a byte offset), if it does. Strings
/// and comments are skipped; a text toml would refuse anyway may be judged loosely, since
/// toml's own error then follows.
pub(super) fn too_deep(text: &str) -> Option<usize> {
    let bytes = text.as_bytes();
    // The depth each open array or inline table started its keys (or items) at.
    let mut open: Vec<(u8, usize)> = Vec::new();
    // Parts of the current `[table]` header, the depth now, and whether a key is being read.
    let (mut header, mut depth, mut in_key) = (0usize, 0usize, true);
    let mut line_start = true;
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        match c {
            b'\n' => {
                if open.is_empty() {
                    (depth, in_key, line_start) = (header, true, true);
                }
                i += 1;
                continue;
            }
            b' ' | b'\t' | b'\r' => {
                i += 1;
                continue;
            }
            b'#' => {
                i = bytes[i..]
                    .iter()
                    .position(|&b| b == b'\n')
                    .map_or(bytes.len(), |n| i + n);
                continue;
            }
            b'"' | b'\'' => {
                i = string_end(bytes, i);
                line_start = false;
                continue;
            }
            _ => {}
        }
        if line_start && open.is_empty() && c == b'[' {
            // A table header: its parts are the depth of the keys below it.
            let end = bytes[i..]
                .iter()
                .position(|&b| b == b'\n')
                .map_or(bytes.len(), |n| i + n);
            let mut parts = 1;
            let mut j = i;
            while j < end {
                match bytes[j] {
                    b'"' | b'\'' => {
                        j = string_end(bytes, j);
                        continue;
                    }
                    b'.' => parts += 1,
                    b']' | b'#' => break,
                    _ => {}
                }
                j += 1;
            }
            header = parts;
            if header > MAX_DEPTH {
                return Some(i);
            }
            (depth, i) = (header, end);
            continue;
        }
        line_start = false;
        if in_key {
            match c {
                b'.' => depth += 1,
                b'=' => {
                    depth += 1;
                    in_key = false;
                }
                _ => {}
            }
        } else {
            match c {
                b'[' | b'{' => {
                    depth += 1;
                    open.push((c, depth));
                    in_key = c == b'{';
                }
                b']' | b'}' => {
                    open.pop();
                    depth = open.last().map_or(header, |&(_, d)| d);
                    in_key = false;
                }
                b',' => {
                    if let Some(&(kind, d)) = open.last() {
                        depth = d;
                        in_key = kind == b'{';
                    }
                }
                _ => {}
            }
        }
        if depth > MAX_DEPTH {
            return Some(i);
        }
        i += 1;
    }
    None
}

/// The offset just after the string (basic, literal, or either multi-line kind) that
/// starts at `start`; the end of the text if it is never closed.
fn string_end(bytes: &[u8], start: usize) -> usize {
    let quote = bytes[start];
    let triple = bytes.get(start..start + 3) == Some(&[quote; 3][..]);
    let mut i = start + if triple { 3 } else { 1 };
    while i < bytes.len() {
        let b = bytes[i];
        if b == b'\\' && quote == b'"' {
            i += 2;
            continue;
        }
        if b == quote {
            if !triple {
                return i + 1;
            }
            if bytes.get(i..i + 3) == Some(&[quote; 3][..]) {
                // Up to two more quotes may end a multi-line string's text.
                let mut end = i + 3;
                while end < bytes.len() && bytes[end] == quote && end < i + 5 {
                    end += 1;
                }
                return end;
            }
        }
        if b == b'\n' && !triple {
            return i; // an unclosed basic or literal string: toml says so
        }
        i += 1;
    }
    bytes.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scenes_nest_shallowly() {
        for scene in [
            include_str!("../../../examples/scenes/transforms.toml"),
            include_str!("../../../examples/scenes/cornell.toml"),
            include_str!("../../../examples/scenes/minray.toml"),
            "a = \"[[[[{{{{\"\nb = '''\n[[[[\n'''\nc = [1.5, 2.5] # [[[[[\n",
        ] {
            assert_eq!(too_deep(scene), None);
        }
    }

    #[test]
    fn arrays_inline_tables_and_dotted_keys_count_together() {
        let nested = |n: usize| format!("a = {}1{}\n", "[".repeat(n), "]".repeat(n));
        // `a` itself is a level.
        assert_eq!(too_deep(&nested(MAX_DEPTH - 1)), None);
        assert_eq!(too_deep(&nested(MAX_DEPTH)), Some(4 + MAX_DEPTH - 1));
        assert!(too_deep(&format!("a = {}", "[".repeat(100_000))).is_some());
        assert!(too_deep(&format!("a = {}", "{b = ".repeat(100_000))).is_some());
        assert!(too_deep(&format!("a{} = 1\n", ".a".repeat(100_000))).is_some());
        let dotted = format!("k{}", ".k".repeat(20));
        assert!(too_deep(&format!("a = {}", format!("{{{dotted} = ").repeat(4))).is_some());
        assert_eq!(
            too_deep(&format!("a = {}", format!("{{{dotted} = ").repeat(2))),
            None
        );
        // Headers count, and so do keys below them.
        let header = format!("[{}]\n", vec!["t"; 40].join("."));
        assert_eq!(too_deep(&header), None);
        assert!(too_deep(&format!("{header}{} = 1\n", vec!["k"; 30].join("."))).is_some());
        assert!(too_deep(&format!("[[{}]]\n", vec!["t"; 70].join("."))).is_some());
        // After a value the next key starts afresh.
        let wide = format!("a = {{ {} }}\n", vec!["k = [1]"; 1000].join(", "));
        assert_eq!(too_deep(&wide), None);
    }
}
