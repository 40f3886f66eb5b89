//! `polo-report`: the presentation of fishpolo's training and play, on top of `strategies`.
//!
//! Reports of training and play: the paper's Figs. 14 and 15 as SVG with trend lines, per-trial CSV,
//! evaluation tables (Markdown, CSV, text), a self-contained HTML replay of a match and an SVG of its
//! trajectories. Every file is written atomically ([`write_atomic`]).
//!
//! The writers are hand-made (no plotting or templating crates): the output is small, deterministic and
//! opens offline.
//!
//! ```
//! use polo_report::{LineChart, Table};
//! use polo_lab::TrendLine;
//!
//! let points: Vec<(f64, f64)> = (1..=10).map(|t| (f64::from(t), 2.0 * f64::from(t) + 1.0)).collect();
//! let trend = TrendLine::fit(&points).unwrap();
//! assert!((trend.slope - 2.0).abs() < 1e-12 && (trend.intercept - 1.0).abs() < 1e-12);
//! let svg = LineChart::new("reward", "trial", "reward", points).to_svg().unwrap();
//! assert!(svg.contains("class=\"trend\""));
//!
//! let mut table = Table::new(["blocker", "win rate"]);
//! table.push_row(["learned", "0.61"]).unwrap();
//! assert_eq!(table.to_csv(), "blocker,win rate\nlearned,0.61\n");
//! ```

#![warn(missing_docs)]

mod atomic;
mod chart;
mod curve_chart;
mod error;
mod eval_table;
mod fll_export;
mod match_replay;
mod replay;
mod run_files;
mod svg;
mod table;
mod trajectory;
mod trials;

pub use atomic::{write_atomic, write_atomic_with};
pub use chart::{LineChart, moving_average};
pub use curve_chart::{CurveSeries, ReferenceGain, learning_curves_svg};
pub use error::ReportError;
pub use eval_table::{
    EVAL_COLUMNS, PAIRED_COLUMNS, STUDY_COLUMNS, eval_table, paired_table, study_summary_markdown,
    study_table,
};
pub use fll_export::{BLOCKER_FLL_ENGINE, BLOCKER_FLL_INPUTS, policy_fll};
pub use match_replay::{
    CONTACT_MERGE_STEPS, PLAYER_NAMES, describe_event, play_by_play, recording_events,
    scene_from_recording,
};
pub use replay::{FishStyle, ReplayEvent, ReplayFish, ReplayScene, ReplayStep, replay_html};
pub use run_files::{
    FIG14_FILE, FIG14_PAPER_FILE, FIG15_FILE, TRIALS_CSV_FILE, write_learning_curves,
};
pub use svg::xml_escape;
pub use table::{Table, csv_field};
pub use trajectory::trajectory_svg;
pub use trials::{
    LEGACY_TRIALS_CSV_HEADER, TRIALS_CSV_HEADER, TrialPoint, fig14_chart, fig14_paper_chart,
    fig15_chart, parse_trials_csv, trial_points, trials_csv,
};

/// The synthetic scene of the unit tests (also used by `tests/report_chromium.rs`).
#[cfg(test)]
#[path = "../tests/support/demo_scene.rs"]
mod demo_scene;
