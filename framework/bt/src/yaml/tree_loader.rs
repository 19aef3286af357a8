//! Loading tree files: includes, plugins, validation against the registry, instantiation.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::NodeAst;
use super::name::LastLookup;
use super::node_check::{FileContext, check_node};
use super::subset_reader::read_common_subset;
use super::tree_builder::{SourceFile, TreeBuilder, TreeDef};
use super::tree_file::{TreeFile, read_file_tree};
use super::yaml_arena::YamlTree;
use super::{Diagnostic, LoadErrors, Position, did_you_mean, parse_full_yaml};
use crate::blackboard::{Blackboard, ScopeId};
use crate::plugin::{env_plugin_path, find_plugin};
use crate::tree::{TreeDefinition, TreeDefinitions};
use crate::{NodeModel, Registry, Tree};

/// Loads, validates and builds trees from YAML files.
///
/// Every mistake of every file is collected (see [`LoadErrors`]); nothing is built from a
/// file set with errors. Plugins named in `plugins:` are looked up in the tree file's
/// directory, then the directories given with [`TreeLoader::plugin_dir`], then
/// `TIGHTPACK_PLUGIN_PATH`; never the working directory by accident.
pub struct TreeLoader {
    registry: Registry,
    plugin_dirs: Vec<PathBuf>,
    /// Validating: a file without `main:` is a library of trees, each checked on its own.
    library: bool,
    /// The tree to build when the file set names no `main:` ([`TreeLoader::main_tree`]).
    fallback_main: Option<String>,
}

struct FileSet {
    files: Vec<SourceFile>,
    dirs: Vec<PathBuf>,
    trees: BTreeMap<String, TreeDef>,
    main: Option<(String, usize, Position)>,
    plugins: Vec<(String, usize, Position)>,
    errors: Vec<Diagnostic>,
    /// A file was not valid YAML: its trees are unknown, so `main` is not checked.
    unparsed: bool,
    /// For each included file, the `include:` entry that first pulled it in (`FILE:LINE:COLUMN`).
    included_from: BTreeMap<String, String>,
}

impl TreeLoader {
    /// A loader over a copy of `registry` (plugins loaded by trees are added to the copy).
    pub fn new(registry: &Registry) -> Self {
        TreeLoader {
            registry: registry.clone(),
            plugin_dirs: Vec::new(),
            library: false,
            fallback_main: None,
        }
    }

    /// Builds `name` from a file set without `main:` (a library of subtrees, which `tightpack
    /// draw` and `tightpack export` open with `--tree NAME`); a file's own `main:` still wins.
    pub fn main_tree(mut self, name: impl Into<String>) -> Self {
        self.fallback_main = Some(name.into());
        self
    }

    /// Adds a plugin search directory (after the tree file's own directory).
    pub fn plugin_dir(mut self, dir: impl Into<PathBuf>) -> Self {
        self.plugin_dirs.push(dir.into());
        self
    }

    /// The registry, with the plugins loaded so far.
    pub fn registry(&self) -> &Registry {
        &self.registry
    }

    /// Loads and builds the tree file at `path`.
    pub fn load_file(&mut self, path: &Path) -> Result<Tree, LoadErrors> {
        let display = path.display().to_string();
        let source = match std::fs::read_to_string(path) {
            Ok(s) => s,
            Err(e) => {
                return Err(LoadErrors(vec![Diagnostic::new(
                    &display,
                    Position { line: 1, column: 1 },
                    format!("cannot read the tree file: {e}"),
                )]));
            }
        };
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        self.load(source, display, dir, Some(path))
    }

    /// Loads and builds a tree from text; `name` is used in messages, and `include:` paths
    /// are relative to `name`'s directory.
    pub fn load_str(&mut self, text: &str, name: &str) -> Result<Tree, LoadErrors> {
        let dir = Path::new(name)
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        self.load(text.to_string(), name.to_string(), dir, None)
    }

