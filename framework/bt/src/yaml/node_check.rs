//! Static checks of a node against its model: type, ports, literals, scripts, children.

use std::collections::BTreeMap;

use super::name::LastLookup;
use super::tree_file::{Attribute, ChildrenKey, NodeAst};
use super::{Diagnostic, Position, did_you_mean};
use crate::registry::nearest;
use crate::tree::{POST_CONDITIONS, PRE_CONDITIONS};
use crate::{ChildCount, NodeKind, NodeModel, Port, PortDirection, PortSource, Registry, Script};

/// What the checks need to know about one file.
pub(crate) struct FileContext<'a> {
    pub display: &'a str,
    pub source: &'a str,
}

/// Where a script error at byte `offset` of a scalar starting at `position` is.
pub(crate) fn script_position(
    source: &str,
    position: Position,
    script: &str,
    offset: usize,
) -> Position {
    let line = source
        .lines()
        .nth(position.line.saturating_sub(1) as usize)
        .unwrap_or("");
    let first = line.chars().nth(position.column.saturating_sub(1) as usize);
    let quoted = matches!(first, Some('"') | Some('\''));
    let offset = offset.min(script.len());
    let chars_before = script.get(..offset).map_or(offset, |s| s.chars().count()) as u32;
    Position {
        line: position.line,
        column: position.column + u32::from(quoted) + chars_before,
    }
}

/// Checks one node and its children, marking invalid nodes; every mistake goes to `errors`.
/// `last` remembers the registry's answer for the last type looked up.
pub(crate) fn check_node<'r>(
    ast: &mut NodeAst,
    file: &FileContext<'_>,
    registry: &'r Registry,
    trees: &BTreeMap<String, ()>,
    last: &mut LastLookup<'r, NodeModel>,
    errors: &mut Vec<Diagnostic>,
) {
    for child in &mut ast.children {
        check_node(child, file, registry, trees, last, errors);
    }
    if ast.type_name.is_empty() {
        return; // already reported by the reader
    }
    let Some(model) = last.get(&ast.type_name, |name| registry.model(name)) else {
        errors.push(Diagnostic::new(
            file.display,
            ast.position,
            format!(
                "unknown node `{}`{}",
                ast.type_name,
                did_you_mean(registry.suggest(&ast.type_name))
            ),
        ));
        ast.valid = false;
        return;
    };
    let before = errors.len();
    check_attributes(ast, model, file, trees, errors);
    check_children(ast, model, file, errors);
    check_reactive_children(ast, file, errors);
    if errors.len() > before {
        ast.valid = false;
    }
}

fn check_attributes(
    ast: &mut NodeAst,
    model: &NodeModel,
    file: &FileContext<'_>,
    trees: &BTreeMap<String, ()>,
    errors: &mut Vec<Diagnostic>,
) {
    let is_subtree = model.kind == NodeKind::SubTree;
    for attribute in &mut ast.attributes {
        let key = attribute.key.as_str();
        if key == "name" {
            continue;
        }
        if PRE_CONDITIONS.contains(&key) || POST_CONDITIONS.contains(&key) {
            match &attribute.value {
                PortSource::Literal(code) => {
                    attribute.script =
                        check_script(code, attribute.value_position, key, file, errors);
                }
                PortSource::Entry(_) => errors.push(Diagnostic::new(
                    file.display,
                    attribute.value_position,
                    format!("`{key}` takes a script, not a blackboard entry"),
                )),
            }
            continue;
        }
        let Some(port) = model.port(key) else {
            if is_subtree {
                continue; // any other key of a SubTree remaps one of the subtree's entries
            }
            errors.push(Diagnostic::new(
                file.display,
                attribute.key_position,
                unknown_port_message(key, model),
            ));
            continue;
        };
        check_port_value(attribute, port, model, trees, file, errors);
    }
    check_required_ports(ast, model, file, errors);
}

