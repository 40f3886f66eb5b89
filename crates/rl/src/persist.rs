//! Saving and loading learners: the only module that touches files and bincode.
//!
//! File layout (all integers little-endian):
//!
//! | offset | size | content |
//! |---|---|---|
//! | 0 | 8 | magic `b"FPRLLRN\0"` |
//! | 8 | 4 | format version (`u32`, currently [`FORMAT_VERSION`]) |
//! | 12 | 8 | states (`u64`) |
//! | 20 | 8 | actions (`u64`) |
//! | 28 | 8 | payload length in bytes (`u64`) |
//! | 36 | 8 | FNV-1a 64 checksum of bytes `0..36` followed by the payload |
//! | 44 | n | payload: bincode 2 (standard configuration) of the learner's configuration, tables, statistics and random stream |
//!
//! FNV-1a detects every single-byte change with certainty (each step is a bijection of the running
//! hash), and other damage with probability `1 - 2^-64`. Files are written to a temporary file in the
//! same directory, flushed, then renamed over the target: a reader sees the old file or the new one,
//! never a partial one.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use rand::rngs::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::error::{Result, RlError};
use crate::learner::Learner;
use crate::learner_config::{Algorithm, LearnerConfig};
use crate::q_table::QTable;
use crate::stats::LearnerStats;

/// First bytes of every learner file.
pub const MAGIC: [u8; 8] = *b"FPRLLRN\0";
/// Version of the file layout and payload written by this build.
pub const FORMAT_VERSION: u32 = 2;
/// Length of the fixed header in bytes.
pub const HEADER_LEN: usize = 44;
/// Bytes of the header covered by the checksum (everything before the checksum field).
const CHECKED_HEADER_LEN: usize = 36;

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
/// [`RlError::Io`] if the file cannot be written, [`RlError::Encode`] if encoding fails.
pub fn save(learner: &Learner, path: impl AsRef<Path>) -> Result<()> {
    let path = path.as_ref();
    let bytes = to_bytes(learner)?;
    write_atomically(path, &bytes)
}

