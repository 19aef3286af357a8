//! A YAML tree that borrows its strings from the source text and keeps all its nodes in one
//! vector: what the tree file reader walks.
//!
//! The owned [`YamlNode`] tree allocated every scalar and every collection (about ten
//! allocations per behaviour-tree node, and as many frees when it was dropped), which was a
//! quarter of a 1000-node load. Here a scalar is a slice of the file (single-quoted scalars
//! with `''` are the only ones copied) and a collection is a range of the arena, so reading a
//! file costs two vectors in all. The full parser's [`YamlNode`] tree is viewed the same way
//! ([`YamlTree::from_node`], borrowing its strings), so one reader of the tree format serves
//! both.

use std::borrow::Cow;

use super::{Position, YamlNode, YamlValue};

/// A value of the arena. Collections name their contents by position in the arena.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Value<'a> {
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
    /// A string, borrowed from the source where it is written as it reads.
    Str(Cow<'a, str>),
    /// `len` items, at `first..first + len` of the arena.
    Seq { first: u32, len: u32 },
    /// `len` entries, at `first..first + 2 * len` of the arena: key, value, key, value…
    Map { first: u32, len: u32 },
}

/// One node of the arena: a value and where it starts.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Slot<'a> {
    pub value: Value<'a>,
    pub position: Position,
}

/// A whole document: the arena and its root.
#[derive(Debug, PartialEq)]
pub(crate) struct YamlTree<'a> {
    nodes: Vec<Slot<'a>>,
    root: usize,
}

/// Builds an arena bottom-up: the items of an open collection wait on `work` and move into
/// `nodes` together when it closes, so every collection is one contiguous range.
#[derive(Default)]
pub(crate) struct ArenaBuilder<'a> {
    pub nodes: Vec<Slot<'a>>,
    pub work: Vec<Slot<'a>>,
}

impl<'a> ArenaBuilder<'a> {
    /// A builder sized for about `nodes` nodes.
    pub fn with_capacity(nodes: usize) -> Self {
        ArenaBuilder {
            nodes: Vec::with_capacity(nodes),
            work: Vec::with_capacity(64),
        }
    }

    /// Moves the slots pushed on `work` since `start` into the arena: their range.
    pub fn close(&mut self, start: usize) -> (u32, u32) {
        let first = self.nodes.len();
        self.nodes.extend(self.work.drain(start..));
        let count = self.nodes.len() - first;
        (
            u32::try_from(first).unwrap_or(u32::MAX),
            u32::try_from(count).unwrap_or(u32::MAX),
        )
    }

