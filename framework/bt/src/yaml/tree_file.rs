//! The tree file format: `main`, `include`, `plugins`, `trees`, and nodes written as
//! one-key mappings (`Sequence: {children: [...]}`) or bare strings (`AlwaysSuccess`).

use super::yaml_arena::{Node, Value, YamlTree};
use super::{Diagnostic, Name, NameTable, Position, YamlNode, did_you_mean};
use crate::PortSource;

/// The top-level keys of a tree file.
pub const FILE_KEYS: [&str; 4] = ["main", "include", "plugins", "trees"];

/// One parsed file (before includes are followed).
#[derive(Debug, Default)]
pub struct TreeFile {
    /// `main:` and where it was written.
    pub main: Option<(String, Position)>,
    /// `include:` entries.
    pub includes: Vec<(String, Position)>,
    /// `plugins:` entries.
    pub plugins: Vec<(String, Position)>,
    /// `trees:` entries: name, position of the name, the root node.
    pub trees: Vec<(String, Position, NodeAst)>,
}

/// A node as written in the file.
#[derive(Clone, Debug)]
pub struct NodeAst {
    /// The node type (`Sequence`), shared with the other nodes of its file that name it.
    pub type_name: Name,
    /// Where the type is written.
    pub position: Position,
    /// Ports and attributes (`name`, `_skipIf`, ports, SubTree remaps), in file order.
    pub attributes: Vec<Attribute>,
    /// `children:` (controls) or `child:` (decorators).
    pub children: Vec<NodeAst>,
    /// Which key held the children, and where.
    pub children_key: Option<(ChildrenKey, Position)>,
    /// Whether the node passed the static checks (build only what passed).
    pub valid: bool,
}

/// `children:` or `child:`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChildrenKey {
    /// `children:`, a list.
    Children,
    /// `child:`, one node.
    Child,
}

/// One `key: value` of a node.
#[derive(Clone, Debug)]
pub struct Attribute {
    /// The key, shared with the other nodes of its file that write it.
    pub key: Name,
    /// Where the key is.
    pub key_position: Position,
    /// A literal or `{entry}`.
    pub value: PortSource,
    /// Where the value is.
    pub value_position: Position,
    /// The parsed script, for condition attributes (`_skipIf` …) and script ports, once
    /// validated.
    pub script: Option<crate::Script>,
    /// The literal's YAML type when it was an unquoted number or boolean (`42`, `3.14`,
    /// `true`): a SubTree literal keeps that type in the subtree's entry.
    pub typed: Option<crate::Value>,
}

impl NodeAst {
    /// The attribute `key`.
    pub fn attribute(&self, key: &str) -> Option<&Attribute> {
        self.attributes.iter().find(|a| a.key == key)
    }

    /// How many nodes this subtree of the file holds.
    pub fn count(&self) -> usize {
        1 + self.children.iter().map(NodeAst::count).sum::<usize>()
    }
}

/// Reads the top level of a file, collecting every mistake into `errors`.
pub fn read_tree_file(root: &YamlNode, file: &str, errors: &mut Vec<Diagnostic>) -> TreeFile {
    read_file_tree(YamlTree::from_node(root).root(), file, errors)
}

