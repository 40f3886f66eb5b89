//! MATLAB Fuzzy Logic Toolbox `.fis` files (and fuzzylite's extensions of them) into a fuzzylite-compatible
//! [`Engine`], as fuzzylite 6 reads them.
//!
//! [`import_with`] gives the same engine as [`fll::import_with`](crate::fll::import_with) on
//! fuzzylite's own conversion of the file (`fuzzylite -i FILE.fis -of fll`):
//!
//! - `[System]`: `Name`; `AndMethod`, `OrMethod`, `ImpMethod` (`min`, `prod`, `max`, `probor`, `sum`,
//!   fuzzylite's `bounded_difference`, `drastic_product`, `einstein_product`, `hamacher_product`,
//!   `nilpotent_minimum`, `bounded_sum`, `drastic_sum`, `einstein_sum`, `hamacher_sum`,
//!   `nilpotent_maximum`, `normalized_sum`, or a fuzzylite class name; `''` for none); `AggMethod` and
//!   `DefuzzMethod` (`centroid`, `bisector`, `mom`, `lom`, `som`, `wtaver`, `wtsum`; 100 samples) for
//!   every output. Other keys (`Type`, `Version`, `NumInputs`, ...) are ignored, as fuzzylite does: the
//!   sections themselves say what there is.
//! - `[Input...]`, `[Output...]`: `Name` (kept to letters, digits, `_` and `.`, as fuzzylite does), `Range`,
//!   `NumMFs` (ignored), `MFn='name':'type',[parameters]`, fuzzylite's `Enabled`, `LockRange`, and for
//!   outputs `Default`, `LockPrevious` (flags are true when 1).
//! - membership functions `trimf`, `trapmf`, `gaussmf`, `gauss2mf`, `gbellmf`, `sigmf`, `dsigmf`,
//!   `psigmf`, `pimf`, `smf`, `zmf`, `constant`, `linear`, and fuzzylite's `binarymf`, `concavemf`,
//!   `cosinemf`, `discretemf`, `rampmf`, `rectmf`, `spikemf`, `function`, with MATLAB's parameter order
//!   (an extra last parameter is fuzzylite's height; a `function`'s formula loses its white space, as in
//!   fuzzylite);
//! - `[Rules]`: `i1 i2 ..., o1 o2 ... (weight) : connective` with codes `k` (term k), `-k` (not),
//!   `0` (no proposition), fuzzylite's hedge fractions (`.01` seldom, `.05` somewhat, `.2` very,
//!   `.3` extremely, `.4` very very, `.99` any) and connective `1` (and) or `2` (or).
//!
//! Comments: `#` to the end of any line, `%` to the end of a rule line or a whole line, as fuzzylite.
//!
//! A rule with no proposition left (every input code 0), no conclusion, or a code that fuzzylite writes as
//! no proposition (a hedge without a term, a term after `any`) is one fuzzylite keeps unloaded:
//! [`BadRules`](crate::fll::BadRules) decides. Everything else that is malformed is a
//! [`FuzzyError::Fis`] with the line and column.
//!
//! ```
//! let fis = "[System]
//! Name='tip'
//! AndMethod='min'
//! OrMethod='max'
//! ImpMethod='min'
//! AggMethod='max'
//! DefuzzMethod='centroid'
//!
//! [Input1]
//! Name='service'
//! Range=[0 10]
//! MF1='poor':'trimf',[0 0 5]
//! MF2='good':'trimf',[5 10 10]
//!
//! [Output1]
//! Name='tip'
//! Range=[0 30]
//! MF1='low':'trimf',[0 5 10]
//! MF2='high':'trimf',[20 25 30]
//!
//! [Rules]
//! 1, 1 (1) : 1
//! 2, 2 (1) : 1
//! ";
//! let engine = fuzzy::fis::import(fis)?;
//! let tip = engine.evaluate(&[9.0])?[0].unwrap();
//! assert!(tip > 20.0);
//! # Ok::<(), fuzzy::FuzzyError>(())
//! ```

use crate::engine::{
    Antecedent, Conclusion, Engine, EngineDefuzzifier, EngineRule, Hedge, Proposition, VariableRef,
};
use crate::error::FuzzyError;
use crate::fll::EngineImportOptions;
use crate::fll::engine_import::{Doc, RuleDecl, VarDecl, block_decl, defuzzifier_named, var_decl};
use crate::fll::lexer::{Pos, Tok};
use crate::fll::shapes::TermDecl;
use crate::norms::{SNorm, TNorm};
use crate::span::Span;
use crate::tolerance::is_eq;

