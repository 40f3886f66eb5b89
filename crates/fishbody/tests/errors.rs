//! Invalid input gives the right error variant and never panics.

use fishbody::{
    BodyWave, FishbodyError, GaitTable, GaitTableConfig, RobotSpec, fit_links, joint_positions,
};
use proptest::prelude::*;

/// `prop_assert!(matches!(..))` that shows the value on failure.
macro_rules! assert_matches {
    ($value:expr, $pattern:pat $(if $guard:expr)?) => {{
        let value = $value;
        prop_assert!(matches!(value, $pattern $(if $guard)?), "got {:?}", value);
    }};
}

/// A non-finite value.
fn non_finite() -> impl Strategy<Value = f64> {
    prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)]
}

/// A finite value that is zero or negative.
fn non_positive() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), Just(-0.0), -10.0..0.0f64]
}

/// Fields of [`RobotSpec`] that must be positive, with the name its error reports.
const SPEC_FIELDS: [&str; 10] = [
    "body_length",
    "body_width",
    "body_height",
    "mass",
    "oscillating_length",
    "link length",
    "max_frequency",
    "max_speed",
    "min_turning_radius",
    "fin_span",
];

fn spec_with(field: usize, value: f64) -> RobotSpec {
    let mut spec = RobotSpec::default();
    match field {
        0 => spec.body_length = value,
        1 => spec.body_width = value,
        2 => spec.body_height = value,
        3 => spec.mass = value,
        4 => spec.oscillating_length = value,
        5 => spec.link_lengths[1] = value,
        6 => spec.max_frequency = value,
        7 => spec.max_speed = value,
        8 => spec.min_turning_radius = value,
        _ => spec.fin_span = value,
    }
    spec
}

fn config_with_weight(weight: f64) -> GaitTableConfig {
    GaitTableConfig {
        deflection_weights: vec![0.4, weight, 1.0],
        ..GaitTableConfig::default()
    }
}

