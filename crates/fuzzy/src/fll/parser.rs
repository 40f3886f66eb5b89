//! FLL parsing for [`import_mamdani`]: statements into variable and rule-block builders (Mamdani systems).

use crate::error::FuzzyError;
use crate::membership::MembershipFunction;
use crate::norms::{Aggregation, Implication, SNorm, TNorm};
use crate::output::Defuzzifier;

use super::builder::build;
use super::lexer::{
    Pos, Statement, Tok, boolean, err, exactly, finite_number, identifier, number, require_enabled,
    resolution_number, statement,
};
use super::{SAMPLED_MARK, split_term};
use crate::mamdani::MamdaniSystem;

/// What an FLL `Centroid <resolution>` becomes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CentroidImport {
    /// The exact centroid (the resolution only sets the fallback for non-piecewise-linear terms).
    #[default]
    Exact,
    /// The midpoint-rule centroid at the file's resolution, as fuzzylite computes it.
    Sampled,
}

/// Options of [`import_mamdani`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MamdaniImportOptions {
    /// How `Centroid` defuzzifiers are read; a `# sampled` comment after the resolution always means sampled.
    pub centroid: CentroidImport,
}

/// What [`import_mamdani`] reads: the engine's name and its Mamdani system.
#[derive(Debug, Clone, PartialEq)]
pub struct MamdaniImport {
    /// The `Engine:` name (empty if the file has none).
    pub name: String,
    /// The controller.
    pub system: MamdaniSystem,
}

#[derive(Debug)]
pub(super) struct VarBuilder {
    pub name: String,
    pub pos: Pos,
    pub range: Option<(f64, f64)>,
    pub lock_range: bool,
    pub terms: Vec<(String, RawTerm, Pos)>,
    // Outputs only.
    pub aggregation: Option<(Aggregation, Pos)>,
    pub defuzzifier: Option<(Defuzzifier, Option<usize>, Pos)>,
    pub default: Option<f64>,
}

#[derive(Debug, Clone)]
pub(super) enum RawTerm {
    Mf(MembershipFunction),
    Constant(f64),
}

#[derive(Debug, Default)]
pub(super) struct BlockBuilder {
    pub conjunction: Option<(TNorm, Pos)>,
    pub disjunction: Option<(SNorm, Pos)>,
    pub implication: Option<(Implication, Pos)>,
    pub rules: Vec<(String, usize, usize)>,
}

enum Section {
    None,
    Input,
    Output,
    Block,
}

impl VarBuilder {
    fn new(name: String, pos: Pos) -> Self {
        Self {
            name,
            pos,
            range: None,
            lock_range: false,
            terms: Vec::new(),
            aggregation: None,
            defuzzifier: None,
            default: None,
        }
    }
}

/// Reads the Mamdani subset of FLL into a [`MamdaniSystem`], the crate's own piecewise-linear
/// controller (exact centroids, sparse product rule bases, [`export`](super::export) back to FLL).
///
/// A named subset: it refuses, as [`FuzzyError::Fll`] naming the line and column, what a
/// [`MamdaniSystem`] cannot represent: activation methods other than `General`, hedges other than `not`,
/// Takagi-Sugeno `Linear` / `Constant` / `Function` outputs, disabled blocks or variables, `lock-previous`,
/// mixed `and` / `or` or parentheses in one antecedent, chained rules, and a `WeightedAverage` over `Ramp`
/// or `Sigmoid` terms (fuzzylite evaluates those as Tsukamoto). To read any fuzzylite 6 engine, use
/// [`import`](super::import).
pub fn import_mamdani(
    text: &str,
    options: MamdaniImportOptions,
) -> Result<MamdaniImport, FuzzyError> {
    let mut name = String::new();
    let mut inputs: Vec<VarBuilder> = Vec::new();
    let mut outputs: Vec<VarBuilder> = Vec::new();
    let mut blocks: Vec<BlockBuilder> = Vec::new();
    let mut section = Section::None;
    for (i, raw) in text.lines().enumerate() {
        let Some(st) = statement(i + 1, raw) else {
            continue;
        };
        let st = st?;
        match st.key {
            "Engine" => {
                name = st.rest.to_owned();
                section = Section::None;
            }
            "description" => {}
            "InputVariable" | "OutputVariable" => {
                let var = VarBuilder::new(identifier(st.pos.line, &st.value, st.key)?, st.pos);
                if st.key == "InputVariable" {
                    inputs.push(var);
                    section = Section::Input;
                } else {
                    outputs.push(var);
                    section = Section::Output;
                }
            }
            "RuleBlock" => {
                blocks.push(BlockBuilder::default());
                section = Section::Block;
            }
            _ => section_entry(
                &section,
                &mut inputs,
                &mut outputs,
                &mut blocks,
                &st,
                options,
            )?,
        }
    }
    build(name, inputs, outputs, blocks)
}

