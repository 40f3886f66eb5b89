//! fuzzylite's `Function` term: an arithmetic expression of `x` and of the engine's variables.
//!
//! The formula is read as fuzzylite 6 reads it (`fl::Function::parse`), so that every formula fuzzylite
//! accepts means the same here:
//!
//! - the text is split into words after padding `(`, `)`, `,` and the operator symbols `! ~ ^ * / % + -`
//!   with spaces (so `1e-3` is the three words `1e`, `-`, `3`, and there is no unary minus: `~` negates);
//! - fuzzylite's shunting-yard turns the words into postfix with its operator table: `!` (logical not) and
//!   `~` (negation) bind tightest and to the right, then `^` (to the right: `2^3^2` is `2^9`), then `*`, `/`,
//!   `%`, then `+`, `-`, then `and`, then `or` (the others to the left); functions take their arguments in
//!   parentheses, separated by commas;
//! - a word is a number when C++'s stream extraction reads all of it (digits with an optional point and
//!   exponent, such as `2e2` or `.5`), or `nan` or `inf`; every other word that is not an operator or a
//!   function is a variable: `x` (the term's argument) or an input or output variable of the engine.
//!
//! `and`, `or` and `!` give 1 or 0 and treat only a value within 1e-6 of 1 as true; `gt`, `ge`, `eq`,
//! `neq`, `le`, `lt` compare with the same tolerance; `min` and `max` ignore a NaN operand; `round` rounds
//! half away from zero as `floor(x + 0.5)` / `ceil(x - 0.5)`, as fuzzylite's `Op::round` does.

use super::shape::Context;
use crate::tolerance::{fl_max, fl_min, is_eq, is_ge, is_gt, is_le, is_lt};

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

/// A parsed formula: fuzzylite's postfix program over numbers, variables, operators and functions.
#[derive(Debug, Clone)]
pub struct Formula {
    text: String,
    program: Vec<Step>,
    sources: Vec<Source>,
    depth: usize,
}

impl PartialEq for Formula {
    fn eq(&self, other: &Self) -> bool {
        self.text == other.text && self.sources == other.sources
    }
}

/// Why a formula could not be read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FormulaError {
    /// fuzzylite's parser rejects the text (mismatched parentheses, an operator or function without its
    /// operands, words left over).
    Syntax(String),
    /// A name is neither `x` nor a variable of the engine.
    UnknownVariable(String),
}

/// One step of the postfix program.
#[derive(Debug, Clone, Copy)]
enum Step {
    Number(f64),
    /// Index into `sources`.
    Variable(usize),
    Unary(fn(f64) -> f64),
    /// Applied as `f(first operand, second operand)`.
    Binary(fn(f64, f64) -> f64),
}

/// An entry of fuzzylite's `FunctionFactory`.
#[derive(Clone, Copy)]
struct Element {
    operator: bool,
    precedence: i32,
    /// Negative: left-associative.
    associativity: i32,
    apply: Apply,
}

#[derive(Clone, Copy)]
enum Apply {
    Unary(fn(f64) -> f64),
    Binary(fn(f64, f64) -> f64),
}

impl Element {
    fn arity(&self) -> usize {
        match self.apply {
            Apply::Unary(_) => 1,
            Apply::Binary(_) => 2,
        }
    }
}

fn truth(b: bool) -> f64 {
    f64::from(u8::from(b))
}

/// fuzzylite's `Op::round`.
fn round(x: f64) -> f64 {
    if x > 0.0 {
        (x + 0.5).floor()
    } else {
        (x - 0.5).ceil()
    }
}

const fn operator(precedence: i32, associativity: i32, apply: Apply) -> Element {
    Element {
        operator: true,
        precedence,
        associativity,
        apply,
    }
}

const fn function(apply: Apply) -> Element {
    Element {
        operator: false,
        precedence: 0,
        associativity: -1,
        apply,
    }
}

