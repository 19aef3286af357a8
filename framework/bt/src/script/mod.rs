//! The script language of `Script`, `ScriptCondition`, `Precondition` and the `_skipIf` /
//! `_successIf` / `_failureIf` / `_while` / `_onSuccess` / `_onFailure` / `_onHalted` /
//! `_post` attributes: BehaviorTree.CPP v4's scripting, parsed once and evaluated every tick.
//!
//! # The language in one screen
//!
//! A script is one or more statements separated by `;`; its value is the last statement's.
//! Statements are expressions:
//!
//! - **Literals**: integers `42`, `0x2A`; reals `3.14`, `1e-3`; strings in single quotes
//!   `'hello'` (no escapes); `true`, `false` (the numbers 1.0 and 0.0).
//! - **Names** read blackboard entries (`count`, `@root_key`) or registered enum names
//!   (`RED`, read as a number), enums first.
//! - **Numbers** are BehaviorTree.CPP's: integer literals and integer entries are integers;
//!   everything computed is a double (`1 + 1` is 2.0, `7 / 2` is 3.5, `a < b` is 1.0 or 0.0).
//! - **Assignment**: `x := 1` creates `x` if needed; `x = 2` needs `x` to exist (use `:=` the
//!   first time); `+= -= *= /=` update an existing entry. An entry created by a script holds
//!   the script's value (`c := 2 * 3` holds 6.0, so `c = c / 4` stores 1.5); an entry holding
//!   an integer keeps it (`n := 1; n = 2.5` fails, `n += 1` stays an integer); a string into
//!   a number entry is read as a number (`n = '3'`).
//! - **Arithmetic** `+ - * /` on numbers; `'a' + 'b'` joins strings; `..` joins text with
//!   text or a number (`'n=' .. n`; a double prints as C++'s `std::to_string`, `2.500000`).
//! - **Bitwise** on whole numbers: `& | ^` and prefix `~`. They bind *tighter* than
//!   comparisons.
//! - **Comparison** `== != < > <= >=`, chained like maths: `0 <= x < 10`. Numbers compare by
//!   value (`3 == 3.0`, within `f32::EPSILON`); strings lexicographically; a string against
//!   a number is read as a number (`'3' == 3`).
//! - **Logic** `&& || !` on numbers (non-zero is true). Both sides of `&&` and `||` are
//!   always evaluated, as in BehaviorTree.CPP.
//! - **Choice** `cond ? a : b`; parentheses group. A condition (here, and in `_skipIf`,
//!   `ScriptCondition`, …) is a number: non-zero is true.
//!
//! Precedence, loosest first: assignment, `? :`, `||`, `&&`, comparisons, `| ^`, `&`,
//! `+ - ..`, `* /`, prefix `- ~ !`.
//!
//! ```
//! use std::collections::HashMap;
//! use tightpack_bt::{Script, ScriptValue};
//!
//! let mut blackboard: HashMap<String, ScriptValue> = HashMap::new();
//! let setup = Script::parse("count := 0; limit := 3; label := 'try'")?;
//! setup.eval(&mut blackboard)?;
//!
//! let step = Script::parse("count += 1; label .. ' ' .. count")?;
//! assert_eq!(step.eval(&mut blackboard)?, ScriptValue::Str("try 1".into()));
//!
//! let again = Script::parse("count < limit && !(count == 2)")?;
//! assert!(again.eval_condition(&mut blackboard)?);
//! assert_eq!(Script::parse("7 / 2")?.eval(&mut blackboard)?, ScriptValue::Double(3.5));
//!
//! // Computed numbers are doubles: `c` holds 6.0, then 1.5; `count` stays an integer.
//! Script::parse("c := 2 * 3; c = c / 4")?.eval(&mut blackboard)?;
//! assert_eq!(blackboard["c"], ScriptValue::Double(1.5));
//! assert_eq!(blackboard["count"], ScriptValue::Int(1));
//! assert_eq!(Script::parse("'c=' .. c")?.eval(&mut blackboard)?, ScriptValue::Str("c=1.500000".into()));
//!
//! // Errors carry the byte offset of the offending token and say what was expected.
//! let error = Script::parse("count := 1 +").unwrap_err();
//! assert_eq!(error.offset, 12);
//! assert_eq!(
//!     error.message,
//!     "expected an expression after `+`, found the end of the script"
//! );
//! let error = Script::parse("missing = 1")?.eval(&mut blackboard).unwrap_err();
//! assert_eq!(error.offset, 0);
//! # Ok::<(), tightpack_bt::ScriptError>(())
//! ```

mod assignment;
mod ast;
mod env;
mod error;
mod eval;
mod lexer;
mod operators;
mod parser;
mod program;
mod script_type;
mod value;
mod variable_use;

pub use assignment::{AssignMode, EntryState, Stored, assignment};
pub use env::ScriptEnv;
pub use error::ScriptError;
pub use program::Script;
pub use script_type::ScriptType;
pub use value::{ScriptValue, format_double};
pub use variable_use::{Access, VariableUse};
