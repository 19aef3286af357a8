//! Built trees: nodes with their status, the tick and halt machinery, pre/post conditions.

mod node_hooks;
mod node_path;
// One concept per file, named after its type (docs/ARCHITECTURE.md, "Code layout"), even inside its namesake module.
#[allow(clippy::module_inception)]
mod tree;
mod tree_definitions;
mod tree_node;

pub(crate) use node_hooks::PreOutcome;
pub use node_hooks::{NodeHooks, POST_CONDITIONS, PRE_CONDITIONS};
pub use node_path::NodePath;
pub(crate) use node_path::PathBuffer;
pub use tree::{NodeInfo, Tree};
pub use tree_definitions::{SharedDefinitions, TreeDefinition, TreeDefinitions, subtree_target};
pub use tree_node::{NodeCounters, TreeNode};
pub(crate) use tree_node::{execute_tick, halt_node};
