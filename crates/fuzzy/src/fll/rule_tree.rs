//! Engine rule text: `if A then B [with w]` where `A` combines propositions with `and` (binding tighter),
//! `or` and parentheses, and propositions carry hedges, as fuzzylite reads them.

use crate::engine::{Antecedent, Conclusion, EngineRule, Hedge, Proposition, VariableRef};
use crate::error::FuzzyError;

use super::lexer::{Tok, err, finite_number};

/// Variable and term names of the engine being built.
pub(super) struct Names<'a> {
    pub inputs: Vec<(&'a str, Vec<&'a str>)>,
    pub outputs: Vec<(&'a str, Vec<&'a str>)>,
}

impl Names<'_> {
    /// Inputs first, as fuzzylite looks names up.
    fn variable(&self, name: &str) -> Option<(VariableRef, &[&str])> {
        if let Some(i) = self.inputs.iter().position(|v| v.0 == name) {
            return Some((VariableRef::Input(i), &self.inputs[i].1));
        }
        let o = self.outputs.iter().position(|v| v.0 == name)?;
        Some((VariableRef::Output(o), &self.outputs[o].1))
    }
}

/// Words of a rule with parentheses split off, each with its column.
fn words(text: &str, col: usize) -> Vec<Tok<'_>> {
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    let column = |b: usize| col + text[..b].chars().count();
    for (i, c) in text.char_indices() {
        if c.is_whitespace() || c == '(' || c == ')' {
            if let Some(b) = start.take() {
                out.push(Tok {
                    text: &text[b..i],
                    col: column(b),
                });
            }
            if c != ' ' && !c.is_whitespace() {
                out.push(Tok {
                    text: &text[i..i + 1],
                    col: column(i),
                });
            }
        } else if start.is_none() {
            start = Some(i);
        }
    }
    if let Some(b) = start {
        out.push(Tok {
            text: &text[b..],
            col: column(b),
        });
    }
    out
}

struct Cursor<'t, 'n> {
    toks: Vec<Tok<'t>>,
    i: usize,
    line: usize,
    end_col: usize,
    names: &'n Names<'n>,
}

impl<'t> Cursor<'t, '_> {
    fn peek(&self) -> Option<&str> {
        self.toks.get(self.i).map(|t| t.text)
    }

    fn next(&mut self, what: &str) -> Result<Tok<'t>, FuzzyError> {
        let t = self.toks.get(self.i).copied().ok_or_else(|| {
            err(
                self.line,
                self.end_col,
                format!("expected {what}, the rule ends early"),
            )
        })?;
        self.i += 1;
        Ok(t)
    }

    fn expect(&mut self, word: &str) -> Result<(), FuzzyError> {
        let t = self.next(&format!("`{word}`"))?;
        if t.text == word {
            Ok(())
        } else {
            Err(err(
                self.line,
                t.col,
                format!("expected `{word}`, found `{}`", t.text),
            ))
        }
    }

    fn disjunction(&mut self) -> Result<Antecedent, FuzzyError> {
        let mut left = self.conjunction()?;
        while self.peek() == Some("or") {
            self.i += 1;
            left = Antecedent::Or(Box::new(left), Box::new(self.conjunction()?));
        }
        Ok(left)
    }

    fn conjunction(&mut self) -> Result<Antecedent, FuzzyError> {
        let mut left = self.operand()?;
        while self.peek() == Some("and") {
            self.i += 1;
            left = Antecedent::And(Box::new(left), Box::new(self.operand()?));
        }
        Ok(left)
    }

    fn operand(&mut self) -> Result<Antecedent, FuzzyError> {
        if self.peek() == Some("(") {
            self.i += 1;
            let inner = self.disjunction()?;
            self.expect(")")?;
            return Ok(inner);
        }
        let (variable, hedges, term) = self.proposition(false)?;
        Ok(Antecedent::Proposition(Proposition {
            variable,
            hedges,
            term,
        }))
    }

    /// `VAR is HEDGE* TERM`, or `VAR is HEDGE* any`; consequents need an output and a term.
    fn proposition(
        &mut self,
        conclusion: bool,
    ) -> Result<(VariableRef, Vec<Hedge>, Option<usize>), FuzzyError> {
        let var = self.next("a variable name")?;
        let (variable, terms) = self
            .names
            .variable(var.text)
            .filter(|(v, _)| !conclusion || matches!(v, VariableRef::Output(_)))
            .ok_or_else(|| {
                err(
                    self.line,
                    var.col,
                    format!(
                        "unknown {}variable `{}`",
                        if conclusion { "output " } else { "" },
                        var.text
                    ),
                )
            })?;
        self.expect("is")?;
        let mut hedges = Vec::new();
        loop {
            let t = self.next("a hedge or a term")?;
            if let Some(h) = Hedge::from_fll_name(t.text) {
                hedges.push(h);
                if h == Hedge::Any && !conclusion {
                    return Ok((variable, hedges, None));
                }
                continue;
            }
            let k = terms.iter().position(|n| *n == t.text).ok_or_else(|| {
                err(
                    self.line,
                    t.col,
                    format!("`{}` has no term `{}`", var.text, t.text),
                )
            })?;
            return Ok((variable, hedges, Some(k)));
        }
    }
}

/// Parses one rule's text, which starts at column `col` of line `line`.
pub(super) fn parse_engine_rule(
    text: &str,
    line: usize,
    col: usize,
    names: &Names<'_>,
) -> Result<EngineRule, FuzzyError> {
    let mut c = Cursor {
        toks: words(text, col),
        i: 0,
        line,
        end_col: col + text.chars().count(),
        names,
    };
    c.expect("if")?;
    let antecedent = c.disjunction()?;
    c.expect("then")?;
    let mut conclusions = Vec::new();
    loop {
        let (variable, hedges, term) = c.proposition(true)?;
        let (VariableRef::Output(output), Some(term)) = (variable, term) else {
            return Err(err(
                line,
                c.end_col,
                "a conclusion needs an output variable and a term",
            ));
        };
        conclusions.push(Conclusion {
            output,
            hedges,
            term,
        });
        if c.peek() != Some("and") {
            break;
        }
        c.i += 1;
    }
    let mut weight = 1.0;
    if let Some(t) = c.toks.get(c.i).copied() {
        if t.text != "with" {
            return Err(err(
                line,
                t.col,
                format!(
                    "expected `and`, `with` or the end of the rule, found `{}`",
                    t.text
                ),
            ));
        }
        c.i += 1;
        weight = finite_number(line, c.next("a weight")?)?;
        if let Some(extra) = c.toks.get(c.i) {
            return Err(err(
                line,
                extra.col,
                format!("unexpected `{}` after the weight", extra.text),
            ));
        }
    }
    Ok(EngineRule {
        antecedent,
        conclusions,
        weight,
    })
}
