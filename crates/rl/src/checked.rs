//! Checked, atomically written files: the one file format of fishpolo (learners here, policies and
//! trainer checkpoints in `strategies`) and the one atomic writer.
//!
//! Layout (all integers little-endian):
//!
//! | offset | size | content |
//! |---|---|---|
//! | 0 | 8 | magic: the kind of file ([`FileKind::magic`]) |
//! | 8 | 4 | format version (`u32`, [`FileKind::version`]) |
//! | 12 | 8 | payload length in bytes (`u64`) |
//! | 20 | 8 | FNV-1a 64 checksum of the payload |
//! | 28 | n | payload: serde + bincode 2 (standard configuration) |
//!
//! Every header field is checked exactly (magic, version, length against the file's size, checksum),
//! so every single-byte change is detected; FNV-1a detects other damage with probability
//! `1 - 2^-64`. Reading is bounded: a file larger than [`FileKind::max_len`] (or an endless one such
//! as `/dev/zero`) is refused after reading at most that many bytes.
//!
//! Writes go to a temporary file in the same directory whose name is unique per process and per call
//! (so concurrent writers never share one), are flushed to disk, then renamed over the target: a
//! reader sees the old file or the new one, never a partial one.

use std::fs;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::{Result, RlError};

/// Length of the fixed header in bytes.
pub const HEADER_LEN: usize = 8 + 4 + 8 + 8;

/// What distinguishes one kind of checked file from another.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FileKind {
    /// First eight bytes of every file of this kind.
    pub magic: [u8; 8],
    /// Format version written by this build; another version is refused.
    pub version: u32,
    /// Largest file size accepted when reading (bytes, header included).
    pub max_len: u64,
    /// What the file holds, for error messages ("learner", "policy", ...).
    pub what: &'static str,
}

/// Encodes `value` behind the header of `kind`.
///
/// # Errors
/// [`RlError::Encode`] if serialisation fails, [`RlError::TooLarge`] if the result exceeds
/// [`FileKind::max_len`] (it could not be read back).
pub fn encode<T: Serialize>(kind: &FileKind, value: &T) -> Result<Vec<u8>> {
    let payload = bincode::serde::encode_to_vec(value, bincode::config::standard())
        .map_err(|e| RlError::Encode(e.to_string()))?;
    let len = (HEADER_LEN + payload.len()) as u64;
    if len > kind.max_len {
        return Err(RlError::TooLarge {
            what: kind.what,
            limit: kind.max_len,
        });
    }
    let mut bytes = Vec::with_capacity(HEADER_LEN + payload.len());
    bytes.extend_from_slice(&kind.magic);
    bytes.extend_from_slice(&kind.version.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&fnv1a64(&payload).to_le_bytes());
    bytes.extend_from_slice(&payload);
    Ok(bytes)
}

/// Decodes bytes made by [`encode`] with the same `kind`, checking the header first.
///
/// # Errors
/// [`RlError::Truncated`] (shorter than the header or the announced payload), [`RlError::WrongVersion`],
/// [`RlError::TooLarge`], [`RlError::Corrupt`] (bad magic, checksum mismatch, trailing bytes,
/// undecodable payload).
pub fn decode<T: DeserializeOwned>(kind: &FileKind, bytes: &[u8]) -> Result<T> {
    let payload = checked_payload(kind, bytes)?;
    let (value, used) = bincode::serde::decode_from_slice(payload, bincode::config::standard())
        .map_err(|e| RlError::Corrupt(format!("undecodable {} payload: {e}", kind.what)))?;
    if used != payload.len() {
        return Err(RlError::Corrupt(format!(
            "{} unread payload bytes",
            payload.len() - used
        )));
    }
    Ok(value)
}