    /// Validates a file without keeping the tree: the diagnostics (empty when valid).
    ///
    /// A file without `main:` and with several trees is a library of subtrees (meant to be
    /// included): every tree is built on its own, and no `main` is asked for.
    pub fn validate_file(&mut self, path: &Path) -> Vec<Diagnostic> {
        self.library = true;
        let result = self.load_file(path);
        self.library = false;
        match result {
            Ok(_) => Vec::new(),
            Err(e) => e.0,
        }
    }

    fn load(
        &mut self,
        source: String,
        display: String,
        dir: PathBuf,
        path: Option<&Path>,
    ) -> Result<Tree, LoadErrors> {
        let mut set = FileSet {
            files: Vec::new(),
            dirs: Vec::new(),
            trees: BTreeMap::new(),
            main: None,
            plugins: Vec::new(),
            errors: Vec::new(),
            unparsed: false,
            included_from: BTreeMap::new(),
        };
        let canonical = path.and_then(|p| p.canonicalize().ok());
        let mut stack: Vec<(PathBuf, String)> = Vec::new();
        if let Some(c) = canonical {
            stack.push((c, display.clone()));
        }
        gather(&mut set, source, display, dir, true, &mut stack);
        self.load_plugins(&mut set);
        let tree = self.check_and_build(&mut set);
        let mut errors = std::mem::take(&mut set.errors);
        if errors.is_empty()
            && let Some(tree) = tree
        {
            return Ok(tree);
        }
        for error in &mut errors {
            name_the_include(error, &set.included_from);
        }
        errors.sort();
        errors.dedup();
        Err(LoadErrors(errors))
    }

    fn load_plugins(&mut self, set: &mut FileSet) {
        let plugins = std::mem::take(&mut set.plugins);
        for (name, file, position) in plugins {
            let mut search = vec![set.dirs[file].clone()];
            if search[0].as_os_str().is_empty() {
                search[0] = PathBuf::from(".");
            }
            search.extend(self.plugin_dirs.iter().cloned());
            search.extend(env_plugin_path());
            let result = find_plugin(&name, &search).and_then(|f| self.registry.load_plugin(&f));
            if let Err(e) = result {
                set.errors.push(Diagnostic::new(
                    &set.files[file].display,
                    position,
                    e.to_string(),
                ));
            }
        }
    }

