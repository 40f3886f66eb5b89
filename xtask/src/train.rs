//! `cargo xtask train`: train blocker replicas in parallel with a progress bar, checkpoints (periodic
//! and on a stop signal) and resume, then write the run folder. The run folder's layout, the
//! manifest checks and the replica engine are `strategies`' (`run_folder`, `replicas`).

use std::collections::VecDeque;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use polo_lab::LabError;
use polo_lab::TrendLine;
use polo_lab::replicas::{ReplicaOptions, run_replicas};
use polo_lab::run_folder::{RunFolder, RunManifest, check_seeds};
use polo_lab::schedules::{LearnerOverrides, ScheduleRange};
use polo_lab::selection::PolicySearch;
use polo_lab::training::{Preset, TrainConfig, Trainer, TrialSummary, Variant};
use polo_report::{TrialPoint, write_learning_curves};
use rl::Traces;
use strategies::blocker::{ActionReference, BlockerFrame, Credit, RuleBuilding};
use strategies::reward::RewardConfig;

use crate::common::{
    LATEST, Noise, RUNS_DIR, TaskResult, game_config, thread_count, workspace_root,
};

/// Trials in the live statistics window of the progress bar.
const WINDOW: usize = 100;
/// Test-only: after this many checkpoint files the process exits with [`TEST_STOP_EXIT`], as if it
/// had been killed between two checkpoint writes.
pub const TEST_STOP_AFTER_CHECKPOINTS: &str = "FISHPOLO_TEST_STOP_AFTER_CHECKPOINTS";
/// Exit code of a process stopped by [`TEST_STOP_AFTER_CHECKPOINTS`].
pub const TEST_STOP_EXIT: i32 = 75;

