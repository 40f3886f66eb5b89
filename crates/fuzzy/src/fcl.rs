//! IEC 61131-7 Fuzzy Control Language `.fcl` files (with fuzzylite's extensions) into a
//! fuzzylite-compatible [`Engine`], as fuzzylite 6 reads them.
//!
//! [`import_with`] gives the same engine as [`fll::import_with`](crate::fll::import_with) on
//! fuzzylite's own conversion of the file (`fuzzylite -i FILE.fcl -of fll`). Like fuzzylite, it reads one
//! statement per line (a trailing `;` is dropped) and drops comments after `//` and lines starting with
//! `#`; it also drops IEC `(* ... *)` comments, which fuzzylite refuses.
//!
//! - `FUNCTION_BLOCK name` ... `END_FUNCTION_BLOCK`; `VAR_INPUT` / `VAR_OUTPUT` ... `END_VAR` declare the
//!   variables (`name : REAL`), in that order.
//! - `FUZZIFY name` / `DEFUZZIFY name` ... `END_FUZZIFY` / `END_DEFUZZIFY`: `RANGE := (min .. max)`,
//!   `TERM name := ...` (a points list `(x, y) (x, y) ... [height]` is a `Discrete`, a lone number a `Constant`,
//!   otherwise a fuzzylite term kind and its parameters, e.g. `Triangle 0 0.5 1`, `Function x + 1`; a formula loses its white space, as in fuzzylite),
//!   fuzzylite's `ENABLED : TRUE|FALSE`; outputs also `METHOD : COG|COA|MM|RM|LM|COGS|COGSS` (or a
//!   fuzzylite defuzzifier name; 100 samples), `ACCU : MAX|ASUM|BSUM|DSUM|ESUM|HSUM|NMAX|NSUM` (or an
//!   S-norm name), `DEFAULT := value [| NC]` (`NC`: keep the previous value) and fuzzylite's
//!   `LOCK : PREVIOUS | RANGE`.
//! - `RULEBLOCK name` ... `END_RULEBLOCK`: `AND`, `ACT` (`MIN|PROD|BDIF|DPROD|EPROD|HPROD|NMIN` or a
//!   T-norm name), `OR` (as `ACCU`), `ENABLED`, `RULE n : if ... then ... [with w]` in FLL rule syntax.
//!   As in fuzzylite, rule words are lower case: an `IF ... THEN` rule is one fuzzylite cannot read and
//!   never fires, which [`BadRules`](crate::fll::BadRules) decides; `ACCU` in a rule block is an error.
//!
//! Keywords are matched without regard to case (fuzzylite wants them in capitals). Everything malformed
//! is a [`FuzzyError::Fcl`] with the line and column.
//!
//! ```
//! let fcl = "FUNCTION_BLOCK tip
//! VAR_INPUT
//!   service : REAL;
//! END_VAR
//! VAR_OUTPUT
//!   tip : REAL;
//! END_VAR
//! FUZZIFY service
//!   RANGE := (0 .. 10);
//!   TERM poor := (0, 1) (5, 0);
//!   TERM good := (5, 0) (10, 1);
//! END_FUZZIFY
//! DEFUZZIFY tip
//!   RANGE := (0 .. 30);
//!   TERM low := Triangle 0 5 10;
//!   TERM high := Triangle 20 25 30;
//!   METHOD : COG;
//!   ACCU : MAX;
//! END_DEFUZZIFY
//! RULEBLOCK rules
//!   AND : MIN;
//!   ACT : MIN;
//!   RULE 1 : if service is poor then tip is low;
//!   RULE 2 : if service is good then tip is high;
//! END_RULEBLOCK
//! END_FUNCTION_BLOCK
//! ";
//! let engine = fuzzy::fcl::import(fcl)?;
//! let tip = engine.evaluate(&[9.0])?[0].unwrap();
//! assert!(tip > 20.0);
//! # Ok::<(), fuzzy::FuzzyError>(())
//! ```

use crate::engine::Engine;
use crate::error::FuzzyError;
use crate::fll::EngineImportOptions;
use crate::fll::engine_import::{
    BlockDecl, Doc, RuleDecl, VarDecl, block_decl, defuzzifier_named, var_decl,
};
use crate::fll::lexer::{Pos, number, tokens};
use crate::fll::shapes::TermDecl;
use crate::norms::{SNorm, TNorm};
use crate::span::Span;

