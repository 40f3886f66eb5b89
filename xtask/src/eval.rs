//! `cargo xtask eval`: the offence's win rate with each blocker on held-out seeds.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use polo_lab::evaluation::{EvalRow, HELD_OUT_SEED_BASE, PairedComparison, TrialResult, play};
use polo_report::{eval_table, paired_table, write_atomic};
use strategies::blocker::options::OptionsPolicy;
use strategies::blocker::{BlockerKind, Policy, shipped_policy};

use crate::common::{PlayArgs, TaskResult, default_policy_path, workspace_root};

/// Options of `cargo xtask eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// Blockers to evaluate, comma separated (learned and the controls forward and shuffled need a
    /// policy).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "learned,handcoded,forward,shuffled,random,none"
    )]
    pub blockers: Vec<String>,
    /// Policy file of the learned blocker [default: runs/latest/policy.bin].
    #[arg(long)]
    pub policy: Option<PathBuf>,
    /// Also play an options policy (`cargo xtask learn --learner cem-ts` writes one), as the row
    /// `options`, paired with every other row.
    #[arg(long)]
    pub options_policy: Option<PathBuf>,
    /// Held-out trials per blocker (seeds first-seed .. first-seed + trials).
    #[arg(long, default_value_t = 1000)]
    pub trials: u64,
    /// First held-out seed (training seeds are all below 1000000).
    #[arg(long, default_value_t = HELD_OUT_SEED_BASE)]
    pub first_seed: u64,
    /// The game played and the worker threads.
    #[command(flatten)]
    pub play: PlayArgs,
    /// Also write the learned blocker's controller as FLL to this file.
    #[arg(long)]
    pub export_fll: Option<PathBuf>,
    /// Folder for eval.md and eval.csv [default: the policy's run folder, else runs/eval].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs the task.
pub fn run(args: &EvalArgs) -> TaskResult {
    let seeds = seed_range(args)?;
    let game = args.play.game()?;
    let threads = args.play.threads()?;
    let kinds = args
        .blockers
        .iter()
        .map(|b| b.parse::<BlockerKind>())
        .collect::<Result<Vec<_>, _>>()?;
    let policy_path = args.policy.clone().unwrap_or_else(default_policy_path);
    let shipped = args.policy.is_none() && !policy_path.exists();
    let policy = if kinds.iter().any(|k| k.needs_policy()) {
        Some(learned_policy(shipped, &policy_path, &game)?)
    } else {
        None
    };
    if let Some(fll) = &args.export_fll {
        if shipped {
            return Err("--export-fll needs a policy file: pass --policy or train first".into());
        }
        crate::export_fll::export(&policy_path, fll)?;
    }
    let out = args.out.clone().unwrap_or_else(|| {
        match policy_path
            .parent()
            .filter(|_| policy.is_some() && !shipped)
        {
            Some(run) => run.to_path_buf(),
            None => workspace_root().join("runs").join("eval"),
        }
    });
    polo_lab::run_folder::ensure_writable_dir(&out)?;
    println!(
        "evaluating {} blocker(s) on seeds {}..{} ({} trials each, max {} steps, {threads} threads)",
        kinds.len(),
        seeds.start,
        seeds.end,
        args.trials,
        args.play.max_steps
    );
    let options = args
        .options_policy
        .as_deref()
        .map(|path| options_policy(path, &game))
        .transpose()?;
    let mut trials = play_all(&game, &kinds, policy.as_ref(), &seeds, threads)?;
    if let Some(options) = &options {
        let started = Instant::now();
        let results = polo_lab::evaluation::play_brains(&game, seeds.clone(), threads, &|| {
            Ok(options.boxed_brain(&game)?)
        })?;
        print_row(OPTIONS_ROW, &results, started)?;
        trials.push((OPTIONS_ROW.to_owned(), results));
    }
    write_report(args, &out, &trials)
}

/// The evaluated seeds, checked: at least one, all held out, no overflow.
fn seed_range(args: &EvalArgs) -> TaskResult<std::ops::Range<u64>> {
    if args.trials == 0 {
        return Err("--trials must be at least 1".into());
    }
    if args.first_seed < HELD_OUT_SEED_BASE {
        return Err(format!(
            "--first-seed {} would replay training starts: use a seed >= {HELD_OUT_SEED_BASE}",
            args.first_seed
        )
        .into());
    }
    let Some(end_seed) = args.first_seed.checked_add(args.trials) else {
        return Err(format!(
            "--first-seed {} plus --trials {} overflows the seed range (at most {})",
            args.first_seed,
            args.trials,
            u64::MAX
        )
        .into());
    };
    Ok(args.first_seed..end_seed)
}

