//! FLL into a fuzzylite-compatible [`Engine`]: every statement of fuzzylite 6 (and fuzzylite 5's
//! `accumulation`, `lock-valid` and implication-valued `activation`).

use crate::engine::{
    Activation, Comparison, Engine, EngineDefuzzifier, EngineInput, EngineOutput, EngineRule,
    IntegralMode, RuleBlock, Source, WeightedType,
};
use crate::error::FuzzyError;
use crate::norms::{SNorm, TNorm};

use super::lexer::{
    Pos, Statement, Tok, boolean, err, exactly, finite_number, identifier, number,
    resolution_number, statement,
};
use super::rule_tree::{Names, parse_engine_rule};
use super::shapes::{TermDecl, term_decl};

/// Options of [`import_with`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct EngineImportOptions {
    /// How centroids and bisectors are computed.
    pub mode: IntegralMode,
    /// What to do with a `rule:` whose text cannot be read.
    pub bad_rules: BadRules,
}

/// What [`import_with`] does with a rule whose text it cannot read (an empty or unfinished antecedent,
/// an unknown variable, term or hedge, a stray word).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BadRules {
    /// [`FuzzyError::Fll`] with the line and column of the offending word.
    #[default]
    Error,
    /// Leave the rule out, as fuzzylite 6 does: it logs the error and keeps the rule unloaded, and an
    /// unloaded rule is skipped by every activation method, so it never fires and counts for none of
    /// `First`, `Last`, `Highest`, `Lowest`, `Proportional`, `Threshold`. fuzzylite's own conversions of
    /// MATLAB `.fis` files write such rules (`if  then y is B` for a rule whose antecedent is all "any").
    Skip,
}

/// A variable read but not yet built (every importer, FLL, FIS and FCL, fills these and
/// [`Doc::build`] makes the engine).
#[derive(Debug)]
pub(crate) struct VarDecl {
    pub name: String,
    pub pos: Pos,
    pub range: Option<(f64, f64)>,
    pub enabled: bool,
    pub lock_range: bool,
    pub terms: Vec<TermDecl>,
    pub aggregation: Option<SNorm>,
    pub defuzzifier: Option<(EngineDefuzzifier, Pos)>,
    pub default: Option<f64>,
    pub lock_previous: bool,
}

/// A rule read but not yet built: FLL rule text (parsed once every name is known) or a rule an importer
/// built itself (an `Err` is a rule fuzzylite would leave unloaded, handled by [`BadRules`]).
#[derive(Debug)]
pub(crate) enum RuleDecl {
    Text {
        text: String,
        line: usize,
        col: usize,
    },
    Built(Result<EngineRule, FuzzyError>),
}

/// A rule block read but not yet built.
#[derive(Debug)]
pub(crate) struct BlockDecl {
    pub block: RuleBlock,
    pub rules: Vec<RuleDecl>,
}

/// An engine read but not yet built.
#[derive(Default)]
pub(crate) struct Doc {
    pub name: String,
    pub inputs: Vec<VarDecl>,
    pub outputs: Vec<VarDecl>,
    pub blocks: Vec<BlockDecl>,
}

/// An empty, enabled rule block with no operators and the `General` activation, as fuzzylite starts one.
pub(crate) fn block_decl(name: &str) -> BlockDecl {
    BlockDecl {
        block: RuleBlock {
            name: name.to_owned(),
            enabled: true,
            conjunction: None,
            disjunction: None,
            implication: None,
            activation: Activation::General,
            rules: Vec::new(),
        },
        rules: Vec::new(),
    }
}

enum Section {
    None,
    Input,
    Output,
    Block,
}

