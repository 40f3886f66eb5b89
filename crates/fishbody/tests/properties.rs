//! Property tests of the link fitting and the gait table.

use fishbody::{
    BodyWave, GaitTable, GaitTableConfig, RobotSpec, fit_links, joint_positions, row_phase,
    wrap_phase,
};
use proptest::prelude::*;

/// Body waves from flat to strongly bent, with wavelengths from under one tail length to several.
fn wave() -> impl Strategy<Value = BodyWave> {
    (-0.3..0.3f64, -1.5..1.5f64, 0.15..1.2f64, 0.0..5.0f64)
        .prop_map(|(c1, c2, wavelength, f)| BodyWave::new(c1, c2, wavelength, f).unwrap())
}

/// Body waves a gait table can bend up to 90 deg either way: on the Table I tail their fitted joint
/// angles stay below about 60 deg, so no deflected joint reaches half a turn.
fn table_wave() -> impl Strategy<Value = BodyWave> {
    (-0.2..0.2f64, -1.0..1.0f64, 0.25..1.2f64, 0.0..5.0f64)
        .prop_map(|(c1, c2, wavelength, f)| BodyWave::new(c1, c2, wavelength, f).unwrap())
}

/// One to five links of 1-8 cm.
fn links() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(0.01..0.08f64, 1..=5)
}

/// A gait configuration on the Table I robot with a random wave, resolution and turn settings.
fn config() -> impl Strategy<Value = GaitTableConfig> {
    (
        table_wave(),
        2usize..40,
        (0usize..8).prop_map(|n| 2 * n + 1),
        0.0..std::f64::consts::FRAC_PI_2,
        prop::collection::vec(0.0..1.0f64, 3),
    )
        .prop_map(
            |(wave, rows, turn_levels, max_deflection, deflection_weights)| GaitTableConfig {
                speed_levels: 16,
                turn_levels,
                rows,
                wave,
                max_deflection,
                deflection_weights,
            },
        )
}

