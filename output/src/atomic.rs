//! Crash-safe file and directory replacement.
//!
//! - [`atomic_write`]: one file. The bytes go to a temporary sibling
//!   `.<name>.tmp-<pid>-<n>` and the temporary is renamed over `path`. `rename(2)` within
//!   one directory is atomic on POSIX file systems, so a reader (or a crashed or killed
//!   brakefe) sees either the old or the new content, never a prefix.
//!
//! No `fsync`: the guarantee is against process failure and concurrent readers, not
//! power loss. Forcing every result file to disk cost 6 s of a 12 s sector run (21
//! files of 3 MB) on the build machine, for a result that can simply be recomputed.
//! - [`StagedDir`]: a whole result set. Files are written into a hidden sibling
//!   `.<name>.staging-<pid>-<n>` and the directory is moved into place by
//!   [`StagedDir::commit`].

use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::OutputError;

/// Process-wide counter that makes temporary names unique between threads.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// `(parent, file name)` of `path`; the parent is `.` for a bare file name.
fn split(path: &Path) -> Result<(PathBuf, String), OutputError> {
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| OutputError::invalid(path, "path has no (UTF-8) file name"))?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok((parent, name.to_string()))
}

/// A fresh sibling name `.<name>.<tag>-<pid>-<n>` in `parent`.
fn sibling(parent: &Path, name: &str, tag: &str) -> PathBuf {
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    parent.join(format!(".{name}.{tag}-{}-{n}", std::process::id()))
}

/// Write `bytes` to `path` atomically: temporary file in the same directory, renamed
/// over `path`.
///
/// Missing parent directories are created. On any failure the temporary file is removed
/// and `path` keeps its previous content (or stays absent).
pub fn atomic_write(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let (parent, name) = split(path)?;
    fs::create_dir_all(&parent).map_err(|e| OutputError::io(&parent, "create directory", e))?;
    let tmp = sibling(&parent, &name, "tmp");
    let result = write_and_rename(&tmp, path, bytes);
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// The fallible body of [`atomic_write`]; the caller cleans up `tmp`.
fn write_and_rename(tmp: &Path, path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut file = File::options()
        .write(true)
        .create_new(true)
        .open(tmp)
        .map_err(|e| OutputError::io(tmp, "create temp file", e))?;
    file.write_all(bytes)
        .map_err(|e| OutputError::io(tmp, "write temp file", e))?;
    drop(file);
    fs::rename(tmp, path).map_err(|e| OutputError::io(path, "rename temp file onto", e))
}

/// A staging directory for one run's outputs, published all at once.
///
/// Files are written into [`StagedDir::path`]. [`StagedDir::commit`] moves the directory
/// to its final name, replacing an older directory of that name: the old one is renamed
/// aside, the new one renamed in, the old one removed. A reader therefore never sees a
/// half-written result set (between the two renames the final name is briefly absent).
/// Dropping a `StagedDir` without committing removes the staging directory and
/// everything in it.
#[derive(Debug)]
pub struct StagedDir {
    staging: PathBuf,
    final_dir: PathBuf,
    committed: bool,
}

impl StagedDir {
    /// Create an empty staging directory `.<name>.staging-<pid>-<n>` next to `final_dir`
    /// (creating `final_dir`'s parents as needed).
    pub fn new(final_dir: &Path) -> Result<Self, OutputError> {
        let (parent, name) = split(final_dir)?;
        fs::create_dir_all(&parent).map_err(|e| OutputError::io(&parent, "create directory", e))?;
        // A stale directory of a crashed process with the same pid can collide; retry.
        let mut attempts = 0;
        loop {
            let staging = sibling(&parent, &name, "staging");
            match fs::create_dir(&staging) {
                Ok(()) => {
                    return Ok(StagedDir {
                        staging,
                        final_dir: final_dir.to_path_buf(),
                        committed: false,
                    })
                }
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists && attempts < 100 => {
                    attempts += 1;
                }
                Err(e) => return Err(OutputError::io(&staging, "create staging directory", e)),
            }
        }
    }

    /// The staging directory to write files into.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// The directory the result set will have after [`StagedDir::commit`].
    pub fn final_dir(&self) -> &Path {
        &self.final_dir
    }

    /// Move the staging directory to `final_dir` and return `final_dir`.
    ///
    /// An existing `final_dir` must be a directory; it is replaced. If moving the new
    /// directory in fails, the old one is put back and the staging directory is removed.
    /// Failure to delete the old directory after a successful swap is ignored (the result
    /// is already published; only a hidden `.<name>.old-*` sibling is left behind).
    pub fn commit(mut self) -> Result<PathBuf, OutputError> {
        let (parent, name) = split(&self.final_dir)?;
        let old = match fs::metadata(&self.final_dir) {
            Ok(meta) if meta.is_dir() => {
                let old = sibling(&parent, &name, "old");
                fs::rename(&self.final_dir, &old)
                    .map_err(|e| OutputError::io(&self.final_dir, "move old result aside", e))?;
                Some(old)
            }
            Ok(_) => {
                return Err(OutputError::invalid(
                    &self.final_dir,
                    "exists and is not a directory; refusing to replace it",
                ))
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => None,
            Err(e) => return Err(OutputError::io(&self.final_dir, "inspect", e)),
        };
        if let Err(e) = fs::rename(&self.staging, &self.final_dir) {
            if let Some(old) = &old {
                let _ = fs::rename(old, &self.final_dir);
            }
            return Err(OutputError::io(
                &self.final_dir,
                "move staged result into",
                e,
            ));
        }
        self.committed = true;
        if let Some(old) = old {
            let _ = fs::remove_dir_all(old);
        }
        Ok(self.final_dir.clone())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}