/// [`read_tree_file`] over the tree the loader reads (borrowed from the file's text).
pub(super) fn read_file_tree(
    root: Node<'_, '_>,
    file: &str,
    errors: &mut Vec<Diagnostic>,
) -> TreeFile {
    let mut out = TreeFile::default();
    let names = &mut NameTable::default();
    if !matches!(root.value(), Value::Map { .. }) {
        errors.push(Diagnostic::new(
            file,
            root.position(),
            format!(
                "expected a mapping with `main` and `trees`, found {}",
                root.describe()
            ),
        ));
        return out;
    }
    for (key, value) in root.entries() {
        let Some(name) = key.as_str() else {
            errors.push(Diagnostic::new(file, key.position(), "expected a key name"));
            continue;
        };
        match name {
            "main" => match value.as_str() {
                Some(m) => out.main = Some((m.to_string(), value.position())),
                None => errors.push(Diagnostic::new(
                    file,
                    value.position(),
                    format!("`main` names the tree to run: expected a tree name, found {}", value.describe()),
                )),
            },
            "include" | "plugins" => {
                let list = string_list(value, name, file, errors);
                if name == "include" {
                    out.includes = list;
                } else {
                    out.plugins = list;
                }
            }
            "trees" => match value.value() {
                Value::Map { .. } => {
                    for (tree_key, tree_node) in value.entries() {
                        match tree_key.as_str() {
                            Some(tree_name) => {
                                let ast = read_node_in(tree_node, file, errors, names);
                                out.trees.push((tree_name.to_string(), tree_key.position(), ast));
                            }
                            None => errors.push(Diagnostic::new(
                                file,
                                tree_key.position(),
                                "expected a tree name",
                            )),
                        }
                    }
                }
                _ => errors.push(Diagnostic::new(
                    file,
                    value.position(),
                    format!("`trees` maps tree names to nodes: expected a mapping, found {}", value.describe()),
                )),
            },
            other => errors.push(Diagnostic::new(
                file,
                key.position(),
                format!(
                    "unknown key `{other}` (expected one of `main`, `include`, `plugins`, `trees`){}",
                    did_you_mean(crate::registry::nearest(other, FILE_KEYS))
                ),
            )),
        }
    }
    out
}

fn string_list(
    value: Node<'_, '_>,
    key: &str,
    file: &str,
    errors: &mut Vec<Diagnostic>,
) -> Vec<(String, Position)> {
    match value.value() {
        Value::Seq { .. } => value
            .items()
            .filter_map(|item| match item.as_str() {
                Some(s) => Some((s.to_string(), item.position())),
                None => {
                    errors.push(Diagnostic::new(
                        file,
                        item.position(),
                        format!(
                            "`{key}` entries are file paths: expected a string, found {}",
                            item.describe()
                        ),
                    ));
                    None
                }
            })
            .collect(),
        Value::Str(s) => vec![(s.to_string(), value.position())],
        Value::Null => Vec::new(),
        _ => {
            errors.push(Diagnostic::new(
                file,
                value.position(),
                format!(
                    "`{key}` is a list of file paths, found {}",
                    value.describe()
                ),
            ));
            Vec::new()
        }
    }
}

fn invalid(position: Position) -> NodeAst {
    NodeAst {
        type_name: Name::default(),
        position,
        attributes: Vec::new(),
        children: Vec::new(),
        children_key: None,
        valid: false,
    }
}

/// Reads one node: a bare type name, or a one-key mapping from the type to its attributes.
pub fn read_node(node: &YamlNode, file: &str, errors: &mut Vec<Diagnostic>) -> NodeAst {
    read_node_in(
        YamlTree::from_node(node).root(),
        file,
        errors,
        &mut NameTable::default(),
    )
}