/// The operators and functions of fuzzylite 6's `FunctionFactory` (Unix, double precision).
fn element(word: &str) -> Option<Element> {
    use Apply::{Binary as B, Unary as U};
    Some(match word {
        "!" => operator(100, 1, U(|a| truth(!is_eq(a, 1.0)))),
        "~" => operator(100, 1, U(|a| -a)),
        "^" => operator(90, 1, B(f64::powf)),
        "*" => operator(80, -1, B(|a, b| a * b)),
        "/" => operator(80, -1, B(|a, b| a / b)),
        "%" => operator(80, -1, B(|a, b| a % b)),
        "+" => operator(70, -1, B(|a, b| a + b)),
        "-" => operator(70, -1, B(|a, b| a - b)),
        "and" => operator(60, -1, B(|a, b| truth(is_eq(a, 1.0) && is_eq(b, 1.0)))),
        "or" => operator(50, -1, B(|a, b| truth(is_eq(a, 1.0) || is_eq(b, 1.0)))),
        "gt" => function(B(|a, b| truth(is_gt(a, b)))),
        "ge" => function(B(|a, b| truth(is_ge(a, b)))),
        "eq" => function(B(|a, b| truth(is_eq(a, b)))),
        "neq" => function(B(|a, b| truth(!is_eq(a, b)))),
        "le" => function(B(|a, b| truth(is_le(a, b)))),
        "lt" => function(B(|a, b| truth(is_lt(a, b)))),
        "min" => function(B(fl_min)),
        "max" => function(B(fl_max)),
        "pow" => function(B(f64::powf)),
        "atan2" => function(B(f64::atan2)),
        "fmod" => function(B(|a, b| a % b)),
        "acos" => function(U(f64::acos)),
        "asin" => function(U(f64::asin)),
        "atan" => function(U(f64::atan)),
        "ceil" => function(U(f64::ceil)),
        "cos" => function(U(f64::cos)),
        "cosh" => function(U(f64::cosh)),
        "exp" => function(U(f64::exp)),
        "abs" | "fabs" => function(U(f64::abs)),
        "floor" => function(U(f64::floor)),
        "log" => function(U(f64::ln)),
        "log10" => function(U(f64::log10)),
        "round" => function(U(round)),
        "sin" => function(U(f64::sin)),
        "sinh" => function(U(f64::sinh)),
        "sqrt" => function(U(f64::sqrt)),
        "tan" => function(U(f64::tan)),
        "tanh" => function(U(f64::tanh)),
        "log1p" => function(U(f64::ln_1p)),
        "acosh" => function(U(f64::acosh)),
        "asinh" => function(U(f64::asinh)),
        "atanh" => function(U(f64::atanh)),
        _ => return None,
    })
}

/// The words of a formula, as fuzzylite's `Function::space` and its stream tokenizer give them.
fn words(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, c) in text.char_indices() {
        let separator = matches!(c, ' ' | '\t' | '\n' | '\x0B' | '\x0C' | '\r');
        let symbol = matches!(
            c,
            '(' | ')' | ',' | '!' | '~' | '^' | '*' | '/' | '%' | '+' | '-'
        );
        if separator || symbol {
            if let Some(s) = start.take() {
                out.push(&text[s..i]);
            }
            if symbol {
                out.push(&text[i..i + 1]);
            }
        } else if start.is_none() {
            start = Some(i);
        }
    }
    if let Some(s) = start {
        out.push(&text[s..]);
    }
    out
}

/// A word as fuzzylite's `Op::toScalar` reads it: a number C++'s `istream >> double` consumes entirely
/// (digits with an optional point and exponent; an exponent that overflows fails), or `nan` or `inf`.
fn number(word: &str) -> Option<f64> {
    match word {
        "nan" => return Some(f64::NAN),
        "inf" => return Some(f64::INFINITY),
        _ => {}
    }
    let b = word.as_bytes();
    let mut i = 0;
    let digits = |i: &mut usize| {
        let s = *i;
        while *i < b.len() && b[*i].is_ascii_digit() {
            *i += 1;
        }
        *i - s
    };
    let mut mantissa = digits(&mut i);
    if i < b.len() && b[i] == b'.' {
        i += 1;
        mantissa += digits(&mut i);
    }
    if mantissa == 0 {
        return None;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        i += 1;
        if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
            i += 1;
        }
        if digits(&mut i) == 0 {
            return None;
        }
    }
    if i != b.len() {
        return None;
    }
    word.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// fuzzylite's shunting-yard (`Function::toPostfix`): the words in postfix order.
