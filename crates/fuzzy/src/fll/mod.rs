//! The FuzzyLite Language (FLL): read and write fuzzylite's text format.
//!
//! - [`import`] (and [`import_with`] for options) reads any fuzzylite 6 engine into a
//!   fuzzylite-compatible [`Engine`](crate::engine::Engine): every term kind, norm, hedge, activation
//!   method and defuzzifier, Mamdani, Takagi-Sugeno, Tsukamoto and hybrid engines, parentheses and mixed
//!   `and`/`or` in rules, chained rules, disabled blocks and variables, lock-range and lock-previous. It
//!   reproduces fuzzylite 6.0's outputs (`docs/fuzzy.md` has the comparison). Start here.
//! - [`import_mamdani`] reads the Mamdani subset into a [`MamdaniSystem`](crate::MamdaniSystem), the
//!   crate's own piecewise-linear controller (exact centroids, sparse rule bases, [`export`] back to FLL).
//!   It leaves out, as a [`FuzzyError::Fll`](crate::FuzzyError::Fll) naming the line and column, what a
//!   `MamdaniSystem` cannot represent: activation methods other than `General`, hedges other than `not`,
//!   Takagi-Sugeno `Linear` / `Constant` / `Function` outputs, disabled blocks or variables,
//!   `lock-previous`, chained rules, mixed `and`/`or` or parentheses in one antecedent, a
//!   `WeightedAverage` over `Ramp` or `Sigmoid` terms (which fuzzylite evaluates as Tsukamoto).
//! - [`export`] writes any Mamdani system as FLL that fuzzylite reads; `import_mamdani(export(s))` gives
//!   `s` back, except two equivalent forms FLL cannot tell apart: a one-atom `or` rule comes back as
//!   `and`, and a `WeightedAverage` output's fallback resolution (unused by that defuzzifier) comes back
//!   as the default.
//!
//! [`fis`](crate::fis) and [`fcl`](crate::fcl) read MATLAB and IEC 61131-7 files into the same declarations
//! [`import`] builds, so every format shares its terms, norms, defuzzifiers and checks.
//!
//! Older files (fuzzylite 5) are read too: `Term:` / `Rule:` keys, `accumulation:`, `lock-valid:` and
//! `activation: Minimum` meaning the implication.
//!
//! Term kinds: `Triangle a b c`, `Trapezoid a b c d`, `Ramp start end` (0 at start, 1 at end: a right
//! shoulder when `start < end`, a left one otherwise), `Rectangle a b`, `Gaussian mean sd`,
//! `Bell centre width slope`, `Sigmoid inflection slope`, `Discrete x1 y1 x2 y2 ...` (a polyline), each with
//! an optional trailing height; `Constant v` as an input term (constant degree v) or, with the
//! `WeightedAverage` defuzzifier, as an output term (a singleton at v: zero-order Sugeno). A degenerate
//! `Triangle x x x` is a singleton (that is how singletons are exported).
//!
//! Centroids: fuzzylite samples `Centroid 100` with the midpoint rule. [`CentroidImport`] chooses between
//! the exact centroid (default) and [`Defuzzifier::SampledCentroid`](crate::Defuzzifier) at the file's
//! resolution, which reproduces fuzzylite's numbers. Export writes an exact centroid as
//! `Centroid <fallback resolution>` and a sampled one as `Centroid <resolution>` followed by the comment
//! `# sampled`, which fuzzylite ignores and [`import_mamdani`] honours, so round trips are lossless in either mode.

mod builder;
pub(crate) mod engine_import;
mod export;
pub(crate) mod lexer;
mod parser;
mod rule_tree;
mod rule_words;
mod rules;
pub(crate) mod shapes;

pub use engine_import::{BadRules, EngineImportOptions, import, import_with};
pub use export::export;
pub use parser::{CentroidImport, MamdaniImport, MamdaniImportOptions, import_mamdani};

/// The complete route's former name.
#[deprecated(
    since = "0.1.0",
    note = "use `fll::import` (default options) or `fll::import_with`"
)]
pub fn import_engine(
    text: &str,
    options: EngineImportOptions,
) -> Result<crate::engine::Engine, crate::error::FuzzyError> {
    import_with(text, options)
}

/// The Mamdani subset's former options name.
#[deprecated(since = "0.1.0", note = "renamed `MamdaniImportOptions`")]
pub type FllOptions = MamdaniImportOptions;

/// The Mamdani subset's former result name.
#[deprecated(since = "0.1.0", note = "renamed `MamdaniImport`")]
pub type FllEngine = MamdaniImport;

/// Marker comment after a sampled centroid's resolution.
pub(crate) const SAMPLED_MARK: &str = "sampled";

/// Valid FLL identifiers: a letter or `_`, then letters, digits, `_` or `.`.
pub(crate) fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
}

/// Splits a term's value `NAME Kind parameters...` (both importers read terms so) and checks the name.
fn split_term<'v, 'a>(
    line: usize,
    value: &'v [lexer::Tok<'a>],
    end: usize,
) -> Result<(&'v lexer::Tok<'a>, &'v lexer::Tok<'a>, &'v [lexer::Tok<'a>]), crate::error::FuzzyError>
{
    let [name, kind, params @ ..] = value else {
        return Err(lexer::err(
            line,
            value.first().map_or(end, |t| t.col),
            "expected `term: NAME Kind parameters...`",
        ));
    };
    if !is_identifier(name.text) || KEYWORDS.contains(&name.text) {
        return Err(lexer::err(
            line,
            name.col,
            format!("`{}` is not a valid term name", name.text),
        ));
    }
    Ok((name, kind, params))
}

/// Words of the rule grammar, which cannot be names.
pub(crate) const KEYWORDS: &[&str] = &["if", "then", "is", "and", "or", "with", "not"];