/// Options of `cargo xtask train`.
#[derive(Debug, Args)]
pub struct TrainArgs {
    /// Named configuration the other options start from: default (the project's, chosen on the tuning
    /// seeds), faithful (the paper as written) or blocking-point (the paper's learner with the
    /// blocking-point actions).
    #[arg(long, default_value = "default")]
    pub preset: Preset,
    /// Trials per replica (the paper's figures show 1000).
    #[arg(long, default_value_t = 1000)]
    pub trials: usize,
    /// Control steps per trial before it counts as defended (at most 3000, the paper's limit).
    #[arg(long, default_value_t = 3000)]
    pub max_steps: u32,
    /// Seeds of the replicas, comma separated; one replica per seed, trained in parallel.
    #[arg(long, value_delimiter = ',', default_value = "1")]
    pub seeds: Vec<u64>,
    /// Learning algorithm: the paper's crisp Q-learning or fuzzy Q-learning (fuzzy drops the preset's
    /// eligibility traces, which need crisp Q-learning).
    #[arg(long, value_enum, default_value_t = VariantArg::Paper)]
    pub variant: VariantArg,
    /// How a held decision is credited: `decision` (one MDP step, gamma per decision) or `smdp`
    /// (gamma per control step, bootstrap gamma^k) [default: the preset's].
    #[arg(long)]
    pub credit: Option<Credit>,
    /// Decisions per return (n-step Q-learning) [default: 1].
    #[arg(long, default_value_t = 1)]
    pub n_step: usize,
    /// Watkins's Q(lambda) trace decay in [0, 1] (0 = no traces) [default: the preset's].
    #[arg(long)]
    pub lambda: Option<f64>,
    /// Rule building: `greedy` (the paper's) or `conservative:MIN_VISITS:MARGIN` [default: the
    /// preset's].
    #[arg(long)]
    pub rules: Option<RuleBuilding>,
    /// What an exploiting decision plays while learning: `greedy`, the table's greedy action (the
    /// paper's), or `rules`, the action rule building would give the state [default: the preset's].
    #[arg(long, value_enum)]
    pub act_through: Option<ActThroughArg>,
    /// The policy selection at the end of training: `on` plays the interceptor, the learned rules and
    /// FORWARD or the rules with each support distance and lateral shift on shared training scenarios
    /// and adopts the best one that beats the interceptor by a standard error; `off` keeps the learned
    /// rules, never pushing [default: the preset's; on for `default`].
    #[arg(long, value_enum)]
    pub selection: Option<SelectionArg>,
    /// Scenarios every policy of the selection plays [default: 400].
    #[arg(long)]
    pub selection_scenarios: Option<usize>,
    /// Support distances (m) the selection tries, comma-separated [default: 0.8,0.6].
    #[arg(long, value_delimiter = ',')]
    pub selection_radii: Option<Vec<f64>>,
    /// Lateral shifts (m) of the blocking point toward the disk's side the selection tries with each
    /// support distance, comma-separated (0 = the interceptor's point) [default: 0.1].
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub selection_laterals: Option<Vec<f64>>,
    /// Fraction of the trials after which a first selection runs; the rest of training then plays
    /// its adopted support distance and lateral shift. `off`: only the end-of-training selection
    /// [default: the preset's].
    #[arg(long)]
    pub selection_midway: Option<MidwayArg>,
    /// `on`: the learned rules with a support distance are adopted only if they also beat FORWARD
    /// with the same distance and shift by a standard error; `off`: every candidate is compared
    /// with the interceptor only [default: on].
    #[arg(long, value_enum)]
    pub selection_nested: Option<NestedArg>,
    /// Fresh scenarios of the selection's second look: the first look's finalist, the candidates it
    /// refines and the interceptor play them, and the choice is made again on all scenarios (0: no
    /// second look) [default: 400].
    #[arg(long)]
    pub selection_confirm: Option<usize>,
    /// Most fresh scenarios of the second look: while it adopts nothing and a finalist still gains,
    /// it plays another --selection-confirm of them, up to this many (at most one round when it is
    /// lower) [default: 1600].
    #[arg(long)]
    pub selection_confirm_max: Option<usize>,
    /// Learning rate schedule START:END (END <= START <= 1), exponential decay over the run
    /// [default: by visit count, 1/(1+n)^0.7 with floor 0.02].
    #[arg(long)]
    pub alpha: Option<ScheduleRange>,
    /// Discount schedule START:END (each at most 1), linear ramp over the first half of the run
    /// [default: 0.3:0.6].
    #[arg(long)]
    pub gamma: Option<ScheduleRange>,
    /// Boltzmann temperature START:END (END <= START), exponential decay over 80% of the run
    /// [default: the preset's; 4:0.005 for `default`, 0.5:0.005 for the others].
    #[arg(long)]
    pub temperature: Option<ScheduleRange>,
    /// Extra initial Q of FORWARD in every state (reward units; 0 = off): start from the reference
    /// behaviour and let learning depart from it.
    #[arg(long, default_value_t = 0.0)]
    pub forward_prior: f64,
    /// Reward: the preset's, the paper's four terms only, or the goal term only [default: the
    /// preset's].
    #[arg(long, value_enum)]
    pub reward: Option<RewardArg>,
    /// Frame of the blocker's state inputs: the paper's disk frame, or the defender's frame.
    #[arg(long, value_enum, default_value_t = FrameArg::Disk)]
    pub blocker_frame: FrameArg,
    /// What the five heading actions turn from: the defender's blocking point or the blocker's own
    /// heading (the paper's literal reading) [default: the preset's].
    #[arg(long, value_enum)]
    pub action_reference: Option<ReferenceArg>,
    /// Water disturbances.
    #[arg(long, value_enum, default_value_t = Noise::Default)]
    pub noise: Noise,
    /// Worker threads, at least 1 [default: all cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// Trials between two checkpoints of a replica (0 = only on a stop signal): a run killed outright
    /// loses at most this many trials per replica.
    #[arg(long, default_value_t = 100)]
    pub checkpoint_every: usize,
    /// Run folder [default: runs/{variant}-s{seeds}-t{trials}].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace the files of another run found in the run folder (without it such a folder is refused).
    #[arg(long, conflicts_with = "resume")]
    pub overwrite: bool,
    /// Continue the interrupted run in this folder from its checkpoints (other options are ignored
    /// except --threads and --checkpoint-every).
    #[arg(long)]
    pub resume: Option<PathBuf>,
}

