//! Evaluation of a parsed script against an environment, with BehaviorTree.CPP 4's rules.
//!
//! Numbers: every arithmetic, bitwise, logical and comparison result is a double, as in
//! BehaviorTree.CPP, where only integer literals and integer entries are integers. `==`
//! and `!=` allow `f32::EPSILON` (BehaviorTree.CPP's `IsSame`). A string compared with a
//! number is read as a number (`'3' == 3`), as `true`/`false`, or as an enum name. Nothing
//! here allocates unless a string is produced or an error is reported.

use super::assignment::AssignMode;
use super::ast::{AssignOp, BinaryOp, CompareOp, Expr, ExprId, Program, UnaryOp};
use super::env::missing_entry_message;
use super::value::string_to_f64;
use super::{ScriptEnv, ScriptError, ScriptValue};

/// BehaviorTree.CPP's tolerance for `==` / `!=` between numbers.
const EQUALITY_TOLERANCE: f64 = f32::EPSILON as f64;

/// The exclusive upper bound of `i64` as a double (2^63).
const I64_BOUND: f64 = 9_223_372_036_854_775_808.0;

/// A double from a truth value (BehaviorTree.CPP's booleans are 1.0 and 0.0).
#[inline]
fn truth(b: bool) -> ScriptValue {
    ScriptValue::Double(if b { 1.0 } else { 0.0 })
}

/// Evaluates expression `id` of `program`.
pub(super) fn evaluate(
    program: Program<'_>,
    id: ExprId,
    env: &mut dyn ScriptEnv,
) -> Result<ScriptValue, ScriptError> {
    match *program.node(id) {
        Expr::Literal(_) | Expr::Name { .. } => operand(program, id, env),
        Expr::Unary {
            op,
            operand,
            offset,
        } => {
            let value = self::operand(program, operand, env)?;
            unary(op, &value, offset)
        }
        Expr::Binary {
            op,
            lhs,
            rhs,
            offset,
        } => {
            // Both sides are always evaluated, `&&` and `||` included (BehaviorTree.CPP).
            let l = operand(program, lhs, env)?;
            let r = operand(program, rhs, env)?;
            binary(op, l, r, offset)
        }
        Expr::Compare { first, link } => compare_chain(program, first, link, env),
        Expr::Ternary {
            condition,
            then,
            otherwise,
            offset,
        } => {
            let value = evaluate(program, condition, env)?;
            if ternary_condition(&value, offset)? {
                evaluate(program, then, env)
            } else {
                evaluate(program, otherwise, env)
            }
        }
        Expr::Assign {
            op,
            name_offset,
            name_len,
            value,
            offset,
        } => assign(program, op, name_offset, name_len, value, offset, env),
        // Neither is an expression of its own: a link is read by its comparison, a
        // statement by the script.
        Expr::Link { .. } | Expr::Statement { .. } => Ok(ScriptValue::Empty),
    }
}

/// Evaluates an operand: leaves (literals and names, most operands) directly, anything else
/// through `evaluate`. Saves a recursive call per leaf on the per-tick path.
#[inline(always)]
fn operand(
    program: Program<'_>,
    id: ExprId,
    env: &mut dyn ScriptEnv,
) -> Result<ScriptValue, ScriptError> {
    match program.node(id) {
        Expr::Literal(value) => Ok(value.clone()),
        &Expr::Name { offset, len } => read_name(program.name(offset, len), offset, env),
        _ => evaluate(program, id, env),
    }
}

/// `cond ? a : b`: a number is true when non-zero; a string is read as a number
/// (BehaviorTree.CPP casts the condition to a double).
fn ternary_condition(value: &ScriptValue, offset: usize) -> Result<bool, ScriptError> {
    match value {
        ScriptValue::Str(s) => match s.parse::<f64>() {
            Ok(d) => Ok(d != 0.0),
            Err(_) => Err(not_a_condition(value, "the condition of `? :`", offset)),
        },
        other => other
            .is_truthy()
            .ok_or_else(|| not_a_condition(value, "the condition of `? :`", offset)),
    }
}

