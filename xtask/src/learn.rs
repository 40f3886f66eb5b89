//! `cargo xtask learn`: trains one learner of the ladder to a budget and writes its policy and a
//! summary line saying which learner made it.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use polo_lab::ladder::{learner_by_name, paper_q_by_name, policy_search_by_name};
use polo_lab::learner::BlockerLearner;
use polo_lab::option_td::SarsaOptionsLearner;
use polo_report::write_atomic;

use crate::common::{PlayArgs, TaskResult, workspace_root};

/// File name of an options policy written by `learn`.
pub const OPTIONS_POLICY_FILE: &str = "options_policy.bin";

/// File name of the TD options learner written by `learn` (its values and final choice).
pub const SARSA_LEARNER_FILE: &str = "sarsa_options_learner.bin";

/// Options of `cargo xtask learn`.
#[derive(Debug, Args)]
pub struct LearnArgs {
    /// Learner (paper-q, paper-q-faithful, paper-q-selected, sarsa-options, cem-ts, random-ts,
    /// cem-constant, climb-ts, raced-random-ts, climb-constant).
    #[arg(long)]
    pub learner: String,
    /// Budget in trial-equivalents (1800 simulated control steps each; every step counts).
    #[arg(long, default_value_t = 1000.0)]
    pub budget: f64,
    /// Training seed of the run (a replica).
    #[arg(long, default_value_t = 101)]
    pub seed: u64,
    /// The game played and the worker threads.
    #[command(flatten)]
    pub play: PlayArgs,
    /// Output folder [default: runs/LEARNER].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs the task.
pub fn run(args: &LearnArgs) -> TaskResult {
    let game = args.play.game()?;
    let threads = args.play.threads()?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| workspace_root().join("runs").join(&args.learner));
    polo_lab::run_folder::ensure_writable_dir(&out)?;
    let started = Instant::now();
    let (summary, written) =
        if let Some(learner) = policy_search_by_name(&args.learner, args.seed, &game, threads) {
            let mut learner = learner?;
            learner.advance_to(args.budget)?;
            let path = out.join(OPTIONS_POLICY_FILE);
            learner.policy()?.save(&path)?;
            (learner.describe(), path)
        } else if let Some(learner) = paper_q_by_name(&args.learner, args.seed, &game, threads) {
            let mut learner = learner?;
            learner.advance_to(args.budget)?;
            let path = out.join(crate::common::POLICY_FILE);
            match learner.policy()? {
                Some(policy) => policy.save(&path)?,
                None => return Err("the paper-Q learner trained nothing".into()),
            }
            (learner.describe(), path)
        } else if args.learner == "sarsa-options" {
            let mut learner = SarsaOptionsLearner::new(args.seed, &game, threads)?;
            learner.advance_to(args.budget)?;
            let path = out.join(SARSA_LEARNER_FILE);
            learner.save(&path)?;
            (learner.describe(), path)
        } else {
            // A learner without a policy file of its own (the registry knows it): its summary only.
            let mut learner: Box<dyn BlockerLearner> =
                learner_by_name(&args.learner, args.seed, &game, threads)?;
            learner.advance_to(args.budget)?;
            (learner.describe(), out.join("summary.txt"))
        };
    let line = format!(
        "policy made by learner {} (seed {}, budget {} trial-equivalents, {:.1} s on {threads} threads): {summary}\n",
        args.learner,
        args.seed,
        args.budget,
        started.elapsed().as_secs_f64()
    );
    write_atomic(&out.join("summary.txt"), line.as_bytes())?;
    print!("{line}");
    println!(
        "wrote {} and {}",
        written.display(),
        out.join("summary.txt").display()
    );
    Ok(())
}
