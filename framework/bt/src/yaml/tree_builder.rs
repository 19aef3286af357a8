//! Instantiating a checked tree: behaviours, scopes, port slots, hooks, node paths.

use std::collections::BTreeMap;
use std::ops::Range;

use super::node_check::script_position;
use super::tree_file::NodeAst;
use super::{Diagnostic, Position};
use crate::blackboard::{Blackboard, ScopeId};
use crate::tree::{
    NodeCounters, NodeHooks, NodeInfo, NodePath, POST_CONDITIONS, PRE_CONDITIONS, PathBuffer,
    TreeNode,
};
use crate::{Behavior, NodeKind, PortBinder, PortSource, Registry, Script};

/// One tree definition of the file set.
pub(crate) struct TreeDef {
    pub file: usize,
    pub ast: NodeAst,
}

/// One file of the set.
pub(crate) struct SourceFile {
    pub display: String,
    pub source: String,
}

/// Builds nodes; collects diagnostics instead of stopping at the first.
pub(crate) struct TreeBuilder<'a> {
    pub registry: &'a Registry,
    pub trees: &'a BTreeMap<String, TreeDef>,
    pub files: &'a [SourceFile],
    pub blackboard: Blackboard,
    pub nodes: Vec<NodeInfo>,
    /// Every node's path, by node index, in one text ([`TreeBuilder::finish_paths`] puts
    /// them into `nodes`).
    pub paths: NodePaths,
    pub errors: Vec<Diagnostic>,
    /// Trees being instantiated, to refuse a subtree that contains itself.
    pub stack: Vec<String>,
    /// Every parsed script of the built nodes, for the type check after the build.
    pub scripts: Vec<super::script_check::PlacedScript<'a>>,
    /// The registry's answer for the last node type built.
    pub last_registration: super::name::LastLookup<'a, crate::registry::Registration>,
}

/// A SubTree's literal remapping as BehaviorTree.CPP 4.10 stores it: text that is wholly an
/// integer (no `.` or exponent) is an integer, else wholly a number a double, else the text
/// (`"0"` is the number 0, `"1;2;3"` and `" 1"` stay text), so the subtree's scripts compute
/// with it.
fn literal_value(text: &str) -> crate::Value {
    let numeric = text.bytes().any(|b| b.is_ascii_digit())
        && text
            .bytes()
            .all(|b| b.is_ascii_digit() || matches!(b, b'-' | b'+' | b'.' | b'e' | b'E'));
    if numeric {
        if !text.contains(['.', 'e', 'E'])
            && let Ok(i) = text.parse::<i64>()
        {
            return crate::Value::Int(i);
        }
        if let Ok(d) = text.parse::<f64>() {
            return crate::Value::Double(d);
        }
    }
    crate::Value::Str(text.to_string())
}

/// Stands in for a node that could not be built (its error is reported).
struct Failed;

impl Behavior for Failed {
    fn tick(
        &mut self,
        _prior: crate::Status,
        _children: &mut crate::Children<'_>,
        _ctx: &mut crate::TickContext<'_>,
    ) -> crate::Status {
        crate::Status::Failure
    }
}

/// The paths of the nodes being built.
#[derive(Default)]
pub(crate) struct NodePaths {
    buffer: PathBuffer,
    /// Where each node's path is in the buffer, by node index.
    ranges: Vec<Range<usize>>,
    /// What a node's path is until the build ends (one shared empty text).
    empty: NodePath,
}

impl<'a> TreeBuilder<'a> {
    /// Instantiates tree `name` in `scope`, its nodes' paths starting with `root`.
    pub fn build_tree(&mut self, name: &str, scope: ScopeId, root: &str) -> Option<TreeNode> {
        let path = self.paths.buffer.root(root);
        self.build_tree_at(name, scope, path)
    }

    /// Sets every built node's path in the node table: one text for all of them.
    pub fn finish_paths(&mut self) {
        let NodePaths { buffer, ranges, .. } = std::mem::take(&mut self.paths);
        let text = buffer.finish();
        for (info, range) in self.nodes.iter_mut().zip(ranges) {
            info.path = PathBuffer::path(&text, range);
        }
    }

    fn build_tree_at(
        &mut self,
        name: &str,
        scope: ScopeId,
        path: Range<usize>,
    ) -> Option<TreeNode> {
        let trees = self.trees;
        let def = trees.get(name)?;
        self.stack.push(name.to_string());
        let node = self.build_node(&def.ast, def.file, scope, path, 0);
        self.stack.pop();
        Some(node)
    }

    fn error(&mut self, file: usize, position: Position, message: String) {
        let display = self.files.get(file).map_or("?", |f| f.display.as_str());
        self.errors
            .push(Diagnostic::new(display, position, message));
    }

    fn placeholder(&mut self, id: u32) -> TreeNode {
        TreeNode {
            behavior: Box::new(Failed),
            children: Vec::new(),
            status: crate::Status::Idle,
            id,
            mark_running: false,
            hooks: None,
            counters: NodeCounters::default(),
        }
    }

    fn build_node(
        &mut self,
        ast: &'a NodeAst,
        file: usize,
        scope: ScopeId,
        parent: Range<usize>,
        index: usize,
    ) -> TreeNode {
        let label: &str = ast
            .attribute("name")
            .and_then(|a| match &a.value {
                PortSource::Literal(n) if !n.is_empty() => Some(n.as_str()),
                _ => None,
            })
            .unwrap_or(&ast.type_name);
        let path = self.paths.buffer.child(parent, label, index);
        let id = self.nodes.len() as u32;
        let subtree = ast.attribute("tree").and_then(|a| match &a.value {
            PortSource::Literal(n) if ast.type_name == "SubTree" => Some(n.clone()),
            _ => None,
        });
        // The path goes into the node table when the whole tree is built.
        self.nodes.push(NodeInfo {
            path: self.paths.empty.clone(),
            type_name: ast.type_name.clone(),
            subtree,
            scope,
        });
        self.paths.ranges.push(path.clone());
        self.instantiate(ast, file, scope, path, label, id)
    }

