//! Engine rule text: `if A then B [with w]` where `A` combines propositions with `and` (binding tighter),
//! `or` and parentheses, and propositions carry hedges, as fuzzylite reads them.

use crate::engine::{
    Antecedent, Conclusion, EngineRule, Hedge, MAX_ANTECEDENT_DEPTH, Proposition, VariableRef,
};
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
    // Byte and column of the word being read; columns count characters as they go (counting each
    // word's prefix again would take quadratic time on a long rule).
    let mut start: Option<(usize, usize)> = None;
    for (n, (i, c)) in text.char_indices().enumerate() {
        if c.is_whitespace() || c == '(' || c == ')' {
            if let Some((b, word_col)) = start.take() {
                out.push(Tok {
                    text: &text[b..i],
                    col: word_col,
                });
            }
            if !c.is_whitespace() {
                out.push(Tok {
                    text: &text[i..i + 1],
                    col: col + n,
                });
            }
        } else if start.is_none() {
            start = Some((i, col + n));
        }
    }
    if let Some((b, word_col)) = start {
        out.push(Tok {
            text: &text[b..],
            col: word_col,
        });
    }
    out
}

struct Cursor<'t, 'n> {
    w: RuleWords<'t>,
    names: &'n Names<'n>,
    /// Parentheses open at the read position.
    open: usize,
}

/// An antecedent and its [depth](Antecedent::depth).
type Deep = (Antecedent, usize);

impl Cursor<'_, '_> {
    /// The depth of a node over children of depth `children`, or an error at the operator in column `col`
    /// once that passes [`MAX_ANTECEDENT_DEPTH`] (the tree would overflow the stack when used).
    fn node_depth(&self, children: usize, col: usize) -> Result<usize, FuzzyError> {
        if children >= MAX_ANTECEDENT_DEPTH {
            return Err(self.w.error(
                col,
                format!("the antecedent nests deeper than {MAX_ANTECEDENT_DEPTH} levels"),
            ));
        }
        Ok(children + 1)
    }

    fn disjunction(&mut self) -> Result<Deep, FuzzyError> {
        let (mut left, mut depth) = self.conjunction()?;
        while self.w.peek() == Some("or") {
            let col = self.w.col_at(self.w.position());
            self.w.skip();
            let (right, d) = self.conjunction()?;
            depth = self.node_depth(depth.max(d), col)?;
            left = Antecedent::Or(Box::new(left), Box::new(right));
        }
        Ok((left, depth))
    }

    fn conjunction(&mut self) -> Result<Deep, FuzzyError> {
        let (mut left, mut depth) = self.operand()?;
        while self.w.peek() == Some("and") {
            let col = self.w.col_at(self.w.position());
            self.w.skip();
            let (right, d) = self.operand()?;
            depth = self.node_depth(depth.max(d), col)?;
            left = Antecedent::And(Box::new(left), Box::new(right));
        }
        Ok((left, depth))
    }

    fn operand(&mut self) -> Result<Deep, FuzzyError> {
        if self.w.peek() == Some("(") {
            // Parsing recurses once per parenthesis, before any node is built.
            if self.open == MAX_ANTECEDENT_DEPTH {
                return Err(self.w.error(
                    self.w.col_at(self.w.position()),
                    format!("parentheses nest deeper than {MAX_ANTECEDENT_DEPTH} levels"),
                ));
            }
            self.open += 1;
            self.w.skip();
            let inner = self.disjunction()?;
            self.w.expect(")")?;
            self.open -= 1;
            return Ok(inner);
        }
        let (variable, hedges, term) = self.proposition(false)?;
        let p = Antecedent::Proposition(Proposition {
            variable,
            hedges,
            term,
        });
        Ok((p, 1))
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
        open: 0,
    };
    c.w.expect("if")?;
    let (antecedent, _) = c.disjunction()?;
    c.w.expect("then")?;
    let conclusions = c.conclusions()?;
    let (weight, _) = c.w.weight_tail()?;
    Ok(EngineRule {
        antecedent,
        conclusions,
        weight,
    })
}