fn read_node_in(
    node: Node<'_, '_>,
    file: &str,
    errors: &mut Vec<Diagnostic>,
    names: &mut NameTable,
) -> NodeAst {
    match node.value() {
        Value::Str(type_name) => NodeAst {
            type_name: names.get(type_name),
            position: node.position(),
            attributes: Vec::new(),
            children: Vec::new(),
            children_key: None,
            valid: true,
        },
        Value::Map { len: 1, .. } => {
            let Some((key, body)) = node.entries().next() else {
                return invalid(node.position());
            };
            let Some(type_name) = key.as_str() else {
                errors.push(Diagnostic::new(
                    file,
                    key.position(),
                    "expected a node type name",
                ));
                return invalid(key.position());
            };
            let mut ast = NodeAst {
                type_name: names.get(type_name),
                position: key.position(),
                attributes: Vec::new(),
                children: Vec::new(),
                children_key: None,
                valid: true,
            };
            match body.value() {
                Value::Null => {}
                Value::Map { .. } => read_attributes(&mut ast, body, file, errors, names),
                _ => {
                    errors.push(Diagnostic::new(
                        file,
                        body.position(),
                        format!(
                            "expected the ports of `{type_name}` as a mapping (`port: value`), found {}",
                            body.describe()
                        ),
                    ));
                    ast.valid = false;
                }
            }
            ast
        }
        Value::Map { len, .. } if *len > 1 => {
            let names: Vec<String> = node
                .entries()
                .filter_map(|(k, _)| k.as_str().map(|s| format!("`{s}`")))
                .collect();
            let second = node
                .entries()
                .nth(1)
                .map_or(node.position(), |(k, _)| k.position());
            errors.push(Diagnostic::new(
                file,
                second,
                format!(
                    "a node is a mapping with one key, its type; found {} keys ({}): indent the ports under the type",
                    len,
                    names.join(", ")
                ),
            ));
            invalid(node.position())
        }
        _ => {
            errors.push(Diagnostic::new(
                file,
                node.position(),
                format!(
                    "expected a node (a type name, or `Type: {{ports}}`), found {}",
                    node.describe()
                ),
            ));
            invalid(node.position())
        }
    }
}

fn read_attributes(
    ast: &mut NodeAst,
    attrs: Node<'_, '_>,
    file: &str,
    errors: &mut Vec<Diagnostic>,
    names: &mut NameTable,
) {
    for (key, value) in attrs.entries() {
        let Some(name) = key.as_str() else {
            errors.push(Diagnostic::new(
                file,
                key.position(),
                "expected a port name",
            ));
            ast.valid = false;
            continue;
        };
        match name {
            "children" => {
                ast.children_key = Some((ChildrenKey::Children, key.position()));
                match value.value() {
                    Value::Seq { .. } => {
                        ast.children = value
                            .items()
                            .map(|i| read_node_in(i, file, errors, names))
                            .collect();
                    }
                    Value::Null => {}
                    _ => {
                        errors.push(Diagnostic::new(
                            file,
                            value.position(),
                            format!("`children` is a list of nodes, found {}", value.describe()),
                        ));
                        ast.valid = false;
                    }
                }
            }
            "child" => {
                ast.children_key = Some((ChildrenKey::Child, key.position()));
                ast.children = vec![read_node_in(value, file, errors, names)];
            }
            _ => match port_source(value) {
                Some(source) => ast.attributes.push(Attribute {
                    key: names.get(name),
                    key_position: key.position(),
                    value: source,
                    value_position: value.position(),
                    script: None,
                    typed: typed_scalar(value),
                }),
                None => {
                    errors.push(Diagnostic::new(
                        file,
                        value.position(),
                        format!(
                            "port `{name}` of `{}` takes a literal or \"{{key}}\", found {}",
                            ast.type_name,
                            value.describe()
                        ),
                    ));
                    ast.valid = false;
                }
            },
        }
    }
}

/// The value of an unquoted number or boolean.
fn typed_scalar(value: Node<'_, '_>) -> Option<crate::Value> {
    match *value.value() {
        Value::Int(i) => Some(crate::Value::Int(i)),
        Value::Float(f) => Some(crate::Value::Double(f)),
        Value::Bool(b) => Some(crate::Value::Bool(b)),
        _ => None,
    }
}

/// A scalar becomes a literal or an entry; an unquoted `{key}` (which YAML reads as a
/// one-entry flow mapping with no value) is accepted as the entry `key` too.
fn port_source(value: Node<'_, '_>) -> Option<PortSource> {
    match value.value() {
        Value::Map { len: 1, .. } => {
            let (key, entry_value) = value.entries().next()?;
            if *entry_value.value() != Value::Null {
                return None;
            }
            key.as_str()
                .map(|k| PortSource::Entry(k.trim().to_string()))
        }
        Value::Str(s) => Some(PortSource::from_text(s)),
        Value::Null => Some(PortSource::Literal(String::new())),
        _ => value.scalar_text().map(PortSource::Literal),
    }
}
