//! Records the git revision the crate is built from as `BRAKEFE_GIT_REVISION` (for the
//! `brakefe` block of every `summary.json`). Outside a git checkout (a packaged crate, a
//! tarball, no `git` installed) the revision is "unknown"; the build never fails here.

use std::path::Path;
use std::process::Command;

/// `git -C <dir> <args>`, its trimmed stdout when it succeeds.
fn git(dir: &Path, args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .arg("-C")
        .arg(dir)
        .args(args)
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    let s = String::from_utf8(out.stdout).ok()?.trim().to_string();
    (!s.is_empty()).then_some(s)
}

fn main() {
    let dir = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".into());
    let dir = Path::new(&dir);
    // rebuild when HEAD moves: the HEAD file, the branch it names, packed refs
    for rel in ["HEAD", "packed-refs"] {
        if let Some(p) = git(dir, &["rev-parse", "--git-path", rel]) {
            watch(dir, &p);
        }
    }
    if let Some(branch) = git(dir, &["symbolic-ref", "-q", "HEAD"]) {
        if let Some(p) = git(dir, &["rev-parse", "--git-path", &branch]) {
            watch(dir, &p);
        }
    }
    let rev = git(dir, &["rev-parse", "HEAD"]).unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=BRAKEFE_GIT_REVISION={rev}");
    println!("cargo:rerun-if-changed=build.rs");
}

/// `rerun-if-changed` for a git path (relative to `dir` unless absolute) that exists.
fn watch(dir: &Path, p: &str) {
    let path = if Path::new(p).is_absolute() {
        Path::new(p).to_path_buf()
    } else {
        dir.join(p)
    };
    if path.exists() {
        println!("cargo:rerun-if-changed={}", path.display());
    }
}