    fn check_and_build(&self, set: &mut FileSet) -> Option<Tree> {
        let names: BTreeMap<String, ()> = set.trees.keys().map(|k| (k.clone(), ())).collect();
        let mut errors = Vec::new();
        let mut last = LastLookup::new();
        for def in set.trees.values_mut() {
            let file = &set.files[def.file];
            let ctx = FileContext {
                display: &file.display,
                source: &file.source,
            };
            check_node(
                &mut def.ast,
                &ctx,
                &self.registry,
                &names,
                &mut last,
                &mut errors,
            );
        }
        set.errors.append(&mut errors);
        if set.unparsed {
            return None;
        }
        let main = match &set.main {
            Some((name, file, position)) => {
                if set.trees.is_empty() {
                    set.errors.push(Diagnostic::new(
                        &set.files[*file].display,
                        *position,
                        format!(
                            "`main` names `{name}`, but there is no `trees:` section: add `trees:` with `{name}:` under it"
                        ),
                    ));
                    return None;
                }
                if !set.trees.contains_key(name) {
                    set.errors.push(Diagnostic::new(
                        &set.files[*file].display,
                        *position,
                        format!(
                            "`main` names `{name}`, which is not in `trees:`{}",
                            did_you_mean(crate::registry::nearest(
                                name,
                                names.keys().map(String::as_str)
                            ))
                        ),
                    ));
                    return None;
                }
                name.clone()
            }
            None if set.trees.len() == 1 => set.trees.keys().next()?.clone(),
            None if self.fallback_main.is_some() && !self.library => {
                let name = self.fallback_main.clone()?;
                if !set.trees.contains_key(&name) {
                    let file = set.files.first()?;
                    set.errors.push(Diagnostic::new(
                        &file.display,
                        Position { line: 1, column: 1 },
                        format!(
                            "no tree `{name}` in `trees:`{}",
                            did_you_mean(crate::registry::nearest(
                                &name,
                                names.keys().map(String::as_str)
                            ))
                        ),
                    ));
                    return None;
                }
                name
            }
            None if self.library => {
                self.check_library(set);
                return None;
            }
            None => {
                if let Some(file) = set.files.first() {
                    set.errors.push(Diagnostic::new(
                        &file.display,
                        Position { line: 1, column: 1 },
                        format!(
                            "missing `main:`: name the tree to run (one of {})",
                            names
                                .keys()
                                .map(|k| format!("`{k}`"))
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    ));
                }
                return None;
            }
        };
        // The main tree's node count sizes the node table (subtrees may add to it): growing
        // it step by step copied it several times.
        let nodes = set.trees.get(&main).map_or(0, |d| d.ast.count());
        let mut builder = TreeBuilder {
            registry: &self.registry,
            trees: &set.trees,
            files: &set.files,
            blackboard: self.blackboard(),
            nodes: Vec::with_capacity(nodes),
            errors: Vec::new(),
            paths: Default::default(),
            stack: Vec::new(),
            scripts: Vec::new(),
            last_registration: LastLookup::new(),
        };
        let root = builder.build_tree(&main, ScopeId::ROOT, &main);
        builder.finish_paths();
        let TreeBuilder {
            blackboard,
            nodes,
            mut errors,
            scripts,
            ..
        } = builder;
        super::script_check::check_script_types(&scripts, &blackboard, &set.files, &mut errors);
        set.errors.extend(errors);
        let mut tree = Tree::new(root?, nodes, blackboard);
        // The definitions take the checked trees over: nothing reads them after the build.
        let trees = std::mem::take(&mut set.trees);
        let definitions = self.definitions(trees, &set.files, main);
        tree.definitions = Some(std::sync::Arc::new(definitions));
        Some(tree)
    }

    /// The file set's trees as written, in file order, with the models of the types used.
    fn definitions(
        &self,
        trees: BTreeMap<String, TreeDef>,
        files: &[SourceFile],
        main: String,
    ) -> TreeDefinitions {
        let mut trees: Vec<(usize, TreeDefinition)> = trees
            .into_iter()
            .map(|(name, def)| {
                let definition = TreeDefinition {
                    name,
                    file: files[def.file].display.clone(),
                    root: def.ast,
                };
                (def.file, definition)
            })
            .collect();
        trees.sort_by_key(|(file, d)| (*file, d.root.position));
        let mut models = BTreeMap::new();
        fn collect(node: &NodeAst, registry: &Registry, out: &mut BTreeMap<String, NodeModel>) {
            if !out.contains_key(node.type_name.as_str())
                && let Some(model) = registry.model(&node.type_name)
            {
                out.insert(node.type_name.to_string(), model.clone());
            }
            for child in &node.children {
                collect(child, registry, out);
            }
        }
        for (_, d) in &trees {
            collect(&d.root, &self.registry, &mut models);
        }
        TreeDefinitions {
            main,
            trees: trees.into_iter().map(|(_, d)| d).collect(),
            models,
        }
    }
}

impl TreeLoader {
    /// An empty blackboard that knows the registry's scripting enums.
    fn blackboard(&self) -> Blackboard {
        let mut blackboard = Blackboard::new();
        blackboard.set_enums(self.registry.scripting_enums.clone());
        blackboard
    }

