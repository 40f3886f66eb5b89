//! The training run folder: every file name, the manifest (`config.json`), the lock, the checkpoints,
//! and the checks that keep a run from losing, mixing up or mislabelling data.
//!
//! | file | written |
//! |---|---|
//! | `config.json` ([`RunManifest`]) | first, before any trial: the configuration, the seeds, a digest of each replica's configuration, the run id; rewritten with `finished: true` at the end |
//! | `checkpoint-seed-<s>.bin` | every N trials and on a stop signal; removed at the end |
//! | `policy.bin` | at the end, per replica (`seed-<s>/` when several; the top level is the first seed's) |
//! | `.lock` | held (an OS file lock) while a process trains in the folder |
//!
//! A fresh run refuses a folder holding another run's files unless told to overwrite them; a resumed
//! run refuses unless every seed of the manifest has its checkpoint, each checkpoint names that seed,
//! carries the manifest's run id and has the manifest's configuration.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::{Deserialize, Serialize};

use crate::error::{LabError, RunFolderProblem};
use crate::selection::PolicySelection;
use crate::training::{TrainConfig, Trainer};

/// The manifest and configuration of a run.
pub const CONFIG_FILE: &str = "config.json";
/// The learned policy of a replica.
pub const POLICY_FILE: &str = "policy.bin";
/// What the policy selection of a replica measured and adopted (JSON of [`SelectionRecord`]), when
/// the run has a selection.
pub const SELECTION_FILE: &str = "selection.json";
/// The lock held while a process trains in the folder.
pub const LOCK_FILE: &str = ".lock";
/// Format of [`RunManifest`] written by this build.
pub const MANIFEST_FORMAT: u32 = 1;
/// Largest manifest read (bytes).
const MAX_MANIFEST_LEN: u64 = 16 << 20;
/// Files and folders of a finished run besides the checkpoints (the trial table and figures are
/// written by the report crate under these names).
const RUN_FILES: [&str; 7] = [
    CONFIG_FILE,
    POLICY_FILE,
    SELECTION_FILE,
    "trials.csv",
    "fig14.svg",
    "fig14-paper.svg",
    "fig15.svg",
];

/// File name of the checkpoint of the replica seeded `seed`.
pub fn checkpoint_file_name(seed: u64) -> String {
    format!("checkpoint-seed-{seed}.bin")
}

/// Folder (inside the run folder) of the replica seeded `seed` when a run has several.
pub fn replica_dir_name(seed: u64) -> String {
    format!("seed-{seed}")
}

/// The seed of a checkpoint file name, if it is one.
fn checkpoint_seed(name: &str) -> Option<Result<u64, String>> {
    let middle = name
        .strip_prefix("checkpoint-seed-")?
        .strip_suffix(".bin")?;
    Some(middle.parse().map_err(|_| name.to_owned()))
}

/// Checks a run's seeds: at least one, none twice.
pub fn check_seeds(seeds: &[u64]) -> Result<(), LabError> {
    if seeds.is_empty() {
        return Err(LabError::Empty {
            what: "the run's seed list",
        });
    }
    let mut sorted = seeds.to_vec();
    sorted.sort_unstable();
    if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
        return Err(LabError::DuplicateSeed { seed: w[0] });
    }
    Ok(())
}

/// One replica of a run as the manifest records it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ReplicaRecord {
    /// The replica's seed.
    pub seed: u64,
    /// FNV-1a 64 digest (hex) of the replica's exact configuration (its bincode image).
    pub config_digest: String,
}

/// `config.json`: what a run is (the configuration of its first replica, flattened at the top level
/// so the file reads back as a [`TrainConfig`]), which replicas it has and which run it is.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunManifest {
    /// Manifest format ([`MANIFEST_FORMAT`]; 0 for folders written before manifests).
    #[serde(default)]
    pub format: u32,
    /// Unique id of the run; every checkpoint of the run carries it.
    #[serde(default)]
    pub run_id: String,
    /// The replicas' seeds, in replica order (no duplicates).
    pub seeds: Vec<u64>,
    /// One record per seed.
    #[serde(default)]
    pub replicas: Vec<ReplicaRecord>,
    /// Whether every replica finished and its outputs were written.
    #[serde(default)]
    pub finished: bool,
    /// The configuration (of the first replica: the replicas differ only by seed).
    #[serde(flatten)]
    pub config: TrainConfig,
}

