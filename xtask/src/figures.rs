//! `cargo xtask figures`: re-draw Figs. 14 (as trained and, when `trials.csv` has the column, with the
//! paper's reward terms only) and 15 of a run folder from its `trials.csv`.

use std::path::PathBuf;

use clap::Args;
use polo_report::{
    FIG14_FILE, FIG14_PAPER_FILE, FIG15_FILE, TRIALS_CSV_FILE, fig14_chart, fig14_paper_chart,
    fig15_chart, parse_trials_csv, write_atomic,
};

use polo_lab::run_folder::{RunManifest, ensure_writable_dir};

use crate::common::{LATEST, RUNS_DIR, TaskResult, workspace_root};

/// Options of `cargo xtask figures`.
#[derive(Debug, Args)]
pub struct FiguresArgs {
    /// Run folder holding trials.csv and config.json [default: runs/latest].
    #[arg(long)]
    pub run: Option<PathBuf>,
    /// Folder for fig14.svg, fig14-paper.svg and fig15.svg [default: the run folder].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs the task.
pub fn run(args: &FiguresArgs) -> TaskResult {
    let run = args
        .run
        .clone()
        .unwrap_or_else(|| workspace_root().join(RUNS_DIR).join(LATEST));
    if args.run.is_none() && !run.exists() {
        return Err(format!(
            "no trained run: {} does not exist; run `cargo xtask train` first, or name a run folder \
             with --run",
            run.display()
        )
        .into());
    }
    let csv_path = run.join(TRIALS_CSV_FILE);
    let csv = std::fs::read_to_string(&csv_path)
        .map_err(|e| format!("cannot read {}: {e}", csv_path.display()))?;
    let points = parse_trials_csv(&csv)?;
    let max_steps = RunManifest::read(&run)?.config.game.max_steps;
    let out = args.out.clone().unwrap_or_else(|| run.clone());
    ensure_writable_dir(&out)?;
    write_atomic(
        &out.join(FIG14_FILE),
        fig14_chart(&points).to_svg()?.as_bytes(),
    )?;
    write_atomic(
        &out.join(FIG15_FILE),
        fig15_chart(&points, max_steps).to_svg()?.as_bytes(),
    )?;
    println!(
        "wrote {} and {} from {} trials",
        out.join(FIG14_FILE).display(),
        out.join(FIG15_FILE).display(),
        points.len()
    );
    match fig14_paper_chart(&points) {
        Some(chart) => {
            let path = out.join(FIG14_PAPER_FILE);
            write_atomic(&path, chart.to_svg()?.as_bytes())?;
            println!("wrote {}", path.display());
        }
        None => println!(
            "no paper-terms column in {}: fig14-paper.svg not drawn",
            csv_path.display()
        ),
    }
    Ok(())
}
