//! FuzzyLite Language import and export.

use std::f64::consts::PI;

use fuzzy::fll::{self, CentroidImport, MamdaniImportOptions};
use fuzzy::{
    Aggregation, Atom, CircularPartition, Connective, Consequent, Defuzzifier, FuzzyError,
    Implication, InferenceSettings, LinguisticVariable, MamdaniSystem, MembershipFunction,
    MembershipKind, OutputVariable, Partition, ProductPartition, ProductRuleBase, Rule,
    RuspiniPartition, SNorm, TNorm, Term,
};
use proptest::prelude::*;

const EVERYTHING: &str = "\
# A hand-written engine using every supported element.
Engine: everything
description: all term kinds, operators and rule forms
InputVariable: a   # trailing comments are ignored
  description: first input
  enabled: true
  range: -1.000 1.000
  lock-range: true
  term: tri Triangle -1.0 -0.5 0.0
  term: trap Trapezoid -0.5 0.0 0.25 0.5 0.8
  term: up Ramp 0.0 1.0
  term: down Ramp 0.0 -1.0
  term: box Rectangle 0.2 0.4
InputVariable: b
  enabled: true
  range: 0 10
  lock-range: false
  term: g Gaussian 5 1.5
  term: bell Bell 5 2 3
  term: sig Sigmoid 5 -2
  term: disc Discrete 0 0 5 1 10 0
  term: flat Constant 0.5
OutputVariable: y
  enabled: true
  range: 0.0 1.0
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  lock-previous: false
  term: low Triangle 0 0 0.5
  term: mid Triangle 0.25 0.5 0.75 0.5
  term: high Triangle 0.5 1 1
OutputVariable: z
  enabled: true
  range: -2 2
  lock-range: true
  aggregation: Maximum
  defuzzifier: WeightedAverage Automatic
  default: 0.5
  term: neg Constant -1
  term: pos Constant 1.5
RuleBlock: main
  enabled: true
  conjunction: AlgebraicProduct
  disjunction: AlgebraicSum
  implication: Minimum
  activation: General
  rule: if a is tri and b is g then y is low
  rule: if a is up or b is not sig then y is high and z is pos with 0.5
  rule: if a is not box then z is neg
";