/// The message for an attribute that is no port of `model`: what its ports are, and the
/// nearest name.
fn unknown_port_message(key: &str, model: &NodeModel) -> String {
    let mut names: Vec<&str> = model.ports.iter().map(|p| p.name()).collect();
    names.push("name");
    names.extend(PRE_CONDITIONS);
    names.extend(POST_CONDITIONS);
    if model.children != ChildCount::None {
        names.push(if model.kind == NodeKind::Decorator {
            "child"
        } else {
            "children"
        });
    }
    let expected = if model.ports.is_empty() {
        "it has no ports".to_string()
    } else {
        format!(
            "its ports are {}",
            model
                .ports
                .iter()
                .map(|p| format!("`{}`", p.name()))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    format!(
        "unknown port `{key}` for `{}` ({expected}){}",
        model.name,
        did_you_mean(nearest(key, names))
    )
}

/// Checks the value given to `port`: an entry where one is allowed, a literal that parses to
/// the port's type (a script compiled, the subtree named known).
fn check_port_value(
    attribute: &mut Attribute,
    port: &Port,
    model: &NodeModel,
    trees: &BTreeMap<String, ()>,
    file: &FileContext<'_>,
    errors: &mut Vec<Diagnostic>,
) {
    let key = attribute.key.as_str();
    let is_subtree = model.kind == NodeKind::SubTree;
    match &attribute.value {
        PortSource::Entry(entry) => {
            if entry.is_empty() {
                errors.push(Diagnostic::new(
                    file.display,
                    attribute.value_position,
                    format!("port `{key}`: empty blackboard key `{{}}`; expected `{{name}}`"),
                ));
            } else if port.port_type().is_script() {
                errors.push(Diagnostic::new(
                    file.display,
                    attribute.value_position,
                    format!("port `{key}` takes a script, not a blackboard entry"),
                ));
            } else if is_subtree && key == "tree" {
                errors.push(Diagnostic::new(
                    file.display,
                    attribute.value_position,
                    "`tree` names the subtree literally (trees are built before they run), not through a blackboard entry",
                ));
            }
        }
        PortSource::Literal(text) => {
            if port.direction() == PortDirection::Out {
                errors.push(Diagnostic::new(
                    file.display,
                    attribute.value_position,
                    format!(
                        "output port `{key}` of `{}` must name a blackboard entry such as \"{{{key}}}\", found `{text}`",
                        model.name
                    ),
                ));
            } else if port.port_type().is_script() {
                let script = check_script(text, attribute.value_position, key, file, errors);
                attribute.script = script;
            } else if let Err(e) = port.port_type().check_literal(text) {
                errors.push(Diagnostic::new(
                    file.display,
                    attribute.value_position,
                    format!("port `{key}` of `{}`: {e}", model.name),
                ));
            }
            if is_subtree && key == "tree" && !trees.contains_key(text.as_str()) {
                errors.push(Diagnostic::new(
                    file.display,
                    attribute.value_position,
                    format!(
                        "missing subtree `{text}`: no tree of that name in `trees:` (or in the included files){}",
                        did_you_mean(nearest(text, trees.keys().map(String::as_str)))
                    ),
                ));
            }
        }
    }
}

/// Every required port of `model` that `ast` does not give is an error at the node.
fn check_required_ports(
    ast: &NodeAst,
    model: &NodeModel,
    file: &FileContext<'_>,
    errors: &mut Vec<Diagnostic>,
) {
    for port in &model.ports {
        if port.is_required() && ast.attribute(port.name()).is_none() {
            errors.push(Diagnostic::new(
                file.display,
                ast.position,
                format!(
                    "`{}` is missing its required port `{}` ({}{})",
                    model.name,
                    port.name(),
                    port.port_type().name(),
                    if port.describe().is_empty() {
                        String::new()
                    } else {
                        format!(": {}", port.describe())
                    }
                ),
            ));
        }
    }
}

fn check_script(
    code: &str,
    position: Position,
    what: &str,
    file: &FileContext<'_>,
    errors: &mut Vec<Diagnostic>,
) -> Option<Script> {
    match Script::parse(code) {
        Ok(script) => Some(script),
        Err(e) => {
            errors.push(Diagnostic::new(
                file.display,
                script_position(file.source, position, code, e.offset),
                format!("script in `{what}`: {}", e.message),
            ));
            None
        }
    }
}

fn check_children(
    ast: &NodeAst,
    model: &NodeModel,
    file: &FileContext<'_>,
    errors: &mut Vec<Diagnostic>,
) {
    let count = ast.children.len();
    let expected_key = match model.kind {
        NodeKind::Control => Some(ChildrenKey::Children),
        NodeKind::Decorator => Some(ChildrenKey::Child),
        _ => None,
    };
    match (expected_key, ast.children_key) {
        (None, Some((_, position))) => {
            errors.push(Diagnostic::new(
                file.display,
                position,
                format!(
                    "`{}` is {} {} and takes no children",
                    model.name,
                    article(model.kind),
                    model.kind
                ),
            ));
            return;
        }
        (Some(ChildrenKey::Children), Some((ChildrenKey::Child, position))) => {
            errors.push(Diagnostic::new(
                file.display,
                position,
                format!("`{}` is a control node: write its children as a list under `children:`, not `child:`", model.name),
            ));
            return;
        }
        (Some(ChildrenKey::Child), Some((ChildrenKey::Children, position))) => {
            errors.push(Diagnostic::new(
                file.display,
                position,
                format!(
                    "`{}` is a decorator: write its one child under `child:`, not `children:`",
                    model.name
                ),
            ));
            return;
        }
        _ => {}
    }
    if !model.children.allows(count) {
        let position = ast.children_key.map_or(ast.position, |(_, p)| p);
        let key = if model.kind == NodeKind::Decorator {
            "child"
        } else {
            "children"
        };
        errors.push(Diagnostic::new(
            file.display,
            position,
            format!(
                "`{}` takes {}, found {count}{}",
                model.name,
                model.children.expected(),
                if ast.children_key.is_none() {
                    format!(" (add `{key}:`)")
                } else {
                    String::new()
                }
            ),
        ));
    }
}

/// BehaviorTree.CPP refuses a `ReactiveSequence` with more than one `AsyncSequence` child:
/// the two would take turns halting each other.
fn check_reactive_children(ast: &NodeAst, file: &FileContext<'_>, errors: &mut Vec<Diagnostic>) {
    if ast.type_name != "ReactiveSequence" {
        return;
    }
    let mut asynchronous = ast
        .children
        .iter()
        .filter(|c| c.type_name == "AsyncSequence");
    if let (Some(_), Some(second)) = (asynchronous.next(), asynchronous.next()) {
        errors.push(Diagnostic::new(
            file.display,
            second.position,
            "a `ReactiveSequence` takes at most one `AsyncSequence` child (as in BehaviorTree.CPP): \
             the reactive node would halt one whenever the other runs; use a `Sequence` here",
        ));
    }
}

fn article(kind: NodeKind) -> &'static str {
    match kind {
        NodeKind::Action => "an",
        _ => "a",
    }
}