impl RunManifest {
    /// The manifest of a new run of `config` over `seeds`, with a fresh run id.
    pub fn new(config: &TrainConfig, seeds: &[u64]) -> Result<Self, LabError> {
        check_seeds(seeds)?;
        config.validate()?;
        let config = TrainConfig {
            seed: seeds[0],
            ..config.clone()
        };
        let mut manifest = Self {
            format: MANIFEST_FORMAT,
            run_id: new_run_id(),
            seeds: seeds.to_vec(),
            replicas: Vec::new(),
            finished: false,
            config,
        };
        manifest.replicas = seeds
            .iter()
            .map(|&seed| {
                Ok(ReplicaRecord {
                    seed,
                    config_digest: config_digest(&manifest.replica_config(seed))?,
                })
            })
            .collect::<Result<_, LabError>>()?;
        Ok(manifest)
    }

    /// The configuration of the replica seeded `seed`.
    pub fn replica_config(&self, seed: u64) -> TrainConfig {
        TrainConfig {
            seed,
            ..self.config.clone()
        }
    }

    /// Fresh trainers, one per seed, in replica order.
    pub fn trainers(&self) -> Result<Vec<Trainer>, LabError> {
        self.seeds
            .iter()
            .map(|&seed| Trainer::new(self.replica_config(seed)))
            .collect()
    }

    /// Checks the manifest's own consistency: format, seeds, one record per seed with the digest of
    /// that replica's configuration.
    pub fn validate(&self) -> Result<(), LabError> {
        if self.format != MANIFEST_FORMAT {
            return Err(LabError::Version {
                what: "manifest",
                found: self.format,
                expected: MANIFEST_FORMAT,
                hint: "; a folder written before manifests cannot be resumed",
            });
        }
        check_seeds(&self.seeds)?;
        let recorded: Vec<u64> = self.replicas.iter().map(|r| r.seed).collect();
        if recorded != self.seeds {
            return Err(LabError::ReplicaRecords {
                recorded,
                seeds: self.seeds.clone(),
            });
        }
        for record in &self.replicas {
            if config_digest(&self.replica_config(record.seed))? != record.config_digest {
                return Err(LabError::DigestMismatch { seed: record.seed });
            }
        }
        Ok(())
    }

    /// The manifest as written to `config.json`.
    pub fn to_json(&self) -> Result<String, LabError> {
        serde_json::to_string_pretty(self)
            .map(|s| s + "\n")
            .map_err(|e| LabError::Encode {
                what: "manifest",
                source: Box::new(e),
            })
    }

    /// Reads `config.json` of the run folder `dir` (typed; errors name the file).
    pub fn read(dir: &Path) -> Result<Self, LabError> {
        let path = dir.join(CONFIG_FILE);
        let bytes = rl::checked::read_bounded(&path, MAX_MANIFEST_LEN, "run manifest")?;
        serde_json::from_slice(&bytes).map_err(|e| {
            LabError::Decode {
                what: "run manifest",
                source: e,
            }
            .in_file(&path)
        })
    }
}

/// FNV-1a 64 digest (16 hex digits) of a configuration's exact bincode image.
pub fn config_digest(config: &TrainConfig) -> Result<String, LabError> {
    let bytes =
        bincode::serde::encode_to_vec(config, bincode::config::standard()).map_err(|e| {
            LabError::Encode {
                what: "training configuration",
                source: Box::new(e),
            }
        })?;
    Ok(format!("{:016x}", rl::checked::fnv1a64(&bytes)))
}

