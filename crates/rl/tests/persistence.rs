//! Persistence: bit-exact round trips, and every damaged file is an error, never a panic.

use std::path::PathBuf;

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use rl::persist::{self, FORMAT_VERSION, HEADER_LEN, fnv1a64};
use rl::{Activation, Algorithm, Learner, LearnerConfig, RlError, Schedule, Transition};

/// A fresh, empty directory for one test.
fn scratch_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("rl-persist-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn trained(algorithm: Algorithm, states: usize, actions: usize, steps: usize) -> Learner {
    let config = LearnerConfig {
        states,
        actions,
        algorithm,
        alpha: Schedule::constant(0.3),
        ..LearnerConfig::default()
    };
    let mut learner = Learner::new(config).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(8);
    for step in 0..steps {
        let s = Activation::crisp(rng.random_range(0..states));
        let next = Activation::crisp(rng.random_range(0..states));
        let action = learner.act(&s, &mut rng).unwrap();
        let reward = rng.random::<f64>() - 0.3;
        learner
            .learn(&Transition::new(s, action, reward, next, step % 17 == 0))
            .unwrap();
        if step % 50 == 49 {
            learner.end_episode();
        }
    }
    learner
}

fn bits(learner: &Learner) -> Vec<u64> {
    let mut out: Vec<u64> = learner
        .q_table()
        .values()
        .iter()
        .map(|v| v.to_bits())
        .collect();
    out.extend(learner.q_table().visit_counts());
    if let Some(b) = learner.q_table_b() {
        out.extend(b.values().iter().map(|v| v.to_bits()));
        out.extend(b.visit_counts());
    }
    out
}

#[test]
fn save_then_load_is_bit_exact_and_continues_identically() {
    let dir = scratch_dir("round-trip");
    for algorithm in [Algorithm::QLearning, Algorithm::DoubleQ, Algorithm::FuzzyQ] {
        let original = trained(algorithm, 30, 5, 2000);
        let path = dir.join(format!("{algorithm:?}.rlq"));
        persist::save(&original, &path).unwrap();
        let loaded = persist::load(&path).unwrap();
        assert_eq!(bits(&loaded), bits(&original));
        assert_eq!(loaded.stats(), original.stats());
        assert_eq!(loaded.config(), original.config());
        assert_eq!(
            persist::to_bytes(&loaded).unwrap(),
            std::fs::read(&path).unwrap()
        );
        // The learner's own stream (double-Q coin) and counters come back too.
        let (mut a, mut b) = (original.clone(), loaded);
        let t = Transition::new(
            Activation::crisp(1),
            rl::Action::Crisp(2),
            1.0,
            Activation::crisp(3),
            false,
        );
        let t = if algorithm == Algorithm::FuzzyQ {
            Transition {
                action: rl::Action::Local(vec![2]),
                ..t
            }
        } else {
            t
        };
        for _ in 0..50 {
            assert_eq!(
                a.learn(&t).unwrap().to_bits(),
                b.learn(&t).unwrap().to_bits()
            );
        }
        assert_eq!(bits(&a), bits(&b));
    }
    // Atomic write leaves no temporary file behind.
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 3, "{names:?}");
}

#[test]
fn saving_over_an_existing_file_replaces_it() {
    let dir = scratch_dir("replace");
    let path = dir.join("learner.rlq");
    persist::save(&trained(Algorithm::QLearning, 4, 2, 10), &path).unwrap();
    let second = trained(Algorithm::QLearning, 6, 3, 10);
    persist::save(&second, &path).unwrap();
    assert_eq!(bits(&persist::load(&path).unwrap()), bits(&second));
}

#[test]
fn truncation_at_every_byte_is_an_error() {
    let bytes = persist::to_bytes(&trained(Algorithm::QLearning, 3, 2, 40)).unwrap();
    assert!(bytes.len() > HEADER_LEN);
    for len in 0..bytes.len() {
        match persist::from_bytes(&bytes[..len]) {
            Err(RlError::Truncated { expected, found }) => {
                assert_eq!(found, len as u64);
                assert!(expected > found);
            }
            other => panic!("truncated to {len} bytes: {other:?}"),
        }
    }
    assert!(persist::from_bytes(&bytes).is_ok());
    // On disk as well, at a few lengths.
    let dir = scratch_dir("truncated");
    for len in [0, 7, HEADER_LEN, bytes.len() - 1] {
        let path = dir.join(format!("cut-{len}.rlq"));
        std::fs::write(&path, &bytes[..len]).unwrap();
        let err = persist::load(&path).unwrap_err();
        assert!(matches!(err.root(), RlError::Truncated { .. }), "{err}");
        assert!(err.to_string().contains(&format!("cut-{len}.rlq")), "{err}");
    }
}

