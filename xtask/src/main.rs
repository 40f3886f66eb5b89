//! `cargo xtask`: project tasks for fishpolo.
//!
//! - `cargo xtask train`: train the blocker, write a run folder (policy, per-trial CSV, config, Figs. 14-15).
//! - `cargo xtask eval`: evaluate blockers on held-out seeds, print and write the table.
//! - `cargo xtask export-fll`: write the learned blocker's controller as FLL (fuzzylite's format).
//! - `cargo xtask study RUN_DIR`: evaluate every replica of a multi-seed run: trends, paired tests.
//! - `cargo xtask learn`: train one learner of the ladder (paper-q, cem-ts, ...) to a budget.
//! - `cargo xtask curves`: the learners' learning curves over replicas, table and SVG.
//! - `cargo xtask probe`: the interceptor's hand-written neighbours, each paired with it on the same seeds.
//! - `cargo xtask figures`: re-draw Figs. 14-15 of a run folder from its trials.csv.
//! - `cargo xtask help`: list the tasks.
//!
//! The work is done by the `strategies` crate; this binary parses options, shows progress and names files.

mod common;
mod curves;
mod eval;
mod export_fll;
mod figures;
mod learn;
mod probe;
mod study;
mod train;

use clap::{CommandFactory, Parser, Subcommand};

/// Project tasks for fishpolo.
#[derive(Debug, Parser)]
#[command(
    name = "cargo xtask",
    about = "Project tasks for fishpolo (train and evaluate the learned blocker)",
    disable_help_subcommand = true
)]
struct Cli {
    #[command(subcommand)]
    task: Option<Task>,
}

#[derive(Debug, Subcommand)]
enum Task {
    /// Train the blocker (paper Section IV) and write a run folder with the policy and Figs. 14-15.
    /// Boxed: its many options make it several times larger than the other tasks.
    Train(Box<train::TrainArgs>),
    /// Evaluate blockers (learned, handcoded, random, none) on held-out seeds.
    Eval(eval::EvalArgs),
    /// Evaluate every replica of a multi-seed run: Fig. 14/15 trends and paired tests against the
    /// interceptor and the controls.
    Study(study::StudyArgs),
    /// Play the interceptor's hand-written neighbours (standoff, lateral shift, lead, ...) on the same
    /// seeds and pair each with the interceptor.
    Probe(probe::ProbeArgs),
    /// Train one learner of the ladder to a budget in trial-equivalents; write its policy and the
    /// line saying which learner made it.
    Learn(learn::LearnArgs),
    /// Learning curves of the ladder's learners: paired gain over the interceptor on the tuning
    /// seeds against trial-equivalents, over replicas (CSV, JSON, Markdown, SVG).
    Curves(curves::CurvesArgs),
    /// Write the learned blocker's Mamdani controller as FLL (fuzzylite's text format).
    ExportFll(export_fll::ExportFllArgs),
    /// Re-draw Figs. 14 and 15 of a run folder from its trials.csv.
    Figures(figures::FiguresArgs),
    /// List the tasks.
    Help,
}

fn main() {
    let cli = Cli::parse();
    if matches!(
        cli.task,
        Some(
            Task::Train(_)
                | Task::Eval(_)
                | Task::Study(_)
                | Task::Probe(_)
                | Task::Learn(_)
                | Task::Curves(_)
        )
    ) {
        common::rerun_in_release_if_debug();
    }
    let result = match cli.task {
        Some(Task::Train(args)) => train::run(&args),
        Some(Task::Eval(args)) => eval::run(&args),
        Some(Task::Study(args)) => study::run(&args),
        Some(Task::Probe(args)) => probe::run(&args),
        Some(Task::Learn(args)) => learn::run(&args),
        Some(Task::Curves(args)) => curves::run(&args),
        Some(Task::ExportFll(args)) => export_fll::run(&args),
        Some(Task::Figures(args)) => figures::run(&args),
        Some(Task::Help) | None => {
            print_help();
            Ok(())
        }
    };
    if let Err(err) = result {
        eprintln!("error: {err}");
        std::process::exit(1);
    }
}

fn print_help() {
    let mut command = Cli::command();
    println!("{}", command.render_long_help());
    println!("Run `cargo xtask <task> --help` for a task's options.");
}
