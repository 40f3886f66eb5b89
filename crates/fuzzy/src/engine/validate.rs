//! Consistency checks of an engine's parts: everything fuzzylite would reject at run time (a missing
//! operator, an index out of range) is an error at construction.

use crate::error::FuzzyError;

use super::RuleBlock;
use super::rule::{Antecedent, EngineRule, MAX_ANTECEDENT_DEPTH, VariableRef};
use super::variable::{EngineInput, EngineOutput, check_engine_range, check_output_range};

pub(super) fn engine(
    inputs: &[EngineInput],
    outputs: &[EngineOutput],
    blocks: &[RuleBlock],
) -> Result<(), FuzzyError> {
    let mut names: Vec<&str> = Vec::new();
    // Term names may repeat within a variable, as in fuzzylite: rules refer to the first of them.
    for name in inputs
        .iter()
        .map(|v| &v.name)
        .chain(outputs.iter().map(|v| &v.name))
    {
        if names.contains(&name.as_str()) {
            return Err(FuzzyError::DuplicateName {
                what: "engine variables".into(),
                name: name.clone(),
            });
        }
        names.push(name);
    }
    for v in inputs {
        check_engine_range(&format!("variable `{}`", v.name), v.range)?;
    }
    for o in outputs {
        check_output_range(
            &format!("variable `{}`", o.name),
            o.range,
            o.defuzzifier.resolution().is_some(),
            o.lock_range,
        )?;
    }
    for o in outputs {
        output(o)?;
    }
    for (b, block) in blocks.iter().enumerate() {
        for (r, rule) in block.rules.iter().enumerate() {
            let what = format!("rule block {b}, rule {r}");
            rule_refs(&what, rule, inputs, outputs)?;
            operators(&what, block, rule, outputs)?;
        }
    }
    Ok(())
}

fn output(o: &EngineOutput) -> Result<(), FuzzyError> {
    if let Some(d) = o.default {
        crate::error::finite(&o.name, "default", d)?;
    }
    match o.defuzzifier.resolution() {
        Some(0) => Err(FuzzyError::invalid(&o.name, "resolution must be >= 1")),
        Some(_) if o.aggregation.is_none() => Err(FuzzyError::invalid(
            &o.name,
            "an integral defuzzifier needs an aggregation",
        )),
        _ => Ok(()),
    }
}

fn rule_refs(
    what: &str,
    rule: &EngineRule,
    inputs: &[EngineInput],
    outputs: &[EngineOutput],
) -> Result<(), FuzzyError> {
    crate::error::finite(what, "weight", rule.weight)?;
    if rule.conclusions.is_empty() {
        return Err(FuzzyError::too_few(&format!("{what} conclusions"), 1, 0));
    }
    // Before anything recurses over the tree.
    let depth = rule.antecedent.depth();
    if depth > MAX_ANTECEDENT_DEPTH {
        return Err(FuzzyError::invalid(
            what,
            format!("the antecedent is {depth} levels deep, more than {MAX_ANTECEDENT_DEPTH}"),
        ));
    }
    let mut result = Ok(());
    rule.antecedent.for_each_proposition(&mut |p| {
        let terms = match p.variable {
            VariableRef::Input(v) => inputs.get(v).map(|x| x.terms.len()),
            VariableRef::Output(o) => outputs.get(o).map(|x| x.terms.len()),
        };
        let ok = match (terms, p.term) {
            (None, _) => false,
            (Some(n), Some(t)) => t < n,
            (Some(_), None) => p.hedges.last() == Some(&super::Hedge::Any),
        };
        if !ok && result.is_ok() {
            result = Err(FuzzyError::invalid(
                what,
                "a proposition names no valid variable and term",
            ));
        }
    });
    result?;
    for c in &rule.conclusions {
        let n = outputs
            .get(c.output)
            .ok_or_else(|| {
                FuzzyError::out_of_range(&format!("{what} output"), c.output, outputs.len())
            })?
            .terms
            .len();
        if c.term >= n {
            return Err(FuzzyError::out_of_range(&format!("{what} term"), c.term, n));
        }
    }
    Ok(())
}

fn operators(
    what: &str,
    block: &RuleBlock,
    rule: &EngineRule,
    outputs: &[EngineOutput],
) -> Result<(), FuzzyError> {
    let a: &Antecedent = &rule.antecedent;
    if a.uses(true) && block.conjunction.is_none() {
        return Err(FuzzyError::invalid(
            what,
            "`and` needs the block's conjunction",
        ));
    }
    if a.uses(false) && block.disjunction.is_none() {
        return Err(FuzzyError::invalid(
            what,
            "`or` needs the block's disjunction",
        ));
    }
    let integral = rule
        .conclusions
        .iter()
        .any(|c| outputs[c.output].defuzzifier.resolution().is_some());
    if integral && block.implication.is_none() {
        return Err(FuzzyError::invalid(
            what,
            "a conclusion on an integral-defuzzified output needs the block's implication",
        ));
    }
    Ok(())
}