    /// Builds node `id` (already in the node table) and its children under `path`.
    fn instantiate(
        &mut self,
        ast: &'a NodeAst,
        file: usize,
        scope: ScopeId,
        path: Range<usize>,
        label: &str,
        id: u32,
    ) -> TreeNode {
        if !ast.valid {
            return self.placeholder(id);
        }
        let registry = self.registry;
        let Some(registration) = self
            .last_registration
            .get(&ast.type_name, |name| registry.registration(name))
        else {
            return self.placeholder(id);
        };
        let kind = registration.model.kind;
        let mut children = Vec::with_capacity(ast.children.len());
        let behavior: Box<dyn Behavior> = if kind == NodeKind::SubTree {
            match self.build_subtree(ast, file, scope, path) {
                Some(child) => {
                    children.push(child);
                    Box::new(crate::nodes::SubTree)
                }
                None => return self.placeholder(id),
            }
        } else {
            // The node's own ports before its children's, as BehaviorTree.CPP creates nodes:
            // which port declares an entry first decides its type.
            let build = registration.build.clone();
            let mut binder = PortBinder::new(
                label,
                &registration.model.ports,
                &ast.attributes,
                &mut self.blackboard,
                scope,
            );
            let behavior: Box<dyn Behavior> = match build(&mut binder) {
                Ok(b) => b,
                Err(e) => {
                    let position = e
                        .port
                        .as_deref()
                        .and_then(|p| ast.attribute(p))
                        .map_or(ast.position, |a| a.value_position);
                    self.error(file, position, e.message);
                    Box::new(Failed)
                }
            };
            for (i, child) in ast.children.iter().enumerate() {
                children.push(self.build_node(child, file, scope, path.clone(), i));
            }
            behavior
        };
        for attribute in &ast.attributes {
            if let Some(script) = &attribute.script {
                self.scripts.push(super::script_check::PlacedScript {
                    scope,
                    script,
                    file,
                    position: attribute.value_position,
                    attribute: &attribute.key,
                });
            }
        }
        let hooks = self.build_hooks(ast, file);
        TreeNode {
            behavior,
            children,
            status: crate::Status::Idle,
            id,
            mark_running: matches!(
                kind,
                NodeKind::Control | NodeKind::Decorator | NodeKind::SubTree
            ),
            hooks,
            counters: NodeCounters::default(),
        }
    }

    fn build_subtree(
        &mut self,
        ast: &'a NodeAst,
        file: usize,
        scope: ScopeId,
        path: Range<usize>,
    ) -> Option<TreeNode> {
        let tree = ast.attribute("tree")?;
        let PortSource::Literal(name) = &tree.value else {
            return None;
        };
        if self.stack.iter().any(|t| t == name) {
            let chain = format!("{} → {name}", self.stack.join(" → "));
            self.error(
                file,
                tree.value_position,
                format!(
                    "subtree `{name}` contains itself ({chain}): a tree cannot be its own subtree"
                ),
            );
            return None;
        }
        let autoremap = ast.attribute("_autoremap").is_some_and(|a| {
            matches!(&a.value, PortSource::Literal(t) if matches!(t.trim(), "true" | "True" | "TRUE" | "1"))
        });
        let child_scope = self.blackboard.add_scope(scope, autoremap);
        for attribute in &ast.attributes {
            let key = attribute.key.as_str();
            if matches!(key, "tree" | "_autoremap" | "name")
                || PRE_CONDITIONS.contains(&key)
                || POST_CONDITIONS.contains(&key)
            {
                continue;
            }
            match &attribute.value {
                PortSource::Entry(parent_key) => {
                    let parent_key = if parent_key == "=" {
                        key
                    } else {
                        parent_key.as_str()
                    };
                    self.blackboard.add_remap(child_scope, key, parent_key);
                }
                PortSource::Literal(text) => {
                    let value = attribute
                        .typed
                        .clone()
                        .unwrap_or_else(|| literal_value(text));
                    self.blackboard.set_local_literal(child_scope, key, value);
                }
            }
        }
        let name = name.clone();
        self.build_tree_at(&name, child_scope, path)
    }

    fn build_hooks(&mut self, ast: &NodeAst, file: usize) -> Option<Box<NodeHooks>> {
        let mut hooks = NodeHooks::default();
        for attribute in &ast.attributes {
            let key = attribute.key.as_str();
            if !(PRE_CONDITIONS.contains(&key) || POST_CONDITIONS.contains(&key)) {
                continue;
            }
            let PortSource::Literal(code) = &attribute.value else {
                continue;
            };
            if let Some(script) = &attribute.script {
                hooks.set(key, script.clone());
                continue;
            }
            match Script::parse(code) {
                Ok(script) => {
                    hooks.set(key, script);
                }
                Err(e) => {
                    let source = self.files.get(file).map_or("", |f| f.source.as_str());
                    let position =
                        script_position(source, attribute.value_position, code, e.offset);
                    self.error(file, position, format!("script in `{key}`: {}", e.message));
                }
            }
        }
        if hooks.is_empty() {
            None
        } else {
            Some(Box::new(hooks))
        }
    }
}
