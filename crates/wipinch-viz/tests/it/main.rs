//! Integration tests of wipinch-viz: every number a view shows is checked against the run
//! file or the detection it came from, recomputed here without the viewer's code.

mod mcap_log;

use wipinch_mech::units::{G_STANDARD, Mm};
use wipinch_sim::{Record, RunFile, RunFileWriter, RunHeader, Scenario, SimParams};
use wipinch_viz::{DetectionView, RunView, View, ViewLimits, report_html};

/// A run of `sc` with its run file in memory.
fn run_file(sc: &Scenario) -> RunFile {
    let params = SimParams::default();
    let mut w = RunFileWriter::new(Vec::new(), &RunHeader::new(sc, &params)).unwrap();
    let outcome = wipinch_sim::simulate(sc, &params, &mut w).unwrap();
    RunFile::from_json(std::str::from_utf8(&w.finish(&outcome).unwrap()).unwrap()).unwrap()
}

/// The default trial at 4 mm segments (fast, and it stands).
fn coarse() -> Scenario {
    let mut sc = Scenario::default();
    sc.strip.segment_length = Mm(4.0);
    sc
}

#[test]
fn run_view_holds_every_frame_and_step_as_the_run_file_does() {
    let run = run_file(&coarse());
    let v = RunView::new(&run).unwrap();
    let frames: Vec<_> = run.frames().collect();
    let steps: Vec<_> = run.steps().collect();
    assert_eq!((v.frames.len(), v.frames_total), (frames.len(), frames.len()));
    assert_eq!((v.steps.len(), v.steps_total), (steps.len(), steps.len()));
    for (f, fv) in frames.iter().zip(&v.frames) {
        assert_eq!(f.t_s, fv.t_s);
        for (k, p) in f.nodes_m.iter().enumerate() {
            assert!((p[0] * 1e6 - fv.state.x_um[k] as f64).abs() <= 0.5);
            assert!((p[1] * 1e6 - fv.state.z_um[k] as f64).abs() <= 0.5);
        }
        let letters: String = f
            .contacts
            .iter()
            .map(|c| match serde_json::to_value(c).unwrap().as_str().unwrap() {
                "free" => 'f',
                "floor-stick" => 's',
                "floor-slip" => 'l',
                "pad-stick" => 'S',
                "pad-slip" => 'L',
                "pad-face" => 'F',
                other => panic!("unknown contact state {other}"),
            })
            .collect();
        assert_eq!(letters, fv.state.contacts);
    }
    for (s, sv) in steps.iter().zip(&v.steps) {
        for (k, f) in s.floor_forces_n.iter().enumerate() {
            for (c, &value) in f.iter().enumerate() {
                let shown = sv.floor_n[2 * k + c];
                assert!((shown - value).abs() <= 1e-3 * value.abs(), "step {} node {k}", s.t_s);
            }
        }
    }
    // The stages cover the run in the trial's order.
    let phases: Vec<_> = v.stages.iter().map(|s| s.phase).collect();
    // (No opening in this trial and no pinch: press, wipe, release, settle.)
    use wipinch_sim::Phase;
    let expected = vec![Phase::Press, Phase::Wipe, Phase::Release, Phase::Settle];
    assert_eq!(phases, expected);
    assert_eq!(v.stages[0].start_s, 0.0);
    assert_eq!(v.stages[3].end_s, run.outcome.sim_time_s);
    assert!(v.stages.windows(2).all(|w| (w[0].end_s - w[1].start_s).abs() < 1e-12));
}