/// Reads a MATLAB `.fis` text into an [`Engine`] with the default [`EngineImportOptions`], as fuzzylite
/// reads it; errors carry the line and column.
pub fn import(text: &str) -> Result<Engine, FuzzyError> {
    import_with(text, EngineImportOptions::default())
}

/// Reads a `.fis` text; errors are [`FuzzyError::Fis`] with the line and column.
pub fn import_with(text: &str, options: EngineImportOptions) -> Result<Engine, FuzzyError> {
    read(text)
        .and_then(|doc| doc.build(options))
        .map_err(FuzzyError::into_fis)
}

#[derive(Clone, Copy, PartialEq)]
enum Section {
    None,
    System,
    Input,
    Output,
    Rules,
}

#[derive(Default)]
struct Fis<'a> {
    doc: Doc,
    conjunction: Option<TNorm>,
    disjunction: Option<SNorm>,
    implication: Option<TNorm>,
    aggregation: Option<SNorm>,
    defuzzifier: Option<(EngineDefuzzifier, Pos)>,
    /// The `[Rules]` lines, `None` without such a section (fuzzylite then makes no rule block).
    rules: Option<Vec<Span<'a>>>,
}

fn read(text: &str) -> Result<Doc, FuzzyError> {
    let mut fis = Fis::default();
    let mut section = Section::None;
    for (i, raw) in text.lines().enumerate() {
        // As fuzzylite: `#` starts a comment anywhere, `%` at the start of a line or in a rule.
        let mut s = Span::line(raw, i + 1);
        for (mark, applies) in [('#', true), ('%', section == Section::Rules)] {
            if let (Some((before, _)), true) = (s.split_once(mark), applies) {
                s = before;
            }
        }
        let s = s.trim();
        if s.text.is_empty() || s.text.starts_with('%') {
            continue;
        }
        if s.text.starts_with('[') {
            section = fis.section(s)?;
            continue;
        }
        match section {
            Section::None => {
                return Err(s.error(format!("`{}` belongs to no section", s.text)));
            }
            Section::Rules => fis.rules.get_or_insert_default().push(s),
            _ => fis.property(section, s)?,
        }
    }
    fis.finish()
}

impl<'a> Fis<'a> {
    fn section(&mut self, s: Span<'_>) -> Result<Section, FuzzyError> {
        let pos = Pos {
            line: s.line,
            col: s.col,
        };
        let name = s.text;
        Ok(if name == "[System]" {
            Section::System
        } else if name == "[Rules]" {
            self.rules.get_or_insert_default();
            Section::Rules
        } else if name.starts_with("[Input") {
            self.doc.inputs.push(var_decl(String::new(), pos));
            Section::Input
        } else if name.starts_with("[Output") {
            self.doc.outputs.push(var_decl(String::new(), pos));
            Section::Output
        } else {
            return Err(s.error(format!("unknown section `{name}`")));
        })
    }

    fn property(&mut self, section: Section, s: Span<'_>) -> Result<(), FuzzyError> {
        let Some((key, value)) = s.split_once('=') else {
            return Err(s.error(format!("expected `key = value`, found `{}`", s.text)));
        };
        let (key, value) = (key.trim(), value.trim());
        match section {
            Section::System => self.system(key, value),
            Section::Input => variable(last(&mut self.doc.inputs), false, key, value),
            _ => variable(last(&mut self.doc.outputs), true, key, value),
        }
    }

    fn system(&mut self, key: Span<'_>, value: Span<'_>) -> Result<(), FuzzyError> {
        let v = value.strip('\'');
        match key.text {
            "Name" => self.doc.name = v.text.to_owned(),
            "AndMethod" => self.conjunction = tnorm(v)?,
            "OrMethod" => self.disjunction = snorm(v)?,
            "ImpMethod" => self.implication = tnorm(v)?,
            "AggMethod" => self.aggregation = snorm(v)?,
            "DefuzzMethod" => {
                self.defuzzifier = defuzzifier(v)?.map(|d| {
                    let pos = Pos {
                        line: v.line,
                        col: v.col,
                    };
                    (d, pos)
                });
            }
            _ => {}
        }
        Ok(())
    }

    fn finish(mut self) -> Result<Doc, FuzzyError> {
        for o in &mut self.doc.outputs {
            o.aggregation = self.aggregation;
            o.defuzzifier = self.defuzzifier;
        }
        let Some(rules) = self.rules else {
            return Ok(self.doc);
        };
        let mut block = block_decl("");
        block.block.conjunction = self.conjunction;
        block.block.disjunction = self.disjunction;
        block.block.implication = self.implication;
        for s in rules {
            block.rules.push(rule(&self.doc, s)?);
        }
        self.doc.blocks.push(block);
        Ok(self.doc)
    }
}

