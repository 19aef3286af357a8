//! A built tree: nodes, blackboard, resources, and the tick / halt entry points.

use std::time::Duration;

use super::{NodeCounters, SharedDefinitions, TreeNode, execute_tick, halt_node};
use crate::blackboard::{Blackboard, ScopeId};
use crate::context::RuntimeError;
use crate::observer::Observer;
use crate::{Resources, Status, TickContext};

/// What the tree knows about each node besides its behaviour.
#[derive(Clone, Debug)]
pub struct NodeInfo {
    /// `Main/Sequence[0]/RetryUntilSuccessful[1]/Sequence/Script[0]` (a slice of the text
    /// holding every path of the tree).
    pub path: super::NodePath,
    /// The node type (shared with the file's definition of the node).
    pub type_name: crate::yaml::Name,
    /// For a `SubTree` node, the name of the tree it runs.
    pub subtree: Option<String>,
    /// The blackboard scope it lives in.
    pub scope: ScopeId,
}

/// A tree ready to run, built by [`crate::TreeLoader`].
///
/// Drive it with an [`crate::Executor`], or tick it yourself with [`Tree::tick_once`].
pub struct Tree {
    pub(crate) root: TreeNode,
    pub(crate) nodes: Vec<NodeInfo>,
    pub(crate) blackboard: Blackboard,
    pub(crate) resources: Resources,
    pub(crate) errors: Vec<RuntimeError>,
    /// The definitions it was built from (set by the loader).
    pub(crate) definitions: Option<SharedDefinitions>,
    /// Whether the last tick asked to be followed at once by another.
    pub(crate) wake_up: bool,
}

impl Tree {
    pub(crate) fn new(root: TreeNode, nodes: Vec<NodeInfo>, blackboard: Blackboard) -> Tree {
        Tree {
            root,
            nodes,
            blackboard,
            resources: Resources::new(),
            errors: Vec::new(),
            definitions: None,
            wake_up: false,
        }
    }

    /// Ticks the root exactly once at world time `now`; `tick` is the tick number (1-based).
    ///
    /// A root that finished in an earlier tick is reset first, so the tree starts over (as
    /// BehaviorTree.CPP resets the root after a completed tick); its final status stays
    /// readable until then. Whether a node asked for the next tick to follow at once is
    /// [`Tree::wake_up_requested`] (BehaviorTree.CPP's `tickExactlyOnce`; the
    /// [`crate::Executor`] re-ticks at once, as `tickWhileRunning` does).
    pub fn tick_once(
        &mut self,
        tick: u64,
        now: Duration,
        observer: Option<&mut dyn Observer>,
    ) -> Status {
        self.wake_up = false;
        let mut ctx = TickContext {
            blackboard: &mut self.blackboard,
            resources: &self.resources,
            nodes: &self.nodes,
            observer: observer.map(|o| o as &mut dyn Observer),
            errors: &mut self.errors,
            wake_up: &mut self.wake_up,
            now,
            tick,
            node: 0,
        };
        if self.root.status.is_completed() {
            halt_node(&mut self.root, &mut ctx);
        }
        execute_tick(&mut self.root, &mut ctx)
    }

    /// Halts the whole tree: every Running node gets its halt (and `_onHalted`), and every
    /// node is reset to Idle.
    pub fn halt(&mut self, tick: u64, now: Duration, observer: Option<&mut dyn Observer>) {
        let mut ctx = TickContext {
            blackboard: &mut self.blackboard,
            resources: &self.resources,
            nodes: &self.nodes,
            observer: observer.map(|o| o as &mut dyn Observer),
            errors: &mut self.errors,
            wake_up: &mut self.wake_up,
            now,
            tick,
            node: 0,
        };
        halt_node(&mut self.root, &mut ctx);
        self.wake_up = false;
    }

    /// Whether a node asked, during the last [`Tree::tick_once`], for the next tick to
    /// follow at once ([`TickContext::request_wake_up`]).
    pub fn wake_up_requested(&self) -> bool {
        self.wake_up
    }

    /// The root's status.
    pub fn status(&self) -> Status {
        self.root.status
    }

    /// The blackboard.
    pub fn blackboard(&self) -> &Blackboard {
        &self.blackboard
    }

    /// The blackboard, to seed entries before a run.
    pub fn blackboard_mut(&mut self) -> &mut Blackboard {
        &mut self.blackboard
    }

    /// The resources nodes can fetch (a backend fills these before the run).
    pub fn resources(&self) -> &Resources {
        &self.resources
    }

    /// The resources, to insert handles.
    pub fn resources_mut(&mut self) -> &mut Resources {
        &mut self.resources
    }

    /// Runtime errors reported by nodes so far, oldest first.
    pub fn errors(&self) -> &[RuntimeError] {
        &self.errors
    }

    /// Every node's path, by node index.
    pub fn node_paths(&self) -> impl Iterator<Item = &str> {
        self.nodes.iter().map(|n| n.path.as_str())
    }

    /// What the tree knows about each node (path, type, scope), by node index.
    pub fn node_infos(&self) -> &[NodeInfo] {
        &self.nodes
    }

    /// The children of every node, by node index (a SubTree node's one child is the root of
    /// the tree it runs).
    pub fn node_children(&self) -> Vec<Vec<u32>> {
        let mut out = vec![Vec::new(); self.nodes.len()];
        fn walk(node: &TreeNode, out: &mut Vec<Vec<u32>>) {
            if let Some(slot) = out.get_mut(node.id as usize) {
                *slot = node.children.iter().map(|c| c.id).collect();
            }
            for child in &node.children {
                walk(child, out);
            }
        }
        walk(&self.root, &mut out);
        out
    }

