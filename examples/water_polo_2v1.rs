//! One match of water polo, 2 attackers against 1 defender (paper Fig. 2), with a play-by-play and a replay.
//!
//! ```text
//! cargo run --release --example water_polo_2v1 -- [--seed N] [--blocker learned|handcoded|random|none]
//!     [--policy PATH] [--steps N] [--noise calm|default] [--out DIR]
//! ```
//!
//! Without `--blocker`, the learned blocker plays when a policy is given or found at the default path
//! `runs/latest/policy.bin` (written by `cargo xtask train`); otherwise the hand-coded blocker plays.
//! Writes `<out>/match-<seed>-<blocker>.html` (a self-contained animated replay) and `.svg` (trajectories).

use std::path::{Path, PathBuf};

use clap::{Parser, ValueEnum};
use polo_lab::evaluation::HELD_OUT_SEED_BASE;
use polo_lab::run_folder::ensure_writable_dir;
use polo_report::{play_by_play, replay_html, scene_from_recording, trajectory_svg, write_atomic};
use polo_sim::WorldConfig;
use strategies::blocker::{BlockerKind, Policy, RewardMeter, make_brain, shipped_policy};
use strategies::game::{DEFAULT_MAX_STEPS, GameConfig, Outcome, run_trial};

/// Where `cargo xtask train` leaves the most recent policy, relative to the workspace root.
const DEFAULT_POLICY: &str = "runs/latest/policy.bin";
/// Play-by-play lines printed before the rest is only counted.
const MAX_LINES: usize = 40;

/// One match of water polo 2 vs 1.
#[derive(Debug, Parser)]
#[command(name = "water_polo_2v1")]
struct Args {
    /// Start seed (positions of the fish and the disk, water noise). Default: the first held-out seed.
    #[arg(long, default_value_t = HELD_OUT_SEED_BASE)]
    seed: u64,
    /// The blocker [default: learned when a policy is available, else handcoded].
    #[arg(long)]
    blocker: Option<String>,
    /// Policy of the learned blocker [default: runs/latest/policy.bin].
    #[arg(long)]
    policy: Option<PathBuf>,
    /// Control steps (one control period, 0.1 s, each) before the match counts as defended, at most 3000.
    #[arg(long, default_value_t = DEFAULT_MAX_STEPS)]
    steps: u32,
    /// Water disturbances.
    #[arg(long, value_enum, default_value_t = Noise::Default)]
    noise: Noise,
    /// Folder for the replay files.
    #[arg(long, default_value = "replays")]
    out: PathBuf,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Noise {
    /// No currents, no vision noise.
    Calm,
    /// The simulator's default currents and vision noise.
    Default,
}

fn main() {
    if let Err(err) = run(&Args::parse()) {
        eprintln!("error: {err}");
        std::process::exit(1);
    }
}

fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    if args.steps == 0 || args.steps > DEFAULT_MAX_STEPS {
        return Err(format!("--steps must be in 1..={DEFAULT_MAX_STEPS}").into());
    }
    // The replay folder is checked before the match is played, not after.
    ensure_writable_dir(&args.out)?;
    let game = GameConfig {
        world: match args.noise {
            Noise::Calm => WorldConfig::calm(),
            Noise::Default => WorldConfig::default(),
        },
        max_steps: args.steps,
        ..GameConfig::default()
    };
    let (kind, policy) = choose_blocker(args, &game)?;
    let mut brain = make_brain(kind, policy.as_ref())?;
    let period = game.world.physics.control_period;
    let water = match args.noise {
        Noise::Calm => "calm water",
        Noise::Default => "currents and vision noise",
    };
    println!(
        "match: seed {}, {kind} blocker, at most {} steps of {period} s, {water}",
        args.seed, args.steps
    );
    let mut meter = RewardMeter::new(brain.as_mut(), game.reward.clone());
    let report = run_trial(&game, &mut meter, args.seed, true)?;
    let total_reward = meter.total();

    let lines = play_by_play(&report.events);
    for line in lines.iter().take(MAX_LINES) {
        println!(
            "  step {:>4} ({:>6.1} s)  {}",
            line.step,
            f64::from(line.step) * period,
            line.text
        );
    }
    if lines.len() > MAX_LINES {
        println!(
            "  ... and {} more events (see the replay)",
            lines.len() - MAX_LINES
        );
    }
    let result = match report.outcome {
        Outcome::Goal { step } => format!(
            "goal at step {step} ({:.1} s): the offence wins",
            f64::from(step) * period
        ),
        Outcome::Defended => format!("defended: no goal in {} steps", report.steps),
    };
    println!("result: {result}; blocker's total reward {total_reward:+.3}");

    let recording = report
        .recording
        .as_ref()
        .ok_or("the game returned no recording")?;
    let title = format!("fishpolo 2 vs 1, seed {}, {kind} blocker", args.seed);
    let scene = scene_from_recording(recording, &title, &result)?;
    let stem = args.out.join(format!("match-{}-{kind}", args.seed));
    let html = stem.with_extension("html");
    let svg = stem.with_extension("svg");
    write_atomic(&html, replay_html(&scene)?.as_bytes())?;
    write_atomic(&svg, trajectory_svg(&scene)?.as_bytes())?;
    println!(
        "replay: {}\ntrajectories: {}",
        html.display(),
        svg.display()
    );
    Ok(())
}

/// The blocker to play and its policy, telling the user which one plays when it was not asked for.
fn choose_blocker(
    args: &Args,
    game: &GameConfig,
) -> Result<(BlockerKind, Option<Policy>), Box<dyn std::error::Error>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap_or_else(|| Path::new("."));
    let default_policy = root.join(DEFAULT_POLICY);
    let policy_path = args.policy.clone().unwrap_or(default_policy);
    let requested = args
        .blocker
        .as_deref()
        .map(str::parse::<BlockerKind>)
        .transpose()?;
    let load = |path: &Path| -> Result<Policy, Box<dyn std::error::Error>> {
        let policy =
            Policy::load_for(path, game).map_err(|e| format!("cannot load the policy: {e}"))?;
        println!("policy made by: {}", policy.made_by());
        println!(
            "learned blocker: policy {} ({})",
            path.display(),
            policy.summary()
        );
        Ok(policy)
    };
    match requested {
        Some(BlockerKind::Learned) => Ok((BlockerKind::Learned, Some(load(&policy_path)?))),
        Some(kind) => {
            println!("policy made by: no learner (the {kind} blocker is hand-written)");
            Ok((kind, None))
        }
        None if args.policy.is_some() || policy_path.exists() => {
            Ok((BlockerKind::Learned, Some(load(&policy_path)?)))
        }
        None => {
            let policy = shipped_policy()?;
            policy.validate_for(game)?;
            println!("policy made by: {}", policy.made_by());
            println!(
                "learned blocker: the shipped default policy ({}; no trained run at {DEFAULT_POLICY})",
                policy.summary()
            );
            Ok((BlockerKind::Learned, Some(policy)))
        }
    }
}
