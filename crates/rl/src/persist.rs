//! Saving and loading learners, as [`checked`] files of kind [`LEARNER_FILE`]: the
//! payload is the learner's configuration, tables, statistics and random stream.

use std::path::Path;

use rand::rngs::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::checked::{self, FileKind};
use crate::error::{Result, RlError};
use crate::learner::Learner;
use crate::learner_config::{Algorithm, LearnerConfig};
use crate::q_table::QTable;
use crate::stats::LearnerStats;

pub use crate::checked::{HEADER_LEN, fnv1a64};

/// First bytes of every learner file.
pub const MAGIC: [u8; 8] = *b"FPRLLRN\0";
/// Version of the file layout and payload written by this build (3: the shared [`checked`] header;
/// 2 added traces to the configuration).
pub const FORMAT_VERSION: u32 = 3;
/// Largest learner file read (bytes): far above any table that fits in memory comfortably.
pub const MAX_FILE_LEN: u64 = 1 << 32;
/// The kind of a learner file.
pub const LEARNER_FILE: FileKind = FileKind {
    magic: MAGIC,
    version: FORMAT_VERSION,
    max_len: MAX_FILE_LEN,
    what: "learner",
};

/// Everything saved of a learner.
#[derive(Serialize, Deserialize)]
struct Snapshot {
    config: LearnerConfig,
    q: QTable,
    q_b: Option<QTable>,
    stats: LearnerStats,
    rng: Xoshiro256PlusPlus,
}

/// Writes `learner` to `path` atomically (temporary file in the same directory, then rename).
///
/// # Errors
/// [`RlError::Io`] if the file cannot be written, [`RlError::Encode`] if encoding fails (see
/// [`to_bytes`]).
pub fn save(learner: &Learner, path: impl AsRef<Path>) -> Result<()> {
    checked::write_atomic(path.as_ref(), &to_bytes(learner)?)
}

/// Reads a learner written by [`save`].
///
/// # Errors
/// [`RlError::FileMissing`], [`RlError::Io`], and every error of [`from_bytes`] inside
/// [`RlError::InFile`] naming the path.
pub fn load(path: impl AsRef<Path>) -> Result<Learner> {
    let path = path.as_ref();
    let bytes = checked::read_bounded(path, LEARNER_FILE.max_len, LEARNER_FILE.what)?;
    from_bytes(&bytes).map_err(|e| e.in_file(path))
}

/// [`load`], then checks that the learner has `states x actions` entries.
///
/// # Errors
/// Those of [`load`], plus [`RlError::WrongShape`].
pub fn load_expecting(path: impl AsRef<Path>, states: usize, actions: usize) -> Result<Learner> {
    let learner = load(path)?;
    let found = (learner.config.states as u64, learner.config.actions as u64);
    if found != (states as u64, actions as u64) {
        return Err(RlError::WrongShape {
            found_states: found.0,
            found_actions: found.1,
            expected_states: states as u64,
            expected_actions: actions as u64,
        });
    }
    Ok(learner)
}

/// The file image of `learner` (header and payload), as [`save`] writes it.
///
/// # Errors
/// [`RlError::Encode`], also when the learner's statistics have overflowed (TD errors or returns
/// near f64::MAX): [`from_bytes`] refuses non-finite statistics, so such a file could not be read back.
pub fn to_bytes(learner: &Learner) -> Result<Vec<u8>> {
    if !learner.stats.is_finite() {
        return Err(RlError::Encode(
            "non-finite learner statistics (overflowing TD errors or returns)".into(),
        ));
    }
    let snapshot = Snapshot {
        config: learner.config,
        q: learner.q.clone(),
        q_b: learner.q_b.clone(),
        stats: learner.stats,
        rng: learner.rng.clone(),
    };
    checked::encode(&LEARNER_FILE, &snapshot)
}

/// Decodes a file image made by [`to_bytes`], checking it thoroughly first.
///
/// # Errors
/// [`RlError::Truncated`] (shorter than the header or than the announced payload),
/// [`RlError::WrongVersion`], [`RlError::Corrupt`] (bad magic, checksum mismatch, trailing bytes,
/// undecodable or inconsistent payload).
pub fn from_bytes(bytes: &[u8]) -> Result<Learner> {
    learner_from_snapshot(checked::decode(&LEARNER_FILE, bytes)?)
}

fn learner_from_snapshot(snapshot: Snapshot) -> Result<Learner> {
    let Snapshot {
        config,
        q,
        q_b,
        stats,
        rng,
    } = snapshot;
    config
        .validate()
        .map_err(|e| RlError::Corrupt(format!("invalid stored configuration: {e}")))?;
    let shape = (config.states, config.actions);
    if !stats.is_finite() {
        return Err(RlError::Corrupt("non-finite statistics".into()));
    }
    let fits = |t: &QTable| (t.states(), t.actions()) == shape;
    let tables_fit = match (&q_b, config.algorithm) {
        (Some(b), Algorithm::DoubleQ) => fits(&q) && fits(b),
        (None, Algorithm::DoubleQ) | (Some(_), _) => false,
        (None, _) => fits(&q),
    };
    if !tables_fit {
        return Err(RlError::Corrupt(
            "stored tables do not match the configuration".into(),
        ));
    }
    Ok(Learner::from_parts(config, q, q_b, stats, rng))
}