/// A run id unique across processes and time: a digest of the clock, the process id and a counter
/// (it names the run; it never reaches a decision).
fn new_run_id() -> String {
    static RUNS: AtomicU64 = AtomicU64::new(0);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let call = RUNS.fetch_add(1, Ordering::Relaxed);
    let text = format!("{nanos}-{}-{call}", std::process::id());
    format!("{:016x}", rl::checked::fnv1a64(text.as_bytes()))
}

/// A run folder in use by this process: it holds the folder's lock until dropped.
#[derive(Debug)]
pub struct RunFolder {
    dir: PathBuf,
    manifest: RunManifest,
    _lock: fs::File,
}

fn folder_error(dir: &Path, problem: RunFolderProblem) -> LabError {
    LabError::run_folder(dir, problem)
}

fn io_error(path: &Path, source: std::io::Error) -> LabError {
    LabError::io(path, source)
}

impl RunFolder {
    /// Starts a new run in `dir` (created if needed): takes the lock, refuses a folder holding another
    /// run's files unless `overwrite` (then removes them), and writes the manifest before anything else.
    pub fn create(dir: &Path, manifest: RunManifest, overwrite: bool) -> Result<Self, LabError> {
        manifest.validate()?;
        if dir.exists() && !dir.is_dir() {
            return Err(folder_error(dir, RunFolderProblem::NotAFolder));
        }
        fs::create_dir_all(dir).map_err(|e| io_error(dir, e))?;
        let lock = lock(dir)?;
        let foreign = run_files_in(dir)?;
        if !foreign.is_empty() {
            if !overwrite {
                return Err(folder_error(
                    dir,
                    RunFolderProblem::ForeignFiles { files: foreign },
                ));
            }
            remove_run_files(dir, &foreign)?;
        }
        rl::checked::write_atomic(&dir.join(CONFIG_FILE), manifest.to_json()?.as_bytes())?;
        Ok(Self {
            dir: dir.to_path_buf(),
            manifest,
            _lock: lock,
        })
    }

