//! Mamdani rule text: `if x is [not] A and/or ... then y is B [and ...] [with w]`.

use crate::error::FuzzyError;
use crate::output::OutputVariable;
use crate::rule::{Atom, Connective, Consequent, Rule};
use crate::variable::LinguisticVariable;

use super::lexer::{Tok, err, finite_number, tokens};

pub(super) fn parse_rule(
    text: &str,
    line: usize,
    col: usize,
    inputs: &[LinguisticVariable],
    outputs: &[OutputVariable],
) -> Result<Rule, FuzzyError> {
    let toks = tokens(text, col - 1);
    let end_col = col + text.chars().count();
    let at = |i: usize| toks.get(i).map_or(end_col, |t| t.col);
    let mut i = 0;
    let expect = |i: usize, word: &str| -> Result<(), FuzzyError> {
        match toks.get(i) {
            Some(t) if t.text == word => Ok(()),
            Some(t) => Err(err(
                line,
                t.col,
                format!("expected `{word}`, found `{}`", t.text),
            )),
            None => Err(err(
                line,
                end_col,
                format!("expected `{word}`, the rule ends early"),
            )),
        }
    };
    if let Some(t) = toks
        .iter()
        .find(|t| t.text.contains('(') || t.text.contains(')'))
    {
        return Err(err(line, t.col, "parentheses in rules are not supported"));
    }
    expect(i, "if")?;
    i += 1;
    let mut antecedent = Vec::new();
    let mut connective: Option<Connective> = None;
    loop {
        let (atom, next) = rule_atom(&toks, i, line, end_col, |name| {
            let v = inputs.iter().position(|v| v.name() == name)?;
            Some((
                v,
                inputs[v].terms().iter().map(|t| t.name.as_str()).collect(),
            ))
        })?;
        antecedent.push(atom);
        i = next;
        match toks.get(i).map(|t| t.text) {
            Some(w @ ("and" | "or")) => {
                let c = if w == "and" {
                    Connective::And
                } else {
                    Connective::Or
                };
                if connective.is_some_and(|k| k != c) {
                    return Err(err(
                        line,
                        at(i),
                        "mixing `and` and `or` in one antecedent is not supported",
                    ));
                }
                connective = Some(c);
                i += 1;
            }
            _ => break,
        }
    }
    expect(i, "then")?;
    i += 1;
    let (consequents, i) = rule_consequents_at(&toks, i, line, end_col, outputs)?;
    let weight = rule_weight(&toks, i, line, end_col)?;
    let mut rule = Rule::from_parts(antecedent, connective.unwrap_or_default(), consequents);
    rule.weight = weight;
    Ok(rule)
}

const HEDGES: &[&str] = &["very", "somewhat", "extremely", "seldom", "any"];

/// `name is [not] term` starting at token `i`; returns the atom and the next index.
fn rule_atom<'a>(
    toks: &[Tok<'_>],
    i: usize,
    line: usize,
    end_col: usize,
    lookup: impl Fn(&str) -> Option<(usize, Vec<&'a str>)>,
) -> Result<(Atom, usize), FuzzyError> {
    let var = toks.get(i).ok_or_else(|| {
        err(
            line,
            end_col,
            "expected a variable name, the rule ends early",
        )
    })?;
    let (v, terms) = lookup(var.text)
        .ok_or_else(|| err(line, var.col, format!("unknown variable `{}`", var.text)))?;
    match toks.get(i + 1) {
        Some(t) if t.text == "is" => {}
        Some(t) => {
            return Err(err(
                line,
                t.col,
                format!("expected `is`, found `{}`", t.text),
            ));
        }
        None => return Err(err(line, end_col, "expected `is`, the rule ends early")),
    }
    let mut j = i + 2;
    let mut negated = false;
    while let Some(t) = toks.get(j) {
        if t.text == "not" {
            negated = !negated;
            j += 1;
        } else if HEDGES.contains(&t.text) {
            return Err(err(
                line,
                t.col,
                format!("hedge `{}` is not implemented (only `not`)", t.text),
            ));
        } else {
            break;
        }
    }
    let term = toks
        .get(j)
        .ok_or_else(|| err(line, end_col, "expected a term name, the rule ends early"))?;
    let k = terms.iter().position(|n| *n == term.text).ok_or_else(|| {
        err(
            line,
            term.col,
            format!("`{}` has no term `{}`", var.text, term.text),
        )
    })?;
    Ok((
        Atom {
            variable: v,
            term: k,
            negated,
        },
        j + 1,
    ))
}

/// The consequents `y is B [and z is C ...]` from token `i`; returns them and the next index.
fn rule_consequents_at(
    toks: &[Tok<'_>],
    mut i: usize,
    line: usize,
    end_col: usize,
    outputs: &[OutputVariable],
) -> Result<(Vec<Consequent>, usize), FuzzyError> {
    let at = |i: usize| toks.get(i).map_or(end_col, |t| t.col);
    let mut consequents = Vec::new();
    loop {
        let (atom, next) = rule_atom(toks, i, line, end_col, |name| {
            let v = outputs.iter().position(|v| v.name() == name)?;
            Some((
                v,
                outputs[v].terms().iter().map(|t| t.name.as_str()).collect(),
            ))
        })?;
        if atom.negated {
            return Err(err(
                line,
                at(i + 2),
                "`not` in a consequent is not supported",
            ));
        }
        consequents.push(Consequent {
            output: atom.variable,
            term: atom.term,
        });
        i = next;
        match toks.get(i).map(|t| t.text) {
            Some("and") => i += 1,
            _ => break,
        }
    }
    Ok((consequents, i))
}

/// The rule's weight: 1, or the number after a final `with` (in [0, 1]).
fn rule_weight(toks: &[Tok<'_>], i: usize, line: usize, end_col: usize) -> Result<f64, FuzzyError> {
    let mut weight = 1.0;
    if let Some(t) = toks.get(i) {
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
        let w = toks
            .get(i + 1)
            .ok_or_else(|| err(line, end_col, "`with` needs a weight"))?;
        weight = finite_number(line, *w)?;
        if !(0.0..=1.0).contains(&weight) {
            return Err(err(
                line,
                w.col,
                format!("weight must be in [0, 1], found {weight}"),
            ));
        }
        if let Some(extra) = toks.get(i + 2) {
            return Err(err(
                line,
                extra.col,
                format!("unexpected `{}` after the weight", extra.text),
            ));
        }
    }
    Ok(weight)
}
