//! The run file: the streamed file is the serialised `RunFile`, it reads back through the same
//! type, bad files are named, and the classifier's adapter turns a run into the motions the
//! paper defines.

use wipinch_mech::Phase;
use wipinch_mech::taxonomy::{ClassifyParams, Motion, classify};
use wipinch_mech::units::{Cm, Mm};
use wipinch_sim::{
    ContactState, Frame, FramePad, PadControl, Record, RunFile, RunFileWriter, RunHeader, Scenario,
    SimParams, run, simulate,
};

fn short_scenario() -> Scenario {
    let mut sc = Scenario::default();
    sc.strip.length = Cm(10.0);
    sc.strip.segment_length = Mm(2.0);
    sc
}

/// Streaming the run to a writer gives exactly the text of the whole `RunFile` serialised at
/// once, and that text reads back into an equal `RunFile`.
#[test]
fn the_streamed_file_is_the_serialised_run_and_reads_back() {
    let (sc, params) = (short_scenario(), SimParams::default());
    let whole = run(&sc, &params).unwrap();
    let mut writer = RunFileWriter::new(Vec::new(), &RunHeader::new(&sc, &params)).unwrap();
    let outcome = simulate(&sc, &params, &mut writer).unwrap();
    let streamed = String::from_utf8(writer.finish(&outcome).unwrap()).unwrap();
    assert_eq!(streamed, serde_json::to_string(&whole).unwrap());
    let back = RunFile::from_json(&streamed).unwrap();
    assert!(back == whole, "the run file reads back bit-exactly");
    assert_eq!(back.steps().count(), whole.outcome.steps);
    assert!(back.frames().count() > 100);
}

