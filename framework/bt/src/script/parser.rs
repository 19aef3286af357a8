//! A Pratt parser for the script language, with BehaviorTree.CPP's operator table.
//!
//! Binding powers, loosest first (BehaviorTree.CPP 4.10, `script_parser.cpp`):
//!
//! | power | operators                          | associativity            |
//! |-------|------------------------------------|--------------------------|
//! | 2     | `:=` `=` `+=` `-=` `*=` `/=`       | right side is a full expression |
//! | 4     | `? :`                              | right (`a ? b : c ? d : e`) |
//! | 6     | `\|\|`                             | left                     |
//! | 8     | `&&`                               | left                     |
//! | 10    | `==` `!=` `<` `>` `<=` `>=`        | chained: `1 < x < 3`     |
//! | 12    | `\|` `^`                           | left                     |
//! | 14    | `&`                                | left                     |
//! | 16    | `+` `-` `..`                       | left                     |
//! | 18    | `*` `/`                            | left                     |
//! | 20    | prefix `-` `~` `!`                 |                          |
//!
//! Note that bitwise operators bind tighter than comparisons (unlike C). Two choices are
//! stricter than BehaviorTree.CPP, because they only reject scripts that were mistakes:
//! statements must be separated by `;` (BehaviorTree.CPP also accepts `a:=1 b:=2`), and the
//! left side of an assignment must be a name at parse time (BehaviorTree.CPP fails when it
//! runs).

use super::ast::{AssignOp, Expr, ExprId, UnaryOp};
use std::cell::Cell;
use std::sync::Arc;

use super::lexer::{Tok, Token, tokenize_into};
use super::operators::{assignment_op, binary_op, compare_op, left_binding_power};
use super::{ScriptError, ScriptValue};

/// The binding powers the parser itself compares with (the others are in `operators`).
pub(super) const ASSIGNMENT_BP: u8 = 2;
pub(super) const TERNARY_BP: u8 = 4;
pub(super) const COMPARISON_BP: u8 = 10;
const PREFIX_BP: u8 = 20;

/// The deepest nesting accepted (parentheses, prefix operators, right-hand operands): the
/// parser recurses several frames per level, so this bounds its stack use.
pub(super) const MAX_NESTING: u32 = 128;

/// The deepest expression tree accepted. A flat chain `a + b + c …` costs the parser no
/// recursion but is a tree one level deeper per operator, and evaluation recurses once per
/// level: this bounds the evaluator's stack while letting long flat sums through.
pub(super) const MAX_DEPTH: u32 = 1024;

/// Most tokens a kept token buffer may hold: a huge script's buffer is not kept.
const KEPT_TOKENS: usize = 4096;

/// Most nodes a kept node buffer may hold.
const KEPT_NODES: usize = 4096;

thread_local! {
    /// The token buffer of the last script parsed on this thread, reused by the next: a tree
    /// loader parses one script per scripted node.
    static TOKENS: Cell<Vec<Token>> = const { Cell::new(Vec::new()) };
    /// The node buffer, likewise: the parsed nodes are copied out into one exact allocation.
    static NODES: Cell<Vec<Expr>> = const { Cell::new(Vec::new()) };
}

/// A parsed script's nodes (see [`Expr`]) and the index of its first statement: the nodes
/// from there on are its [`Expr::Statement`]s, in order.
pub(super) struct Parsed {
    pub nodes: Arc<[Expr]>,
    pub first_statement: u32,
}

/// Parses a whole script into its nodes and statements.
pub(super) fn parse_statements(src: &str) -> Result<Parsed, ScriptError> {
    let mut tokens = TOKENS.take();
    tokenize_into(src, &mut tokens);
    let mut parser = Parser {
        src,
        tokens,
        nodes: NODES.take(),
        pos: 0,
        recursion: 0,
    };
    let result = parser.statements().map(|first_statement| Parsed {
        // `Drain` knows its length: one allocation of the exact size.
        nodes: parser.nodes.drain(..).collect(),
        first_statement,
    });
    let Parser {
        mut tokens,
        mut nodes,
        ..
    } = parser;
    if tokens.capacity() <= KEPT_TOKENS {
        tokens.clear();
        TOKENS.set(tokens);
    }
    if nodes.capacity() <= KEPT_NODES {
        nodes.clear();
        NODES.set(nodes);
    }
    result
}