#[test]
fn run_series_match_an_independent_recomputation_from_the_run_file() {
    let sc = coarse();
    let run = run_file(&sc);
    let v = RunView::new(&run).unwrap();
    // Node masses and stiffnesses from the scenario's fabric, written out here: a uniform strip
    // of N equal segments, half a segment's mass at each end node.
    let f = &sc.fabric.fabric;
    let w_m = f.width.0 * 1e-2;
    let mass_per_len = f.areal_weight.0 * 10.0 * w_m; // g/cm² → kg/m², times width
    let ei = f.bending_rigidity.0 * f.width.0 * 1e-3 * G_STANDARD * 1e-4; // gf·cm² → N·m²
    let ea = run.params.axial_stiffness_n;
    let len = sc.strip.length.0 * 1e-2;
    let steps: Vec<_> = run.steps().collect();
    let n = steps[0].nodes_m.len();
    let ds = len / (n - 1) as f64;
    let mass = |k: usize| mass_per_len * ds * if k == 0 || k == n - 1 { 0.5 } else { 1.0 };
    let half_t = 0.5 * sc.thickness().0 * 1e-3;
    let start = &run.frames().next().unwrap().nodes_m;
    let close = |a: f64, b: f64, what: &str| {
        assert!((a - b).abs() <= 1e-3 * b.abs() + 1e-12, "{what}: shown {a}, recomputed {b}");
    };
    for (i, s) in steps.iter().enumerate() {
        let q = &s.nodes_m;
        let grav: f64 = (0..n).map(|k| mass(k) * G_STANDARD * q[k][1]).sum();
        let seg = |k: usize| [q[k + 1][0] - q[k][0], q[k + 1][1] - q[k][1]];
        let stretch: f64 =
            (0..n - 1).map(|k| 0.5 * ea / ds * (seg(k)[0].hypot(seg(k)[1]) - ds).powi(2)).sum();
        let bend: f64 = (1..n - 1)
            .map(|k| {
                let (a, b) = (seg(k - 1), seg(k));
                let phi = (a[0] * b[1] - a[1] * b[0]).atan2(a[0] * b[0] + a[1] * b[1]);
                0.5 * ei / ds * phi * phi
            })
            .sum();
        let peak = q.iter().map(|p| p[1]).fold(f64::MIN, f64::max) - half_t;
        close(v.series.gravity_mj[i], grav * 1e3, "gravity");
        close(v.series.elastic_mj[i], (stretch + bend) * 1e3, "elastic");
        close(v.series.peak_height_mm[i], peak * 1e3, "peak");
        close(v.series.end_left_mm[i], (q[0][0] - start[0][0]) * 1e3, "left end");
        close(v.series.pad_normal_n[0][i], s.pads[0].normal_force_n, "pad i normal");
    }
    // After the wipe the strip's left end has moved by the finger's travel (it is dragged).
    let wiped = v.series.end_left_mm[steps.iter().rposition(|s| s.phase.name() == "wipe").unwrap()];
    assert!((wiped - sc.fingers.travel.0 * 10.0).abs() < 0.1, "left end moved {wiped} mm");
    // Once the hand has gone nothing does work on the strip: backward Euler and friction only
    // dissipate, so the energy it ends the settle with is at most what it started it with.
    let settle: Vec<usize> =
        (0..steps.len()).filter(|&i| steps[i].phase.name() == "settle").collect();
    let total = |i: usize| v.series.gravity_mj[i] + v.series.elastic_mj[i] + v.series.kinetic_mj[i];
    let (first, last) = (settle[0], *settle.last().unwrap());
    assert!(total(last) <= total(first) * (1.0 + 1e-3), "{} → {} mJ", total(first), total(last));
}

#[test]
fn verdict_reasons_name_the_criterion_that_decided() {
    let stands = RunView::new(&run_file(&coarse())).unwrap();
    assert!(stands.outcome.stands);
    assert!(
        stands.reason.contains("kept") && stands.reason.contains("at least 50 %"),
        "{}",
        stands.reason
    );
    let needed = format!("need a floor friction of {:.3}", stands.outcome.floor_mu_needed.unwrap());
    assert!(stands.reason.contains(&needed), "{}", stands.reason);
    // A 10 cm strip on a slippery floor: it forms, then collapses.
    let mut sc = coarse();
    sc.strip.length = wipinch_mech::units::Cm(10.0);
    sc.fabric.mu2_floor = wipinch_mech::units::Mu(0.4);
    let collapsed = RunView::new(&run_file(&sc)).unwrap();
    assert!(collapsed.outcome.formed && !collapsed.outcome.stands);
    assert!(
        collapsed.reason.contains("lost its height") || collapsed.reason.contains("an end slid"),
        "{}",
        collapsed.reason
    );
    assert!(collapsed.reason.contains("first in the"), "{}", collapsed.reason);
    // Judged by the paper's criterion, the reason gives the shapes it compared, in the run
    // file's numbers.
    let mut sc = coarse();
    sc.criteria.shape = Some(wipinch_sim::criterion::ShapeCriterion::default());
    let shaped = RunView::new(&run_file(&sc)).unwrap();
    let s = shaped.outcome.shape.clone().unwrap();
    let go = s.let_go.unwrap();
    assert!(shaped.reason.starts_with("it kept its shape at rest"), "{}", shaped.reason);
    let numbers = format!("{:.2} mm high, {:.2} mm between its feet", go.height.0, go.span.0);
    assert!(shaped.reason.contains(&numbers), "{}", shaped.reason);
}