/// Reads any fuzzylite 6 engine (FLL) into an [`Engine`] with the default [`EngineImportOptions`]:
/// the front door of the FuzzyLite Language. Errors are [`FuzzyError::Fll`] with the line and column.
///
/// ```
/// let engine = fuzzy::fll::import(
///     "Engine: dimmer
/// InputVariable: ambient
///   range: 0.000 1.000
///   term: DARK Triangle 0.000 0.250 0.500
///   term: BRIGHT Triangle 0.500 0.750 1.000
/// OutputVariable: power
///   range: 0.000 0.000
///   defuzzifier: WeightedAverage TakagiSugeno
///   default: nan
///   term: LOW Constant 0.250
///   term: HIGH Linear 1.000 0.000
/// RuleBlock:
///   conjunction: none
///   rule: if ambient is DARK then power is HIGH
///   rule: if ambient is BRIGHT then power is LOW",
/// )?;
/// // At 0.25 only DARK fires: HIGH = 1.0 x ambient. The output's range (0, 0) does not enter a
/// // Takagi-Sugeno output, so fuzzylite accepts it, and so does this importer.
/// let power = engine.evaluate(&[0.25])?[0].expect("a rule fired");
/// assert!((power - 0.25).abs() < 1e-12);
/// # Ok::<(), fuzzy::FuzzyError>(())
/// ```
pub fn import(text: &str) -> Result<Engine, FuzzyError> {
    import_with(text, EngineImportOptions::default())
}

/// Reads any fuzzylite 6 engine (FLL) into an [`Engine`] with the given options (sampled or exact
/// integration, what to do with a rule that does not parse); errors carry the line and column.
pub fn import_with(text: &str, options: EngineImportOptions) -> Result<Engine, FuzzyError> {
    let mut doc = Doc::default();
    let mut section = Section::None;
    for (i, raw) in text.lines().enumerate() {
        let Some(st) = statement(i + 1, raw) else {
            continue;
        };
        let st = st?;
        section = doc.statement(section, &st)?;
    }
    doc.build(options)
}

/// A variable with fuzzylite's defaults (enabled, no lock, no range, terms or defuzzifier).
pub(crate) fn var_decl(name: String, pos: Pos) -> VarDecl {
    VarDecl {
        name,
        pos,
        range: None,
        enabled: true,
        lock_range: false,
        terms: Vec::new(),
        aggregation: None,
        defuzzifier: None,
        default: None,
        lock_previous: false,
    }
}

impl Doc {
    fn statement(&mut self, section: Section, st: &Statement<'_>) -> Result<Section, FuzzyError> {
        let line = st.pos.line;
        Ok(match st.key {
            "Engine" => {
                self.name = st.rest.to_owned();
                Section::None
            }
            "description" => section,
            "InputVariable" => {
                self.inputs
                    .push(var_decl(identifier(line, &st.value, st.key)?, st.pos));
                Section::Input
            }
            "OutputVariable" => {
                self.outputs
                    .push(var_decl(identifier(line, &st.value, st.key)?, st.pos));
                Section::Output
            }
            "RuleBlock" => {
                self.blocks.push(block_decl(st.rest));
                Section::Block
            }
            _ => {
                match section {
                    Section::None => {
                        return Err(err(
                            line,
                            st.pos.col,
                            format!("unknown or misplaced keyword `{}`", st.key),
                        ));
                    }
                    Section::Input => variable_statement(last(&mut self.inputs), false, st)?,
                    Section::Output => variable_statement(last(&mut self.outputs), true, st)?,
                    Section::Block => block_statement(last(&mut self.blocks), st)?,
                }
                section
            }
        })
    }

    /// The engine: terms, rules (by `options.bad_rules`) and the engine's own checks.
    pub(crate) fn build(self, options: EngineImportOptions) -> Result<Engine, FuzzyError> {
        let resolve = |name: &str| {
            if let Some(i) = self.inputs.iter().position(|v| v.name == name) {
                return Some(Source::Input(i));
            }
            self.outputs
                .iter()
                .position(|v| v.name == name)
                .map(Source::Output)
        };
        let mut inputs = Vec::new();
        for v in &self.inputs {
            inputs.push(EngineInput {
                name: v.name.clone(),
                range: v.range()?,
                terms: v.build_terms(&resolve)?,
                enabled: v.enabled,
                lock_range: v.lock_range,
            });
        }
        let mut outputs = Vec::new();
        for v in &self.outputs {
            outputs.push(v.build_output(&resolve)?);
        }
        let names = Names {
            inputs: self
                .inputs
                .iter()
                .map(|v| (v.name.as_str(), v.term_names()))
                .collect(),
            outputs: self
                .outputs
                .iter()
                .map(|v| (v.name.as_str(), v.term_names()))
                .collect(),
        };
        let mut blocks = Vec::new();
        for b in self.blocks {
            let mut block = b.block;
            for decl in b.rules {
                let rule = match decl {
                    RuleDecl::Text { text, line, col } => {
                        parse_engine_rule(&text, line, col, &names)
                    }
                    RuleDecl::Built(rule) => rule,
                };
                match (rule, options.bad_rules) {
                    (Ok(rule), _) => block.rules.push(rule),
                    (Err(_), BadRules::Skip) => {}
                    (Err(e), BadRules::Error) => return Err(e),
                }
            }
            blocks.push(block);
        }
        let first = self
            .inputs
            .first()
            .or(self.outputs.first())
            .map_or(Pos { line: 1, col: 1 }, |v| v.pos);
        Engine::new(self.name, inputs, outputs, blocks)
            .map(|e| e.with_mode(options.mode))
            .map_err(|e| err(first.line, first.col, format!("inconsistent engine: {e}")))
    }
}