/// The error for a value used as a condition that is not one.
#[cold]
pub(super) fn not_a_condition(value: &ScriptValue, what: &str, offset: usize) -> ScriptError {
    let message = match value {
        ScriptValue::Empty => format!("{what} is not initialized"),
        ScriptValue::Str(s) => {
            format!("{what} must be a number (or `true` / `false`), but it is the string '{s}'")
        }
        other => format!("{what} is not a number: {other}"),
    };
    ScriptError::new(offset, message)
}

fn read_name(name: &str, offset: usize, env: &dyn ScriptEnv) -> Result<ScriptValue, ScriptError> {
    // Enum names shadow variables and read as doubles, as in BehaviorTree.CPP.
    if let Some(value) = env.enum_value(name) {
        return Ok(ScriptValue::Double(value as f64));
    }
    env.get(name).ok_or_else(|| unknown_variable(name, offset))
}

#[cold]
fn unknown_variable(name: &str, offset: usize) -> ScriptError {
    ScriptError::new(
        offset,
        format!("variable `{name}` not found; create it first with `{name} := …`"),
    )
}

#[cold]
fn not_initialized(side: &str, op: &str, offset: usize) -> ScriptError {
    ScriptError::new(
        offset,
        format!("the {side} operand of `{op}` is not initialized"),
    )
}

fn unary(op: UnaryOp, value: &ScriptValue, offset: usize) -> Result<ScriptValue, ScriptError> {
    let symbol = match op {
        UnaryOp::Negate => "-",
        UnaryOp::Complement => "~",
        UnaryOp::Not => "!",
    };
    let v = match value {
        ScriptValue::Empty => return Err(not_initialized("right", symbol, offset)),
        ScriptValue::Str(s) => {
            return Err(ScriptError::new(
                offset,
                format!("prefix `{symbol}` needs a number, but got the string '{s}'"),
            ));
        }
        ScriptValue::Int(i) => *i as f64,
        ScriptValue::Double(d) => *d,
    };
    Ok(match op {
        UnaryOp::Negate => ScriptValue::Double(-v),
        UnaryOp::Complement => {
            // BehaviorTree.CPP truncates the double towards zero after a range check.
            if !(-I64_BOUND..I64_BOUND).contains(&v) {
                return Err(ScriptError::new(
                    offset,
                    format!("the number {v} is out of range for the bitwise `~`"),
                ));
            }
            ScriptValue::Double(!(v.trunc() as i64) as f64)
        }
        UnaryOp::Not => truth(v == 0.0),
    })
}

/// `+ - * /` on two numbers: always a double.
#[inline]
fn arithmetic(op: BinaryOp, a: f64, b: f64) -> ScriptValue {
    ScriptValue::Double(match op {
        BinaryOp::Add => a + b,
        BinaryOp::Sub => a - b,
        BinaryOp::Mul => a * b,
        _ => a / b,
    })
}

fn binary(
    op: BinaryOp,
    l: ScriptValue,
    r: ScriptValue,
    offset: usize,
) -> Result<ScriptValue, ScriptError> {
    // The per-tick case, two numbers, stays small and inline; strings, `Empty` and errors go
    // through `binary_other`.
    if let (Some(a), Some(b)) = (l.as_f64(), r.as_f64()) {
        match op {
            BinaryOp::Add | BinaryOp::Sub | BinaryOp::Mul | BinaryOp::Div => {
                return Ok(arithmetic(op, a, b));
            }
            BinaryOp::And => return Ok(truth(a != 0.0 && b != 0.0)),
            BinaryOp::Or => return Ok(truth(a != 0.0 || b != 0.0)),
            BinaryOp::BitAnd | BinaryOp::BitOr | BinaryOp::BitXor => {
                let (Some(x), Some(y)) = (l.as_i64(), r.as_i64()) else {
                    return Err(ScriptError::new(
                        offset,
                        format!(
                            "bitwise `{}` needs whole numbers, got {a} and {b}",
                            op.symbol()
                        ),
                    ));
                };
                return Ok(ScriptValue::Double(match op {
                    BinaryOp::BitAnd => x & y,
                    BinaryOp::BitOr => x | y,
                    _ => x ^ y,
                } as f64));
            }
            // BehaviorTree.CPP's `..` of two numbers yields nothing: a later use fails as
            // "not initialized".
            BinaryOp::Concat => return Ok(ScriptValue::Empty),
        }
    }
    binary_other(op, l, r, offset)
}