/// The payload of a file image, once every header field has been checked.
fn checked_payload<'a>(kind: &FileKind, bytes: &'a [u8]) -> Result<&'a [u8]> {
    let found = bytes.len() as u64;
    if bytes.len() < HEADER_LEN {
        return Err(RlError::Truncated {
            expected: HEADER_LEN as u64,
            found,
        });
    }
    if found > kind.max_len {
        return Err(RlError::TooLarge {
            what: kind.what,
            limit: kind.max_len,
        });
    }
    if bytes[..8] != kind.magic {
        return Err(RlError::Corrupt(format!(
            "not a {} file (bad magic)",
            kind.what
        )));
    }
    let version = u32::from_le_bytes(field(bytes, 8));
    if version != kind.version {
        return Err(RlError::WrongVersion {
            found: version,
            expected: kind.version,
        });
    }
    let expected = u64::from_le_bytes(field(bytes, 12)).saturating_add(HEADER_LEN as u64);
    if found < expected {
        return Err(RlError::Truncated { expected, found });
    }
    if found > expected {
        return Err(RlError::Corrupt(format!(
            "{} bytes after the announced payload",
            found - expected
        )));
    }
    let payload = &bytes[HEADER_LEN..];
    let stored = u64::from_le_bytes(field(bytes, 20));
    let computed = fnv1a64(payload);
    if computed != stored {
        return Err(RlError::Corrupt(format!(
            "checksum mismatch: stored {stored:#018x}, computed {computed:#018x}"
        )));
    }
    Ok(payload)
}

/// `N` bytes at `offset` of a slice known to be long enough.
fn field<const N: usize>(bytes: &[u8], offset: usize) -> [u8; N] {
    let mut out = [0; N];
    out.copy_from_slice(&bytes[offset..offset + N]);
    out
}

/// Writes `value` to `path` as a file of `kind`, atomically ([`write_atomic`]).
///
/// # Errors
/// Those of [`encode`] and [`write_atomic`].
pub fn write<T: Serialize>(path: &Path, kind: &FileKind, value: &T) -> Result<()> {
    write_atomic(path, &encode(kind, value)?)
}

/// Reads a file of `kind` written by [`write()`], reading at most [`FileKind::max_len`] bytes.
///
/// # Errors
/// [`RlError::FileMissing`], [`RlError::Io`], or any error of [`decode`] wrapped in
/// [`RlError::InFile`] with the path.
pub fn read<T: DeserializeOwned>(path: &Path, kind: &FileKind) -> Result<T> {
    let bytes = read_bounded(path, kind.max_len, kind.what)?;
    decode(kind, &bytes).map_err(|e| e.in_file(path))
}

/// The bytes of `path`, refusing (after reading at most `max_len + 1` bytes) a file larger than
/// `max_len`; `what` names its contents in the error.
///
/// # Errors
/// [`RlError::FileMissing`], [`RlError::Io`], [`RlError::InFile`] around [`RlError::TooLarge`].
pub fn read_bounded(path: &Path, max_len: u64, what: &'static str) -> Result<Vec<u8>> {
    let io = |source: std::io::Error| match source.kind() {
        std::io::ErrorKind::NotFound => RlError::FileMissing {
            path: path.to_path_buf(),
        },
        _ => RlError::Io {
            path: path.to_path_buf(),
            source,
        },
    };
    let file = fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    file.take(max_len.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > max_len {
        return Err(RlError::TooLarge {
            what,
            limit: max_len,
        }
        .in_file(path));
    }
    Ok(bytes)
}

/// Writes `bytes` to `path` atomically (see the module documentation). The parent folder must exist;
/// on error the temporary file is removed and any previous file at `path` is untouched.
///
/// # Errors
/// [`RlError::Io`] with `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, |file| file.write_all(bytes))
}