#[test]
fn hand_written_file_with_every_supported_element() {
    let e = fll::import_mamdani(EVERYTHING, MamdaniImportOptions::default()).unwrap();
    assert_eq!(e.name, "everything");
    let s = &e.system;
    assert_eq!(
        s.settings(),
        InferenceSettings {
            and: TNorm::Product,
            or: SNorm::ProbabilisticSum,
            implication: Implication::Min,
            aggregation: Aggregation::Max,
        }
    );
    let a = &s.inputs()[0];
    assert_eq!(a.range(), (-1.0, 1.0));
    assert!(a.lock_range());
    let kinds: Vec<MembershipKind> = a.terms().iter().map(|t| t.mf.kind().clone()).collect();
    assert_eq!(
        kinds[0],
        MembershipKind::Triangle {
            a: -1.0,
            b: -0.5,
            c: 0.0
        }
    );
    assert_eq!(
        kinds[1],
        MembershipKind::Trapezoid {
            a: -0.5,
            b: 0.0,
            c: 0.25,
            d: 0.5
        }
    );
    assert_eq!(a.terms()[1].mf.height(), 0.8);
    assert_eq!(kinds[2], MembershipKind::RightShoulder { a: 0.0, b: 1.0 });
    assert_eq!(kinds[3], MembershipKind::LeftShoulder { a: -1.0, b: 0.0 });
    assert_eq!(kinds[4], MembershipKind::Rectangle { a: 0.2, b: 0.4 });
    let b = &s.inputs()[1];
    assert!(!b.lock_range());
    assert_eq!(
        b.terms()[0].mf.kind(),
        &MembershipKind::Gaussian {
            mean: 5.0,
            sigma: 1.5
        }
    );
    assert_eq!(
        b.terms()[1].mf.kind(),
        &MembershipKind::Bell {
            centre: 5.0,
            width: 2.0,
            slope: 3.0
        }
    );
    assert_eq!(
        b.terms()[2].mf.kind(),
        &MembershipKind::Sigmoid {
            inflection: 5.0,
            slope: -2.0
        }
    );
    assert_eq!(
        b.terms()[3].mf.kind(),
        &MembershipKind::Polyline {
            points: vec![(0.0, 0.0), (5.0, 1.0), (10.0, 0.0)]
        }
    );
    assert_eq!(b.terms()[4].mf.degree(3.0), 0.5); // Constant input term
    let y = &s.outputs()[0];
    assert_eq!(y.defuzzifier(), Defuzzifier::Centroid);
    assert_eq!(y.fallback_resolution(), 100);
    assert_eq!(y.default_value(), None);
    assert_eq!(y.terms()[1].mf.height(), 0.5);
    let z = &s.outputs()[1];
    assert_eq!(z.defuzzifier(), Defuzzifier::WeightedAverage);
    assert_eq!(z.default_value(), Some(0.5));
    assert!(z.lock_range());
    assert_eq!(
        z.terms()[1].mf.kind(),
        &MembershipKind::Singleton { x: 1.5 }
    );
    let r = s.rules();
    assert_eq!(r.len(), 3);
    assert_eq!(r[0].antecedent, vec![Atom::is(0, 0), Atom::is(1, 0)]);
    assert_eq!(r[0].connective, Connective::And);
    assert_eq!(r[1].connective, Connective::Or);
    assert_eq!(r[1].antecedent, vec![Atom::is(0, 2), Atom::is_not(1, 2)]);
    assert_eq!(
        r[1].consequents,
        vec![
            Consequent { output: 0, term: 2 },
            Consequent { output: 1, term: 1 }
        ]
    );
    assert_eq!(r[1].weight, 0.5);
    assert_eq!(r[2].antecedent, vec![Atom::is_not(0, 4)]);
    // It evaluates, and lock-range clamps input a.
    let out = s.evaluate(&[5.0, 2.0]).unwrap();
    assert_eq!(out, s.evaluate(&[1.0, 2.0]).unwrap());
    assert!(out.iter().all(Option::is_some));
}

const OBSTACLE: &str = "\
Engine: ObstacleAvoidance
InputVariable: obstacle
  enabled: true
  range: 0.000 1.000
  lock-range: false
  term: left Ramp 1.000 0.000
  term: right Ramp 0.000 1.000
OutputVariable: mSteer
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  lock-previous: false
  term: left Ramp 1.000 0.000
  term: right Ramp 0.000 1.000
RuleBlock: mamdani
  enabled: true
  conjunction: none
  disjunction: none
  implication: AlgebraicProduct
  activation: General
  rule: if obstacle is left then mSteer is right
  rule: if obstacle is right then mSteer is left
";

#[test]
fn centroid_100_exact_or_as_fuzzylite_samples_it() {
    let text = OBSTACLE.replace("AlgebraicProduct", "Minimum");
    let exact = fll::import_mamdani(&text, MamdaniImportOptions::default())
        .unwrap()
        .system;
    // obstacle = 0.25: right clipped at 0.75, left at 0.25. By hand: mu = 0.25 on [0, 0.25], y on
    // [0.25, 0.75], 0.75 on [0.75, 1]: area 1/2, moment 59/192, centroid 59/96.
    let y = exact.evaluate(&[0.25]).unwrap()[0].unwrap();
    assert!((y - 59.0 / 96.0).abs() < 1e-15, "{y}");
    let sampled = fll::import_mamdani(
        &text,
        MamdaniImportOptions {
            centroid: CentroidImport::Sampled,
        },
    )
    .unwrap()
    .system;
    assert_eq!(
        sampled.outputs()[0].defuzzifier(),
        Defuzzifier::SampledCentroid { resolution: 100 }
    );
    // fuzzylite's midpoint rule, written out.
    let mu = |v: f64| v.min(0.75).max((1.0 - v).min(0.25));
    let (mut m, mut a) = (0.0, 0.0);
    for i in 0..100 {
        let v = (i as f64 + 0.5) / 100.0;
        m += v * mu(v);
        a += mu(v);
    }
    let ys = sampled.evaluate(&[0.25]).unwrap()[0].unwrap();
    assert!((ys - m / a).abs() < 1e-14, "{ys} vs {}", m / a);
    assert!(
        (ys - y).abs() > 1e-6,
        "sampling differs from the exact value"
    );
    // Product implication (the file as written) works too.
    let larsen = fll::import_mamdani(OBSTACLE, MamdaniImportOptions::default())
        .unwrap()
        .system;
    assert_eq!(larsen.settings().implication, Implication::Product);
    assert!(larsen.evaluate(&[0.25]).unwrap()[0].unwrap() > 0.5);
}