/// `--variant` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum VariantArg {
    /// Crisp Q-learning on the winning fuzzy state (the paper).
    Paper,
    /// Fuzzy Q-learning over all firing states (Glorennec and Jouffe).
    Fuzzy,
}

impl From<VariantArg> for Variant {
    fn from(v: VariantArg) -> Self {
        match v {
            VariantArg::Paper => Variant::Paper,
            VariantArg::Fuzzy => Variant::FuzzyQ,
        }
    }
}

/// `--reward` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RewardArg {
    /// The default reward: the paper's terms, debounced crossings, approach shaping, disk penalty.
    Default,
    /// The paper's four terms only.
    Paper,
    /// The goal term only.
    Goal,
}

/// `--act-through` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ActThroughArg {
    /// The table's greedy action (the paper's).
    Greedy,
    /// The action of the rules the run builds.
    Rules,
}

/// `--selection-midway` values: a fraction of the trials, or `off`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MidwayArg(pub Option<f64>);

impl std::str::FromStr for MidwayArg {
    type Err = String;

    /// `off`, or a number (the search checks that it lies in (0, 1)).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s.trim().eq_ignore_ascii_case("off") {
            return Ok(Self(None));
        }
        s.trim()
            .parse::<f64>()
            .map(|f| Self(Some(f)))
            .map_err(|_| format!("`{s}` is neither a fraction of the trials nor `off`"))
    }
}

/// `--selection` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SelectionArg {
    /// Run the policy selection (the default preset's choice).
    On,
    /// Keep the learned rules, never pushing.
    Off,
}

/// `--selection-nested` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum NestedArg {
    /// Learned rules with a support mode must also beat FORWARD with it (the default).
    On,
    /// Every candidate is compared with the interceptor only.
    Off,
}

/// `--blocker-frame` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FrameArg {
    /// The paper's disk frame (Fig. 5).
    Disk,
    /// Origin at the defender, +x along its heading.
    Defender,
}

/// `--action-reference` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ReferenceArg {
    /// Offsets from the bearing of the defender's blocking point.
    BlockingPoint,
    /// Offsets from the blocker's own heading.
    OwnHeading,
}

/// The training configuration of the options (the seed is set per replica by the manifest). Every
/// value is checked here, before the run folder is touched.
fn train_config(args: &TrainArgs) -> TaskResult<TrainConfig> {
    if args.trials < 2 {
        return Err("--trials must be at least 2 (a trend line needs two trials)".into());
    }
    check_seeds(&args.seeds).map_err(|e| format!("--seeds: {e}"))?;
    let game = game_config(args.noise, args.max_steps)?;
    let mut cfg = TrainConfig::preset(args.preset, game, args.trials, args.seeds[0]);
    cfg.variant = args.variant.into();
    if cfg.variant == Variant::FuzzyQ {
        cfg.learner.traces = Traces::None;
    }
    let overrides = LearnerOverrides {
        alpha: args.alpha,
        gamma: args.gamma,
        temperature: args.temperature,
        forward_prior: args.forward_prior,
    };
    cfg.learner.apply_overrides(args.trials, &overrides)?;
    if let Some(credit) = args.credit {
        cfg.learner.credit = credit;
    }
    cfg.learner.n_step = args.n_step;
    if let Some(lambda) = args.lambda {
        cfg.learner.traces = if lambda == 0.0 {
            Traces::None
        } else {
            Traces::Watkins { lambda }
        };
    }
    if let Some(rules) = args.rules {
        cfg.learner.rules = rules;
    }
    if let Some(act) = args.act_through {
        cfg.learner.act_through_rules = act == ActThroughArg::Rules;
    }
    match args.selection {
        Some(SelectionArg::Off) => cfg.search = None,
        Some(SelectionArg::On) => {
            cfg.search.get_or_insert_with(PolicySearch::default);
        }
        None => {}
    }
    if let Some(search) = &mut cfg.search {
        if let Some(scenarios) = args.selection_scenarios {
            search.scenarios = scenarios;
        }
        if let Some(radii) = &args.selection_radii {
            search.radii.clone_from(radii);
        }
        if let Some(laterals) = &args.selection_laterals {
            search.laterals.clone_from(laterals);
        }
        if let Some(MidwayArg(midway)) = args.selection_midway {
            search.midway = midway;
        }
        if let Some(nested) = args.selection_nested {
            search.nested = nested == NestedArg::On;
        }
        if let Some(confirm) = args.selection_confirm {
            search.confirm = confirm;
        }
        if let Some(most) = args.selection_confirm_max {
            search.confirm_max = most;
        }
    } else if args.selection_scenarios.is_some()
        || args.selection_radii.is_some()
        || args.selection_laterals.is_some()
        || args.selection_midway.is_some()
        || args.selection_nested.is_some()
        || args.selection_confirm.is_some()
        || args.selection_confirm_max.is_some()
    {
        return Err(
            "--selection-scenarios, --selection-radii, --selection-laterals, --selection-midway, \
                    --selection-nested, --selection-confirm and --selection-confirm-max set the policy \
                    selection, which is off \
                    (--selection on turns it on)"
                .into(),
        );
    }
    if let Some(reward) = args.reward {
        cfg.game.reward = match reward {
            RewardArg::Default => RewardConfig::default(),
            RewardArg::Paper => RewardConfig::paper(),
            RewardArg::Goal => RewardConfig::goal_only(),
        };
    }
    cfg.state.frame = match args.blocker_frame {
        FrameArg::Disk => BlockerFrame::Disk,
        FrameArg::Defender => BlockerFrame::Defender,
    };
    if let Some(reference) = args.action_reference {
        cfg.heading.reference = match reference {
            ReferenceArg::BlockingPoint => ActionReference::BlockingPoint,
            ReferenceArg::OwnHeading => ActionReference::OwnHeading,
        };
    }
    cfg.validate()?;
    Ok(cfg)
}

