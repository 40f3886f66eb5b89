//! The words of one rule and the errors both rule parsers give about them: one owner for "expected ...,
//! found ...", "the rule ends early", unknown names and the optional `with WEIGHT` tail.

use crate::error::FuzzyError;

use super::lexer::{Tok, err, finite_number};

/// A rule's words with a read position; errors carry the rule's line and the offending word's column
/// (the end of the rule when it ends early).
pub(super) struct RuleWords<'t> {
    toks: Vec<Tok<'t>>,
    i: usize,
    line: usize,
    end_col: usize,
}

impl<'t> RuleWords<'t> {
    /// `toks` of a rule on `line` whose text ends before column `end_col`.
    pub fn new(toks: Vec<Tok<'t>>, line: usize, end_col: usize) -> Self {
        Self {
            toks,
            i: 0,
            line,
            end_col,
        }
    }

    /// Every word, for checks over the whole rule.
    pub fn all(&self) -> &[Tok<'t>] {
        &self.toks
    }

    /// The read position.
    pub fn position(&self) -> usize {
        self.i
    }

    /// The column just past the rule's text.
    pub fn end_col(&self) -> usize {
        self.end_col
    }

    /// The column of word `i` (the rule's end past the last word).
    pub fn col_at(&self, i: usize) -> usize {
        self.toks.get(i).map_or(self.end_col, |t| t.col)
    }

    /// The next word's text, not consumed.
    pub fn peek(&self) -> Option<&'t str> {
        self.toks.get(self.i).map(|t| t.text)
    }

    /// Moves past the next word.
    pub fn skip(&mut self) {
        self.i += 1;
    }

    /// The next word, or "expected `what`, the rule ends early".
    pub fn next(&mut self, what: &str) -> Result<Tok<'t>, FuzzyError> {
        let t = self.toks.get(self.i).copied().ok_or_else(|| {
            self.error(
                self.end_col,
                format!("expected {what}, the rule ends early"),
            )
        })?;
        self.i += 1;
        Ok(t)
    }

    /// Consumes `word`, or "expected `word`, found ...".
    pub fn expect(&mut self, word: &str) -> Result<(), FuzzyError> {
        let t = self.next(&format!("`{word}`"))?;
        if t.text == word {
            Ok(())
        } else {
            Err(self.found(t, &format!("`{word}`")))
        }
    }

    /// "expected `what`, found `t`" at `t`.
    pub fn found(&self, t: Tok<'_>, what: &str) -> FuzzyError {
        self.error(t.col, format!("expected {what}, found `{}`", t.text))
    }

    /// An error at `col` of the rule's line.
    pub fn error(&self, col: usize, message: impl Into<String>) -> FuzzyError {
        err(self.line, col, message)
    }

    /// "unknown `kind`variable" at `var` (`kind` is empty or ends with a space).
    pub fn unknown_variable(&self, var: Tok<'_>, kind: &str) -> FuzzyError {
        self.error(var.col, format!("unknown {kind}variable `{}`", var.text))
    }

    /// The index of `term` among `terms` of variable `var`, or "`var` has no term `term`".
    pub fn term_index(
        &self,
        var: Tok<'_>,
        terms: &[&str],
        term: Tok<'_>,
    ) -> Result<usize, FuzzyError> {
        terms.iter().position(|n| *n == term.text).ok_or_else(|| {
            self.error(
                term.col,
                format!("`{}` has no term `{}`", var.text, term.text),
            )
        })
    }

    /// The end of the rule: nothing, or `with WEIGHT` and nothing after it. Returns the weight (1 without
    /// `with`) and the weight's word.
    pub fn weight_tail(&mut self) -> Result<(f64, Option<Tok<'t>>), FuzzyError> {
        let Some(t) = self.toks.get(self.i).copied() else {
            return Ok((1.0, None));
        };
        if t.text != "with" {
            return Err(self.found(t, "`and`, `with` or the end of the rule"));
        }
        self.i += 1;
        let w = self.next("a weight")?;
        let weight = finite_number(self.line, w)?;
        if let Some(extra) = self.toks.get(self.i) {
            return Err(self.error(
                extra.col,
                format!("unexpected `{}` after the weight", extra.text),
            ));
        }
        Ok((weight, Some(w)))
    }
}