    /// The tree definitions this tree was built from (`None` for a tree not built by
    /// [`crate::TreeLoader`]).
    pub fn definitions(&self) -> Option<&SharedDefinitions> {
        self.definitions.as_ref()
    }

    /// The definition each node was built from (its attributes as written), by node index;
    /// `None` for a tree not built by [`crate::TreeLoader`]. A SubTree node's child is the
    /// root of the tree it runs, so a tree used twice gives its nodes twice, as the built tree
    /// has them.
    pub fn node_asts(&self) -> Option<Vec<&crate::yaml::NodeAst>> {
        let definitions = self.definitions.as_deref()?;
        let main = definitions.tree(&definitions.main)?;
        let mut out = Vec::with_capacity(self.nodes.len());
        // The loader's order: a node, then its children (a SubTree's one child, the root of
        // its tree), depth first.
        fn walk<'d>(
            definitions: &'d super::TreeDefinitions,
            ast: &'d crate::yaml::NodeAst,
            out: &mut Vec<&'d crate::yaml::NodeAst>,
        ) {
            out.push(ast);
            match super::subtree_target(ast) {
                Some(name) => {
                    if let Some(tree) = definitions.tree(name) {
                        walk(definitions, &tree.root, out);
                    }
                }
                None => {
                    for child in &ast.children {
                        walk(definitions, child, out);
                    }
                }
            }
        }
        walk(definitions, &main.root, &mut out);
        // A tree whose build order differs (it cannot today) gives no table, not a wrong one.
        let same = out.len() == self.nodes.len()
            && out
                .iter()
                .zip(&self.nodes)
                .all(|(ast, info)| ast.type_name == info.type_name);
        same.then_some(out)
    }

    /// How many nodes the tree has.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// The root scope's entries that hold numbers, strings or booleans, sorted by key.
    pub fn root_entries(&self) -> std::collections::BTreeMap<String, serde_json::Value> {
        self.blackboard.scalar_entries(ScopeId::ROOT)
    }

    /// Every node's current status, in depth-first order, with its path.
    pub fn statuses(&self) -> Vec<(String, Status)> {
        let mut out = Vec::with_capacity(self.nodes.len());
        fn walk(node: &TreeNode, nodes: &[NodeInfo], out: &mut Vec<(String, Status)>) {
            let path = nodes
                .get(node.id as usize)
                .map_or_else(String::new, |n| n.path.to_string());
            out.push((path, node.status));
            for child in &node.children {
                walk(child, nodes, out);
            }
        }
        walk(&self.root, &self.nodes, &mut out);
        out
    }

    /// The status of the first node (depth-first) whose label, its `name:` or else its
    /// type, is `label`.
    pub fn status_of(&self, label: &str) -> Option<Status> {
        fn walk(node: &TreeNode, nodes: &[NodeInfo], label: &str) -> Option<Status> {
            let path = nodes.get(node.id as usize).map_or("", |n| n.path.as_str());
            let last = path.rsplit('/').next().unwrap_or("");
            let name = last.rsplit_once('[').map_or(last, |(n, _)| n);
            if name == label {
                return Some(node.status);
            }
            node.children.iter().find_map(|c| walk(c, nodes, label))
        }
        walk(&self.root, &self.nodes, label)
    }

    /// Every node's counters, in depth-first order, with its path.
    pub fn counters(&self) -> Vec<(String, NodeCounters)> {
        let mut out = Vec::with_capacity(self.nodes.len());
        fn walk(node: &TreeNode, nodes: &[NodeInfo], out: &mut Vec<(String, NodeCounters)>) {
            let path = nodes
                .get(node.id as usize)
                .map_or_else(String::new, |n| n.path.to_string());
            out.push((path, node.counters));
            for child in &node.children {
                walk(child, nodes, out);
            }
        }
        walk(&self.root, &self.nodes, &mut out);
        out
    }
}

impl std::fmt::Debug for Tree {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Tree")
            .field("nodes", &self.nodes.len())
            .field("status", &self.root.status)
            .field("errors", &self.errors.len())
            .finish()
    }
}

#[cfg(test)]
mod tests {
    use crate::{PortSource, Registry, TreeLoader};

    #[test]
    fn node_asts_follow_the_node_table_through_subtrees_used_twice() {
        let yaml = r#"
main: Main
trees:
  Main:
    Sequence:
      children:
        - SubTree: { tree: Wait, ms: "5" }
        - SubTree: { tree: Wait, ms: "{delay}" }
        - AlwaysSuccess
  Wait:
    Sleep: { msec: "{ms}" }
"#;
        let registry = Registry::with_builtins();
        let tree = TreeLoader::new(&registry)
            .load_str(yaml, "inline.yaml")
            .unwrap_or_else(|e| panic!("{e}"));
        let asts = tree.node_asts().expect("built by the loader");
        let types: Vec<&str> = asts.iter().map(|a| a.type_name.as_str()).collect();
        assert_eq!(
            types,
            [
                "Sequence",
                "SubTree",
                "Sleep",
                "SubTree",
                "Sleep",
                "AlwaysSuccess"
            ]
        );
        let infos: Vec<&str> = tree
            .node_infos()
            .iter()
            .map(|i| i.type_name.as_str())
            .collect();
        assert_eq!(types, infos);
        // The second SubTree's remap as written.
        let ms = asts[3].attribute("ms").map(|a| a.value.clone());
        assert!(matches!(ms, Some(PortSource::Entry(k)) if k == "delay"));
    }
}
