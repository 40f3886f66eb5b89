//! An independently checked test vector of the paper's body wave (eqs. 1-2, section II-A) with the
//! Table I tail, and the Table I defaults.

use fishbody::{BodyWave, GaitTable, GaitTableConfig, RobotSpec, fit_links, row_phase};

const ROWS: usize = 18;

fn degrees(radians: f64) -> f64 {
    radians.to_degrees()
}

fn reference_rows() -> Vec<Vec<f64>> {
    let spec = RobotSpec::default();
    let wave = BodyWave::new(0.1, 0.6, 0.4, 2.0).unwrap();
    (0..ROWS)
        .map(|i| {
            fit_links(&wave, &spec.link_lengths, row_phase(i, ROWS).unwrap())
                .unwrap()
                .relative_angles
        })
        .collect()
}

#[test]
fn row_zero_matches_reference_within_a_tenth_of_a_degree() {
    let rows = reference_rows();
    let expected = [7.6, 3.4, -19.7];
    for (link, (&angle, &want)) in rows[0].iter().zip(&expected).enumerate() {
        assert!(
            (degrees(angle) - want).abs() < 0.1,
            "joint {link}: {} deg, expected {want} deg",
            degrees(angle)
        );
    }
}

#[test]
fn joint_amplitudes_match_reference_within_a_tenth_of_a_degree() {
    let rows = reference_rows();
    let expected = [8.2, 18.1, 22.7];
    for (link, &want) in expected.iter().enumerate() {
        let amplitude = rows
            .iter()
            .map(|row| degrees(row[link]).abs())
            .fold(0.0, f64::max);
        assert!(
            (amplitude - want).abs() < 0.1,
            "joint {link}: amplitude {amplitude} deg, expected {want} deg"
        );
    }
}

#[test]
fn tail_amplitude_is_36_8_mm() {
    let wave = BodyWave::default();
    let amplitude = wave.amplitude(RobotSpec::default().oscillating_length);
    assert!((amplitude * 1000.0 - 36.8).abs() < 0.05, "{amplitude} m");
}

#[test]
fn default_table_rows_are_the_reference_rows() {
    let table = GaitTable::new(&RobotSpec::default(), &GaitTableConfig::default()).unwrap();
    let rows = reference_rows();
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(table.row_angles(table.straight_turn_level(), i), &row[..]);
    }
}