#[test]
fn older_fuzzylite_files_are_read() {
    // fuzzylite 5 spelling: capitalised keys, accumulation, lock-valid, activation naming the implication.
    let legacy = "\
Engine: old-style
InputVariable: level
  enabled: true
  range: 0.0 1.0
  Term: LOW Ramp 0.6 0.0
  Term: HIGH Ramp 0.4 1.0
OutputVariable: valve
  enabled: true
  range: 0.0 1.0
  default: nan
  lock-valid: false
  lock-range: false
  defuzzifier: Centroid 200
  accumulation: Maximum
  Term: CLOSE Triangle 0.0 0.0 0.6
  Term: OPEN Triangle 0.4 1.0 1.0
RuleBlock: 
  enabled: true
  conjunction: none
  disjunction: none
  activation: AlgebraicProduct
  Rule: if level is LOW then valve is OPEN
  Rule: if level is HIGH then valve is CLOSE
";
    let e = fll::import_mamdani(legacy, MamdaniImportOptions::default()).unwrap();
    assert_eq!(e.name, "old-style");
    assert_eq!(e.system.settings().implication, Implication::Product);
    assert_eq!(e.system.outputs()[0].fallback_resolution(), 200);
    assert_eq!(e.system.rules().len(), 2);
    let low = e.system.evaluate(&[0.1]).unwrap()[0].unwrap();
    let high = e.system.evaluate(&[0.9]).unwrap()[0].unwrap();
    assert!(low > 0.5 && high < 0.5, "{low} {high}");
    let (line, col, msg) = import_err(&legacy.replace("Ramp 0.4 1.0", "ZShape 0.4 1.0"));
    assert_eq!((line, col), (6, 14), "{msg}");
    assert!(msg.contains("`ZShape` is not supported"), "{msg}");
}

fn import_err(text: &str) -> (usize, usize, String) {
    match fll::import_mamdani(text, MamdaniImportOptions::default()) {
        Err(FuzzyError::Fll {
            line,
            column,
            message,
        }) => (line, column, message),
        other => panic!("expected an FLL error, got {other:?}"),
    }
}

