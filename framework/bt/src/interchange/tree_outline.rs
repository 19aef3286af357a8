//! The structure of a tree as tools show it: every node with its type, kind, attributes and
//! children, either of one tree definition as written (SubTrees are leaves that name their
//! tree) or of a built tree with every SubTree expanded (node ids are the built tree's).

use crate::tree::{TreeDefinitions, subtree_target};
use crate::yaml::NodeAst;
use crate::{NodeKind, PortSource, ScopeId, Tree};

/// One node of a [`TreeOutline`].
#[derive(Clone, Debug, PartialEq)]
pub struct OutlineNode {
    /// The node's index: in an expanded outline the built tree's node index (the
    /// BehaviorTree.CPP UID is this plus one), else the position in [`TreeOutline::nodes`].
    pub id: u32,
    /// The node type (`Sequence`, `Pick`).
    pub type_name: String,
    /// The type's role; `None` if the type has no model (never for a loaded tree).
    pub kind: Option<NodeKind>,
    /// The `name:` attribute, if given.
    pub name: Option<String>,
    /// What the node is called in paths: its `name:`, or else its type.
    pub label: String,
    /// Ports and attributes as written (`{key}` for an entry), `name` and a SubTree's `tree`
    /// left out.
    pub attributes: Vec<(String, String)>,
    /// Child ids, in order. A SubTree's child (expanded outline) is the root of its tree.
    pub children: Vec<u32>,
    /// The parent's id (`None` for the root).
    pub parent: Option<u32>,
    /// For a SubTree node, the tree it runs.
    pub subtree: Option<String>,
    /// The node's path (`Main/Sequence[0]/Pick[1]`), as in traces.
    pub path: String,
    /// The blackboard scope (expanded outlines; the root scope otherwise).
    pub scope: ScopeId,
}

/// One tree instance of an expanded outline: the main tree, or one SubTree node's tree.
#[derive(Clone, Debug, PartialEq)]
pub struct TreeInstance {
    /// The tree's name.
    pub tree: String,
    /// BehaviorTree.CPP's instance path: `""` for the main tree, else the parent instance's
    /// path, `/`, and the SubTree node's `name` or `ID::UID`.
    pub fullpath: String,
    /// The id of the instance's root node.
    pub root: u32,
    /// The SubTree node that runs it (`None` for the main tree).
    pub subtree_node: Option<u32>,
}

/// The nodes of a tree in depth-first order (a node before its children).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TreeOutline {
    /// The nodes; `nodes[i].id == i`.
    pub nodes: Vec<OutlineNode>,
    /// The tree instances, in the order their SubTree nodes come (main first).
    pub instances: Vec<TreeInstance>,
}

/// Why an outline could not be made.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum OutlineError {
    /// The tree was not built by the loader, so its definitions are unknown.
    #[error("the tree has no definitions (it was not loaded from a tree file)")]
    NoDefinitions,
    /// A tree is named that the file set does not define.
    #[error("no tree `{0}` in the file set")]
    UnknownTree(String),
    /// The definitions do not expand to the built tree (a bug, reported rather than hidden).
    #[error("the definitions expand to `{expected}` where the built tree has `{found}`")]
    Mismatch {
        /// The path the definitions give.
        expected: String,
        /// The built tree's path.
        found: String,
    },
}

impl TreeOutline {
    /// The built tree with every SubTree expanded, ids and paths those of `tree`.
    pub fn of_tree(tree: &Tree) -> Result<TreeOutline, OutlineError> {
        let definitions = tree.definitions().ok_or(OutlineError::NoDefinitions)?;
        let mut outline = TreeOutline::walk_definition(definitions, &definitions.main, true)?;
        let infos = tree.node_infos();
        if outline.nodes.len() != infos.len() {
            return Err(OutlineError::Mismatch {
                expected: format!("{} nodes", outline.nodes.len()),
                found: format!("{} nodes", infos.len()),
            });
        }
        for (node, info) in outline.nodes.iter_mut().zip(infos) {
            if node.path != info.path {
                return Err(OutlineError::Mismatch {
                    expected: node.path.clone(),
                    found: info.path.to_string(),
                });
            }
            node.scope = info.scope;
        }
        Ok(outline)
    }

    /// One tree definition as written: its SubTree nodes are leaves naming their tree.
    pub fn of_definition(
        definitions: &TreeDefinitions,
        name: &str,
    ) -> Result<TreeOutline, OutlineError> {
        TreeOutline::walk_definition(definitions, name, false)
    }

