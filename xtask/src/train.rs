//! `cargo xtask train`: train blocker replicas in parallel with a progress bar, Ctrl-C checkpoints and
//! resume, then write the run folder.

use std::collections::VecDeque;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use polo_report::{TrialPoint, write_atomic, write_learning_curves};
use rl::{Clock, Exploration, Schedule};
use strategies::TrendLine;
use strategies::blocker::{ActionReference, BlockerFrame};
use strategies::training::{LearnerSettings, TrainConfig, Trainer, TrialSummary, Variant};

use crate::common::{
    LATEST, Noise, POLICY_FILE, RUNS_DIR, TaskResult, game_config, thread_count, workspace_root,
};

/// Trials in the live statistics window of the progress bar.
const WINDOW: usize = 100;

/// Options of `cargo xtask train`.
#[derive(Debug, Args)]
pub struct TrainArgs {
    /// Trials per replica (the paper's figures show 1000).
    #[arg(long, default_value_t = 2000)]
    pub trials: usize,
    /// Control steps per trial before it counts as defended (at most 3000, the paper's limit).
    #[arg(long, default_value_t = 3000)]
    pub max_steps: u32,
    /// Seeds of the replicas, comma separated; one replica per seed, trained in parallel.
    #[arg(long, value_delimiter = ',', default_value = "1")]
    pub seeds: Vec<u64>,
    /// Learning algorithm: the paper's crisp Q-learning or fuzzy Q-learning.
    #[arg(long, value_enum, default_value_t = VariantArg::Paper)]
    pub variant: VariantArg,
    /// Learning rate schedule START:END, exponential decay over the run [default: by visit count,
    /// 1/(1+n)^0.7 with floor 0.02].
    #[arg(long, value_parser = parse_range)]
    pub alpha: Option<(f64, f64)>,
    /// Discount schedule START:END, linear ramp over the first half of the run [default: 0.3:0.6].
    #[arg(long, value_parser = parse_range)]
    pub gamma: Option<(f64, f64)>,
    /// Boltzmann temperature START:END, exponential decay over 80% of the run [default: 0.5:0.005].
    #[arg(long, value_parser = parse_range)]
    pub temperature: Option<(f64, f64)>,
    /// Extra initial Q of FORWARD in every state (reward units; 0 = off): start from the reference
    /// behaviour and let learning depart from it.
    #[arg(long, default_value_t = 0.0)]
    pub forward_prior: f64,
    /// Frame of the blocker's state inputs: the paper's disk frame, or the defender's frame.
    #[arg(long, value_enum, default_value_t = FrameArg::Disk)]
    pub blocker_frame: FrameArg,
    /// What the five heading actions turn from: the defender's blocking point (default) or the blocker's
    /// own heading (the paper's literal reading).
    #[arg(long, value_enum, default_value_t = ReferenceArg::BlockingPoint)]
    pub action_reference: ReferenceArg,
    /// Water disturbances.
    #[arg(long, value_enum, default_value_t = Noise::Default)]
    pub noise: Noise,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// Run folder [default: runs/<variant>-s<seeds>-t<trials>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Continue the interrupted run in this folder from its checkpoints (other options are ignored
    /// except --threads).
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

fn parse_range(text: &str) -> Result<(f64, f64), String> {
    let (a, b) = text
        .split_once(':')
        .ok_or_else(|| format!("expected START:END, got `{text}`"))?;
    let parse = |s: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|e| format!("`{s}`: {e}"))
            .and_then(|v| {
                if v.is_finite() && v > 0.0 {
                    Ok(v)
                } else {
                    Err(format!("`{s}` must be positive"))
                }
            })
    };
    Ok((parse(a)?, parse(b)?))
}

/// Exponential decay from `initial` to `floor` over `span` episodes (rising values are held constant).
fn decay(initial: f64, floor: f64, span: f64) -> Schedule {
    if floor >= initial {
        return Schedule::Constant { value: initial };
    }
    Schedule::ExponentialDecay {
        initial,
        decay: (floor / initial).powf(1.0 / span.max(1.0)),
        floor,
        clock: Clock::Episode,
    }
}