/// `binary` for everything but two numbers: strings, `Empty`, and the errors.
#[inline(never)]
fn binary_other(
    op: BinaryOp,
    l: ScriptValue,
    r: ScriptValue,
    offset: usize,
) -> Result<ScriptValue, ScriptError> {
    let symbol = op.symbol();
    if l == ScriptValue::Empty {
        return Err(not_initialized("left", symbol, offset));
    }
    if r == ScriptValue::Empty {
        return Err(not_initialized("right", symbol, offset));
    }
    match (op, l, r) {
        (BinaryOp::Concat, ScriptValue::Str(mut a), r) => {
            use std::fmt::Write;
            // Writing into a String cannot fail.
            let _ = write!(a, "{r}");
            Ok(ScriptValue::Str(a))
        }
        (BinaryOp::Concat, l, r) => Ok(ScriptValue::Str(format!("{l}{r}"))),
        (BinaryOp::Add, ScriptValue::Str(mut a), ScriptValue::Str(b)) => {
            a.push_str(&b);
            Ok(ScriptValue::Str(a))
        }
        (BinaryOp::Add, l, r) => Err(ScriptError::new(
            offset,
            format!(
                "operator `+` can't add {} and {}; use `..` to join text with a number",
                l.type_with_article(),
                r.type_with_article()
            ),
        )),
        (_, l, r) => Err(ScriptError::new(
            offset,
            format!(
                "operator `{symbol}` needs numbers, got {} and {}",
                l.type_with_article(),
                r.type_with_article()
            ),
        )),
    }
}

fn compare_chain(
    program: Program<'_>,
    first: ExprId,
    link: ExprId,
    env: &mut dyn ScriptEnv,
) -> Result<ScriptValue, ScriptError> {
    let mut lhs = operand(program, first, env)?;
    let mut link = Some(link);
    while let Some(id) = link {
        let &Expr::Link {
            op,
            offset,
            operand: right,
            next,
        } = program.node(id)
        else {
            break;
        };
        let rhs = operand(program, right, env)?;
        // Like BehaviorTree.CPP, the chain stops at the first false link.
        if !compare_pair(op, &lhs, &rhs, offset, env)? {
            return Ok(truth(false));
        }
        lhs = rhs;
        link = next;
    }
    Ok(truth(true))
}

fn ordered<T: PartialOrd>(op: CompareOp, a: T, b: T, equal: bool) -> bool {
    match op {
        CompareOp::Eq => equal,
        CompareOp::Ne => !equal,
        CompareOp::Lt => a < b,
        CompareOp::Gt => a > b,
        CompareOp::Le => a <= b,
        CompareOp::Ge => a >= b,
    }
}

fn compare_f64(op: CompareOp, a: f64, b: f64) -> bool {
    ordered(op, a, b, (a - b).abs() <= EQUALITY_TOLERANCE)
}

#[inline]
fn compare_pair(
    op: CompareOp,
    l: &ScriptValue,
    r: &ScriptValue,
    offset: usize,
    env: &dyn ScriptEnv,
) -> Result<bool, ScriptError> {
    match (l.as_f64(), r.as_f64()) {
        (Some(a), Some(b)) => Ok(compare_f64(op, a, b)),
        _ => compare_other(op, l, r, offset, env),
    }
}