proptest! {
    /// The fast path for phases in (0, 2) gives the very bits of the general `x - floor(x)`.
    #[test]
    fn wrapped_phase_is_the_fractional_part(phase in -10.0..10.0f64) {
        let general = phase - phase.floor();
        let expected = if general >= 1.0 { 0.0 } else { general };
        let wrapped = wrap_phase(phase);
        prop_assert_eq!(wrapped.to_bits(), expected.to_bits());
        prop_assert!((0.0..1.0).contains(&wrapped));
    }

    #[test]
    fn fitted_joints_lie_on_the_curve(wave in wave(), links in links(), phase in -3.0..3.0f64) {
        let fit = fit_links(&wave, &links, phase).unwrap();
        prop_assert_eq!(fit.joints.len(), links.len() + 1);
        for joint in &fit.joints {
            prop_assert!((joint[1] - wave.y_at_phase(joint[0], phase)).abs() <= 1e-9);
        }
        for pair in fit.joints.windows(2) {
            prop_assert!(pair[1][0] > pair[0][0], "joints must advance toward the tail");
        }
    }

    #[test]
    fn fitted_links_keep_their_lengths(wave in wave(), links in links(), phase in -3.0..3.0f64) {
        let fit = fit_links(&wave, &links, phase).unwrap();
        for (pair, &length) in fit.joints.windows(2).zip(&links) {
            let distance = (pair[1][0] - pair[0][0]).hypot(pair[1][1] - pair[0][1]);
            prop_assert!((distance - length).abs() <= 1e-9, "{distance} vs {length}");
        }
    }

    #[test]
    fn forward_kinematics_reproduces_the_fitted_joints(
        wave in wave(), links in links(), phase in -3.0..3.0f64,
    ) {
        let fit = fit_links(&wave, &links, phase).unwrap();
        let mut points = vec![[f64::NAN; 2]; links.len() + 1];
        joint_positions(&links, &fit.relative_angles, &mut points);
        for (point, joint) in points.iter().zip(&fit.joints) {
            prop_assert!((point[0] - joint[0]).abs() <= 1e-9 && (point[1] - joint[1]).abs() <= 1e-9);
        }
    }

    #[test]
    fn absolute_angles_accumulate_the_relative_ones(
        wave in wave(), links in links(), phase in -3.0..3.0f64,
    ) {
        let fit = fit_links(&wave, &links, phase).unwrap();
        let mut sum = 0.0;
        for (&relative, &absolute) in fit.relative_angles.iter().zip(&fit.absolute_angles) {
            sum += relative;
            prop_assert!((sum - absolute).abs() <= 1e-12);
            prop_assert!(absolute.abs() < std::f64::consts::FRAC_PI_2);
        }
    }

    #[test]
    fn half_a_period_later_the_tail_is_mirrored(
        wave in wave(), half in 1usize..20,
    ) {
        let rows = 2 * half;
        let config = GaitTableConfig { rows, wave, ..GaitTableConfig::default() };
        let table = GaitTable::new(&RobotSpec::default(), &config).unwrap();
        let straight = table.straight_turn_level();
        for row in 0..half {
            let now = table.row_angles(straight, row);
            let later = table.row_angles(straight, row + half);
            for (a, b) in now.iter().zip(later) {
                prop_assert!((a + b).abs() <= 1e-9, "row {row}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn zero_amplitude_gives_zero_angles(
        wavelength in 0.15..1.2f64, links in links(), phase in -3.0..3.0f64,
    ) {
        let wave = BodyWave::new(0.0, 0.0, wavelength, 1.0).unwrap();
        let fit = fit_links(&wave, &links, phase).unwrap();
        prop_assert!(fit.relative_angles.iter().all(|&a| a == 0.0));
        let mut x = 0.0;
        for (joint, &length) in fit.joints.iter().skip(1).zip(&links) {
            x += length;
            prop_assert!(joint[1] == 0.0 && (joint[0] - x).abs() <= 1e-12);
        }
    }

    #[test]
    fn deflection_only_shifts_the_mean(config in config()) {
        let table = GaitTable::new(&RobotSpec::default(), &config).unwrap();
        let straight = table.straight_turn_level();
        for turn in 0..table.turn_levels() {
            let deflection = table.deflection(turn);
            for row in 0..table.rows() {
                let turned = table.row_angles(turn, row);
                let base = table.row_angles(straight, row);
                for ((t, b), w) in turned.iter().zip(base).zip(&config.deflection_weights) {
                    prop_assert!((t - b - w * deflection).abs() <= 1e-12);
                }
            }
        }
    }

    #[test]
    fn interpolation_at_row_phases_returns_the_rows(config in config(), cycles in -5i32..5) {
        let table = GaitTable::new(&RobotSpec::default(), &config).unwrap();
        let mut angles = [f64::NAN; 3];
        for turn in 0..table.turn_levels() {
            for row in 0..table.rows() {
                let phase = row_phase(row, table.rows()).unwrap() + f64::from(cycles);
                table.joint_angles_at(turn, phase, &mut angles);
                for (a, r) in angles.iter().zip(table.row_angles(turn, row)) {
                    prop_assert!((a - r).abs() <= 1e-9, "turn {turn} row {row}: {a} vs {r}");
                }
            }
        }
    }

    #[test]
    fn interpolated_angles_stay_between_neighbouring_rows(
        config in config(), phase in -10.0..10.0f64, turn in 0usize..15,
    ) {
        let table = GaitTable::new(&RobotSpec::default(), &config).unwrap();
        let turn = turn % table.turn_levels();
        let rows = table.rows();
        let position = phase.rem_euclid(1.0) * rows as f64;
        let row = (position as usize).min(rows - 1);
        let (a, b) = (table.row_angles(turn, row), table.row_angles(turn, (row + 1) % rows));
        let mut angles = [f64::NAN; 3];
        table.joint_angles_at(turn, phase, &mut angles);
        for ((&x, &lo), &hi) in angles.iter().zip(a).zip(b) {
            prop_assert!(x >= lo.min(hi) - 1e-12 && x <= lo.max(hi) + 1e-12);
        }
    }

    #[test]
    fn joint_positions_at_match_forward_kinematics(
        config in config(), phase in -10.0..10.0f64, turn in 0usize..15,
    ) {
        let table = GaitTable::new(&RobotSpec::default(), &config).unwrap();
        let turn = turn % table.turn_levels();
        let mut angles = [0.0; 3];
        table.joint_angles_at(turn, phase, &mut angles);
        let mut expected = [[0.0; 2]; 4];
        joint_positions(table.link_lengths(), &angles, &mut expected);
        let mut points = [[f64::NAN; 2]; 4];
        table.joint_positions_at(turn, phase, &mut points);
        for (p, e) in points.iter().zip(&expected) {
            prop_assert!((p[0] - e[0]).abs() <= 1e-12 && (p[1] - e[1]).abs() <= 1e-12);
        }
    }

    #[test]
    fn numeric_and_closed_form_thrust_agree(
        wave in wave(), tail_x in 0.05..0.3f64, span in 0.02..0.15f64, speed in -1.0..1.0f64,
        samples in 3usize..64,
    ) {
        let closed = wave.mean_thrust(tail_x, span, 1000.0, speed);
        let sampled = wave.mean_thrust_sampled(tail_x, span, 1000.0, speed, samples);
        let scale = fishbody::added_mass_per_length(span, 1000.0)
            * (wave.amplitude(tail_x).powi(2) * (wave.omega().powi(2) + (speed * wave.k()).powi(2))
                + (speed * wave.amplitude_slope(tail_x)).powi(2));
        prop_assert!((closed - sampled).abs() <= 1e-12 * scale.max(1e-12), "{closed} vs {sampled}");
    }
}