/// Like [`write_atomic`], with the contents written into the temporary file by `fill`; if `fill`
/// fails nothing is renamed.
///
/// # Errors
/// [`RlError::Io`] with `path`.
pub fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut fs::File) -> std::io::Result<()>,
) -> Result<()> {
    let temp = temp_path(path);
    let written = fs::File::create(&temp)
        .and_then(|mut file| {
            fill(&mut file)?;
            file.flush()?;
            file.sync_all()
        })
        .and_then(|()| fs::rename(&temp, path));
    if let Err(source) = written {
        // Best effort: the temporary file is garbage now (it may not even exist); the target is untouched.
        let _ = fs::remove_file(&temp);
        return Err(RlError::Io {
            path: path.to_path_buf(),
            source,
        });
    }
    Ok(())
}

/// A temporary path next to `path`, unique per process and per call: `.<name>.tmp.<pid>.<n>`.
fn temp_path(path: &Path) -> PathBuf {
    static WRITES: AtomicU64 = AtomicU64::new(0);
    let name = path
        .file_name()
        .map_or_else(|| "file".into(), |n| n.to_string_lossy().into_owned());
    let call = WRITES.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}.tmp.{}.{call}", std::process::id()))
}

/// FNV-1a 64-bit hash of `bytes`.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    const OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    bytes.iter().fold(OFFSET_BASIS, |hash, &b| {
        (hash ^ u64::from(b)).wrapping_mul(PRIME)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const KIND: FileKind = FileKind {
        magic: *b"TESTFILE",
        version: 3,
        max_len: 64,
        what: "test",
    };

    fn scratch_dir(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("rl-checked-{tag}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn round_trip_and_no_temp_file_left() {
        let dir = scratch_dir("round-trip");
        let path = dir.join("x.bin");
        write(&path, &KIND, &(1u32, "one".to_string())).unwrap();
        write(&path, &KIND, &(2u32, "two".to_string())).unwrap();
        let back: (u32, String) = read(&path, &KIND).unwrap();
        assert_eq!(back, (2, "two".to_string()));
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn failed_fill_leaves_the_old_file_and_no_temp_file() {
        let dir = scratch_dir("fail");
        let path = dir.join("out.txt");
        write_atomic(&path, b"old").unwrap();
        let err = write_atomic_with(&path, |file| {
            file.write_all(b"half")?;
            Err(std::io::Error::other("disk full"))
        })
        .unwrap_err();
        assert!(
            matches!(&err, RlError::Io { path: p, .. } if p == &path),
            "{err}"
        );
        assert_eq!(fs::read(&path).unwrap(), b"old");
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn oversized_and_endless_files_are_refused_with_their_path() {
        let dir = scratch_dir("large");
        let path = dir.join("big.bin");
        fs::write(&path, [0u8; 100]).unwrap();
        let err = read::<u32>(&path, &KIND).unwrap_err();
        assert!(
            matches!(err.root(), RlError::TooLarge { limit: 64, .. }),
            "{err}"
        );
        assert!(err.to_string().contains("big.bin"), "{err}");
        assert!(matches!(
            encode(&KIND, &vec![0u8; 100]),
            Err(RlError::TooLarge { .. })
        ));
        if Path::new("/dev/zero").exists() {
            let err = read::<u32>(Path::new("/dev/zero"), &KIND).unwrap_err();
            assert!(matches!(err.root(), RlError::TooLarge { .. }), "{err}");
        }
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn another_kind_is_refused_as_corrupt_and_a_damaged_file_names_its_path() {
        let dir = scratch_dir("kind");
        let path = dir.join("x.bin");
        write(&path, &KIND, &7u32).unwrap();
        let other = FileKind {
            magic: *b"OTHERKND",
            ..KIND
        };
        assert!(matches!(
            read::<u32>(&path, &other).unwrap_err().root(),
            RlError::Corrupt(_)
        ));
        let mut bytes = fs::read(&path).unwrap();
        let last = bytes.len() - 1;
        bytes[last] ^= 1;
        fs::write(&path, &bytes).unwrap();
        let err = read::<u32>(&path, &KIND).unwrap_err();
        assert!(matches!(err.root(), RlError::Corrupt(_)), "{err}");
        assert!(err.to_string().contains("x.bin"), "{err}");
        fs::remove_dir_all(dir).unwrap();
    }
}
