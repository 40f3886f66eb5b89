//! `cargo xtask study RUN_DIR`: every replica of a multi-seed run evaluated on the same seeds, with its
//! Fig. 14 / Fig. 15 trends and paired comparisons against the interceptor and the controls.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::{Args, ValueEnum};
use polo_lab::evaluation::{CONFIRMATION_SEEDS, HOLDOUT_SEEDS, REPORTING_SEEDS, TUNING_SEEDS};
use polo_lab::run_folder::{POLICY_FILE, RunManifest, replica_dir_name};
use polo_lab::study::{LearningCurve, ReplicaStudy, StudyBaseline, StudySummary};
use polo_report::{
    TRIALS_CSV_FILE, parse_trials_csv, study_summary_markdown, study_table, write_atomic,
};
use strategies::blocker::Policy;

use crate::common::{TaskResult, thread_count};

/// Which evaluation seeds the study plays.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SeedRange {
    /// The tuning range: compare settings here while developing.
    Tuning,
    /// The reporting range: the tables in the docs, never used to choose a setting.
    Reporting,
    /// The confirmation range: seeds no table or comparison looked at before the final one.
    Confirmation,
    /// The holdout range: played once, for the final tables, after every setting was fixed.
    Holdout,
}

/// The first `trials` seeds of `range`; errors unless `trials` is in 1..=the range's length.
pub fn seeds_of(range: SeedRange, trials: u64) -> TaskResult<std::ops::Range<u64>> {
    let range = match range {
        SeedRange::Tuning => TUNING_SEEDS,
        SeedRange::Reporting => REPORTING_SEEDS,
        SeedRange::Confirmation => CONFIRMATION_SEEDS,
        SeedRange::Holdout => HOLDOUT_SEEDS,
    };
    let available = range.end - range.start;
    if trials == 0 || trials > available {
        return Err(format!("--trials must be in 1..={available}").into());
    }
    Ok(range.start..range.start + trials)
}

/// Options of `cargo xtask study`.
#[derive(Debug, Args)]
pub struct StudyArgs {
    /// The run folder written by `cargo xtask train --seeds ...` (one `seed-<s>/` per replica).
    pub run: PathBuf,
    /// Evaluation seed range.
    #[arg(long, value_enum, default_value_t = SeedRange::Reporting)]
    pub range: SeedRange,
    /// Evaluation trials per blocker (at most the range's 1000).
    #[arg(long, default_value_t = 1000)]
    pub trials: u64,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// Folder for study.md and study.csv [default: the run folder].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs the task.
pub fn run(args: &StudyArgs) -> TaskResult {
    let seeds = seeds_of(args.range, args.trials)?;
    let manifest = RunManifest::read(&args.run)?;
    if !manifest.finished {
        return Err(format!(
            "{} is not a finished run (resume it first): nothing to study",
            args.run.display()
        )
        .into());
    }
    let config = &manifest.config;
    let replicas = replica_dirs(&args.run, &manifest);
    let threads = thread_count(args.threads)?;
    println!(
        "study of {} replica(s) in {} on seeds {}..{} ({:?} range), {threads} threads",
        replicas.len(),
        args.run.display(),
        seeds.start,
        seeds.end,
        args.range
    );
    let started = Instant::now();
    let mut baseline = StudyBaseline::new(config.game.clone(), seeds, threads)?;
    let mut studies: Vec<ReplicaStudy> = Vec::new();
    for (seed, dir) in &replicas {
        let policy = Policy::load_for(&dir.join(POLICY_FILE), &config.game)?;
        let curve = read_curve(dir, config.game.max_steps)?;
        let study = baseline.study(*seed, &policy, &curve)?;
        let pushes = policy.support.map_or_else(
            || "never pushes".to_owned(),
            |s| format!("pushes beyond {} m", s.beyond),
        );
        let pushes = if policy.block_lateral == 0.0 {
            pushes
        } else {
            format!("{pushes}, lateral {:+} m", policy.block_lateral)
        };
        println!(
            "  seed {seed} ({pushes}): learned {:.3}, vs handcoded {:+.3} (p {:.4}), vs forward {:+.3}, vs shuffled \
             {:+.3}",
            study.learned.win_rate,
            study.vs_handcoded.difference,
            study.vs_handcoded.mcnemar_p,
            study.vs_forward.difference,
            study.vs_shuffled.difference,
        );
        studies.push(study);
    }
    let summary = StudySummary::new(&baseline, &studies)?;
    let table = study_table(&studies)?;
    let summary_md = study_summary_markdown(&summary);
    println!("\n{}\n{summary_md}", table.to_text());
    let out = args.out.clone().unwrap_or_else(|| args.run.clone());
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let heading = format!(
        "Study of {}: {} replica(s), {} evaluation trials per blocker on the {:?} seed range \
         ({}..{}).\n\n",
        args.run.display(),
        studies.len(),
        args.trials,
        args.range,
        baseline.seeds.start,
        baseline.seeds.end
    );
    let markdown = heading + &table.to_markdown() + "\n" + &summary_md;
    write_atomic(&out.join("study.md"), markdown.as_bytes())?;
    write_atomic(&out.join("study.csv"), table.to_csv().as_bytes())?;
    println!(
        "wrote {} and {} in {:.0} s",
        out.join("study.md").display(),
        out.join("study.csv").display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The replica folders of a run, from its manifest: `seed-<s>/` for each seed of a multi-seed run,
/// else the run folder itself.
fn replica_dirs(run: &Path, manifest: &RunManifest) -> Vec<(u64, PathBuf)> {
    if manifest.seeds.len() == 1 {
        return vec![(manifest.seeds[0], run.to_path_buf())];
    }
    manifest
        .seeds
        .iter()
        .map(|&seed| (seed, run.join(replica_dir_name(seed))))
        .collect()
}

fn read_curve(dir: &Path, max_steps: u32) -> TaskResult<LearningCurve> {
    let path = dir.join(TRIALS_CSV_FILE);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let points = parse_trials_csv(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let paper_reward = points
        .iter()
        .map(|p| p.paper_reward)
        .collect::<Option<Vec<f64>>>()
        .ok_or_else(|| {
            format!(
                "{} has no paper_reward column (written by an older version): retrain",
                path.display()
            )
        })?;
    Ok(LearningCurve {
        total_reward: points.iter().map(|p| p.total_reward).collect(),
        paper_reward,
        steps_to_win: points.iter().map(|p| p.steps_to_win(max_steps)).collect(),
    })
}
