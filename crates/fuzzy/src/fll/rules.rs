//! Mamdani rule text: `if x is [not] A and/or ... then y is B [and ...] [with w]`.

use crate::error::FuzzyError;
use crate::output::OutputVariable;
use crate::rule::{Atom, Connective, Consequent, Rule};
use crate::variable::LinguisticVariable;

use super::lexer::tokens;
use super::rule_words::RuleWords;

pub(super) fn parse_rule(
    text: &str,
    line: usize,
    col: usize,
    inputs: &[LinguisticVariable],
    outputs: &[OutputVariable],
) -> Result<Rule, FuzzyError> {
    let mut w = RuleWords::new(tokens(text, col - 1), line, col + text.chars().count());
    if let Some(t) = w
        .all()
        .iter()
        .find(|t| t.text.contains('(') || t.text.contains(')'))
    {
        return Err(w.error(t.col, "parentheses in rules are not supported"));
    }
    w.expect("if")?;
    let (antecedent, connective) = antecedent(&mut w, inputs)?;
    w.expect("then")?;
    let consequents = consequents(&mut w, outputs)?;
    let weight = match w.weight_tail()? {
        (weight, Some(t)) if !(0.0..=1.0).contains(&weight) => {
            return Err(w.error(t.col, format!("weight must be in [0, 1], found {weight}")));
        }
        (weight, _) => weight,
    };
    let mut rule = Rule::from_parts(antecedent, connective.unwrap_or_default(), consequents);
    rule.weight = weight;
    Ok(rule)
}

/// Atoms joined by one connective (`and` or `or`, not both), up to `then`.
fn antecedent(
    w: &mut RuleWords<'_>,
    inputs: &[LinguisticVariable],
) -> Result<(Vec<Atom>, Option<Connective>), FuzzyError> {
    let mut atoms = Vec::new();
    let mut connective: Option<Connective> = None;
    loop {
        atoms.push(rule_atom(w, "", |name| {
            let v = inputs.iter().position(|v| v.name() == name)?;
            Some((
                v,
                inputs[v].terms().iter().map(|t| t.name.as_str()).collect(),
            ))
        })?);
        let c = match w.peek() {
            Some("and") => Connective::And,
            Some("or") => Connective::Or,
            _ => return Ok((atoms, connective)),
        };
        if connective.is_some_and(|k| k != c) {
            return Err(w.error(
                w.col_at(w.position()),
                "mixing `and` and `or` in one antecedent is not supported",
            ));
        }
        connective = Some(c);
        w.skip();
    }
}

const HEDGES: &[&str] = &["very", "somewhat", "extremely", "seldom", "any"];

/// `name is [not] term`; `kind` names the variable kind in the unknown-variable error.
fn rule_atom<'a>(
    w: &mut RuleWords<'_>,
    kind: &str,
    lookup: impl Fn(&str) -> Option<(usize, Vec<&'a str>)>,
) -> Result<Atom, FuzzyError> {
    let var = w.next("a variable name")?;
    let (variable, terms) = lookup(var.text).ok_or_else(|| w.unknown_variable(var, kind))?;
    w.expect("is")?;
    let mut negated = false;
    while let Some(t) = w.peek() {
        if t == "not" {
            negated = !negated;
            w.skip();
        } else if HEDGES.contains(&t) {
            let col = w.col_at(w.position());
            return Err(w.error(col, format!("hedge `{t}` is not implemented (only `not`)")));
        } else {
            break;
        }
    }
    let term = w.next("a term name")?;
    let term = w.term_index(var, &terms, term)?;
    Ok(Atom {
        variable,
        term,
        negated,
    })
}

/// The consequents `y is B [and z is C ...]`.
fn consequents(
    w: &mut RuleWords<'_>,
    outputs: &[OutputVariable],
) -> Result<Vec<Consequent>, FuzzyError> {
    let mut consequents = Vec::new();
    loop {
        let start = w.position();
        let atom = rule_atom(w, "", |name| {
            let v = outputs.iter().position(|v| v.name() == name)?;
            Some((
                v,
                outputs[v].terms().iter().map(|t| t.name.as_str()).collect(),
            ))
        })?;
        if atom.negated {
            return Err(w.error(
                w.col_at(start + 2),
                "`not` in a consequent is not supported",
            ));
        }
        consequents.push(Consequent {
            output: atom.variable,
            term: atom.term,
        });
        if w.peek() != Some("and") {
            return Ok(consequents);
        }
        w.skip();
    }
}