/// `compare_pair` when a side is a string or `Empty`.
#[inline(never)]
fn compare_other(
    op: CompareOp,
    l: &ScriptValue,
    r: &ScriptValue,
    offset: usize,
    env: &dyn ScriptEnv,
) -> Result<bool, ScriptError> {
    use ScriptValue::*;
    let symbol = op.symbol();
    let as_number = |s: &str| {
        string_to_f64(s, &|name| env.enum_value(name)).ok_or_else(|| {
            ScriptError::new(
                offset,
                format!(
                    "`{symbol}` compares the string '{s}' with a number, but '{s}' is not a \
                     number, a boolean or an enum name"
                ),
            )
        })
    };
    match (l, r) {
        (Empty, _) => Err(not_initialized("left", symbol, offset)),
        (_, Empty) => Err(not_initialized("right", symbol, offset)),
        (Str(a), Str(b)) => Ok(ordered(op, a, b, a == b)),
        (Str(s), n) => Ok(compare_f64(
            op,
            as_number(s)?,
            n.as_f64().unwrap_or(f64::NAN),
        )),
        (n, Str(s)) => Ok(compare_f64(
            op,
            n.as_f64().unwrap_or(f64::NAN),
            as_number(s)?,
        )),
        (a, b) => Ok(compare_f64(
            op,
            a.as_f64().unwrap_or(f64::NAN),
            b.as_f64().unwrap_or(f64::NAN),
        )),
    }
}

/// The new value of a compound assignment (`x += v`): numbers give a double; `+=` of a
/// string appends it to the entry's text (BehaviorTree.CPP).
fn compound(
    op: AssignOp,
    current: ScriptValue,
    value: ScriptValue,
    name: &str,
    offset: usize,
) -> Result<ScriptValue, ScriptError> {
    let symbol = op.symbol();
    let arithmetic_op = op.arithmetic().unwrap_or(BinaryOp::Add);
    match (current, value) {
        (ScriptValue::Empty, _) => Err(not_initialized("left", symbol, offset)),
        (c, v) if v.is_number() => match (c.as_f64(), v.as_f64()) {
            (Some(a), Some(b)) => Ok(arithmetic(arithmetic_op, a, b)),
            _ => Err(ScriptError::new(
                offset,
                format!(
                    "`{symbol}` needs a number in `{name}`, which holds {}",
                    c.type_with_article()
                ),
            )),
        },
        (c, ScriptValue::Str(v)) if op == AssignOp::Add => Ok(ScriptValue::Str(format!("{c}{v}"))),
        (_, v) => Err(ScriptError::new(
            offset,
            format!(
                "`{symbol}` can't be used with {} (only `+=` appends a string)",
                v.type_with_article()
            ),
        )),
    }
}

/// Assignments are not on the per-tick condition path: kept out of line so `evaluate`
/// stays small.
#[inline(never)]
fn assign(
    program: Program<'_>,
    op: AssignOp,
    name_offset: usize,
    name_len: usize,
    value: ExprId,
    offset: usize,
    env: &mut dyn ScriptEnv,
) -> Result<ScriptValue, ScriptError> {
    let name = program.name(name_offset, name_len);
    let symbol = op.symbol();
    let missing = || ScriptError::new(name_offset, missing_entry_message(name));
    // BehaviorTree.CPP checks that the entry exists before it evaluates the right side.
    if op != AssignOp::Create && env.get(name).is_none() {
        return Err(missing());
    }
    let value = evaluate(program, value, env)?;
    if value == ScriptValue::Empty {
        return Err(not_initialized("right", symbol, offset));
    }
    let refused =
        |why: String| ScriptError::new(name_offset, format!("can't assign to `{name}`: {why}"));
    let (value, mode) = match op {
        AssignOp::Create => (value, AssignMode::Create),
        AssignOp::Set => (value, AssignMode::Set),
        _ => {
            // Read the entry after the right side ran: it may have assigned the same entry.
            let current = env.get(name).ok_or_else(missing)?;
            (
                compound(op, current, value, name, offset)?,
                AssignMode::Compound,
            )
        }
    };
    env.assign(name, value, mode).map_err(refused)
}
