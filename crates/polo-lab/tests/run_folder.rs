//! Run folders never lose, mix up or mislabel data: the manifest is written first, a fresh run refuses
//! another run's files, a resume refuses missing, foreign, renamed or differently configured
//! checkpoints, the folder is locked, and policies are checked against the game they drive.

use std::path::{Path, PathBuf};

use polo_lab::LabError;
use polo_lab::run_folder::{
    CONFIG_FILE, RunFolder, RunManifest, SELECTION_FILE, SelectionRecord, checkpoint_file_name,
    ensure_writable_dir,
};
use polo_lab::selection::PolicySearch;
use polo_lab::training::{TrainConfig, Trainer};
use rl::RlError;
use strategies::StrategyError;
use strategies::blocker::{Policy, Variant};
use strategies::game::GameConfig;

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("run-folder-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn config(trials: usize) -> TrainConfig {
    let game = GameConfig {
        max_steps: 30,
        ..GameConfig::default()
    };
    TrainConfig::new(game, trials, 1, Variant::Paper)
}

/// A run over seeds 1 and 2 whose replicas played `played` trials each, checkpointed (both, or only
/// the first when `both` is false).
fn interrupted_run(dir: &Path, played: usize, both: bool) -> RunManifest {
    let manifest = RunManifest::new(&config(4), &[1, 2]).unwrap();
    let folder = RunFolder::create(dir, manifest.clone(), false).unwrap();
    let mut trainers = manifest.trainers().unwrap();
    for trainer in &mut trainers {
        for _ in 0..played {
            trainer.run_trial().unwrap();
        }
    }
    let saved = if both { 2 } else { 1 };
    for trainer in &trainers[..saved] {
        folder.save_checkpoint(trainer).unwrap();
    }
    manifest
}

fn run_folder_reason(err: &LabError) -> String {
    match err.root() {
        LabError::RunFolder { problem, .. } => problem.to_string(),
        other => panic!("expected a run-folder error, got {other:?}"),
    }
}

#[test]
fn the_manifest_is_written_first_and_reads_back_exactly() {
    let dir = scratch("manifest");
    let manifest = RunManifest::new(&config(4), &[3, 5]).unwrap();
    let folder = RunFolder::create(&dir, manifest.clone(), false).unwrap();
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| !n.starts_with('.'))
        .collect();
    assert_eq!(names, vec![CONFIG_FILE.to_string()]);
    let back = RunManifest::read(&dir).unwrap();
    assert_eq!(back, manifest);
    back.validate().unwrap();
    assert_eq!(back.replicas.len(), 2);
    assert_eq!(back.config.seed, 3);
    // config.json still reads back as the first replica's configuration.
    let json = std::fs::read_to_string(dir.join(CONFIG_FILE)).unwrap();
    let as_config: TrainConfig = serde_json::from_str(&json).unwrap();
    assert_eq!(as_config, manifest.replica_config(3));
    drop(folder);
}

#[test]
fn duplicate_or_missing_seeds_are_refused() {
    assert!(RunManifest::new(&config(4), &[1, 2, 1]).is_err());
    assert!(RunManifest::new(&config(4), &[]).is_err());
}

#[test]
fn a_fresh_run_refuses_another_runs_files_unless_overwriting() {
    let dir = scratch("fresh");
    interrupted_run(&dir, 1, true);
    let err =
        RunFolder::create(&dir, RunManifest::new(&config(4), &[1, 2]).unwrap(), false).unwrap_err();
    let reason = run_folder_reason(&err);
    assert!(reason.contains("checkpoint-seed-1.bin"), "{reason}");
    assert!(reason.contains("--overwrite"), "{reason}");
    // With overwrite the stale checkpoints go, so they can never be resumed into this run.
    let manifest = RunManifest::new(&config(4), &[1, 2]).unwrap();
    let folder = RunFolder::create(&dir, manifest, true).unwrap();
    assert!(!dir.join(checkpoint_file_name(1)).exists());
    drop(folder);
    let err = RunFolder::resume(&dir).unwrap_err();
    assert!(run_folder_reason(&err).contains("missing"), "{err}");
}