#[test]
fn long_runs_are_thinned_to_the_limits_keeping_both_ends() {
    let run = run_file(&coarse());
    let v = RunView::with_limits(&run, ViewLimits { max_frames: 10, max_steps: 7 }).unwrap();
    assert_eq!((v.frames.len(), v.steps.len()), (10, 7));
    let frames: Vec<_> = run.frames().collect();
    assert_eq!(v.frames[0].t_s, frames[0].t_s);
    assert_eq!(v.frames[9].t_s, frames.last().unwrap().t_s);
    assert!(v.frames.windows(2).all(|w| w[0].t_s < w[1].t_s));
    // The plots keep every step.
    assert_eq!(v.series.t_s.len(), run.steps().count());
}

#[test]
fn a_run_file_without_states_is_refused_by_name() {
    let mut run = run_file(&coarse());
    run.records.retain(|r| matches!(r, Record::Frame(_)));
    let e = RunView::new(&run).unwrap_err().to_string();
    assert!(e.contains("run file") && e.contains("0 solver steps"), "{e}");
}

/// The JSON inside the page's data block.
fn page_data(html: &str) -> serde_json::Value {
    let open = "<script type=\"application/json\" id=\"wipinch-data\">";
    let start = html.find(open).unwrap() + open.len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).unwrap()
}

#[test]
fn the_page_is_self_contained_and_its_data_survives_hostile_names() {
    let mut sc = coarse();
    sc.fabric.fabric.name = "</script><script>alert(1)</script> & <b>".into();
    let v = View::Run(Box::new(RunView::new(&run_file(&sc)).unwrap()));
    let html = report_html(std::slice::from_ref(&v));
    assert!(html.starts_with("<!DOCTYPE html>"));
    // Nothing is fetched: no external script, style, image or font.
    for needle in ["<link", " src=\"http", "url(http", "@import", "src=\"//"] {
        assert!(!html.contains(needle), "the page references an external resource: {needle}");
    }
    assert!(!html.contains("<script>alert(1)"), "a name must not become markup");
    assert!(html.contains("<title>wipinch — handkerchief") || html.contains("&lt;/script&gt;"));
    assert_eq!(html.matches("id=\"wipinch-data\"").count(), 1);
    assert_eq!(page_data(&html), serde_json::to_value([&v]).unwrap());
}

#[test]
fn figures_render_as_svg_and_png_with_the_shipped_font() {
    let v = RunView::new(&run_file(&coarse())).unwrap();
    let svg = wipinch_viz::plot::run_svg(&v).unwrap();
    assert!(svg.starts_with("<svg") || svg.contains("<svg"), "not an SVG");
    for title in ["pad forces on the cloth [N]", "peak height", "energy [mJ]", "N i", "T j"] {
        assert!(svg.contains(title), "the SVG lacks the text {title:?}");
    }
    let png = wipinch_viz::plot::run_png(&v).unwrap();
    let decoder = png::Decoder::new(std::io::Cursor::new(png));
    let reader = decoder.read_info().unwrap();
    let info = reader.info();
    assert_eq!((info.width, info.height), (900, 30 + 4 * 260));
}

