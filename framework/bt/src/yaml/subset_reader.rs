//! A reader for the plain YAML that tree files are written in, tried before the full parser.
//!
//! Tree files use a small part of YAML: block mappings and sequences by indentation, one-line
//! flow mappings and sequences of scalars (`{ msec: 5 }`, `[0.1, 0.2]`), plain, single- and
//! double-quoted one-line scalars, and comments. Reading that part directly, without the full
//! parser's scanner and token queue, is what brings a 1000-node load under a millisecond
//! (see the crate README's benchmark section).
//!
//! The reader either builds exactly the tree the full parser builds, positions included, or
//! gives up (`None`) and the full parser reads the file; it gives up on anything it does not
//! know for certain: tabs, carriage returns, document markers, directives,
//! anchors, aliases, tags, block scalars, multi-line scalars, escapes, nested flow
//! collections, complex keys, implicit nulls, duplicate keys and deep nesting. It never
//! reports an error: every error (and its position) comes from the full parser.

use std::borrow::Cow;

use super::Position;
use super::yaml_arena::{ArenaBuilder, Slot, Value, YamlTree};
use super::yaml_node::resolve_plain;

/// Deepest nesting the reader follows before it leaves the file to the full parser (whose
/// own limits then apply).
const MAX_DEPTH: usize = 64;

/// Most lines the reader takes: far under the full parser's node bound, which it then need
/// not count.
const MAX_LINES: usize = 100_000;

/// One line with content: its 1-based number, its indentation and the text after it.
#[derive(Clone, Copy)]
struct Line<'a> {
    number: u32,
    indent: usize,
    text: &'a str,
}

/// Reads `text` if it is written in the common subset, `None` if the full parser must.
pub(super) fn read_common_subset(text: &str) -> Option<YamlTree<'_>> {
    // Tabs, carriage returns and control characters are left to the full parser; so are the
    // characters some YAML versions read as line breaks or a byte-order mark, and those YAML
    // does not allow at all.
    // Checked a block at a time without stopping early, which the compiler vectorises (the
    // byte-by-byte loop was a tenth of reading a tree file).
    for block in text.as_bytes().chunks(64) {
        let control = block.iter().fold(false, |found, &b| {
            found | ((b < b' ') & (b != b'\n')) | (b == 0x7f)
        });
        if control {
            return None;
        }
    }
    let ascii = text.is_ascii();
    if !ascii
        && text.chars().any(|c| {
            matches!(
                c,
                '\u{80}'
                    ..='\u{9f}' | '\u{feff}' | '\u{fffe}' | '\u{ffff}' | '\u{2028}' | '\u{2029}'
            )
        })
    {
        return None;
    }
    let mut lines = Vec::with_capacity(text.len() / 24);
    for (index, raw) in text.split('\n').enumerate() {
        let content = raw.trim_start_matches(' ');
        if content.is_empty() || content.starts_with('#') {
            continue;
        }
        let indent = raw.len() - content.len();
        if indent == 0 && ["---", "...", "%"].iter().any(|m| content.starts_with(m)) {
            return None;
        }
        lines.push(Line {
            number: u32::try_from(index + 1).ok()?,
            indent,
            text: content.trim_end_matches(' '),
        });
        if lines.len() > MAX_LINES {
            return None;
        }
    }
    let mut reader = SubsetReader {
        arena: ArenaBuilder::with_capacity(lines.len() * 4),
        lines,
        next: 0,
        pending: None,
        depth: 0,
    };
    let root = reader.block()?;
    if reader.peek().is_some() {
        return None;
    }
    let mut tree = reader.arena.finish(root);
    if !ascii {
        let raw: Vec<&str> = text.split('\n').collect();
        for slot in tree.slots_mut() {
            to_char_column(slot, &raw);
        }
    }
    Some(tree)
}

/// Positions count characters, not bytes: the reader works in bytes, so the columns of the
/// nodes on lines with non-ASCII text are converted once the tree is built.
fn to_char_column(node: &mut Slot<'_>, raw: &[&str]) {
    let line = raw[node.position.line as usize - 1];
    if !line.is_ascii() {
        let byte = node.position.column as usize - 1;
        let chars = line
            .get(..byte)
            .map_or(byte, |prefix| prefix.chars().count());
        node.position.column = u32::try_from(chars + 1).unwrap_or(u32::MAX);
    }
}

