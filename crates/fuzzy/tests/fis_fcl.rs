//! MATLAB `.fis` and IEC 61131-7 `.fcl` import against fuzzylite 6.0, on the files of
//! `tests/fixtures/fis_fcl/` (written for this crate). For each file `F`, `F.fll` is fuzzylite's own
//! conversion (`fuzzylite -i F -of fll`) and `F.fld` its outputs on a grid; `regenerate.sh` recomputes
//! both. No fuzzylite is needed here.

mod support;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use fuzzy::FuzzyError;
use fuzzy::engine::{Engine, IntegralMode};
use fuzzy::fll::{BadRules, EngineImportOptions};
use proptest::prelude::*;

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/fis_fcl")
}

fn read(name: &str) -> String {
    let p = dir().join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn options(mode: IntegralMode, bad_rules: BadRules) -> EngineImportOptions {
    EngineImportOptions { mode, bad_rules }
}

fn import(name: &str, options: EngineImportOptions) -> Result<Engine, FuzzyError> {
    let text = read(name);
    if name.ends_with(".fis") {
        fuzzy::fis::import_with(&text, options)
    } else {
        fuzzy::fcl::import_with(&text, options)
    }
}

/// Every output of every row of `F.fld`, in order with one state; `step` is the absolute tolerance of
/// centroids and bisectors (0 in sampled mode).
fn reproduce(name: &str, mode: IntegralMode) {
    let engine =
        import(name, options(mode, BadRules::Skip)).unwrap_or_else(|e| panic!("{name}: {e}"));
    let fld = read(&format!("{name}.fld"));
    let mut lines = fld.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> = lines.next().expect("header").split_whitespace().collect();
    let n = engine.inputs().len();
    assert_eq!(header.len(), n + engine.outputs().len(), "{name}: columns");
    let mut state = engine.new_state();
    let mut out = vec![None; engine.outputs().len()];
    let mut rows = 0;
    for line in lines {
        let row: Vec<f64> = line
            .split_whitespace()
            .map(|v| {
                if v == "nan" {
                    f64::NAN
                } else {
                    v.parse().expect("number")
                }
            })
            .collect();
        engine.process(&row[..n], &mut state, &mut out).unwrap();
        for (o, got) in out.iter().enumerate() {
            let want = row[n + o];
            let var = &engine.outputs()[o];
            let step = support::sampling_step(mode, var);
            let ok = support::reproduces(*got, want, step);
            assert!(
                ok,
                "{name} {mode:?} {:?} {}: got {got:?}, fuzzylite {want}",
                &row[..n],
                header[n + o]
            );
        }
        rows += 1;
    }
    assert!(rows > 100, "{name}: {rows} rows");
}

const FILES: &[&str] = &[
    "fis_terms.fis",
    "fis_sugeno.fis",
    "fis_norms.fis",
    "fcl_terms.fcl",
    "fcl_methods.fcl",
];

#[test]
fn sampled_mode_reproduces_fuzzylite_within_1e_9() {
    for name in FILES {
        reproduce(name, IntegralMode::Sampled);
    }
}

#[test]
fn exact_mode_lies_within_fuzzylites_sampling_step() {
    for name in FILES {
        reproduce(name, IntegralMode::Exact);
    }
}

#[test]
fn the_engine_equals_the_fll_import_of_fuzzylites_conversion() {
    for name in FILES {
        for mode in [IntegralMode::Sampled, IntegralMode::Exact] {
            let o = options(mode, BadRules::Skip);
            let direct = import(name, o).unwrap();
            let converted = fuzzy::fll::import_with(&read(&format!("{name}.fll")), o).unwrap();
            assert_eq!(direct, converted, "{name}");
        }
    }
}

/// The words after `'name':'` (FIS) or `TERM name :=` (FCL) in a fixture: the kinds it uses.
fn kinds(text: &str, fis: bool) -> BTreeSet<String> {
    text.lines()
        .filter_map(|l| {
            let l = l.trim();
            if fis {
                l.starts_with("MF")
                    .then(|| l.split('\'').nth(3))?
                    .map(str::to_owned)
            } else {
                let v = l.strip_prefix("TERM ")?.split(":=").nth(1)?.trim();
                Some(match v.split_whitespace().next()? {
                    w if w.starts_with('(') => "points".to_owned(),
                    w if w.trim_end_matches(';').parse::<f64>().is_ok() => "constant".to_owned(),
                    w => w.to_owned(),
                })
            }
        })
        .collect()
}

#[test]
fn the_fixtures_cover_every_membership_function_type() {
    let fis: BTreeSet<String> = FILES
        .iter()
        .filter(|f| f.ends_with(".fis"))
        .flat_map(|f| kinds(&read(f), true))
        .collect();
    for mf in [
        "trimf",
        "trapmf",
        "gaussmf",
        "gauss2mf",
        "gbellmf",
        "sigmf",
        "dsigmf",
        "psigmf",
        "pimf",
        "smf",
        "zmf",
        "constant",
        "linear",
        "binarymf",
        "concavemf",
        "cosinemf",
        "discretemf",
        "rampmf",
        "rectmf",
        "spikemf",
        "function",
    ] {
        assert!(fis.contains(mf), "no FIS fixture uses `{mf}`");
    }
    let fcl: BTreeSet<String> = FILES
        .iter()
        .filter(|f| f.ends_with(".fcl"))
        .flat_map(|f| kinds(&read(f), false))
        .collect();
    for kind in [
        "Bell",
        "Binary",
        "Concave",
        "Cosine",
        "Discrete",
        "Function",
        "Gaussian",
        "GaussianProduct",
        "Linear",
        "PiShape",
        "Ramp",
        "Rectangle",
        "Sigmoid",
        "SigmoidDifference",
        "SigmoidProduct",
        "Spike",
        "SShape",
        "Trapezoid",
        "Triangle",
        "ZShape",
        "points",
        "constant",
    ] {
        assert!(fcl.contains(kind), "no FCL fixture uses `{kind}`");
    }
}

#[test]
fn rules_fuzzylite_keeps_unloaded_are_an_error_by_default() {
    let e = import("fis_sugeno.fis", EngineImportOptions::default()).unwrap_err();
    assert!(
        matches!(
            e,
            FuzzyError::Fis {
                line: 56,
                column: 3,
                ..
            }
        ),
        "{e}"
    );
    let skipped = import(
        "fis_sugeno.fis",
        options(IntegralMode::Exact, BadRules::Skip),
    )
    .unwrap();
    assert_eq!(skipped.blocks()[0].rules.len(), 6);
}

fn fis_error(text: &str) -> (usize, usize, String) {
    match fuzzy::fis::import_with(text, EngineImportOptions::default()) {
        Err(FuzzyError::Fis {
            line,
            column,
            message,
        }) => (line, column, message),
        other => panic!("expected a FIS error, got {other:?}"),
    }
}

fn fcl_error(text: &str) -> (usize, usize, String) {
    match fuzzy::fcl::import_with(text, EngineImportOptions::default()) {
        Err(FuzzyError::Fcl {
            line,
            column,
            message,
        }) => (line, column, message),
        other => panic!("expected an FCL error, got {other:?}"),
    }
}

const FIS: &str = "[System]
Name='s'
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='x'
Range=[0 1]
MF1='a':'trimf',[0 0.5 1]

[Output1]
Name='y'
Range=[0 1]
MF1='b':'trimf',[0 0.5 1]

[Rules]
1, 1 (1) : 1
";

#[test]
fn bad_fis_files_give_typed_errors_at_the_right_place() {
    assert!(fuzzy::fis::import_with(FIS, EngineImportOptions::default()).is_ok());
    let cases: &[(&str, &str, (usize, usize), &str)] = &[
        ("'trimf'", "'hexmf'", (12, 10), "hexmf"),
        ("[0 0.5 1]", "[0 0.5]", (12, 10), "expects 3"),
        (
            "[0 0.5 1]\n\n[Output1]",
            "0 0.5 1\n\n[Output1]",
            (12, 17),
            "[...]",
        ),
        (
            "Range=[0 1]\nMF1='a'",
            "Range=[0 x]\nMF1='a'",
            (11, 10),
            "number",
        ),
        ("AndMethod='min'", "AndMethod='minimum'", (3, 12), "T-norm"),
        (
            "DefuzzMethod='centroid'",
            "DefuzzMethod='middle'",
            (7, 15),
            "defuzzifier",
        ),
        ("Name='x'", "Colour='x'", (10, 1), "Colour"),
        ("1, 1 (1) : 1", "3, 1 (1) : 1", (20, 1), "term 3"),
        ("1, 1 (1) : 1", "1.5, 1 (1) : 1", (20, 1), "hedge"),
        (
            "1, 1 (1) : 1",
            "1 1, 1 (1) : 1",
            (20, 1),
            "expected 1 input",
        ),
        ("1, 1 (1) : 1", "1, 1 (1) : 3", (20, 12), "connective"),
        ("1, 1 (1) : 1", "1, 1 : 1", (20, 1), "weight"),
        ("1, 1 (1) : 1", "0, 1 (1) : 1", (20, 1), "tests no input"),
        ("[Input1]", "[Colours]", (9, 1), "section"),
    ];
    let failures: Vec<String> = cases
        .iter()
        .filter_map(|(from, to, at, needle)| {
            let (line, col, msg) = fis_error(&FIS.replacen(from, to, 1));
            ((line, col) != *at || !msg.contains(needle))
                .then(|| format!("{to}: ({line}, {col}) {msg}"))
        })
        .collect();
    assert!(failures.is_empty(), "{failures:#?}");
}

const FCL: &str = "FUNCTION_BLOCK f
VAR_INPUT
  x : REAL;
END_VAR
VAR_OUTPUT
  y : REAL;
END_VAR
FUZZIFY x
  RANGE := (0 .. 1);
  TERM a := Triangle 0 0.5 1;
END_FUZZIFY
DEFUZZIFY y
  RANGE := (0 .. 1);
  TERM b := (0, 0) (0.5, 1) (1, 0);
  METHOD : COG;
  ACCU : MAX;
END_DEFUZZIFY
RULEBLOCK r
  AND : MIN;
  ACT : MIN;
  RULE 1 : if x is a then y is b;
END_RULEBLOCK
END_FUNCTION_BLOCK
";

#[test]
fn bad_fcl_files_give_typed_errors_at_the_right_place() {
    assert!(fuzzy::fcl::import_with(FCL, EngineImportOptions::default()).is_ok());
    let cases: &[(&str, &str, (usize, usize), &str)] = &[
        ("Triangle 0 0.5 1", "Hexagon 0 0.5 1", (10, 13), "Hexagon"),
        ("Triangle 0 0.5 1", "Triangle 0 0.5", (10, 13), "expects 3"),
        (
            "(0 .. 1);\n  TERM a",
            "(0 ... 1);\n  TERM a",
            (9, 17),
            "number",
        ),
        ("(0.5, 1)", "(0.5, high)", (14, 26), "number"),
        ("METHOD : COG", "METHOD : MIDDLE", (15, 12), "defuzzifier"),
        ("ACCU : MAX", "ACCU : MOST", (16, 10), "S-norm"),
        ("AND : MIN", "AND : LEAST", (19, 9), "T-norm"),
        ("AND : MIN", "ACCU : MAX", (19, 3), "ACCU"),
        ("FUZZIFY x", "FUZZIFY z", (8, 9), "`z`"),
        ("then y is b", "then y is c", (21, 32), "no term `c`"),
        ("if x is a", "IF x IS a", (21, 12), "`if`"),
        (
            "  ACT : MIN;\n",
            "  ACT : MIN;\n  COLOUR : RED;\n",
            (21, 3),
            "COLOUR",
        ),
    ];
    let failures: Vec<String> = cases
        .iter()
        .filter_map(|(from, to, at, needle)| {
            let (line, col, msg) = fcl_error(&FCL.replacen(from, to, 1));
            ((line, col) != *at || !msg.contains(needle))
                .then(|| format!("{to}: ({line}, {col}) {msg}"))
        })
        .collect();
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn iec_comments_are_dropped() {
    let text = FCL
        .replace("VAR_INPUT", "(* inputs,\n over two lines *) VAR_INPUT")
        .replace("ACCU : MAX;", "ACCU : MAX; (* aggregation *) // and more");
    let a = fuzzy::fcl::import_with(&text, EngineImportOptions::default()).unwrap();
    let b = fuzzy::fcl::import_with(FCL, EngineImportOptions::default()).unwrap();
    assert_eq!(a, b);
}

proptest! {
    #[test]
    fn random_text_never_panics(text in "[A-Za-z0-9:=#%.,;'()\\[\\] \\-\n]{0,300}") {
        let _ = fuzzy::fis::import_with(&text, EngineImportOptions::default());
        let _ = fuzzy::fcl::import_with(&text, EngineImportOptions::default());
    }

    #[test]
    fn mutated_fixtures_never_panic(file in 0..5usize, cut in 0..4000usize, at in 0..4000usize, insert in "[a-z0-9 :=.,;'()\\[\\]\\-\n]{0,6}") {
        let name = FILES[file];
        let mut t: Vec<char> = read(name).chars().collect();
        let cut = cut.min(t.len());
        t.truncate(t.len() - cut / 4);
        let at = at.min(t.len());
        t.splice(at..at, insert.chars());
        let s: String = t.into_iter().collect();
        let o = options(IntegralMode::Exact, BadRules::Skip);
        let r = if name.ends_with(".fis") { fuzzy::fis::import_with(&s, o) } else { fuzzy::fcl::import_with(&s, o) };
        if let Ok(e) = r {
            let n = e.inputs().len();
            let _ = e.evaluate(&vec![0.3; n]);
        }
    }
}

/// What fuzzylite writes for a code decides: `1.99` is `x is any a` (a term after `any`: unloaded),
/// `0.2` is `x is very` (no term: unloaded), `-0` is no proposition, `0.99` is `x is any`; a weight within
/// 1e-6 of 1 is written as none, so it is 1.
#[test]
fn fis_codes_read_as_fuzzylite_writes_them() {
    let rules = |line: &str| {
        let text = FIS.replace("1, 1 (1) : 1", &format!("{line}\n1, 1 (0.9999995) : 1"));
        let skip = options(IntegralMode::Exact, BadRules::Skip);
        fuzzy::fis::import_with(&text, skip).unwrap().blocks()[0]
            .rules
            .clone()
    };
    assert_eq!(rules("1.99, 1 (1) : 1").len(), 1);
    assert_eq!(rules("0.2, 1 (1) : 1").len(), 1);
    assert_eq!(rules("-0, 1 (1) : 1").len(), 1);
    let any = rules("0.99, 1 (0.5) : 1");
    assert_eq!(any.len(), 2);
    assert_eq!(any[0].weight, 0.5);
    assert_eq!(any[1].weight, 1.0);
}

/// The rule depth limit of the FLL rule parser holds in FCL rules too, as an FCL error.
#[test]
fn too_deep_fcl_rules_are_a_typed_error() {
    let n = fuzzy::engine::MAX_ANTECEDENT_DEPTH + 1;
    let deep = format!("if {}x is a{} then", "(".repeat(n), ")".repeat(n));
    let (line, col, msg) = fcl_error(&FCL.replacen("if x is a then", &deep, 1));
    assert_eq!((line, col), (21, 15 + n - 1), "{msg}");
    assert!(msg.contains("parentheses nest deeper"), "{msg}");
    let chain = format!("if x is a{} then", " or x is a".repeat(n - 1));
    let (line, _, msg) = fcl_error(&FCL.replacen("if x is a then", &chain, 1));
    assert_eq!(line, 21, "{msg}");
    assert!(msg.contains("antecedent nests deeper"), "{msg}");
}
