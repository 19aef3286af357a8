//! Load-time check of script assignments against the types ports declared for entries:
//! `pose := 3` where a node reads `{pose}` as a pose (a type with no literal form, which
//! neither a number nor a string can become) is a mistake known before the run. A script
//! may store any number or string in an entry a port declared otherwise, as in
//! BehaviorTree.CPP: the port converts it when it reads (`ms := true` for a u64 port reads
//! as 1), so those are not checked here.

use super::node_check::script_position;
use super::tree_builder::SourceFile;
use super::{Diagnostic, Position};
use crate::Script;
use crate::blackboard::{Blackboard, ScopeId};
use crate::port::ValueKind;
use crate::script::{Access, ScriptType};

/// One script of the built tree, with where it was written (borrowed from the checked
/// trees: a tree of scripts would otherwise copy each attribute's name once more).
pub(crate) struct PlacedScript<'a> {
    pub scope: ScopeId,
    pub script: &'a Script,
    pub file: usize,
    pub position: Position,
    pub attribute: &'a str,
}

fn describe(t: ScriptType) -> &'static str {
    match t {
        ScriptType::Int => "an integer",
        ScriptType::Double => "a number",
        ScriptType::Str => "a string",
    }
}

/// Whether a value of type `t` stored in an entry declared `kind` can never be read back by
/// the port that declared it: a type with no literal form takes neither numbers nor text.
fn conflicts(_t: ScriptType, kind: ValueKind, parses_strings: bool) -> bool {
    matches!(kind, ValueKind::Other(_)) && !parses_strings
}

/// Reports every assignment whose value's type cannot go into the entry it names.
pub(crate) fn check_script_types(
    scripts: &[PlacedScript<'_>],
    blackboard: &Blackboard,
    files: &[SourceFile],
    errors: &mut Vec<Diagnostic>,
) {
    let mut uses = Vec::new();
    for placed in scripts {
        uses.clear();
        placed.script.variables_into(&mut uses);
        for var in uses.iter().copied() {
            let (Some(t), Access::Create | Access::Write) = (var.value_type, var.access) else {
                continue;
            };
            let Some(slot) = blackboard.find(placed.scope, var.name) else {
                continue;
            };
            let (kind, type_name, parses) = blackboard.declared_type(slot);
            if conflicts(t, kind, parses) {
                let file = files.get(placed.file);
                let source = file.map_or("", |f| f.source.as_str());
                let position =
                    script_position(source, placed.position, placed.script.source(), var.offset);
                errors.push(Diagnostic::new(
                    file.map_or("?", |f| f.display.as_str()),
                    position,
                    format!(
                        "script in `{}`: assigns {} to `{}`, a blackboard entry of type {type_name} (declared by a port), which has no literal form: only a node can write it",
                        placed.attribute,
                        describe(t),
                        var.name
                    ),
                ));
            }
        }
    }
}