    /// Builds every tree of a library file in its own scope, for the build-time checks.
    fn check_library(&self, set: &mut FileSet) {
        let mut builder = TreeBuilder {
            registry: &self.registry,
            trees: &set.trees,
            files: &set.files,
            blackboard: self.blackboard(),
            nodes: Vec::new(),
            errors: Vec::new(),
            paths: Default::default(),
            stack: Vec::new(),
            scripts: Vec::new(),
            last_registration: LastLookup::new(),
        };
        let names: Vec<String> = set.trees.keys().cloned().collect();
        for name in names {
            let scope = builder.blackboard.add_scope(ScopeId::ROOT, false);
            let _ = builder.build_tree(&name, scope, &name);
        }
        let TreeBuilder {
            blackboard,
            mut errors,
            scripts,
            ..
        } = builder;
        super::script_check::check_script_types(&scripts, &blackboard, &set.files, &mut errors);
        set.errors.extend(errors);
    }
}

/// Appends to an error in an included file the `include:` line (and its includer's, up to
/// the root file) that pulled the file in: the file may not be the one the user ran.
fn name_the_include(error: &mut Diagnostic, included_from: &BTreeMap<String, String>) {
    let mut file = error.file.as_str();
    let mut chain = Vec::new();
    while let Some(at) = included_from.get(file) {
        if chain.len() > included_from.len() {
            break;
        }
        chain.push(format!("included at {at}"));
        file = at.rsplitn(3, ':').nth(2).unwrap_or("");
    }
    if !chain.is_empty() {
        error.message = format!("{} ({})", error.message, chain.join(", "));
    }
}

/// Reads a file's text into its trees, `None` (with the error) when it is not valid YAML.
/// The plain-subset reader's tree borrows the text; other files go through the full parser
/// and are read from a view of its tree.
fn read_file(source: &str, display: &str, errors: &mut Vec<Diagnostic>) -> Option<TreeFile> {
    if let Some(tree) = read_common_subset(source) {
        return Some(read_file_tree(tree.root(), display, errors));
    }
    match parse_full_yaml(source) {
        Ok(root) => Some(read_file_tree(
            YamlTree::from_node(&root).root(),
            display,
            errors,
        )),
        Err((position, message)) => {
            errors.push(Diagnostic::new(
                display,
                position,
                format!("invalid YAML: {message}"),
            ));
            None
        }
    }
}

/// Reads one file and, recursively, its includes. `stack` holds the files being read, to
/// refuse include cycles.
fn gather(
    set: &mut FileSet,
    source: String,
    display: String,
    dir: PathBuf,
    is_root: bool,
    stack: &mut Vec<(PathBuf, String)>,
) {
    let index = set.files.len();
    let parsed = read_file(&source, &display, &mut set.errors);
    set.files.push(SourceFile {
        display: display.clone(),
        source,
    });
    set.dirs.push(dir.clone());
    let Some(file) = parsed else {
        set.unparsed = true;
        return;
    };
    if is_root {
        set.main = file.main.map(|(m, p)| (m, index, p));
    }
    for (name, position) in file.plugins {
        set.plugins.push((name, index, position));
    }
    for (name, position, ast) in file.trees {
        if let Some(existing) = set.trees.get(&name) {
            let other = &set.files[existing.file].display;
            set.errors.push(Diagnostic::new(
                &display,
                position,
                format!(
                    "tree `{name}` is defined twice (also at {other}:{}:{})",
                    existing.ast.position.line, existing.ast.position.column
                ),
            ));
            continue;
        }
        set.trees.insert(name, TreeDef { file: index, ast });
    }
    for (include, position) in file.includes {
        let path = dir.join(&include);
        let include_display = path.display().to_string();
        let canonical = match path.canonicalize() {
            Ok(c) => c,
            Err(e) => {
                set.errors.push(Diagnostic::new(
                    &display,
                    position,
                    format!("cannot include `{include}` ({include_display}): {e}"),
                ));
                continue;
            }
        };
        if let Some(start) = stack.iter().position(|(c, _)| *c == canonical) {
            let mut chain: Vec<&str> = stack[start..].iter().map(|(_, d)| d.as_str()).collect();
            chain.push(&include_display);
            set.errors.push(Diagnostic::new(
                &display,
                position,
                format!("include cycle: {}", chain.join(" → ")),
            ));
            continue;
        }
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) => {
                set.errors.push(Diagnostic::new(
                    &display,
                    position,
                    format!("cannot read `{include}`: {e}"),
                ));
                continue;
            }
        };
        let include_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        set.included_from
            .entry(include_display.clone())
            .or_insert_with(|| format!("{display}:{}:{}", position.line, position.column));
        stack.push((canonical, include_display.clone()));
        gather(set, text, include_display, include_dir, false, stack);
        stack.pop();
    }
}