fn postfix<'a>(words: &[&'a str]) -> Result<Vec<&'a str>, FormulaError> {
    let mismatch = || FormulaError::Syntax("mismatching parentheses".into());
    let mut queue = Vec::with_capacity(words.len());
    let mut stack: Vec<&str> = Vec::new();
    for &w in words {
        match (w, element(w)) {
            ("(", _) => stack.push(w),
            (",", _) => {
                while let Some(&top) = stack.last().filter(|t| **t != "(") {
                    queue.push(top);
                    stack.pop();
                }
                if stack.is_empty() {
                    return Err(mismatch());
                }
            }
            (")", _) => {
                while let Some(&top) = stack.last().filter(|t| **t != "(") {
                    queue.push(top);
                    stack.pop();
                }
                if stack.pop().is_none() {
                    return Err(mismatch());
                }
                if let Some(&top) = stack.last()
                    && element(top).is_some_and(|e| !e.operator)
                {
                    queue.push(top);
                    stack.pop();
                }
            }
            (_, Some(e)) if e.operator => {
                while let Some(&top) = stack.last() {
                    let Some(other) = element(top) else { break };
                    let pops = (e.associativity < 0 && e.precedence == other.precedence)
                        || e.precedence < other.precedence;
                    if !pops {
                        break;
                    }
                    queue.push(top);
                    stack.pop();
                }
                stack.push(w);
            }
            (_, Some(_)) => stack.push(w),
            (_, None) => queue.push(w),
        }
    }
    while let Some(top) = stack.pop() {
        if top == "(" {
            return Err(mismatch());
        }
        queue.push(top);
    }
    Ok(queue)
}

impl Formula {
    /// Parses `text`; `resolve` maps every other name than `x` to an engine variable.
    pub fn parse(
        text: &str,
        resolve: impl Fn(&str) -> Option<Source>,
    ) -> Result<Self, FormulaError> {
        let words = words(text);
        if words.is_empty() {
            return Err(FormulaError::Syntax("the formula is empty".into()));
        }
        let mut program = Vec::new();
        let mut names: Vec<&str> = Vec::new();
        let mut sources = Vec::new();
        let (mut height, mut depth) = (0usize, 0usize);
        for w in postfix(&words)? {
            let step = if let Some(e) = element(w) {
                if e.arity() > height {
                    return Err(FormulaError::Syntax(format!(
                        "`{w}` takes {} operand{}, found {height}",
                        e.arity(),
                        if e.arity() == 1 { "" } else { "s" }
                    )));
                }
                height -= e.arity() - 1;
                match e.apply {
                    Apply::Unary(f) => Step::Unary(f),
                    Apply::Binary(f) => Step::Binary(f),
                }
            } else {
                height += 1;
                if let Some(v) = number(w) {
                    Step::Number(v)
                } else {
                    let index = match names.iter().position(|n| *n == w) {
                        Some(i) => i,
                        None => {
                            let source = if w == "x" {
                                Source::X
                            } else {
                                resolve(w)
                                    .ok_or_else(|| FormulaError::UnknownVariable(w.to_owned()))?
                            };
                            names.push(w);
                            sources.push(source);
                            names.len() - 1
                        }
                    };
                    Step::Variable(index)
                }
            };
            depth = depth.max(height);
            program.push(step);
        }
        if height != 1 {
            return Err(FormulaError::Syntax(format!(
                "ill-formed formula: {height} values are left, not one"
            )));
        }
        Ok(Self {
            text: text.to_owned(),
            program,
            sources,
            depth,
        })
    }

