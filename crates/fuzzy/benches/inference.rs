//! Inference benchmarks: (a) a 2-input, 25-rule Mamdani controller, (b) the blocker's shape, 6 inputs ->
//! 5184 rules -> 5 output terms, with the exact and the sampled centroid, (c) the same shape imported from FLL
//! into the fuzzylite-compatible engine.

use std::f64::consts::PI;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use fuzzy::engine::IntegralMode;
use fuzzy::fll::{EngineImportOptions, import_with};
use fuzzy::{
    CircularPartition, Defuzzifier, InferenceSettings, LinguisticVariable, MamdaniSystem,
    OutputVariable, Partition, ProductPartition, ProductRuleBase, Rule, RuspiniPartition, Term,
};

/// Deterministic pseudo-random inputs in [0, 1) (a small LCG; the benches need variety, not quality).
fn unit_samples(n: usize) -> Vec<f64> {
    let mut s: u64 = 0x2545_F491_4F6C_DD1D;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        })
        .collect()
}

fn five_term_output(defuzzifier: Defuzzifier) -> OutputVariable {
    let p = RuspiniPartition::uniform(-1.0, 1.0, 5).unwrap();
    let names = ["NB", "NS", "Z", "PS", "PB"];
    let terms = names
        .iter()
        .zip(p.membership_functions())
        .map(|(n, mf)| Term::new(*n, mf))
        .collect();
    OutputVariable::new("u", -1.0, 1.0, terms)
        .unwrap()
        .with_defuzzifier(defuzzifier)
        .unwrap()
}

/// Classic PD-like table: output term = clamp(i + j - 2) + 2 over 5 x 5 input terms.
fn controller_a() -> MamdaniSystem {
    let p = RuspiniPartition::uniform(-1.0, 1.0, 5).unwrap();
    let names = ["NB", "NS", "Z", "PS", "PB"];
    let e = LinguisticVariable::from_ruspini("error", &p, &names).unwrap();
    let de = LinguisticVariable::from_ruspini("rate", &p, &names).unwrap();
    let mut rules = Vec::new();
    for i in 0..5 {
        for j in 0..5 {
            let t = (i as i64 + j as i64 - 2).clamp(0, 4) as usize;
            rules.push(Rule::new(&[(0, i), (1, j)], t));
        }
    }
    MamdaniSystem::new(
        vec![e, de],
        vec![five_term_output(Defuzzifier::Centroid)],
        rules,
        InferenceSettings::default(),
    )
    .unwrap()
}

fn blocker(defuzzifier: Defuzzifier) -> ProductRuleBase {
    let pos = || Partition::from(RuspiniPartition::uniform(-1.0, 1.0, 3).unwrap());
    let ori = || Partition::from(CircularPartition::new(8).unwrap());
    let product = ProductPartition::new(vec![pos(), pos(), ori(), pos(), pos(), ori()]).unwrap();
    // A fixed, scrambled "learned" table.
    let consequents = (0..product.len())
        .map(|c| Some((c * 7 + c / 13) % 5))
        .collect();
    ProductRuleBase::new(
        product,
        consequents,
        five_term_output(defuzzifier),
        InferenceSettings::default(),
    )
    .unwrap()
}

fn bench_controller_a(c: &mut Criterion) {
    let sys = controller_a();
    let u = unit_samples(512);
    let inputs: Vec<[f64; 2]> = u
        .chunks(2)
        .map(|w| [2.0 * w[0] - 1.0, 2.0 * w[1] - 1.0])
        .collect();
    let mut out = [None];
    let mut k = 0;
    c.bench_function("a_2in_25rules_exact_centroid", |b| {
        b.iter(|| {
            k = (k + 1) % inputs.len();
            sys.evaluate_into(black_box(&inputs[k]), &mut out).unwrap();
            black_box(out[0])
        })
    });
}

fn bench_blocker(c: &mut Criterion) {
    let u = unit_samples(6 * 256);
    let inputs: Vec<[f64; 6]> = u
        .chunks(6)
        .map(|w| {
            [
                2.0 * w[0] - 1.0,
                2.0 * w[1] - 1.0,
                2.0 * PI * w[2] - PI,
                2.0 * w[3] - 1.0,
                2.0 * w[4] - 1.0,
                2.0 * PI * w[5] - PI,
            ]
        })
        .collect();
    let cases = [
        ("b_blocker_5184rules_exact_centroid", Defuzzifier::Centroid),
        (
            "b_blocker_5184rules_sampled_100",
            Defuzzifier::SampledCentroid { resolution: 100 },
        ),
        (
            "b_blocker_5184rules_sampled_1000",
            Defuzzifier::SampledCentroid { resolution: 1000 },
        ),
    ];
    for (name, d) in cases {
        let base = blocker(d);
        let mut k = 0;
        c.bench_function(name, |b| {
            b.iter(|| {
                k = (k + 1) % inputs.len();
                black_box(base.evaluate(black_box(&inputs[k])).unwrap())
            })
        });
    }
}