fn last<T>(v: &mut [T]) -> &mut T {
    let n = v.len();
    &mut v[n - 1]
}

impl VarDecl {
    fn range(&self) -> Result<(f64, f64), FuzzyError> {
        let range = self.range.ok_or_else(|| {
            err(
                self.pos.line,
                self.pos.col,
                format!("`{}` has no range", self.name),
            )
        })?;
        crate::engine::check_range_of(&self.name, range)
            .map_err(|e| err(self.pos.line, self.pos.col, e.to_string()))?;
        Ok(range)
    }

    /// An output's range, checked only where it enters the computation (see
    /// [`check_output_range`](crate::engine::variable::check_output_range)).
    fn output_range(&self, integral: bool) -> Result<(f64, f64), FuzzyError> {
        let range = self.range.ok_or_else(|| {
            err(
                self.pos.line,
                self.pos.col,
                format!("`{}` has no range", self.name),
            )
        })?;
        crate::engine::variable::check_output_range(
            &format!("variable `{}`", self.name),
            range,
            integral,
            self.lock_range,
        )
        .map_err(|e| err(self.pos.line, self.pos.col, e.to_string()))?;
        Ok(range)
    }

    fn term_names(&self) -> Vec<&str> {
        self.terms.iter().map(|t| t.name.as_str()).collect()
    }

    fn build_terms(
        &self,
        resolve: &dyn Fn(&str) -> Option<Source>,
    ) -> Result<Vec<crate::engine::EngineTerm>, FuzzyError> {
        // Duplicate term names are kept, as fuzzylite keeps them: a rule naming one means the first
        // (fuzzylite's `Variable::getTerm`), which is how its `juggler` example's nine rules read.
        self.terms.iter().map(|t| t.build(resolve)).collect()
    }

    fn build_output(
        &self,
        resolve: &dyn Fn(&str) -> Option<Source>,
    ) -> Result<EngineOutput, FuzzyError> {
        let (defuzzifier, at) = self.defuzzifier.ok_or_else(|| {
            err(
                self.pos.line,
                self.pos.col,
                format!("output `{}` has no defuzzifier", self.name),
            )
        })?;
        if defuzzifier.resolution().is_some() && self.aggregation.is_none() {
            return Err(err(
                at.line,
                at.col,
                "an integral defuzzifier needs an aggregation (not `none`)",
            ));
        }
        Ok(EngineOutput {
            name: self.name.clone(),
            range: self.output_range(defuzzifier.resolution().is_some())?,
            terms: self.build_terms(resolve)?,
            enabled: self.enabled,
            lock_range: self.lock_range,
            aggregation: self.aggregation,
            defuzzifier,
            default: self.default,
            lock_previous: self.lock_previous,
        })
    }
}

fn end_of_key(st: &Statement<'_>) -> usize {
    st.pos.col + st.key.len() + 1
}

fn one<'a>(st: &Statement<'a>) -> Result<Tok<'a>, FuzzyError> {
    let [t] = exactly::<1>(st.pos.line, st.key, &st.value, end_of_key(st))?;
    Ok(t)
}

