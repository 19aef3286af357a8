//! A generic YAML tree where every node (key and value) keeps its line and column.
//!
//! Built from the events of serde-saphyr's parser (`granit_parser`), which carry the span of
//! every scalar and collection: the dynamic tree format (node types as keys) keeps positions
//! without a typed schema.

use std::collections::HashMap;

use serde_saphyr::granit_parser::{Event, Marker, Parser, ScalarStyle};

use std::borrow::Cow;

use super::subset_reader::read_common_subset;
use super::yaml_arena::{Value, owned_scalar, render_float};

/// A position in a file (1-based).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Position {
    /// Line, from 1.
    pub line: u32,
    /// Column, from 1.
    pub column: u32,
}

/// A YAML value with its position.
#[derive(Clone, Debug, PartialEq)]
pub struct YamlNode {
    /// The value.
    pub value: YamlValue,
    /// Where it starts.
    pub position: Position,
}

/// The value of a [`YamlNode`].
#[derive(Clone, Debug, PartialEq)]
pub enum YamlValue {
    /// `~`, `null` or nothing.
    Null,
    /// `true` / `false`.
    Bool(bool),
    /// An integer.
    Int(i64),
    /// An unsigned integer beyond `i64`.
    UInt(u64),
    /// A real number.
    Float(f64),
    /// A string.
    Str(String),
    /// A sequence.
    Seq(Vec<YamlNode>),
    /// A mapping, in file order.
    Map(Vec<(YamlNode, YamlNode)>),
}

impl YamlNode {
    /// The scalar as text (numbers and booleans rendered back), `None` for collections and
    /// null.
    pub fn scalar_text(&self) -> Option<String> {
        match &self.value {
            YamlValue::Bool(b) => Some(b.to_string()),
            YamlValue::Int(i) => Some(i.to_string()),
            YamlValue::UInt(u) => Some(u.to_string()),
            YamlValue::Float(f) => Some(render_float(*f)),
            YamlValue::Str(s) => Some(s.clone()),
            YamlValue::Null | YamlValue::Seq(_) | YamlValue::Map(_) => None,
        }
    }

    /// The string, if this is a string scalar.
    pub fn as_str(&self) -> Option<&str> {
        match &self.value {
            YamlValue::Str(s) => Some(s),
            _ => None,
        }
    }

    /// What kind of YAML value this is, for messages ("a sequence").
    pub fn describe(&self) -> &'static str {
        match &self.value {
            YamlValue::Null => "nothing",
            YamlValue::Bool(_) => "a boolean",
            YamlValue::Int(_) | YamlValue::UInt(_) | YamlValue::Float(_) => "a number",
            YamlValue::Str(_) => "a string",
            YamlValue::Seq(_) => "a sequence",
            YamlValue::Map(_) => "a mapping",
        }
    }
}

/// Most nodes one document may expand to (aliases included): a bound against alias bombs.
const MAX_NODES: usize = 1_000_000;

fn position_of(marker: &Marker) -> Position {
    Position {
        line: u32::try_from(marker.line()).unwrap_or(u32::MAX).max(1),
        column: u32::try_from(marker.col() + 1).unwrap_or(u32::MAX),
    }
}