/// The training configuration of the options (seed set per replica later).
fn train_config(args: &TrainArgs) -> TaskResult<TrainConfig> {
    if args.trials < 2 {
        return Err("--trials must be at least 2 (a trend line needs two trials)".into());
    }
    if args.seeds.is_empty() {
        return Err("--seeds needs at least one seed".into());
    }
    let game = game_config(args.noise, args.max_steps)?;
    let mut cfg = TrainConfig::new(game, args.trials, args.seeds[0], args.variant.into());
    let t = args.trials as f64;
    let mut learner: LearnerSettings = cfg.learner;
    if let Some((a, b)) = args.alpha {
        learner.alpha = decay(a, b, t);
    }
    if let Some((a, b)) = args.gamma {
        if a > 1.0 || b > 1.0 {
            return Err("--gamma values must be at most 1".into());
        }
        learner.gamma = Schedule::LinearRamp {
            initial: a,
            target: b,
            duration: (0.5 * t).max(1.0),
            clock: Clock::Episode,
        };
    }
    if let Some((a, b)) = args.temperature {
        learner.exploration = Exploration::Boltzmann {
            temperature: decay(a, b, 0.8 * t),
        };
    }
    if !args.forward_prior.is_finite() {
        return Err("--forward-prior must be finite".into());
    }
    learner.forward_prior = args.forward_prior;
    cfg.learner = learner;
    cfg.state.frame = match args.blocker_frame {
        FrameArg::Disk => BlockerFrame::Disk,
        FrameArg::Defender => BlockerFrame::Defender,
    };
    cfg.heading.reference = match args.action_reference {
        ReferenceArg::BlockingPoint => ActionReference::BlockingPoint,
        ReferenceArg::OwnHeading => ActionReference::OwnHeading,
    };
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
    let (dir, mut trainers) = match &args.resume {
        Some(dir) => (dir.clone(), load_checkpoints(dir)?),
        None => fresh_run(args)?,
    };
    std::fs::create_dir_all(&dir)?;
    let config = trainers[0].config().clone();
    write_atomic(
        &dir.join("config.json"),
        run_config_json(&config, &trainers)?.as_bytes(),
    )?;

    let threads = thread_count(args.threads).min(trainers.len());
    let total: u64 = trainers.iter().map(|t| t.config().trials as u64).sum();
    let done: u64 = trainers.iter().map(|t| t.history().len() as u64).sum();
    println!(
        "training {} replica(s) x {} trials ({}, max {} steps) on {threads} thread(s) -> {}",
        trainers.len(),
        config.trials,
        config.variant.name(),
        config.game.max_steps,
        dir.display()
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
    let failures = run_replicas(&mut trainers, threads, stop, &|summary| {
        let message = live.lock().map(|mut l| l.push(summary)).unwrap_or_default();
        bar.inc(1);
        if plain && bar.position().is_multiple_of(tenth) {
            eprintln!("{}/{total} trials, {message}", bar.position());
        }
        bar.set_message(message);
    });
    bar.finish();
    let elapsed = started.elapsed();
    if let Some(err) = failures {
        return Err(err.into());
    }

    if trainers.iter().any(|t| !t.finished()) {
        for trainer in &trainers {
            trainer.save_checkpoint(&checkpoint_path(&dir, trainer.config().seed))?;
        }
        println!(
            "interrupted after {:.1} s: checkpoints saved; continue with\n  cargo xtask train --resume {}",
            elapsed.as_secs_f64(),
            dir.display()
        );
        return Ok(());
    }
    println!("trained in {:.1} s", elapsed.as_secs_f64());
    write_outputs(&dir, &trainers)?;
    for trainer in &trainers {
        let path = checkpoint_path(&dir, trainer.config().seed);
        if path.exists() {
            std::fs::remove_file(path)?;
        }
    }
    point_latest_at(&dir)?;
    Ok(())
}

fn fresh_run(args: &TrainArgs) -> TaskResult<(PathBuf, Vec<Trainer>)> {
    let cfg = train_config(args)?;
    let mut seeds = args.seeds.clone();
    seeds.sort_unstable();
    seeds.dedup();
    let dir = args.out.clone().unwrap_or_else(|| {
        let seeds: Vec<String> = seeds.iter().map(u64::to_string).collect();
        workspace_root().join(RUNS_DIR).join(format!(
            "{}-s{}-t{}",
            cfg.variant.name(),
            seeds.join("_"),
            cfg.trials
        ))
    });
    let trainers = seeds
        .iter()
        .map(|&seed| {
            Trainer::new(TrainConfig {
                seed,
                ..cfg.clone()
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok((dir, trainers))
}

fn checkpoint_path(dir: &Path, seed: u64) -> PathBuf {
    dir.join(format!("checkpoint-seed-{seed}.bin"))
}

fn load_checkpoints(dir: &Path) -> TaskResult<Vec<Trainer>> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("cannot read {}: {e}", dir.display()))?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("checkpoint-seed-") && n.ends_with(".bin"))
        })
        .collect();
    if paths.is_empty() {
        return Err(format!(
            "no checkpoint-seed-*.bin in {}: nothing to resume",
            dir.display()
        )
        .into());
    }
    paths.sort();
    let mut trainers = paths
        .iter()
        .map(|p| Trainer::load_checkpoint(p))
        .collect::<Result<Vec<_>, _>>()?;
    trainers.sort_by_key(|t| t.config().seed);
    let done: usize = trainers.iter().map(|t| t.history().len()).sum();
    println!(
        "resuming {} replica(s) from {} finished trials",
        trainers.len(),
        done
    );
    Ok(trainers)
}