fn variable_statement(
    var: &mut VarDecl,
    is_output: bool,
    st: &Statement<'_>,
) -> Result<(), FuzzyError> {
    let line = st.pos.line;
    match st.key {
        "enabled" => var.enabled = boolean(line, one(st)?)?,
        "range" => {
            let [a, b] = exactly::<2>(line, st.key, &st.value, end_of_key(st))?;
            var.range = Some((finite_number(line, a)?, finite_number(line, b)?));
        }
        "lock-range" => var.lock_range = boolean(line, one(st)?)?,
        "term" | "Term" => var
            .terms
            .push(term_decl(line, &st.value, st.rest, end_of_key(st))?),
        "aggregation" | "accumulation" if is_output => var.aggregation = snorm(line, one(st)?)?,
        "defuzzifier" if is_output => var.defuzzifier = Some((defuzzifier(st)?, st.pos)),
        "default" if is_output => {
            let v = number(line, one(st)?)?;
            var.default = (!v.is_nan()).then_some(v);
            if let Some(d) = var.default {
                crate::error::finite("default", "value", d)
                    .map_err(|e| err(line, st.rest_col, e.to_string()))?;
            }
        }
        "lock-previous" | "lock-valid" if is_output => var.lock_previous = boolean(line, one(st)?)?,
        key => {
            return Err(err(
                line,
                st.pos.col,
                format!("unknown keyword `{key}` in a variable"),
            ));
        }
    }
    Ok(())
}

fn snorm(line: usize, t: Tok<'_>) -> Result<Option<SNorm>, FuzzyError> {
    if t.text == "none" {
        return Ok(None);
    }
    SNorm::from_fll_name(t.text)
        .map(Some)
        .ok_or_else(|| err(line, t.col, format!("unknown S-norm `{}`", t.text)))
}

fn tnorm(line: usize, t: Tok<'_>) -> Result<Option<TNorm>, FuzzyError> {
    if t.text == "none" {
        return Ok(None);
    }
    TNorm::from_fll_name(t.text)
        .map(Some)
        .ok_or_else(|| err(line, t.col, format!("unknown T-norm `{}`", t.text)))
}

/// The resolution word `t`, fuzzylite's default 100 without one.
fn resolution(line: usize, t: Option<&Tok<'_>>) -> Result<usize, FuzzyError> {
    t.map_or(Ok(100), |t| resolution_number(line, *t))
}

fn defuzzifier(st: &Statement<'_>) -> Result<EngineDefuzzifier, FuzzyError> {
    let line = st.pos.line;
    let Some(kind) = st.value.first() else {
        return Err(err(line, end_of_key(st), "`defuzzifier` needs a value"));
    };
    if let Some(extra) = st.value.get(2) {
        return Err(err(
            line,
            extra.col,
            "unexpected value after the defuzzifier",
        ));
    }
    let arg = st.value.get(1);
    let weighted_type = || -> Result<WeightedType, FuzzyError> {
        Ok(match arg.map(|t| t.text) {
            None | Some("Automatic") => WeightedType::Automatic,
            Some("TakagiSugeno") => WeightedType::TakagiSugeno,
            Some("Tsukamoto") => WeightedType::Tsukamoto,
            Some(s) => {
                return Err(err(
                    line,
                    arg.map_or(1, |t| t.col),
                    format!("unknown weighted type `{s}`"),
                ));
            }
        })
    };
    let unknown = || {
        err(
            line,
            kind.col,
            format!("unknown defuzzifier `{}`", kind.text),
        )
    };
    match defuzzifier_named(kind.text, 0).ok_or_else(unknown)? {
        EngineDefuzzifier::WeightedAverage(_) => {
            Ok(EngineDefuzzifier::WeightedAverage(weighted_type()?))
        }
        EngineDefuzzifier::WeightedSum(_) => Ok(EngineDefuzzifier::WeightedSum(weighted_type()?)),
        _ => defuzzifier_named(kind.text, resolution(line, arg)?).ok_or_else(unknown),
    }
}

