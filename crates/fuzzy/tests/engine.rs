//! The fuzzylite-compatible engine beyond the fuzzylite fixtures: exactness of the integration and of the
//! sparse evaluation, properties of norms, hedges and Tsukamoto inverses, typed errors, no panics.

use fuzzy::engine::{Context, EngineTerm, Hedge, IntegralMode, Shape};
use fuzzy::fll::{EngineImportOptions, import_with};
use fuzzy::{FuzzyError, SNorm, TNorm};
use proptest::prelude::*;

fn engine(text: &str, mode: IntegralMode) -> fuzzy::engine::Engine {
    import_with(
        text,
        EngineImportOptions {
            mode,
            ..Default::default()
        },
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// One input `a` over [0, 1] firing output `y`'s term `t` with degree `a`.
fn one_term(term: &str, defuzzifier: &str, resolution: &str) -> String {
    format!(
        "Engine: e\nInputVariable: a\n  range: 0 1\n  term: up Ramp 0 1\nOutputVariable: y\n  range: 0 10\n  \
         aggregation: Maximum\n  defuzzifier: {defuzzifier} {resolution}\n  default: nan\n  term: t {term}\n\
         RuleBlock: r\n  conjunction: Minimum\n  disjunction: Maximum\n  implication: Minimum\n  activation: General\n  \
         rule: if a is up then y is t\n"
    )
}

#[test]
fn adaptive_centroid_of_smooth_terms_matches_a_fine_midpoint_rule() {
    // Midpoint rule with 10^6 samples: error below 1e-10 for these smooth (clipped) shapes.
    for term in [
        "Gaussian 3 1.3",
        "Bell 6 2 2.5",
        "Sigmoid 4 1.7",
        "SShape 1 8",
        "PiShape 1 3 4 9",
        "Cosine 4 5",
        "Spike 6 3",
    ] {
        for a in [1.0, 0.62, 0.3] {
            let exact = engine(&one_term(term, "Centroid", "100"), IntegralMode::Exact)
                .evaluate(&[a])
                .unwrap()[0]
                .unwrap();
            let fine = engine(
                &one_term(term, "Centroid", "1000000"),
                IntegralMode::Sampled,
            )
            .evaluate(&[a])
            .unwrap()[0]
                .unwrap();
            assert!(
                (exact - fine).abs() < 1e-8,
                "{term} at {a}: adaptive {exact}, sampled 1e6 {fine}"
            );
        }
    }
}

#[test]
fn exact_centroid_of_piecewise_linear_terms_matches_a_fine_midpoint_rule() {
    for term in [
        "Triangle 1 4 8",
        "Trapezoid 0 2 5 9",
        "Rectangle 2 7",
        "Ramp 1 9",
        "Discrete 0 0 3 1 6 0.2 9 0.8 10 0",
    ] {
        for a in [1.0, 0.55] {
            let exact = engine(&one_term(term, "Centroid", "100"), IntegralMode::Exact)
                .evaluate(&[a])
                .unwrap()[0]
                .unwrap();
            let fine = engine(
                &one_term(term, "Centroid", "1000000"),
                IntegralMode::Sampled,
            )
            .evaluate(&[a])
            .unwrap()[0]
                .unwrap();
            assert!(
                (exact - fine).abs() < 1e-6,
                "{term} at {a}: exact {exact}, sampled 1e6 {fine}"
            );
        }
    }
}

#[test]
fn huge_ranges_give_finite_centroids_and_too_huge_ones_a_typed_error() {
    let text = one_term("Triangle -1e200 2e200 5e200", "Centroid", "100")
        .replace("range: 0 10", "range: -1e200 1e200");
    let out = engine(&text, IntegralMode::Exact).evaluate(&[1.0]).unwrap()[0].unwrap();
    // Centroid of the triangle clipped to the range [-1e200, 1e200]: between its peak and the range end.
    assert!(out.is_finite() && out > 0.0 && out < 1e200, "{out}");
    let too_big = text.replace("range: -1e200 1e200", "range: -1e301 1e301");
    assert!(import_with(&too_big, EngineImportOptions::default()).is_err());
}

/// A 3-input engine with a full rule table; `activation` decides whether it runs sparsely.
fn table(activation: &str, conjunction: &str) -> String {
    let mut s = String::from("Engine: t\n");
    let terms = [
        "Triangle -1.5 -1 0",
        "Triangle -1 -0.2 0.6",
        "Trapezoid -0.5 0 0.3 1",
        "Gaussian 0.8 0.2",
    ];
    for v in ["a", "b", "c"] {
        s += &format!("InputVariable: {v}\n  range: -1 1\n");
        for (k, t) in terms.iter().enumerate() {
            s += &format!("  term: t{k} {t}\n");
        }
    }
    s += "OutputVariable: y\n  range: -1 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n  default: 0\n";
    s += "  term: lo Triangle -1 -1 0\n  term: mid Triangle -1 0 1\n  term: hi Triangle 0 1 1\n";
    s += "OutputVariable: w\n  range: -1 1\n  aggregation: none\n  defuzzifier: WeightedAverage\n  default: nan\n";
    s += "  term: lo Constant -0.7\n  term: hi Constant 0.9\n";
    s += &format!(
        "RuleBlock: r\n  conjunction: {conjunction}\n  disjunction: Maximum\n  implication: Minimum\n  activation: {activation}\n"
    );
    let mut k = 0;
    for i in 0..4 {
        for j in 0..4 {
            for l in 0..4 {
                let o = ["lo", "mid", "hi"][(i * 5 + j * 3 + l) % 3];
                let w = ["lo", "hi"][(i + j + l) % 2];
                s += &format!(
                    "  rule: if a is t{i} and b is t{j} and c is t{l} then y is {o} and w is {w} with {}\n",
                    0.5 + 0.5 * ((k % 3) as f64) / 2.0
                );
                k += 1;
            }
        }
    }
    s
}

proptest! {
    #[test]
    fn sparse_evaluation_equals_visiting_every_rule(a in -1.0..1.0f64, b in -1.0..1.0f64, c in -1.0..1.0f64) {
        for conjunction in ["Minimum", "AlgebraicProduct", "EinsteinProduct"] {
            let sparse = engine(&table("General", conjunction), IntegralMode::Exact);
            // `Threshold > 0` fires exactly the rules General fires, but rule by rule (no index).
            let dense = engine(&table("Threshold > 0", conjunction), IntegralMode::Exact);
            prop_assert_eq!(sparse.sparse_blocks(), vec![true]);
            prop_assert_eq!(dense.sparse_blocks(), vec![false]);
            prop_assert_eq!(sparse.evaluate(&[a, b, c]).unwrap(), dense.evaluate(&[a, b, c]).unwrap());
        }
    }

    #[test]
    fn outputs_are_never_nan_and_respect_lock_range(a in -10.0..10.0f64, b in -10.0..10.0f64) {
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/locks.fll")).unwrap();
        for mode in [IntegralMode::Exact, IntegralMode::Sampled] {
            let e = engine(&text, mode);
            let out = e.evaluate(&[a, b, 0.5]).unwrap();
            for (o, v) in e.outputs().iter().zip(&out) {
                if let Some(v) = v {
                    prop_assert!(!v.is_nan());
                    if o.lock_range {
                        prop_assert!(*v >= o.range.0 && *v <= o.range.1, "{} = {v}", o.name);
                    }
                }
            }
        }
    }

    #[test]
    fn t_norms_and_s_norms_are_commutative_with_their_identities(a in 0.001..1.0f64, b in 0.001..1.0f64) {
        for t in TNorm::ALL {
            prop_assert!((t.apply(a, b) - t.apply(b, a)).abs() < 1e-15, "{t:?}");
            prop_assert!(t.apply(a, b) <= a.min(b) + 1e-15, "{t:?} above min");
            if t != TNorm::NilpotentMinimum {
                prop_assert!((t.apply(a, 1.0) - a).abs() < 1e-15, "{t:?} identity");
            }
        }
        for s in SNorm::ALL {
            prop_assert!((s.apply(a, b) - s.apply(b, a)).abs() < 1e-15, "{s:?}");
            prop_assert!(s.apply(a, b) >= a.max(b) - 1e-15, "{s:?} below max");
            prop_assert!((s.apply(a, 0.0) - a).abs() < 1e-15, "{s:?} identity");
        }
    }

    #[test]
    fn tsukamoto_inverts_ramps_and_sigmoids(w in 0.01..0.99f64, p in -10.0..10.0f64, q in 0.5..10.0f64) {
        for shape in [
            Shape::Ramp { start: p, end: p + q },
            Shape::Ramp { start: p + q, end: p },
            Shape::Sigmoid { inflection: p, slope: q },
            Shape::Sigmoid { inflection: p, slope: -q },
        ] {
            let t = EngineTerm::new("t", shape.clone()).unwrap();
            let z = t.tsukamoto(w, (-100.0, 100.0), Context::EMPTY);
            prop_assert!((t.membership(z, Context::EMPTY) - w).abs() < 1e-9, "{shape:?}: z {z}");
        }
    }

    #[test]
    fn hedges_map_degrees_into_the_unit_interval(x in 0.0..1.0f64) {
        for h in [Hedge::Any, Hedge::Extremely, Hedge::Not, Hedge::Seldom, Hedge::Somewhat, Hedge::Very] {
            let y = h.apply(x);
            prop_assert!((0.0..=1.0).contains(&y), "{h:?}({x}) = {y}");
        }
        prop_assert!(Hedge::Very.apply(x) <= x && Hedge::Somewhat.apply(x) >= x);
    }

    #[test]
    fn random_text_never_panics(text in "[A-Za-z0-9:#. ()\\-\n]{0,300}") {
        let _ = import_with(&text, EngineImportOptions::default());
    }

    #[test]
    fn mutated_fixtures_never_panic(file in 0..4usize, cut in 0..4000usize, at in 0..4000usize, insert in "[a-z0-9 :.#()\\-\n]{0,6}") {
        let name = ["chained", "functions", "sugeno_tsukamoto", "locks"][file];
        let text = std::fs::read_to_string(format!("{}/tests/fixtures/{name}.fll", env!("CARGO_MANIFEST_DIR"))).unwrap();
        let mut t: Vec<char> = text.chars().collect();
        let cut = cut.min(t.len());
        t.truncate(t.len() - cut / 4);
        let at = at.min(t.len());
        t.splice(at..at, insert.chars());
        let s: String = t.into_iter().collect();
        if let Ok(e) = import_with(&s, EngineImportOptions::default()) {
            let n = e.inputs().len();
            let _ = e.evaluate(&vec![0.3; n]);
        }
    }
}

fn error_at(text: &str) -> (usize, usize, String) {
    match import_with(text, EngineImportOptions::default()) {
        Err(FuzzyError::Fll {
            line,
            column,
            message,
        }) => (line, column, message),
        other => panic!("expected an FLL error, got {other:?}"),
    }
}

#[test]
fn bad_files_give_typed_errors_at_the_right_place() {
    let good = one_term("Triangle 1 4 8", "Centroid", "100");
    assert!(import_with(&good, EngineImportOptions::default()).is_ok());
    let (line, col, msg) = error_at(&good.replace("Triangle 1 4 8", "Hexagon 1 4 8"));
    assert_eq!((line, col), (10, 11), "{msg}");
    assert!(msg.contains("Hexagon"), "{msg}");
    let (line, col, msg) = error_at(&good.replace("Triangle 1 4 8", "Bell 5 0 2"));
    assert_eq!((line, col), (10, 11), "{msg}");
    assert!(msg.contains("width"), "{msg}");
    let (line, col, msg) = error_at(&good.replace("Triangle 1 4 8", "Triangle 1 4"));
    assert_eq!((line, col), (10, 11), "{msg}");
    assert!(msg.contains("expects 3"), "{msg}");
    let (line, col, msg) = error_at(&good.replace("if a is up", "if b is up"));
    assert_eq!((line, col), (16, 12), "{msg}");
    assert!(msg.contains("unknown variable `b`"), "{msg}");
    let (line, col, msg) = error_at(&good.replace("a is up then", "a is very then"));
    // After the hedge `very`, `then` is no term of `a`.
    assert_eq!((line, col), (16, 22), "{msg}");
    let (line, _, msg) = error_at(&good.replace("aggregation: Maximum", "aggregation: none"));
    assert_eq!(line, 8, "{msg}");
    assert!(msg.contains("aggregation"), "{msg}");
    let (line, col, msg) = error_at(&good.replace("activation: General", "activation: Sometimes"));
    assert_eq!((line, col), (15, 15), "{msg}");
    let (line, col, msg) = error_at(&good.replace("range: 0 10", "range: 0 nan"));
    assert_eq!((line, col), (6, 12), "{msg}");
    let (line, _, msg) =
        error_at(&good.replace("term: t Triangle 1 4 8", "term: t Function 1 +* x"));
    assert_eq!(line, 10, "{msg}");
    assert!(msg.contains("Function"), "{msg}");
    let (line, _, msg) =
        error_at(&good.replace("term: t Triangle 1 4 8", "term: t Function x + nowhere"));
    assert_eq!(line, 10, "{msg}");
    assert!(msg.contains("nowhere"), "{msg}");
}

/// fuzzylite refuses `First`/`Last`/`Threshold` with one parameter and `Highest`/`Lowest` without exactly
/// one; so does the importer, at the method's name.
#[test]
fn activation_parameter_counts_are_fuzzylites() {
    let good = one_term("Triangle 1 4 8", "Centroid", "100");
    let line = good
        .lines()
        .position(|l| l.contains("activation: General"))
        .expect("activation line")
        + 1;
    for (method, ok) in [
        ("First", true),
        ("First 2", false),
        ("First 2 0.1", true),
        ("Last 1", false),
        ("Last 1 0.2", true),
        ("Highest", false),
        ("Highest 2", true),
        ("Highest 2 3", false),
        ("Lowest", false),
        ("Threshold", true),
        ("Threshold >", false),
        ("Threshold > 0.3", true),
        ("Proportional", true),
    ] {
        let text = good.replace("activation: General", &format!("activation: {method}"));
        if ok {
            assert!(
                import_with(&text, EngineImportOptions::default()).is_ok(),
                "{method}"
            );
        } else {
            let (l, col, msg) = error_at(&text);
            assert_eq!((l, col), (line, 15), "{method}: {msg}");
            assert!(msg.contains("parameters"), "{method}: {msg}");
        }
    }
}

/// Parsing, checking, evaluating and dropping a rule recurse once per level of its antecedent: deeper
/// rules than `MAX_ANTECEDENT_DEPTH` are a typed error (they used to overflow the stack and abort).
#[test]
fn too_deep_rules_are_a_typed_error_not_a_stack_overflow() {
    use fuzzy::engine::{Antecedent, Engine, MAX_ANTECEDENT_DEPTH, RuleBlock};
    let good = one_term("Triangle 1 4 8", "Centroid", "100");
    let with_rule = |rule: &str| good.replace("rule: if a is up then y is t", rule);
    let n = MAX_ANTECEDENT_DEPTH;
    // At the limit: n nested parentheses, a chain of n propositions.
    for rule in [
        format!(
            "rule: if {}a is up{} then y is t",
            "(".repeat(n),
            ")".repeat(n)
        ),
        format!(
            "rule: if a is up{} then y is t",
            " or a is up".repeat(n - 1)
        ),
    ] {
        let e = engine(&with_rule(&rule), IntegralMode::Exact);
        assert!(e.evaluate(&[0.5]).unwrap()[0].is_some());
    }
    // One past it, and far past it. The rule starts at column 3, its text at 9.
    for k in [n + 1, 100_000] {
        let rule = format!(
            "rule: if {}a is up{} then y is t",
            "(".repeat(k),
            ")".repeat(k)
        );
        let (line, col, msg) = error_at(&with_rule(&rule));
        assert_eq!((line, col), (16, 12 + n), "{msg}"); // at the first parenthesis too many
        assert!(msg.contains("parentheses nest deeper than 256"), "{msg}");
        for op in ["and", "or"] {
            let chain = format!(" {op} a is up").repeat(k - 1);
            let (line, col, msg) =
                error_at(&with_rule(&format!("rule: if a is up{chain} then y is t")));
            // At the operator adding level n + 1, the n-th (`a is up` ends at column 18).
            let link = op.len() + 9;
            assert_eq!((line, col), (16, 20 + (n - 1) * link), "{msg}");
            assert!(msg.contains("nests deeper than 256"), "{msg}");
        }
    }
    // Rules built in code are checked by `Engine::new` without recursing.
    let chain = format!(
        "rule: if a is up{} then y is t",
        " and a is up".repeat(n - 1)
    );
    let e = engine(&with_rule(&chain), IntegralMode::Exact);
    let mut blocks: Vec<RuleBlock> = e.blocks().to_vec();
    let rule = &mut blocks[0].rules[0];
    let leaf = match &rule.antecedent {
        Antecedent::And(_, leaf) => leaf.clone(),
        other => panic!("{other:?}"),
    };
    let deeper = Antecedent::And(Box::new(rule.antecedent.clone()), leaf);
    assert_eq!(deeper.depth(), n + 1);
    rule.antecedent = deeper;
    match Engine::new("e", e.inputs().to_vec(), e.outputs().to_vec(), blocks) {
        Err(FuzzyError::InvalidParameters { reason, .. }) => {
            assert!(reason.contains("257 levels deep"), "{reason}");
        }
        other => panic!("expected InvalidParameters, got {other:?}"),
    }
}

/// A rule of 200 001 conclusions imports, and an error at its very end names the right column. Columns
/// are counted in one pass over the line (counting from the line's start for every word took minutes
/// here); the test asserts the results, not the time.
#[test]
fn long_rules_import_and_report_columns_at_their_end() {
    let good = one_term("Triangle 1 4 8", "Centroid", "100");
    let rule = format!(
        "rule: if a is up then y is t{}",
        " and y is t".repeat(200_000)
    );
    let e = engine(
        &good.replace("rule: if a is up then y is t", &rule),
        IntegralMode::Exact,
    );
    assert_eq!(e.blocks()[0].rules[0].conclusions.len(), 200_001);
    let (line, col, msg) = error_at(&good.replace(
        "rule: if a is up then y is t",
        &format!("{rule} and y is q"),
    ));
    assert_eq!((line, col), (16, 30 + 200_001 * 11), "{msg}");
    assert!(msg.contains("no term `q`"), "{msg}");
}

/// An output's range is checked only where it enters the computation, as fuzzylite reads it: an integral
/// defuzzifier needs `min < max`; a weighted one takes any finite range (fuzzylite's `juggler` example
/// declares `range: 0.000 0.000`), and with lock-range `min <= max`.
#[test]
fn output_ranges_are_checked_only_where_they_enter() {
    let weighted = |range: &str, lock: bool| {
        format!(
            "Engine: e\nInputVariable: a\n  range: 0 1\n  term: up Ramp 0 1\nOutputVariable: y\n  range: {range}\n  \
             lock-range: {lock}\n  aggregation: none\n  defuzzifier: WeightedAverage TakagiSugeno\n  default: nan\n  \
             term: t Linear 2 1\nRuleBlock: r\n  conjunction: none\n  implication: none\n  activation: General\n  \
             rule: if a is up then y is t\n"
        )
    };
    for range in ["0 0", "2 -2", "-1e300 1e300"] {
        let e = import_with(&weighted(range, false), EngineImportOptions::default())
            .unwrap_or_else(|e| panic!("range {range}: {e}"));
        // y = 2 a + 1 at a = 0.5, whatever the declared range.
        assert_eq!(e.evaluate(&[0.5]).unwrap()[0], Some(2.0), "range {range}");
    }
    let pinned = fuzzy::fll::import(&weighted("0.5 0.5", true)).unwrap();
    assert_eq!(pinned.evaluate(&[0.5]).unwrap()[0], Some(0.5));
    let (line, _, msg) = error_at(&weighted("2 -2", true));
    assert_eq!(line, 5, "{msg}");
    assert!(msg.contains("lock-range"), "{msg}");
    // Not finite: refused where the number is read (the range's line); too large: at the variable.
    for (range, at) in [("0 nan", 6), ("0 inf", 6), ("0 2e300", 5)] {
        let (line, _, msg) = error_at(&weighted(range, false));
        assert_eq!(line, at, "range {range}: {msg}");
    }
    let integral = one_term("Triangle 1 4 8", "Centroid", "100");
    for range in ["0 0", "10 0"] {
        let (line, _, msg) = error_at(&integral.replace("range: 0 10", &format!("range: {range}")));
        assert_eq!(line, 5, "{msg}");
        assert!(msg.contains("min < max"), "{msg}");
    }
}