/// Plays every replica to its end (or until `stop`), replica `i` on worker `i % threads`, so each
/// replica's trials run in order on one thread: the result does not depend on the thread count.
/// Returns the first error, if any.
fn run_replicas(
    trainers: &mut [Trainer],
    threads: usize,
    stop: &AtomicBool,
    on_trial: &(dyn Fn(&TrialSummary) + Sync),
) -> Option<String> {
    let mut lanes: Vec<Vec<&mut Trainer>> = (0..threads).map(|_| Vec::new()).collect();
    for (i, trainer) in trainers.iter_mut().enumerate() {
        lanes[i % threads].push(trainer);
    }
    let errors: Vec<String> = std::thread::scope(|scope| {
        let handles: Vec<_> = lanes
            .into_iter()
            .map(|lane| {
                scope.spawn(move || -> Result<(), String> {
                    for trainer in lane {
                        while !trainer.finished() && !stop.load(Ordering::SeqCst) {
                            let summary = trainer.run_trial().map_err(|e| e.to_string())?;
                            on_trial(&summary);
                        }
                    }
                    Ok(())
                })
            })
            .collect();
        handles
            .into_iter()
            .filter_map(|h| match h.join() {
                Ok(Ok(())) => None,
                Ok(Err(e)) => Some(e),
                Err(_) => Some("a training thread panicked".to_string()),
            })
            .collect()
    });
    errors.into_iter().next()
}

fn points(history: &[TrialSummary]) -> Vec<TrialPoint> {
    history
        .iter()
        .map(|s| TrialPoint {
            trial: s.trial + 1,
            total_reward: s.total_reward,
            paper_reward: Some(s.paper_reward),
            steps: s.steps,
            goal: s.outcome.is_goal(),
        })
        .collect()
}