/// The lines and where the reader is among them. `pending` is the rest of a sequence entry's
/// line (`- key: value`), read as a line of its own indented to where it starts.
struct SubsetReader<'a> {
    arena: ArenaBuilder<'a>,
    lines: Vec<Line<'a>>,
    next: usize,
    pending: Option<Line<'a>>,
    depth: usize,
}

impl<'a> SubsetReader<'a> {
    fn peek(&self) -> Option<Line<'a>> {
        self.pending.or_else(|| self.lines.get(self.next).copied())
    }

    fn advance(&mut self) {
        if self.pending.take().is_none() {
            self.next += 1;
        }
    }

    /// The block node that starts at the current line.
    fn block(&mut self) -> Option<Slot<'a>> {
        let line = self.peek()?;
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return None;
        }
        let node = if is_entry(line.text) {
            self.sequence(line)
        } else if mapping_key(line.text).is_none() {
            self.advance();
            inline_value(&mut self.arena, line.text, line.number, line.indent + 1)
        } else {
            self.mapping(line)
        };
        self.depth -= 1;
        node
    }

    /// A block sequence: `- item` lines at one indentation.
    fn sequence(&mut self, first: Line<'a>) -> Option<Slot<'a>> {
        let indent = first.indent;
        let start = self.arena.work.len();
        while let Some(line) = self.peek().filter(|l| l.indent >= indent) {
            if line.indent > indent || !is_entry(line.text) {
                return None;
            }
            self.advance();
            let rest = line.text[1..].trim_start_matches(' ');
            if rest.is_empty() || rest.starts_with('#') {
                // The entry is the block below, which must be indented deeper.
                self.peek().filter(|l| l.indent > indent)?;
            } else {
                self.pending = Some(Line {
                    number: line.number,
                    indent: line.indent + (line.text.len() - rest.len()),
                    text: rest,
                });
            }
            let item = self.block()?;
            self.arena.work.push(item);
        }
        let (items, len) = self.arena.close(start);
        Some(node(
            Value::Seq { first: items, len },
            first.number,
            first.indent + 1,
        ))
    }

    /// A block mapping: `key: value` or `key:` (and the block below) lines at one indentation.
    fn mapping(&mut self, first: Line<'a>) -> Option<Slot<'a>> {
        let indent = first.indent;
        let start = self.arena.work.len();
        while let Some(line) = self.peek().filter(|l| l.indent >= indent) {
            if line.indent > indent {
                return None;
            }
            let key_end = mapping_key(line.text)?;
            let key_text = line.text[..key_end].trim_end_matches(' ');
            if key_text.is_empty() || starts_with_indicator(key_text) || key_text.contains(" #") {
                return None;
            }
            let key = node(resolve_plain(key_text), line.number, indent + 1);
            let key = string_key(key, &self.arena.work[start..])?;
            self.advance();
            let after = &line.text[key_end + 1..];
            let rest = after.trim_start_matches(' ');
            let value = if rest.is_empty() || rest.starts_with('#') {
                // The value is the block below (a sequence at the key's own indentation, or
                // nothing at all, is left to the full parser).
                self.peek().filter(|l| l.indent > indent)?;
                self.block()?
            } else {
                let column = indent + key_end + 1 + (after.len() - rest.len()) + 1;
                inline_value(&mut self.arena, rest, line.number, column)?
            };
            self.arena.work.push(key);
            self.arena.work.push(value);
        }
        let (entries, len) = self.arena.close(start);
        Some(node(
            Value::Map {
                first: entries,
                len: len / 2,
            },
            first.number,
            first.indent + 1,
        ))
    }
}

fn node(value: Value<'_>, line: u32, column: usize) -> Slot<'_> {
    Slot {
        value,
        position: Position {
            line,
            column: u32::try_from(column).unwrap_or(u32::MAX),
        },
    }
}

/// Whether a line is a block sequence entry (`- item` or a lone `-`).
fn is_entry(text: &str) -> bool {
    text == "-" || text.starts_with("- ")
}

/// Where a block mapping line's key ends (the byte index of its `:`), if the line is one.
fn mapping_key(text: &str) -> Option<usize> {
    if text.starts_with(['"', '\'', '{', '[']) {
        return None;
    }
    let bytes = text.as_bytes();
    (0..bytes.len()).find(|&i| bytes[i] == b':' && bytes.get(i + 1).is_none_or(|&b| b == b' '))
}

/// Whether a plain scalar would start with a YAML indicator (then it is not a plain scalar
/// this reader takes).
fn starts_with_indicator(text: &str) -> bool {
    let bytes = text.as_bytes();
    match bytes.first() {
        None => true,
        Some(b'-' | b'?' | b':') => bytes.get(1).is_none_or(|b| *b == b' '),
        Some(first) => b",[]{}#&*!|>'\"%@`".contains(first),
    }
}

/// A value that fills the rest of its line: a quoted or plain scalar, or a one-line flow
/// collection of scalars, optionally followed by a comment.
fn inline_value<'a>(
    arena: &mut ArenaBuilder<'a>,
    text: &'a str,
    line: u32,
    column: usize,
) -> Option<Slot<'a>> {
    let (value, used) = match text.as_bytes()[0] {
        b'"' | b'\'' => quoted(text)?,
        b'{' => flow_mapping(arena, text, line, column)?,
        b'[' => flow_sequence(arena, text, line, column)?,
        _ => {
            let end = text.find(" #").unwrap_or(text.len());
            let plain = text[..end].trim_end_matches(' ');
            if starts_with_indicator(plain) || plain.contains(": ") || plain.ends_with(':') {
                return None;
            }
            (resolve_plain(plain), end)
        }
    };
    // What follows on the line can only be a comment, which a space must precede.
    let tail = &text[used..];
    (tail.is_empty() || (tail.starts_with(' ') && tail.trim_start_matches(' ').starts_with('#')))
        .then(|| node(value, line, column))
}