#[test]
fn a_path_that_is_a_file_is_refused_with_its_path() {
    let dir = scratch("file");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("not-a-folder");
    std::fs::write(&file, b"x").unwrap();
    let err =
        RunFolder::create(&file, RunManifest::new(&config(4), &[1]).unwrap(), false).unwrap_err();
    assert!(err.to_string().contains("not-a-folder"), "{err}");
    let err = ensure_writable_dir(&file).unwrap_err();
    assert!(err.to_string().contains("not-a-folder"), "{err}");
    let err = ensure_writable_dir(&file.join("below")).unwrap_err();
    assert!(
        matches!(&err, LabError::Io { path, .. } if path.ends_with("below")),
        "{err}"
    );
}

#[test]
fn a_folder_in_use_is_refused() {
    let dir = scratch("lock");
    let folder =
        RunFolder::create(&dir, RunManifest::new(&config(4), &[1]).unwrap(), false).unwrap();
    let err = RunFolder::resume(&dir).unwrap_err();
    assert!(run_folder_reason(&err).contains("in use"), "{err}");
    drop(folder);
    // Released: now the resume gets as far as the missing checkpoint.
    let err = RunFolder::resume(&dir).unwrap_err();
    assert!(run_folder_reason(&err).contains("missing"), "{err}");
}

#[test]
fn a_partial_checkpoint_set_is_refused_naming_the_missing_seed() {
    let dir = scratch("partial");
    interrupted_run(&dir, 2, false);
    let err = RunFolder::resume(&dir).unwrap_err();
    let reason = run_folder_reason(&err);
    assert!(reason.contains("checkpoint-seed-2.bin"), "{reason}");
    assert!(!reason.contains("checkpoint-seed-1.bin"), "{reason}");
}

#[test]
fn a_checkpoint_of_another_run_is_refused() {
    let dir = scratch("stale");
    interrupted_run(&dir, 1, true);
    let other = scratch("stale-other");
    interrupted_run(&other, 2, true);
    std::fs::copy(
        other.join(checkpoint_file_name(2)),
        dir.join(checkpoint_file_name(2)),
    )
    .unwrap();
    let err = RunFolder::resume(&dir).unwrap_err();
    assert!(err.to_string().contains("checkpoint-seed-2.bin"), "{err}");
    assert!(run_folder_reason(&err).contains("belongs to run"), "{err}");
}

#[test]
fn a_renamed_checkpoint_is_refused() {
    let dir = scratch("renamed");
    interrupted_run(&dir, 1, true);
    std::fs::copy(
        dir.join(checkpoint_file_name(1)),
        dir.join(checkpoint_file_name(2)),
    )
    .unwrap();
    let err = RunFolder::resume(&dir).unwrap_err();
    assert!(
        run_folder_reason(&err).contains("replica of seed 1, not of seed 2"),
        "{err}"
    );
}

#[test]
fn a_checkpoint_with_another_configuration_is_refused() {
    let dir = scratch("config");
    let manifest = interrupted_run(&dir, 1, true);
    let other = Trainer::new(TrainConfig {
        seed: 2,
        ..config(9)
    })
    .unwrap();
    other
        .save_checkpoint(&dir.join(checkpoint_file_name(2)), &manifest.run_id)
        .unwrap();
    let err = RunFolder::resume(&dir).unwrap_err();
    assert!(
        run_folder_reason(&err).contains("another configuration"),
        "{err}"
    );
}