/// A statement inside the open variable or rule block.
fn section_entry(
    section: &Section,
    inputs: &mut [VarBuilder],
    outputs: &mut [VarBuilder],
    blocks: &mut [BlockBuilder],
    st: &Statement<'_>,
    options: MamdaniImportOptions,
) -> Result<(), FuzzyError> {
    let (line, key_col) = (st.pos.line, st.pos.col);
    match section {
        Section::None => Err(err(
            line,
            key_col,
            format!("unknown or misplaced keyword `{}`", st.key),
        )),
        Section::Input | Section::Output => {
            let is_output = matches!(section, Section::Output);
            let var = if is_output {
                outputs.last_mut()
            } else {
                inputs.last_mut()
            }
            .ok_or_else(|| err(line, key_col, "no variable is open"))?;
            variable_entry(
                var, is_output, st.key, &st.value, st.comment, st.pos, options,
            )
        }
        Section::Block => {
            let block = blocks
                .last_mut()
                .ok_or_else(|| err(line, key_col, "no rule block is open"))?;
            block_entry(block, st.key, &st.value, st.rest, st.pos, st.rest_col)
        }
    }
}

fn variable_entry(
    var: &mut VarBuilder,
    is_output: bool,
    key: &str,
    value: &[Tok<'_>],
    comment: &str,
    pos: Pos,
    options: MamdaniImportOptions,
) -> Result<(), FuzzyError> {
    let line = pos.line;
    let end = pos.col + key.len() + 1;
    match key {
        "enabled" => require_enabled(
            line,
            key,
            value,
            end,
            "disabled variables are not supported",
        )?,
        "range" => {
            let [a, b] = exactly::<2>(line, key, value, end)?;
            var.range = Some((finite_number(line, a)?, finite_number(line, b)?));
        }
        "lock-range" => {
            let [t] = exactly::<1>(line, key, value, end)?;
            var.lock_range = boolean(line, t)?;
        }
        "term" | "Term" => {
            let (term_name, raw) = term(line, value, end)?;
            var.terms.push((term_name, raw, pos));
        }
        "aggregation" | "accumulation" if is_output => {
            let [t] = exactly::<1>(line, key, value, end)?;
            var.aggregation = Some((aggregation(line, t)?, Pos { line, col: t.col }));
        }
        "defuzzifier" if is_output => {
            var.defuzzifier = Some(defuzzifier(line, value, end, comment, options)?);
        }
        "default" if is_output => {
            let [t] = exactly::<1>(line, key, value, end)?;
            let v = number(line, t)?;
            var.default = if v.is_nan() {
                None
            } else if v.is_finite() {
                Some(v)
            } else {
                return Err(err(line, t.col, "an infinite default is not supported"));
            };
        }
        "lock-previous" | "lock-valid" if is_output => {
            let [t] = exactly::<1>(line, key, value, end)?;
            if boolean(line, t)? {
                return Err(err(
                    line,
                    t.col,
                    "`lock-previous: true` (stateful outputs) is not supported",
                ));
            }
        }
        _ => {
            return Err(err(
                line,
                pos.col,
                format!("unknown keyword `{key}` in a variable"),
            ));
        }
    }
    Ok(())
}

fn term(line: usize, value: &[Tok<'_>], end: usize) -> Result<(String, RawTerm), FuzzyError> {
    let (name, kind, params) = split_term(line, value, end)?;
    let nums = params
        .iter()
        .map(|t| finite_number(line, *t))
        .collect::<Result<Vec<f64>, _>>()?;
    match kind.text {
        "Constant" => {
            let [v] = nums[..] else {
                return Err(err(
                    line,
                    kind.col,
                    format!("Constant expects 1 parameter, found {}", nums.len()),
                ));
            };
            Ok((name.text.to_owned(), RawTerm::Constant(v)))
        }
        "Linear" | "Function" => Err(err(
            line,
            kind.col,
            format!(
                "{} terms (Takagi-Sugeno outputs) are not supported here: use `fll::import_with`",
                kind.text
            ),
        )),
        _ => Ok((
            name.text.to_owned(),
            RawTerm::Mf(shaped(line, *kind, &nums)?),
        )),
    }
}

fn block_entry(
    block: &mut BlockBuilder,
    key: &str,
    value: &[Tok<'_>],
    rest: &str,
    pos: Pos,
    rest_col: usize,
) -> Result<(), FuzzyError> {
    let line = pos.line;
    let end = pos.col + key.len() + 1;
    match key {
        "enabled" => require_enabled(
            line,
            key,
            value,
            end,
            "disabled rule blocks are not supported",
        )?,
        "conjunction" => {
            let [t] = exactly::<1>(line, key, value, end)?;
            let p = Pos { line, col: t.col };
            block.conjunction = match t.text {
                "Minimum" => Some((TNorm::Min, p)),
                "AlgebraicProduct" => Some((TNorm::Product, p)),
                "none" => None,
                s => {
                    return Err(err(
                        line,
                        t.col,
                        format!("conjunction `{s}` is not supported (Minimum, AlgebraicProduct)"),
                    ));
                }
            };
        }
        "disjunction" => {
            let [t] = exactly::<1>(line, key, value, end)?;
            let p = Pos { line, col: t.col };
            block.disjunction = match t.text {
                "Maximum" => Some((SNorm::Max, p)),
                "AlgebraicSum" => Some((SNorm::ProbabilisticSum, p)),
                "BoundedSum" => Some((SNorm::BoundedSum, p)),
                "none" => None,
                s => {
                    return Err(err(
                        line,
                        t.col,
                        format!(
                            "disjunction `{s}` is not supported (Maximum, AlgebraicSum, BoundedSum)"
                        ),
                    ));
                }
            };
        }
        "implication" | "activation" => implication_entry(block, key, value, line, end)?,
        "rule" | "Rule" => block.rules.push((rest.to_owned(), line, rest_col)),
        _ => {
            return Err(err(
                line,
                pos.col,
                format!("unknown keyword `{key}` in a rule block"),
            ));
        }
    }
    Ok(())
}

/// An `aggregation:` value among those a Mamdani system has.
fn aggregation(line: usize, t: Tok<'_>) -> Result<Aggregation, FuzzyError> {
    let agg = match t.text {
        "Maximum" => Aggregation::Max,
        "UnboundedSum" => Aggregation::Sum,
        "BoundedSum" => Aggregation::BoundedSum,
        s => {
            return Err(err(
                line,
                t.col,
                format!("aggregation `{s}` is not supported (Maximum, UnboundedSum, BoundedSum)"),
            ));
        }
    };
    Ok(agg)
}

/// A `defuzzifier:` value: the defuzzifier, its resolution if written, and where its kind is.
fn defuzzifier(
    line: usize,
    value: &[Tok<'_>],
    end: usize,
    comment: &str,
    options: MamdaniImportOptions,
) -> Result<(Defuzzifier, Option<usize>, Pos), FuzzyError> {
    let Some(kind) = value.first() else {
        return Err(err(line, end, "`defuzzifier` needs a value"));
    };
    let resolution = match value.get(1) {
        Some(t) if kind.text != "WeightedAverage" => Some(resolution_number(line, *t)?),
        Some(t) if !matches!(t.text, "Automatic" | "TakagiSugeno") => {
            return Err(err(
                line,
                t.col,
                format!("weighted average type `{}` is not supported", t.text),
            ));
        }
        _ => None,
    };
    if value.len() > 2 {
        return Err(err(
            line,
            value[2].col,
            "unexpected value after the defuzzifier",
        ));
    }
    let sampled = comment == SAMPLED_MARK || options.centroid == CentroidImport::Sampled;
    let d = match kind.text {
        "Centroid" if sampled => Defuzzifier::SampledCentroid {
            resolution: resolution.unwrap_or(100),
        },
        "Centroid" => Defuzzifier::Centroid,
        "Bisector" => Defuzzifier::Bisector,
        "MeanOfMaximum" => Defuzzifier::MeanOfMaximum,
        "SmallestOfMaximum" => Defuzzifier::SmallestOfMaximum,
        "LargestOfMaximum" => Defuzzifier::LargestOfMaximum,
        "WeightedAverage" => Defuzzifier::WeightedAverage,
        s => {
            return Err(err(
                line,
                kind.col,
                format!("defuzzifier `{s}` is not supported"),
            ));
        }
    };
    Ok((
        d,
        resolution,
        Pos {
            line,
            col: kind.col,
        },
    ))
}

/// A term with a shape (every kind but `Constant`), its parameters and optional height read.
fn shaped(line: usize, kind: Tok<'_>, nums: &[f64]) -> Result<MembershipFunction, FuzzyError> {
    let bad = |e: FuzzyError| err(line, kind.col, format!("{} term: {e}", kind.text));
    let arity = |n: usize| -> Result<(&[f64], f64), FuzzyError> {
        match nums.len() {
            k if k == n => Ok((nums, 1.0)),
            k if k == n + 1 => Ok((&nums[..n], nums[n])),
            k => Err(err(
                line,
                kind.col,
                format!(
                    "{} expects {n} parameters (and an optional height), found {k}",
                    kind.text
                ),
            )),
        }
    };
    let with_height = |mf: Result<MembershipFunction, FuzzyError>, h: f64| {
        mf.and_then(|m| m.with_height(h)).map_err(bad)
    };
    let mf = match kind.text {
        "Triangle" => {
            let (p, h) = arity(3)?;
            if p[0] == p[1] && p[1] == p[2] {
                with_height(MembershipFunction::singleton(p[0]), h)?
            } else {
                with_height(MembershipFunction::triangle(p[0], p[1], p[2]), h)?
            }
        }
        "Trapezoid" => {
            let (p, h) = arity(4)?;
            with_height(MembershipFunction::trapezoid(p[0], p[1], p[2], p[3]), h)?
        }
        "Ramp" => {
            let (p, h) = arity(2)?;
            let mf = if p[0] < p[1] {
                MembershipFunction::right_shoulder(p[0], p[1])
            } else {
                MembershipFunction::left_shoulder(p[1], p[0])
            };
            with_height(mf, h)?
        }
        "Rectangle" => {
            let (p, h) = arity(2)?;
            with_height(MembershipFunction::rectangle(p[0], p[1]), h)?
        }
        "Gaussian" => {
            let (p, h) = arity(2)?;
            with_height(MembershipFunction::gaussian(p[0], p[1]), h)?
        }
        "Bell" => {
            let (p, h) = arity(3)?;
            with_height(MembershipFunction::bell(p[0], p[1], p[2]), h)?
        }
        "Sigmoid" => {
            let (p, h) = arity(2)?;
            with_height(MembershipFunction::sigmoid(p[0], p[1]), h)?
        }
        "Discrete" => {
            let (pairs, h) = if nums.len() % 2 == 1 {
                (&nums[..nums.len() - 1], nums[nums.len() - 1])
            } else {
                (nums, 1.0)
            };
            let points = pairs.chunks(2).map(|c| (c[0], c[1])).collect();
            with_height(MembershipFunction::polyline(points), h)?
        }
        s => {
            return Err(err(
                line,
                kind.col,
                format!("term kind `{s}` is not supported"),
            ));
        }
    };
    Ok(mf)
}

/// `implication:`, or fuzzylite 5's `activation:` naming the implication; fuzzylite 6's `activation:` names
/// the activation method, of which only `General` (every rule fires) is supported here.
fn implication_entry(
    block: &mut BlockBuilder,
    key: &str,
    value: &[Tok<'_>],
    line: usize,
    end: usize,
) -> Result<(), FuzzyError> {
    let [t] = exactly::<1>(line, key, value, end)?;
    let p = Pos { line, col: t.col };
    // Before fuzzylite 6, `activation:` named the implication operator; since then it names the
    // activation method, of which only `General` (every rule fires) is supported.
    block.implication = match (key, t.text) {
        ("activation", "General") => block.implication,
        (_, "Minimum") => Some((Implication::Min, p)),
        (_, "AlgebraicProduct") => Some((Implication::Product, p)),
        ("implication", "none") => None,
        ("activation", s) => {
            return Err(err(
                line,
                t.col,
                format!("activation method `{s}` is not supported (General only)"),
            ));
        }
        (_, s) => {
            return Err(err(
                line,
                t.col,
                format!("implication `{s}` is not supported (Minimum, AlgebraicProduct)"),
            ));
        }
    };
    Ok(())
}
