//! `cargo xtask curves`: the learning curves of the ladder's learners (paired gain over the
//! interceptor on the tuning seeds against trial-equivalents, over replicas), written as
//! curves.csv, curves.json, ladder.md and learning-curves.svg.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use polo_lab::curves::{CurveSettings, Curves, log_budgets, run_curves};
use polo_lab::ladder::{ladder_markdown, learner_by_name};
use polo_report::{CurveSeries, ReferenceGain, learning_curves_svg, write_atomic};
use strategies::blocker::shipped_policy;

use crate::common::{PlayArgs, TaskResult, workspace_root};

/// Options of `cargo xtask curves`.
#[derive(Debug, Args)]
pub struct CurvesArgs {
    /// Learners, comma separated.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "paper-q,cem-ts,random-ts,cem-constant"
    )]
    pub learners: Vec<String>,
    /// Replica seeds, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "101,102,103,104,105")]
    pub seeds: Vec<u64>,
    /// Largest budget (trial-equivalents): checkpoints at 10^3, 3x10^3, 10^4, ... up to it.
    #[arg(long, default_value_t = 1e5)]
    pub max_budget: f64,
    /// Explicit checkpoints instead of the log axis, comma separated (trial-equivalents).
    #[arg(long, value_delimiter = ',')]
    pub budgets: Option<Vec<f64>>,
    /// Tuning seeds played at each checkpoint (the first of the tuning range).
    #[arg(long, default_value_t = 2000)]
    pub tuning_trials: u64,
    /// The game played and the worker threads.
    #[command(flatten)]
    pub play: PlayArgs,
    /// Output folder [default: runs/curves].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Play nothing: merge the curves.json of studies run apart (comma separated, same tuning
    /// seeds and game) and write the joint table and figure into the output folder.
    #[arg(long, value_delimiter = ',')]
    pub merge: Option<Vec<PathBuf>>,
}

/// Reads and merges the studies `files`.
fn merged(files: &[PathBuf]) -> Result<Curves, Box<dyn std::error::Error>> {
    let mut parts = Vec::with_capacity(files.len());
    for file in files {
        let text = std::fs::read_to_string(file)
            .map_err(|e| format!("cannot read {}: {e}", file.display()))?;
        parts.push(Curves::from_json(&text).map_err(|e| format!("{}: {e}", file.display()))?);
    }
    Ok(Curves::merge(parts)?)
}

/// Runs the task.
pub fn run(args: &CurvesArgs) -> TaskResult {
    if let Some(files) = &args.merge {
        let out = args
            .out
            .clone()
            .unwrap_or_else(|| workspace_root().join("runs").join("curves"));
        polo_lab::run_folder::ensure_writable_dir(&out)?;
        let curves = merged(files)?;
        announce(&write_outputs(&curves, &out, None)?, &out);
        return Ok(());
    }
    let game = args.play.game()?;
    let threads = args.play.threads()?;
    let budgets = match &args.budgets {
        Some(b) => b.clone(),
        None => log_budgets(args.max_budget)?,
    };
    let settings = CurveSettings {
        learners: args.learners.clone(),
        replica_seeds: args.seeds.clone(),
        budgets,
        tuning_trials: args.tuning_trials,
        threads,
    };
    settings.validate()?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| workspace_root().join("runs").join("curves"));
    polo_lab::run_folder::ensure_writable_dir(&out)?;
    let started = Instant::now();
    println!(
        "curves: {} learners x {} replicas at budgets {:?}, {} tuning seeds per checkpoint, {threads} threads",
        settings.learners.len(),
        settings.replica_seeds.len(),
        settings.budgets,
        settings.tuning_trials
    );
    let make = |name: &str, seed: u64| learner_by_name(name, seed, &game, threads);
    let policy = shipped_policy()?;
    // Every finished checkpoint is on disk as it comes: an interrupted study keeps them.
    let mut write_error = None;
    let curves = run_curves(&game, &settings, &make, Some(&policy), &mut |so_far| {
        let Some(p) = so_far.points.last() else {
            return;
        };
        println!(
            "[{:7.1} s] {} seed {} budget {} (used {:.0}): gain {:+.4} (SE {:.4}) | {}",
            started.elapsed().as_secs_f64(),
            p.learner,
            p.replica_seed,
            p.budget,
            p.used,
            p.gain,
            p.standard_error,
            p.describe
        );
        if write_error.is_none() {
            let seconds = Some(started.elapsed().as_secs_f64());
            write_error = write_outputs(so_far, &out, seconds).err();
        }
    })?;
    if let Some(err) = write_error {
        return Err(err);
    }
    let table = write_outputs(&curves, &out, Some(started.elapsed().as_secs_f64()))?;
    announce(&table, &out);
    Ok(())
}

/// Writes curves.csv, curves.json, ladder.md and learning-curves.svg into `out` and returns the
/// ladder table; `seconds` is the study's wall time when it was played here (not for a merge).
fn write_outputs(
    curves: &Curves,
    out: &std::path::Path,
    seconds: Option<f64>,
) -> TaskResult<String> {
    write_atomic(&out.join("curves.csv"), curves.points_csv().as_bytes())?;
    write_atomic(&out.join("curves.json"), curves.to_json()?.as_bytes())?;
    let shipped = curves.shipped.as_ref().map(|s| (s.gain, s.standard_error));
    let timing = match seconds {
        Some(s) => format!(
            " Wall time {s:.0} s on {} threads.",
            curves.settings.threads
        ),
        None => " Merged from studies run apart.".to_owned(),
    };
    let table = format!(
        "Interceptor win rate on the {} tuning seeds: {:.4}.{timing}\n\n{}",
        curves.settings.tuning_trials,
        curves.interceptor_win_rate,
        ladder_markdown(&curves.summaries, shipped)
    );
    write_atomic(&out.join("ladder.md"), table.as_bytes())?;
    let series: Vec<CurveSeries> = curves
        .settings
        .learners
        .iter()
        .map(|name| CurveSeries {
            name: name.clone(),
            points: curves
                .summaries
                .iter()
                .filter(|s| &s.learner == name)
                .map(|s| (s.budget, s.mean_gain, s.min_gain, s.max_gain))
                .collect(),
        })
        .collect();
    let references: Vec<ReferenceGain> = curves
        .shipped
        .iter()
        .map(|s| ReferenceGain {
            name: s.name.clone(),
            gain: s.gain,
        })
        .collect();
    let svg = learning_curves_svg(
        &format!(
            "Paired gain over the interceptor, {} tuning seeds, {} replicas (band: lowest to highest)",
            curves.settings.tuning_trials,
            curves.settings.replica_seeds.len()
        ),
        &series,
        &references,
        960.0,
        440.0,
    )?;
    write_atomic(&out.join("learning-curves.svg"), svg.as_bytes())?;
    Ok(table)
}

/// Prints the ladder `table` and where the files went.
fn announce(table: &str, out: &std::path::Path) {
    print!("{table}");
    println!(
        "wrote curves.csv, curves.json, ladder.md and learning-curves.svg in {}",
        out.display()
    );
}