fn last<T>(v: &mut [T]) -> &mut T {
    let n = v.len();
    &mut v[n - 1]
}

/// fuzzylite's names: letters, digits, `_` and `.` are kept, everything else dropped.
fn valid_name(s: &str) -> String {
    s.chars()
        .filter(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == '.')
        .collect()
}

fn variable(
    var: &mut VarDecl,
    is_output: bool,
    key: Span<'_>,
    value: Span<'_>,
) -> Result<(), FuzzyError> {
    match key.text {
        "Name" => var.name = valid_name(value.strip('\'').text),
        "Range" => {
            let inner = value
                .inside('[', ']')
                .ok_or_else(|| value.error("expected a range `[min max]`"))?;
            match inner.words()[..] {
                [a, b] => {
                    let (a, b) = (span(inner, a).finite()?, span(inner, b).finite()?);
                    var.range = Some((a, b));
                }
                _ => return Err(inner.error("expected two numbers `[min max]`")),
            }
        }
        "NumMFs" => {}
        "Enabled" => var.enabled = flag(value)?,
        "LockRange" => var.lock_range = flag(value)?,
        "Default" if is_output => {
            let d = value.number()?;
            if d.is_infinite() {
                return Err(value.error("the default must be finite or nan"));
            }
            var.default = (!d.is_nan()).then_some(d);
        }
        "LockPrevious" if is_output => var.lock_previous = flag(value)?,
        k if k.starts_with("MF") => var.terms.push(membership_function(value)?),
        k => return Err(key.error(format!("unknown key `{k}`"))),
    }
    Ok(())
}

fn span<'a>(of: Span<'a>, t: Tok<'a>) -> Span<'a> {
    Span {
        text: t.text,
        line: of.line,
        col: t.col,
    }
}

/// fuzzylite's flags: true when the value is 1.
fn flag(value: Span<'_>) -> Result<bool, FuzzyError> {
    Ok(is_eq(value.finite()?, 1.0))
}

/// MATLAB's membership function names, fuzzylite's term kinds, and which MATLAB parameter goes where.
const MFS: &[(&str, &str, &[usize])] = &[
    ("trimf", "Triangle", &[0, 1, 2]),
    ("trapmf", "Trapezoid", &[0, 1, 2, 3]),
    ("gaussmf", "Gaussian", &[1, 0]),
    ("gauss2mf", "GaussianProduct", &[1, 0, 3, 2]),
    ("gbellmf", "Bell", &[2, 0, 1]),
    ("sigmf", "Sigmoid", &[1, 0]),
    ("dsigmf", "SigmoidDifference", &[1, 0, 2, 3]),
    ("psigmf", "SigmoidProduct", &[1, 0, 2, 3]),
    ("pimf", "PiShape", &[]),
    ("smf", "SShape", &[]),
    ("zmf", "ZShape", &[]),
    ("constant", "Constant", &[]),
    ("linear", "Linear", &[]),
    ("binarymf", "Binary", &[]),
    ("concavemf", "Concave", &[]),
    ("cosinemf", "Cosine", &[]),
    ("discretemf", "Discrete", &[]),
    ("rampmf", "Ramp", &[]),
    ("rectmf", "Rectangle", &[]),
    ("spikemf", "Spike", &[]),
    ("function", "Function", &[]),
];

/// `'name':'type',[parameters]` as a term of fuzzylite's kind with fuzzylite's parameter order.
fn membership_function(value: Span<'_>) -> Result<TermDecl, FuzzyError> {
    let expected = || value.error("expected `'name':'type',[parameters]`");
    let (name, rest) = value.split_once(':').ok_or_else(expected)?;
    let (kind, params) = rest.split_once(',').ok_or_else(expected)?;
    let kind = kind.trim().strip('\'');
    let &(_, fll_kind, order) = MFS
        .iter()
        .find(|m| m.0 == kind.text)
        .ok_or_else(|| kind.error(format!("unknown membership function `{}`", kind.text)))?;
    let params = params
        .inside('[', ']')
        .ok_or_else(|| params.trim().error("expected parameters in `[...]`"))?;
    let (values, text) = if fll_kind == "Function" {
        // fuzzylite drops the white space of a FIS formula.
        let formula = params.text.chars().filter(|c| !c.is_whitespace()).collect();
        (Vec::new(), formula)
    } else {
        let p = params.numbers()?;
        let reordered = if order.is_empty() || p.len() < order.len() {
            p
        } else {
            let mut r: Vec<f64> = order.iter().map(|&i| p[i]).collect();
            r.extend_from_slice(&p[order.len()..]);
            r
        };
        (reordered, String::new())
    };
    Ok(TermDecl {
        name: valid_name(name.trim().strip('\'').text),
        kind: fll_kind.to_owned(),
        kind_col: kind.col,
        line: kind.line,
        params: values,
        text,
    })
}

