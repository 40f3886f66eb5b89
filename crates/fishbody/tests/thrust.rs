//! Wave direction and the Lighthill thrust estimate.

use fishbody::{BodyWave, GaitTable, GaitTableConfig, RobotSpec, added_mass_per_length};

const WATER: f64 = 1000.0;

fn table() -> GaitTable {
    GaitTable::new(&RobotSpec::default(), &GaitTableConfig::default()).unwrap()
}

#[test]
fn crests_travel_from_head_to_tail_at_the_wave_speed() {
    let wave = BodyWave::default();
    let carrier = |x: f64, t: f64| wave.y(x, t) / wave.amplitude(x);
    let dt = 0.01;
    for i in 1..20 {
        let x = 0.01 * f64::from(i);
        for j in 0..10 {
            let t = 0.05 * f64::from(j);
            let moved = carrier(x + wave.wave_speed() * dt, t + dt);
            assert!((moved - carrier(x, t)).abs() < 1e-12, "x {x} t {t}");
        }
    }
}

#[test]
fn derivatives_match_finite_differences() {
    let wave = BodyWave::default();
    let h = 1e-6;
    for i in 0..20 {
        let x = 0.009 * f64::from(i);
        let t = 0.037 * f64::from(i);
        let dt = (wave.y(x, t + h) - wave.y(x, t - h)) / (2.0 * h);
        let dx = (wave.y(x + h, t) - wave.y(x - h, t)) / (2.0 * h);
        assert!((dt - wave.dy_dt(x, t)).abs() < 1e-7, "dy/dt at x {x} t {t}");
        assert!((dx - wave.dy_dx(x, t)).abs() < 1e-7, "dy/dx at x {x} t {t}");
    }
}

#[test]
fn thrust_is_positive_at_rest_for_every_moving_gait_and_zero_for_a_still_tail() {
    let table = table();
    assert_eq!(table.mean_thrust(0, 0.0, WATER), 0.0);
    for level in 1..table.speed_levels() {
        assert!(table.mean_thrust(level, 0.0, WATER) > 0.0, "level {level}");
        assert!(
            table.mean_thrust(level, 0.0, WATER) > table.mean_thrust(level - 1, 0.0, WATER),
            "thrust at rest must grow with the speed level ({level})"
        );
    }
}

#[test]
fn thrust_falls_as_the_forward_speed_grows() {
    let table = table();
    let top = table.speed_levels() - 1;
    let mut previous = table.mean_thrust(top, 0.0, WATER);
    for i in 1..=100 {
        let thrust = table.mean_thrust(top, 0.01 * f64::from(i), WATER);
        assert!(thrust < previous, "U = {}", 0.01 * f64::from(i));
        previous = thrust;
    }
}

#[test]
fn thrust_crosses_zero_near_and_below_the_wave_speed() {
    let wave = *table().wave();
    let tail = RobotSpec::default().oscillating_length;
    let span = RobotSpec::default().fin_span;
    let thrust = |u: f64| wave.mean_thrust(tail, span, WATER, u);
    let (mut low, mut high) = (0.0, 2.0 * wave.wave_speed());
    assert!(thrust(low) > 0.0 && thrust(high) < 0.0);
    for _ in 0..100 {
        let mid = 0.5 * (low + high);
        if thrust(mid) > 0.0 {
            low = mid;
        } else {
            high = mid;
        }
    }
    let crossing = 0.5 * (low + high);
    assert!((crossing - wave.zero_thrust_speed(tail)).abs() < 1e-9);
    let c = wave.wave_speed();
    // The growing envelope (A' != 0) steepens the tail and moves the zero a little below w / k.
    assert!(
        crossing < c && crossing > 0.85 * c,
        "{crossing} vs wave speed {c}"
    );
}

#[test]
fn thrust_matches_the_reference_example() {
    // Lighthill's elongated-body thrust, textbook example: s = 0.08 m, A_L = 0.04 m, f = 2 Hz, lambda = 0.4 m, U = 0.4 m/s, T ~ 0.24 N
    // (the example leaves out the envelope slope). A pure linear envelope c1 x with c1 L = 0.04 m and
    // L = 1 m has A' = 0.04, a small correction.
    let wave = BodyWave::new(0.04, 0.0, 0.4, 2.0).unwrap();
    let thrust = wave.mean_thrust(1.0, 0.08, WATER, 0.4);
    assert!((thrust - 0.24).abs() < 0.005, "{thrust} N");
}

#[test]
fn the_head_to_tail_wave_works_on_the_water_below_its_wave_speed() {
    let wave = BodyWave::default();
    let tail = 0.178;
    let span = 0.08;
    let m = added_mass_per_length(span, WATER);
    let a = wave.amplitude(tail);
    for i in 1..20 {
        let u = wave.wave_speed() * f64::from(i) / 20.0;
        let power = wave.mean_power(tail, span, WATER, u, 16);
        let closed = 0.5 * m * u * a * a * wave.omega() * (wave.omega() - u * wave.k());
        assert!(power > 0.0, "U = {u}");
        assert!((power - closed).abs() < 1e-12, "{power} vs {closed}");
        // Useful power T U never exceeds the power spent.
        assert!(wave.mean_thrust(tail, span, WATER, u) * u < power);
    }
}

#[test]
fn tail_period_samples_span_one_period() {
    let wave = BodyWave::default();
    let samples = wave.tail_period(0.178, 36);
    assert_eq!(samples.len(), 36);
    let peak = samples
        .iter()
        .map(|s| s.displacement.abs())
        .fold(0.0, f64::max);
    assert!((peak - wave.amplitude(0.178)).abs() < 1e-3 * wave.amplitude(0.178));
    let last = samples.last().unwrap();
    assert!((last.time - 35.0 / 36.0 / wave.frequency).abs() < 1e-12);
    let peak_velocity = samples.iter().map(|s| s.velocity.abs()).fold(0.0, f64::max);
    assert!((peak_velocity - wave.omega() * wave.amplitude(0.178)).abs() < 1e-2 * peak_velocity);
}

#[test]
fn table_tail_period_is_the_wave_at_the_tail_tip() {
    let table = table();
    let samples = table.tail_period(8, 24);
    let wave = table.wave().with_frequency(table.frequency(8)).unwrap();
    assert_eq!(samples, wave.tail_period(0.178, 24));
    assert!(samples.iter().all(|s| s.time < 1.0 / table.frequency(8)));
}
