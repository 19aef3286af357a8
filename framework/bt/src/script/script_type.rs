//! The types a script value can have, and what can be known of them before running.

use super::ScriptValue;
use super::ast::{BinaryOp, Expr, ExprId, Program};

/// The type of a non-empty [`ScriptValue`], as a tree loader compares it with port types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ScriptType {
    /// [`ScriptValue::Int`]
    Int,
    /// [`ScriptValue::Double`]
    Double,
    /// [`ScriptValue::Str`]
    Str,
}

impl ScriptValue {
    /// The value's type; `None` for [`ScriptValue::Empty`].
    pub fn script_type(&self) -> Option<ScriptType> {
        match self {
            ScriptValue::Int(_) => Some(ScriptType::Int),
            ScriptValue::Double(_) => Some(ScriptType::Double),
            ScriptValue::Str(_) => Some(ScriptType::Str),
            ScriptValue::Empty => None,
        }
    }
}

/// The type `expr` evaluates to whenever it evaluates without error, if that is known
/// without reading any entry: literals, every computed number (a double, as in
/// BehaviorTree.CPP), and the text `..` or `+` makes of a string.
pub(super) fn infer(program: Program<'_>, id: ExprId) -> Option<ScriptType> {
    use ScriptType::*;
    match *program.node(id) {
        Expr::Literal(ref value) => value.script_type(),
        Expr::Name { .. } | Expr::Link { .. } | Expr::Statement { .. } => None,
        Expr::Unary { .. } | Expr::Compare { .. } => Some(Double),
        Expr::Binary { op, lhs, rhs, .. } => {
            let (l, r) = (infer(program, lhs), infer(program, rhs));
            let text = l == Some(Str) || r == Some(Str);
            match op {
                // Text with anything, or nothing at all (two numbers).
                BinaryOp::Concat => text.then_some(Str),
                // Two strings join; two numbers add; a name may be either.
                BinaryOp::Add if text => Some(Str),
                BinaryOp::Add => (l.is_some() && r.is_some()).then_some(Double),
                _ => Some(Double),
            }
        }
        Expr::Ternary {
            then, otherwise, ..
        } => {
            let t = infer(program, then);
            if t == infer(program, otherwise) {
                t
            } else {
                None
            }
        }
        // An assignment yields the stored value, converted to the type the entry already has,
        // which only the environment knows.
        Expr::Assign { .. } => None,
    }
}
