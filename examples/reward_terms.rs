//! Where the blocker's reward comes from: the mean of each of the paper's reward terms per trial for
//! the hand-coded interceptor and one of its variants, on the same seeds.
//!
//! ```text
//! cargo run --release --example reward_terms -- [--trials N] [--first-seed S]
//!     [--support-beyond M|never] [--lateral M] [--threads N]
//! ```
//!
//! The default variant pushes the disk while the defender is beyond 0.8 m from it and blocks 0.1 m
//! toward the disk's side: the policy the selection adopts most often. The default seeds are the
//! tuning range's first 1000 (`polo_lab::evaluation::TUNING_SEEDS`).

use clap::Parser;
use polo_lab::evaluation::{RewardBreakdown, TUNING_SEEDS, reward_breakdown};
use strategies::blocker::{InterceptorVariant, VariantBlocker};
use strategies::game::GameConfig;
use strategies::reward::RewardConfig;

/// Reward terms per trial of the interceptor and a variant.
#[derive(Debug, Parser)]
#[command(name = "reward_terms")]
struct Args {
    /// Trials per blocker, one per seed.
    #[arg(long, default_value_t = 1000)]
    trials: u64,
    /// First seed.
    #[arg(long, default_value_t = TUNING_SEEDS.start)]
    first_seed: u64,
    /// The variant pushes while the defender is farther than this from the disk (m), or `never`.
    #[arg(long, default_value = "0.8")]
    support_beyond: String,
    /// The variant's shift of the blocking point toward the disk's side (m).
    #[arg(long, default_value_t = 0.1, allow_hyphen_values = true)]
    lateral: f64,
    /// Worker threads [default: all cores].
    #[arg(long)]
    threads: Option<usize>,
}

fn main() {
    if let Err(err) = run(&Args::parse()) {
        eprintln!("error: {err}");
        std::process::exit(1);
    }
}

fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let support_beyond = match args.support_beyond.as_str() {
        "never" => None,
        value => Some(value.parse::<f64>().map_err(|_| {
            format!("--support-beyond `{value}` is neither a distance (m) nor `never`")
        })?),
    };
    let variant = InterceptorVariant {
        support_beyond,
        lateral: args.lateral,
        ..InterceptorVariant::default()
    };
    let game = GameConfig::default();
    let end = args
        .first_seed
        .checked_add(args.trials)
        .ok_or("--first-seed + --trials overflows")?;
    let seeds = args.first_seed..end;
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let paper = RewardConfig::paper();
    println!(
        "the paper's reward terms per trial, seeds {}..{end}\n",
        args.first_seed
    );
    println!(
        "| blocker | win rate | steps per trial | crossing | forced turn | defender holds | goal | paper total |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let rows = [
        ("interceptor".to_owned(), InterceptorVariant::default()),
        (variant_name(&variant), variant),
    ];
    for (name, v) in rows {
        let row = reward_breakdown(&game, &paper, seeds.clone(), threads, &|| {
            Ok(Box::new(VariantBlocker::new(v, &game)?) as Box<dyn strategies::BlockerBrain>)
        })?;
        print_row(&name, &row);
    }
    Ok(())
}

fn variant_name(v: &InterceptorVariant) -> String {
    let push = v.support_beyond.map_or("never pushes".to_owned(), |r| {
        format!("pushes beyond {r} m")
    });
    format!("{push}, lateral {:+} m", v.lateral)
}

fn print_row(name: &str, row: &RewardBreakdown) {
    let t = &row.mean_terms;
    println!(
        "| {name} | {:.3} | {:.0} | {:+.2} | {:+.2} | {:+.2} | {:+.2} | {:+.2} |",
        row.wins as f64 / row.trials as f64,
        row.mean_steps,
        t.crossed_between,
        t.defender_turned_away,
        t.defender_holds_disk,
        t.goal,
        t.paper_total()
    );
}
