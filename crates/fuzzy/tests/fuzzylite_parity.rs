//! Reproduces fuzzylite 6.0's own outputs on the engines of `tests/fixtures/` (written for this crate to
//! cover every fuzzylite feature; `tests/fixtures/regenerate.sh` recomputes the `.fld` files with the
//! `fuzzylite` command-line tool). Rows are processed in order with one state, as fuzzylite's FLD export
//! does, so lock-previous carries from row to row.

use std::path::{Path, PathBuf};

use fuzzy::engine::{EngineDefuzzifier, IntegralMode};
use fuzzy::fll::{BadRules, EngineImportOptions, import_with};

/// Sampled mode against fuzzylite: agreement to 1e-9 (relative beyond magnitude 1).
const SAMPLED_TOLERANCE: f64 = 1e-9;

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

/// Header names and rows of a fuzzylite FLD file (`nan` as NaN).
fn read_fld(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header = lines
        .next()
        .expect("header")
        .split_whitespace()
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| {
            l.split_whitespace()
                .map(|v| {
                    if v == "nan" {
                        f64::NAN
                    } else {
                        v.parse().expect("number")
                    }
                })
                .collect()
        })
        .collect();
    (header, rows)
}

/// `got` equals `want` within `absolute + relative |want|` (None is fuzzylite's NaN).
fn close(got: Option<f64>, want: f64, (absolute, relative): (f64, f64)) -> bool {
    match got {
        None => want.is_nan(),
        Some(g) => !want.is_nan() && (g - want).abs() <= absolute + relative * want.abs(),
    }
}

/// Checks every output of every row; `tolerance(engine, output index)` gives the allowed absolute and
/// relative difference.
fn check(
    name: &str,
    options: EngineImportOptions,
    tolerance: impl Fn(&fuzzy::engine::Engine, usize) -> (f64, f64),
) {
    let dir = fixtures();
    let text = std::fs::read_to_string(dir.join(format!("{name}.fll"))).expect("fll");
    let engine = import_with(&text, options).unwrap_or_else(|e| panic!("{name}: {e}"));
    let (header, rows) = read_fld(&dir.join(format!("{name}.fld")));
    let n_in = engine.inputs().len();
    assert_eq!(
        header.len(),
        n_in + engine.outputs().len(),
        "{name}: columns"
    );
    for (i, o) in engine.outputs().iter().enumerate() {
        assert_eq!(header[n_in + i], o.name, "{name}: column order");
    }
    assert!(!rows.is_empty(), "{name}: no rows");
    let mut state = engine.new_state();
    let mut out = vec![None; engine.outputs().len()];
    let mut failures = Vec::new();
    for (r, row) in rows.iter().enumerate() {
        engine.process(&row[..n_in], &mut state, &mut out).unwrap();
        for (o, got) in out.iter().enumerate() {
            let want = row[n_in + o];
            if !close(*got, want, tolerance(&engine, o)) {
                failures.push(format!(
                    "row {r} {:?} {}: got {got:?}, fuzzylite {want}",
                    &row[..n_in],
                    header[n_in + o]
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{name}: {} mismatches, first: {:#?}",
        failures.len(),
        &failures[..failures.len().min(8)]
    );
}

fn options(mode: IntegralMode) -> EngineImportOptions {
    EngineImportOptions {
        mode,
        ..Default::default()
    }
}

fn sampled(name: &str) {
    sampled_with(name, options(IntegralMode::Sampled));
}

fn sampled_with(name: &str, options: EngineImportOptions) {
    check(name, options, |_, _| (SAMPLED_TOLERANCE, SAMPLED_TOLERANCE));
}

/// Exact mode: centroids and bisectors within fuzzylite's sampling step of its own value (fuzzylite's
/// error, not ours, dominates); everything else as in sampled mode.
fn exact(name: &str) {
    exact_with(name, options(IntegralMode::Exact));
}

fn exact_with(name: &str, options: EngineImportOptions) {
    check(name, options, |engine, o| {
        let out = &engine.outputs()[o];
        match out.defuzzifier {
            EngineDefuzzifier::Centroid { resolution }
            | EngineDefuzzifier::Bisector { resolution } => (
                (out.range.1 - out.range.0) / resolution as f64,
                SAMPLED_TOLERANCE,
            ),
            _ => (SAMPLED_TOLERANCE, SAMPLED_TOLERANCE),
        }
    });
}

macro_rules! parity {
    ($($name:ident),* $(,)?) => {
        mod sampled_mode {
            $(#[test] fn $name() { super::sampled(stringify!($name)); })*
        }
        mod exact_mode {
            $(#[test] fn $name() { super::exact(stringify!($name)); })*
        }
    };
}

parity!(
    activations,
    activations_mamdani,
    chained,
    discrete_jumps,
    exact_fallbacks,
    function_grammar,
    functions,
    hedges,
    input_terms,
    lock_range_exact,
    locks,
    maxima_scans,
    merge_beyond_unit,
    norms,
    operators,
    outputs_bisector,
    outputs_centroid,
    outputs_largestofmaximum,
    outputs_meanofmaximum,
    outputs_smallestofmaximum,
    plateaus_and_huge,
    sugeno_tsukamoto,
    term_rounding,
    ties,
    weighted_automatic,
    weighted_ranges,
);

/// Rules fuzzylite cannot read (empty or unfinished antecedents, unknown variables and terms), under
/// `First` and `Lowest` activations: fuzzylite logs them and never fires them, which `BadRules::Skip`
/// reproduces; by default they are a typed error at the first one.
mod skipped_rules {
    use super::*;

    fn skipping(mode: IntegralMode) -> EngineImportOptions {
        EngineImportOptions {
            mode,
            bad_rules: BadRules::Skip,
        }
    }

    #[test]
    fn sampled_mode() {
        sampled_with("skipped_rules", skipping(IntegralMode::Sampled));
    }

    #[test]
    fn exact_mode() {
        exact_with("skipped_rules", skipping(IntegralMode::Exact));
    }

    #[test]
    fn an_error_by_default() {
        let text = std::fs::read_to_string(fixtures().join("skipped_rules.fll")).expect("fll");
        match import_with(&text, EngineImportOptions::default()) {
            Err(fuzzy::FuzzyError::Fll { line, column, .. }) => {
                assert_eq!((line, column), (28, 13))
            }
            other => panic!("expected an FLL error, got {other:?}"),
        }
    }
}