/// Rolling statistics shown on the progress bar.
#[derive(Default)]
struct Live {
    recent: VecDeque<(bool, f64)>,
}

impl Live {
    fn push(&mut self, summary: &TrialSummary) -> String {
        if self.recent.len() == WINDOW {
            self.recent.pop_front();
        }
        self.recent
            .push_back((summary.outcome.is_goal(), summary.total_reward));
        let n = self.recent.len() as f64;
        let wins = self.recent.iter().filter(|(g, _)| *g).count() as f64;
        let reward: f64 = self.recent.iter().map(|(_, r)| r).sum();
        format!(
            "last {}: win {:.0}%, mean reward {:+.2}",
            self.recent.len(),
            100.0 * wins / n,
            reward / n
        )
    }
}

/// Runs the task.
pub fn run(args: &TrainArgs) -> TaskResult {
    let threads = thread_count(args.threads)?;
    let (mut folder, mut trainers) = match &args.resume {
        Some(dir) => resume(dir)?,
        None => fresh_run(args)?,
    };
    let manifest = folder.manifest().clone();
    // Replicas take one thread each; threads left over go to each replica's policy selection.
    let total: u64 = trainers.iter().map(|t| t.config().trials as u64).sum();
    let done: u64 = trainers.iter().map(|t| t.history().len() as u64).sum();
    println!(
        "training {} replica(s) x {} trials ({}, max {} steps) on {threads} thread(s) -> {}",
        trainers.len(),
        manifest.config.trials,
        manifest.config.variant.name(),
        manifest.config.game.max_steps,
        folder.dir().display()
    );

    let stop = crate::common::interrupted();
    let bar = ProgressBar::new(total).with_position(done);
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:30}] {pos}/{len} trials ({eta}) {msg}",
        )?
        .progress_chars("=> "),
    );
    let live = Mutex::new(Live::default());
    let started = Instant::now();
    // Without a terminal the bar is hidden: print a line every tenth of the run instead.
    let plain = !std::io::stderr().is_terminal();
    let tenth = (total / 10).max(1);
    let on_trial = |_: usize, summary: &TrialSummary| {
        let message = live.lock().map(|mut l| l.push(summary)).unwrap_or_default();
        bar.inc(1);
        if plain && bar.position().is_multiple_of(tenth) {
            eprintln!("{}/{total} trials, {message}", bar.position());
        }
        bar.set_message(message);
    };
    let writer = CheckpointWriter::new(&folder)?;
    let save = |trainer: &Trainer| writer.save(trainer);
    let options = ReplicaOptions {
        threads,
        stop,
        checkpoint_every: args.checkpoint_every,
    };
    let result = run_replicas(&mut trainers, &options, &on_trial, &save);
    bar.finish();
    let elapsed = started.elapsed();
    result?;

    if trainers.iter().any(|t| !t.finished()) {
        for trainer in &trainers {
            writer.save(trainer)?;
        }
        println!(
            "stopped after {:.1} s: checkpoints saved; continue with\n  cargo xtask train --resume {}",
            elapsed.as_secs_f64(),
            folder.dir().display()
        );
        return Ok(());
    }
    println!("trained in {:.1} s", elapsed.as_secs_f64());
    write_outputs(&mut folder, &trainers)?;
    point_latest_at(folder.dir())?;
    Ok(())
}

