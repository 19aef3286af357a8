//! The script parser's operator table: which token is which operator, and how tightly it
//! binds (the table in the `parser` module docs, BehaviorTree.CPP 4.10's `script_parser.cpp`).

use super::ast::{AssignOp, BinaryOp, CompareOp};
use super::lexer::Tok;
use super::parser::{ASSIGNMENT_BP, COMPARISON_BP, TERNARY_BP};

/// The binding power of an infix token, `None` for a token that is not an infix operator.
pub(super) fn left_binding_power(tok: &Tok) -> Option<u8> {
    Some(match tok {
        Tok::ColonEq | Tok::Eq | Tok::PlusEq | Tok::MinusEq | Tok::StarEq | Tok::SlashEq => {
            ASSIGNMENT_BP
        }
        Tok::Question => TERNARY_BP,
        Tok::PipePipe => 6,
        Tok::AmpAmp => 8,
        Tok::EqEq | Tok::BangEq | Tok::Lt | Tok::Gt | Tok::LtEq | Tok::GtEq => COMPARISON_BP,
        Tok::Pipe | Tok::Caret => 12,
        Tok::Amp => 14,
        Tok::Plus | Tok::Minus | Tok::DotDot => 16,
        Tok::Star | Tok::Slash => 18,
        _ => return None,
    })
}

pub(super) fn assignment_op(tok: &Tok) -> Option<AssignOp> {
    Some(match tok {
        Tok::ColonEq => AssignOp::Create,
        Tok::Eq => AssignOp::Set,
        Tok::PlusEq => AssignOp::Add,
        Tok::MinusEq => AssignOp::Sub,
        Tok::StarEq => AssignOp::Mul,
        Tok::SlashEq => AssignOp::Div,
        _ => return None,
    })
}

pub(super) fn compare_op(tok: &Tok) -> Option<CompareOp> {
    Some(match tok {
        Tok::EqEq => CompareOp::Eq,
        Tok::BangEq => CompareOp::Ne,
        Tok::Lt => CompareOp::Lt,
        Tok::Gt => CompareOp::Gt,
        Tok::LtEq => CompareOp::Le,
        Tok::GtEq => CompareOp::Ge,
        _ => return None,
    })
}

pub(super) fn binary_op(tok: &Tok) -> Option<BinaryOp> {
    Some(match tok {
        Tok::Plus => BinaryOp::Add,
        Tok::Minus => BinaryOp::Sub,
        Tok::Star => BinaryOp::Mul,
        Tok::Slash => BinaryOp::Div,
        Tok::DotDot => BinaryOp::Concat,
        Tok::Amp => BinaryOp::BitAnd,
        Tok::Pipe => BinaryOp::BitOr,
        Tok::Caret => BinaryOp::BitXor,
        Tok::AmpAmp => BinaryOp::And,
        Tok::PipePipe => BinaryOp::Or,
        _ => return None,
    })
}