/// Reads an IEC 61131-7 `.fcl` text into an [`Engine`] with the default [`EngineImportOptions`], as fuzzylite
/// reads it; errors carry the line and column.
pub fn import(text: &str) -> Result<Engine, FuzzyError> {
    import_with(text, EngineImportOptions::default())
}

/// Reads an `.fcl` text; errors are [`FuzzyError::Fcl`] with the line and column.
pub fn import_with(text: &str, options: EngineImportOptions) -> Result<Engine, FuzzyError> {
    read(text)
        .and_then(|doc| doc.build(options))
        .map_err(FuzzyError::into_fcl)
}

#[derive(Clone, Copy, PartialEq)]
enum Section {
    Top,
    VarInput,
    VarOutput,
    Fuzzify(usize),
    Defuzzify(usize),
    RuleBlock,
}

/// The text without comments: `(* ... *)` (over lines) and `// ...` become blanks, so columns stay.
fn strip_comments(text: &str) -> Vec<String> {
    let mut in_block = false;
    let mut lines = Vec::new();
    for raw in text.lines() {
        let mut out = String::with_capacity(raw.len());
        let mut chars = raw.chars().peekable();
        while let Some(c) = chars.next() {
            let next = chars.peek().copied();
            if in_block {
                if c == '*' && next == Some(')') {
                    chars.next();
                    in_block = false;
                    out.push_str("  ");
                } else {
                    out.push(' ');
                }
            } else if c == '(' && next == Some('*') {
                chars.next();
                in_block = true;
                out.push_str("  ");
            } else if c == '/' && next == Some('/') {
                break;
            } else {
                out.push(c);
            }
        }
        lines.push(out);
    }
    lines
}

fn read(text: &str) -> Result<Doc, FuzzyError> {
    let lines = strip_comments(text);
    let mut doc = Doc::default();
    let mut section = Section::Top;
    for (i, raw) in lines.iter().enumerate() {
        let mut s = Span::line(raw, i + 1).trim();
        if let Some(t) = s.text.strip_suffix(';') {
            s = Span { text: t, ..s }.trim();
        }
        if s.text.is_empty() || s.text.starts_with('#') {
            continue;
        }
        section = statement(&mut doc, section, s)?;
    }
    Ok(doc)
}

/// The first word of `s` and the rest (trimmed).
fn first_word(s: Span<'_>) -> (Span<'_>, Span<'_>) {
    let end = s.text.find(char::is_whitespace).unwrap_or(s.text.len());
    (s.until(end), s.from(end).trim())
}

fn is(word: Span<'_>, keyword: &str) -> bool {
    word.text.eq_ignore_ascii_case(keyword)
}

fn statement(doc: &mut Doc, section: Section, s: Span<'_>) -> Result<Section, FuzzyError> {
    let (word, rest) = first_word(s);
    let end = |keyword: &str| is(word, keyword) && rest.text.is_empty();
    Ok(match section {
        Section::Top => top(doc, s)?,
        Section::VarInput | Section::VarOutput if end("END_VAR") => Section::Top,
        Section::VarInput => declare(&mut doc.inputs, s, section)?,
        Section::VarOutput => declare(&mut doc.outputs, s, section)?,
        Section::Fuzzify(_) if end("END_FUZZIFY") => Section::Top,
        Section::Defuzzify(_) if end("END_DEFUZZIFY") => Section::Top,
        Section::RuleBlock if end("END_RULEBLOCK") => Section::Top,
        Section::Fuzzify(v) => {
            variable(&mut doc.inputs[v], false, s)?;
            section
        }
        Section::Defuzzify(v) => {
            variable(&mut doc.outputs[v], true, s)?;
            section
        }
        Section::RuleBlock => {
            let n = doc.blocks.len();
            rule_block(&mut doc.blocks[n - 1], s)?;
            section
        }
    })
}

fn top(doc: &mut Doc, s: Span<'_>) -> Result<Section, FuzzyError> {
    let (word, rest) = first_word(s);
    let find = |vars: &[VarDecl], what: &str| {
        vars.iter()
            .position(|v| v.name == rest.text)
            .ok_or_else(|| rest.error(format!("`{}` is no declared {what} variable", rest.text)))
    };
    Ok(match word.text.to_ascii_uppercase().as_str() {
        "FUNCTION_BLOCK" => {
            doc.name = rest.text.to_owned();
            Section::Top
        }
        "END_FUNCTION_BLOCK" => Section::Top,
        "VAR_INPUT" => Section::VarInput,
        "VAR_OUTPUT" => Section::VarOutput,
        "FUZZIFY" => Section::Fuzzify(find(&doc.inputs, "input")?),
        "DEFUZZIFY" => Section::Defuzzify(find(&doc.outputs, "output")?),
        "RULEBLOCK" => {
            doc.blocks.push(block_decl(rest.text));
            Section::RuleBlock
        }
        _ => return Err(word.error(format!("unexpected `{}`", s.text))),
    })
}

