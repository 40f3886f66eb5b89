//! Training is deterministic per seed: same seed, same history and policy; parallel replicas equal serial
//! ones; a checkpoint resumes bit-identically.

use polo_lab::LabError;
use polo_lab::evaluation::HELD_OUT_SEED_BASE;
use polo_lab::training::{TrainConfig, Trainer, train_replicas, training_trial_seed};
use rl::RlError;
use strategies::blocker::Variant;
use strategies::game::GameConfig;

/// Short trials and a policy selection on few scenarios keep these tests quick; determinism does not
/// depend on the trial length or the scenario count.
fn short_config(variant: Variant, seed: u64) -> TrainConfig {
    let game = GameConfig {
        max_steps: 400,
        ..GameConfig::default()
    };
    let mut config = TrainConfig::new(game, 6, seed, variant);
    if let Some(search) = &mut config.search {
        search.scenarios = 4;
    }
    config
}

fn run(cfg: &TrainConfig) -> Trainer {
    let mut trainer = Trainer::new(cfg.clone()).unwrap();
    trainer.run_to_end(&mut |_| {}).unwrap();
    trainer
}

#[test]
fn same_seed_gives_the_same_history_and_policy() {
    for variant in [Variant::Paper, Variant::FuzzyQ] {
        let a = run(&short_config(variant, 11));
        let b = run(&short_config(variant, 11));
        assert_eq!(a.history(), b.history(), "{variant:?}");
        assert_eq!(a.policy().unwrap(), b.policy().unwrap(), "{variant:?}");
        assert_eq!(a.learner().q_table(), b.learner().q_table(), "{variant:?}");
        assert!(
            a.policy().unwrap().rules() > 0,
            "{variant:?}: the learner visited no state"
        );
        let c = run(&short_config(variant, 12));
        assert_ne!(
            a.learner().q_table(),
            c.learner().q_table(),
            "{variant:?}: seeds should matter"
        );
    }
}

#[test]
fn parallel_replicas_equal_serial_runs() {
    let cfg = short_config(Variant::FuzzyQ, 0);
    let seeds = [3, 5, 8];
    let calls = std::sync::atomic::AtomicUsize::new(0);
    let parallel = train_replicas(&cfg, &seeds, 2, &|_, _| {
        calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    })
    .unwrap();
    assert_eq!(calls.into_inner(), seeds.len() * cfg.trials);
    let serial = train_replicas(&cfg, &seeds, 1, &|_, _| {}).unwrap();
    assert_eq!(parallel, serial);
    for (&seed, (policy, history)) in seeds.iter().zip(&parallel) {
        let alone = run(&TrainConfig {
            seed,
            ..cfg.clone()
        });
        assert_eq!(&alone.policy().unwrap(), policy);
        assert_eq!(alone.history(), history.as_slice());
    }
}

#[test]
fn a_checkpoint_resumes_bit_identically() {
    let cfg = short_config(Variant::Paper, 21);
    let whole = run(&cfg);

    let dir = std::env::temp_dir().join(format!("fishpolo-checkpoint-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("trainer.ckpt");
    let mut first = Trainer::new(cfg.clone()).unwrap();
    for _ in 0..3 {
        first.run_trial().unwrap();
    }
    first.save_checkpoint(&path, "run-a").unwrap();
    drop(first);
    let checkpoint = Trainer::load_checkpoint(&path).unwrap();
    assert_eq!(checkpoint.run_id, "run-a");
    let mut resumed = checkpoint.trainer;
    assert_eq!(resumed.history().len(), 3);
    resumed.run_to_end(&mut |_| {}).unwrap();
    assert_eq!(resumed.history(), whole.history());
    assert_eq!(resumed.policy().unwrap(), whole.policy().unwrap());
    assert_eq!(resumed.learner().q_table(), whole.learner().q_table());

    // A damaged checkpoint is an error, not a silently different run.
    let mut bytes = std::fs::read(&path).unwrap();
    let mid = bytes.len() / 2;
    bytes[mid] ^= 0x01;
    std::fs::write(&path, &bytes).unwrap();
    let err = Trainer::load_checkpoint(&path).unwrap_err();
    assert!(
        matches!(
            err,
            LabError::Rl(ref e) if matches!(e.root(), RlError::Corrupt(_))
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("trainer.ckpt"), "{err}");
    std::fs::write(&path, &bytes[..10]).unwrap();
    assert!(Trainer::load_checkpoint(&path).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn training_seeds_never_reach_the_held_out_range() {
    for run_seed in [0, 1, u64::MAX, 123_456_789] {
        for trial in 0..2000 {
            assert!(training_trial_seed(run_seed, trial) < HELD_OUT_SEED_BASE);
        }
    }
    // Distinct trials of a run get distinct seeds (no accidental repetition of starts).
    let mut seeds: Vec<u64> = (0..2000).map(|t| training_trial_seed(7, t)).collect();
    seeds.sort_unstable();
    seeds.dedup();
    assert!(seeds.len() > 1990);
}

#[test]
fn invalid_training_configs_are_rejected() {
    let mut cfg = short_config(Variant::Paper, 0);
    cfg.heading.speed_level = 99;
    assert!(Trainer::new(cfg).is_err());
    let mut cfg = short_config(Variant::Paper, 0);
    cfg.game.reward.goal = f64::NAN;
    assert!(Trainer::new(cfg).is_err());
}

#[test]
fn evaluation_does_not_depend_on_the_thread_count() {
    use polo_lab::evaluation::evaluate;
    use strategies::blocker::BlockerKind;
    let trainer = run(&short_config(Variant::Paper, 4));
    let policy = trainer.policy().unwrap();
    let game = &trainer.config().game;
    let seeds = HELD_OUT_SEED_BASE..HELD_OUT_SEED_BASE + 6;
    for kind in [BlockerKind::Random, BlockerKind::Learned] {
        let one = evaluate(game, kind, Some(&policy), seeds.clone(), 1).unwrap();
        let three = evaluate(game, kind, Some(&policy), seeds.clone(), 3).unwrap();
        assert_eq!(one, three, "{kind:?}");
        assert_eq!(one.trials, 6);
        assert_eq!(one.wins + one.defended, 6);
        assert!(one.ci95.0 <= one.win_rate && one.win_rate <= one.ci95.1);
    }
    assert!(evaluate(game, BlockerKind::Learned, None, seeds.clone(), 2).is_err());
    assert!(evaluate(game, BlockerKind::None, None, 5..5, 2).is_err());
}

#[test]
fn the_forward_prior_seeds_the_table() {
    let mut cfg = short_config(Variant::Paper, 0);
    cfg.learner.forward_prior = 0.5;
    let trainer = Trainer::new(cfg.clone()).unwrap();
    let q = trainer.learner().q_table();
    let forward = strategies::blocker::HeadingAction::Forward.index();
    for state in [0, 77, 5183] {
        for action in 0..5 {
            let want = if action == forward { 0.5 } else { 0.0 };
            assert_eq!(q.get(state, action).unwrap(), want);
        }
    }
    // Before any learning the greedy policy is FORWARD only where a state was visited: none yet.
    assert_eq!(trainer.policy().unwrap().rules(), 0);
    cfg.learner.forward_prior = f64::NAN;
    assert!(Trainer::new(cfg).is_err());
}
