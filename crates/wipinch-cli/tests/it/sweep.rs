//! `wipinch sweep`: deterministic whatever the thread count, shards that merge into the whole,
//! resumption after a crash without losing or repeating a trial, the deterministic mode against
//! single simulations, and bad input.

use crate::wipinch;
use serde_json::Value;
use std::path::Path;

/// A small grid at 2 mm segments: 2 gaps × 2 strip lengths × 3 trials.
const GRID: [&str; 8] = [
    "--strip-length",
    "10cm,20cm",
    "--finger-gap",
    "3cm,5cm",
    "--segment-length",
    "2mm",
    "--trials",
    "3",
];

fn sweep(extra: &[&str]) -> std::process::Output {
    wipinch().arg("sweep").args(GRID).args(extra).output().unwrap()
}

fn ok(out: &std::process::Output) -> Value {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn lines(path: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_to_string(path).unwrap().lines().map(String::from).collect();
    v[1..].sort();
    v
}

#[test]
fn same_seed_gives_the_same_file_whatever_the_jobs() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.jsonl"), dir.path().join("b.jsonl"));
    let ta = ok(&sweep(&["--jobs", "1", "--json", "--out", a.to_str().unwrap()]));
    let tb = ok(&sweep(&["--jobs", "2", "--json", "--out", b.to_str().unwrap()]));
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert_eq!(ta, tb);
    let rows = ta["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    for r in rows {
        assert_eq!(r["fabric"], "handkerchief");
        assert!((r["eq15_strip_length_cm"].as_f64().unwrap() - 14.8).abs() < 0.05);
        for c in r["cells"].as_array().unwrap() {
            assert_eq!(c["trials"], 3);
            let [lo, hi] = [c["ci95"][0].as_f64().unwrap(), c["ci95"][1].as_f64().unwrap()];
            let rate = c["success_rate"].as_f64().unwrap();
            assert!(lo <= rate && rate <= hi, "{c}");
        }
    }
    // Every record carries its trial's scattered μ2; a standing wrinkle's feet need less.
    let records: Vec<Value> =
        lines(&a)[1..].iter().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(records.len(), 12);
    for r in &records {
        let mu2 = r["mu2"].as_f64().unwrap();
        if r["end"] == "stands" {
            let needed = r["floor_mu_needed"].as_f64().unwrap();
            assert!(0.0 < needed && needed <= mu2, "{r}");
        }
    }
    assert!(records.iter().any(|r| r["end"] == "stands"));
    // Another seed draws other parameters.
    let c = dir.path().join("c.jsonl");
    ok(&sweep(&["--seed", "2", "--json", "--out", c.to_str().unwrap()]));
    assert_ne!(lines(&a)[1..], lines(&c)[1..]);
}

#[test]
fn shards_merge_into_the_whole_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole.jsonl");
    let full = ok(&sweep(&["--json", "--out", whole.to_str().unwrap()]));
    let mut files = Vec::new();
    for k in 1..=3 {
        let f = dir.path().join(format!("s{k}.jsonl"));
        ok(&sweep(&["--json", "--shard", &format!("{k}/3"), "--out", f.to_str().unwrap()]));
        files.push(f);
    }
    let merged = ok(&wipinch().args(["sweep", "report", "--json"]).args(&files).output().unwrap());
    assert_eq!(merged, full);
    // A missing shard or a shard given twice is refused by name.
    let out = wipinch().args(["sweep", "report"]).args(&files[..2]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing"));
    let out = wipinch().args(["sweep", "report"]).args([&files[0], &files[0]]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("twice"));
}