/// The blocker's shape as FLL text: 3-term position partitions, 8-term circular orientations, one rule
/// per cell with a scrambled consequent (the same table as [`blocker`]).
fn blocker_fll() -> String {
    use std::fmt::Write;
    let mut s = String::from("Engine: blocker\n");
    let names = ["bx", "by", "bh", "dx", "dy", "dh"];
    let w = 2.0 * PI / 8.0;
    for n in names {
        if n.ends_with('h') {
            let _ = writeln!(
                s,
                "InputVariable: {n}\n  enabled: true\n  range: {} {}",
                -PI - w,
                PI + w
            );
            for k in 0..8 {
                let c = -PI + k as f64 * w;
                let _ = writeln!(s, "  term: o{k} Triangle {} {c} {}", c - w, c + w);
            }
        } else {
            let _ = writeln!(s, "InputVariable: {n}\n  enabled: true\n  range: -1 1");
            for (k, t) in ["n", "z", "p"].iter().enumerate() {
                let c = -1.0 + k as f64;
                let _ = writeln!(s, "  term: {t} Triangle {} {c} {}", c - 1.0, c + 1.0);
            }
        }
    }
    s.push_str("OutputVariable: turn\n  enabled: true\n  range: -1 1\n  aggregation: Maximum\n");
    s.push_str("  defuzzifier: Centroid 100\n  default: nan\n");
    for (k, t) in ["nb", "ns", "z", "ps", "pb"].iter().enumerate() {
        let c = -1.0 + 0.5 * k as f64;
        let _ = writeln!(s, "  term: {t} Triangle {} {c} {}", c - 0.5, c + 0.5);
    }
    s.push_str("RuleBlock: table\n  conjunction: Minimum\n  disjunction: Maximum\n  implication: Minimum\n");
    s.push_str("  activation: General\n");
    let pos = ["n", "z", "p"];
    let ori: Vec<String> = (0..8).map(|k| format!("o{k}")).collect();
    let out = ["nb", "ns", "z", "ps", "pb"];
    let mut c = 0;
    for a in pos {
        for b in pos {
            for h in &ori {
                for d in pos {
                    for e in pos {
                        for g in &ori {
                            let t = out[(c * 7 + c / 13) % 5];
                            c += 1;
                            let _ = writeln!(
                                s,
                                "  rule: if bx is {a} and by is {b} and bh is {h} and dx is {d} and dy is {e} and dh is {g} then turn is {t}"
                            );
                        }
                    }
                }
            }
        }
    }
    s
}

fn bench_imported_blocker(c: &mut Criterion) {
    let text = blocker_fll();
    let u = unit_samples(6 * 256);
    let inputs: Vec<[f64; 6]> = u
        .chunks(6)
        .map(|w| {
            [
                2.0 * w[0] - 1.0,
                2.0 * w[1] - 1.0,
                2.0 * PI * w[2] - PI,
                2.0 * w[3] - 1.0,
                2.0 * w[4] - 1.0,
                2.0 * PI * w[5] - PI,
            ]
        })
        .collect();
    for (name, mode) in [
        ("c_fll_blocker_engine_exact", IntegralMode::Exact),
        ("c_fll_blocker_engine_sampled_100", IntegralMode::Sampled),
    ] {
        let engine = import_with(
            &text,
            EngineImportOptions {
                mode,
                ..Default::default()
            },
        )
        .unwrap();
        let mut state = engine.new_state();
        let mut out = [None];
        let mut k = 0;
        c.bench_function(name, |b| {
            b.iter(|| {
                k = (k + 1) % inputs.len();
                engine
                    .process(black_box(&inputs[k]), &mut state, &mut out)
                    .unwrap();
                black_box(out[0])
            })
        });
    }
}

criterion_group!(
    benches,
    bench_controller_a,
    bench_blocker,
    bench_imported_blocker
);
criterion_main!(benches);
