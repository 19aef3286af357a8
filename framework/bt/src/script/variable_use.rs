//! Which blackboard entries a script reads and writes, found without running it, so a tree
//! loader can check them against ports and other scripts before anything ticks.

use super::ast::{AssignOp, Expr, ExprId, Program};
use super::script_type::{ScriptType, infer};

/// How a script uses a name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Access {
    /// The value is read (`x + 1`, or the current value in `x += 1`). It may also be an enum
    /// name: only the environment knows.
    Read,
    /// `x := …`: the entry is created if it does not exist.
    Create,
    /// `x = …`, `x += …` and the other compound assignments: the entry must already exist.
    Write,
}

/// One use of a name in a script's source.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct VariableUse<'a> {
    /// The name as written (`count`, `@root_key`).
    pub name: &'a str,
    /// Byte offset of the name in the source.
    pub offset: usize,
    /// How it is used.
    pub access: Access,
    /// For `:=` and `=`, the type of the assigned value when it is known without running the
    /// script (`x := 0` gives `Int`, `x := y * 2` nothing); `None` for reads and compound
    /// assignments. A new entry takes this type; an existing one converts the value to its
    /// own type, or fails.
    pub value_type: Option<ScriptType>,
}

/// Appends the uses in expression `id` of `program` to `out` in evaluation order.
pub(super) fn collect<'a>(program: Program<'a>, id: ExprId, out: &mut Vec<VariableUse<'a>>) {
    match *program.node(id) {
        Expr::Literal(_) | Expr::Statement { .. } => {}
        Expr::Name { offset, len } => out.push(VariableUse {
            name: program.name(offset, len),
            offset,
            access: Access::Read,
            value_type: None,
        }),
        Expr::Unary { operand, .. } => collect(program, operand, out),
        Expr::Binary { lhs, rhs, .. } => {
            collect(program, lhs, out);
            collect(program, rhs, out);
        }
        Expr::Compare { first, link } => {
            collect(program, first, out);
            collect(program, link, out);
        }
        Expr::Link { operand, next, .. } => {
            collect(program, operand, out);
            if let Some(next) = next {
                collect(program, next, out);
            }
        }
        Expr::Ternary {
            condition,
            then,
            otherwise,
            ..
        } => {
            collect(program, condition, out);
            collect(program, then, out);
            collect(program, otherwise, out);
        }
        Expr::Assign {
            op,
            name_offset,
            name_len,
            value,
            ..
        } => {
            collect(program, value, out);
            let (name, offset) = (program.name(name_offset, name_len), name_offset);
            let compound = op.arithmetic().is_some();
            if compound {
                out.push(VariableUse {
                    name,
                    offset,
                    access: Access::Read,
                    value_type: None,
                });
            }
            let access = if op == AssignOp::Create {
                Access::Create
            } else {
                Access::Write
            };
            out.push(VariableUse {
                name,
                offset,
                access,
                value_type: if compound {
                    None
                } else {
                    infer(program, value)
                },
            });
        }
    }
}
