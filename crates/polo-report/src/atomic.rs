//! Atomic file writing for the reports: `rl::checked`'s writer (the one atomic writer of the
//! workspace), with its errors as [`ReportError`]s. A reader sees either the old file or the complete
//! new one, never half of it.

use std::fs;
use std::path::Path;

use super::ReportError;

/// Writes `contents` to `path` atomically: the bytes go to a temp file in the same directory (so the
/// rename never crosses file systems) with a name unique per process and call, are flushed to disk,
/// then the temp file is renamed over `path`.
///
/// The parent directory must exist. On error the temp file is removed and any previous `path` is untouched.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), ReportError> {
    rl::checked::write_atomic(path, contents).map_err(|e| report_error(path, e))
}

/// Like [`write_atomic`], with the contents produced by `fill` writing into the temp file.
///
/// If `fill` fails, nothing is renamed: the previous file at `path` (if any) stays as it was.
pub fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut fs::File) -> std::io::Result<()>,
) -> Result<(), ReportError> {
    rl::checked::write_atomic_with(path, fill).map_err(|e| report_error(path, e))
}

fn report_error(path: &Path, error: rl::RlError) -> ReportError {
    match error {
        rl::RlError::Io { path, source } => ReportError::Io { path, source },
        other => ReportError::io(path, std::io::Error::other(other.to_string())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;
    use std::path::PathBuf;
    use std::sync::atomic::{AtomicU64, Ordering};

    static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

    fn scratch_dir(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "fishpolo-atomic-{tag}-{}-{}",
            std::process::id(),
            TEMP_COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn writes_and_replaces_contents() {
        let dir = scratch_dir("replace");
        let path = dir.join("out.txt");
        write_atomic(&path, b"first").unwrap();
        write_atomic(&path, b"second").unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "second");
        // No temp files left behind.
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn failed_write_leaves_old_file_intact() {
        let dir = scratch_dir("fail");
        let path = dir.join("out.txt");
        write_atomic(&path, b"old contents").unwrap();
        let err = write_atomic_with(&path, |file| {
            file.write_all(b"half of the new")?;
            Err(std::io::Error::other("disk on fire"))
        })
        .unwrap_err();
        assert!(matches!(err, ReportError::Io { .. }), "{err}");
        assert_eq!(fs::read_to_string(&path).unwrap(), "old contents");
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1, "temp file removed");
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn missing_directory_is_an_io_error() {
        let path = std::env::temp_dir()
            .join("fishpolo-no-such-dir-for-atomic-test")
            .join("x.txt");
        assert!(matches!(
            write_atomic(&path, b"x"),
            Err(ReportError::Io { .. })
        ));
    }
}
