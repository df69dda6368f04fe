//! `atomic_write` and `StagedDir` semantics.

use std::fs;
use std::path::Path;

use output::{atomic_write, write_csv, OutputError, StagedDir};

/// Names of all entries of `dir`, sorted.
fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    names
}

#[test]
fn atomic_write_replaces_and_leaves_no_temp_files() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sub/dir/a.txt");
    atomic_write(&path, b"first").unwrap();
    atomic_write(&path, b"second").unwrap();
    assert_eq!(fs::read(&path).unwrap(), b"second");
    assert_eq!(entries(&dir.path().join("sub/dir")), vec!["a.txt"]);
}

#[test]
fn failed_atomic_write_keeps_old_content_and_cleans_up() {
    let dir = tempfile::tempdir().unwrap();
    // Renaming a file onto a non-empty directory fails after the temp file was written.
    let target = dir.path().join("occupied");
    fs::create_dir(&target).unwrap();
    fs::write(target.join("keep"), b"x").unwrap();
    let err = atomic_write(&target, b"data").unwrap_err();
    assert!(matches!(err, OutputError::Io { .. }), "{err:?}");
    assert_eq!(err.path(), target.as_path());
    assert_eq!(entries(dir.path()), vec!["occupied"], "temp file removed");
    assert_eq!(entries(&target), vec!["keep"]);
}

#[test]
fn writers_are_atomic_too() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("h.csv");
    let header = vec!["t".to_string()];
    write_csv(&path, &header, &[vec![1.0]]).unwrap();
    assert!(write_csv(&path, &header, &[vec![f64::NAN]]).is_err());
    assert_eq!(fs::read_to_string(&path).unwrap(), "t\n1\n");
    assert_eq!(entries(dir.path()), vec!["h.csv"]);
}

#[test]
fn staged_dir_commit_publishes_the_whole_set() {
    let root = tempfile::tempdir().unwrap();
    let final_dir = root.path().join("results/run1");
    let staged = StagedDir::new(&final_dir).unwrap();
    let staging = staged.path().to_path_buf();
    assert_eq!(
        staging.parent(),
        final_dir.parent(),
        "staging dir is a sibling"
    );
    let name = staging.file_name().unwrap().to_str().unwrap().to_string();
    assert!(
        name.starts_with(&format!(".run1.staging-{}-", std::process::id())),
        "{name}"
    );
    atomic_write(&staging.join("a.txt"), b"A").unwrap();
    atomic_write(&staging.join("fields/b.txt"), b"B").unwrap();
    assert!(!final_dir.exists(), "nothing visible before commit");

    let published = staged.commit().unwrap();
    assert_eq!(published, final_dir);
    assert!(!staging.exists());
    assert_eq!(fs::read(final_dir.join("fields/b.txt")).unwrap(), b"B");
    assert_eq!(entries(&root.path().join("results")), vec!["run1"]);
}

#[test]
fn staged_dir_commit_replaces_an_older_result() {
    let root = tempfile::tempdir().unwrap();
    let final_dir = root.path().join("run");
    fs::create_dir(&final_dir).unwrap();
    fs::write(final_dir.join("stale.txt"), b"old").unwrap();

    let staged = StagedDir::new(&final_dir).unwrap();
    fs::write(staged.path().join("new.txt"), b"new").unwrap();
    assert_eq!(
        entries(&final_dir),
        vec!["stale.txt"],
        "old set intact until commit"
    );
    staged.commit().unwrap();
    assert_eq!(entries(&final_dir), vec!["new.txt"]);
    assert_eq!(
        entries(root.path()),
        vec!["run"],
        "old set and staging removed"
    );
}

#[test]
fn staged_dir_dropped_without_commit_is_removed() {
    let root = tempfile::tempdir().unwrap();
    let final_dir = root.path().join("run");
    let staging = {
        let staged = StagedDir::new(&final_dir).unwrap();
        fs::write(staged.path().join("partial.vtu"), b"...").unwrap();
        staged.path().to_path_buf()
    };
    assert!(!staging.exists());
    assert!(!final_dir.exists());
    assert!(entries(root.path()).is_empty());
}