/// YAML 1.2 core schema resolution of a plain scalar (a string borrows the text).
pub(super) fn resolve_plain(text: &str) -> Value<'_> {
    match text {
        "" | "~" | "null" | "Null" | "NULL" => return Value::Null,
        "true" | "True" | "TRUE" => return Value::Bool(true),
        "false" | "False" | "FALSE" => return Value::Bool(false),
        ".inf" | ".Inf" | ".INF" | "+.inf" | "+.Inf" | "+.INF" => {
            return Value::Float(f64::INFINITY);
        }
        "-.inf" | "-.Inf" | "-.INF" => return Value::Float(f64::NEG_INFINITY),
        ".nan" | ".NaN" | ".NAN" => return Value::Float(f64::NAN),
        _ => {}
    }
    let first = text.as_bytes()[0];
    if !(first.is_ascii_digit() || matches!(first, b'-' | b'+' | b'.')) {
        return Value::Str(Cow::Borrowed(text));
    }
    let digits = text.strip_prefix('+').unwrap_or(text);
    if let Some(hex) = digits.strip_prefix("0x") {
        if let Ok(v) = i64::from_str_radix(hex, 16) {
            return Value::Int(v);
        }
    } else if let Some(oct) = digits.strip_prefix("0o") {
        if let Ok(v) = i64::from_str_radix(oct, 8) {
            return Value::Int(v);
        }
    } else if digits.bytes().all(|b| b.is_ascii_digit() || b == b'-') && !digits.is_empty() {
        if let Ok(v) = digits.parse::<i64>() {
            return Value::Int(v);
        }
        if let Ok(v) = digits.parse::<u64>() {
            return Value::UInt(v);
        }
    }
    if digits.bytes().any(|b| b.is_ascii_digit())
        && digits
            .bytes()
            .all(|b| b.is_ascii_digit() || matches!(b, b'.' | b'e' | b'E' | b'-' | b'+'))
        && let Ok(v) = digits.parse::<f64>()
    {
        return Value::Float(v);
    }
    Value::Str(Cow::Borrowed(text))
}

enum Frame {
    Seq(Vec<YamlNode>, Position, usize),
    Map(Vec<(YamlNode, YamlNode)>, Option<YamlNode>, Position, usize),
}

/// Parses YAML text into a spanned tree (the first document). The error is `(position,
/// message)`.
///
/// A file in the plain subset tree files are written in is read directly (the same tree the
/// full parser builds, several times faster); any other file, and every error, goes through
/// [`parse_full_yaml`].
pub fn parse_yaml(text: &str) -> Result<YamlNode, (Position, String)> {
    match read_common_subset(text) {
        Some(tree) => Ok(tree.to_yaml_node()),
        None => parse_full_yaml(text),
    }
}

/// Parses YAML text with the full parser (what [`parse_yaml`] does when the file is not in
/// the plain subset its first reader takes).
///
/// Built directly on serde-saphyr's parser (`granit_parser`, re-exported by serde-saphyr):
/// its events carry the span of every scalar and collection, so keys and values keep their
/// line and column without going through serde.
pub fn parse_full_yaml(text: &str) -> Result<YamlNode, (Position, String)> {
    let mut parser = Parser::new_from_str(text);
    let mut stack: Vec<Frame> = Vec::new();
    let mut anchors: HashMap<usize, YamlNode> = HashMap::new();
    let mut root: Option<YamlNode> = None;
    let mut nodes = 0usize;
    let start = Position { line: 1, column: 1 };
    loop {
        let (event, span) = match parser.next_event() {
            None => break,
            Some(Ok(e)) => e,
            Some(Err(e)) => return Err((position_of(e.marker()), e.info())),
        };
        let position = position_of(&span.start);
        let complete: YamlNode = match event {
            Event::StreamStart
            | Event::DocumentEnd
            | Event::Anchor(..)
            | Event::UnresolvedAlias(_) => continue,
            Event::StreamEnd => break,
            Event::DocumentStart(..) => {
                if root.is_some() {
                    return Err((
                        position,
                        "expected one YAML document, found another".to_string(),
                    ));
                }
                continue;
            }
            Event::SequenceStart(_, anchor, _) => {
                stack.push(Frame::Seq(Vec::new(), position, anchor));
                continue;
            }
            Event::MappingStart(_, anchor, _) => {
                stack.push(Frame::Map(Vec::new(), None, position, anchor));
                continue;
            }
            Event::SequenceEnd => match stack.pop() {
                Some(Frame::Seq(items, position, anchor)) => remember(
                    &mut anchors,
                    anchor,
                    YamlNode {
                        value: YamlValue::Seq(items),
                        position,
                    },
                ),
                _ => return Err((position, "unbalanced sequence".to_string())),
            },
            Event::MappingEnd => match stack.pop() {
                Some(Frame::Map(entries, None, position, anchor)) => remember(
                    &mut anchors,
                    anchor,
                    YamlNode {
                        value: YamlValue::Map(entries),
                        position,
                    },
                ),
                _ => return Err((position, "unbalanced mapping".to_string())),
            },
            Event::Scalar(value, style, anchor, tag) => {
                let is_str_tag = tag.as_ref().is_some_and(|t| t.suffix() == "str");
                let value = if style == ScalarStyle::Plain && !is_str_tag {
                    owned_scalar(resolve_plain(&value))
                } else {
                    YamlValue::Str(value.into_owned())
                };
                remember(&mut anchors, anchor, YamlNode { value, position })
            }
            Event::Alias(id) => match anchors.get(&id) {
                Some(node) => {
                    nodes += count(node);
                    YamlNode {
                        value: node.value.clone(),
                        position,
                    }
                }
                None => return Err((position, "alias to an unknown anchor".to_string())),
            },
            // Comments and events of future parser versions carry no data for us.
            _ => continue,
        };
        nodes += 1;
        if nodes > MAX_NODES {
            return Err((
                position,
                format!("the document expands to more than {MAX_NODES} nodes"),
            ));
        }
        match stack.last_mut() {
            None => root = Some(complete),
            Some(Frame::Seq(items, ..)) => items.push(complete),
            Some(Frame::Map(entries, pending, ..)) => match pending.take() {
                None => {
                    if let Some((first, _)) = entries.iter().find(|(k, _)| same_key(k, &complete)) {
                        return Err((
                            complete.position,
                            format!(
                                "duplicate key `{}` (first at line {}, column {})",
                                complete.scalar_text().unwrap_or_default(),
                                first.position.line,
                                first.position.column
                            ),
                        ));
                    }
                    *pending = Some(complete);
                }
                Some(key) => entries.push((key, complete)),
            },
        }
    }
    Ok(root.unwrap_or(YamlNode {
        value: YamlValue::Null,
        position: start,
    }))
}