/// A mapping key that is a plain string not already among `entries` (keys and values in
/// turn; other keys, and the duplicate-key error, are left to the full parser).
fn string_key<'a>(key: Slot<'a>, entries: &[Slot<'a>]) -> Option<Slot<'a>> {
    let Value::Str(name) = &key.value else {
        return None;
    };
    (!entries
        .iter()
        .step_by(2)
        .any(|k| matches!(&k.value, Value::Str(other) if other == name)))
    .then_some(key)
}

/// A one-line quoted scalar at the start of `text`: its string and the bytes it used. Escapes
/// (other than single quotes' `''`) are left to the full parser.
fn quoted(text: &str) -> Option<(Value<'_>, usize)> {
    let quote = text.as_bytes()[0];
    let body = &text[1..];
    if quote == b'"' {
        let end = body.find('"')?;
        if body[..end].contains('\\') {
            return None;
        }
        return Some((Value::Str(Cow::Borrowed(&body[..end])), end + 2));
    }
    let end = body.find('\'')?;
    if !body[end + 1..].starts_with('\'') {
        // No `''` in it: the scalar is the text between the quotes.
        return Some((Value::Str(Cow::Borrowed(&body[..end])), end + 2));
    }
    let mut value = String::new();
    let mut rest = body;
    loop {
        let end = rest.find('\'')?;
        value.push_str(&rest[..end]);
        if rest[end + 1..].starts_with('\'') {
            value.push('\'');
            rest = &rest[end + 2..];
        } else {
            return Some((
                Value::Str(Cow::Owned(value)),
                text.len() - rest.len() + end + 1,
            ));
        }
    }
}

/// A scalar inside a flow collection at the start of `text` (after spaces), ending before
/// one of `stop`: its value, its offset in `text` and the bytes used up to its end.
fn flow_scalar<'a>(text: &'a str, stop: &[char]) -> Option<(Value<'a>, usize, usize)> {
    let start = text.len() - text.trim_start_matches(' ').len();
    let rest = &text[start..];
    if rest.starts_with(['"', '\'']) {
        let (value, used) = quoted(rest)?;
        return Some((value, start, start + used));
    }
    let end = rest.find(stop).unwrap_or(rest.len());
    let plain = rest[..end].trim_end_matches(' ');
    if starts_with_indicator(plain) || plain.contains([':', '#', '{', '[', '"', '\'']) {
        return None;
    }
    Some((resolve_plain(plain), start, start + plain.len()))
}

/// Skips spaces and reads one of `expected`: the byte read and the offset after it.
fn punctuation(text: &str, from: usize, expected: &[u8]) -> Option<(u8, usize)> {
    let at = from + (text[from..].len() - text[from..].trim_start_matches(' ').len());
    let byte = *text.as_bytes().get(at)?;
    expected.contains(&byte).then_some((byte, at + 1))
}

