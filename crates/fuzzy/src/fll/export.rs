//! FLL export.

use std::fmt::Write;

use crate::error::FuzzyError;
use crate::mamdani::MamdaniSystem;
use crate::membership::{MembershipFunction, MembershipKind};
use crate::norms::{Aggregation, Implication};
use crate::output::{Defuzzifier, OutputVariable};
use crate::rule::{Connective, Rule};
use crate::variable::{LinguisticVariable, Term};

use super::{KEYWORDS, SAMPLED_MARK, is_identifier};

fn check_name(what: &str, name: &str) -> Result<(), FuzzyError> {
    if is_identifier(name) && !KEYWORDS.contains(&name) {
        Ok(())
    } else {
        Err(FuzzyError::invalid(
            "FLL export",
            format!(
                "{what} name `{name}` is not an FLL identifier (letters, digits, `_`, `.`; not a keyword)"
            ),
        ))
    }
}

/// Shortest text that parses back to exactly `x` (Rust's float formatting round-trips).
fn num(x: f64) -> String {
    format!("{x}")
}

fn term_text(mf: &MembershipFunction) -> String {
    use MembershipKind as K;
    let p: Vec<f64> = match mf.kind() {
        K::Triangle { a, b, c } => vec![*a, *b, *c],
        K::Trapezoid { a, b, c, d } => vec![*a, *b, *c, *d],
        // Ramp: degree 0 at the first parameter, 1 at the second.
        K::LeftShoulder { a, b } => vec![*b, *a],
        K::RightShoulder { a, b } => vec![*a, *b],
        K::Rectangle { a, b } => vec![*a, *b],
        K::Singleton { x } => vec![*x, *x, *x],
        K::Gaussian { mean, sigma } => vec![*mean, *sigma],
        K::Bell {
            centre,
            width,
            slope,
        } => vec![*centre, *width, *slope],
        K::Sigmoid { inflection, slope } => vec![*inflection, *slope],
        K::Polyline { points } => points.iter().flat_map(|&(x, y)| [x, y]).collect(),
    };
    let kind = match mf.kind() {
        K::Triangle { .. } | K::Singleton { .. } => "Triangle",
        K::Trapezoid { .. } => "Trapezoid",
        K::LeftShoulder { .. } | K::RightShoulder { .. } => "Ramp",
        K::Rectangle { .. } => "Rectangle",
        K::Gaussian { .. } => "Gaussian",
        K::Bell { .. } => "Bell",
        K::Sigmoid { .. } => "Sigmoid",
        K::Polyline { .. } => "Discrete",
    };
    let mut s = kind.to_owned();
    for v in p {
        s.push(' ');
        s.push_str(&num(v));
    }
    if mf.height() != 1.0 {
        s.push(' ');
        s.push_str(&num(mf.height()));
    }
    s
}

/// Writes `system` as an FLL engine called `name`. Fails only for names that are not FLL identifiers.
pub fn export(name: &str, system: &MamdaniSystem) -> Result<String, FuzzyError> {
    check_name("engine", name)?;
    let mut s = String::new();
    // Writing to a String cannot fail.
    let _ = writeln!(s, "Engine: {name}");
    for v in system.inputs() {
        write_input(&mut s, v)?;
    }
    for o in system.outputs() {
        write_output(&mut s, o, system.settings().aggregation)?;
    }
    write_rule_block(&mut s, system);
    Ok(s)
}

/// The lines every variable starts with: header, `enabled`, `range`, `lock-range`.
fn write_variable_header(s: &mut String, kind: &str, name: &str, range: (f64, f64), lock: bool) {
    let _ = writeln!(s, "{kind}: {name}");
    let _ = writeln!(s, "  enabled: true");
    let _ = writeln!(s, "  range: {} {}", num(range.0), num(range.1));
    let _ = writeln!(s, "  lock-range: {lock}");
}

