//! Integration tests of the `wipinch` binary.

mod analyze;
mod classify;
mod docs;
mod experiments;
mod hostile;
mod measure;
mod percept;
mod plan;
mod simulate;
mod sweep;
mod view;

use assert_cmd::Command;

/// The `wipinch` binary under test.
pub(crate) fn wipinch() -> Command {
    Command::cargo_bin("wipinch").expect("binary built")
}

/// Runs `wipinch args…`, expects exit code 2 and returns stderr.
pub(crate) fn bad_input(args: &[&str]) -> String {
    let out = wipinch().args(args).output().unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "args {args:?}: stderr {stderr}");
    assert!(out.stdout.is_empty(), "args {args:?}: nothing on stdout");
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

/// Runs `wipinch args…`, expects success and parses stdout as JSON.
pub(crate) fn json(args: &[&str]) -> serde_json::Value {
    let out = wipinch().args(args).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}