/// Writes checkpoints into the run folder; honours [`TEST_STOP_AFTER_CHECKPOINTS`].
struct CheckpointWriter<'a> {
    folder: &'a RunFolder,
    written: AtomicUsize,
    stop_after: Option<usize>,
}

impl<'a> CheckpointWriter<'a> {
    fn new(folder: &'a RunFolder) -> TaskResult<Self> {
        let stop_after = match std::env::var(TEST_STOP_AFTER_CHECKPOINTS) {
            Ok(n) => Some(
                n.parse()
                    .map_err(|e| format!("{TEST_STOP_AFTER_CHECKPOINTS}={n}: {e}"))?,
            ),
            Err(_) => None,
        };
        Ok(Self {
            folder,
            written: AtomicUsize::new(0),
            stop_after,
        })
    }

    fn save(&self, trainer: &Trainer) -> Result<(), LabError> {
        let path = self.folder.save_checkpoint(trainer)?;
        let written = self.written.fetch_add(1, Ordering::SeqCst) + 1;
        if self.stop_after.is_some_and(|n| written >= n) {
            eprintln!(
                "{TEST_STOP_AFTER_CHECKPOINTS}: stopping after {written} checkpoint file(s), the last {}",
                path.display()
            );
            std::process::exit(TEST_STOP_EXIT);
        }
        Ok(())
    }
}

fn resume(dir: &Path) -> TaskResult<(RunFolder, Vec<Trainer>)> {
    let (folder, trainers) = RunFolder::resume(dir)?;
    let done: usize = trainers.iter().map(|t| t.history().len()).sum();
    println!(
        "resuming {} replica(s) (seeds {:?}) from {done} finished trials",
        trainers.len(),
        folder.manifest().seeds
    );
    Ok((folder, trainers))
}

fn fresh_run(args: &TrainArgs) -> TaskResult<(RunFolder, Vec<Trainer>)> {
    let cfg = train_config(args)?;
    let mut seeds = args.seeds.clone();
    seeds.sort_unstable();
    let dir = args.out.clone().unwrap_or_else(|| {
        let seeds: Vec<String> = seeds.iter().map(u64::to_string).collect();
        workspace_root().join(RUNS_DIR).join(format!(
            "{}-s{}-t{}",
            cfg.variant.name(),
            seeds.join("_"),
            cfg.trials
        ))
    });
    let manifest = RunManifest::new(&cfg, &seeds)?;
    let trainers = manifest.trainers()?;
    let folder = RunFolder::create(&dir, manifest, args.overwrite)?;
    Ok((folder, trainers))
}

fn write_outputs(folder: &mut RunFolder, trainers: &[Trainer]) -> TaskResult {
    for trainer in trainers {
        let seed = trainer.config().seed;
        let pts = polo_report::trial_points(trainer.history());
        let max_steps = trainer.config().game.max_steps;
        for dir in folder.output_dirs(seed)? {
            write_learning_curves(&dir, &pts, max_steps)?;
        }
        print_summary(seed, &pts, max_steps, trainer.policy()?.rules());
        if let Some(midway) = trainer.midway_selection() {
            println!("seed {seed}: midway {midway}");
        }
        if let Some(selection) = trainer.selection() {
            println!("seed {seed}: {selection}");
        }
    }
    folder.finish(trainers)?;
    println!("wrote {}", folder.dir().display());
    Ok(())
}