/// `name : TYPE` in `VAR_INPUT` or `VAR_OUTPUT`.
fn declare(vars: &mut Vec<VarDecl>, s: Span<'_>, section: Section) -> Result<Section, FuzzyError> {
    let name = s.split_once(':').map_or(s, |(n, _)| n).trim();
    if !crate::fll::is_identifier(name.text) {
        return Err(name.error(format!("`{}` is not a valid variable name", name.text)));
    }
    let pos = Pos {
        line: name.line,
        col: name.col,
    };
    vars.push(var_decl(name.text.to_owned(), pos));
    Ok(section)
}

/// `KEY [argument] :[=] value`: the keyword, its argument (a term's or rule's name) and the value.
fn property(s: Span<'_>) -> Result<(Span<'_>, Span<'_>, Span<'_>), FuzzyError> {
    let (key, value) = s
        .split_once(':')
        .ok_or_else(|| s.error(format!("expected `KEY : value`, found `{}`", s.text)))?;
    let value = value.strip_start('=').trim();
    let (word, argument) = first_word(key.trim());
    Ok((word, argument, value))
}

fn variable(var: &mut VarDecl, is_output: bool, s: Span<'_>) -> Result<(), FuzzyError> {
    let (word, argument, value) = property(s)?;
    match word.text.to_ascii_uppercase().as_str() {
        "RANGE" => var.range = Some(range(value)?),
        "TERM" => var.terms.push(term(argument, value)?),
        "ENABLED" => var.enabled = boolean(value)?,
        "METHOD" if is_output => {
            let d = method(value)?;
            var.defuzzifier = Some((
                d,
                Pos {
                    line: value.line,
                    col: value.col,
                },
            ));
        }
        "ACCU" if is_output => var.aggregation = Some(snorm(value)?),
        "DEFAULT" if is_output => default(var, value)?,
        "LOCK" if is_output => {
            let (mut previous, mut range) = (false, false);
            for flag in value.text.split('|').map(str::trim) {
                match flag.to_ascii_uppercase().as_str() {
                    "PREVIOUS" => previous = true,
                    "RANGE" => range = true,
                    _ => return Err(value.error(format!("unknown lock `{flag}`"))),
                }
            }
            (var.lock_previous, var.lock_range) = (previous, range);
        }
        _ => return Err(word.error(format!("unexpected `{}`", word.text))),
    }
    Ok(())
}

fn range(value: Span<'_>) -> Result<(f64, f64), FuzzyError> {
    let inner = value
        .inside('(', ')')
        .ok_or_else(|| value.error("expected a range `(min .. max)`"))?;
    let i = inner
        .text
        .find("..")
        .ok_or_else(|| inner.error("expected a range `(min .. max)`"))?;
    Ok((inner.until(i).finite()?, inner.from(i + 2).finite()?))
}

fn boolean(value: Span<'_>) -> Result<bool, FuzzyError> {
    match value.text.to_ascii_uppercase().as_str() {
        "TRUE" => Ok(true),
        "FALSE" => Ok(false),
        _ => Err(value.error(format!("expected TRUE or FALSE, found `{}`", value.text))),
    }
}

/// `DEFAULT := value [| NC]`: NaN for none; `NC` keeps the previous value (lock-previous).
fn default(var: &mut VarDecl, value: Span<'_>) -> Result<(), FuzzyError> {
    let (number, nc) = match value.split_once('|') {
        Some((n, flag)) if is(flag.trim(), "NC") => (n, true),
        Some((_, flag)) => {
            return Err(flag.trim().error(format!(
                "expected `NC` after `|`, found `{}`",
                flag.trim().text
            )));
        }
        None => (value, false),
    };
    let d = number.number()?;
    if d.is_infinite() {
        return Err(number.trim().error("the default must be finite or nan"));
    }
    var.default = (!d.is_nan()).then_some(d);
    // As fuzzylite: `NC` turns lock-previous on, a later `LOCK` decides again.
    var.lock_previous |= nc;
    Ok(())
}

