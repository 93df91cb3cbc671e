//! `wipinch view` and the `--view`/`--plot` shortcuts: reports written from every kind of input,
//! bad input, and the reports driven in a real browser (headless Chromium).

use crate::{bad_input, wipinch};
use std::path::{Path, PathBuf};

fn run_ok(args: &[&str]) -> String {
    let out = wipinch().args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// What the browser test opens.
struct Reports {
    /// The default run's page and its run file.
    run: [PathBuf; 2],
    /// A detection of the default synthetic scene.
    detection: PathBuf,
    /// A small sweep's page.
    sweep: PathBuf,
    /// The default plan's page (with its trial) and its plan file.
    plan: [PathBuf; 2],
    /// Sweep pages and figures whose mark labels must not overlap: the small sweep's figure,
    /// and a page and a figure whose 50 % lengths fall on Eq. 15's.
    labels: Vec<PathBuf>,
    /// Run figures whose texts must not overlap: the default run's, and the plan's trial's
    /// (its opening is a stage too short for its name).
    figures: Vec<PathBuf>,
}

/// The reports the browser test opens: the default run, a detection of the default synthetic
/// scene, a small sweep (with its figure), the default plan with its trial, the labels' worst
/// case, and the run figures of the run and the plan's trial.
fn reports(dir: &Path) -> Reports {
    let run = [dir.join("run.html"), dir.join("run.json")];
    run_ok(&["simulate", "--view", s(&run[0]), "--out", s(&run[1])]);
    let scene = dir.join("scene");
    run_ok(&["scene", "--out", s(&scene)]);
    let detection = dir.join("detection.html");
    run_ok(&[
        "detect",
        s(&scene.join("depth.png")),
        "--camera",
        s(&scene.join("camera.toml")),
        "--mask",
        s(&scene.join("mask.png")),
        "--view",
        s(&detection),
    ]);
    let sweep = dir.join("sweep.html");
    let figure = dir.join("sweep.svg");
    run_ok(&[
        "sweep",
        "--strip-length",
        "10cm,15cm,20cm",
        "--finger-gap",
        "3cm,4cm",
        "--trials",
        "3",
        "--segment-length",
        "4mm",
        "--view",
        s(&sweep),
        "--plot",
        s(&figure),
    ]);
    let plan = [dir.join("plan.html"), dir.join("plan.json")];
    run_ok(&[
        "plan",
        "--trials",
        "3",
        "--segment-length",
        "2mm",
        "--view",
        s(&plan[0]),
        "--out",
        s(&plan[1]),
    ]);
    let mut labels = vec![figure];
    labels.extend(coincident_sweep(dir));
    let figs = dir.join("figures");
    run_ok(&["view", s(&run[1]), s(&plan[1]), "-o", s(&dir.join("all.html")), "--svg", s(&figs)]);
    let figures = vec![figs.join("run.svg"), figs.join("plan-trial.svg")];
    Reports { run, detection, sweep, plan, labels, figures }
}

/// A sweep's page and figure whose 50 % lengths fall on Eq. 15's, and 2 mm beside it: where
/// the two marks' labels would overlap if they were not stacked. The sweep is run here with
/// the library (one trial per cell, 4 mm segments), its thresholds then moved.
fn coincident_sweep(dir: &Path) -> [PathBuf; 2] {
    use wipinch_mech::units::{Cm, Mm};
    use wipinch_sim::sweep::{SweepSpec, Uncertainty, table};
    let mut base = wipinch_sim::Scenario::default();
    base.strip.segment_length = Mm(4.0);
    let spec = SweepSpec {
        fabrics: vec![base.fabric.clone()],
        base,
        params: wipinch_sim::SimParams::default(),
        pinch_lengths: vec![Cm(6.0)],
        finger_gaps: vec![Cm(3.0), Cm(4.0)],
        strip_lengths: vec![Cm(10.0), Cm(15.0), Cm(20.0)],
        trials: 1,
        seed: 1,
        uncertainty: Uncertainty::none(),
    };
    let records: Vec<_> = (0..spec.total_trials()).map(|i| spec.run_trial(i)).collect();
    let mut v = wipinch_viz::SweepView::new(&spec, &table(&spec, &records)).unwrap();
    for (k, r) in v.rows.iter_mut().enumerate() {
        r.threshold_strip_length_cm = Some(r.eq15_strip_length_cm + 0.2 * k as f64);
        r.threshold = "interpolated";
    }
    let page = dir.join("labels.html");
    let figure = dir.join("labels.svg");
    let view = wipinch_viz::View::Sweep(Box::new(v.clone()));
    std::fs::write(&page, wipinch_viz::report_html(&[view])).unwrap();
    std::fs::write(&figure, wipinch_viz::plot::sweep_svg(&v).unwrap()).unwrap();
    [page, figure]
}

#[test]
fn view_writes_one_page_and_figures_from_run_and_sweep_files() {
    let d = tempfile::tempdir().unwrap();
    let run = d.path().join("trial.json");
    run_ok(&["simulate", "--strip-length", "10cm", "--segment-length", "4mm", "--out", s(&run)]);
    // Two shards of one sweep merge into one view.
    let shards: Vec<PathBuf> = (1..=2)
        .map(|k| {
            let p = d.path().join(format!("sweep-{k}.jsonl"));
            let shard = format!("{k}/2");
            run_ok(&[
                "sweep",
                "--strip-length",
                "10cm,20cm",
                "--trials",
                "2",
                "--segment-length",
                "4mm",
                "--shard",
                &shard,
                "--out",
                s(&p),
            ]);
            p
        })
        .collect();
    // `sweep report` merges the shards into the same table, its page and its figure.
    let merged = d.path().join("merged.png");
    let merged_page = d.path().join("merged.html");
    let table = run_ok(&[
        "sweep",
        "report",
        s(&shards[0]),
        s(&shards[1]),
        "--plot",
        s(&merged),
        "--view",
        s(&merged_page),
    ]);
    assert!(table.contains("handkerchief"), "{table}");
    assert_eq!(&std::fs::read(&merged).unwrap()[1..4], b"PNG");
    assert!(std::fs::read_to_string(&merged_page).unwrap().contains("\"kind\":\"sweep\""));
    let page = d.path().join("report.html");
    let figs = d.path().join("figs");
    let out = run_ok(&[
        "view",
        s(&run),
        s(&shards[0]),
        s(&shards[1]),
        "-o",
        s(&page),
        "--svg",
        s(&figs),
        "--png",
        s(&figs),
    ]);
    assert!(out.contains("(2 views)"), "{out}");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    for f in ["trial.svg", "trial.png", "sweep-1.svg", "sweep-1.png"] {
        assert!(figs.join(f).is_file(), "{f} missing");
    }
    let svg = std::fs::read_to_string(figs.join("sweep-1.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("Eq. 15"));
    // The merged sweep holds every trial of both shards: 2 cells × 2 trials.
    let start = html.find("id=\"wipinch-data\">").unwrap() + "id=\"wipinch-data\">".len();
    let data: serde_json::Value =
        serde_json::from_str(&html[start..start + html[start..].find("</script>").unwrap()])
            .unwrap();
    let cells = data[1]["rows"][0]["cells"].as_array().unwrap();
    let trials: u64 = cells.iter().map(|c| c["trials"].as_u64().unwrap()).sum();
    assert_eq!((data[1]["kind"].as_str(), trials), (Some("sweep"), 4));
}

#[test]
fn view_refuses_bad_input_by_name_before_any_work() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    let missing = p.join("missing.json");
    let e = bad_input(&["view", s(&missing), "-o", s(&p.join("r.html"))]);
    assert!(e.contains("missing.json"), "{e}");
    let junk = p.join("junk.json");
    std::fs::write(&junk, "{\"format\": \"something-else\"}").unwrap();
    let e = bad_input(&["view", s(&junk), "-o", s(&p.join("r.html"))]);
    assert!(e.contains("junk.json") && e.contains("neither a run file"), "{e}");
    let det = p.join("det.json");
    std::fs::write(&det, "{\"candidates\": [], \"plane_camera\": {}}").unwrap();
    let e = bad_input(&["view", s(&det), "-o", s(&p.join("r.html"))]);
    assert!(e.contains("detect") && e.contains("--view"), "{e}");
    // The page may not overwrite its input, nor go to a folder that does not exist.
    let e = bad_input(&["view", s(&junk), "-o", s(&junk)]);
    assert!(e.contains("is also an input"), "{e}");
    let e = bad_input(&["simulate", "--view", s(&p.join("no/such/r.html"))]);
    assert!(e.contains("does not exist"), "{e}");
    // A figure's format comes from its extension, checked before the sweep runs.
    let e = bad_input(&["sweep", "--strip-length", "10cm", "--plot", s(&p.join("fig.pdf"))]);
    assert!(e.contains("--plot") && e.contains(".svg or .png"), "{e}");
    assert!(!p.join("r.html").exists());
}

/// Where a browser check may run: Debian's Chromium, Node.js, and the driver installed by
/// `npm ci` in `crates/wipinch-viz/tests/browser` (what `.ci/run` installs).
fn browser_setup() -> Result<PathBuf, String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../wipinch-viz/tests/browser");
    let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
    if !Path::new(&chromium).exists() {
        return Err(format!("no Chromium at {chromium}"));
    }
    if !dir.join("node_modules/playwright-core").is_dir() {
        return Err(format!("no playwright-core in {}/node_modules (npm ci)", dir.display()));
    }
    if std::process::Command::new("node").arg("--version").output().is_err() {
        return Err("no node".into());
    }
    Ok(dir)
}

#[test]
fn reports_work_in_a_real_browser() {
    // CI sets WIPINCH_BROWSER_TESTS=1 in its browser stage, where a missing browser fails the
    // test, and 0 in the stages before it, while the browser is still being installed.
    let required = std::env::var_os("WIPINCH_BROWSER_TESTS");
    if required.as_deref() == Some("0".as_ref()) {
        eprintln!("skipped: WIPINCH_BROWSER_TESTS=0");
        return;
    }
    let dir = match browser_setup() {
        Ok(d) => d,
        Err(why) if required.is_none() => {
            eprintln!("skipped: {why}; set WIPINCH_BROWSER_TESTS=1 to require it");
            return;
        }
        Err(why) => panic!("WIPINCH_BROWSER_TESTS is set but {why}"),
    };
    // Screenshots stay in the test's output folder as artifacts.
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("viewer");
    std::fs::create_dir_all(&out).unwrap();
    let r = reports(&out);
    let mut node = std::process::Command::new("node");
    node.arg(dir.join("check.mjs"));
    for (flag, path) in [
        ("--run", &r.run[0]),
        ("--run-file", &r.run[1]),
        ("--detection", &r.detection),
        ("--sweep", &r.sweep),
        ("--plan", &r.plan[0]),
        ("--plan-file", &r.plan[1]),
        ("--out", &out),
    ] {
        node.arg(flag).arg(path);
    }
    for path in &r.labels {
        node.arg("--labels").arg(path);
    }
    for path in &r.figures {
        node.arg("--figure").arg(path);
    }
    let result = node.output().unwrap();
    let log = format!(
        "{}{}",
        String::from_utf8_lossy(&result.stdout),
        String::from_utf8_lossy(&result.stderr)
    );
    eprintln!("{log}");
    assert!(result.status.success(), "browser checks failed:\n{log}");
    for shot in ["run.png", "detection.png", "sweep.png", "plan.png"] {
        assert!(out.join(shot).is_file(), "{shot} missing");
    }
}