#[test]
fn sweep_view_carries_the_papers_table2_cells_beside_the_simulated_ones() {
    use wipinch_mech::units::Cm;
    use wipinch_sim::sweep::table;
    let (spec, records) = small_sweep(&[Cm(3.0), Cm(3.5)], &[Cm(15.0), Cm(20.0)]);
    let v = wipinch_viz::SweepView::new(&spec, &table(&spec, &records)).unwrap();
    assert_eq!(v.rows.len(), 2);
    // l = 3 cm is a row of Table 2 (0 / 80 / 100 % at 10 / 15 / 20 cm); l = 3.5 cm is not.
    let paper: Vec<(f64, f64)> =
        v.rows[0].paper.iter().map(|p| (p.strip_length_cm, p.success_rate)).collect();
    assert_eq!(paper, vec![(10.0, 0.0), (15.0, 0.8), (20.0, 1.0)]);
    assert!(v.rows[1].paper.is_empty());
    let svg = wipinch_viz::plot::sweep_svg(&v).unwrap();
    assert!(svg.contains("Eq. 15") && svg.contains("paper, Table 2"));
}

#[test]
fn detection_view_projects_candidates_onto_their_own_pixels() {
    use wipinch_percept::{DetectParams, detect, synth::Scene};
    let scene = Scene { provide_mask: true, ..Scene::default() };
    let (frame, _) = scene.render().unwrap();
    let params = DetectParams::default();
    let det = detect(&frame, &params).unwrap();
    assert!(!det.candidates.is_empty());
    let v = DetectionView::new(&frame, &det, 5, params.finger_width_m).unwrap();
    assert_eq!(v.candidates.len(), 5.min(det.candidates.len()));
    assert_eq!(v.candidates_total, det.candidates.len());
    let (w, h) = (f64::from(frame.depth.width), f64::from(frame.depth.height));
    for (c, d) in v.candidates.iter().zip(&det.candidates) {
        // The edge point's 3-D position, projected, lands on the pixel it was found at.
        let p = det.pixel_of(&frame.camera, d.point_m).unwrap();
        assert!(
            (p[0] - c.pixel[0]).abs() < 1.0 && (p[1] - c.pixel[1]).abs() < 1.0,
            "{p:?} vs {:?}",
            c.pixel
        );
        assert_eq!(c.strip_px.len(), 4);
        assert_eq!(c.fingertips_px.len(), 2);
        for q in c.strip_px.iter().chain(&c.fingertips_px) {
            assert!((-1.0..=w + 1.0).contains(&q[0]) && (-1.0..=h + 1.0).contains(&q[1]), "{q:?}");
        }
    }
    // The inline image is a PNG of the frame's size.
    let b64 = v.image.strip_prefix("data:image/png;base64,").unwrap();
    let bytes = decode_base64(b64);
    let reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap();
    assert_eq!(
        (reader.info().width, reader.info().height),
        (frame.depth.width, frame.depth.height)
    );
}

/// A plain base64 decoder, written here to check the viewer's encoder from outside.
fn decode_base64(s: &str) -> Vec<u8> {
    let val = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        b'/' => 63,
        _ => panic!("not base64: {c}"),
    };
    let mut out = Vec::new();
    for chunk in s.as_bytes().chunks(4) {
        let data: Vec<u8> = chunk.iter().copied().filter(|&c| c != b'=').map(val).collect();
        let n = data.iter().fold(0u32, |n, &d| (n << 6) | u32::from(d)) << (6 * (4 - data.len()));
        out.extend(n.to_be_bytes()[1..data.len()].iter());
    }
    out
}

/// A panel's row named `name`: its value with its unit.
fn row(m: &wipinch_viz::ModelView, name: &str) -> String {
    let r = m.groups.iter().flat_map(|g| &g.rows).find(|r| r.name == name);
    let r = r.unwrap_or_else(|| panic!("no row {name:?} in {m:#?}"));
    if r.unit.is_empty() { r.value.clone() } else { format!("{} {}", r.value, r.unit) }
}