    /// Tree `name` of the definitions with every SubTree expanded, as a built tree rooted
    /// there would be (ids in build order; every node in the root scope, since nothing is
    /// built).
    pub fn of_definition_expanded(
        definitions: &TreeDefinitions,
        name: &str,
    ) -> Result<TreeOutline, OutlineError> {
        TreeOutline::walk_definition(definitions, name, true)
    }

    fn walk_definition(
        definitions: &TreeDefinitions,
        name: &str,
        expand: bool,
    ) -> Result<TreeOutline, OutlineError> {
        let def = definitions
            .tree(name)
            .ok_or_else(|| OutlineError::UnknownTree(name.to_string()))?;
        let mut walk = Walk {
            definitions,
            expand,
            outline: TreeOutline::default(),
        };
        walk.outline.instances.push(TreeInstance {
            tree: def.name.clone(),
            fullpath: String::new(),
            root: 0,
            subtree_node: None,
        });
        walk.node(&def.root, None, &def.name, 0, "");
        Ok(walk.outline)
    }

    /// The root node.
    pub fn root(&self) -> Option<&OutlineNode> {
        self.nodes.first()
    }

    /// The node with id `id`.
    pub fn node(&self, id: u32) -> Option<&OutlineNode> {
        self.nodes.get(id as usize)
    }

    /// The instance whose root is `id`, if `id` roots one.
    pub fn instance_rooted_at(&self, id: u32) -> Option<&TreeInstance> {
        self.instances.iter().find(|i| i.root == id)
    }
}

/// The text of an attribute value as BehaviorTree.CPP writes it: `{key}` for an entry.
pub fn attribute_text(value: &PortSource) -> String {
    match value {
        PortSource::Literal(text) => text.clone(),
        PortSource::Entry(key) => format!("{{{key}}}"),
    }
}

struct Walk<'a> {
    definitions: &'a TreeDefinitions,
    expand: bool,
    outline: TreeOutline,
}

impl Walk<'_> {
    /// Adds `ast` and (recursively) its children, as the loader builds them: the node, then
    /// its children in order; a SubTree node, then its tree's root. Returns the node's id.
    fn node(
        &mut self,
        ast: &NodeAst,
        parent: Option<u32>,
        parent_path: &str,
        index: usize,
        instance_path: &str,
    ) -> u32 {
        let name = ast.attribute("name").and_then(|a| match &a.value {
            PortSource::Literal(n) if !n.is_empty() => Some(n.clone()),
            _ => None,
        });
        let label = name.clone().unwrap_or_else(|| ast.type_name.to_string());
        let path = format!("{parent_path}/{label}[{index}]");
        let id = self.outline.nodes.len() as u32;
        let subtree = subtree_target(ast).map(str::to_string);
        let attributes = ast
            .attributes
            .iter()
            .filter(|a| a.key != "name" && !(subtree.is_some() && a.key == "tree"))
            .map(|a| (a.key.to_string(), attribute_text(&a.value)))
            .collect();
        self.outline.nodes.push(OutlineNode {
            id,
            type_name: ast.type_name.to_string(),
            kind: self.definitions.model(&ast.type_name).map(|m| m.kind),
            name: name.clone(),
            label,
            attributes,
            children: Vec::new(),
            parent,
            subtree: subtree.clone(),
            path: path.clone(),
            scope: ScopeId::ROOT,
        });
        let mut children = Vec::new();
        match (&subtree, self.expand) {
            (Some(tree), true) => {
                if let Some(def) = self.definitions.tree(tree) {
                    let segment = name.unwrap_or_else(|| format!("{tree}::{}", id + 1));
                    let fullpath = if instance_path.is_empty() {
                        segment
                    } else {
                        format!("{instance_path}/{segment}")
                    };
                    let at = self.outline.instances.len();
                    self.outline.instances.push(TreeInstance {
                        tree: tree.clone(),
                        fullpath: fullpath.clone(),
                        root: id + 1,
                        subtree_node: Some(id),
                    });
                    let root = self.node(&def.root, Some(id), &path, 0, &fullpath);
                    self.outline.instances[at].root = root;
                    children.push(root);
                }
            }
            _ => {
                for (i, child) in ast.children.iter().enumerate() {
                    children.push(self.node(child, Some(id), &path, i, instance_path));
                }
            }
        }
        self.outline.nodes[id as usize].children = children;
        id
    }
}