#[test]
fn staged_dir_refuses_to_replace_a_file() {
    let root = tempfile::tempdir().unwrap();
    let final_path = root.path().join("run");
    fs::write(&final_path, b"not a dir").unwrap();
    let staged = StagedDir::new(&final_path).unwrap();
    assert!(matches!(staged.commit(), Err(OutputError::Invalid { .. })));
    assert_eq!(fs::read(&final_path).unwrap(), b"not a dir");
    assert_eq!(
        entries(root.path()),
        vec!["run"],
        "staging removed after failed commit"
    );
}

#[test]
fn two_staged_dirs_get_distinct_names() {
    let root = tempfile::tempdir().unwrap();
    let a = StagedDir::new(&root.path().join("run")).unwrap();
    let b = StagedDir::new(&root.path().join("run")).unwrap();
    assert_ne!(a.path(), b.path());
}

/// Many threads committing the same result name at once all succeed (commits are
/// serialised); the result is one complete set and no hidden sibling is left.
#[test]
fn concurrent_commits_of_one_name_all_succeed() {
    let dir = tempfile::tempdir().unwrap();
    let final_dir = dir.path().join("result");
    std::thread::scope(|s| {
        for t in 0..8 {
            let final_dir = &final_dir;
            s.spawn(move || {
                for i in 0..40 {
                    let staged = StagedDir::new(final_dir).unwrap();
                    fs::write(staged.path().join("a.txt"), format!("{t}-{i}")).unwrap();
                    fs::write(staged.path().join("b.txt"), format!("{t}-{i}")).unwrap();
                    staged
                        .commit()
                        .unwrap_or_else(|e| panic!("thread {t} commit {i}: {e}"));
                }
            });
        }
    });
    assert_eq!(entries(dir.path()), vec!["result"]);
    let a = fs::read_to_string(final_dir.join("a.txt")).unwrap();
    assert_eq!(a, fs::read_to_string(final_dir.join("b.txt")).unwrap());
}

/// `remove_stale` removes the hidden siblings of dead processes only, and only names of
/// the exact `.<name>.<tag>-<pid>-<n>` pattern.
#[test]
fn remove_stale_keeps_live_and_foreign_names() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // a pid above the kernel's pid_max (4194304) cannot be alive
    let dead = 4_999_999u32;
    let me = std::process::id();
    for name in [
        format!(".case.staging-{dead}-0"),
        format!(".case.old-{dead}-3"),
        format!(".case.staging-{me}-1"),
        format!(".case.staging-{dead}-x"),
        format!(".case.other-{dead}-1"),
        format!("case.staging-{dead}-1"),
        "case".to_string(),
    ] {
        fs::create_dir(d.join(name)).unwrap();
    }
    fs::write(d.join(format!(".a.txt.tmp-{dead}-7")), b"x").unwrap();
    fs::write(d.join(".keep"), b"x").unwrap();
    let removed = output::remove_stale(d).unwrap();
    assert_eq!(removed.len(), 3, "{removed:?}");
    let mut kept = vec![
        format!(".case.other-{dead}-1"),
        format!(".case.staging-{dead}-x"),
        format!(".case.staging-{me}-1"),
        ".keep".to_string(),
        "case".to_string(),
        format!("case.staging-{dead}-1"),
    ];
    kept.sort();
    assert_eq!(entries(d), kept);
    assert!(output::remove_stale(&d.join("missing")).unwrap().is_empty());
    // a commit killed between its two renames: the old result goes back in place
    fs::create_dir(d.join(format!(".lost.old-{dead}-0"))).unwrap();
    fs::write(d.join(format!(".lost.old-{dead}-0/a.txt")), b"old").unwrap();
    assert!(output::remove_stale(d).unwrap().is_empty());
    assert_eq!(fs::read(d.join("lost/a.txt")).unwrap(), b"old");
}

/// `check_writable` creates the directory, leaves nothing behind, and names the
/// directory when it cannot write there.
#[test]
fn check_writable_probes_and_names_the_directory() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("new/out");
    output::check_writable(&out).unwrap();
    assert!(entries(&out).is_empty());
    let file = dir.path().join("plain");
    fs::write(&file, b"x").unwrap();
    let bad = file.join("out");
    let e = output::check_writable(&bad).unwrap_err();
    assert!(e.to_string().contains(&bad.display().to_string()), "{e}");
}