#[test]
fn malformed_files_give_errors_at_the_right_place() {
    // Truncated in the middle of a term.
    let truncated = &OBSTACLE[..OBSTACLE.find("1.000 0.000").unwrap() + 5];
    let (line, col, msg) = import_err(truncated);
    assert_eq!((line, col), (6, 14), "{msg}"); // at the term kind
    assert!(msg.contains("expects 2 parameters"), "{msg}");
    // Truncated in the middle of a rule.
    let cut = &OBSTACLE[..OBSTACLE.rfind("then").unwrap()];
    let (line, _, msg) = import_err(cut);
    assert_eq!(line, 25);
    assert!(msg.contains("then"), "{msg}");
    // Unknown keyword.
    let (line, col, msg) =
        import_err(&OBSTACLE.replace("  lock-previous: false", "  colour: blue"));
    assert_eq!((line, col), (15, 3), "{msg}");
    assert!(msg.contains("colour"));
    // Bad numbers.
    let (line, col, msg) =
        import_err(&OBSTACLE.replacen("range: 0.000 1.000", "range: 0.000 1.0x0", 1));
    assert_eq!((line, col), (4, 16), "{msg}");
    let (line, _, msg) = import_err(&OBSTACLE.replace(
        "Ramp 0.000 1.000\nOutputVariable",
        "Ramp 0.000 nan\nOutputVariable",
    ));
    assert_eq!(line, 7, "{msg}");
    // A rule naming an undefined term, and an undefined variable.
    let (line, col, msg) =
        import_err(&OBSTACLE.replace("then mSteer is right", "then mSteer is middle"));
    assert_eq!((line, col), (24, 44), "{msg}");
    assert!(msg.contains("middle"));
    let (line, col, msg) =
        import_err(&OBSTACLE.replace("if obstacle is right", "if wall is right"));
    assert_eq!((line, col), (25, 12), "{msg}");
    // Unsupported features.
    let (_, _, msg) =
        import_err(&OBSTACLE.replace("obstacle is left then", "obstacle is very left then"));
    assert!(msg.contains("hedge `very`"), "{msg}");
    let (line, col, msg) =
        import_err(&OBSTACLE.replace("activation: General", "activation: Highest 2"));
    assert_eq!((line, col), (23, 23), "{msg}"); // at the extra value
    let (_, _, msg) = import_err(&OBSTACLE.replace("activation: General", "activation: Highest"));
    assert!(msg.contains("activation method `Highest`"), "{msg}");
    let (_, _, msg) = import_err(&OBSTACLE.replace(
        "term: right Ramp 0.000 1.000\nRuleBlock",
        "term: right Linear 1 2\nRuleBlock",
    ));
    assert!(msg.contains("Takagi-Sugeno"), "{msg}");
    let (_, _, msg) = import_err(&OBSTACLE.replace("lock-previous: false", "lock-previous: true"));
    assert!(msg.contains("lock-previous"), "{msg}");
    let (_, _, msg) = import_err(&OBSTACLE.replace(
        "if obstacle is left then",
        "if obstacle is left and obstacle is right or obstacle is left then",
    ));
    assert!(msg.contains("mixing"), "{msg}");
    let (line, col, _) = import_err(&OBSTACLE.replace(
        "  enabled: true\n  range: 0.000 1.000\n  lock-range: false\n  aggregation",
        "  enabled true\n  range: 0.000 1.000\n  lock-range: false\n  aggregation",
    ));
    assert_eq!((line, col), (9, 3));
    let (_, _, msg) = import_err(&OBSTACLE.replace("Triangle", "x").replace(
        "Ramp 1.000 0.000\n  term: right",
        "Triangle 1 0 2\n  term: right",
    ));
    assert!(msg.contains("non-decreasing"), "{msg}");
    let twice = OBSTACLE.replace("OutputVariable: mSteer", "OutputVariable: obstacle");
    let (line, col, msg) = import_err(&twice);
    assert_eq!((line, col), (8, 1), "{msg}");
    assert!(msg.contains("duplicate variable"), "{msg}");
    let (_, _, msg) = import_err("term: a Triangle 0 1 2\n");
    assert!(msg.contains("misplaced"), "{msg}");
}

// ---------- round trips ----------