/// Reads a learner written by [`save`].
///
/// # Errors
/// [`RlError::FileMissing`], [`RlError::Io`], and every error of [`from_bytes`].
pub fn load(path: impl AsRef<Path>) -> Result<Learner> {
    let path = path.as_ref();
    let bytes = fs::read(path).map_err(|source| match source.kind() {
        std::io::ErrorKind::NotFound => RlError::FileMissing {
            path: path.to_path_buf(),
        },
        _ => RlError::Io {
            path: path.to_path_buf(),
            source,
        },
    })?;
    from_bytes(&bytes)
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
/// [`RlError::Encode`].
pub fn to_bytes(learner: &Learner) -> Result<Vec<u8>> {
    let snapshot = Snapshot {
        config: learner.config,
        q: learner.q.clone(),
        q_b: learner.q_b.clone(),
        stats: learner.stats,
        rng: learner.rng.clone(),
    };
    let payload = bincode::serde::encode_to_vec(&snapshot, bincode::config::standard())
        .map_err(|e| RlError::Encode(e.to_string()))?;
    let mut bytes = Vec::with_capacity(HEADER_LEN + payload.len());
    bytes.extend_from_slice(&MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&(learner.config.states as u64).to_le_bytes());
    bytes.extend_from_slice(&(learner.config.actions as u64).to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    let checksum = fnv1a64_chain(fnv1a64(&bytes), &payload);
    bytes.extend_from_slice(&checksum.to_le_bytes());
    bytes.extend_from_slice(&payload);
    Ok(bytes)
}

/// Decodes a file image made by [`to_bytes`], checking it thoroughly first.
///
/// # Errors
/// [`RlError::Truncated`] (shorter than the header or than the announced payload),
/// [`RlError::WrongVersion`], [`RlError::Corrupt`] (bad magic, checksum mismatch, trailing bytes,
/// undecodable or inconsistent payload).
pub fn from_bytes(bytes: &[u8]) -> Result<Learner> {
    let header = Header::parse(bytes)?;
    let payload = &bytes[HEADER_LEN..];
    let computed = fnv1a64_chain(fnv1a64(&bytes[..CHECKED_HEADER_LEN]), payload);
    if computed != header.checksum {
        return Err(RlError::Corrupt(format!(
            "checksum mismatch: stored {:#018x}, computed {computed:#018x}",
            header.checksum
        )));
    }
    let (snapshot, read): (Snapshot, usize) =
        bincode::serde::decode_from_slice(payload, bincode::config::standard())
            .map_err(|e| RlError::Corrupt(format!("undecodable payload: {e}")))?;
    if read != payload.len() {
        return Err(RlError::Corrupt(format!(
            "{} unread payload bytes",
            payload.len() - read
        )));
    }
    learner_from_snapshot(snapshot, &header)
}

/// FNV-1a 64-bit hash of `bytes`.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    const OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;
    fnv1a64_chain(OFFSET_BASIS, bytes)
}

/// Continues an FNV-1a 64 hash `hash` over more `bytes`.
fn fnv1a64_chain(mut hash: u64, bytes: &[u8]) -> u64 {
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    for &b in bytes {
        hash ^= u64::from(b);
        hash = hash.wrapping_mul(PRIME);
    }
    hash
}

/// The fixed-size header, parsed and checked against the file length.
struct Header {
    states: u64,
    actions: u64,
    checksum: u64,
}

impl Header {
    fn parse(bytes: &[u8]) -> Result<Self> {
        if bytes.len() < HEADER_LEN {
            return Err(RlError::Truncated {
                expected: HEADER_LEN as u64,
                found: bytes.len() as u64,
            });
        }
        if bytes[..8] != MAGIC {
            return Err(RlError::Corrupt("not a learner file (bad magic)".into()));
        }
        let version = u32::from_le_bytes(field(bytes, 8));
        if version != FORMAT_VERSION {
            return Err(RlError::WrongVersion {
                found: version,
                expected: FORMAT_VERSION,
            });
        }
        let payload_len = u64::from_le_bytes(field(bytes, 28));
        let expected = payload_len.saturating_add(HEADER_LEN as u64);
        let found = bytes.len() as u64;
        if found < expected {
            return Err(RlError::Truncated { expected, found });
        }
        if found > expected {
            return Err(RlError::Corrupt(format!(
                "{} bytes after the announced payload",
                found - expected
            )));
        }
        Ok(Self {
            states: u64::from_le_bytes(field(bytes, 12)),
            actions: u64::from_le_bytes(field(bytes, 20)),
            checksum: u64::from_le_bytes(field(bytes, 36)),
        })
    }
}

/// `N` bytes at `offset` of a slice known to be long enough.
fn field<const N: usize>(bytes: &[u8], offset: usize) -> [u8; N] {
    let mut out = [0; N];
    out.copy_from_slice(&bytes[offset..offset + N]);
    out
}

fn learner_from_snapshot(snapshot: Snapshot, header: &Header) -> Result<Learner> {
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
    if (header.states, header.actions) != (shape.0 as u64, shape.1 as u64) {
        return Err(RlError::Corrupt(
            "header shape differs from the stored configuration".into(),
        ));
    }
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

fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let io_error = |source| RlError::Io {
        path: path.to_path_buf(),
        source,
    };
    let temp = temp_path(path);
    let written = (|| {
        let mut file = fs::File::create(&temp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        fs::rename(&temp, path)
    })();
    if let Err(source) = written {
        // Best effort: the temporary file is garbage now; the target is untouched.
        let _ = fs::remove_file(&temp);
        return Err(io_error(source));
    }
    Ok(())
}

/// A temporary path next to `path`, unique per process and per call (so that concurrent saves from
/// several threads never share one).
fn temp_path(path: &Path) -> PathBuf {
    static SAVES: AtomicU64 = AtomicU64::new(0);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "learner".into());
    let call = SAVES.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}.tmp-{}-{call}", std::process::id()))
}