fn print_summary(seed: u64, pts: &[TrialPoint], max_steps: u32, rules: usize) {
    let rate = |slice: &[TrialPoint]| {
        slice.iter().filter(|p| p.goal).count() as f64 / slice.len().max(1) as f64 * 100.0
    };
    let tenth = (pts.len() / 10).max(1);
    let reward: Vec<(f64, f64)> = pts
        .iter()
        .map(|p| (p.trial as f64, p.total_reward))
        .collect();
    let steps: Vec<(f64, f64)> = pts
        .iter()
        .map(|p| (p.trial as f64, f64::from(p.steps_to_win(max_steps))))
        .collect();
    let slope = |data: &[(f64, f64)]| TrendLine::fit(data).map_or(f64::NAN, |l| l.slope);
    println!(
        "seed {seed}: win rate first {tenth} trials {:.1}%, last {tenth} {:.1}%; trend of reward {:+.5}/trial, \
         of steps to win {:+.3}/trial; {rules} rules",
        rate(&pts[..tenth]),
        rate(&pts[pts.len() - tenth..]),
        slope(&reward),
        slope(&steps),
    );
}

/// Points `runs/latest` at `dir` (a symbolic link, replaced atomically).
fn point_latest_at(dir: &Path) -> TaskResult {
    let runs = workspace_root().join(RUNS_DIR);
    let Ok(target) = dir.canonicalize() else {
        return Ok(());
    };
    if target.parent() != runs.canonicalize().ok().as_deref() {
        // Only runs inside runs/ become "latest", so the documented default path stays meaningful.
        return Ok(());
    }
    let latest = runs.join(LATEST);
    link_latest(&latest, &target)?;
    println!("{} -> {}", latest.display(), target.display());
    Ok(())
}

/// Replaces `latest` by a relative symbolic link to `target` (created beside it, then renamed over it).
#[cfg(unix)]
fn link_latest(latest: &Path, target: &Path) -> TaskResult {
    let temp = latest.with_file_name(format!(".{LATEST}.tmp.{}", std::process::id()));
    let _ = std::fs::remove_file(&temp);
    std::os::unix::fs::symlink(target.file_name().unwrap_or_default(), &temp)
        .map_err(|e| format!("cannot create the link {}: {e}", temp.display()))?;
    std::fs::rename(&temp, latest)
        .map_err(|e| format!("cannot replace the link {}: {e}", latest.display()))?;
    Ok(())
}