#[test]
fn every_single_byte_flip_is_an_error() {
    let original = trained(Algorithm::DoubleQ, 3, 2, 40);
    let bytes = persist::to_bytes(&original).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(21);
    for position in 0..bytes.len() {
        for _ in 0..8 {
            let mut damaged = bytes.clone();
            damaged[position] ^= rng.random_range(1..=255u8);
            let result = persist::from_bytes(&damaged);
            assert!(result.is_err(), "flip at byte {position} accepted");
        }
    }
}

#[test]
fn random_multi_byte_damage_is_an_error() {
    let bytes = persist::to_bytes(&trained(Algorithm::FuzzyQ, 5, 3, 60)).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(22);
    for _ in 0..2000 {
        let mut damaged = bytes.clone();
        for _ in 0..rng.random_range(2..6) {
            let position = rng.random_range(0..damaged.len());
            damaged[position] ^= rng.random_range(1..=255u8);
        }
        if damaged != bytes {
            assert!(persist::from_bytes(&damaged).is_err());
        }
    }
}

/// Rewrites the checksum so that damage past the header check reaches the decoder.
fn reseal(bytes: &mut [u8]) {
    let checksum = fnv1a64(&bytes[HEADER_LEN..]);
    bytes[20..28].copy_from_slice(&checksum.to_le_bytes());
}

#[test]
fn resealed_garbage_payloads_are_corrupt_not_panics() {
    let bytes = persist::to_bytes(&trained(Algorithm::QLearning, 3, 2, 40)).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(23);
    let mut corrupt = 0;
    for position in HEADER_LEN..bytes.len() {
        for _ in 0..4 {
            let mut damaged = bytes.clone();
            damaged[position] ^= rng.random_range(1..=255u8);
            reseal(&mut damaged);
            match persist::from_bytes(&damaged) {
                Err(RlError::Corrupt(_)) => corrupt += 1,
                // A flip inside an f64 or a counter can decode to another valid learner: then its
                // values must be the ones written, i.e. not silently different from the file.
                Ok(learner) => assert_eq!(persist::to_bytes(&learner).unwrap(), damaged),
                Err(other) => panic!("unexpected error {other:?}"),
            }
        }
    }
    assert!(corrupt > 0);
    // A payload of pure noise under a valid header.
    let mut noise = bytes[..HEADER_LEN].to_vec();
    noise.extend((0..200).map(|_| rng.random::<u8>()));
    noise[12..20].copy_from_slice(&200u64.to_le_bytes());
    reseal(&mut noise);
    assert!(matches!(
        persist::from_bytes(&noise),
        Err(RlError::Corrupt(_))
    ));
}

#[test]
fn wrong_version_wrong_shape_missing_file_and_bad_magic_are_typed() {
    let dir = scratch_dir("typed");
    let learner = trained(Algorithm::QLearning, 4, 3, 20);
    let path = dir.join("learner.rlq");
    persist::save(&learner, &path).unwrap();

    let mut bytes = std::fs::read(&path).unwrap();
    bytes[8..12].copy_from_slice(&(FORMAT_VERSION + 1).to_le_bytes());
    reseal(&mut bytes);
    assert!(matches!(
        persist::from_bytes(&bytes),
        Err(RlError::WrongVersion { found, expected }) if found == FORMAT_VERSION + 1 && expected == FORMAT_VERSION
    ));

    assert!(matches!(
        persist::load_expecting(&path, 5184, 5),
        Err(RlError::WrongShape {
            found_states: 4,
            found_actions: 3,
            expected_states: 5184,
            expected_actions: 5
        })
    ));
    assert!(persist::load_expecting(&path, 4, 3).is_ok());

    assert!(matches!(
        persist::load(dir.join("absent.rlq")),
        Err(RlError::FileMissing { .. })
    ));

    let mut bytes = std::fs::read(&path).unwrap();
    bytes[0] = b'X';
    assert!(matches!(
        persist::from_bytes(&bytes),
        Err(RlError::Corrupt(_))
    ));

    let mut longer = std::fs::read(&path).unwrap();
    longer.push(0);
    assert!(matches!(
        persist::from_bytes(&longer),
        Err(RlError::Corrupt(_))
    ));

    // A payload length that disagrees with the file, even with a valid checksum.
    let mut bytes = std::fs::read(&path).unwrap();
    bytes[12..20].copy_from_slice(&5u64.to_le_bytes());
    reseal(&mut bytes);
    assert!(matches!(
        persist::from_bytes(&bytes),
        Err(RlError::Corrupt(_))
    ));

    assert!(matches!(
        persist::save(&learner, dir.join("no-such-dir").join("x.rlq")),
        Err(RlError::Io { .. })
    ));
}