impl Parser<'_> {
    /// Parses the statements; returns the index of the first [`Expr::Statement`].
    fn statements(&mut self) -> Result<u32, ScriptError> {
        let parser = self;
        if parser.peek().tok == Tok::End {
            return Err(ScriptError::new(
                0,
                "empty script: expected at least one statement",
            ));
        }
        let start = parser.peek().start;
        let (root, _) = parser.expression(0)?;
        let statements = [(start, root)];
        if parser.peek().tok == Tok::End {
            // One statement, the usual script: no list of roots to keep.
            return Ok(parser.push_statements(&statements));
        }
        // Statements' roots, appended once every expression is in the vector.
        let mut more = Vec::new();
        loop {
            match parser.peek().tok {
                Tok::End => break,
                Tok::Semicolon => {
                    while parser.peek().tok == Tok::Semicolon {
                        parser.advance();
                    }
                    if parser.peek().tok == Tok::End {
                        break;
                    }
                }
                _ => return Err(parser.missing_separator()),
            }
            let start = parser.peek().start;
            let (root, _) = parser.expression(0)?;
            more.push((start, root));
        }
        let first = parser.push_statements(&statements);
        parser.push_statements(&more);
        Ok(first)
    }

    /// Appends one [`Expr::Statement`] per root; returns the index of the first.
    fn push_statements(&mut self, roots: &[(usize, ExprId)]) -> u32 {
        let first = self.nodes.len() as u32;
        for &(start, root) in roots {
            self.nodes.push(Expr::Statement { start, root });
        }
        first
    }

    /// Appends `expr`; returns its id.
    fn push(&mut self, expr: Expr) -> ExprId {
        let id = self.nodes.len() as ExprId;
        self.nodes.push(expr);
        id
    }
}

struct Parser<'s> {
    src: &'s str,
    tokens: Vec<Token>,
    /// The nodes parsed so far (children before parents).
    nodes: Vec<Expr>,
    pos: usize,
    recursion: u32,
}

/// An expression and the depth of its tree.
type ParsedExpr = (ExprId, u32);

