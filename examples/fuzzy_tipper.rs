//! `fuzzy` on its own: the classic tipper (MATLAB's `tipper.fis`, also among fuzzylite's examples).
//!
//! Service and food are rated 0-10; the tip is 0-30 % of the bill. Three rules: poor service or rancid
//! food gives a cheap tip, good service an average one, excellent service or delicious food a generous
//! one. Mamdani inference with min implication, max aggregation and the exact centroid.
//!
//! The same controller is built twice, once in code and once from FuzzyLite Language (FLL) text with
//! `fuzzy::fll::import_mamdani`, and both are evaluated on a grid of ratings: they must give the same tips. The
//! last column is the centroid as fuzzylite computes it (midpoint rule, 200 samples, as the FLL file
//! asks; `CentroidImport::Sampled`) and its difference from the exact one: the sampling error the exact
//! centroid removes.
//!
//! ```sh
//! cargo run --release --example fuzzy_tipper
//! ```

use fuzzy::fll::{CentroidImport, MamdaniImportOptions};
use fuzzy::{
    Aggregation, Atom, Connective, Consequent, Implication, InferenceSettings, LinguisticVariable,
    MamdaniSystem, MembershipFunction, OutputVariable, Rule, SNorm, TNorm, Term,
};

/// The controller in FLL, as fuzzylite writes it. `Centroid 200` is fuzzylite's sample count; imported
/// with `CentroidImport::Exact` it only sets the fallback for non-piecewise-linear output terms.
const TIPPER_FLL: &str = "\
Engine: tipper
InputVariable: service
  enabled: true
  range: 0.000 10.000
  lock-range: false
  term: poor Gaussian 0.000 1.500
  term: good Gaussian 5.000 1.500
  term: excellent Gaussian 10.000 1.500
InputVariable: food
  enabled: true
  range: 0.000 10.000
  lock-range: false
  term: rancid Trapezoid 0.000 0.000 1.000 3.000
  term: delicious Trapezoid 7.000 9.000 10.000 10.000
OutputVariable: tip
  enabled: true
  range: 0.000 30.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 200
  default: nan
  lock-previous: false
  term: cheap Triangle 0.000 5.000 10.000
  term: average Triangle 10.000 15.000 20.000
  term: generous Triangle 20.000 25.000 30.000
RuleBlock: tipping
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if service is poor or food is rancid then tip is cheap
  rule: if service is good then tip is average
  rule: if service is excellent or food is delicious then tip is generous
";

fn tipper_in_code() -> Result<MamdaniSystem, fuzzy::FuzzyError> {
    // Gaussian input terms are fine for an exact centroid: only the output's terms have to be piecewise
    // linear, since the inputs just produce the firing strengths.
    let service = LinguisticVariable::new(
        "service",
        0.0,
        10.0,
        vec![
            Term::new("poor", MembershipFunction::gaussian(0.0, 1.5)?),
            Term::new("good", MembershipFunction::gaussian(5.0, 1.5)?),
            Term::new("excellent", MembershipFunction::gaussian(10.0, 1.5)?),
        ],
    )?;
    let food = LinguisticVariable::new(
        "food",
        0.0,
        10.0,
        vec![
            Term::new("rancid", MembershipFunction::trapezoid(0.0, 0.0, 1.0, 3.0)?),
            Term::new(
                "delicious",
                MembershipFunction::trapezoid(7.0, 9.0, 10.0, 10.0)?,
            ),
        ],
    )?;
    // Tip in % of the bill. With no default, inputs that fire no rule would give `None`; every rating in
    // [0, 10] fires at least the Gaussians, so it never happens here.
    let tip = OutputVariable::new(
        "tip",
        0.0,
        30.0,
        vec![
            Term::new("cheap", MembershipFunction::triangle(0.0, 5.0, 10.0)?),
            Term::new("average", MembershipFunction::triangle(10.0, 15.0, 20.0)?),
            Term::new("generous", MembershipFunction::triangle(20.0, 25.0, 30.0)?),
        ],
    )?
    // The FLL file's resolution, so that the two systems are equal field for field, not only in output.
    .with_fallback_resolution(200)?;
    // Rules name variables and terms by index, in the order given to `MamdaniSystem::new`.
    const SERVICE: usize = 0;
    const FOOD: usize = 1;
    let tip_is = |term| vec![Consequent { output: 0, term }];
    let rules = vec![
        Rule::from_parts(
            vec![Atom::is(SERVICE, 0), Atom::is(FOOD, 0)],
            Connective::Or,
            tip_is(0),
        ),
        Rule::from_parts(vec![Atom::is(SERVICE, 1)], Connective::And, tip_is(1)),
        Rule::from_parts(
            vec![Atom::is(SERVICE, 2), Atom::is(FOOD, 1)],
            Connective::Or,
            tip_is(2),
        ),
    ];
    let settings = InferenceSettings {
        and: TNorm::Min,
        or: SNorm::Max,
        implication: Implication::Min,
        aggregation: Aggregation::Max,
    };
    MamdaniSystem::new(vec![service, food], vec![tip], rules, settings)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let coded = tipper_in_code()?;
    let imported = fuzzy::fll::import_mamdani(TIPPER_FLL, MamdaniImportOptions::default())?.system;
    let sampled = fuzzy::fll::import_mamdani(
        TIPPER_FLL,
        MamdaniImportOptions {
            centroid: CentroidImport::Sampled,
        },
    )?
    .system;
    println!("systems equal field for field: {}", coded == imported);
    println!();
    println!("service  food   tip, code   tip, FLL   |code - FLL|   tip, sampled (200 midpoints)");
    let mut worst = 0.0_f64;
    for service in [0.0, 2.5, 5.0, 7.5, 10.0] {
        for food in [0.0, 5.0, 10.0] {
            let tip = |system: &MamdaniSystem| -> Result<f64, fuzzy::FuzzyError> {
                Ok(system.evaluate(&[service, food])?[0].unwrap_or(f64::NAN))
            };
            let (a, b, s) = (tip(&coded)?, tip(&imported)?, tip(&sampled)?);
            worst = worst.max((a - b).abs());
            println!(
                "{service:7.1}  {food:4.1}   {a:8.4} %  {b:8.4} %   {:12.1e}   {s:8.4} % ({:+.1e})",
                (a - b).abs(),
                s - a
            );
        }
    }
    println!();
    println!("largest difference between code and FLL: {worst:.1e} percentage points");
    Ok(())
}
