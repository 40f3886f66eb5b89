//! Building a [`MamdaniSystem`] from parsed FLL variables and rule blocks.

use crate::error::FuzzyError;
use crate::mamdani::MamdaniSystem;
use crate::membership::MembershipFunction;
use crate::norms::{Aggregation, Implication, SNorm, TNorm};
use crate::output::{Defuzzifier, OutputVariable};
use crate::settings::InferenceSettings;
use crate::variable::{LinguisticVariable, Term};

use super::lexer::{Pos, err};
use super::parser::{BlockBuilder, MamdaniImport, RawTerm, VarBuilder};
use super::rules::parse_rule;

pub(super) fn build(
    name: String,
    inputs: Vec<VarBuilder>,
    outputs: Vec<VarBuilder>,
    blocks: Vec<BlockBuilder>,
) -> Result<MamdaniImport, FuzzyError> {
    let mut settings = InferenceSettings::default();
    let mut aggregation = None::<Aggregation>;
    for o in &outputs {
        same_everywhere(
            &mut aggregation,
            o.aggregation,
            "all outputs must use the same aggregation",
        )?;
    }
    if let Some(a) = aggregation {
        settings.aggregation = a;
    }
    let mut seen = (None::<TNorm>, None::<SNorm>, None::<Implication>);
    for b in &blocks {
        same_everywhere(
            &mut seen.0,
            b.conjunction,
            "all rule blocks must use the same conjunction",
        )?;
        same_everywhere(
            &mut seen.1,
            b.disjunction,
            "all rule blocks must use the same disjunction",
        )?;
        same_everywhere(
            &mut seen.2,
            b.implication,
            "all rule blocks must use the same implication",
        )?;
    }
    settings.and = seen.0.unwrap_or_default();
    settings.or = seen.1.unwrap_or_default();
    settings.implication = seen.2.unwrap_or_default();

    let all: Vec<&VarBuilder> = inputs.iter().chain(&outputs).collect();
    for (i, v) in all.iter().enumerate() {
        if all[..i].iter().any(|o| o.name == v.name) {
            return Err(err(
                v.pos.line,
                v.pos.col,
                format!("duplicate variable `{}`", v.name),
            ));
        }
    }
    let ins = inputs
        .into_iter()
        .map(build_input)
        .collect::<Result<Vec<_>, _>>()?;
    let outs = outputs
        .into_iter()
        .map(build_output)
        .collect::<Result<Vec<_>, _>>()?;
    let mut rules = Vec::new();
    for b in &blocks {
        for (text, line, col) in &b.rules {
            rules.push(parse_rule(text, *line, *col, &ins, &outs)?);
        }
    }
    let system = MamdaniSystem::new(ins, outs, rules, settings)
        .map_err(|e| err(1, 1, format!("inconsistent engine: {e}")))?;
    Ok(MamdaniImport { name, system })
}

/// Records `next` in `seen`, failing at `next`'s position if an earlier statement chose another value:
/// the engine has one setting per operator, so every block (or output) must agree.
fn same_everywhere<T: Copy + PartialEq>(
    seen: &mut Option<T>,
    next: Option<(T, Pos)>,
    message: &str,
) -> Result<(), FuzzyError> {
    if let Some((t, p)) = next {
        if seen.is_some_and(|s| s != t) {
            return Err(err(p.line, p.col, message));
        }
        *seen = Some(t);
    }
    Ok(())
}

fn check_names(v: &VarBuilder) -> Result<(), FuzzyError> {
    for (i, (n, _, p)) in v.terms.iter().enumerate() {
        if v.terms[..i].iter().any(|t| &t.0 == n) {
            return Err(err(
                p.line,
                p.col,
                format!("duplicate term `{n}` in `{}`", v.name),
            ));
        }
    }
    Ok(())
}

fn build_input(v: VarBuilder) -> Result<LinguisticVariable, FuzzyError> {
    check_names(&v)?;
    let (min, max) = v.range.ok_or_else(|| {
        err(
            v.pos.line,
            v.pos.col,
            format!("input `{}` has no range", v.name),
        )
    })?;
    let terms = v
        .terms
        .into_iter()
        .map(|(n, raw, p)| match raw {
            RawTerm::Mf(mf) => Ok(Term::new(n, mf)),
            RawTerm::Constant(c) => MembershipFunction::polyline(vec![(min, c), (max, c)])
                .map(|mf| Term::new(n, mf))
                .map_err(|e| err(p.line, p.col, format!("Constant term: {e}"))),
        })
        .collect::<Result<Vec<_>, _>>()?;
    LinguisticVariable::new(v.name, min, max, terms)
        .map(|x| x.with_lock_range(v.lock_range))
        .map_err(|e| err(v.pos.line, v.pos.col, e.to_string()))
}

fn build_output(v: VarBuilder) -> Result<OutputVariable, FuzzyError> {
    check_names(&v)?;
    let (min, max) = v.range.ok_or_else(|| {
        err(
            v.pos.line,
            v.pos.col,
            format!("output `{}` has no range", v.name),
        )
    })?;
    let weighted = matches!(v.defuzzifier, Some((Defuzzifier::WeightedAverage, _, _)));
    let terms = v
        .terms
        .into_iter()
        .map(|(n, raw, p)| match raw {
            RawTerm::Mf(mf) if weighted && is_monotonic(&mf) => Err(err(
                p.line,
                p.col,
                "fuzzylite evaluates WeightedAverage over a monotonic term (Ramp, Sigmoid) as Tsukamoto, \
                 which a Mamdani system cannot represent: read this file with `fll::import_with`",
            )),
            RawTerm::Mf(mf) => Ok(Term::new(n, mf)),
            RawTerm::Constant(c) if weighted => MembershipFunction::singleton(c)
                .map(|mf| Term::new(n, mf))
                .map_err(|e| err(p.line, p.col, e.to_string())),
            RawTerm::Constant(_) => Err(err(
                p.line,
                p.col,
                "Constant output terms need the WeightedAverage defuzzifier",
            )),
        })
        .collect::<Result<Vec<_>, _>>()?;
    let at = |e: FuzzyError| err(v.pos.line, v.pos.col, e.to_string());
    let mut out = OutputVariable::new(v.name, min, max, terms).map_err(at)?;
    if let Some((d, resolution, p)) = v.defuzzifier {
        let at = |e: FuzzyError| err(p.line, p.col, e.to_string());
        out = out.with_defuzzifier(d).map_err(at)?;
        if let (
            Defuzzifier::Centroid
            | Defuzzifier::Bisector
            | Defuzzifier::MeanOfMaximum
            | Defuzzifier::SmallestOfMaximum
            | Defuzzifier::LargestOfMaximum,
            Some(r),
        ) = (d, resolution)
        {
            out = out.with_fallback_resolution(r).map_err(at)?;
        }
    }
    out.with_default(v.default)
        .map(|o| o.with_lock_range(v.lock_range))
        .map_err(at)
}

/// Ramps (imported as shoulders) and sigmoids: the terms fuzzylite inverts under a weighted average.
fn is_monotonic(mf: &MembershipFunction) -> bool {
    use crate::membership::MembershipKind as K;
    matches!(
        mf.kind(),
        K::LeftShoulder { .. } | K::RightShoulder { .. } | K::Sigmoid { .. }
    )
}
