//! FLL term statements (`term: NAME Kind p1 p2 ... [height]`) as engine terms, every fuzzylite 6 kind.

use crate::engine::{EngineTerm, Formula, FormulaError, Shape, Source};
use crate::error::FuzzyError;

use super::lexer::{Tok, err, number};
use super::split_term;

/// Number of shape parameters of each kind with a fixed count (a height may follow).
fn arity(kind: &str) -> Option<usize> {
    Some(match kind {
        "Binary" | "Concave" | "Cosine" | "Gaussian" | "Ramp" | "Rectangle" | "Sigmoid"
        | "Spike" | "SShape" | "ZShape" => 2,
        "Bell" | "Triangle" => 3,
        "GaussianProduct" | "PiShape" | "SigmoidDifference" | "SigmoidProduct" | "Trapezoid" => 4,
        _ => return None,
    })
}

/// The shape of a kind with a fixed parameter count, from exactly [`arity`]`(kind)` parameters.
fn fixed_shape(kind: &str, p: &[f64]) -> Shape {
    match *p {
        [a, b] => two_parameter_shape(kind, a, b),
        [a, b, c] => three_parameter_shape(kind, a, b, c),
        _ => four_parameter_shape(kind, p),
    }
}

fn two_parameter_shape(kind: &str, a: f64, b: f64) -> Shape {
    match kind {
        "Binary" => Shape::Binary {
            start: a,
            direction: b,
        },
        "Concave" => Shape::Concave {
            inflection: a,
            end: b,
        },
        "Cosine" => Shape::Cosine {
            center: a,
            width: b,
        },
        "Gaussian" => Shape::Gaussian { mean: a, sd: b },
        "Ramp" => Shape::Ramp { start: a, end: b },
        "Rectangle" => Shape::Rectangle { start: a, end: b },
        "Sigmoid" => Shape::Sigmoid {
            inflection: a,
            slope: b,
        },
        "Spike" => Shape::Spike {
            center: a,
            width: b,
        },
        "SShape" => Shape::SShape { start: a, end: b },
        _ => Shape::ZShape { start: a, end: b },
    }
}

fn three_parameter_shape(kind: &str, a: f64, b: f64, c: f64) -> Shape {
    match kind {
        "Bell" => Shape::Bell {
            center: a,
            width: b,
            slope: c,
        },
        _ => Shape::Triangle { a, b, c },
    }
}

fn four_parameter_shape(kind: &str, p: &[f64]) -> Shape {
    match kind {
        "GaussianProduct" => Shape::GaussianProduct {
            mean_a: p[0],
            sd_a: p[1],
            mean_b: p[2],
            sd_b: p[3],
        },
        "PiShape" => Shape::PiShape {
            bottom_left: p[0],
            top_left: p[1],
            top_right: p[2],
            bottom_right: p[3],
        },
        "SigmoidDifference" => Shape::SigmoidDifference {
            left: p[0],
            rising: p[1],
            falling: p[2],
            right: p[3],
        },
        "SigmoidProduct" => Shape::SigmoidProduct {
            left: p[0],
            rising: p[1],
            falling: p[2],
            right: p[3],
        },
        _ => Shape::Trapezoid {
            a: p[0],
            b: p[1],
            c: p[2],
            d: p[3],
        },
    }
}

/// A term statement read but not yet built: `Function` formulas need every variable's name first.
#[derive(Debug, Clone)]
pub(crate) struct TermDecl {
    pub name: String,
    pub kind: String,
    pub kind_col: usize,
    pub line: usize,
    pub params: Vec<f64>,
    /// The text after the kind (a `Function`'s formula).
    pub text: String,
}

/// Reads `NAME Kind parameters...`; `rest`/`rest_col` are the whole value and its column.
pub(crate) fn term_decl(
    line: usize,
    value: &[Tok<'_>],
    rest: &str,
    end: usize,
) -> Result<TermDecl, FuzzyError> {
    let (name, kind, params) = split_term(line, value, end)?;
    let after_kind = rest
        .find(kind.text)
        .map_or("", |i| rest[i + kind.text.len()..].trim());
    let params = if kind.text == "Function" {
        Vec::new()
    } else {
        params
            .iter()
            .map(|t| number(line, *t))
            .collect::<Result<Vec<f64>, _>>()?
    };
    Ok(TermDecl {
        name: name.text.to_owned(),
        kind: kind.text.to_owned(),
        kind_col: kind.col,
        line,
        params,
        text: after_kind.to_owned(),
    })
}

impl TermDecl {
    fn error(&self, message: impl Into<String>) -> FuzzyError {
        err(self.line, self.kind_col, message)
    }

    /// The engine term; `resolve` names the variables a `Function` may read.
    pub fn build(
        &self,
        resolve: &dyn Fn(&str) -> Option<Source>,
    ) -> Result<EngineTerm, FuzzyError> {
        let (shape, height) = self.shape(resolve)?;
        EngineTerm::new(self.name.clone(), shape)
            .and_then(|t| t.with_height(height))
            .map_err(|e| self.error(format!("{} term: {e}", self.kind)))
    }

    fn shape(&self, resolve: &dyn Fn(&str) -> Option<Source>) -> Result<(Shape, f64), FuzzyError> {
        let p = &self.params;
        match self.kind.as_str() {
            "Constant" => match p[..] {
                [value] => Ok((Shape::Constant { value }, 1.0)),
                _ => Err(self.error(format!("Constant expects 1 parameter, found {}", p.len()))),
            },
            "Linear" => Ok((
                Shape::Linear {
                    coefficients: p.clone(),
                },
                1.0,
            )),
            "Discrete" => {
                let (pairs, h) = if p.len() % 2 == 1 {
                    (&p[..p.len() - 1], p[p.len() - 1])
                } else {
                    (&p[..], 1.0)
                };
                let points = pairs.chunks(2).map(|c| (c[0], c[1])).collect();
                Ok((Shape::Discrete { points }, h))
            }
            "Function" => {
                let f = Formula::parse(&self.text, resolve).map_err(|e| match e {
                    FormulaError::Syntax(m) => self.error(format!("Function `{}`: {m}", self.text)),
                    FormulaError::UnknownVariable(v) => {
                        self.error(format!("Function `{}`: unknown variable `{v}`", self.text))
                    }
                })?;
                Ok((Shape::Function(Box::new(f)), 1.0))
            }
            kind => {
                let n = arity(kind).ok_or_else(|| {
                    self.error(format!("term kind `{kind}` is not a fuzzylite term"))
                })?;
                match p.len() {
                    k if k == n => Ok((fixed_shape(kind, p), 1.0)),
                    k if k == n + 1 => Ok((fixed_shape(kind, &p[..n]), p[n])),
                    k => Err(self.error(format!(
                        "{kind} expects {n} parameters (and an optional height), found {k}"
                    ))),
                }
            }
        }
    }
}