/// Killed at random moments and resumed, the sweep ends with the same trials as one that ran
/// through, none lost or repeated; a torn last line is dropped and re-run.
#[test]
fn a_killed_sweep_resumes_without_losing_or_repeating_a_trial() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole.jsonl");
    ok(&sweep(&["--json", "--out", whole.to_str().unwrap()]));
    let path = dir.path().join("killed.jsonl");
    let bin = assert_cmd::cargo::cargo_bin("wipinch");
    for delay_ms in [150, 300, 450] {
        let mut args: Vec<&str> = vec!["sweep"];
        args.extend(GRID);
        args.extend(["--jobs", "1", "--out", path.to_str().unwrap()]);
        if path.exists() {
            args.push("--resume");
        }
        let mut child = std::process::Command::new(&bin)
            .args(&args)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(delay_ms));
        let _ = child.kill();
        let _ = child.wait();
    }
    // A crash in the middle of a line: tear the last one.
    if path.exists() {
        let text = std::fs::read_to_string(&path).unwrap();
        if text.lines().count() > 2 {
            std::fs::write(&path, &text[..text.len() - 7]).unwrap();
        }
    }
    let resume = if path.exists() { vec!["--resume"] } else { vec![] };
    let mut extra = vec!["--json", "--out", path.to_str().unwrap()];
    extra.extend(resume);
    ok(&sweep(&extra));
    assert_eq!(lines(&path), lines(&whole));
}

#[test]
fn deterministic_cells_are_all_or_nothing_and_agree_with_simulate() {
    let t = ok(&sweep(&["--deterministic", "--json"]));
    for r in t["rows"].as_array().unwrap() {
        let l = r["l_cm"].as_f64().unwrap();
        for c in r["cells"].as_array().unwrap() {
            let rate = c["success_rate"].as_f64().unwrap();
            assert!(rate == 0.0 || rate == 1.0, "{c}");
            let strip = c["strip_length_cm"].as_f64().unwrap();
            let out = wipinch()
                .args(["simulate", "--segment-length", "2mm", "--json"])
                .args(["--strip-length", &format!("{strip}cm"), "--finger-gap", &format!("{l}cm")])
                .output()
                .unwrap();
            let sim = ok(&out);
            assert_eq!(sim["stands"].as_bool().unwrap(), rate == 1.0, "L_e {strip}, l {l}");
        }
    }
}

/// A sweep file whose record's cell disagrees with its index, or whose header claims absurd
/// sizes (the `sweep_json` fuzz target found the first panicking `sweep report`).
#[test]
fn issue_14_corrupt_sweep_files_are_refused_by_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.jsonl");
    ok(&sweep(&["--json", "--out", path.to_str().unwrap()]));
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let bad = lines[1].replacen("\"cell\":0", "\"cell\":5", 1);
    assert_ne!(bad, lines[1], "{}", lines[1]);
    lines[1] = bad;
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    let out = wipinch().args(["sweep", "report"]).arg(&path).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("line 2 is not a trial record"), "{err}");
    let header = lines[0].replacen("\"trials\":", "\"trials\":1000000000000", 1);
    std::fs::write(&path, header + "\n").unwrap();
    let out = wipinch().args(["sweep", "report"]).arg(&path).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("line 1") && err.contains("trials per cell"), "{err}");
}

#[test]
fn bad_sweep_input_names_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let other = dir.path().join("other.jsonl");
    ok(&sweep(&["--json", "--out", other.to_str().unwrap()]));
    for (args, fragment) in [
        (vec!["--strip-length", "30cm..10cm/2cm"], "--strip-length"),
        (vec!["--strip-length", "10cm..30cm/0cm"], "--strip-length"),
        (vec!["--strip-length", "10cm", "--trials", "0"], "--trials"),
        (vec!["--strip-length", "10cm", "--shard", "0/3"], "--shard"),
        (vec!["--strip-length", "10cm", "--shard", "4/3"], "--shard"),
        (vec!["--strip-length", "10cm", "--fabric", "silk"], "--fabric"),
        (vec!["--strip-length", "10cm", "--cv-mu2", "50%"], "--cv-mu2"),
        (vec!["--strip-length", "3cm"], "L_e = 3"),
        (
            vec!["--strip-length", "10cm", "--resume", "--out", other.to_str().unwrap()],
            "another sweep",
        ),
        (vec!["--strip-length", "10cm", "--out", other.to_str().unwrap()], "--resume"),
    ] {
        let out = wipinch().arg("sweep").args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(fragment) && err.lines().count() == 1, "{args:?}: {err}");
    }
}
