//! The unit tasks of a study spread over processes or machines (`fishpolo.distributed`): one training
//! replica, one replica's evaluation, one probe candidate, one candidate policy on a list of scenario
//! seeds. Each is a pure function of its arguments that returns what the local run writes (file bytes,
//! or rows as JSON with exact floats) instead of touching a shared folder, so a worker on another
//! machine needs no access to the driver's disk; the driver writes the files ([`StudyFolder`]).
//!
//! Every call into the training, evaluation, study and run-folder code of `strategies` is in this file.

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use polo_lab::evaluation::{
    CONFIRMATION_SEEDS, EvalRow, HOLDOUT_SEEDS, PairedComparison, REPORTING_SEEDS, TUNING_SEEDS,
    TrialResult, play, play_brains,
};
use polo_lab::run_folder::{POLICY_FILE, RunFolder, RunManifest, SELECTION_FILE, SelectionRecord};
use polo_lab::selection::PolicySearch;
use polo_lab::study::{LearningCurve, ReplicaStudy, StudyBaseline, StudySummary};
use polo_lab::training::{Preset, TrainConfig, Trainer, Variant};
use polo_lab::{LabError, TrendLine};
use polo_report::{
    eval_table, paired_table, parse_trials_csv, study_summary_markdown, study_table,
    write_learning_curves,
};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use serde::{Deserialize, Serialize};
use strategies::blocker::{BlockerKind, InterceptorVariant, Policy, VariantBlocker};
use strategies::{BlockerBrain, DEFAULT_MAX_STEPS, GameConfig, StrategyError};

use crate::error::to_py;

/// Files of one replica's folder, as `cargo xtask train` writes them (the trial table and figures
/// by `polo-report`, the policy and its selection record by `strategies`).
pub const REPLICA_FILES: [&str; 6] = [
    POLICY_FILE,
    SELECTION_FILE,
    polo_report::TRIALS_CSV_FILE,
    "fig14.svg",
    "fig14-paper.svg",
    "fig15.svg",
];