proptest! {
    #[test]
    fn non_finite_spec_fields_are_reported(field in 0usize..10, value in non_finite()) {
        let spec = spec_with(field, value);
        let expected = SPEC_FIELDS[field];
        assert_matches!(spec.validate(), Err(FishbodyError::NonFinite { what, .. }) if what == expected);
        let table = GaitTable::new(&spec, &GaitTableConfig::default());
        assert_matches!(table, Err(FishbodyError::NonFinite { .. }));
    }

    #[test]
    fn non_positive_spec_fields_are_reported(field in 0usize..10, value in non_positive()) {
        let spec = spec_with(field, value);
        let expected = SPEC_FIELDS[field];
        assert_matches!(spec.validate(), Err(FishbodyError::NonPositive { what, .. }) if what == expected);
    }

    #[test]
    fn links_longer_than_the_tail_are_rejected(extra in 1e-6..0.1f64) {
        let spec = RobotSpec::with_tail(0.178, vec![0.0749, 0.0562, 0.0469 + extra]);
        assert_matches!(spec, Err(FishbodyError::LinksTooLong { .. }));
    }

    #[test]
    fn a_tail_longer_than_the_body_is_rejected(extra in 1e-6..1.0f64) {
        let spec = RobotSpec { oscillating_length: 0.4 + extra, ..RobotSpec::default() };
        assert_matches!(
            spec.validate(),
            Err(FishbodyError::OscillatingPartTooLong { .. })
        );
    }

    #[test]
    fn bad_waves_are_rejected(
        c in -10.0..10.0f64, bad in non_finite(), wavelength in non_positive(),
        frequency in -10.0..-1e-9f64,
    ) {
        assert_matches!(BodyWave::new(bad, c, 0.4, 1.0), Err(FishbodyError::NonFinite { what: "c1", .. }));
        assert_matches!(BodyWave::new(c, bad, 0.4, 1.0), Err(FishbodyError::NonFinite { what: "c2", .. }));
        assert_matches!(BodyWave::new(c, c, bad, 1.0), Err(FishbodyError::NonFinite { what: "wavelength", .. }));
        assert_matches!(BodyWave::new(c, c, 0.4, bad), Err(FishbodyError::NonFinite { what: "frequency", .. }));
        assert_matches!(BodyWave::new(c, c, wavelength, 1.0), Err(FishbodyError::NonPositive { .. }));
        assert_matches!(BodyWave::new(c, c, 0.4, frequency), Err(FishbodyError::OutOfRange { .. }));
        assert_matches!(BodyWave::from_wave_number(c, c, wavelength, 1.0), Err(FishbodyError::NonPositive { .. }));
        assert_matches!(BodyWave::default().with_frequency(frequency), Err(FishbodyError::OutOfRange { .. }));
    }

    #[test]
    fn bad_table_configurations_are_rejected(
        rows in 0usize..2, speed_levels in 0usize..2, half in 0usize..8, weights in 0usize..10,
        weight in prop_oneof![-10.0..-1e-9f64, 1.0 + 1e-9..10.0f64],
        deflection in prop_oneof![-10.0..-1e-9f64, std::f64::consts::FRAC_PI_2 + 1e-9..10.0f64],
    ) {
        let spec = RobotSpec::default();
        let base = GaitTableConfig::default();
        let check = |config: GaitTableConfig| GaitTable::new(&spec, &config).map(|_| ());
        prop_assert_eq!(
            check(GaitTableConfig { rows, ..base.clone() }),
            Err(FishbodyError::TooFewRows { rows })
        );
        prop_assert_eq!(
            check(GaitTableConfig { speed_levels, ..base.clone() }),
            Err(FishbodyError::TooFewSpeedLevels { levels: speed_levels })
        );
        prop_assert_eq!(
            check(GaitTableConfig { turn_levels: 2 * half, ..base.clone() }),
            Err(FishbodyError::InvalidTurnLevels { levels: 2 * half })
        );
        if weights != 3 {
            prop_assert_eq!(
                check(GaitTableConfig { deflection_weights: vec![0.5; weights], ..base.clone() }),
                Err(FishbodyError::WeightCountMismatch { links: 3, weights })
            );
        }
        assert_matches!(
            check(config_with_weight(weight)),
            Err(FishbodyError::OutOfRange { what: "deflection weight", .. })
        );
        assert_matches!(
            check(GaitTableConfig { max_deflection: deflection, ..base.clone() }),
            Err(FishbodyError::OutOfRange { what: "max_deflection", .. })
        );
        assert_matches!(
            check(config_with_weight(f64::NAN)),
            Err(FishbodyError::NonFinite { .. })
        );
    }

    #[test]
    fn fitting_rejects_bad_links_and_phases(length in non_positive(), bad in non_finite()) {
        let wave = BodyWave::default();
        assert_matches!(fit_links(&wave, &[0.05, length], 0.0), Err(FishbodyError::NonPositive { .. }));
        assert_matches!(fit_links(&wave, &[0.05, bad], 0.0), Err(FishbodyError::NonFinite { .. }));
        assert_matches!(fit_links(&wave, &[0.05], bad), Err(FishbodyError::NonFinite { what: "phase", .. }));
    }

    #[test]
    fn an_overflowing_curve_cannot_be_fitted(c2 in 1e305..1e308f64) {
        let wave = BodyWave::new(0.0, c2, 0.4, 1.0).unwrap();
        assert_matches!(
            fit_links(&wave, &[0.05, 0.05], 0.1),
            Err(FishbodyError::LinkNotFitted { .. })
        );
    }

    #[test]
    fn lookups_never_panic_on_any_level_phase_or_buffer(
        turn in 0usize..1000, speed in 0usize..1000, phase in -1e6..1e6f64, len in 0usize..6,
    ) {
        let table = GaitTable::new(&RobotSpec::default(), &GaitTableConfig::default()).unwrap();
        let mut out = vec![0.0; len];
        table.joint_angles_at(turn, phase, &mut out);
        prop_assert!(out.iter().all(|a| a.is_finite()));
        let mut points = vec![[0.0; 2]; len];
        table.joint_positions_at(turn, phase, &mut points);
        joint_positions(table.link_lengths(), &out, &mut points);
        prop_assert!(table.frequency(speed) <= table.spec().max_frequency);
        prop_assert!(table.deflection(turn).abs() <= table.config().max_deflection);
        let checked = table.try_joint_angles_at(turn, phase, &mut out);
        if turn >= table.turn_levels() {
            prop_assert_eq!(checked, Err(FishbodyError::LevelOutOfRange {
                what: "turn level", level: turn, levels: table.turn_levels(),
            }));
        } else if len < 3 {
            prop_assert_eq!(checked, Err(FishbodyError::OutputTooShort { needed: 3, got: len }));
        } else {
            prop_assert_eq!(checked, Ok(()));
        }
    }
}

#[test]
fn a_tail_without_links_is_rejected() {
    assert_eq!(
        RobotSpec::with_tail(0.178, vec![]),
        Err(FishbodyError::NoLinks)
    );
    assert_eq!(
        fit_links(&BodyWave::default(), &[], 0.0),
        Err(FishbodyError::NoLinks)
    );
}