#[test]
fn the_model_panel_shows_the_physics_and_numbers_of_the_run_files_scenario() {
    use wipinch_mech::units::{GfCmPerCm, MmPerS, PerCm};
    use wipinch_sim::model::Model;
    // The default scenario: elastic bending, kinetic = static friction, 2 mm of end slip.
    let v = RunView::new(&run_file(&coarse())).unwrap();
    assert_eq!(v.model.kind, Model::Ideal);
    assert_eq!(row(&v.model, "bending"), "elastic");
    assert_eq!(row(&v.model, "μk/μs"), "1");
    assert_eq!(row(&v.model, "max end slip after release (stands)"), "2 mm");
    assert_eq!(row(&v.model, "segment length"), "4 mm");
    assert_eq!(row(&v.model, "K′ bending rigidity"), "0.043 gf·cm²/cm");
    assert_eq!(row(&v.model, "ρ areal weight"), "0.01 g/cm²");
    // Kinetic friction below static: the kinetic coefficients are the static ones × 0.8.
    let mut sc = coarse();
    sc.friction.kinetic_over_static = Some(0.8);
    sc.friction.stribeck_velocity = Some(MmPerS(1.0));
    sc.criteria.max_end_slip = Mm(0.1);
    let v = RunView::new(&run_file(&sc)).unwrap();
    assert_eq!(v.model.kind, Model::Kinetic);
    let mu1 = format!("{}", (2.07f64 * 0.8 * 1e3).round() / 1e3);
    assert_eq!(row(&v.model, "μ1 kinetic, pad–fabric"), mu1);
    assert_eq!(row(&v.model, "v_s Stribeck velocity"), "1 mm/s");
    assert_eq!(row(&v.model, "max end slip after release (stands)"), "0.1 mm");
    assert!(v.model.summary.contains("kinetic friction below static"), "{}", v.model.summary);
    // Bending hysteresis from 2HB/B: 2HB = 1.5 /cm × K′; a fabric's measured 2HB wins.
    sc.bending.hysteresis_ratio = Some(PerCm(1.5));
    let v = RunView::new(&run_file(&sc)).unwrap();
    assert_eq!(v.model.kind, Model::Hysteretic);
    let two_hb = 1.5 * sc.fabric.fabric.bending_rigidity.0;
    assert_eq!(row(&v.model, "2HB bending hysteresis"), format!("{two_hb} gf·cm/cm"));
    assert_eq!(row(&v.model, "2HB/B"), "1.5 1/cm");
    assert_eq!(row(&v.model, "κ_y yield curvature"), "0.2 1/cm");
    let mut measured = sc.clone();
    measured.fabric.fabric.bending_hysteresis = Some(GfCmPerCm(0.02));
    let m = wipinch_viz::ModelView::of_trial(&measured, &SimParams::default());
    assert_eq!(row(&m, "2HB bending hysteresis"), "0.02 gf·cm/cm");
    // A Stribeck law with kinetic = static coefficients changes nothing: still elastic.
    let mut sharp = coarse();
    sharp.friction.stribeck_velocity = Some(MmPerS(1.0));
    assert_eq!(Model::of(&sharp), Model::Ideal);
}

/// The `(x, y)` of every `<text>` of an SVG whose content is `label`.
fn text_positions(svg: &str, label: &str) -> Vec<(f64, f64)> {
    let attr = |tag: &str, name: &str| -> f64 {
        let start = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        tag[start..start + tag[start..].find('"').unwrap()].parse().unwrap()
    };
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let (tag, rest) = t.split_once('>')?;
            (rest.split("</text>").next()?.trim() == label)
                .then(|| (attr(tag, "x"), attr(tag, "y")))
        })
        .collect()
}

#[test]
fn the_sweep_figures_mark_labels_stack_where_their_marks_are_close() {
    use wipinch_mech::units::Cm;
    use wipinch_sim::sweep::table;
    let (spec, records) = small_sweep(&[Cm(3.0), Cm(4.0)], &[Cm(10.0), Cm(20.0)]);
    let mut v = wipinch_viz::SweepView::new(&spec, &table(&spec, &records)).unwrap();
    // The sweep's panel: its grid and its fabric.
    assert_eq!(row(&v.model, "L_e strip lengths"), "10, 20 cm");
    assert_eq!(row(&v.model, "trials per cell"), "1");
    assert!(v.model.groups.iter().any(|g| g.title == "fabric: handkerchief"));
    // Row 1: the 50 % length on Eq. 15's; row 2: far from it.
    let eq15 = v.rows[0].eq15_strip_length_cm;
    v.rows[0].threshold_strip_length_cm = Some(eq15);
    v.rows[1].threshold_strip_length_cm = Some(19.0);
    let svg = wipinch_viz::plot::sweep_svg(&v).unwrap();
    let (eq, half) = (text_positions(&svg, "Eq. 15"), text_positions(&svg, "50 %"));
    assert_eq!((eq.len(), half.len()), (2, 2), "one label of each per panel");
    // Coincident marks: the labels start at the same x, one row (14 px) apart.
    assert_eq!(eq[0].0, half[0].0);
    assert_eq!((eq[0].1 - half[0].1).abs(), 14.0, "{eq:?} {half:?}");
    // Far apart: side by side in one row, ordered as their lines.
    assert_eq!(eq[1].1, half[1].1, "{eq:?} {half:?}");
    assert!(half[1].0 > eq[1].0 + 50.0, "{eq:?} {half:?}");
}