    /// Reopens the interrupted run in `dir`: takes the lock, reads the manifest and loads one trainer
    /// per seed from its checkpoint, refusing (with an error naming the file or seed) a missing,
    /// foreign, renamed or differently configured checkpoint and a checkpoint of no replica.
    pub fn resume(dir: &Path) -> Result<(Self, Vec<Trainer>), LabError> {
        if !dir.is_dir() {
            return Err(folder_error(dir, RunFolderProblem::NothingToResume));
        }
        let lock = lock(dir)?;
        let manifest = RunManifest::read(dir)?;
        manifest
            .validate()
            .map_err(|e| e.in_file(&dir.join(CONFIG_FILE)))?;
        if manifest.finished {
            return Err(folder_error(dir, RunFolderProblem::Finished));
        }
        check_no_stray_checkpoints(dir, &manifest)?;
        let missing: Vec<String> = manifest
            .seeds
            .iter()
            .filter(|&&s| !dir.join(checkpoint_file_name(s)).exists())
            .map(|&s| checkpoint_file_name(s))
            .collect();
        if !missing.is_empty() {
            return Err(folder_error(
                dir,
                RunFolderProblem::MissingCheckpoints { files: missing },
            ));
        }
        let trainers = manifest
            .replicas
            .iter()
            .map(|record| load_replica(dir, &manifest, record))
            .collect::<Result<Vec<_>, _>>()?;
        Ok((
            Self {
                dir: dir.to_path_buf(),
                manifest,
                _lock: lock,
            },
            trainers,
        ))
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The run's manifest.
    pub fn manifest(&self) -> &RunManifest {
        &self.manifest
    }

    /// Path of the checkpoint of the replica seeded `seed`.
    pub fn checkpoint_path(&self, seed: u64) -> PathBuf {
        self.dir.join(checkpoint_file_name(seed))
    }

    /// Saves the checkpoint of one replica (atomically, under a unique temporary name).
    pub fn save_checkpoint(&self, trainer: &Trainer) -> Result<PathBuf, LabError> {
        let seed = trainer.config().seed;
        if !self.manifest.seeds.contains(&seed) {
            return Err(folder_error(
                &self.dir,
                RunFolderProblem::NotAReplica { seed },
            ));
        }
        let path = self.checkpoint_path(seed);
        trainer.save_checkpoint(&path, &self.manifest.run_id)?;
        Ok(path)
    }

    /// The folders that receive the outputs of the replica seeded `seed`: the run folder for the first
    /// replica, and `seed-<s>/` (created) for every replica when the run has several.
    pub fn output_dirs(&self, seed: u64) -> Result<Vec<PathBuf>, LabError> {
        let mut dirs = Vec::new();
        if self.manifest.seeds.first() == Some(&seed) {
            dirs.push(self.dir.clone());
        }
        if self.manifest.seeds.len() > 1 {
            let sub = self.dir.join(replica_dir_name(seed));
            fs::create_dir_all(&sub).map_err(|e| io_error(&sub, e))?;
            dirs.push(sub);
        }
        Ok(dirs)
    }

    /// Ends a finished run: writes every replica's policy (and, when the run has a policy selection,
    /// what it measured: [`SELECTION_FILE`]), marks the manifest finished, then removes the
    /// checkpoints (the trial tables and figures are written by the caller beforehand).
    pub fn finish(&mut self, trainers: &[Trainer]) -> Result<(), LabError> {
        if let Some(t) = trainers.iter().find(|t| !t.finished()) {
            return Err(folder_error(
                &self.dir,
                RunFolderProblem::Unfinished {
                    seed: t.config().seed,
                },
            ));
        }
        for trainer in trainers {
            let policy = trainer.policy()?;
            let record = SelectionRecord::of(trainer);
            for dir in self.output_dirs(trainer.config().seed)? {
                policy.save(&dir.join(POLICY_FILE))?;
                if let Some(record) = &record {
                    record.write(&dir.join(SELECTION_FILE))?;
                }
            }
        }
        self.manifest.finished = true;
        rl::checked::write_atomic(
            &self.dir.join(CONFIG_FILE),
            self.manifest.to_json()?.as_bytes(),
        )?;
        for &seed in &self.manifest.seeds {
            let path = self.checkpoint_path(seed);
            match fs::remove_file(&path) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    return Err(io_error(&path, e));
                }
                _ => {}
            }
        }
        Ok(())
    }
}

/// The policy selection of one replica as [`SELECTION_FILE`] holds it: every candidate's wins and
/// paired gain on both looks, and what was adopted, so a run shows why its policy is what it is.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SelectionRecord {
    /// The replica's seed.
    pub seed: u64,
    /// The end-of-training selection.
    pub selection: PolicySelection,
    /// The midway selection, if the run had one.
    pub midway: Option<PolicySelection>,
}

impl SelectionRecord {
    /// The record of a finished `trainer`, `None` when it has no selection.
    pub fn of(trainer: &Trainer) -> Option<Self> {
        trainer.selection().map(|selection| Self {
            seed: trainer.config().seed,
            selection: selection.clone(),
            midway: trainer.midway_selection().cloned(),
        })
    }

    /// Writes the record as pretty JSON, atomically.
    pub fn write(&self, path: &Path) -> Result<(), LabError> {
        let json = serde_json::to_string_pretty(self).map_err(|e| LabError::Encode {
            what: "policy selection",
            source: Box::new(e),
        })?;
        rl::checked::write_atomic(path, (json + "\n").as_bytes())?;
        Ok(())
    }

    /// Reads a record written by [`Self::write`] (typed; errors name the file; at most 16 MiB).
    pub fn read(path: &Path) -> Result<Self, LabError> {
        let bytes = rl::checked::read_bounded(path, MAX_MANIFEST_LEN, "policy selection")?;
        serde_json::from_slice(&bytes).map_err(|e| {
            LabError::Decode {
                what: "policy selection",
                source: e,
            }
            .in_file(path)
        })
    }
}