fn tnorm(v: Span<'_>) -> Result<Option<TNorm>, FuzzyError> {
    let name = match v.text {
        "" => return Ok(None),
        "min" => "Minimum",
        "prod" => "AlgebraicProduct",
        "bounded_difference" => "BoundedDifference",
        "drastic_product" => "DrasticProduct",
        "einstein_product" => "EinsteinProduct",
        "hamacher_product" => "HamacherProduct",
        "nilpotent_minimum" => "NilpotentMinimum",
        other => other,
    };
    TNorm::from_fll_name(name)
        .map(Some)
        .ok_or_else(|| v.error(format!("unknown T-norm `{}`", v.text)))
}

fn snorm(v: Span<'_>) -> Result<Option<SNorm>, FuzzyError> {
    let name = match v.text {
        "" => return Ok(None),
        "max" => "Maximum",
        "probor" => "AlgebraicSum",
        "sum" => "UnboundedSum",
        "bounded_sum" => "BoundedSum",
        "drastic_sum" => "DrasticSum",
        "einstein_sum" => "EinsteinSum",
        "hamacher_sum" => "HamacherSum",
        "nilpotent_maximum" => "NilpotentMaximum",
        "normalized_sum" => "NormalizedSum",
        other => other,
    };
    SNorm::from_fll_name(name)
        .map(Some)
        .ok_or_else(|| v.error(format!("unknown S-norm `{}`", v.text)))
}

fn defuzzifier(v: Span<'_>) -> Result<Option<EngineDefuzzifier>, FuzzyError> {
    let name = match v.text {
        "" => return Ok(None),
        "centroid" => "Centroid",
        "bisector" => "Bisector",
        "mom" => "MeanOfMaximum",
        "lom" => "LargestOfMaximum",
        "som" => "SmallestOfMaximum",
        "wtaver" => "WeightedAverage",
        "wtsum" => "WeightedSum",
        other => other,
    };
    defuzzifier_named(name, 100)
        .map(Some)
        .ok_or_else(|| v.error(format!("unknown defuzzifier `{}`", v.text)))
}

/// A rule's parts: input codes, output codes, weight and connective.
struct RuleParts<'a> {
    inputs: Span<'a>,
    outputs: Span<'a>,
    weight: Span<'a>,
    connective: Span<'a>,
}

