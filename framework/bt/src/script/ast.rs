//! The parsed form of a script: an expression tree per statement.
//!
//! Every node that can fail at run time keeps the byte offset of its operator or name, so an
//! evaluation error points at the right place in the source.

use super::ScriptValue;

/// A prefix operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum UnaryOp {
    /// `-x`
    Negate,
    /// `~x`, bitwise complement of an integer
    Complement,
    /// `!x`
    Not,
}

/// An infix operator other than comparisons and assignments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum BinaryOp {
    Add,
    Sub,
    Mul,
    Div,
    /// `..`, string concatenation
    Concat,
    BitAnd,
    BitOr,
    BitXor,
    /// `&&` (both operands are evaluated, as in BehaviorTree.CPP)
    And,
    /// `||` (both operands are evaluated, as in BehaviorTree.CPP)
    Or,
}

impl BinaryOp {
    /// The operator as written, for messages.
    pub(super) fn symbol(self) -> &'static str {
        match self {
            BinaryOp::Add => "+",
            BinaryOp::Sub => "-",
            BinaryOp::Mul => "*",
            BinaryOp::Div => "/",
            BinaryOp::Concat => "..",
            BinaryOp::BitAnd => "&",
            BinaryOp::BitOr => "|",
            BinaryOp::BitXor => "^",
            BinaryOp::And => "&&",
            BinaryOp::Or => "||",
        }
    }
}

/// A comparison operator; comparisons chain (`1 < x < 3`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum CompareOp {
    Eq,
    Ne,
    Lt,
    Gt,
    Le,
    Ge,
}

impl CompareOp {
    /// The operator as written, for messages.
    pub(super) fn symbol(self) -> &'static str {
        match self {
            CompareOp::Eq => "==",
            CompareOp::Ne => "!=",
            CompareOp::Lt => "<",
            CompareOp::Gt => ">",
            CompareOp::Le => "<=",
            CompareOp::Ge => ">=",
        }
    }
}

/// An assignment operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum AssignOp {
    /// `:=` creates the entry if needed
    Create,
    /// `=` needs an existing entry
    Set,
    /// `+=`
    Add,
    /// `-=`
    Sub,
    /// `*=`
    Mul,
    /// `/=`
    Div,
}

impl AssignOp {
    /// The operator as written, for messages.
    pub(super) fn symbol(self) -> &'static str {
        match self {
            AssignOp::Create => ":=",
            AssignOp::Set => "=",
            AssignOp::Add => "+=",
            AssignOp::Sub => "-=",
            AssignOp::Mul => "*=",
            AssignOp::Div => "/=",
        }
    }

    /// The arithmetic a compound assignment performs (`+=` adds), `None` for `:=` and `=`.
    pub(super) fn arithmetic(self) -> Option<BinaryOp> {
        match self {
            AssignOp::Create | AssignOp::Set => None,
            AssignOp::Add => Some(BinaryOp::Add),
            AssignOp::Sub => Some(BinaryOp::Sub),
            AssignOp::Mul => Some(BinaryOp::Mul),
            AssignOp::Div => Some(BinaryOp::Div),
        }
    }
}

/// The index of an expression node in its script's node vector.
pub(super) type ExprId = u32;

/// One expression node. A script keeps all of its nodes in one vector (children before
/// their parent, each statement's root followed by nothing it needs), linked by index: one
/// allocation per script instead of one per operator. `offset` fields are byte offsets of
/// the operator (or name) in the source; a name is the source's text at its offset.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Expr {
    /// A literal: `Int`, `Double`, `Bool` or `Str`.
    Literal(ScriptValue),
    /// A variable or enum name: `len` bytes of the source at `offset`.
    Name { offset: usize, len: usize },
    /// A prefix operator applied to `operand`.
    Unary {
        op: UnaryOp,
        operand: ExprId,
        offset: usize,
    },
    /// `lhs op rhs`.
    Binary {
        op: BinaryOp,
        lhs: ExprId,
        rhs: ExprId,
        offset: usize,
    },
    /// `first op₁ e₁ op₂ e₂ …`, true when every adjacent pair compares true; `link` is the
    /// first [`Expr::Link`].
    Compare { first: ExprId, link: ExprId },
    /// One `op operand` step of a comparison chain, and the next step if any.
    Link {
        op: CompareOp,
        offset: usize,
        operand: ExprId,
        next: Option<ExprId>,
    },
    /// `condition ? then : otherwise`.
    Ternary {
        condition: ExprId,
        then: ExprId,
        otherwise: ExprId,
        offset: usize,
    },
    /// `name op value`; the name is `name_len` bytes of the source at `name_offset`.
    Assign {
        op: AssignOp,
        name_offset: usize,
        name_len: usize,
        value: ExprId,
        offset: usize,
    },
    /// A statement: its root expression and the byte offset where it starts. A script's
    /// statements are the last nodes of its vector, in order.
    Statement { start: usize, root: ExprId },
}

/// A parsed script, as the evaluator and the analyses read it: its nodes by id
/// ([`super::Script::node`]) and its names ([`super::Script::name`]). One pointer, so passing
/// it down the recursive evaluator costs a register.
pub(super) type Program<'p> = &'p super::Script;