/// Takes the folder's lock (released by the OS when the process ends, however it ends).
fn lock(dir: &Path) -> Result<fs::File, LabError> {
    let path = dir.join(LOCK_FILE);
    let file = fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(|e| io_error(&path, e))?;
    match file.try_lock() {
        Ok(()) => Ok(file),
        Err(fs::TryLockError::WouldBlock) => {
            Err(folder_error(dir, RunFolderProblem::Busy { lock: path }))
        }
        Err(fs::TryLockError::Error(e)) => Err(io_error(&path, e)),
    }
}

/// Names of the run files (the layout's files, checkpoints, replica folders) present in `dir`.
fn run_files_in(dir: &Path) -> Result<Vec<String>, LabError> {
    let mut found = Vec::new();
    for entry in fs::read_dir(dir).map_err(|e| io_error(dir, e))? {
        let name = entry
            .map_err(|e| io_error(dir, e))?
            .file_name()
            .to_string_lossy()
            .into_owned();
        let replica_dir = name
            .strip_prefix("seed-")
            .is_some_and(|s| s.parse::<u64>().is_ok());
        if RUN_FILES.contains(&name.as_str()) || checkpoint_seed(&name).is_some() || replica_dir {
            found.push(name);
        }
    }
    found.sort();
    Ok(found)
}

fn remove_run_files(dir: &Path, names: &[String]) -> Result<(), LabError> {
    for name in names {
        let path = dir.join(name);
        let removed = if path.is_dir() {
            fs::remove_dir_all(&path)
        } else {
            fs::remove_file(&path)
        };
        removed.map_err(|e| io_error(&path, e))?;
    }
    Ok(())
}

/// Refuses checkpoint files that belong to no replica of the manifest.
fn check_no_stray_checkpoints(dir: &Path, manifest: &RunManifest) -> Result<(), LabError> {
    for name in run_files_in(dir)? {
        match checkpoint_seed(&name) {
            Some(Ok(seed)) if manifest.seeds.contains(&seed) => {}
            Some(_) => {
                return Err(folder_error(
                    dir,
                    RunFolderProblem::StrayCheckpoint {
                        name,
                        seeds: manifest.seeds.clone(),
                    },
                ));
            }
            None => {}
        }
    }
    Ok(())
}

/// Loads the checkpoint of one replica and checks it against the manifest.
fn load_replica(
    dir: &Path,
    manifest: &RunManifest,
    record: &ReplicaRecord,
) -> Result<Trainer, LabError> {
    let path = dir.join(checkpoint_file_name(record.seed));
    let checkpoint = Trainer::load_checkpoint(&path)?;
    let refuse = |problem| Err(folder_error(&path, problem));
    if checkpoint.run_id != manifest.run_id {
        return refuse(RunFolderProblem::ForeignCheckpoint {
            found: checkpoint.run_id,
            expected: manifest.run_id.clone(),
        });
    }
    let seed = checkpoint.trainer.config().seed;
    if seed != record.seed {
        return refuse(RunFolderProblem::RenamedCheckpoint {
            found: seed,
            named: record.seed,
        });
    }
    let config = checkpoint.trainer.config();
    if config_digest(config)? != record.config_digest || *config != manifest.replica_config(seed) {
        return refuse(RunFolderProblem::ReconfiguredCheckpoint { seed });
    }
    Ok(checkpoint.trainer)
}

/// Creates `dir` if needed and checks that files can be written in it, so a task fails before its
/// work rather than after (errors name the folder).
pub fn ensure_writable_dir(dir: &Path) -> Result<(), LabError> {
    if dir.exists() && !dir.is_dir() {
        return Err(folder_error(dir, RunFolderProblem::NotAFolder));
    }
    fs::create_dir_all(dir).map_err(|e| io_error(dir, e))?;
    let probe = dir.join(format!(".write-probe.{}", std::process::id()));
    fs::write(&probe, b"").map_err(|e| io_error(dir, e))?;
    fs::remove_file(&probe).map_err(|e| io_error(&probe, e))
}