#[test]
fn a_folding_tail_is_rejected() {
    // A very short, very high-amplitude wave bends the links past +/-90 deg; the full 90 deg deflection
    // then asks a joint for more than half a turn.
    let config = GaitTableConfig {
        wave: BodyWave::new(0.3, 1.5, 0.05, 1.0).unwrap(),
        max_deflection: std::f64::consts::FRAC_PI_2,
        deflection_weights: vec![1.0, 1.0, 1.0],
        ..GaitTableConfig::default()
    };
    let result = GaitTable::new(&RobotSpec::default(), &config);
    assert!(
        matches!(result, Err(FishbodyError::TailFolds { .. })),
        "{result:?}"
    );
}

#[test]
fn non_finite_phase_is_reported_by_the_checked_lookup_and_gives_nan_otherwise() {
    let table = GaitTable::new(&RobotSpec::default(), &GaitTableConfig::default()).unwrap();
    let mut out = [0.0; 3];
    for phase in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(matches!(
            table.try_joint_angles_at(7, phase, &mut out),
            Err(FishbodyError::NonFinite { what: "phase", .. })
        ));
        table.joint_angles_at(7, phase, &mut out);
        assert!(out.iter().all(|a| a.is_nan()));
    }
}

#[test]
fn a_period_needs_two_rows() {
    assert!(matches!(
        fishbody::row_phase(0, 0),
        Err(FishbodyError::TooFewRows { rows: 0 })
    ));
    assert!(matches!(
        fishbody::row_phase(0, 1),
        Err(FishbodyError::TooFewRows { rows: 1 })
    ));
    assert_eq!(fishbody::row_phase(3, 6).unwrap(), 0.5);
    let wave = fishbody::BodyWave::new(0.1, 0.2, 0.5, 2.0).unwrap();
    assert!(matches!(
        wave.row_y(0.1, 0, 0),
        Err(FishbodyError::TooFewRows { rows: 0 })
    ));
    let y = wave.row_y(0.1, 1, 4).unwrap();
    assert_eq!(y, wave.y_at_phase(0.1, 0.25));
}

#[test]
fn oversized_gait_tables_are_refused_before_allocating() {
    let spec = RobotSpec::default();
    let base = GaitTableConfig::default();
    for config in [
        GaitTableConfig {
            turn_levels: usize::MAX,
            ..base.clone()
        },
        GaitTableConfig {
            rows: usize::MAX,
            ..base.clone()
        },
        GaitTableConfig {
            rows: 1_000_000_000,
            ..base.clone()
        },
        GaitTableConfig {
            turn_levels: (1 << 40) + 1,
            ..base.clone()
        },
    ] {
        let result = GaitTable::new(&spec, &config);
        assert!(
            matches!(result, Err(FishbodyError::TableTooLarge { links: 3, .. })),
            "{result:?}"
        );
    }
    // Deserialisation checks the size before it multiplies the counts.
    let wave = BodyWave {
        frequency: spec.max_frequency,
        ..base.wave
    };
    let huge = GaitTableConfig {
        rows: 1 << 62,
        turn_levels: 5,
        ..base.clone()
    };
    let std = bincode::config::standard();
    let bytes =
        bincode::serde::encode_to_vec((&spec, &huge, &wave, Vec::<f64>::new()), std).unwrap();
    let decoded = bincode::serde::decode_from_slice::<GaitTable, _>(&bytes, std);
    assert!(decoded.unwrap_err().to_string().contains("joint angles"));
}

#[test]
fn waves_whose_derived_quantities_overflow_are_rejected() {
    assert!(matches!(
        BodyWave::new(0.1, 0.6, 5e-324, 2.0),
        Err(FishbodyError::NonFinite {
            what: "wave number",
            ..
        })
    ));
    assert!(matches!(
        BodyWave::new(0.1, 0.6, 0.4, 1e308),
        Err(FishbodyError::NonFinite {
            what: "angular frequency",
            ..
        })
    ));
    assert!(matches!(
        BodyWave::new(0.1, 0.6, 1e308, 2.0),
        Err(FishbodyError::NonFinite {
            what: "wave speed",
            ..
        })
    ));
    // The table's wave runs at the robot's top frequency, which the spec alone does not bound.
    let fast = RobotSpec {
        max_frequency: 1e308,
        ..RobotSpec::default()
    };
    assert!(matches!(
        GaitTable::new(&fast, &GaitTableConfig::default()),
        Err(FishbodyError::NonFinite {
            what: "angular frequency",
            ..
        })
    ));
}