/// The defuzzifier fuzzylite names `name` (its class name) at `resolution` samples; weighted ones are
/// `Automatic`. Every importer maps its own names to these.
pub(crate) fn defuzzifier_named(name: &str, resolution: usize) -> Option<EngineDefuzzifier> {
    Some(match name {
        "Centroid" => EngineDefuzzifier::Centroid { resolution },
        "Bisector" => EngineDefuzzifier::Bisector { resolution },
        "LargestOfMaximum" => EngineDefuzzifier::LargestOfMaximum { resolution },
        "MeanOfMaximum" => EngineDefuzzifier::MeanOfMaximum { resolution },
        "SmallestOfMaximum" => EngineDefuzzifier::SmallestOfMaximum { resolution },
        "WeightedAverage" => EngineDefuzzifier::WeightedAverage(WeightedType::Automatic),
        "WeightedSum" => EngineDefuzzifier::WeightedSum(WeightedType::Automatic),
        _ => return None,
    })
}

fn block_statement(decl: &mut BlockDecl, st: &Statement<'_>) -> Result<(), FuzzyError> {
    let line = st.pos.line;
    let block = &mut decl.block;
    match st.key {
        "enabled" => block.enabled = boolean(line, one(st)?)?,
        "conjunction" => block.conjunction = tnorm(line, one(st)?)?,
        "disjunction" => block.disjunction = snorm(line, one(st)?)?,
        "implication" => block.implication = tnorm(line, one(st)?)?,
        "activation" => activation(block, st)?,
        "rule" | "Rule" => decl.rules.push(RuleDecl::Text {
            text: st.rest.to_owned(),
            line,
            col: st.rest_col,
        }),
        key => {
            return Err(err(
                line,
                st.pos.col,
                format!("unknown keyword `{key}` in a rule block"),
            ));
        }
    }
    Ok(())
}

fn count(line: usize, t: Option<&Tok<'_>>) -> Result<usize, FuzzyError> {
    let Some(t) = t else {
        return Ok(1);
    };
    let n = finite_number(line, *t)?;
    if n < 0.0 || n.fract() != 0.0 || n > 1e9 {
        return Err(err(
            line,
            t.col,
            format!("expected a number of rules, found `{}`", t.text),
        ));
    }
    Ok(n as usize)
}

fn activation(block: &mut RuleBlock, st: &Statement<'_>) -> Result<(), FuzzyError> {
    let line = st.pos.line;
    let Some(kind) = st.value.first() else {
        return Err(err(line, end_of_key(st), "`activation` needs a value"));
    };
    let (a1, a2) = (st.value.get(1), st.value.get(2));
    let threshold = |t: Option<&Tok<'_>>| t.map_or(Ok(0.0), |t| finite_number(line, *t));
    // Parameter counts fuzzylite accepts (it refuses the others when it configures the block).
    let counts: &[usize] = match kind.text {
        "First" | "Last" | "Threshold" => &[0, 2],
        "Highest" | "Lowest" => &[1],
        _ => &[],
    };
    let given = st.value.len() - 1;
    if !counts.is_empty() && !counts.contains(&given) {
        let wanted = if counts.len() == 2 { "0 or 2" } else { "1" };
        return Err(err(
            line,
            kind.col,
            format!(
                "activation `{}` takes {wanted} parameters, found {given}",
                kind.text
            ),
        ));
    }
    block.activation = match kind.text {
        "General" | "none" => Activation::General,
        "First" => Activation::First {
            rules: count(line, a1)?,
            threshold: threshold(a2)?,
        },
        "Last" => Activation::Last {
            rules: count(line, a1)?,
            threshold: threshold(a2)?,
        },
        "Highest" => Activation::Highest {
            rules: count(line, a1)?,
        },
        "Lowest" => Activation::Lowest {
            rules: count(line, a1)?,
        },
        "Proportional" => Activation::Proportional,
        "Threshold" => {
            let comparison = match a1 {
                Some(t) => Comparison::from_fll(t.text)
                    .ok_or_else(|| err(line, t.col, format!("unknown comparison `{}`", t.text)))?,
                None => Comparison::GreaterOrEqual,
            };
            Activation::Threshold {
                comparison,
                threshold: threshold(a2)?,
            }
        }
        // fuzzylite 5: `activation:` named the implication operator.
        s if TNorm::from_fll_name(s).is_some() => {
            block.implication = TNorm::from_fll_name(s);
            return Ok(());
        }
        s => {
            return Err(err(
                line,
                kind.col,
                format!("unknown activation method `{s}`"),
            ));
        }
    };
    Ok(())
}