fn any_mf() -> impl Strategy<Value = MembershipFunction> {
    let base = prop_oneof![
        (-5.0..5.0f64, 0.01..3.0f64, 0.0..1.0f64)
            .prop_map(|(a, w, t)| MembershipFunction::triangle(a, a + t * w, a + w).unwrap()),
        (-5.0..5.0f64, 0.01..3.0f64, 0.0..1.0f64, 0.0..1.0f64).prop_map(|(a, w, t, u)| {
            MembershipFunction::trapezoid(a, a + t * u * w, a + t * w, a + w).unwrap()
        }),
        (-5.0..5.0f64, 0.01..3.0f64)
            .prop_map(|(a, w)| MembershipFunction::left_shoulder(a, a + w).unwrap()),
        (-5.0..5.0f64, 0.01..3.0f64).prop_map(|(a, w)| MembershipFunction::right_shoulder(
            a,
            a + w
        )
        .unwrap()),
        (-5.0..5.0f64, 0.01..3.0f64)
            .prop_map(|(a, w)| MembershipFunction::rectangle(a, a + w).unwrap()),
        (-5.0..5.0f64).prop_map(|x| MembershipFunction::singleton(x).unwrap()),
        (-5.0..5.0f64, 0.01..3.0f64).prop_map(|(m, s)| MembershipFunction::gaussian(m, s).unwrap()),
        (-5.0..5.0f64, 0.01..3.0f64, 0.1..4.0f64)
            .prop_map(|(c, w, s)| MembershipFunction::bell(c, w, s).unwrap()),
        (-5.0..5.0f64, 0.1..5.0f64, any::<bool>()).prop_map(|(c, s, neg)| {
            MembershipFunction::sigmoid(c, if neg { -s } else { s }).unwrap()
        }),
        (
            -5.0..5.0f64,
            prop::collection::vec((0.0..2.0f64, 0.0..1.0f64), 2..6)
        )
            .prop_map(|(x0, steps)| {
                let mut x = x0;
                let mut pts: Vec<(f64, f64)> = steps
                    .iter()
                    .map(|&(dx, y)| {
                        x += dx;
                        (x, y)
                    })
                    .collect();
                pts[0].1 = 1.0;
                MembershipFunction::polyline(pts).unwrap()
            }),
    ];
    (base, prop_oneof![Just(1.0), 0.05..1.0f64]).prop_map(|(mf, h)| mf.with_height(h).unwrap())
}

fn named_terms(max: usize) -> impl Strategy<Value = Vec<Term>> {
    prop::collection::vec(any_mf(), 1..max).prop_map(|mfs| {
        mfs.into_iter()
            .enumerate()
            .map(|(i, mf)| Term::new(format!("t_{i}"), mf))
            .collect()
    })
}

fn any_defuzzifier() -> impl Strategy<Value = Defuzzifier> {
    prop_oneof![
        Just(Defuzzifier::Centroid),
        Just(Defuzzifier::Bisector),
        Just(Defuzzifier::MeanOfMaximum),
        Just(Defuzzifier::SmallestOfMaximum),
        Just(Defuzzifier::LargestOfMaximum),
        Just(Defuzzifier::WeightedAverage),
        (1..2000usize).prop_map(|resolution| Defuzzifier::SampledCentroid { resolution }),
    ]
}