    /// Ends the document with `root`.
    pub fn finish(mut self, root: Slot<'a>) -> YamlTree<'a> {
        self.nodes.push(root);
        YamlTree {
            root: self.nodes.len() - 1,
            nodes: self.nodes,
        }
    }

    fn push_owned(&mut self, node: &'a YamlNode) {
        let slot = self.slot_of(node);
        self.work.push(slot);
    }

    fn slot_of(&mut self, node: &'a YamlNode) -> Slot<'a> {
        let value = match &node.value {
            YamlValue::Null => Value::Null,
            YamlValue::Bool(b) => Value::Bool(*b),
            YamlValue::Int(i) => Value::Int(*i),
            YamlValue::UInt(u) => Value::UInt(*u),
            YamlValue::Float(f) => Value::Float(*f),
            YamlValue::Str(s) => Value::Str(Cow::Borrowed(s)),
            YamlValue::Seq(items) => {
                let start = self.work.len();
                items.iter().for_each(|i| self.push_owned(i));
                let (first, len) = self.close(start);
                Value::Seq { first, len }
            }
            YamlValue::Map(entries) => {
                let start = self.work.len();
                for (k, v) in entries {
                    self.push_owned(k);
                    self.push_owned(v);
                }
                let (first, len) = self.close(start);
                Value::Map {
                    first,
                    len: len / 2,
                }
            }
        };
        Slot {
            value,
            position: node.position,
        }
    }
}

impl<'a> YamlTree<'a> {
    /// The full parser's tree, viewed with borrowed strings.
    pub fn from_node(node: &'a YamlNode) -> YamlTree<'a> {
        let mut builder = ArenaBuilder::default();
        let root = builder.slot_of(node);
        builder.finish(root)
    }

    /// The root node.
    pub fn root(&self) -> Node<'_, 'a> {
        Node {
            arena: &self.nodes,
            index: self.root,
        }
    }

    /// Every node, to correct positions in place.
    pub fn slots_mut(&mut self) -> &mut [Slot<'a>] {
        &mut self.nodes
    }

    /// The same tree as owned [`YamlNode`]s.
    pub fn to_yaml_node(&self) -> YamlNode {
        self.root().to_yaml_node()
    }
}

/// A node of a [`YamlTree`].
#[derive(Clone, Copy)]
pub(crate) struct Node<'t, 'a> {
    arena: &'t [Slot<'a>],
    index: usize,
}

impl<'t, 'a> Node<'t, 'a> {
    fn at(self, index: u32) -> Node<'t, 'a> {
        Node {
            arena: self.arena,
            index: index as usize,
        }
    }

    /// The value.
    pub fn value(self) -> &'t Value<'a> {
        &self.arena[self.index].value
    }

    /// Where it starts.
    pub fn position(self) -> Position {
        self.arena[self.index].position
    }

    /// The string, if this is a string scalar.
    pub fn as_str(self) -> Option<&'t str> {
        match self.value() {
            Value::Str(s) => Some(s),
            _ => None,
        }
    }

    /// The items of a sequence (none for anything else).
    pub fn items(self) -> impl ExactSizeIterator<Item = Node<'t, 'a>> {
        let (first, len) = match *self.value() {
            Value::Seq { first, len } => (first, len),
            _ => (0, 0),
        };
        (first..first + len).map(move |i| self.at(i))
    }

    /// The entries of a mapping, in file order (none for anything else).
    pub fn entries(self) -> impl ExactSizeIterator<Item = (Node<'t, 'a>, Node<'t, 'a>)> {
        let (first, len) = match *self.value() {
            Value::Map { first, len } => (first, len),
            _ => (0, 0),
        };
        (0..len).map(move |i| (self.at(first + 2 * i), self.at(first + 2 * i + 1)))
    }

    /// The scalar as text (numbers and booleans rendered back), `None` for collections and
    /// null: as [`YamlNode::scalar_text`].
    pub fn scalar_text(self) -> Option<String> {
        match self.value() {
            Value::Bool(b) => Some(b.to_string()),
            Value::Int(i) => Some(i.to_string()),
            Value::UInt(u) => Some(u.to_string()),
            Value::Float(f) => Some(render_float(*f)),
            Value::Str(s) => Some(s.to_string()),
            Value::Null | Value::Seq { .. } | Value::Map { .. } => None,
        }
    }

    /// What kind of YAML value this is, for messages ("a sequence"): as
    /// [`YamlNode::describe`].
    pub fn describe(self) -> &'static str {
        match self.value() {
            Value::Null => "nothing",
            Value::Bool(_) => "a boolean",
            Value::Int(_) | Value::UInt(_) | Value::Float(_) => "a number",
            Value::Str(_) => "a string",
            Value::Seq { .. } => "a sequence",
            Value::Map { .. } => "a mapping",
        }
    }

    fn to_yaml_node(self) -> YamlNode {
        let value = match self.value() {
            Value::Null => YamlValue::Null,
            Value::Bool(b) => YamlValue::Bool(*b),
            Value::Int(i) => YamlValue::Int(*i),
            Value::UInt(u) => YamlValue::UInt(*u),
            Value::Float(f) => YamlValue::Float(*f),
            Value::Str(s) => YamlValue::Str(s.to_string()),
            Value::Seq { .. } => YamlValue::Seq(self.items().map(Node::to_yaml_node).collect()),
            Value::Map { .. } => YamlValue::Map(
                self.entries()
                    .map(|(k, v)| (k.to_yaml_node(), v.to_yaml_node()))
                    .collect(),
            ),
        };
        YamlNode {
            value,
            position: self.position(),
        }
    }
}

/// A real number as text: whole numbers keep a `.0` (`3.0`), as YAML wrote them.
pub(super) fn render_float(f: f64) -> String {
    if f.fract() == 0.0 && f.abs() < 1e15 {
        format!("{f:.1}")
    } else {
        f.to_string()
    }
}

/// The owned form of a scalar value (collections are never passed here).
pub(super) fn owned_scalar(value: Value<'_>) -> YamlValue {
    match value {
        Value::Null | Value::Seq { .. } | Value::Map { .. } => YamlValue::Null,
        Value::Bool(b) => YamlValue::Bool(b),
        Value::Int(i) => YamlValue::Int(i),
        Value::UInt(u) => YamlValue::UInt(u),
        Value::Float(f) => YamlValue::Float(f),
        Value::Str(s) => YamlValue::Str(s.into_owned()),
    }
}