#[test]
fn bad_run_files_are_named() {
    let err = |text: &str| RunFile::from_json(text).unwrap_err().to_string();
    let e = err(r#"{"format":"wipinch-tracks","version":1}"#);
    assert!(e.contains("\"format\"") && e.contains("wipinch-run"), "{e}");
    let e = err(r#"{"format":"wipinch-run","version":1}"#);
    assert!(e.contains("\"version\"") && e.contains('2'), "{e}");
    let e = err("[1, 2]");
    assert!(e.contains("JSON object"), "{e}");
    let (sc, params) = (short_scenario(), SimParams::default());
    let mut text = serde_json::to_string(&run(&sc, &params).unwrap()).unwrap();
    text = text.replacen("\"pad_names\"", "\"pad_nmes\"", 1);
    let e = err(&text);
    assert!(e.contains("pad_nmes"), "{e}");
}

/// Found by the `run_file` fuzz target: a run file whose records disagree on the strip's node
/// count (or on their pads) made the viewer index past a record's nodes. Such files are
/// refused when read, naming the record.
#[test]
fn issue_15_run_files_whose_records_disagree_on_their_sizes_are_refused() {
    let (sc, params) = (short_scenario(), SimParams::default());
    let good = run(&sc, &params).unwrap();
    let text = |r: &RunFile| serde_json::to_string(r).unwrap();
    let mut extra_node = good.clone();
    if let Some(Record::Step(s)) =
        extra_node.records.iter_mut().find(|r| matches!(r, Record::Step(_)))
    {
        s.nodes_m.push([0.0, 0.0]);
        s.contacts.push(ContactState::Free);
    }
    let e = RunFile::from_json(&text(&extra_node)).unwrap_err().to_string();
    assert!(e.contains("record") && e.contains("nodes"), "{e}");
    let mut short_list = good.clone();
    if let Some(Record::Frame(f)) = short_list.records.last_mut() {
        f.contacts.pop();
    }
    if let Some(Record::Step(s)) =
        short_list.records.iter_mut().rev().find(|r| matches!(r, Record::Step(_)))
    {
        s.pad_forces_n.pop();
    }
    let e = RunFile::from_json(&text(&short_list)).unwrap_err().to_string();
    assert!(e.contains("entries") || e.contains("contacts"), "{e}");
    let mut one_pad = good.clone();
    if let Some(Record::Frame(f)) = one_pad.records.first_mut() {
        f.pads.pop();
    }
    let e = RunFile::from_json(&text(&one_pad)).unwrap_err().to_string();
    assert!(e.contains("record 0 has 1 pads"), "{e}");
    assert_eq!(RunFile::from_json(&text(&good)).unwrap(), good);
    // Slider states, where a step has them, are one per node; a hysteretic run's energy budget
    // needs them in every step.
    let mut sliders = good.clone();
    let steps = sliders.records.iter_mut().filter_map(|r| match r {
        Record::Step(s) => Some(s),
        Record::Frame(_) => None,
    });
    for (k, s) in steps.enumerate() {
        s.slip_curvatures_per_m = vec![0.0; if k == 0 { 3 } else { s.nodes_m.len() }];
    }
    let e = RunFile::from_json(&text(&sliders)).unwrap_err().to_string();
    assert!(e.contains("slip_curvatures_per_m") && e.contains("entries"), "{e}");
    let mut hysteretic = good.clone();
    hysteretic.scenario.bending.hysteresis_ratio = Some(wipinch_mech::units::PerCm(1.0));
    let e = wipinch_sim::energy::energy_budget(&hysteretic).unwrap_err().to_string();
    assert!(e.contains("sliders"), "{e}");
}

/// A run in the simulator's contract, built by hand: a strip of 41 nodes 5 mm apart; the pads
/// come down from 2 mm above it (press, not in contact for the first 0.2 s), pad 0 then drags
/// its part of the strip 20 mm toward pad 1 while the middle rises into a wrinkle (wipe), then
/// both pads lift off (release). Pad i's contact flag drops for one wipe frame (chatter).
fn hand_made_run() -> RunFile {
    let dt = 0.01;
    let (press, wipe, release) = (50usize, 100usize, 30usize);
    let mut records = Vec::new();
    for k in 0..=(press + wipe + release) {
        let t = k as f64 * dt;
        let (phase, lift, shift) = if k <= press {
            (Phase::Press, (0.002 - 0.01 * t).max(0.0), 0.0)
        } else if k <= press + wipe {
            (Phase::Wipe, 0.0, 0.02 * (k - press) as f64 / wipe as f64)
        } else {
            (Phase::Release, 0.01 * (k - press - wipe) as f64 * dt, 0.02)
        };
        // Nodes: x from 0 to 0.2 m; the part left of x = 0.07 m moves with pad 0, the wrinkle
        // between the pads rises as a bump holding the arc length roughly.
        let nodes_m = (0..41)
            .map(|n| {
                let x0 = n as f64 * 0.005;
                if x0 <= 0.07 {
                    [x0 + shift, 0.0]
                } else if x0 < 0.13 {
                    let s = (x0 - 0.07) / 0.06;
                    [x0 + shift * (1.0 - s), 0.5 * shift * (std::f64::consts::PI * s).sin()]
                } else {
                    [x0, 0.0]
                }
            })
            .collect();
        let in_contact = lift == 0.0 && phase != Phase::Release;
        let pad = |x: f64, chatter: bool| FramePad {
            center_m: [x, 0.0015 + lift],
            control: PadControl::Position,
            normal_force_n: 0.1,
            tangential_force_n: 0.0,
            in_contact: in_contact && !chatter,
        };
        let pads = vec![pad(0.0701 + shift, k == press + 40), pad(0.13, false)];
        let contacts = vec![ContactState::Free; 41];
        records.push(Record::Frame(Frame {
            t_s: t,
            phase,
            nodes_m,
            pads,
            plates: Vec::new(),
            contacts,
        }));
    }
    let (sc, params) = (Scenario::default(), SimParams::default());
    let outcome = wipinch_sim::run_outcome(&short_scenario(), &params).unwrap();
    RunFile::new(RunHeader::new(&sc, &params), records, outcome)
}

#[test]
fn run_wipe_is_wiping_deformation_and_press_is_static() {
    let rec = hand_made_run().to_recording().unwrap();
    assert_eq!(rec.fingers.len(), 2);
    assert_eq!(rec.fingers[0].name, "i");
    // Object point of pad i: node 14 (x = 70 mm) is nearest its centre at first contact.
    assert!((rec.fingers[0].object_cm[0][0] - 7.0).abs() < 1e-9);
    assert!((rec.fingers[1].object_cm[0][0] - 13.0).abs() < 1e-9);
    assert_eq!(rec.object_points.len(), wipinch_sim::run_file::MAX_RUN_OBJECT_POINTS);
    let phases = rec.phases.clone().unwrap();
    let c = classify(&rec, &ClassifyParams::default()).unwrap();
    let labels = c.labels();
    let of = |phase: Phase| -> Vec<Motion> {
        labels.iter().zip(&phases).filter(|(_, p)| **p == phase).map(|(l, _)| *l).collect()
    };
    assert!(of(Phase::Press).iter().all(|&m| m == Motion::Static), "{:?}", c.segments);
    let wipe = of(Phase::Wipe);
    let right = wipe.iter().filter(|&&m| m == Motion::WipingDeformation).count();
    assert!(right + 2 >= wipe.len(), "{:?}", c.segments);
}

/// The contact forces a run file stores are the solver's: recomputed from the file alone,
/// every pad's normal force is the sum of its nodes' pad normal forces, the pressing pads carry
/// the fingers' weight, and the floor carries the strip's weight plus both pads' push while
/// the strip lies still under the pressing pads.
#[test]
fn stored_contact_forces_balance_the_loads() {
    let (sc, params) = (short_scenario(), SimParams::default());
    let r = run(&sc, &params).unwrap();
    let finger_weight_n = 0.050 * 9.80665;
    let strip_weight_n = 0.010 * 3.0 * 10.0 * 9.80665e-3;
    let press_end = r.steps().filter(|s| s.phase == Phase::Press).last().unwrap();
    for (p, pad) in press_end.pads.iter().enumerate() {
        let of_nodes: f64 = press_end
            .pad_forces_n
            .iter()
            .zip(&press_end.contacts)
            .filter(|(f, _)| f[0] != 0.0)
            .map(|(f, _)| f[0])
            .sum::<f64>();
        assert!(pad.in_contact, "pad {p}");
        assert!((pad.normal_force_n - finger_weight_n).abs() < 1e-12, "pad {p}");
        assert!((of_nodes - 2.0 * finger_weight_n).abs() < 1e-9, "{of_nodes}");
    }
    let floor: f64 = press_end.floor_forces_n.iter().map(|f| f[0]).sum();
    let expected = strip_weight_n + 2.0 * finger_weight_n;
    assert!((floor / expected - 1.0).abs() < 1e-6, "floor {floor} N vs {expected} N");
}

/// A sink that fails after a few records.
struct FailingSink {
    left: usize,
    last_t_s: f64,
}

impl wipinch_sim::RunObserver for FailingSink {
    fn wants_steps(&self) -> bool {
        true
    }
    fn record(&mut self, record: Record) -> std::io::Result<()> {
        self.last_t_s = match &record {
            Record::Step(s) => s.t_s,
            Record::Frame(f) => f.t_s,
        };
        if self.left == 0 {
            return Err(std::io::Error::other("disk full"));
        }
        self.left -= 1;
        Ok(())
    }
}

/// States are handed over as they are computed, not collected first (a long run with `--out`
/// must not hold its states in memory): a sink that fails after ten records stops the trial
/// within its first second, with the sink's error.
#[test]
fn records_stream_out_as_the_trial_runs() {
    let mut sink = FailingSink { left: 10, last_t_s: 0.0 };
    let e = simulate(&short_scenario(), &SimParams::default(), &mut sink).unwrap_err();
    assert!(matches!(e, wipinch_sim::Error::Output(_)), "{e}");
    assert!(e.to_string().contains("disk full"), "{e}");
    assert!(sink.last_t_s < 1.0, "stopped at {} s of a 5.2 s trial", sink.last_t_s);
}

/// The outcome's `floor_mu_needed` is what the run file's last step says, recomputed here from
/// its positions, contact states and floor forces: the arch is the stretch around the highest
/// node that is off the floor, each foot the strip beyond it, and each foot needs `|ΣT| / ΣN`.
#[test]
fn the_floor_friction_needed_is_that_of_the_last_step_of_the_run() {
    let mut sc = short_scenario();
    sc.fabric.mu2_floor = wipinch_mech::units::Mu(1.5);
    let run = run(&sc, &SimParams::default()).unwrap();
    let last = run
        .records
        .iter()
        .rev()
        .find_map(|r| if let Record::Step(s) = r { Some(s) } else { None })
        .unwrap();
    let on_floor =
        |k: usize| matches!(last.contacts[k], ContactState::FloorStick | ContactState::FloorSlip);
    let mut peak = 0;
    for (k, p) in last.nodes_m.iter().enumerate() {
        if p[1] > last.nodes_m[peak][1] {
            peak = k;
        }
    }
    assert!(!on_floor(peak));
    let left = (0..peak).rev().find(|&k| on_floor(k)).unwrap();
    let right = (peak..last.contacts.len()).find(|&k| on_floor(k)).unwrap();
    let needed = |feet: &[[f64; 2]]| {
        let (n, t) = feet.iter().fold((0.0, 0.0), |(n, t), f| (n + f[0], t + f[1]));
        f64::abs(t) / n
    };
    let feet = &last.floor_forces_n;
    let expected = needed(&feet[..=left]).max(needed(&feet[right..]));
    let got = run.outcome.floor_mu_needed.unwrap();
    assert!((got - expected).abs() <= 1e-12 * expected, "{got} vs {expected}");
    // A standing arch needs less than the floor has; the thrusts on its feet balance up to
    // what the strip's own motion in the last step takes: Σ m·aₓ, with the backward-Euler
    // acceleration of the last three states (lumped masses: half a segment at each end).
    assert!(run.outcome.stands && got < 1.5, "{got}");
    let thrust = |r: &[[f64; 2]]| r.iter().map(|f| f[1]).sum::<f64>();
    let (tl, tr) = (thrust(&feet[..=left]), thrust(&feet[right..]));
    let steps: Vec<_> = run
        .records
        .iter()
        .filter_map(|r| if let Record::Step(s) = r { Some(s) } else { None })
        .collect();
    let [s0, s1, s2] = [steps.len() - 3, steps.len() - 2, steps.len() - 1].map(|i| steps[i]);
    assert!(s2.pads.iter().all(|p| !p.in_contact), "the pads are off the cloth");
    let f = &sc.fabric.fabric;
    let per_length_kg_m = f.areal_weight.kg_per_m2() * f.width.m();
    let n = s2.nodes_m.len();
    let ds = sc.strip.length.m() / (n - 1) as f64;
    let inertia: f64 = (0..n)
        .map(|k| {
            let m = per_length_kg_m * ds * if k == 0 || k == n - 1 { 0.5 } else { 1.0 };
            let v1 = (s1.nodes_m[k][0] - s0.nodes_m[k][0]) / s1.step_s;
            let v2 = (s2.nodes_m[k][0] - s1.nodes_m[k][0]) / s2.step_s;
            m * (v2 - v1) / s2.step_s
        })
        .sum();
    let all: f64 = feet.iter().map(|f| f[1]).sum();
    assert!((tl + tr - all).abs() <= 1e-12, "the floor pushes only at the feet");
    let tol = n as f64 * SimParams::default().force_tol_n;
    assert!((all - inertia).abs() <= tol, "Σ floor {all:e} N vs Σ m·a {inertia:e} N");
}
