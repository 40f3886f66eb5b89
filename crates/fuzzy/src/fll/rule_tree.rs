//! Engine rule text: `if A then B [with w]` where `A` combines propositions with `and` (binding tighter),
//! `or` and parentheses, and propositions carry hedges, as fuzzylite reads them.

use crate::engine::{Antecedent, Conclusion, EngineRule, Hedge, Proposition, VariableRef};
use crate::error::FuzzyError;

use super::lexer::Tok;
use super::rule_words::RuleWords;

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
    w: RuleWords<'t>,
    names: &'n Names<'n>,
}

impl Cursor<'_, '_> {
    fn disjunction(&mut self) -> Result<Antecedent, FuzzyError> {
        let mut left = self.conjunction()?;
        while self.w.peek() == Some("or") {
            self.w.skip();
            left = Antecedent::Or(Box::new(left), Box::new(self.conjunction()?));
        }
        Ok(left)
    }

    fn conjunction(&mut self) -> Result<Antecedent, FuzzyError> {
        let mut left = self.operand()?;
        while self.w.peek() == Some("and") {
            self.w.skip();
            left = Antecedent::And(Box::new(left), Box::new(self.operand()?));
        }
        Ok(left)
    }

    fn operand(&mut self) -> Result<Antecedent, FuzzyError> {
        if self.w.peek() == Some("(") {
            self.w.skip();
            let inner = self.disjunction()?;
            self.w.expect(")")?;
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
        let var = self.w.next("a variable name")?;
        let (variable, terms) = self
            .names
            .variable(var.text)
            .filter(|(v, _)| !conclusion || matches!(v, VariableRef::Output(_)))
            .ok_or_else(|| {
                self.w
                    .unknown_variable(var, if conclusion { "output " } else { "" })
            })?;
        self.w.expect("is")?;
        let mut hedges = Vec::new();
        loop {
            let t = self.w.next("a hedge or a term")?;
            if let Some(h) = Hedge::from_fll_name(t.text) {
                hedges.push(h);
                if h == Hedge::Any && !conclusion {
                    return Ok((variable, hedges, None));
                }
                continue;
            }
            return Ok((variable, hedges, Some(self.w.term_index(var, terms, t)?)));
        }
    }

    /// `then`'s conclusions: `OUT is HEDGE* TERM [and ...]`.
    fn conclusions(&mut self) -> Result<Vec<Conclusion>, FuzzyError> {
        let mut conclusions = Vec::new();
        loop {
            let (variable, hedges, term) = self.proposition(true)?;
            let (VariableRef::Output(output), Some(term)) = (variable, term) else {
                return Err(self.w.error(
                    self.w.end_col(),
                    "a conclusion needs an output variable and a term",
                ));
            };
            conclusions.push(Conclusion {
                output,
                hedges,
                term,
            });
            if self.w.peek() != Some("and") {
                return Ok(conclusions);
            }
            self.w.skip();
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
        w: RuleWords::new(words(text, col), line, col + text.chars().count()),
        names,
    };
    c.w.expect("if")?;
    let antecedent = c.disjunction()?;
    c.w.expect("then")?;
    let conclusions = c.conclusions()?;
    let (weight, _) = c.w.weight_tail()?;
    Ok(EngineRule {
        antecedent,
        conclusions,
        weight,
    })
}