    /// The formula as written.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The value at `x` with the engine's current values (NaN where fuzzylite's arithmetic gives NaN,
    /// which the engine reports as no output).
    pub fn evaluate(&self, x: f64, ctx: Context<'_>) -> f64 {
        let mut fixed = [0.0; 32];
        let mut heap = Vec::new();
        let stack: &mut [f64] = if self.depth <= fixed.len() {
            &mut fixed[..self.depth]
        } else {
            heap.resize(self.depth, 0.0);
            &mut heap
        };
        let mut top = 0;
        for step in &self.program {
            match *step {
                Step::Number(v) => {
                    stack[top] = v;
                    top += 1;
                }
                Step::Variable(i) => {
                    stack[top] = match self.sources[i] {
                        Source::X => x,
                        Source::Input(k) => ctx.inputs.get(k).copied().unwrap_or(f64::NAN),
                        Source::Output(k) => ctx.outputs.get(k).copied().unwrap_or(f64::NAN),
                    };
                    top += 1;
                }
                Step::Unary(f) => stack[top - 1] = f(stack[top - 1]),
                Step::Binary(f) => {
                    top -= 1;
                    stack[top - 1] = f(stack[top - 1], stack[top]);
                }
            }
        }
        stack[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(text: &str, x: f64) -> f64 {
        Formula::parse(text, |_| None)
            .unwrap_or_else(|e| panic!("{text}: {e:?}"))
            .evaluate(x, Context::EMPTY)
    }

    #[test]
    fn precedence_and_associativity_are_fuzzylites() {
        assert_eq!(eval("2 ^ 3 ^ 2", 0.0), 512.0);
        assert_eq!(eval("2^x^2", 3.0), 512.0);
        assert_eq!(eval("8 - 3 - 2", 0.0), 3.0);
        assert_eq!(eval("8 / 4 / 2", 0.0), 1.0);
        assert_eq!(eval("1 + 2 * 3 ^ 2", 0.0), 19.0);
        assert_eq!(eval("~x ^ 2", 3.0), 9.0);
        assert_eq!(eval("2 * ~x", 3.0), -6.0);
        assert_eq!(eval("7 % 4 * 2", 0.0), 6.0);
        assert_eq!(eval("1 + 1 and 1", 0.0), 0.0);
        assert_eq!(eval("0 or 1 and 1", 0.0), 1.0);
        assert_eq!(eval("!x", 1.0), 0.0);
        assert_eq!(eval("!x", 0.5), 1.0);
        assert_eq!(eval("sin x", 0.0), 0.0);
    }

    #[test]
    fn functions_and_numbers_are_fuzzylites() {
        assert_eq!(
            eval("gt(x, 1) + ge(x, 1) + eq(x, 1) + neq(x, 1)", 1.0 + 1e-7),
            2.0
        );
        assert_eq!(eval("le(x, 1) + lt(x, 1)", 1.0 - 1e-7), 1.0);
        assert_eq!(eval("max(x, 2) + min(x, 2)", 3.0), 5.0);
        assert_eq!(eval("round(x)", -2.5), -3.0);
        assert_eq!(eval("round(x)", 0.49999999999999994), 1.0);
        assert_eq!(eval("2e2 + 1E1 + .5 + 5.", 0.0), 215.5);
        assert_eq!(eval("x + inf", 0.0), f64::INFINITY);
        assert!(eval("nan * x", 0.0).is_nan());
        assert_eq!(eval("fmod(x, 3) + atan2(0, 1) + pow(2, 3)", 7.0), 9.0);
    }

    #[test]
    fn what_fuzzylite_refuses_is_refused() {
        for text in [
            "",
            "-1 + x",
            "x * -1",
            "(x",
            "x)",
            "max(x)",
            "x 2",
            "min(x, 1, 2)",
            "sin(x)(2)",
        ] {
            assert!(
                matches!(Formula::parse(text, |_| None), Err(FormulaError::Syntax(_))),
                "{text}"
            );
        }
        for (text, name) in [("x + 1e-3", "1e"), ("expm1(x)", "expm1"), ("pi", "pi")] {
            assert_eq!(
                Formula::parse(text, |_| None),
                Err(FormulaError::UnknownVariable(name.into())),
                "{text}"
            );
        }
    }
}