/// `TERM name := ...`: points, a constant, or a fuzzylite kind with parameters.
fn term(name: Span<'_>, value: Span<'_>) -> Result<TermDecl, FuzzyError> {
    if !crate::fll::is_identifier(name.text) {
        return Err(name.error(format!("`{}` is not a valid term name", name.text)));
    }
    let mut decl = TermDecl {
        name: name.text.to_owned(),
        kind: String::new(),
        kind_col: value.col,
        line: value.line,
        params: Vec::new(),
        text: String::new(),
    };
    if value.text.starts_with('(') {
        decl.kind = "Discrete".into();
        decl.params = points(value)?;
        return Ok(decl);
    }
    let (kind, rest) = first_word(value);
    if let (Ok(v), true) = (kind.number(), rest.text.is_empty()) {
        decl.kind = "Constant".into();
        decl.params = vec![v];
        return Ok(decl);
    }
    decl.kind = kind.text.to_owned();
    if kind.text == "Function" {
        // fuzzylite drops the white space of an FCL formula.
        decl.text = rest.text.chars().filter(|c| !c.is_whitespace()).collect();
    } else {
        decl.params = rest.numbers()?;
    }
    Ok(decl)
}

/// `(x, y) (x, y) ...` as `x y x y ...`: as fuzzylite, every number of the text in order, parentheses and
/// commas aside (an odd last number is the height).
fn points(value: Span<'_>) -> Result<Vec<f64>, FuzzyError> {
    let cleaned: String = value
        .text
        .chars()
        .map(|c| if matches!(c, '(' | ')' | ',') { ' ' } else { c })
        .collect();
    tokens(&cleaned, value.col - 1)
        .into_iter()
        .map(|t| number(value.line, t))
        .collect()
}

fn method(value: Span<'_>) -> Result<crate::engine::EngineDefuzzifier, FuzzyError> {
    let name = match value.text.to_ascii_uppercase().as_str() {
        "COG" => "Centroid",
        "COA" => "Bisector",
        "MM" => "MeanOfMaximum",
        "RM" => "LargestOfMaximum",
        "LM" => "SmallestOfMaximum",
        "COGS" => "WeightedAverage",
        "COGSS" => "WeightedSum",
        _ => value.text,
    };
    defuzzifier_named(name, 100)
        .ok_or_else(|| value.error(format!("unknown defuzzifier `{}`", value.text)))
}

fn tnorm(value: Span<'_>) -> Result<TNorm, FuzzyError> {
    let name = match value.text.to_ascii_uppercase().as_str() {
        "MIN" => "Minimum",
        "PROD" => "AlgebraicProduct",
        "BDIF" => "BoundedDifference",
        "DPROD" => "DrasticProduct",
        "EPROD" => "EinsteinProduct",
        "HPROD" => "HamacherProduct",
        "NMIN" => "NilpotentMinimum",
        _ => value.text,
    };
    TNorm::from_fll_name(name)
        .ok_or_else(|| value.error(format!("unknown T-norm `{}`", value.text)))
}

fn snorm(value: Span<'_>) -> Result<SNorm, FuzzyError> {
    let name = match value.text.to_ascii_uppercase().as_str() {
        "MAX" => "Maximum",
        "ASUM" => "AlgebraicSum",
        "BSUM" => "BoundedSum",
        "DSUM" => "DrasticSum",
        "ESUM" => "EinsteinSum",
        "HSUM" => "HamacherSum",
        "NMAX" => "NilpotentMaximum",
        "NSUM" => "NormalizedSum",
        _ => value.text,
    };
    SNorm::from_fll_name(name)
        .ok_or_else(|| value.error(format!("unknown S-norm `{}`", value.text)))
}

fn rule_block(block: &mut BlockDecl, s: Span<'_>) -> Result<(), FuzzyError> {
    let (word, _, value) = property(s)?;
    let b = &mut block.block;
    match word.text.to_ascii_uppercase().as_str() {
        "AND" => b.conjunction = Some(tnorm(value)?),
        "OR" => b.disjunction = Some(snorm(value)?),
        "ACT" => b.implication = Some(tnorm(value)?),
        "ENABLED" => b.enabled = boolean(value)?,
        "RULE" => block.rules.push(RuleDecl::Text {
            text: value.text.to_owned(),
            line: value.line,
            col: value.col,
        }),
        "ACCU" => {
            return Err(word
                .error("fuzzylite reads `ACCU` in `DEFUZZIFY` (per output), not in a rule block"));
        }
        _ => return Err(word.error(format!("unexpected `{}`", word.text))),
    }
    Ok(())
}
