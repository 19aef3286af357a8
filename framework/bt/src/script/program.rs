//! [`Script`]: a parsed program, ready to run many times.

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use super::ast::{Expr, ExprId, Program};
use super::eval::{evaluate, not_a_condition};
use super::parser::parse_statements;
use super::variable_use::{VariableUse, collect};
use super::{ScriptEnv, ScriptError, ScriptValue};

/// A parsed script: one or more statements separated by `;`.
///
/// Parse once (when the tree loads, so syntax errors are load errors), then
/// [`eval`](Script::eval) every tick. Evaluation of numeric and boolean expressions does not
/// allocate; variables are looked up by name through the [`ScriptEnv`].
///
/// ```
/// use std::collections::HashMap;
/// use tightpack_bt::{Script, ScriptValue};
///
/// let mut env: HashMap<String, ScriptValue> = HashMap::new();
/// Script::parse("count := 0; ready := true")?.eval(&mut env)?;
/// let condition = Script::parse("count < 3 && ready")?;
/// assert_eq!(condition.eval_condition(&mut env)?, true);
/// # Ok::<(), tightpack_bt::ScriptError>(())
/// ```
///
/// A `Script` is shared, not copied, when cloned (the loader hands the one it parsed while
/// validating to the node, its hooks and the type check).
#[derive(Debug, Clone)]
pub struct Script {
    source: Arc<str>,
    /// Every expression node, the statements last (see [`Expr`]).
    nodes: Arc<[Expr]>,
    /// The index of the first [`Expr::Statement`] in `nodes`.
    first_statement: u32,
}

impl Script {
    /// Parses `src`. An empty script, a malformed token or a syntax error is a
    /// [`ScriptError`] whose `offset` is the byte offset of the offending token and whose
    /// message says what was expected there.
    pub fn parse(src: &str) -> Result<Script, ScriptError> {
        let parsed = parse_statements(src)?;
        Ok(Script {
            source: src.into(),
            nodes: parsed.nodes,
            first_statement: parsed.first_statement,
        })
    }

    fn program(&self) -> Program<'_> {
        self
    }

    /// Node `id`. Ids come from the parser that built the vector, so they are in range; an
    /// out-of-range id would be a parser bug and panics.
    #[inline(always)]
    pub(super) fn node(&self, id: ExprId) -> &Expr {
        &self.nodes[id as usize]
    }

    /// The name `len` bytes long at `offset` (where the parser found it, so in range and on
    /// character boundaries).
    #[inline]
    pub(super) fn name(&self, offset: usize, len: usize) -> &str {
        self.source.get(offset..offset + len).unwrap_or("")
    }

    /// Each statement's start (byte offset) and root, in order: the [`Expr::Statement`]s
    /// from `first_statement` on.
    fn statements(&self) -> impl Iterator<Item = (usize, ExprId)> + '_ {
        let mut at = self.first_statement as usize;
        std::iter::from_fn(move || match self.nodes.get(at) {
            Some(&Expr::Statement { start, root }) => {
                at += 1;
                Some((start, root))
            }
            _ => None,
        })
    }

    /// Runs every statement in order against `env` and returns the value of the last one.
    ///
    /// Errors (an unknown variable, `=` on a missing entry, a type mismatch, an
    /// uninitialized entry, an assignment the environment refuses) stop the script at once;
    /// statements before the failing one keep their effects, as in BehaviorTree.CPP.
    pub fn eval(&self, env: &mut dyn ScriptEnv) -> Result<ScriptValue, ScriptError> {
        let mut last = ScriptValue::Empty;
        let mut at = self.first_statement as usize;
        while let Some(&Expr::Statement { root, .. }) = self.nodes.get(at) {
            last = evaluate(self, root, env)?;
            at += 1;
        }
        Ok(last)
    }

    /// Runs the script and reads its value as a condition with
    /// [`ScriptValue::is_truthy`]: what `_skipIf`, `_successIf`, `_failureIf`, `_while`,
    /// `Precondition` and `ScriptCondition` do. A value that is not a condition (a string
    /// other than `'true'`/`'false'`/`'1'`/`'0'`, or an uninitialized entry) is an error
    /// pointing at the last statement.
    pub fn eval_condition(&self, env: &mut dyn ScriptEnv) -> Result<bool, ScriptError> {
        let value = self.eval(env)?;
        value.is_truthy().ok_or_else(|| {
            let start = self.statements().last().map_or(0, |(start, _)| start);
            not_a_condition(&value, "the condition", start)
        })
    }

    /// Every use of a name, in evaluation order, found without running the script: what a
    /// loader checks against ports and the other scripts of a tree. Both branches of `? :`
    /// are included; a compound assignment (`x += 1`) yields a read and then a write.
    ///
    /// ```
    /// use tightpack_bt::Script;
    /// use tightpack_bt::script::Access;
    ///
    /// let script = Script::parse("total := total0 + 1; total += step")?;
    /// let uses: Vec<_> = script.variables().iter().map(|u| (u.name, u.access)).collect();
    /// assert_eq!(uses, [
    ///     ("total0", Access::Read),
    ///     ("total", Access::Create),
    ///     ("step", Access::Read),
    ///     ("total", Access::Read),
    ///     ("total", Access::Write),
    /// ]);
    /// # Ok::<(), tightpack_bt::ScriptError>(())
    /// ```
    pub fn variables(&self) -> Vec<VariableUse<'_>> {
        let mut uses = Vec::new();
        self.variables_into(&mut uses);
        uses
    }

    /// [`Script::variables`] appended to `out`: a loader checking every script of a tree
    /// reuses one vector.
    pub(crate) fn variables_into<'s>(&'s self, out: &mut Vec<VariableUse<'s>>) {
        let program = self.program();
        for (_, root) in self.statements() {
            collect(program, root, out);
        }
    }

    /// The source text the script was parsed from.
    pub fn source(&self) -> &str {
        &self.source
    }
}

impl FromStr for Script {
    type Err = ScriptError;

    /// Same as [`Script::parse`].
    fn from_str(src: &str) -> Result<Self, Self::Err> {
        Script::parse(src)
    }
}

impl fmt::Display for Script {
    /// Prints the source text.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.source)
    }
}