/// One `term:` line per term.
fn write_terms(s: &mut String, terms: &[Term]) -> Result<(), FuzzyError> {
    for t in terms {
        check_name("term", &t.name)?;
        let _ = writeln!(s, "  term: {} {}", t.name, term_text(&t.mf));
    }
    Ok(())
}

fn write_input(s: &mut String, v: &LinguisticVariable) -> Result<(), FuzzyError> {
    check_name("variable", v.name())?;
    write_variable_header(s, "InputVariable", v.name(), v.range(), v.lock_range());
    write_terms(s, v.terms())
}

fn write_output(
    s: &mut String,
    o: &OutputVariable,
    aggregation: Aggregation,
) -> Result<(), FuzzyError> {
    check_name("variable", o.name())?;
    write_variable_header(s, "OutputVariable", o.name(), o.range(), o.lock_range());
    let agg = match aggregation {
        Aggregation::Max => "Maximum",
        Aggregation::Sum => "UnboundedSum",
        Aggregation::BoundedSum => "BoundedSum",
    };
    let _ = writeln!(s, "  aggregation: {agg}");
    let _ = writeln!(s, "  defuzzifier: {}", defuzzifier_text(o));
    let default = o.default_value().map_or_else(|| "nan".to_owned(), num);
    let _ = writeln!(s, "  default: {default}");
    let _ = writeln!(s, "  lock-previous: false");
    write_terms(s, o.terms())
}

/// The `defuzzifier:` value; a sampled centroid carries the mark `import` reads back.
fn defuzzifier_text(o: &OutputVariable) -> String {
    let r = o.fallback_resolution();
    match o.defuzzifier() {
        Defuzzifier::Centroid => format!("Centroid {r}"),
        Defuzzifier::SampledCentroid { resolution } => {
            format!("Centroid {resolution} # {SAMPLED_MARK}")
        }
        Defuzzifier::Bisector => format!("Bisector {r}"),
        Defuzzifier::MeanOfMaximum => format!("MeanOfMaximum {r}"),
        Defuzzifier::SmallestOfMaximum => format!("SmallestOfMaximum {r}"),
        Defuzzifier::LargestOfMaximum => format!("LargestOfMaximum {r}"),
        Defuzzifier::WeightedAverage => "WeightedAverage Automatic".to_owned(),
    }
}

/// The one rule block: operators, then one `rule:` line per rule.
fn write_rule_block(s: &mut String, system: &MamdaniSystem) {
    let settings = system.settings();
    let _ = writeln!(s, "RuleBlock: rules");
    let _ = writeln!(s, "  enabled: true");
    let implication = match settings.implication {
        Implication::Min => "Minimum",
        Implication::Product => "AlgebraicProduct",
    };
    let _ = writeln!(s, "  conjunction: {}", settings.and.fll_name());
    let _ = writeln!(s, "  disjunction: {}", settings.or.fll_name());
    let _ = writeln!(s, "  implication: {implication}");
    let _ = writeln!(s, "  activation: General");
    for rule in system.rules() {
        let _ = writeln!(s, "  rule: {}", rule_text(system, rule));
    }
}

/// `if A and/or B then C [and D] [with w]`.
fn rule_text(system: &MamdaniSystem, rule: &Rule) -> String {
    let joiner = match rule.connective {
        Connective::And => " and ",
        Connective::Or => " or ",
    };
    let ante: Vec<String> = rule
        .antecedent
        .iter()
        .map(|a| {
            let v = &system.inputs()[a.variable];
            let not = if a.negated { "not " } else { "" };
            format!("{} is {not}{}", v.name(), v.terms()[a.term].name)
        })
        .collect();
    let cons: Vec<String> = rule
        .consequents
        .iter()
        .map(|c| {
            let o = &system.outputs()[c.output];
            format!("{} is {}", o.name(), o.terms()[c.term].name)
        })
        .collect();
    let mut text = format!("if {} then {}", ante.join(joiner), cons.join(" and "));
    if rule.weight != 1.0 {
        let _ = write!(text, " with {}", num(rule.weight));
    }
    text
}