/// Whether two mapping keys are the same scalar (no allocation for string keys).
fn same_key(a: &YamlNode, b: &YamlNode) -> bool {
    match (&a.value, &b.value) {
        (YamlValue::Str(x), YamlValue::Str(y)) => x == y,
        (YamlValue::Str(_), _) | (_, YamlValue::Str(_)) => false,
        (YamlValue::Seq(_) | YamlValue::Map(_), _) | (_, YamlValue::Seq(_) | YamlValue::Map(_)) => {
            false
        }
        _ => a.scalar_text() == b.scalar_text(),
    }
}

fn remember(anchors: &mut HashMap<usize, YamlNode>, anchor: usize, node: YamlNode) -> YamlNode {
    if anchor != 0 {
        anchors.insert(anchor, node.clone());
    }
    node
}

fn count(node: &YamlNode) -> usize {
    match &node.value {
        YamlValue::Seq(items) => items.iter().map(count).sum::<usize>() + 1,
        YamlValue::Map(entries) => {
            entries
                .iter()
                .map(|(k, v)| count(k) + count(v))
                .sum::<usize>()
                + 1
        }
        _ => 1,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_positions_of_keys_and_values() {
        let node = parse_yaml("main: Main\ntrees:\n  Main:\n    Sleep: {msec: 5}\n").unwrap();
        let YamlValue::Map(entries) = &node.value else {
            panic!("{node:?}")
        };
        assert_eq!(entries[0].0.position, Position { line: 1, column: 1 });
        assert_eq!(entries[0].1.position, Position { line: 1, column: 7 });
        let YamlValue::Map(trees) = &entries[1].1.value else {
            panic!()
        };
        assert_eq!(trees[0].0.position, Position { line: 3, column: 3 });
        let YamlValue::Map(main) = &trees[0].1.value else {
            panic!()
        };
        let YamlValue::Map(ports) = &main[0].1.value else {
            panic!()
        };
        assert_eq!(ports[0].1.value, YamlValue::Int(5));
        assert_eq!(
            ports[0].1.position,
            Position {
                line: 4,
                column: 19
            }
        );
    }

    #[test]
    fn reports_syntax_errors_with_a_position() {
        let (pos, message) = parse_yaml("a: [1, 2\nb: 3\n").unwrap_err();
        assert!(pos.line >= 1, "{pos:?} {message}");
        assert!(!message.is_empty());
    }
}
