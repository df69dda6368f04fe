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
//!   [`StagedDir::commit`]. Commits into one parent directory are serialised by an
//!   exclusive `flock(2)` on the parent directory itself (no lock file is left), so two
//!   threads or processes publishing the same name at once both succeed, the later one
//!   winning, instead of one finding the old result already moved aside.
//! - [`remove_stale`]: the hidden siblings a killed process left behind (staging and old
//!   directories, temporary files) are removed by the next run, but only those whose
//!   process id names no live process.
//! - [`check_writable`]: a probe file created and removed, before any work is done.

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

/// The tags of hidden siblings: temporary files, staging and old directories.
const TAGS: [&str; 3] = ["tmp", "staging", "old"];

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
        // flock is per open file description: threads of one process exclude each other too
        let lock = File::open(&parent).map_err(|e| OutputError::io(&parent, "open to lock", e))?;
        lock.lock()
            .map_err(|e| OutputError::io(&parent, "lock for commit", e))?;
        let old = self.swap_in(&parent, &name)?;
        drop(lock);
        self.committed = true;
        if let Some(old) = old {
            let _ = fs::remove_dir_all(old);
        }
        Ok(self.final_dir.clone())
    }

    /// The two renames of [`StagedDir::commit`] (under its lock): the old result aside
    /// (returned), the staging directory in.
    fn swap_in(&self, parent: &Path, name: &str) -> Result<Option<PathBuf>, OutputError> {
        let old = match fs::metadata(&self.final_dir) {
            Ok(meta) if meta.is_dir() => {
                let old = sibling(parent, name, "old");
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
        Ok(old)
    }
}

/// Whether `name` is `.<stem>.<tag>-<pid>-<n>` with a known tag and decimal pid and n;
/// returns (stem, tag, pid).
fn stale_parts(name: &str) -> Option<(&str, &str, u32)> {
    let rest = name.strip_prefix('.')?;
    let (head, n) = rest.rsplit_once('-')?;
    let (head, pid) = head.rsplit_once('-')?;
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    if !digits(n) || !digits(pid) {
        return None;
    }
    let (stem, tag) = head.rsplit_once('.')?;
    if stem.is_empty() || !TAGS.contains(&tag) {
        return None;
    }
    Some((stem, tag, pid.parse().ok()?))
}

/// Whether a process `pid` is alive (Linux: `/proc/<pid>` exists). Our own pid is alive.
fn pid_alive(pid: u32) -> bool {
    pid == std::process::id() || Path::new("/proc").join(pid.to_string()).exists()
}

/// Remove the hidden temporary files and staging/old directories
/// (`.<name>.{tmp,staging,old}-<pid>-<n>`) in `dir` whose process is no longer alive;
/// returns what was removed. Nothing else is touched: other names, and siblings of a
/// live process (which may still be writing them), stay. An old result set aside by a
/// commit that was killed before the new one moved in (`.<name>.old-*` with `<name>`
/// absent) is put back instead of removed. Without `/proc` (not Linux) nothing is
/// removed. A missing `dir` is not an error.
pub fn remove_stale(dir: &Path) -> Result<Vec<PathBuf>, OutputError> {
    if !Path::new("/proc/self").exists() {
        return Ok(Vec::new());
    }
    let entries = match fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(OutputError::io(dir, "list directory", e)),
    };
    let mut removed = Vec::new();
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some((stem, tag, pid)) = name.to_str().and_then(stale_parts) else {
            continue;
        };
        if pid_alive(pid) {
            continue;
        }
        let path = entry.path();
        let published = dir.join(stem);
        if tag == "old" && !published.exists() && fs::rename(&path, &published).is_ok() {
            continue;
        }
        let gone = match entry.file_type() {
            Ok(t) if t.is_dir() => fs::remove_dir_all(&path),
            Ok(_) => fs::remove_file(&path),
            Err(e) => Err(e),
        };
        match gone {
            Ok(()) => removed.push(path),
            // another run cleaning the same directory got there first
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) => return Err(OutputError::io(&path, "remove stale", e)),
        }
    }
    removed.sort();
    Ok(removed)
}

/// Check that files can be created in `dir` (created with its parents if missing): a
/// probe file `.brakefe-probe.tmp-<pid>-<n>` is created and removed.
pub fn check_writable(dir: &Path) -> Result<(), OutputError> {
    fs::create_dir_all(dir).map_err(|e| OutputError::io(dir, "create output directory", e))?;
    let probe = sibling(dir, "brakefe-probe", "tmp");
    File::options()
        .write(true)
        .create_new(true)
        .open(&probe)
        .map_err(|e| OutputError::io(dir, "create a file in output directory", e))?;
    fs::remove_file(&probe).map_err(|e| OutputError::io(&probe, "remove probe file", e))
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}
