//! `fishbody` on its own: from the travelling body wave of a carangiform fish to the servo angles of
//! the robot's three-link tail and the gait table a simulator replays.
//!
//! 1. The body wave `y(x, t) = (c1 x + c2 x^2) sin(k x - w t)` (the paper's eq. 1) over the 0.178 m tail.
//! 2. Its fit to the rigid links: every joint is put on the curve, at one phase per table row (eq. 2).
//! 3. A few rows of the gait table: speed levels set the tail-beat frequency (and the Lighthill mean
//!    thrust), turn levels add a deflection to every joint.
//!
//! SI units throughout (m, s, Hz, N, kg/m^3); angles printed in degrees, phases in cycles.
//!
//! ```sh
//! cargo run --release --example fish_gait
//! ```

use fishbody::{GaitTable, GaitTableConfig, RobotSpec, fit_links, row_phase};

/// Fresh water (kg/m^3), for the thrust estimate.
const WATER_DENSITY: f64 = 1000.0;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The defaults are the paper's robot (Table I) and its reference wave; see docs/fishbody.md.
    let spec = RobotSpec::default();
    let config = GaitTableConfig::default();
    let table = GaitTable::new(&spec, &config)?;
    // The table's wave beats at the robot's top frequency; lower speed levels only replay it slower.
    let wave = table.wave();
    let tail = spec.oscillating_length;

    println!(
        "robot: {:.3} m long, {:.3} m rigid head, {:.3} m tail of {} links ({} m)",
        spec.body_length,
        spec.head_length(),
        tail,
        spec.link_count(),
        spec.link_lengths
            .iter()
            .map(|l| format!("{l:.4}"))
            .collect::<Vec<_>>()
            .join(" + "),
    );
    println!(
        "body wave: c1 = {}, c2 = {} 1/m, wavelength {} m, f = {} Hz -> k = {:.2} rad/m, w = {:.2} rad/s, \
         crests travel head to tail at {:.2} m/s",
        wave.c1,
        wave.c2,
        wave.wavelength,
        wave.frequency,
        wave.k(),
        wave.omega(),
        wave.wave_speed()
    );

    // The envelope grows along the tail: the head barely moves, the tail tip swings the most.
    println!("\n   x (m)   A(x) (mm)   y at phase 0 / 0.25 / 0.5 (mm)");
    for i in 0..=4 {
        let x = tail * i as f64 / 4.0;
        // `+ 0.0` turns the -0.0 of the first joint into 0.0 for printing.
        let y = |phase| 1000.0 * wave.y_at_phase(x, phase) + 0.0;
        println!(
            "  {x:.4}   {:8.2}    {:+7.2} {:+7.2} {:+7.2}",
            1000.0 * wave.amplitude(x),
            y(0.0),
            y(0.25),
            y(0.5)
        );
    }

    // Rigid links cannot follow a curve; the fit puts every joint on it instead, each at exactly its
    // link's length from the one before, and that fixes the servo angles. The last column checks the
    // lengths: the links stay rigid.
    println!("\n  row  phase   servo angles (deg)        tail tip (mm)      link length error (m)");
    for row in [0, 3, 6, 9, 12, 15] {
        let phase = row_phase(row, config.rows)?;
        let fit = fit_links(wave, &spec.link_lengths, phase)?;
        let angles: Vec<String> = fit
            .relative_angles
            .iter()
            .map(|a| format!("{:+6.1}", a.to_degrees()))
            .collect();
        let length_error = fit
            .joints
            .windows(2)
            .zip(&spec.link_lengths)
            .map(|(pair, l)| ((pair[1][0] - pair[0][0]).hypot(pair[1][1] - pair[0][1]) - l).abs())
            .fold(0.0, f64::max);
        let [x, y] = fit.joints[fit.joints.len() - 1];
        println!(
            "  {row:3}  {phase:.3}   {}      ({:5.1}, {:+5.1})      {length_error:.1e}",
            angles.join(" "),
            1000.0 * x,
            1000.0 * y,
        );
    }
    let straight = table.straight_turn_level();
    let amplitudes: Vec<String> = (0..table.link_count())
        .map(|j| {
            let peak = (0..table.rows())
                .map(|row| table.row_angles(straight, row)[j].abs())
                .fold(0.0, f64::max);
            format!("{:.1}", peak.to_degrees())
        })
        .collect();
    println!(
        "  servo amplitudes over the {} rows: {} deg (front to tail)",
        table.rows(),
        amplitudes.join(" / ")
    );

    // Speed is frequency only: every level replays the same rows, so thrust grows with f^2.
    // A negative thrust means the fish moves faster than this beat can push it (above the zero-thrust
    // speed): the beating tail brakes.
    println!(
        "\n  speed level   frequency   mean thrust at 0 / 0.3 / 0.42 m/s (N)   zero-thrust speed"
    );
    for level in [0, 5, 10, 15] {
        let thrust = |u| table.mean_thrust(level, u, WATER_DENSITY);
        println!(
            "  {level:11}   {:6.3} Hz   {:7.3} {:7.3} {:7.3}                  {:.3} m/s",
            table.frequency(level),
            thrust(0.0),
            thrust(0.3),
            thrust(0.42),
            table.wave_at(level).zero_thrust_speed(tail)
        );
    }

    // Turning holds the tail bent to one side while it beats: every joint gets its share of the
    // deflection on top of the same oscillation (positive = left).
    let weights = table.deflection_weights();
    println!("\n  turn level   deflection   joint offsets (deg)     row 0 angles (deg)");
    for level in [0, 3, straight, 11, table.turn_levels() - 1] {
        let theta = table.deflection(level);
        let offsets: Vec<String> = weights
            .iter()
            .map(|w| format!("{:+5.1}", (w * theta).to_degrees()))
            .collect();
        let row0: Vec<String> = table
            .row_angles(level, 0)
            .iter()
            .map(|a| format!("{:+6.1}", a.to_degrees()))
            .collect();
        let side = match level.cmp(&straight) {
            std::cmp::Ordering::Less => "left",
            std::cmp::Ordering::Equal => "straight",
            std::cmp::Ordering::Greater => "right",
        };
        println!(
            "  {level:10}   {:+6.1} deg   {}   {}   {side}",
            theta.to_degrees(),
            offsets.join(" "),
            row0.join(" ")
        );
    }
    Ok(())
}