#[test]
fn a_checkpoint_of_no_replica_and_an_edited_manifest_are_refused() {
    let dir = scratch("stray");
    interrupted_run(&dir, 1, true);
    std::fs::copy(
        dir.join(checkpoint_file_name(1)),
        dir.join(checkpoint_file_name(9)),
    )
    .unwrap();
    let err = RunFolder::resume(&dir).unwrap_err();
    assert!(
        run_folder_reason(&err).contains("checkpoint-seed-9.bin"),
        "{err}"
    );

    let dir = scratch("edited");
    interrupted_run(&dir, 1, true);
    let path = dir.join(CONFIG_FILE);
    let json = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, json.replace("\"trials\": 4", "\"trials\": 5")).unwrap();
    let err = RunFolder::resume(&dir).unwrap_err();
    assert!(err.to_string().contains("digest"), "{err}");
    assert!(err.to_string().contains(CONFIG_FILE), "{err}");
}

#[test]
fn a_complete_set_resumes_bit_identically_and_a_finished_run_cannot_resume() {
    let whole = scratch("whole");
    let manifest = RunManifest::new(&config(4), &[1, 2]).unwrap();
    let mut reference = manifest.trainers().unwrap();
    for trainer in &mut reference {
        trainer.run_to_end(&mut |_| {}).unwrap();
    }
    drop(whole);

    let dir = scratch("resume");
    interrupted_run(&dir, 2, true);
    let (mut folder, mut trainers) = RunFolder::resume(&dir).unwrap();
    for (trainer, reference) in trainers.iter_mut().zip(&reference) {
        assert_eq!(trainer.history().len(), 2);
        trainer.run_to_end(&mut |_| {}).unwrap();
        assert_eq!(trainer.history(), reference.history());
        assert_eq!(trainer.policy().unwrap(), reference.policy().unwrap());
    }
    folder.finish(&trainers).unwrap();
    assert!(!dir.join(checkpoint_file_name(1)).exists());
    assert!(dir.join("seed-2").join("policy.bin").exists());
    assert!(RunManifest::read(&dir).unwrap().finished);
    drop(folder);
    let err = RunFolder::resume(&dir).unwrap_err();
    assert!(run_folder_reason(&err).contains("finished"), "{err}");
}

#[test]
fn policies_are_checked_against_the_game_and_bounded_in_size() {
    let dir = scratch("policy");
    std::fs::create_dir_all(&dir).unwrap();
    let game = GameConfig::default();
    let mut trainer = Trainer::new(config(2)).unwrap();
    trainer.run_trial().unwrap();
    let policy = trainer.policy().unwrap();
    policy.validate_for(&game).unwrap();

    let mut mirrored = policy.clone();
    mirrored.gate.x = -mirrored.gate.x;
    let path = dir.join("mirrored.bin");
    mirrored.save(&path).unwrap();
    Policy::load(&path).unwrap();
    let err = Policy::load_for(&path, &game).unwrap_err();
    assert!(err.to_string().contains("mirrored.bin"), "{err}");
    assert!(err.to_string().contains("gate"), "{err}");

    let mut bad_peaks = policy.clone();
    bad_peaks.state.x_peaks[1] = f64::NAN;
    let path = dir.join("nan-peaks.bin");
    bad_peaks.save(&path).unwrap();
    let err = Policy::load(&path).unwrap_err();
    assert!(err.to_string().contains("nan-peaks.bin"), "{err}");

    let big = dir.join("big.bin");
    std::fs::write(&big, vec![0u8; (64 << 20) + 1]).unwrap();
    let err = Policy::load(&big).unwrap_err();
    assert!(
        matches!(&err, StrategyError::Rl(e) if matches!(e.root(), RlError::TooLarge { .. })),
        "{err}"
    );
    std::fs::remove_file(&big).unwrap();
    if Path::new("/dev/zero").exists() {
        let err = Policy::load(Path::new("/dev/zero")).unwrap_err();
        assert!(err.to_string().contains("/dev/zero"), "{err}");
    }
}