#[test]
fn the_run_figures_stage_names_stack_where_a_stage_is_too_short_for_its_name() {
    // A 1 mm opening lasts 0.1 s: "release" would start a few pixels right of "open".
    let mut sc = coarse();
    sc.motion.open_distance = Mm(1.0);
    let v = RunView::new(&run_file(&sc)).unwrap();
    let svg = wipinch_viz::plot::run_svg(&v).unwrap();
    let (open, release) = (text_positions(&svg, "open"), text_positions(&svg, "release"));
    let (press, wipe) = (text_positions(&svg, "press"), text_positions(&svg, "wipe"));
    assert_eq!((open.len(), release.len()), (4, 4), "one name per stage and panel");
    for k in 0..4 {
        assert_eq!(release[k].1 - open[k].1, 12.0, "{open:?} {release:?}");
        // The long stages keep the top row.
        assert_eq!((press[k].1, wipe[k].1), (open[k].1, open[k].1));
    }
}

/// A one-trial-per-cell sweep of the handkerchief at 4 mm over these gaps and strip lengths,
/// without scatter, and its records.
fn small_sweep(
    gaps: &[wipinch_mech::units::Cm],
    lengths: &[wipinch_mech::units::Cm],
) -> (wipinch_sim::sweep::SweepSpec, Vec<wipinch_sim::sweep::TrialRecord>) {
    use wipinch_sim::sweep::{SweepSpec, Uncertainty};
    let mut base = Scenario::default();
    base.strip.segment_length = Mm(4.0);
    let spec = SweepSpec {
        fabrics: vec![base.fabric.clone()],
        base,
        params: SimParams::default(),
        pinch_lengths: vec![wipinch_mech::units::Cm(6.0)],
        finger_gaps: gaps.to_vec(),
        strip_lengths: lengths.to_vec(),
        trials: 1,
        seed: 1,
        uncertainty: Uncertainty::none(),
    };
    let records = (0..spec.total_trials()).map(|i| spec.run_trial(i)).collect();
    (spec, records)
}

/// The plan's view lists, stage by stage, the force limits the plan sets (issue 39).
#[test]
fn plan_view_lists_each_stages_force_limits() {
    let req = wipinch_plan::PlanRequest {
        fabric: wipinch_mech::Catalogue::embedded().get("handkerchief").unwrap().clone(),
        hand: wipinch_hand::HandModel::embedded(),
        start_state: None,
        pose: wipinch_plan::PinchPose { edge_m: [0.25, 0.0, 0.0], yaw_rad: 0.0 },
        available_length: wipinch_mech::units::Cm(20.0),
        pinch_length: None,
        finger_gap: None,
        press_force: None,
        hold_force: None,
        force: false,
        params: wipinch_plan::PlanParams { sim_trials: 0, ..Default::default() },
    };
    let plan = wipinch_plan::plan(&req, 1).unwrap();
    let v = wipinch_viz::PlanView::new(&plan, None);
    for (stage, view) in plan.stages.iter().zip(&v.stages) {
        let limits: Vec<_> = plan.force_limits.iter().filter(|f| f.stage == stage.stage).collect();
        assert_eq!(view.force_limits.len(), limits.len(), "{}", view.phase);
        for (text, f) in view.force_limits.iter().zip(limits) {
            let n = format!("{:.3} N", f.control.max_effort_n());
            assert!(text.contains(&f.joint) && text.contains(&n), "{text}");
        }
    }
    let wipe = v.stages.iter().find(|s| s.phase == "(c) wipe").unwrap();
    assert!(wipe.force_limits.iter().any(|t| t.contains("wipe-drive: limit")), "{wipe:?}");
}