fn any_system() -> impl Strategy<Value = MamdaniSystem> {
    let inputs = prop::collection::vec((named_terms(5), any::<bool>()), 1..4);
    let outputs = prop::collection::vec(
        (
            named_terms(5),
            any_defuzzifier(),
            prop::option::of(-5.0..5.0f64),
            any::<bool>(),
        ),
        1..3,
    );
    let settings = (
        prop_oneof![Just(TNorm::Min), Just(TNorm::Product)],
        prop_oneof![
            Just(SNorm::Max),
            Just(SNorm::ProbabilisticSum),
            Just(SNorm::BoundedSum)
        ],
        prop_oneof![Just(Implication::Min), Just(Implication::Product)],
        prop_oneof![
            Just(Aggregation::Max),
            Just(Aggregation::Sum),
            Just(Aggregation::BoundedSum)
        ],
    );
    let raw_rules = prop::collection::vec(
        (
            prop::collection::vec((0..100usize, 0..100usize, any::<bool>()), 1..4),
            any::<bool>(),
            prop::collection::vec((0..100usize, 0..100usize), 1..3),
            prop_oneof![Just(1.0), 0.0..1.0f64],
        ),
        0..8,
    );
    (inputs, outputs, settings, raw_rules).prop_map(
        |(ins, outs, (and, or, implication, aggregation), raw)| {
            let inputs: Vec<LinguisticVariable> = ins
                .into_iter()
                .enumerate()
                .map(|(i, (terms, lock))| {
                    LinguisticVariable::new(format!("in{i}"), -6.0, 6.0, terms)
                        .unwrap()
                        .with_lock_range(lock)
                })
                .collect();
            let outputs: Vec<OutputVariable> = outs
                .into_iter()
                .enumerate()
                .map(|(i, (terms, d, default, lock))| {
                    // fuzzylite reads a weighted average over a monotonic term as Tsukamoto, which a
                    // Mamdani system cannot express: such files are refused, so none is generated.
                    let monotonic = terms.iter().any(|t| {
                        matches!(
                            t.mf.kind(),
                            MembershipKind::LeftShoulder { .. }
                                | MembershipKind::RightShoulder { .. }
                                | MembershipKind::Sigmoid { .. }
                        )
                    });
                    let d = if monotonic && d == Defuzzifier::WeightedAverage {
                        Defuzzifier::Centroid
                    } else {
                        d
                    };
                    OutputVariable::new(format!("out{i}"), -6.0, 6.0, terms)
                        .unwrap()
                        .with_defuzzifier(d)
                        .unwrap()
                        .with_default(default)
                        .unwrap()
                        .with_lock_range(lock)
                })
                .collect();
            let rules = raw
                .into_iter()
                .map(|(atoms, or_, cons, w)| {
                    let antecedent: Vec<Atom> = atoms
                        .iter()
                        .map(|&(v, t, neg)| {
                            let v = v % inputs.len();
                            Atom {
                                variable: v,
                                term: t % inputs[v].terms().len(),
                                negated: neg,
                            }
                        })
                        .collect();
                    // A single atom has no connective in FLL.
                    let connective = if or_ && antecedent.len() > 1 {
                        Connective::Or
                    } else {
                        Connective::And
                    };
                    let consequents = cons
                        .iter()
                        .map(|&(o, t)| {
                            let o = o % outputs.len();
                            Consequent {
                                output: o,
                                term: t % outputs[o].terms().len(),
                            }
                        })
                        .collect();
                    let mut r = Rule::from_parts(antecedent, connective, consequents);
                    r.weight = w;
                    r
                })
                .collect();
            let settings = InferenceSettings {
                and,
                or,
                implication,
                aggregation,
            };
            MamdaniSystem::new(inputs, outputs, rules, settings).unwrap()
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn export_then_import_is_lossless(sys in any_system(), mode in prop_oneof![Just(CentroidImport::Exact), Just(CentroidImport::Sampled)]) {
        let text = fll::export("engine_1", &sys).unwrap();
        let back = fll::import_mamdani(&text, MamdaniImportOptions { centroid: mode }).unwrap();
        prop_assert_eq!(&back.name, "engine_1");
        if mode == CentroidImport::Sampled {
            // In sampled mode exact centroids come back sampled at their fallback resolution; the rest is equal.
            prop_assert_eq!(back.system.rules(), sys.rules());
            prop_assert_eq!(back.system.inputs(), sys.inputs());
            for (a, b) in back.system.outputs().iter().zip(sys.outputs()) {
                let expect = match b.defuzzifier() {
                    Defuzzifier::Centroid => Defuzzifier::SampledCentroid { resolution: b.fallback_resolution() },
                    d => d,
                };
                prop_assert_eq!(a.defuzzifier(), expect);
            }
        } else {
            prop_assert_eq!(&back.system, &sys, "{}", text);
            // Exporting again gives the same text.
            prop_assert_eq!(fll::export("engine_1", &back.system).unwrap(), text.clone());
        }
    }

    #[test]
    fn random_text_never_panics(text in "[A-Za-z0-9:#. \\-\n]{0,300}") {
        let _ = fll::import_mamdani(&text, MamdaniImportOptions::default());
    }

    #[test]
    fn mutated_files_never_panic(cut in 0..1000usize, at in 0..1000usize, insert in "[a-z0-9 :.#\\-\n]{0,6}") {
        let mut text = EVERYTHING.to_owned();
        let a = at % text.len();
        let b = (a + cut % 40).min(text.len());
        if text.is_char_boundary(a) && text.is_char_boundary(b) {
            text.replace_range(a..b, &insert);
        }
        let _ = fll::import_mamdani(&text, MamdaniImportOptions::default());
    }
}

#[test]
fn names_that_are_not_identifiers_cannot_be_exported() {
    let out = OutputVariable::new(
        "has space",
        0.0,
        1.0,
        vec![Term::new(
            "a",
            MembershipFunction::triangle(0.0, 0.5, 1.0).unwrap(),
        )],
    )
    .unwrap();
    let input = LinguisticVariable::new(
        "x",
        0.0,
        1.0,
        vec![Term::new(
            "a",
            MembershipFunction::triangle(0.0, 0.5, 1.0).unwrap(),
        )],
    )
    .unwrap();
    let sys =
        MamdaniSystem::new(vec![input], vec![out], vec![], InferenceSettings::default()).unwrap();
    assert!(matches!(
        fll::export("e", &sys),
        Err(FuzzyError::InvalidParameters { .. })
    ));
    assert!(fll::export("bad name", &sys).is_err());
}

#[test]
fn learned_blocker_table_exports_and_evaluates_identically() {
    let pos = || Partition::from(RuspiniPartition::uniform(-1.0, 1.0, 3).unwrap());
    let ori = || Partition::from(CircularPartition::new(8).unwrap());
    let product = ProductPartition::new(vec![pos(), pos(), ori(), pos(), pos(), ori()]).unwrap();
    let consequents: Vec<Option<usize>> = (0..product.len())
        .map(|c| {
            if c % 11 == 0 {
                None
            } else {
                Some((c * 7 + c / 13) % 5)
            }
        })
        .collect();
    let actions = RuspiniPartition::uniform(-0.4, 0.4, 5).unwrap();
    let terms = ["SHARP_LEFT", "LEFT", "FORWARD", "RIGHT", "SHARP_RIGHT"]
        .iter()
        .zip(actions.membership_functions())
        .map(|(n, mf)| Term::new(*n, mf))
        .collect();
    let output = OutputVariable::new("turn", -0.4, 0.4, terms)
        .unwrap()
        .with_default(Some(0.0))
        .unwrap();
    let base =
        ProductRuleBase::new(product, consequents, output, InferenceSettings::default()).unwrap();
    let names = [
        "blocker_x",
        "blocker_y",
        "blocker_heading",
        "defender_x",
        "defender_y",
        "defender_heading",
    ];
    let sys = base.to_mamdani(&names).unwrap();
    assert_eq!(sys.rules().len(), 5184 - 5184usize.div_ceil(11));
    let text = fll::export("blocker", &sys).unwrap();
    let back = fll::import_mamdani(&text, MamdaniImportOptions::default())
        .unwrap()
        .system;
    assert_eq!(back, sys);
    let mut k = 0u32;
    for i in 0..200 {
        // A deterministic spread of inputs, angles wrapped to (-pi, pi].
        k = k.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        let u = |s: u32| f64::from((k >> s) & 0xff) / 255.0;
        let x = [
            2.0 * u(0) - 1.0,
            2.0 * u(8) - 1.0,
            fuzzy::wrap_angle(2.0 * PI * u(16) + i as f64),
            1.2 * u(24) - 0.6,
            0.3,
            -PI + 0.01 * i as f64,
        ];
        let a = base.evaluate(&x).unwrap().unwrap();
        let b = back.evaluate(&x).unwrap()[0].unwrap();
        assert!((a - b).abs() < 1e-12, "{x:?}: {a} vs {b}");
    }
}