#[test]
fn the_game_validates_its_reward_and_a_bad_one_never_reaches_a_run() {
    let mut game = GameConfig::default();
    game.reward.goal = f64::NAN;
    let err = game.validate().unwrap_err();
    assert!(err.to_string().contains("reward.goal"), "{err}");
    let cfg = TrainConfig::new(game, 4, 1, Variant::Paper);
    assert!(RunManifest::new(&cfg, &[1]).is_err());
}

/// A finished run with a policy selection writes what it measured beside each replica's policy, and
/// reads it back exactly; a run without one writes no such file. A corrupt record is a typed error
/// naming the file.
#[test]
fn a_finished_run_records_its_policy_selection() {
    let dir = scratch("selection");
    let mut cfg = config(3);
    cfg.search = Some(PolicySearch {
        scenarios: 6,
        confirm: 4,
        confirm_max: 0,
        z: 0.0,
        ..PolicySearch::default()
    });
    let manifest = RunManifest::new(&cfg, &[1, 2]).unwrap();
    let mut folder = RunFolder::create(&dir, manifest.clone(), false).unwrap();
    let mut trainers = manifest.trainers().unwrap();
    for trainer in &mut trainers {
        trainer.run_to_end(&mut |_| {}).unwrap();
    }
    folder.finish(&trainers).unwrap();
    for (trainer, sub) in trainers.iter().zip(["seed-1", "seed-2"]) {
        let record = SelectionRecord::read(&dir.join(sub).join(SELECTION_FILE)).unwrap();
        assert_eq!(record.seed, trainer.config().seed);
        assert_eq!(Some(&record.selection), trainer.selection());
        assert_eq!(record.midway, None);
        assert_eq!(record.selection.scenarios, 6);
    }
    // The top level is the first replica's.
    let top = SelectionRecord::read(&dir.join(SELECTION_FILE)).unwrap();
    assert_eq!(top.seed, 1);
    drop(folder);
    // A selection record is a run file: a fresh run refuses it unless overwriting, which removes it.
    std::fs::remove_file(dir.join(CONFIG_FILE)).unwrap();
    std::fs::remove_dir_all(dir.join("seed-1")).unwrap();
    std::fs::remove_dir_all(dir.join("seed-2")).unwrap();
    for name in ["policy.bin", "trials.csv"] {
        let _ = std::fs::remove_file(dir.join(name));
    }
    let err = RunFolder::create(&dir, manifest.clone(), false).unwrap_err();
    assert!(run_folder_reason(&err).contains(SELECTION_FILE), "{err}");
    let figure_only = scratch("figure-only");
    std::fs::create_dir_all(&figure_only).unwrap();
    std::fs::write(figure_only.join("fig14-paper.svg"), b"<svg/>").unwrap();
    let err = RunFolder::create(&figure_only, manifest.clone(), false).unwrap_err();
    assert!(run_folder_reason(&err).contains("fig14-paper.svg"), "{err}");
    drop(RunFolder::create(&figure_only, manifest.clone(), true).unwrap());
    assert!(!figure_only.join("fig14-paper.svg").exists());

    let path = dir.join("corrupt-selection.json");
    std::fs::write(&path, b"{\"seed\": 1, \"selection\": ").unwrap();
    let err = SelectionRecord::read(&path).unwrap_err();
    assert!(err.to_string().contains("corrupt-selection.json"), "{err}");

    let plain = scratch("no-selection");
    let mut cfg = config(3);
    cfg.search = None;
    let manifest = RunManifest::new(&cfg, &[1]).unwrap();
    let mut folder = RunFolder::create(&plain, manifest.clone(), false).unwrap();
    let mut trainers = manifest.trainers().unwrap();
    trainers[0].run_to_end(&mut |_| {}).unwrap();
    folder.finish(&trainers).unwrap();
    assert!(trainers[0].selection().is_none());
    assert!(!plain.join(SELECTION_FILE).exists());
}
