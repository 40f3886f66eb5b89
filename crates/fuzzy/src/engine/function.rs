//! fuzzylite's `Function` term: an arithmetic expression of `x` and of the engine's variables.
//!
//! Parsing and evaluation are delegated to the `exmex` crate (f64 throughout, as in fuzzylite), with
//! fuzzylite's extra functions (`pow`, `fmod`, `fabs`, `%`) added to exmex's defaults (which already hold
//! `log` as the natural logarithm, like fuzzylite).

use exmex::{BinOp, Express, FlatEx, FloatOpsFactory, MakeOperators, Operator};

use super::shape::Context;

/// exmex's float operators plus fuzzylite's.
#[derive(Clone, Debug)]
pub struct FuzzyliteOps;

impl MakeOperators<f64> for FuzzyliteOps {
    fn make<'a>() -> Vec<Operator<'a, f64>> {
        let binary = |apply: fn(f64, f64) -> f64, prio: i64| BinOp {
            apply,
            prio,
            is_commutative: false,
        };
        let mut ops = FloatOpsFactory::<f64>::make();
        ops.push(Operator::make_bin("pow", binary(f64::powf, 0)));
        ops.push(Operator::make_bin("fmod", binary(|a, b| a % b, 0)));
        // Same priority as `*` and `/` in exmex's defaults.
        ops.push(Operator::make_bin("%", binary(|a, b| a % b, 2)));
        ops.push(Operator::make_unary("fabs", f64::abs));
        ops.push(Operator::make_unary("log1p", f64::ln_1p));
        ops.push(Operator::make_unary("expm1", f64::exp_m1));
        ops
    }
}

/// Where a variable of the formula takes its value from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The term's argument.
    X,
    /// An input variable's value, by index.
    Input(usize),
    /// An output variable's value, by index.
    Output(usize),
}

/// A parsed formula and, per variable (in exmex's order), where its value comes from.
#[derive(Debug, Clone)]
pub struct Formula {
    text: String,
    expr: FlatEx<f64, FuzzyliteOps>,
    sources: Vec<Source>,
}

impl PartialEq for Formula {
    fn eq(&self, other: &Self) -> bool {
        self.text == other.text && self.sources == other.sources
    }
}

/// Why a formula could not be read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FormulaError {
    /// exmex rejected the text.
    Syntax(String),
    /// A name is neither `x` nor a variable of the engine.
    UnknownVariable(String),
}

impl Formula {
    /// Parses `text`; `resolve` maps every other name than `x` to an engine variable.
    pub fn parse(
        text: &str,
        resolve: impl Fn(&str) -> Option<Source>,
    ) -> Result<Self, FormulaError> {
        let expr = FlatEx::<f64, FuzzyliteOps>::parse(text)
            .map_err(|e| FormulaError::Syntax(e.to_string()))?;
        let sources = expr
            .var_names()
            .iter()
            .map(|n| match n.as_str() {
                "x" => Ok(Source::X),
                other => resolve(other).ok_or_else(|| FormulaError::UnknownVariable(other.into())),
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            text: text.to_owned(),
            expr,
            sources,
        })
    }

    /// The formula as written.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The value at `x` with the engine's current values; NaN when evaluation fails (as fuzzylite's NaN
    /// propagation would give), which the engine reports as no output.
    pub fn evaluate(&self, x: f64, ctx: Context<'_>) -> f64 {
        let mut values = [0.0; 16];
        let mut heap = Vec::new();
        let vals: &mut [f64] = if self.sources.len() <= values.len() {
            &mut values[..self.sources.len()]
        } else {
            heap.resize(self.sources.len(), 0.0);
            &mut heap
        };
        for (v, s) in vals.iter_mut().zip(&self.sources) {
            *v = match *s {
                Source::X => x,
                Source::Input(i) => ctx.inputs.get(i).copied().unwrap_or(f64::NAN),
                Source::Output(i) => ctx.outputs.get(i).copied().unwrap_or(f64::NAN),
            };
        }
        self.expr.eval(vals).unwrap_or(f64::NAN)
    }
}