/// Symbolic links need privileges on some platforms: say so instead of failing the run.
#[cfg(not(unix))]
fn link_latest(latest: &Path, target: &Path) -> TaskResult {
    Err(format!(
        "cannot link {} to {} on this platform: pass --policy {}",
        latest.display(),
        target.display(),
        target.join(crate::common::POLICY_FILE).display()
    )
    .into())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        train: TrainArgs,
    }

    fn config_of(args: &[&str]) -> TaskResult<TrainConfig> {
        let cli = Cli::try_parse_from(std::iter::once("train").chain(args.iter().copied()))?;
        train_config(&cli.train)
    }

    #[test]
    fn selection_options_reach_the_search_and_are_checked() {
        let cfg = config_of(&[
            "--selection-scenarios",
            "50",
            "--selection-radii",
            "1.0,0.7",
            "--selection-laterals",
            "0,-0.05",
        ])
        .unwrap();
        let search = cfg.search.unwrap();
        assert_eq!(search.scenarios, 50);
        assert_eq!(search.radii, vec![1.0, 0.7]);
        assert_eq!(search.laterals, vec![0.0, -0.05]);
        let midway = |arg: &str| {
            config_of(&["--selection-midway", arg]).map(|c| c.search.and_then(|s| s.midway))
        };
        assert_eq!(midway("0.25").unwrap(), Some(0.25));
        assert_eq!(midway("off").unwrap(), None);
        assert!(midway("1.0").is_err());
        assert!(midway("half").is_err());
        let nested = |args: &[&str]| config_of(args).unwrap().search.unwrap().nested;
        assert!(nested(&[]));
        assert!(!nested(&["--selection-nested", "off"]));
        assert!(config_of(&["--selection", "off", "--selection-nested", "on"]).is_err());
        let confirm = |args: &[&str]| config_of(args).map(|c| c.search.unwrap().confirm);
        assert_eq!(confirm(&[]).unwrap(), 400);
        assert_eq!(confirm(&["--selection-confirm", "0"]).unwrap(), 0);
        assert_eq!(confirm(&["--selection-confirm", "800"]).unwrap(), 800);
        assert!(confirm(&["--selection-confirm", "-1"]).is_err());
        assert!(confirm(&["--selection-confirm", "20000000"]).is_err());
        assert!(config_of(&["--selection", "off", "--selection-confirm", "400"]).is_err());
        let most = |args: &[&str]| config_of(args).map(|c| c.search.unwrap().confirm_max);
        assert_eq!(most(&[]).unwrap(), 1600);
        assert_eq!(most(&["--selection-confirm-max", "400"]).unwrap(), 400);
        assert!(most(&["--selection-confirm-max", "20000000"]).is_err());
        assert!(config_of(&["--selection", "off", "--selection-confirm-max", "800"]).is_err());
        // Out of range: refused before any run folder is touched.
        assert!(config_of(&["--selection-laterals", "1.5"]).is_err());
        assert!(config_of(&["--selection-radii", "-0.8"]).is_err());
        // Setting a selection that is off is refused, not ignored.
        let err = config_of(&["--selection", "off", "--selection-radii", "0.8"]).unwrap_err();
        assert!(err.to_string().contains("--selection on"), "{err}");
        assert!(config_of(&["--preset", "faithful", "--selection-laterals", "0.1"]).is_err());
        assert!(
            config_of(&[
                "--preset",
                "faithful",
                "--selection",
                "on",
                "--selection-laterals",
                "0.1"
            ])
            .unwrap()
            .search
            .is_some()
        );
    }

    #[test]
    fn options_reach_the_configuration() {
        let cfg = config_of(&[
            "--trials",
            "10",
            "--max-steps",
            "30",
            "--temperature",
            "4:0.005",
        ])
        .unwrap();
        assert_eq!(cfg.trials, 10);
        assert_eq!(cfg.game.max_steps, 30);
        let preset = TrainConfig::preset(Preset::Default, cfg.game.clone(), 10, 1);
        assert_eq!(cfg.learner, preset.learner);
        let faithful = config_of(&["--preset", "faithful", "--trials", "10"]).unwrap();
        assert_eq!(faithful.heading.reference, ActionReference::OwnHeading);
        assert_eq!(faithful.learner.rules, RuleBuilding::Greedy);
        let tuned = config_of(&[
            "--trials",
            "10",
            "--credit",
            "decision",
            "--lambda",
            "0",
            "--n-step",
            "3",
            "--rules",
            "conservative:5:0.1",
        ])
        .unwrap();
        assert_eq!(tuned.learner.credit, Credit::Decision);
        assert_eq!(tuned.learner.traces, Traces::None);
        assert_eq!(tuned.learner.n_step, 3);
        assert_eq!(
            tuned.learner.rules,
            RuleBuilding::Conservative {
                min_visits: 5,
                margin: 0.1
            }
        );
    }

    #[test]
    fn bad_values_are_refused_before_training() {
        for bad in [
            &["--alpha", "0.5:2"][..],
            &["--temperature", "0.005:50"],
            &["--gamma", "0.3:1.5"],
            &["--seeds", "1,1"],
            &["--forward-prior", "1.7e308"],
            &["--max-steps", "0"],
            &["--trials", "1"],
            &["--n-step", "0"],
            &["--lambda", "1.5"],
            &["--rules", "conservative:0:0.1"],
            &["--rules", "sometimes"],
            &["--variant", "fuzzy", "--lambda", "0.5"],
        ] {
            assert!(config_of(bad).is_err(), "{bad:?} accepted");
        }
    }
}
