//! A write failure in the middle of a series leaves no half-written result: the staging
//! directory is removed, an older result of the same name stays as it was, and the error
//! names the file and the operation.
use std::path::Path;
use std::process::Command;

use output::{write_pvd, write_vtu, CellType, Cells, Field, OutputError, StagedDir};

/// Write `n` `.vtu` files of a 4096-point line grid (~100 kB each, compressed) and their
/// `.pvd` into `dir`; `bad` (when given) is a file name that cannot be created.
fn write_series(dir: &Path, n: usize, bad: Option<&str>) -> Result<(), OutputError> {
    let m = 4096;
    let points: Vec<[f64; 3]> = (0..m).map(|i| [i as f64 * 1e-3, 0.0, 0.0]).collect();
    let conn: Vec<usize> = (0..m - 1).flat_map(|i| [i, i + 1]).collect();
    let cells = Cells {
        cell_type: CellType::Line2,
        connectivity: &conn,
    };
    let mut entries = Vec::new();
    for k in 0..n {
        // Incompressible-ish values so the files have a predictable size.
        let t: Vec<f64> = (0..m)
            .map(|i| ((i * 7919 + k * 104729) % 1000003) as f64 / 7.0)
            .collect();
        let name = match (k, bad) {
            (3, Some(bad)) => bad.to_string(),
            _ => format!("result_{k:04}.vtu"),
        };
        let fields = [Field::Scalar {
            name: "temperature",
            values: &t,
        }];
        write_vtu(&dir.join(&name), &points, &cells, &fields, &[])?;
        entries.push((k as f64, name));
    }
    write_pvd(&dir.join("result.pvd"), &entries)
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Publish a one-file "old result" at `final_dir`.
fn old_result(final_dir: &Path) {
    let staged = StagedDir::new(final_dir).unwrap();
    std::fs::write(staged.path().join("old.txt"), b"previous run").unwrap();
    staged.commit().unwrap();
}

#[test]
fn injected_failure_mid_series_keeps_the_old_result() {
    let root = tempfile::tempdir().unwrap();
    let final_dir = root.path().join("run");
    old_result(&final_dir);
    let staged = StagedDir::new(&final_dir).unwrap();
    // The 4th file goes below a regular file: creating its directory fails (ENOTDIR),
    // after three files were written.
    std::fs::write(staged.path().join("blocker"), b"").unwrap();
    let err = write_series(staged.path(), 6, Some("blocker/result_0003.vtu")).unwrap_err();
    match &err {
        OutputError::Io { path, action, .. } => {
            assert!(path.ends_with("blocker"), "{err}");
            assert_eq!(*action, "create directory", "{err}");
        }
        other => panic!("expected an Io error, got {other:?}"),
    }
    assert!(err.to_string().contains("blocker"), "{err}");
    drop(staged);
    assert_eq!(names(root.path()), vec!["run"], "no staging directory left");
    assert_eq!(names(&final_dir), vec!["old.txt"], "old result untouched");
}

/// A 200 kB tmpfs fills up during the series (needs root for `mount`; skipped otherwise).
#[test]
fn disk_full_mid_series_leaves_nothing_half_written() {
    let mnt = tempfile::tempdir().unwrap();
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=200k", "tmpfs"])
        .arg(mnt.path())
        .output()
        .is_ok_and(|o| o.status.success());
    if !mounted {
        eprintln!("note: disk-full test skipped (mounting a tmpfs needs root)");
        return;
    }
    struct Unmount<'a>(&'a Path);
    impl Drop for Unmount<'_> {
        fn drop(&mut self) {
            let _ = Command::new("umount").arg(self.0).status();
        }
    }
    let _guard = Unmount(mnt.path());

    let final_dir = mnt.path().join("run");
    old_result(&final_dir);
    let staged = StagedDir::new(&final_dir).unwrap();
    let err = write_series(staged.path(), 20, None).unwrap_err();
    let msg = err.to_string();
    match &err {
        OutputError::Io { path, source, .. } => {
            assert_eq!(source.raw_os_error(), Some(28), "ENOSPC: {msg}");
            assert!(
                path.to_string_lossy().contains(".result_"),
                "names the temp file of the .vtu being written: {msg}"
            );
        }
        other => panic!("expected an Io error, got {other:?}"),
    }
    assert!(msg.contains("No space left on device"), "{msg}");
    drop(staged);
    assert_eq!(names(mnt.path()), vec!["run"], "no staging directory left");
    assert_eq!(names(&final_dir), vec!["old.txt"], "old result untouched");
}