/// `{ key: value, ... }` of scalars on one line.
fn flow_mapping<'a>(
    arena: &mut ArenaBuilder<'a>,
    text: &'a str,
    line: u32,
    column: usize,
) -> Option<(Value<'a>, usize)> {
    let start = arena.work.len();
    let mut at = 1;
    if let Some((_, after)) = punctuation(text, at, b"}") {
        return Some((Value::Map { first: 0, len: 0 }, after));
    }
    loop {
        let (key, key_start, key_end) = flow_scalar(&text[at..], &[':', ',', '{', '}', ']'])?;
        let key = string_key(
            node(key, line, column + at + key_start),
            &arena.work[start..],
        )?;
        // The key's `:` must follow it directly and be followed by a space.
        if !text[at + key_end..].starts_with(": ") {
            return None;
        }
        at += key_end + 1;
        let (value, value_start, value_end) = flow_scalar(&text[at..], &[',', '}', ']'])?;
        let value = node(value, line, column + at + value_start);
        at += value_end;
        arena.work.push(key);
        arena.work.push(value);
        let (byte, after) = punctuation(text, at, b",}")?;
        at = after;
        if byte == b'}' {
            let (first, len) = arena.close(start);
            return Some((
                Value::Map {
                    first,
                    len: len / 2,
                },
                at,
            ));
        }
    }
}

/// `[ item, ... ]` of scalars on one line.
fn flow_sequence<'a>(
    arena: &mut ArenaBuilder<'a>,
    text: &'a str,
    line: u32,
    column: usize,
) -> Option<(Value<'a>, usize)> {
    let first_item = arena.work.len();
    let mut at = 1;
    if let Some((_, after)) = punctuation(text, at, b"]") {
        return Some((Value::Seq { first: 0, len: 0 }, after));
    }
    loop {
        let (value, start, end) = flow_scalar(&text[at..], &[',', '}', ']'])?;
        arena.work.push(node(value, line, column + at + start));
        at += end;
        let (byte, after) = punctuation(text, at, b",]")?;
        at = after;
        if byte == b']' {
            let (first, len) = arena.close(first_item);
            return Some((Value::Seq { first, len }, at));
        }
    }
}

#[cfg(test)]
mod tests {
    use std::path::{Path, PathBuf};

    use proptest::prelude::*;

    use super::super::parse_full_yaml;
    use super::*;

    /// Debug text compares NaN with NaN, which `PartialEq` does not.
    fn full(text: &str) -> Option<String> {
        parse_full_yaml(text).ok().map(|n| format!("{n:?}"))
    }

    /// Whenever the subset reader reads a text, the full parser reads it too, to the same tree.
    fn agrees(text: &str) -> Result<bool, String> {
        let Some(tree) = read_common_subset(text) else {
            return Ok(false);
        };
        let node = tree.to_yaml_node();
        match full(text) {
            Some(expected) if expected == format!("{node:?}") => Ok(true),
            Some(expected) => Err(format!("{text:?}\nsubset: {node:?}\nfull:   {expected}")),
            None => Err(format!(
                "{text:?}: the full parser rejects it, the subset reads {node:?}"
            )),
        }
    }

