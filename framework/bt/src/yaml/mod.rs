//! YAML tree files: the spanned YAML reader, the file format, validation and the loader.
//!
//! # Why serde-saphyr's parser
//! serde_yaml is deprecated upstream and keeps no positions. The project's YAML stack is
//! serde-saphyr (typed assets use its `Spanned<T>`); trees have a dynamic shape (node types
//! are keys), so [`parse_yaml`] builds a generic [`YamlNode`] from the events of
//! serde-saphyr's parser (`granit_parser`), each of which carries its span. A serde visitor
//! wrapping every value in `Spanned` did the same at twice the cost. The loader itself reads
//! tree files from a borrowed arena (`yaml_arena`): the plain-subset reader builds it from the
//! text without copying strings, and the full parser's `YamlNode` tree is viewed the same way.
//! See the crate README.

mod diagnostic;
mod name;
mod node_check;
mod script_check;
mod subset_reader;
mod tree_builder;
mod tree_file;
mod tree_loader;
mod yaml_arena;
mod yaml_node;

pub(crate) use diagnostic::did_you_mean;
pub use diagnostic::{Diagnostic, LoadErrors};
pub use name::Name;
pub(crate) use name::NameTable;
pub use tree_file::{
    Attribute, ChildrenKey, FILE_KEYS, NodeAst, TreeFile, read_node, read_tree_file,
};
pub use tree_loader::TreeLoader;
pub use yaml_node::{Position, YamlNode, YamlValue, parse_full_yaml, parse_yaml};