impl Parser<'_> {
    fn peek(&self) -> &Token {
        // The token list always ends with `End` or `Invalid`, and `advance` never moves past
        // it, so `pos` is always in bounds.
        &self.tokens[self.pos]
    }

    fn advance(&mut self) -> Token {
        let token = self.tokens[self.pos].clone();
        if !matches!(token.tok, Tok::End | Tok::Invalid(_)) {
            self.pos += 1;
        }
        token
    }

    /// How a token reads in a message: "`)`", "the end of the script".
    fn describe(&self, token: &Token) -> String {
        match token.tok {
            Tok::End => "the end of the script".to_owned(),
            _ => format!("`{}`", &self.src[token.start..token.end]),
        }
    }

    /// The error for the current token when `expected` was expected. A malformed token
    /// reports its own problem instead.
    fn unexpected(&self, expected: &str) -> ScriptError {
        let token = self.peek();
        match &token.tok {
            Tok::Invalid(message) => ScriptError::new(token.start, message.as_ref()),
            _ => ScriptError::new(
                token.start,
                format!("expected {expected}, found {}", self.describe(token)),
            ),
        }
    }

    /// The error for a statement followed by something other than `;`, with a hint for the
    /// usual slips: words for operators, a function call, `:` `=` split by a space.
    fn missing_separator(&self) -> ScriptError {
        let mut error = self.unexpected("`;` or the end of the script");
        let token = self.peek();
        let previous = self.pos.checked_sub(1).map(|i| &self.tokens[i].tok);
        let hint = match (&token.tok, &self.src[token.start..token.end]) {
            (Tok::Name, "and") => "; the logical and is written `&&`",
            (Tok::Name, "or") => "; the logical or is written `||`",
            (Tok::Name, "not") => "; the logical not is written `!`",
            (Tok::LParen, _) if previous == Some(&Tok::Name) => "; scripts have no function calls",
            (Tok::Colon, _) if self.tokens.get(self.pos + 1).map(|t| &t.tok) == Some(&Tok::Eq) => {
                "; did you mean `:=` (no space between `:` and `=`)?"
            }
            _ => "",
        };
        error.message.push_str(hint);
        error
    }

    fn check_depth(&self, depth: u32, offset: usize) -> Result<(), ScriptError> {
        if depth > MAX_DEPTH {
            Err(ScriptError::new(
                offset,
                format!(
                    "expression too long to evaluate (more than {MAX_DEPTH} operators deep): split it into several statements"
                ),
            ))
        } else {
            Ok(())
        }
    }

    fn check_nesting(&self, offset: usize) -> Result<(), ScriptError> {
        if self.recursion > MAX_NESTING {
            Err(ScriptError::new(
                offset,
                format!("expression nested too deeply (more than {MAX_NESTING} levels)"),
            ))
        } else {
            Ok(())
        }
    }

    /// Parses an expression whose operators all bind at least as tightly as `min_bp`.
    fn expression(&mut self, min_bp: u8) -> Result<ParsedExpr, ScriptError> {
        self.recursion += 1;
        let offset = self.peek().start;
        self.check_nesting(offset)?;
        let result = self.expression_inner(min_bp);
        self.recursion -= 1;
        result
    }

    fn expression_inner(&mut self, min_bp: u8) -> Result<ParsedExpr, ScriptError> {
        let (mut left, mut depth) = self.prefix()?;
        loop {
            let token = self.peek().clone();
            let Some(bp) = left_binding_power(&token.tok) else {
                break;
            };
            if bp < min_bp {
                break;
            }
            if let Some(op) = assignment_op(&token.tok) {
                return self.assignment(left, op, &token);
            }
            if token.tok == Tok::Question {
                return self.ternary(left, depth, &token);
            }
            if compare_op(&token.tok).is_some() {
                (left, depth) = self.comparison_chain(left, depth)?;
                continue;
            }
            let Some(op) = binary_op(&token.tok) else {
                break;
            };
            self.advance();
            let (rhs, rhs_depth) = self.operand(bp + 1, &token)?;
            depth = depth.max(rhs_depth) + 1;
            self.check_depth(depth, token.start)?;
            left = self.push(Expr::Binary {
                op,
                lhs: left,
                rhs,
                offset: token.start,
            });
        }
        Ok((left, depth))
    }

    /// Parses the operand that must follow operator `after`.
    fn operand(&mut self, min_bp: u8, after: &Token) -> Result<ParsedExpr, ScriptError> {
        if self.starts_expression() {
            self.expression(min_bp)
        } else {
            Err(self.unexpected(&format!("an expression after {}", self.describe(after))))
        }
    }

    fn starts_expression(&self) -> bool {
        matches!(
            self.peek().tok,
            Tok::Int(_)
                | Tok::Real(_)
                | Tok::Str
                | Tok::Name
                | Tok::True
                | Tok::False
                | Tok::Minus
                | Tok::Tilde
                | Tok::Bang
                | Tok::LParen
        )
    }

    /// Atoms, parentheses and prefix operators.
    fn prefix(&mut self) -> Result<ParsedExpr, ScriptError> {
        let token = self.peek().clone();
        let unary = match token.tok {
            Tok::Minus => Some(UnaryOp::Negate),
            Tok::Tilde => Some(UnaryOp::Complement),
            Tok::Bang => Some(UnaryOp::Not),
            _ => None,
        };
        if let Some(op) = unary {
            self.advance();
            let (operand, depth) = self.operand(PREFIX_BP, &token)?;
            self.check_depth(depth + 1, token.start)?;
            let expr = self.push(Expr::Unary {
                op,
                operand,
                offset: token.start,
            });
            return Ok((expr, depth + 1));
        }
        let literal = match token.tok {
            Tok::Int(v) => ScriptValue::Int(v),
            Tok::Real(v) => ScriptValue::Double(v),
            // BehaviorTree.CPP's booleans are the doubles 1.0 and 0.0.
            Tok::True => ScriptValue::Double(1.0),
            Tok::False => ScriptValue::Double(0.0),
            Tok::Str => ScriptValue::Str(self.src[token.start + 1..token.end - 1].to_owned()),
            Tok::Name => {
                self.advance();
                let expr = self.push(Expr::Name {
                    offset: token.start,
                    len: token.end - token.start,
                });
                return Ok((expr, 1));
            }
            Tok::LParen => {
                self.advance();
                let inner = self.operand(0, &token)?;
                if self.peek().tok != Tok::RParen {
                    return Err(
                        self.unexpected(&format!("`)` to close the `(` at byte {}", token.start))
                    );
                }
                self.advance();
                return Ok(inner);
            }
            _ => return Err(self.unexpected("an expression")),
        };
        self.advance();
        Ok((self.push(Expr::Literal(literal)), 1))
    }

    /// `name op value`; the value is a full expression.
    fn assignment(
        &mut self,
        target: ExprId,
        op: AssignOp,
        token: &Token,
    ) -> Result<ParsedExpr, ScriptError> {
        let Some(&Expr::Name { offset, len }) = self.nodes.get(target as usize) else {
            return Err(ScriptError::new(
                token.start,
                format!("the left side of `{}` must be a variable name", op.symbol()),
            ));
        };
        self.advance();
        let (value, depth) = self.operand(0, token)?;
        self.check_depth(depth + 1, token.start)?;
        let expr = self.push(Expr::Assign {
            op,
            name_offset: offset,
            name_len: len,
            value,
            offset: token.start,
        });
        Ok((expr, depth + 1))
    }

    /// `condition ? then : otherwise`.
    fn ternary(
        &mut self,
        condition: ExprId,
        condition_depth: u32,
        question: &Token,
    ) -> Result<ParsedExpr, ScriptError> {
        self.advance();
        let (then, then_depth) = self.operand(0, question)?;
        if self.peek().tok != Tok::Colon {
            return Err(self.unexpected(&format!(
                "`:` to go with the `?` at byte {}",
                question.start
            )));
        }
        let colon = self.advance();
        let (otherwise, otherwise_depth) = self.operand(TERNARY_BP, &colon)?;
        let depth = condition_depth.max(then_depth).max(otherwise_depth) + 1;
        self.check_depth(depth, question.start)?;
        let expr = self.push(Expr::Ternary {
            condition,
            then,
            otherwise,
            offset: question.start,
        });
        Ok((expr, depth))
    }

    /// `first op e op e …`: operands bind tighter than comparisons.
    fn comparison_chain(
        &mut self,
        first: ExprId,
        first_depth: u32,
    ) -> Result<ParsedExpr, ScriptError> {
        let mut depth = first_depth;
        // The first link and the last one, whose `next` the following link sets.
        let mut links: Option<(ExprId, ExprId, usize)> = None;
        while let Some(op) = compare_op(&self.peek().tok) {
            let token = self.advance();
            let (operand, operand_depth) = self.operand(COMPARISON_BP + 1, &token)?;
            depth = depth.max(operand_depth);
            let link = self.push(Expr::Link {
                op,
                offset: token.start,
                operand,
                next: None,
            });
            links = match links {
                None => Some((link, link, token.start)),
                Some((head, last, offset)) => {
                    if let Some(Expr::Link { next, .. }) = self.nodes.get_mut(last as usize) {
                        *next = Some(link);
                    }
                    Some((head, link, offset))
                }
            };
        }
        let depth = depth + 1;
        // Only called on a comparison operator, so there is at least one link.
        let (link, _, offset) = links.unwrap_or((first, first, 0));
        self.check_depth(depth, offset)?;
        let expr = self.push(Expr::Compare { first, link });
        Ok((expr, depth))
    }
}
