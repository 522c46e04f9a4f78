//! Helpers every end-to-end test file shares: the real binary, a scratch
//! folder, the JSON line of a `--json` run.
// Each test file uses a different subset.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

/// The `slither` binary under test.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_slither"))
}

/// Runs `slither args`: (success, stdout, stderr).
pub fn slither(args: &[&str]) -> (bool, String, String) {
    let out = bin().args(args).output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// A fresh folder for test `name` of this process.
pub fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("slither-test-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The last line of a `--json` run's stdout, parsed.
pub fn last_json(stdout: &str) -> serde_json::Value {
    serde_json::from_str(stdout.lines().last().expect("output")).expect("last line is JSON")
}

/// Runs `slither args` and checks it is refused: exit status 2 and one
/// line on stderr that contains `expect`.
pub fn assert_refused(args: &[&str], expect: &str) {
    let o = bin().args(args).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(stderr.contains(expect), "{args:?}: {stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "{args:?}: {stderr}");
}