/// The policy of the learned blocker and the controls: the file, or the shipped one when there is none.
fn learned_policy(
    shipped: bool,
    path: &std::path::Path,
    game: &strategies::game::GameConfig,
) -> TaskResult<Policy> {
    let (policy, source) = if shipped {
        (shipped_policy()?, "the shipped default policy".to_string())
    } else {
        (Policy::load_for(path, game)?, path.display().to_string())
    };
    policy.validate_for(game)?;
    println!("learned blocker: {source} ({})", policy.summary());
    Ok(policy)
}

/// The row name of `--options-policy`.
const OPTIONS_ROW: &str = "options";

/// The options policy at `path`, checked for `game`.
fn options_policy(
    path: &std::path::Path,
    game: &strategies::game::GameConfig,
) -> TaskResult<OptionsPolicy> {
    let policy = OptionsPolicy::load(path)?;
    policy.validate_for(game)?;
    println!("options blocker: {} ({})", path.display(), policy.summary());
    Ok(policy)
}

/// Prints one blocker's row as it comes.
fn print_row(name: &str, results: &[TrialResult], started: Instant) -> TaskResult {
    let row = EvalRow::from_results(name, results)?;
    println!(
        "  {:<9} win rate {:.3} [{:.3}, {:.3}] in {:.1} s",
        name,
        row.win_rate,
        row.ci95.0,
        row.ci95.1,
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Plays every blocker on the same seeds, printing each row as it comes.
fn play_all(
    game: &strategies::game::GameConfig,
    kinds: &[BlockerKind],
    policy: Option<&Policy>,
    seeds: &std::ops::Range<u64>,
    threads: usize,
) -> TaskResult<Vec<(String, Vec<TrialResult>)>> {
    let mut trials = Vec::new();
    for &kind in kinds {
        let started = Instant::now();
        let results = play(game, kind, policy, seeds.clone(), threads)?;
        print_row(kind.name(), &results, started)?;
        trials.push((kind.name().to_owned(), results));
    }
    Ok(trials)
}

/// Prints the table and the paired comparisons and writes both to `eval.md` and `eval.csv` in `out`.
fn write_report(
    args: &EvalArgs,
    out: &std::path::Path,
    trials: &[(String, Vec<TrialResult>)],
) -> TaskResult {
    let rows = trials
        .iter()
        .map(|(name, results)| EvalRow::from_results(name, results))
        .collect::<Result<Vec<_>, _>>()?;
    let table = eval_table(&rows)?;
    println!("\n{}", table.to_text());
    let mut pairs = paired_with(BlockerKind::Learned.name(), trials)?;
    pairs.extend(paired_with(OPTIONS_ROW, trials)?);
    let pair_table = paired_table(&pairs)?;
    if !pairs.is_empty() {
        println!(
            "paired on the same seeds (difference = first - second, McNemar exact):\n{}",
            pair_table.to_text()
        );
    }
    let heading = format!(
        "Offence win rate with each blocker: {} held-out seeds from {}, at most {} steps, noise {:?}.\n\n",
        args.trials, args.first_seed, args.play.max_steps, args.play.noise
    );
    let mut markdown = heading + &table.to_markdown();
    let mut csv = table.to_csv();
    if !pairs.is_empty() {
        markdown +=
            "\nPaired on the same seeds (difference = first - second, exact McNemar p):\n\n";
        markdown += &pair_table.to_markdown();
        csv += "\n";
        csv += &pair_table.to_csv();
    }
    write_atomic(&out.join("eval.md"), markdown.as_bytes())?;
    write_atomic(&out.join("eval.csv"), csv.as_bytes())?;
    println!(
        "wrote {} and {}",
        out.join("eval.md").display(),
        out.join("eval.csv").display()
    );
    Ok(())
}

/// The row `first` paired with every other row (none when `first` was not evaluated); the learned
/// row is not paired with the options row, which is paired with it, so no pair appears twice.
fn paired_with(
    first: &str,
    trials: &[(String, Vec<TrialResult>)],
) -> TaskResult<Vec<PairedComparison>> {
    let Some((_, results)) = trials.iter().find(|(name, _)| name == first) else {
        return Ok(Vec::new());
    };
    let mut pairs = Vec::new();
    for (name, other) in trials.iter().filter(|(name, _)| name != first) {
        if first == BlockerKind::Learned.name() && name == OPTIONS_ROW {
            continue;
        }
        pairs.push(PairedComparison::new(first, results, name, other)?);
    }
    Ok(pairs)
}
