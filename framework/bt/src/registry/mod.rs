//! The node registry and node models.

mod json_schema;
mod nearest;
mod node_model;
// One concept per file, named after its type (docs/ARCHITECTURE.md, "Code layout"), even inside its namesake module.
#[allow(clippy::module_inception)]
mod registry;
mod scripting_enum;

pub use nearest::nearest;
pub use node_model::{ChildCount, NodeModel};
pub(crate) use registry::Registration;
pub use registry::{BuildFn, Registry};
pub use scripting_enum::ScriptingEnum;