fn write_outputs(dir: &Path, trainers: &[Trainer]) -> TaskResult {
    let several = trainers.len() > 1;
    for (i, trainer) in trainers.iter().enumerate() {
        let seed = trainer.config().seed;
        let pts = points(trainer.history());
        let max_steps = trainer.config().game.max_steps;
        let policy = trainer.policy()?;
        let mut targets = Vec::new();
        if i == 0 {
            targets.push(dir.to_path_buf());
        }
        if several {
            targets.push(dir.join(format!("seed-{seed}")));
        }
        for target in &targets {
            write_learning_curves(target, &pts, max_steps)?;
            policy.save(&target.join(POLICY_FILE))?;
        }
        print_summary(seed, &pts, max_steps, policy.rules());
    }
    println!("wrote {}", dir.display());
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

/// `config.json`: the training configuration (the first replica's; replicas differ only by seed, listed
/// in `seeds`). It reads back as a [`TrainConfig`] (`seeds` is ignored).
fn run_config_json(config: &TrainConfig, trainers: &[Trainer]) -> TaskResult<String> {
    let seeds: Vec<u64> = trainers.iter().map(|t| t.config().seed).collect();
    let mut value = serde_json::to_value(config)?;
    if let Some(fields) = value.as_object_mut() {
        fields.insert("seeds".to_owned(), serde_json::json!(seeds));
    }
    Ok(serde_json::to_string_pretty(&value)? + "\n")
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
    std::os::unix::fs::symlink(target.file_name().unwrap_or_default(), &temp)?;
    std::fs::rename(&temp, latest)?;
    Ok(())
}

/// Symbolic links need privileges on some platforms: say so instead of failing the run.
#[cfg(not(unix))]
fn link_latest(latest: &Path, target: &Path) -> TaskResult {
    Err(format!(
        "cannot link {} to {} on this platform: pass --policy {}",
        latest.display(),
        target.display(),
        target.join(POLICY_FILE).display()
    )
    .into())
}

#[cfg(test)]
mod tests {
    use super::*;
    use strategies::game::GameConfig;
    use strategies::training::train_replicas;

    fn short_config() -> TrainConfig {
        let game = GameConfig {
            max_steps: 150,
            ..GameConfig::default()
        };
        TrainConfig::new(game, 4, 7, Variant::Paper)
    }

    #[test]
    fn parallel_lanes_match_the_library_serial_run() {
        let cfg = short_config();
        let seeds = [7, 8, 9];
        let serial = train_replicas(&cfg, &seeds, 1, &|_, _| {}).unwrap();
        let mut trainers: Vec<Trainer> = seeds
            .iter()
            .map(|&seed| {
                Trainer::new(TrainConfig {
                    seed,
                    ..cfg.clone()
                })
                .unwrap()
            })
            .collect();
        let stop = AtomicBool::new(false);
        let count = std::sync::atomic::AtomicUsize::new(0);
        let failure = run_replicas(&mut trainers, 2, &stop, &|_| {
            count.fetch_add(1, Ordering::SeqCst);
        });
        assert_eq!(failure, None);
        assert_eq!(count.load(Ordering::SeqCst), 12);
        for (trainer, (policy, history)) in trainers.iter().zip(&serial) {
            assert_eq!(trainer.history(), history.as_slice());
            assert_eq!(&trainer.policy().unwrap(), policy);
        }
    }

    #[test]
    fn stop_flag_halts_before_the_next_trial() {
        let mut trainers = vec![Trainer::new(short_config()).unwrap()];
        let stop = AtomicBool::new(true);
        assert_eq!(run_replicas(&mut trainers, 1, &stop, &|_| {}), None);
        assert!(trainers[0].history().is_empty());
    }

    #[test]
    fn config_json_reads_back_as_the_training_configuration() {
        let mut config = TrainConfig::new(GameConfig::default(), 12, 5, Variant::Paper);
        config.game.max_steps = 900;
        let trainers = [Trainer::new(config.clone()).unwrap()];
        let json = run_config_json(&config, &trainers).unwrap();
        let value: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(value["seeds"], serde_json::json!([5]));
        assert_eq!(value["game"]["max_steps"], serde_json::json!(900));
        let back: TrainConfig = serde_json::from_value(value).unwrap();
        assert_eq!(back, config);
    }

    #[test]
    fn schedule_ranges_parse() {
        assert_eq!(parse_range("0.5:0.05"), Ok((0.5, 0.05)));
        assert!(parse_range("0.5").is_err());
        assert!(parse_range("0.5:-1").is_err());
        assert!(parse_range("nan:1").is_err());
    }
}