fn rule_parts(s: Span<'_>) -> Result<RuleParts<'_>, FuzzyError> {
    let expected = || s.error("expected `inputs, outputs (weight) : connective`");
    let (inputs, rest) = s.split_once(',').ok_or_else(expected)?;
    let (outputs, rest) = rest.split_once('(').ok_or_else(expected)?;
    let (weight, rest) = rest.split_once(')').ok_or_else(expected)?;
    let (between, connective) = rest.split_once(':').ok_or_else(expected)?;
    if !between.trim().text.is_empty() {
        return Err(between.trim().error("expected `:` after the weight"));
    }
    Ok(RuleParts {
        inputs,
        outputs,
        weight,
        connective,
    })
}

/// One rule line. Malformed lines are errors; a rule fuzzylite would keep unloaded (nothing to test or
/// nothing to conclude) is a [`RuleDecl::Built`] error for [`BadRules`](crate::fll::BadRules).
fn rule(doc: &Doc, s: Span<'_>) -> Result<RuleDecl, FuzzyError> {
    let parts = rule_parts(s)?;
    let ins = codes(parts.inputs, &doc.inputs, "input")?;
    let outs = codes(parts.outputs, &doc.outputs, "output")?;
    // fuzzylite writes no weight within 1e-6 of 1, so such a rule has weight 1.
    let weight = parts.weight.number()?;
    let weight = if is_eq(weight, 1.0) { 1.0 } else { weight };
    let connective = parts.connective.finite()?;
    let or = match connective {
        1.0 => false,
        2.0 => true,
        _ => {
            return Err(parts.connective.trim().error(format!(
                "the connective is 1 (and) or 2 (or), found `{}`",
                parts.connective.trim().text
            )));
        }
    };
    Ok(RuleDecl::Built(build_rule(s, ins, outs, weight, or)))
}

/// A proposition as a rule code says it: variable index, hedges (in FLL order, `not` first) and term
/// (`None` for `any`).
type Code = (usize, Vec<Hedge>, Option<usize>);

/// Hedges and term of one code.
type Coded = (Vec<Hedge>, Option<usize>);

fn codes(s: Span<'_>, vars: &[VarDecl], what: &str) -> Result<Vec<Code>, FuzzyError> {
    let words = s.words();
    if words.len() != vars.len() {
        return Err(s.trim().error(format!(
            "expected {} {what} codes, found {}",
            vars.len(),
            words.len()
        )));
    }
    let mut out = Vec::new();
    for (v, t) in words.into_iter().enumerate() {
        let c = span(s, t);
        if let Some((hedges, term)) = code(c.finite()?, vars[v].terms.len(), c)? {
            out.push((v, hedges, term));
        }
    }
    Ok(out)
}

/// fuzzylite's hedge fractions.
const HEDGES: &[(f64, &[Hedge])] = &[
    (0.01, &[Hedge::Seldom]),
    (0.05, &[Hedge::Somewhat]),
    (0.2, &[Hedge::Very]),
    (0.3, &[Hedge::Extremely]),
    (0.4, &[Hedge::Very, Hedge::Very]),
    (0.99, &[Hedge::Any]),
];

/// `None` for code 0; otherwise what fuzzylite writes for the code: `not` when negative, the fraction's
/// hedges, and the term when the integer part is not 0 (whether that reads as a proposition is
/// [`build_rule`]'s question).
fn code(value: f64, terms: usize, at: Span<'_>) -> Result<Option<Coded>, FuzzyError> {
    if value == 0.0 {
        return Ok(None);
    }
    let a = value.abs();
    let index = a.floor();
    let fraction = a - index;
    let mut hedges = if value < 0.0 {
        vec![Hedge::Not]
    } else {
        vec![]
    };
    if !is_eq(fraction, 0.0) {
        let (_, h) = HEDGES
            .iter()
            .find(|(f, _)| is_eq(*f, fraction))
            .ok_or_else(|| at.error(format!("no hedge is coded by the fraction {fraction:.3}")))?;
        hedges.extend_from_slice(h);
    }
    if index > terms as f64 {
        return Err(at.error(format!(
            "code {} refers to term {index}, the variable has {terms}",
            at.text
        )));
    }
    Ok(Some((hedges, (index >= 1.0).then(|| index as usize - 1))))
}

/// Input `v`'s proposition as FLL reads what fuzzylite writes: `any` ends it, otherwise it needs a term.
fn proposition(s: Span<'_>, (v, hedges, term): Code) -> Result<Antecedent, FuzzyError> {
    let readable = match hedges.iter().position(|h| *h == Hedge::Any) {
        Some(i) => i + 1 == hedges.len() && term.is_none(),
        None => term.is_some(),
    };
    if !readable {
        return Err(s.error(format!("input {} is coded as no proposition", v + 1)));
    }
    Ok(Antecedent::Proposition(Proposition {
        variable: VariableRef::Input(v),
        hedges,
        term,
    }))
}

fn build_rule(
    s: Span<'_>,
    ins: Vec<Code>,
    outs: Vec<Code>,
    weight: f64,
    or: bool,
) -> Result<EngineRule, FuzzyError> {
    if !weight.is_finite() {
        return Err(s.error("the weight must be finite"));
    }
    let mut antecedent: Option<Antecedent> = None;
    for c in ins {
        let p = proposition(s, c)?;
        antecedent = Some(match antecedent {
            None => p,
            Some(a) if or => Antecedent::Or(Box::new(a), Box::new(p)),
            Some(a) => Antecedent::And(Box::new(a), Box::new(p)),
        });
    }
    let antecedent =
        antecedent.ok_or_else(|| s.error("the rule tests no input (every code is 0)"))?;
    let mut conclusions = Vec::new();
    for (output, hedges, term) in outs {
        let term =
            term.ok_or_else(|| s.error(format!("output {} is coded without a term", output + 1)))?;
        conclusions.push(Conclusion {
            output,
            hedges,
            term,
        });
    }
    if conclusions.is_empty() {
        return Err(s.error("the rule concludes nothing (every output code is 0)"));
    }
    Ok(EngineRule {
        antecedent,
        conclusions,
        weight,
    })
}