/// What can go wrong in a study task.
#[derive(Debug, thiserror::Error)]
pub enum StudyTaskError {
    /// An error of the game.
    #[error(transparent)]
    Strategy(#[from] StrategyError),
    /// An error of the training, the evaluation or a run folder.
    #[error(transparent)]
    Lab(#[from] LabError),
    /// An error of the report writers or readers.
    #[error(transparent)]
    Report(#[from] polo_report::ReportError),
    /// A JSON argument that does not parse as what it should hold.
    #[error("{what} is not valid JSON of its kind: {source}")]
    Json {
        /// What the argument holds.
        what: &'static str,
        /// The parser's error.
        source: serde_json::Error,
    },
    /// A file of the scratch folder could not be read or removed.
    #[error("I/O error on {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A bad argument (the message says which and why).
    #[error("{0}")]
    Invalid(String),
}

impl From<StudyTaskError> for PyErr {
    fn from(error: StudyTaskError) -> Self {
        match error {
            StudyTaskError::Strategy(e) => to_py(e),
            StudyTaskError::Lab(e) => to_py(e),
            StudyTaskError::Io { .. }
            | StudyTaskError::Report(polo_report::ReportError::Io { .. }) => {
                PyOSError::new_err(error.to_string())
            }
            other => PyValueError::new_err(other.to_string()),
        }
    }
}

type TaskResult<T> = Result<T, StudyTaskError>;

fn from_json<T: for<'de> Deserialize<'de>>(what: &'static str, text: &str) -> TaskResult<T> {
    serde_json::from_str(text).map_err(|source| StudyTaskError::Json { what, source })
}

fn to_json<T: Serialize>(what: &'static str, value: &T) -> TaskResult<String> {
    serde_json::to_string(value).map_err(|source| StudyTaskError::Json { what, source })
}

/// A manifest read from JSON and checked (format, seeds, digests).
fn parse_manifest(manifest: &str) -> TaskResult<RunManifest> {
    let manifest: RunManifest = from_json("the run manifest", manifest)?;
    manifest.validate()?;
    Ok(manifest)
}

fn check_threads(threads: usize) -> TaskResult<()> {
    if threads == 0 {
        return Err(StudyTaskError::Invalid("threads must be at least 1".into()));
    }
    Ok(())
}

/// The game of the Python API's defaults with `max_steps` control steps per trial.
fn game_with(max_steps: u32) -> TaskResult<GameConfig> {
    if max_steps == 0 || max_steps > DEFAULT_MAX_STEPS {
        return Err(StudyTaskError::Invalid(format!(
            "max_steps must be in 1..={DEFAULT_MAX_STEPS} (the paper's trial length), got {max_steps}"
        )));
    }
    Ok(GameConfig {
        max_steps,
        ..GameConfig::default()
    })
}

/// The training configuration `cargo xtask train --preset P --variant V --trials T --max-steps M`
/// builds (with `--selection on|off` when `selection` is set).
fn train_config(
    preset: &str,
    variant: &str,
    trials: usize,
    max_steps: u32,
    selection: Option<bool>,
) -> TaskResult<TrainConfig> {
    if trials < 2 {
        return Err(StudyTaskError::Invalid(
            "trials must be at least 2 (a trend line needs two trials)".into(),
        ));
    }
    let preset: Preset = preset
        .parse()
        .map_err(|e| StudyTaskError::Invalid(format!("preset: {e}")))?;
    let variant: Variant = variant.parse()?;
    let mut config = TrainConfig::preset(preset, game_with(max_steps)?, trials, 0);
    config.variant = variant;
    if variant == Variant::FuzzyQ {
        // As `cargo xtask train`: eligibility traces need crisp Q-learning.
        config.learner.traces = rl::Traces::None;
    }
    match selection {
        Some(false) => config.search = None,
        Some(true) => {
            config.search.get_or_insert_with(PolicySearch::default);
        }
        None => {}
    }
    Ok(config)
}

/// The manifest (`config.json`) of a new study over `seeds` (sorted, as `cargo xtask train` sorts
/// them), as JSON. The configuration is `config` (JSON of a training configuration, as a run's
/// `config.json` holds it) when given, else the one `cargo xtask train` builds from the preset,
/// variant, trials, step limit and selection switch. The run id is `run_id` when given, else a digest
/// of the manifest itself, so the same study gets the same id, and the same files, wherever it runs.
#[pyfunction]
#[pyo3(signature = (seeds, trials = 1000, max_steps = 3000, preset = "default", variant = "paper", selection = None, config = None, run_id = None))]
#[allow(clippy::too_many_arguments)]
pub fn study_manifest(
    seeds: Vec<u64>,
    trials: usize,
    max_steps: u32,
    preset: &str,
    variant: &str,
    selection: Option<bool>,
    config: Option<&str>,
    run_id: Option<String>,
) -> PyResult<String> {
    Ok(build_manifest(
        seeds, trials, max_steps, preset, variant, selection, config, run_id,
    )?)
}

#[allow(clippy::too_many_arguments)]
fn build_manifest(
    mut seeds: Vec<u64>,
    trials: usize,
    max_steps: u32,
    preset: &str,
    variant: &str,
    selection: Option<bool>,
    config: Option<&str>,
    run_id: Option<String>,
) -> TaskResult<String> {
    let config = match config {
        Some(json) => from_json::<TrainConfig>("the training configuration", json)?,
        None => train_config(preset, variant, trials, max_steps, selection)?,
    };
    seeds.sort_unstable();
    let mut manifest = RunManifest::new(&config, &seeds)?;
    manifest.run_id = match run_id {
        Some(id) if id.is_empty() || !id.bytes().all(|b| b.is_ascii_alphanumeric()) => {
            return Err(StudyTaskError::Invalid(format!(
                "run_id must be a non-empty ASCII letters-and-digits name, got {id:?}"
            )));
        }
        Some(id) => id,
        None => {
            manifest.run_id = String::new();
            let image = manifest.to_json()?;
            format!("{:016x}", rl::checked::fnv1a64(image.as_bytes()))
        }
    };
    Ok(manifest.to_json()?)
}

/// A study's run folder held by the driver: created (and locked) with its manifest written first, as
/// `cargo xtask train` does; receives each replica's files as its task returns them and is marked
/// finished once every replica is in.
#[pyclass(module = "fishpolo._core")]
pub struct StudyFolder {
    folder: RunFolder,
    written: Vec<u64>,
}

#[pymethods]
impl StudyFolder {
    /// Starts the study of `manifest` (JSON from [`study_manifest`]) in `dir`. A folder holding
    /// another run's files is refused unless `overwrite` (their files are then removed first).
    #[new]
    #[pyo3(signature = (dir, manifest, overwrite = false))]
    fn new(dir: PathBuf, manifest: &str, overwrite: bool) -> PyResult<Self> {
        let manifest = parse_manifest(manifest)?;
        let folder = RunFolder::create(&dir, manifest, overwrite).map_err(to_py)?;
        Ok(Self {
            folder,
            written: Vec::new(),
        })
    }

    /// Writes the files of the replica seeded `seed` (pairs of name and bytes from
    /// [`train_replica`]), each atomically, where `cargo xtask train` puts them: `seed-<s>/` when
    /// the study has several replicas, and the folder itself for the first seed.
    fn write_replica(&mut self, seed: u64, files: Vec<(String, Vec<u8>)>) -> PyResult<()> {
        Ok(self.write_files(seed, &files)?)
    }

    /// Marks the study finished in `config.json`; refused while a replica's files are missing.
    fn finish(&mut self) -> PyResult<()> {
        Ok(self.mark_finished()?)
    }

    /// Seeds of the replicas whose files were written, in the order they were.
    #[getter]
    fn written(&self) -> Vec<u64> {
        self.written.clone()
    }

    /// The run folder.
    #[getter]
    fn dir(&self) -> PathBuf {
        self.folder.dir().to_path_buf()
    }
}

impl StudyFolder {
    fn write_files(&mut self, seed: u64, files: &[(String, Vec<u8>)]) -> TaskResult<()> {
        let seeds = &self.folder.manifest().seeds;
        if !seeds.contains(&seed) {
            return Err(StudyTaskError::Invalid(format!(
                "seed {seed} is not a replica of the study (seeds {seeds:?})"
            )));
        }
        if let Some((name, _)) = files
            .iter()
            .find(|(name, _)| !REPLICA_FILES.contains(&name.as_str()))
        {
            return Err(StudyTaskError::Invalid(format!(
                "`{name}` is not a replica file (expected some of {REPLICA_FILES:?})"
            )));
        }
        for dir in self.folder.output_dirs(seed)? {
            for (name, bytes) in files {
                rl::checked::write_atomic(&dir.join(name), bytes).map_err(StrategyError::from)?;
            }
        }
        if !self.written.contains(&seed) {
            self.written.push(seed);
        }
        Ok(())
    }

    fn mark_finished(&mut self) -> TaskResult<()> {
        let mut manifest = self.folder.manifest().clone();
        let missing: Vec<u64> = manifest
            .seeds
            .iter()
            .copied()
            .filter(|s| !self.written.contains(s))
            .collect();
        if !missing.is_empty() {
            return Err(StudyTaskError::Invalid(format!(
                "replicas {missing:?} have no files yet: the study is not finished"
            )));
        }
        manifest.finished = true;
        let path = self.folder.dir().join(polo_lab::run_folder::CONFIG_FILE);
        rl::checked::write_atomic(&path, manifest.to_json()?.as_bytes())
            .map_err(StrategyError::from)?;
        Ok(())
    }
}

/// A scratch folder removed when dropped: the replica's files are written by the same writers as a
/// local run's, then read back.
struct Scratch(PathBuf);

impl Scratch {
    fn new(seed: u64) -> TaskResult<Self> {
        static MADE: AtomicU64 = AtomicU64::new(0);
        let n = MADE.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!(
            "fishpolo-replica-{}-{seed}-{n}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).map_err(|source| StudyTaskError::Io {
            path: dir.clone(),
            source,
        })?;
        Ok(Self(dir))
    }

    fn read_all(&self) -> TaskResult<Vec<(String, Vec<u8>)>> {
        let mut files = Vec::new();
        for name in REPLICA_FILES {
            let path = self.0.join(name);
            match std::fs::read(&path) {
                Ok(bytes) => files.push((name.to_owned(), bytes)),
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(source) => return Err(StudyTaskError::Io { path, source }),
            }
        }
        Ok(files)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        // Best effort: a scratch folder left behind holds nothing the study needs.
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Trains the replica seeded `seed` of the study `manifest` (JSON from [`study_manifest`]) to its
/// end, its policy selection on `threads` threads (the result does not depend on them), and returns
/// its files as `(name, bytes)` pairs: the same bytes `cargo xtask train` writes for that replica.
#[pyfunction]
#[pyo3(signature = (manifest, seed, threads = 1))]
pub fn train_replica(
    py: Python<'_>,
    manifest: &str,
    seed: u64,
    threads: usize,
) -> PyResult<Vec<(String, Vec<u8>)>> {
    Ok(py.detach(|| replica_files(manifest, seed, threads))?)
}

fn replica_files(manifest: &str, seed: u64, threads: usize) -> TaskResult<Vec<(String, Vec<u8>)>> {
    check_threads(threads)?;
    let manifest = parse_manifest(manifest)?;
    if !manifest.seeds.contains(&seed) {
        return Err(StudyTaskError::Invalid(format!(
            "seed {seed} is not a replica of the study (seeds {:?})",
            manifest.seeds
        )));
    }
    let mut trainer = Trainer::new(manifest.replica_config(seed))?;
    trainer.set_search_threads(threads);
    trainer.run_to_end(&mut |_| {})?;
    let scratch = Scratch::new(seed)?;
    let max_steps = trainer.config().game.max_steps;
    write_learning_curves(
        &scratch.0,
        &polo_report::trial_points(trainer.history()),
        max_steps,
    )?;
    trainer.policy()?.save(&scratch.0.join(POLICY_FILE))?;
    if let Some(record) = SelectionRecord::of(&trainer) {
        record.write(&scratch.0.join(SELECTION_FILE))?;
    }
    scratch.read_all()
}

/// The evaluation seeds of `cargo xtask study --range R --trials N` (and of `probe`): the first
/// `trials` seeds of the named range.
fn range_seeds(range: &str, trials: u64) -> TaskResult<Range<u64>> {
    let seeds = match range {
        "tuning" => TUNING_SEEDS,
        "reporting" => REPORTING_SEEDS,
        "confirmation" => CONFIRMATION_SEEDS,
        "holdout" => HOLDOUT_SEEDS,
        other => {
            return Err(StudyTaskError::Invalid(format!(
                "range must be tuning, reporting, confirmation or holdout, got `{other}`"
            )));
        }
    };
    let available = seeds.end - seeds.start;
    if trials == 0 || trials > available {
        return Err(StudyTaskError::Invalid(format!(
            "trials must be in 1..={available}, got {trials}"
        )));
    }
    Ok(seeds.start..seeds.start + trials)
}

/// The range's name as `cargo xtask study` prints it (`{:?}` of its option).
fn range_label(range: &str) -> String {
    let mut chars = range.chars();
    chars
        .next()
        .map(|c| c.to_ascii_uppercase().to_string() + chars.as_str())
        .unwrap_or_default()
}

/// A replica's learning curves from its trial table (the paper's terms column is required).
fn curve_of(trials_csv: &str, max_steps: u32) -> TaskResult<LearningCurve> {
    let points = parse_trials_csv(trials_csv)?;
    let paper_reward = points
        .iter()
        .map(|p| p.paper_reward)
        .collect::<Option<Vec<f64>>>()
        .ok_or_else(|| {
            StudyTaskError::Invalid(
                "the trial table has no paper_reward column (written by an older version): retrain"
                    .into(),
            )
        })?;
    Ok(LearningCurve {
        total_reward: points.iter().map(|p| p.total_reward).collect(),
        paper_reward,
        steps_to_win: points.iter().map(|p| p.steps_to_win(max_steps)).collect(),
    })
}

/// A trend line as JSON carries it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct TrendRecord {
    slope: f64,
    intercept: f64,
    slope_standard_error: Option<f64>,
}

impl From<TrendLine> for TrendRecord {
    fn from(t: TrendLine) -> Self {
        Self {
            slope: t.slope,
            intercept: t.intercept,
            slope_standard_error: t.slope_standard_error,
        }
    }
}

impl From<TrendRecord> for TrendLine {
    fn from(t: TrendRecord) -> Self {
        Self {
            slope: t.slope,
            intercept: t.intercept,
            slope_standard_error: t.slope_standard_error,
        }
    }
}

/// One replica's study row as a task returns it (JSON; floats round-trip exactly).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct StudyRow {
    seed: u64,
    fig14: TrendRecord,
    fig14_paper: TrendRecord,
    fig15: TrendRecord,
    support: Option<f64>,
    block_lateral: f64,
    learned: EvalRow,
    vs_handcoded: PairedComparison,
    vs_forward: PairedComparison,
    vs_shuffled: PairedComparison,
}

impl StudyRow {
    fn of(study: &ReplicaStudy) -> Self {
        Self {
            seed: study.seed,
            fig14: study.fig14.into(),
            fig14_paper: study.fig14_paper.into(),
            fig15: study.fig15.into(),
            support: study.support,
            block_lateral: study.block_lateral,
            learned: study.learned.clone(),
            vs_handcoded: study.vs_handcoded.clone(),
            vs_forward: study.vs_forward.clone(),
            vs_shuffled: study.vs_shuffled.clone(),
        }
    }

    fn into_study(self, policy_index: usize) -> ReplicaStudy {
        ReplicaStudy {
            seed: self.seed,
            fig14: self.fig14.into(),
            fig14_paper: self.fig14_paper.into(),
            fig15: self.fig15.into(),
            support: self.support,
            block_lateral: self.block_lateral,
            policy_index,
            learned: self.learned,
            vs_handcoded: self.vs_handcoded,
            vs_forward: self.vs_forward,
            vs_shuffled: self.vs_shuffled,
        }
    }
}

fn policy_for(bytes: &[u8], game: &GameConfig) -> TaskResult<Policy> {
    let policy = Policy::from_bytes(bytes)?;
    policy.validate_for(game)?;
    Ok(policy)
}

/// Evaluates the replica seeded `seed` of the finished study `manifest` (its `config.json` text) as
/// `cargo xtask study` does: its policy (`policy.bin` bytes) and the two controls, paired with the
/// interceptor on the first `trials` seeds of `range`, and its learning trends from `trials_csv` (its
/// `trials.csv` text). Returns the study row as JSON (the interceptor is played by every such task:
/// the price of tasks that share nothing).
#[pyfunction]
#[pyo3(signature = (manifest, seed, policy, trials_csv, range = "reporting", trials = 1000, threads = 1))]
#[allow(clippy::too_many_arguments)]
pub fn study_replica(
    py: Python<'_>,
    manifest: &str,
    seed: u64,
    policy: Vec<u8>,
    trials_csv: &str,
    range: &str,
    trials: u64,
    threads: usize,
) -> PyResult<String> {
    Ok(py.detach(|| replica_row(manifest, seed, &policy, trials_csv, range, trials, threads))?)
}

fn replica_row(
    manifest: &str,
    seed: u64,
    policy: &[u8],
    trials_csv: &str,
    range: &str,
    trials: u64,
    threads: usize,
) -> TaskResult<String> {
    check_threads(threads)?;
    let manifest = parse_manifest(manifest)?;
    let seeds = range_seeds(range, trials)?;
    let game = manifest.config.game.clone();
    let policy = policy_for(policy, &game)?;
    let curve = curve_of(trials_csv, game.max_steps)?;
    let mut baseline = StudyBaseline::new(game, seeds, threads)?;
    let study = baseline.study(seed, &policy, &curve)?;
    to_json("a study row", &StudyRow::of(&study))
}

/// The study's report from its replicas' rows (JSON from [`study_replica`], in the manifest's seed
/// order) and policies (`policy.bin` bytes, same order): `(printed text, study.md, study.csv)` as
/// `cargo xtask study RUN --range R --trials N` prints and writes them, `run` being the run folder as
/// that command was given it. Plays the interceptor once more, for the summary's baseline.
#[pyfunction]
#[pyo3(signature = (run, manifest, rows, policies, range = "reporting", trials = 1000, threads = 1))]
#[allow(clippy::too_many_arguments)]
pub fn study_report(
    py: Python<'_>,
    run: &str,
    manifest: &str,
    rows: Vec<String>,
    policies: Vec<Vec<u8>>,
    range: &str,
    trials: u64,
    threads: usize,
) -> PyResult<(String, String, String)> {
    Ok(py.detach(|| report_files(run, manifest, &rows, &policies, range, trials, threads))?)
}

fn report_files(
    run: &str,
    manifest: &str,
    rows: &[String],
    policies: &[Vec<u8>],
    range: &str,
    trials: u64,
    threads: usize,
) -> TaskResult<(String, String, String)> {
    check_threads(threads)?;
    let manifest = parse_manifest(manifest)?;
    let seeds = range_seeds(range, trials)?;
    if rows.len() != manifest.seeds.len() || policies.len() != rows.len() {
        return Err(StudyTaskError::Invalid(format!(
            "{} rows and {} policies for the study's {} replicas",
            rows.len(),
            policies.len(),
            manifest.seeds.len()
        )));
    }
    let game = manifest.config.game.clone();
    let mut distinct: Vec<Policy> = Vec::new();
    let mut studies = Vec::with_capacity(rows.len());
    for ((row, policy), &seed) in rows.iter().zip(policies).zip(&manifest.seeds) {
        let row: StudyRow = from_json("a study row", row)?;
        if row.seed != seed {
            return Err(StudyTaskError::Invalid(format!(
                "the row of replica {} is in the place of replica {seed}",
                row.seed
            )));
        }
        // Order of first appearance, as the local study numbers its policies.
        let policy = policy_for(policy, &game)?;
        let index = match distinct.iter().position(|p| *p == policy) {
            Some(i) => i,
            None => {
                distinct.push(policy);
                distinct.len() - 1
            }
        };
        studies.push(row.into_study(index));
    }
    let baseline = StudyBaseline::new(game, seeds.clone(), threads)?;
    let summary = StudySummary::new(&baseline, &studies)?;
    let table = study_table(&studies)?;
    let summary_md = study_summary_markdown(&summary);
    let text = format!("{}\n{summary_md}", table.to_text());
    let heading = format!(
        "Study of {run}: {} replica(s), {trials} evaluation trials per blocker on the {} seed range \
         ({}..{}).\n\n",
        studies.len(),
        range_label(range),
        seeds.start,
        seeds.end
    );
    let markdown = heading + &table.to_markdown() + "\n" + &summary_md;
    Ok((text, markdown, table.to_csv()))
}

fn probe_members(family: &str) -> TaskResult<Vec<(String, InterceptorVariant)>> {
    match family {
        "neighbours" => Ok(InterceptorVariant::family()),
        "combinations" => Ok(InterceptorVariant::combinations()),
        other => Err(StudyTaskError::Invalid(format!(
            "family must be neighbours or combinations, got `{other}`"
        ))),
    }
}

/// Names of the blockers of a probe family (`"neighbours"` or `"combinations"`, as
/// `cargo xtask probe --family`), the interceptor first.
#[pyfunction]
pub fn probe_family(family: &str) -> PyResult<Vec<String>> {
    Ok(probe_members(family)?
        .into_iter()
        .map(|(name, _)| name)
        .collect())
}

/// Plays member `index` of the probe `family` on the first `trials` seeds of `range` in the default
/// game; returns its trials as JSON (pair them with [`probe_report`]).
#[pyfunction]
#[pyo3(signature = (family, index, range = "tuning", trials = 1000, threads = 1))]
pub fn probe_candidate(
    py: Python<'_>,
    family: &str,
    index: usize,
    range: &str,
    trials: u64,
    threads: usize,
) -> PyResult<String> {
    Ok(py.detach(|| candidate_trials(family, index, range, trials, threads))?)
}

fn candidate_trials(
    family: &str,
    index: usize,
    range: &str,
    trials: u64,
    threads: usize,
) -> TaskResult<String> {
    check_threads(threads)?;
    let members = probe_members(family)?;
    let seeds = range_seeds(range, trials)?;
    let Some(&(_, variant)) = members.get(index) else {
        return Err(StudyTaskError::Invalid(format!(
            "the {family} family has {} members, no index {index}",
            members.len()
        )));
    };
    let game = GameConfig::default();
    let results = play_brains(&game, seeds, threads, &|| {
        Ok(Box::new(VariantBlocker::new(variant, &game)?) as Box<dyn BlockerBrain>)
    })?;
    to_json("probe trials", &results)
}

/// Rows of a probe: each member's results (JSON from [`probe_candidate`], in family order) as an
/// evaluation row and paired with the first member, as `polo_lab::study::probe` gives them.
fn probe_rows(
    members: &[(String, InterceptorVariant)],
    results: &[Vec<TrialResult>],
) -> TaskResult<Vec<(EvalRow, PairedComparison)>> {
    let (Some((reference_name, _)), Some(reference)) = (members.first(), results.first()) else {
        return Err(StudyTaskError::Invalid(
            "a probe needs its reference".into(),
        ));
    };
    members
        .iter()
        .zip(results)
        .map(|((name, _), played)| {
            Ok((
                EvalRow::from_results(name, played)?,
                PairedComparison::new(name, played, reference_name, reference)?,
            ))
        })
        .collect()
}

/// The probe's tables from every member's trials (JSON from [`probe_candidate`], in family order):
/// `(printed text, markdown)` as `cargo xtask probe --family F --range R --trials N` prints them and
/// writes them to `--out`.
#[pyfunction]
#[pyo3(signature = (family, results, range = "tuning", trials = 1000))]
pub fn probe_report(
    family: &str,
    results: Vec<String>,
    range: &str,
    trials: u64,
) -> PyResult<(String, String)> {
    Ok(probe_tables(family, &results, range, trials)?)
}

fn probe_tables(
    family: &str,
    results: &[String],
    range: &str,
    trials: u64,
) -> TaskResult<(String, String)> {
    let members = probe_members(family)?;
    let seeds = range_seeds(range, trials)?;
    if results.len() != members.len() {
        return Err(StudyTaskError::Invalid(format!(
            "{} results for the {family} family's {} members",
            results.len(),
            members.len()
        )));
    }
    let played = results
        .iter()
        .map(|r| from_json::<Vec<TrialResult>>("probe trials", r))
        .collect::<TaskResult<Vec<_>>>()?;
    if let Some(bad) = played
        .iter()
        .find(|p| p.len() as u64 != trials || p.iter().zip(seeds.clone()).any(|(t, s)| t.seed != s))
    {
        return Err(StudyTaskError::Invalid(format!(
            "a member's {} trials are not the {trials} seeds {}..{}",
            bad.len(),
            seeds.start,
            seeds.end
        )));
    }
    let rows = probe_rows(&members, &played)?;
    let evals: Vec<EvalRow> = rows.iter().map(|(row, _)| row.clone()).collect();
    let pairs: Vec<PairedComparison> = rows.iter().skip(1).map(|(_, p)| p.clone()).collect();
    let (rows_table, pairs_table) = (eval_table(&evals)?, paired_table(&pairs)?);
    let family_label = range_label(family);
    let text = format!("{}\n{}", rows_table.to_text(), pairs_table.to_text());
    let markdown = format!(
        "Interceptor {family_label}, {trials} trials per blocker on the {} seed range ({}..{}).\n\n{}\n{}",
        range_label(range),
        seeds.start,
        seeds.end,
        rows_table.to_markdown(),
        pairs_table.to_markdown()
    );
    Ok((text, markdown))
}

/// Plays the learned blocker of `policy` (the bytes of a `policy.bin`) greedily once per scenario seed
/// of `seeds`, in a game of `max_steps` control steps; returns per seed `(seed, goal_step, reward)`
/// (`goal_step` `None` when defended), in the order of `seeds`: one candidate of a policy-search
/// generation.
#[pyfunction]
#[pyo3(signature = (policy, seeds, max_steps = 3000, threads = 1))]
pub fn evaluate_policy(
    py: Python<'_>,
    policy: Vec<u8>,
    seeds: Vec<u64>,
    max_steps: u32,
    threads: usize,
) -> PyResult<Vec<(u64, Option<u32>, f64)>> {
    Ok(py.detach(|| policy_trials(&policy, &seeds, max_steps, threads))?)
}

fn policy_trials(
    policy: &[u8],
    seeds: &[u64],
    max_steps: u32,
    threads: usize,
) -> TaskResult<Vec<(u64, Option<u32>, f64)>> {
    check_threads(threads)?;
    if seeds.is_empty() {
        return Err(StudyTaskError::Invalid(
            "seeds must hold at least one scenario".into(),
        ));
    }
    let game = game_with(max_steps)?;
    let policy = policy_for(policy, &game)?;
    let mut results = Vec::with_capacity(seeds.len());
    for run in consecutive_runs(seeds) {
        let played = play(&game, BlockerKind::Learned, Some(&policy), run, threads)?;
        results.extend(
            played
                .into_iter()
                .map(|t| (t.seed, t.goal_step, t.total_reward)),
        );
    }
    Ok(results)
}

/// `seeds` cut into ranges of consecutive seeds, in order (a trial depends only on its seed, so the
/// cut changes nothing but how many calls play them).
fn consecutive_runs(seeds: &[u64]) -> Vec<Range<u64>> {
    let mut runs: Vec<Range<u64>> = Vec::new();
    for &seed in seeds {
        match runs.last_mut() {
            Some(run) if run.end == seed && seed != u64::MAX => run.end += 1,
            _ => runs.push(seed..seed.saturating_add(1)),
        }
    }
    runs
}

/// Writes `bytes` to `path` atomically (a temporary file beside it, then a rename), so a reader never
/// sees half a file.
#[pyfunction]
pub fn write_atomic(path: PathBuf, bytes: Vec<u8>) -> PyResult<()> {
    rl::checked::write_atomic(&path, &bytes).map_err(|e| to_py(StrategyError::from(e)))
}

/// The folder a run's replica lives in: `seed-<s>/` when the run has several, else the run folder.
#[pyfunction]
pub fn replica_dir(run: PathBuf, manifest: &str, seed: u64) -> PyResult<PathBuf> {
    let manifest = parse_manifest(manifest)?;
    if !manifest.seeds.contains(&seed) {
        return Err(StudyTaskError::Invalid(format!(
            "seed {seed} is not a replica of the run (seeds {:?})",
            manifest.seeds
        ))
        .into());
    }
    Ok(replica_path(&run, &manifest, seed))
}

fn replica_path(run: &Path, manifest: &RunManifest, seed: u64) -> PathBuf {
    if manifest.seeds.len() == 1 {
        run.to_path_buf()
    } else {
        run.join(polo_lab::run_folder::replica_dir_name(seed))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn probe_rows_are_the_library_probe() {
        let members = InterceptorVariant::family();
        let members = &members[..3];
        let seeds = range_seeds("tuning", 4).unwrap();
        let game = GameConfig {
            max_steps: 200,
            ..GameConfig::default()
        };
        let played: Vec<Vec<TrialResult>> = members
            .iter()
            .map(|&(_, variant)| {
                play_brains(&game, seeds.clone(), 1, &|| {
                    Ok(Box::new(VariantBlocker::new(variant, &game)?) as Box<dyn BlockerBrain>)
                })
                .unwrap()
            })
            .collect();
        let ours = probe_rows(members, &played).unwrap();
        let library = polo_lab::study::probe(&game, members, seeds, 2, &|_| {}).unwrap();
        assert_eq!(ours.len(), library.len());
        for ((row, pair), lib) in ours.iter().zip(&library) {
            assert_eq!(row, &lib.row);
            assert_eq!(pair, &lib.vs_interceptor);
        }
    }

    #[test]
    fn consecutive_seeds_are_grouped_in_order() {
        assert_eq!(
            consecutive_runs(&[5, 6, 7, 2, 3, 9]),
            vec![5..8, 2..4, 9..10]
        );
        assert_eq!(consecutive_runs(&[4, 4]), vec![4..5, 4..5]);
    }

    #[test]
    fn manifests_are_deterministic_and_checked() {
        let a = build_manifest(
            vec![3, 1],
            5,
            100,
            "default",
            "paper",
            Some(false),
            None,
            None,
        )
        .unwrap();
        let b = build_manifest(
            vec![1, 3],
            5,
            100,
            "default",
            "paper",
            Some(false),
            None,
            None,
        )
        .unwrap();
        assert_eq!(a, b);
        let manifest = parse_manifest(&a).unwrap();
        assert_eq!(manifest.seeds, vec![1, 3]);
        assert!(manifest.config.search.is_none());
        assert!(!manifest.run_id.is_empty());
        let other = build_manifest(
            vec![1, 3],
            6,
            100,
            "default",
            "paper",
            Some(false),
            None,
            None,
        )
        .unwrap();
        assert_ne!(parse_manifest(&other).unwrap().run_id, manifest.run_id);
        for bad in [
            build_manifest(vec![1, 1], 5, 100, "default", "paper", None, None, None),
            build_manifest(vec![], 5, 100, "default", "paper", None, None, None),
            build_manifest(vec![1], 1, 100, "default", "paper", None, None, None),
            build_manifest(vec![1], 5, 0, "default", "paper", None, None, None),
            build_manifest(vec![1], 5, 100, "loud", "paper", None, None, None),
            build_manifest(vec![1], 5, 100, "default", "sarsa", None, None, None),
            build_manifest(vec![1], 5, 100, "default", "paper", None, Some("{"), None),
            build_manifest(
                vec![1],
                5,
                100,
                "default",
                "paper",
                None,
                None,
                Some("a/b".into()),
            ),
        ] {
            assert!(bad.is_err(), "{bad:?}");
        }
    }

    #[test]
    fn bad_task_inputs_are_typed_errors() {
        let manifest = build_manifest(
            vec![1, 2],
            3,
            20,
            "default",
            "paper",
            Some(false),
            None,
            None,
        )
        .unwrap();
        assert!(matches!(
            replica_files(&manifest, 7, 1),
            Err(StudyTaskError::Invalid(_))
        ));
        assert!(replica_files(&manifest, 1, 0).is_err());
        assert!(matches!(
            policy_trials(b"not a policy", &[1], 100, 1),
            Err(StudyTaskError::Strategy(_))
        ));
        assert!(range_seeds("tuning", 0).is_err());
        assert!(range_seeds("sideways", 5).is_err());
        assert!(probe_members("cousins").is_err());
        assert!(candidate_trials("neighbours", 10_000, "tuning", 2, 1).is_err());
        assert!(probe_tables("neighbours", &["[]".into()], "tuning", 2).is_err());
    }
}