    fn yaml_files(dir: &Path, found: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            let name = entry.file_name();
            if path.is_dir() && name != "target" && !name.to_string_lossy().starts_with('.') {
                yaml_files(&path, found);
            } else if path.extension().is_some_and(|e| e == "yaml" || e == "yml") {
                found.push(path);
            }
        }
    }

    /// Every YAML file of the repository (trees, scenes, objects, cameras, fixtures), read
    /// once.
    fn repository_files() -> &'static [(PathBuf, String)] {
        static FILES: std::sync::OnceLock<Vec<(PathBuf, String)>> = std::sync::OnceLock::new();
        FILES.get_or_init(|| {
            let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
            let mut paths = Vec::new();
            yaml_files(&root, &mut paths);
            paths.sort();
            paths
                .into_iter()
                .filter_map(|p| std::fs::read_to_string(&p).ok().map(|t| (p, t)))
                .collect()
        })
    }

    const HANDWRITTEN: &[&str] = &[
        "main: Main\ntrees:\n  Main:\n    Sleep: {msec: 5}\n",
        "a: 1\nb: -2.5e3\nc: ~\nd: true\ne: .nan\nf: 0x1F\ng: 99999999999999999999\n",
        "- a\n- - b\n  - c\n-\n  d: 1\n- {x: 'it''s', y: \"q\"}\n- [1, two, \"3\"]\n",
        "k: v # comment\n# line\n\nl:   spaced value   \nm: a:b\nn: say \"hi\" [x]\n",
        "s:\n  - RetryUntilSuccessful:\n      num_attempts: 3\n      child: AlwaysSuccess\n  - x\n",
        "e: {}\nf: []\ng: { }\nh: [ ]\n",
        "  indented: root\n  second: 2\n",
        "plain scalar root\n",
        "\"quoted root\"\n",
        "[a, b]\n",
        "a: \u{e9}t\u{e9} # \u{3b5} \u{2192}\nb: {x: \u{e9}, y: 1}\n\u{e9}: [\u{e9}, 'z']\n",
    ];

    #[test]
    fn handwritten_documents_read_as_the_full_parser_reads_them() {
        for text in HANDWRITTEN {
            assert_eq!(agrees(text), Ok(true), "{text:?}");
        }
    }

    #[test]
    fn what_the_subset_leaves_to_the_full_parser() {
        for text in [
            "a: &x 1\nb: *x\n",
            "a: |\n  block\n",
            "a: multi\n  line\n",
            "a:\n- compact\n",
            "a:\nb: 1\n",
            "a: 1\na: 2\n",
            "a: \"esc\\n\"\n",
            "a: {b: {c: 1}}\n",
            "---\na: 1\n",
            "a: !!str 1\n",
            "\"k\": v\n",
            "a:\tb\n",
            "a: b\r\n",
            "a: b\u{85}c\n",
            "a: b\u{2028}c\n",
            "\u{feff}a: 1\n",
            "a: \u{1}\n",
            "",
        ] {
            assert_eq!(read_common_subset(text), None, "{text:?}");
        }
    }

    #[test]
    fn every_repository_file_reads_as_the_full_parser_reads_it() {
        let files = repository_files();
        let mut read = 0;
        for (path, text) in files {
            match agrees(text) {
                Ok(true) => read += 1,
                Ok(false) => {}
                Err(e) => panic!("{}: {e}", path.display()),
            }
        }
        // The packing trees must take the fast path; the count keeps the test honest.
        assert!(files.len() >= 25, "{} files", files.len());
        for tree in ["trees/v1_full.yaml", "trees/v5_baseline.yaml"] {
            let path = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../..")
                .join(tree);
            let text = std::fs::read_to_string(&path).unwrap_or_default();
            assert_eq!(agrees(&text), Ok(true), "{tree}");
        }
        assert!(read * 2 > files.len(), "{read} of {} files", files.len());
    }

    /// Characters that change what YAML means, for the mutations below.
    const SIGNIFICANT: &[u8] = b" :-#\"'{}[],\n a1.!&*|>?~\t\x01\xc3\xa9";

    proptest! {
        #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

        /// Documents a byte or three away from real ones: the subset reader either gives up or
        /// builds the full parser's tree, positions included.
        #[test]
        fn mutated_documents_read_as_the_full_parser_reads_them(
            pick in 0usize..1000,
            edits in proptest::collection::vec((0usize..100_000, 0u8..3, 0usize..SIGNIFICANT.len()), 1..4),
        ) {
            let files = repository_files();
            let mut sources: Vec<&str> = HANDWRITTEN.to_vec();
            sources.extend(files.iter().map(|(_, t)| t.as_str()).filter(|t| t.len() < 4000));
            let mut text = sources[pick % sources.len()].as_bytes().to_vec();
            for (at, op, byte) in edits {
                let at = at % (text.len() + 1);
                let byte = SIGNIFICANT[byte];
                match op {
                    0 => text.insert(at, byte),
                    1 if at < text.len() => { text.remove(at); }
                    _ if at < text.len() => text[at] = byte,
                    _ => text.push(byte),
                }
            }
            let text = String::from_utf8_lossy(&text).into_owned();
            if let Err(e) = agrees(&text) {
                return Err(TestCaseError::fail(e));
            }
        }
    }
}
