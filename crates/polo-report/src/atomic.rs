//! Atomic file writing: a reader sees either the old file or the complete new one, never half of it.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::ReportError;

/// Distinguishes temp files of concurrent writers inside one process.
static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `contents` to `path` atomically: the bytes go to a temp file in the same directory (so the
/// rename never crosses file systems), are flushed to disk, then the temp file is renamed over `path`.
///
/// The parent directory must exist. On error the temp file is removed and any previous `path` is untouched.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), ReportError> {
    write_atomic_with(path, |file| file.write_all(contents))
}

/// Like [`write_atomic`], with the contents produced by `fill` writing into the temp file.
///
/// If `fill` fails, nothing is renamed: the previous file at `path` (if any) stays as it was.
pub fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut fs::File) -> std::io::Result<()>,
) -> Result<(), ReportError> {
    let temp = temp_path_for(path)?;
    let result = fs::File::create(&temp)
        .and_then(|mut file| {
            fill(&mut file)?;
            file.flush()?;
            file.sync_all()
        })
        .and_then(|()| fs::rename(&temp, path));
    if let Err(err) = result {
        // Best effort: the temp file may not even exist if `create` failed.
        let _ = fs::remove_file(&temp);
        return Err(ReportError::io(path, err));
    }
    Ok(())
}

/// `dir/.name.tmp.<pid>.<n>` beside `path`.
fn temp_path_for(path: &Path) -> Result<PathBuf, ReportError> {
    let name = path
        .file_name()
        .ok_or_else(|| ReportError::InvalidInput(format!("{} has no file name", path.display())))?;
    let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    let temp_name = format!(".{}.tmp.{}.{n}", name.to_string_lossy(), std::process::id());
    Ok(path.with_file_name(temp_name))
}

#[cfg(test)]
mod tests {
    use super::*;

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
