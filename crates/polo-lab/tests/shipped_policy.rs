//! The shipped default policy is what its documented training run produces, byte for byte, and it
//! drives the default game.

use strategies::blocker::{BlockerKind, SHIPPED_POLICY_BYTES, shipped_policy};

use polo_lab::evaluation::play;
use polo_lab::shipped::shipped_train_config;
use polo_lab::training::Trainer;
use strategies::game::GameConfig;

#[test]
fn the_shipped_policy_loads_and_fits_the_default_game() {
    let policy = shipped_policy().unwrap();
    policy.validate_for(&GameConfig::default()).unwrap();
    assert!(policy.rules() > 1000, "{} rules", policy.rules());
    let seeds = 1_000_000..1_000_002;
    let game = GameConfig {
        max_steps: 300,
        ..GameConfig::default()
    };
    assert_eq!(
        play(&game, BlockerKind::Learned, Some(&policy), seeds, 1)
            .unwrap()
            .len(),
        2
    );
}

/// The full check: 1000 trials of the default configuration and its policy selection (2400 trials on
/// two threads; about 45 s on this 2-core machine with the optimised test profile) give exactly the
/// shipped file.
#[test]
fn retraining_reproduces_the_shipped_policy_bit_for_bit() {
    let mut trainer = Trainer::new(shipped_train_config()).unwrap();
    trainer.set_search_threads(2);
    trainer.run_to_end(&mut |_| {}).unwrap();
    let bytes = trainer.policy().unwrap().to_bytes().unwrap();
    assert_eq!(bytes.len(), SHIPPED_POLICY_BYTES.len());
    assert!(
        bytes == SHIPPED_POLICY_BYTES,
        "re-trained policy differs from the shipped file"
    );
}
