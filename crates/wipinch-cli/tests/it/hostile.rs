//! Hostile input across every subcommand, as a table: each row an invocation, the exit code it
//! must give and a fragment its one-line message must hold (the flag, field or file at fault).
//! Every row runs under an address-space limit and a time limit (`prlimit`, `timeout`), so an
//! allocation sized from an untrusted header, an unbounded read or a hang fails its row.

use std::path::Path;
use std::process::Command;

/// Address space each invocation may map: a blow-up past it fails the row (the default trial
/// needs well under 100 MB).
const ADDRESS_SPACE_BYTES: u64 = 2 << 30;
/// Wall time each invocation may take \[s\] (the slowest row, a refused work bound, takes
/// milliseconds; an unoptimised build runs the few real runs in about a second).
const TIME_LIMIT_S: u32 = 60;

/// The files the rows read, written into `d`.
fn fixtures(d: &Path) {
    let w = |name: &str, bytes: &[u8]| std::fs::write(d.join(name), bytes).unwrap();
    let scene = d.join("scene");
    crate::wipinch().args(["scene", "--out"]).arg(&scene).assert().success();
    let cam = std::fs::read_to_string(scene.join("camera.toml")).unwrap();
    let run = d.join("run.json");
    crate::wipinch()
        .args(["simulate", "--strip-length", "10cm", "--out"])
        .arg(&run)
        .assert()
        .success();
    let run = std::fs::read(&run).unwrap();
    w("run_truncated.json", &run[..run.len() / 2]);
    let run = String::from_utf8(run).unwrap();
    let at = run.find("\"mass_g\":").unwrap() + "\"mass_g\":".len();
    let end = at + run[at..].find(',').unwrap();
    w("run_mass.json", format!("{}1e300{}", &run[..at], &run[end..]).as_bytes());
    let sweep = d.join("sweep_ok.jsonl");
    let one = ["sweep", "--strip-length", "10cm", "--trials", "1", "--out"];
    crate::wipinch().args(one).arg(&sweep).assert().success();
    let sweep = std::fs::read_to_string(&sweep).unwrap();
    let (header, rest) = sweep.split_once('\n').unwrap();
    let at = header.find("\"mass_g\":").unwrap() + "\"mass_g\":".len();
    let end = at + header[at..].find(',').unwrap();
    w("sweep_mass.jsonl", format!("{}1e300{}\n{rest}", &header[..at], &header[end..]).as_bytes());
    w("dup.toml", b"[[fabric]]\nname = \"a\"\nname = \"b\"\n");
    w("fabric_unknown_key.toml", b"[[fabric]]\nname = \"x\"\ncolour = 3\n");
    w("scenario_unknown.toml", b"[strip]\nlength_cm = 20\nwidth_cm = 3\n");
    w("scenario_mu1.toml", b"[fabric]\nname = \"h\"\nsource = \"t\"\nareal_weight_g_per_cm2 = 0.01\nbending_rigidity_gf_cm2_per_cm = 0.043\nwidth_cm = 3\nmu2_floor = 1.07\nmu1_pad = 1e300\n");
    w("scenario_text.toml", b"this is not toml = = =\n");
    w("empty.csv", b"");
    w("header_only.csv", b"t_s,tip1_x_cm,tip1_z_cm\n");
    w("huge.csv", b"t_s,tip1_x_cm,tip1_y_cm,obj1_x_cm,obj1_y_cm\n0,1e300,0,1,0\n1,-1e300,0,2,0\n");
    w("garbage.json", b"{\"format\": \"nothing-we-know\", \"x\": [1, 2");
    w("det.json", b"{\"candidates\": [], \"plane_camera\": {}}");
    w("det_world.json", b"{\"frame\": \"world\", \"candidates\": [{\"point_m\": [0.3, 0, 0], \"yaw_rad\": 0, \"available_length_m\": 0.2}]}");
    w("hand_unknown.toml", b"[pad]\ncolour = 3\n");
    w("plan_slow.toml", b"press_speed_mm_s = 0.001\n");
    w("plan_speed.toml", b"wipe_speed_mm_s = 1e300\n");
    w("plan_force.toml", b"pinch_force_n = 1e-300\n");
    w("plan_fine.toml", b"sample_interval_s = 0.001\nsettle_s = 200\n");
    w("hand_stroke.toml", b"[gripper_i.vertical]\nupper_mm = -5\n");
    // A 16-bit grey PNG whose header claims 100000 × 100000 pixels, with no data.
    let mut bomb = Vec::new();
    {
        let mut e = png::Encoder::new(&mut bomb, 100_000, 100_000);
        e.set_color(png::ColorType::Grayscale);
        e.set_depth(png::BitDepth::Sixteen);
        let _ = e.write_header().map(|mut h| h.write_image_data(&[]));
    }
    w("bomb.png", &bomb);
    w("huge.ply", b"ply\nformat ascii 1.0\nelement vertex 4611686018427387904\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n");
    w("cam_wide.toml", cam.replace("width_px = 640", "width_px = 641").as_bytes());
    w("cam_zero_f.toml", cam.replace("fx_px = ", "fx_px = 0.0 #").as_bytes());
    assert!(cam.contains("rpy_deg = [180.0, 0.0, 0.0]"), "{cam}");
    w(
        "cam_up.toml",
        cam.replace("rpy_deg = [180.0, 0.0, 0.0]", "rpy_deg = [0.0, 0.0, 0.0]").as_bytes(),
    );
    w("scene_big.toml", b"width_px = 8192\nheight_px = 4096\n");
    w("scene_blobs.toml", b"missing_blobs = 1000000000000\n");
    w("scene_holes.toml", many_holes(10_000).as_bytes());
    w(
        "scene_work.toml",
        format!("width_px = 4096\nheight_px = 4096\n{}", many_holes(100)).as_bytes(),
    );
    w("sweep_garbage.jsonl", b"{\"format\":\"wipinch-sweep\",\"version\":1}\n");
    w("run_wrong_version.json", b"{\"format\":\"wipinch-run\",\"version\":99}");
    for (name, section, key, value) in [
        ("sc_mass", "fingers", "mass_g", "1e300"),
        ("sc_mass_subnormal", "fingers", "mass_g", "1e-310"),
        ("sc_press", "fingers", "press_force_gf", "1e300"),
        ("sc_hold", "fingers", "hold_force_gf", "-1"),
        ("sc_wipe_speed", "motion", "wipe_speed_cm_s", "1e300"),
        ("sc_press_speed", "motion", "press_speed_cm_s", "1e-300"),
        ("sc_approach", "motion", "approach_height_mm", "1e300"),
        ("sc_strip", "strip", "length_cm", "2e6"),
        ("sc_offset", "strip", "offset_cm", "1e300"),
        ("sc_slip", "criteria", "max_end_slip_mm", "1e300"),
    ] {
        w(&format!("{name}.toml"), format!("[{section}]\n{key} = {value}\n").as_bytes());
    }
    let two = "t_s,tip1_x_cm,tip1_y_cm,obj1_x_cm,obj1_y_cm,tip2_x_cm,tip2_y_cm,obj2_x_cm,obj2_y_cm";
    w("rec_1e308.csv", format!("{two}\n0,0,0,0,0,6,0,6,0\n1,1e308,0,1e308,0,6,0,6,0\n").as_bytes());
    w("rec_time.csv", format!("{two}\n0,0,0,0,0,6,0,6,0\n1e-300,3,0,3,0,6,0,6,0\n").as_bytes());
    // 700 extra points over 100 samples: 245 000 pairs of object points, 2.5e7 channel-samples.
    let header: String = (0..700).map(|k| format!(",pt{k}_x_cm,pt{k}_y_cm")).collect();
    let row = |t: usize| format!("{t},0,0,0,0,6,0,6,0{}\n", ",1,0".repeat(700));
    let rows: String = (0..100).map(row).collect();
    w("rec_points.csv", format!("{two}{header}\n{rows}").as_bytes());
    w(
        "tracks_esc.json",
        br#"{"format": "wipinch-tracks", "version": 1, "length_unit": "cm", "t_s": [0, 1],
            "fingers": [{"name": "\u001b[2Ji", "tip": [[0, 0], [1, 0]], "object": [[0, 0], [1, 0]]},
                        {"name": "j", "tip": [[6, 0], [6, 0]], "object": [[6, 0], [6, 0]]}]}"#,
    );
    let fabric = |name: &str| {
        format!(
            "[[fabric]]\nname = \"{name}\"\nsource = \"t\"\nareal_weight_g_per_cm2 = 0.01\n\
             bending_rigidity_gf_cm2_per_cm = 0.043\nwidth_cm = 3\nmu2_floor = 1.07\nmu1_pad = 2.07\n"
        )
    };
    w("fabric_esc.toml", fabric("\\u001B[2Jred").as_bytes());
    w("fabric_bidi.toml", fabric("\\u202Eder").as_bytes());
    let below: Vec<String> = cam
        .lines()
        .map(|l| {
            if l.starts_with("position_m") {
                "position_m = [0.0, 0.0, -0.8]".into()
            } else {
                l.into()
            }
        })
        .collect();
    assert!(cam.lines().any(|l| l.starts_with("position_m")), "{cam}");
    w("cam_below.toml", below.join("\n").as_bytes());
    std::fs::create_dir(d.join("folder")).unwrap();
    let fifo = Command::new("mkfifo").arg(d.join("fifo")).status().expect("mkfifo runs");
    assert!(fifo.success());
}

/// A scene TOML with `n` small holes.
fn many_holes(n: usize) -> String {
    let hole =
        |k: usize| format!("{{ centre_m = [{:.4}, 0.0], radius_m = 0.001 }}", k as f64 * 1e-4);
    format!("holes = [{}]\n", (0..n).map(hole).collect::<Vec<_>>().join(", "))
}

/// The rows: arguments (`{d}` is the fixtures' folder, `{s}` the scene's), exit code, fragment.
const ROWS: &[(&str, i32, &str)] = &[
    // analyze: quantities, units, ranges, fabrics
    ("analyze --pinch-length 6", 2, "--pinch-length"),
    ("analyze --pinch-length 1e-310cm", 2, "--pinch-length"),
    ("analyze --pinch-length 1e300m", 2, "--pinch-length"),
    ("analyze --pinch-length 6parsecs", 2, "--pinch-length"),
    ("analyze --pinch-length nancm", 2, "--pinch-length"),
    ("analyze --strip-length 6_c_m", 2, "--strip-length"),
    ("analyze --mu2 -1", 2, "--mu2"),
    ("analyze --mu2 1e-300", 2, "--mu2"),
    ("analyze --mu2 inf", 2, "--mu2"),
    ("analyze --mu1 0", 2, "--mu1"),
    ("analyze --areal-weight 5g/cm2", 2, "--areal-weight"),
    ("analyze --bending-rigidity 0gf*cm2/cm", 2, "--bending-rigidity"),
    ("analyze --width -2cm", 2, "--width"),
    ("analyze --finger-mass 2t", 2, "--finger-mass"),
    ("analyze --press-force -1gf", 2, "--press-force"),
    ("analyze --press-force 0gf", 0, ""),
    ("analyze --fabric cotton", 2, "cotton-a"),
    ("analyze --fabric handkerchief --fabric-file {d}/dup.toml", 2, "--fabric"),
    ("analyze --fabric-file {d}/missing.toml", 2, "missing.toml"),
    ("analyze --fabric-file /dev/zero", 2, "/dev/zero"),
    ("analyze --fabric-file {d}/dup.toml", 2, "name"),
    ("analyze --fabric-file {d}/fabric_unknown_key.toml", 2, "colour"),
    ("analyze --bogus", 2, "--bogus"),
    // simulate: scenario fields, files, work bound, outputs
    ("simulate --finger-travel 5.5cm", 2, "travel_cm"),
    ("simulate --finger-gap 7cm", 2, "--finger-gap"),
    ("simulate --finger-gap 0.5mm", 2, "--finger-gap"),
    ("simulate --strip-length 100cm --segment-length 0.05mm", 2, "work"),
    ("simulate --segment-length 0mm", 2, "--segment-length"),
    ("simulate --strip-length 2cm", 2, "length"),
    ("simulate --mu2 0", 2, "--mu2"),
    ("simulate {d}/scenario_unknown.toml", 2, "width_cm"),
    ("simulate {d}/scenario_mu1.toml", 2, "mu1"),
    ("simulate {d}/scenario_text.toml", 2, "scenario_text.toml"),
    ("simulate {d}/missing.toml", 2, "missing.toml"),
    ("simulate --out {d}/no/such/run.json", 2, "does not exist"),
    ("simulate {d}/scenario_unknown.toml --out {d}/scenario_unknown.toml", 2, "width_cm"),
    ("simulate --view {d}/no/such/r.html", 2, "--view"),
    // classify: recordings
    ("classify {d}/missing.csv", 2, "missing.csv"),
    ("classify {d}/empty.csv", 2, "empty.csv"),
    ("classify {d}/header_only.csv", 2, "header_only.csv"),
    ("classify {d}/huge.csv", 2, "fingers[0].tip[0]"),
    ("classify {d}/garbage.json", 2, "garbage.json"),
    ("classify /dev/zero", 2, "/dev/zero"),
    ("classify --tolerance -1mm {d}/huge.csv", 2, "--tolerance"),
    // detect: images, point clouds, cameras, outputs
    ("detect {d}/missing.png --camera {s}/camera.toml", 2, "missing.png"),
    ("detect {d}/bomb.png --camera {s}/camera.toml", 2, "bomb.png"),
    ("detect {d}/huge.ply --camera {s}/camera.toml", 2, "huge.ply"),
    ("detect {s}/depth.png --camera {d}/cam_wide.toml", 2, "cam_wide.toml"),
    ("detect {s}/depth.png --camera {d}/cam_zero_f.toml", 2, "cam_zero_f.toml"),
    ("detect {s}/depth.png --camera {d}/cam_up.toml", 2, "cam_up.toml"),
    ("detect {s}/depth.png --camera {s}/camera.toml --mask {d}/bomb.png", 2, "--mask"),
    ("detect {s}/depth.png --camera {s}/camera.toml --mu2-safety 0.95", 2, "--mu2-safety"),
    ("detect {s}/depth.png --camera {s}/camera.toml --pinch-length 0cm", 2, "--pinch-length"),
    (
        "detect {s}/depth.png --camera {s}/camera.toml --overlay {s}/depth.png",
        2,
        "is also an input",
    ),
    ("detect {s}/depth.png --camera {s}/camera.toml --view {d}/no/such.html", 2, "--view"),
    ("detect {s}/depth.png --camera /dev/zero", 2, "--camera"),
    // scene: counts and numbers
    ("scene --out {d}/x1 --config {d}/scene_blobs.toml", 2, "missing_blobs"),
    ("scene --out {d}/x2 --config {d}/scene_holes.toml", 2, "holes"),
    ("scene --out {d}/x3 --cloth-rotation-deg nan", 2, "cloth_rotation_deg"),
    ("scene --out {d}/x5 --config {d}/scene_work.toml", 2, "scene work"),
    ("scene --out {d}/x4 --config {d}/missing.toml", 2, "missing.toml"),
    // sweep
    ("sweep --strip-length 30cm..10cm/2cm", 2, "--strip-length"),
    ("sweep --strip-length 10cm..30cm/0cm", 2, "--strip-length"),
    ("sweep --strip-length 10cm..1000cm/0.001cm", 2, "--strip-length"),
    ("sweep --strip-length 10cm --trials 0", 2, "--trials"),
    ("sweep --strip-length 10cm --trials 1000000000", 2, "--trials"),
    ("sweep --strip-length 10cm --shard 4/3", 2, "--shard"),
    ("sweep --strip-length 10cm --shard x", 2, "--shard"),
    ("sweep --strip-length 10cm --jobs 0", 2, "--jobs"),
    ("sweep --strip-length 10cm --fabric silk", 2, "--fabric"),
    ("sweep --strip-length 10cm --cv-mu2 -5%", 2, "--cv-mu2"),
    ("sweep --strip-length 10cm --plot {d}/fig.pdf", 2, "--plot"),
    ("sweep report {d}/missing.jsonl", 2, "missing.jsonl"),
    ("sweep report {d}/sweep_garbage.jsonl", 2, "sweep_garbage.jsonl"),
    ("sweep report {d}/garbage.json", 2, "garbage.json"),
    ("sweep report {d}/sweep_mass.jsonl", 2, "fingers.mass_g = 1e300"),
    ("view {d}/sweep_mass.jsonl -o {d}/refused.html", 2, "fingers.mass_g = 1e300"),
    // view
    ("view {d}/missing.json -o {d}/r.html", 2, "missing.json"),
    ("view {d}/garbage.json -o {d}/r.html", 2, "garbage.json"),
    ("view {d}/det.json -o {d}/r.html", 2, "--view"),
    ("view {d}/run_wrong_version.json -o {d}/r.html", 2, "version"),
    ("view {d}/garbage.json -o {d}/garbage.json", 2, "is also an input"),
    ("view /dev/zero -o {d}/r.html", 2, "/dev/zero"),
    // plan and urdf: poses, hands, detections, plan files
    ("plan --at 30cm,0cm --trials 0", 2, "--at"),
    ("plan --at 30,0cm,0deg --trials 0", 2, "--at"),
    ("plan --at 30cm,0cm,nandeg --trials 0", 2, "--at"),
    ("plan --available-length 0cm --trials 0", 2, "--available-length"),
    ("plan --pinch-length 3cm --finger-gap 4cm --trials 0", 2, "finger gap"),
    ("plan --trials 100000", 2, "--trials"),
    ("plan --hand {d}/hand_unknown.toml --trials 0", 2, "colour"),
    ("plan --hand {d}/hand_stroke.toml --trials 0", 2, "gripper_i.vertical.upper_mm"),
    ("plan --hand /dev/zero --trials 0", 2, "--hand"),
    ("plan --from-detect {d}/garbage.json --trials 0", 2, "garbage.json"),
    ("plan --from-detect {d}/det.json --trials 0", 2, "frame"),
    ("plan --from-detect {d}/det_world.json --rank 2 --trials 0", 2, "--rank 2"),
    ("plan --rank 2 --trials 0", 2, "--from-detect"),
    ("plan --at 1m,0m,0deg --trials 0", 1, "reach"),
    ("plan --mu1 0.5 --trials 0", 1, "friction-ratio"),
    ("plan --trials 0 --csv {d}/no/such.csv", 2, "does not exist"),
    ("plan --trials 0 --params {d}/plan_slow.toml", 2, "duration"),
    ("plan --trials 0 --params {d}/plan_fine.toml", 2, "sample_interval_s"),
    ("plan --trials 0 --params {d}/plan_speed.toml", 2, "wipe_speed_mm_s = 1e300"),
    ("plan --trials 0 --params {d}/plan_force.toml", 2, "pinch_force_n"),
    (
        "plan --trials 0 --hand {d}/hand_unknown.toml --out {d}/hand_unknown.toml",
        2,
        "is also an input",
    ),
    ("urdf --hand {d}/hand_unknown.toml", 2, "colour"),
    ("simulate --plan {d}/garbage.json", 2, "garbage.json"),
    ("simulate --plan {d}/det.json", 2, "--plan"),
    ("simulate --plan {d}/det.json --strip-length 10cm", 2, "--strip-length"),
    // experiments
    ("experiments --stribeck-velocity -1mm/s", 2, "--stribeck-velocity"),
    ("experiments --stribeck-velocity 1mm", 2, "--stribeck-velocity"),
    ("experiments --model ideal --stribeck-velocity 1mm/s", 2, "--stribeck-velocity"),
    ("experiments --open-distance -1mm", 2, "--open-distance"),
    ("experiments --hysteresis 20/cm", 2, "--hysteresis"),
    ("experiments --variation 1.5", 2, "--variation"),
    ("experiments --pad-adhesion 5", 2, "--pad-adhesion"),
    ("experiments --pad-adhesion -1Pa", 2, "--pad-adhesion"),
    ("experiments --pad-adhesion 2MPa", 2, "--pad-adhesion"),
    ("experiments --variation nan", 2, "--variation"),
    ("experiments --hysteresis 1/cm --calibrate", 2, "--hysteresis"),
    ("experiments --open-distance 7cm", 2, "--open-distance"),
    // scenario fields: the range of their flag's quantity
    ("simulate {d}/sc_mass.toml", 2, "fingers.mass_g = 1e300"),
    ("simulate {d}/sc_mass_subnormal.toml", 2, "fingers.mass_g"),
    ("simulate {d}/sc_press.toml", 2, "fingers.press_force_gf"),
    ("simulate {d}/sc_hold.toml", 2, "fingers.hold_force_gf"),
    ("simulate {d}/sc_wipe_speed.toml", 2, "motion.wipe_speed_cm_s"),
    ("simulate {d}/sc_press_speed.toml", 2, "motion.press_speed_cm_s"),
    ("simulate {d}/sc_approach.toml", 2, "motion.approach_height_mm"),
    ("simulate {d}/sc_strip.toml", 2, "strip.length_cm"),
    ("simulate {d}/sc_offset.toml", 2, "strip.offset_cm"),
    ("simulate {d}/sc_slip.toml", 2, "criteria.max_end_slip_mm"),
    ("sweep --strip-length 10cm {d}/sc_mass.toml", 2, "fingers.mass_g"),
    // accepted nonsense: a camera under the table, coordinates and time scales out of range,
    // work that grows with the square of the points
    ("detect {s}/depth.png --camera {d}/cam_below.toml", 2, "not above the world's table"),
    ("classify {d}/rec_1e308.csv", 2, "within"),
    ("plan --pinch-length 1cm --trials 0", 2, "pinch length L = 1 cm"),
    ("view {d}/run_truncated.json -o {d}/refused.html", 2, "run_truncated.json"),
    ("classify {d}/run_truncated.json", 2, "run_truncated.json"),
    ("classify {d}/run_mass.json", 2, "fingers.mass_g = 1e300"),
    ("view {d}/run_mass.json -o {d}/refused.html", 2, "fingers.mass_g = 1e300"),
    ("scene --out {d}/refused-scene --config {d}/scene_big.toml --ply", 2, "width_px"),
    ("classify {d}/rec_time.csv", 2, "t_s[1]"),
    ("classify {d}/rec_points.csv", 2, "channel-samples"),
    // control characters: refused in names, escaped where echoed
    ("classify {d}/tracks_esc.json", 2, "fingers[0].name"),
    ("analyze --fabric-file {d}/fabric_esc.toml", 2, "printable"),
    ("analyze --fabric-file {d}/fabric_bidi.toml", 2, "printable"),
    ("analyze --fabric \u{1b}[2J\u{202e}red", 2, "\\u{1b}[2J\\u{202e}red"),
    ("analyze --pinch-length 6\u{1b}[2Jcm", 2, "--pinch-length"),
    ("classify {d}/\u{1b}[2J.csv", 2, "printable"),
    ("plan --trials 0 --out {d}/refused\r.json", 2, "printable"),
    // outputs: colliding with each other, folders for files and files for folders, pipes as
    // inputs (a row's output is named `refused*`: none may exist after the table)
    ("simulate --out {d}/refused.json --view {d}/refused.json", 2, "--view"),
    ("simulate --out {d}/folder", 2, "folder: is a folder"),
    ("simulate --out {d}/refused1.json --view {d}/folder", 2, "--view"),
    ("sweep --strip-length 10cm --out {d}/refused.jsonl --view {d}/refused.jsonl", 2, "--view"),
    ("sweep --strip-length 10cm --plot {d}/refused.svg --view {d}/refused.svg", 2, "--view"),
    ("sweep --strip-length 10cm --out {d}/folder", 2, "is a folder"),
    ("sweep --strip-length 10cm --jobs 10000", 2, "--jobs"),
    // 1024 threads' stacks overran the address-space limit and aborted in std.
    ("sweep --strip-length 10cm --trials 2 --jobs 1024", 0, ""),
    (
        "detect {s}/depth.png --camera {s}/camera.toml --overlay {d}/refused.png --view {d}/refused.png",
        2,
        "--view",
    ),
    ("plan --trials 0 --out {d}/refused.json --view {d}/refused.json", 2, "--view"),
    ("plan --trials 0 --out {d}/refused.json --csv {d}/refused.json", 2, "--csv"),
    ("plan --trials 0 --csv {d}/folder", 2, "--csv"),
    ("urdf --out {d}/folder", 2, "--out"),
    ("scene --out {d}/dup.toml", 2, "not a folder"),
    ("demo --out-dir {d}/dup.toml", 2, "--out-dir"),
    ("view {d}/garbage.json -o {d}/refused.html --svg {d}/dup.toml", 2, "--svg"),
    ("view {d}/garbage.json -o {d}/folder", 2, "is a folder"),
    ("classify {d}/fifo", 2, "named pipe"),
    ("simulate --out {d}/fifo", 2, "--out"),
    ("plan --trials 0 --out {d}/fifo", 2, "no process reads"),
    ("analyze --fabric-file {d}/fifo", 2, "named pipe"),
    ("simulate {d}/fifo", 2, "named pipe"),
    ("classify {d}/folder", 2, "folder"),
    // measure: readings out of range, inputs and outputs that are not what they must be
    ("measure cantilever --overhang 4.2cm --angle 95deg --areal-weight 10g/m2", 2, "--angle"),
    ("measure cantilever --overhang 0cm --areal-weight 10g/m2", 2, "--overhang"),
    ("measure cantilever --overhang 4.2cm --areal-weight nan", 2, "--areal-weight"),
    ("measure cantilever --overhang 4.2cm --areal-weight 0.01g/cm2 --into {d}/folder", 2, "--into"),
    ("measure incline --slide-angle 95deg", 2, "--slide-angle"),
    ("measure weigh --mass -3g --area 10cm*10cm", 2, "--mass"),
    ("measure photo /dev/zero --scale 80px/cm --edge 10,10", 2, "/dev/zero"),
    ("measure photo {d}/fifo --scale 80px/cm --edge 10,10", 2, "named pipe"),
    // the command line itself
    ("fabrics --bogus", 2, "--bogus"),
    ("pinch", 2, "pinch"),
];

#[test]
fn hostile_invocations_fail_cleanly_under_memory_and_time_limits() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    fixtures(d);
    let bin = assert_cmd::cargo::cargo_bin("wipinch");
    let (ds, ss) = (d.to_str().unwrap(), d.join("scene").to_str().unwrap().to_owned());
    let mut failures = Vec::new();
    for &(row, code, fragment) in ROWS {
        let args: Vec<String> =
            row.split(' ').map(|a| a.replace("{d}", ds).replace("{s}", &ss)).collect();
        let start = std::time::Instant::now();
        let out = Command::new("timeout")
            .arg(format!("{TIME_LIMIT_S}s"))
            .arg("prlimit")
            .arg(format!("--as={ADDRESS_SPACE_BYTES}"))
            .arg("--")
            .arg(&bin)
            .args(&args)
            .current_dir(d)
            .output()
            .expect("timeout and prlimit run");
        let stderr = String::from_utf8_lossy(&out.stderr);
        let got = out.status.code();
        let line = stderr.lines().next().unwrap_or_default();
        // One line, and no value printed as hundreds of digits (1e300 in full).
        let digits = line.split(|c: char| !c.is_ascii_digit()).map(str::len).max().unwrap_or(0);
        let one_line = stderr.lines().count() == 1 && digits < 40;
        // Nothing a terminal would act on: control characters and bidi overrides are escaped.
        let raw = stderr.chars().any(|c| {
            (c.is_control() && c != '\n')
                || matches!(c, '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
        });
        let ok = !raw
            && got == Some(code)
            && (code == 0 || (one_line && line.contains(fragment)))
            && !stderr.contains("panicked");
        if start.elapsed().as_secs() > 5 {
            eprintln!("slow row ({:.0} s): wipinch {row}", start.elapsed().as_secs_f64());
        }
        if !ok {
            failures.push(format!("`wipinch {row}`: exit {got:?} (want {code}), stderr: {stderr}"));
        }
    }
    assert!(ROWS.len() >= 60, "the table holds {} rows", ROWS.len());
    // Nothing half-written or refused is left behind, and no lock.
    for e in std::fs::read_dir(d).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        if name.starts_with("refused") || name.ends_with(".part") || name.ends_with("-lock") {
            failures.push(format!("left behind: {name}"));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} rows failed:\n{}",
        failures.len(),
        ROWS.len(),
        failures.join("\n")
    );
}

/// Issue 40: two writers of one output corrupted it while one reported success. A writer holds
/// the output's lock from its check to its end: a second one is refused before any work, and
/// the output keeps what it held.
#[test]
fn a_second_writer_of_one_output_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c.json");
    std::fs::write(&out, b"what the first writer left").unwrap();
    // Held here as a running `wipinch` holds it (the lock file is documented in docs/cli.md).
    let lock = std::fs::File::create(dir.path().join(".c.json.wipinch-lock")).unwrap();
    lock.lock().unwrap();
    for args in [
        vec!["simulate", "--out"],
        vec!["plan", "--trials", "0", "--out"],
        vec!["sweep", "--strip-length", "10cm", "--trials", "1", "--out"],
    ] {
        let o = crate::wipinch().args(&args).arg(&out).output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains("another process is writing it"), "{stderr}");
    }
    assert_eq!(std::fs::read(&out).unwrap(), b"what the first writer left");
    drop(lock);
    // Released (as when that process ends), the next writer goes ahead and removes the lock.
    let o = crate::wipinch().args(["plan", "--trials", "0", "--out"]).arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let names: Vec<_> =
        std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, ["c.json"]);
}

/// Writers started together: each either writes the whole output or is refused (exit 2), the
/// output is one of theirs, whole, and no temporary file or lock is left.
#[test]
fn concurrent_writers_leave_one_whole_output() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.json");
    let bin = assert_cmd::cargo::cargo_bin("wipinch");
    let children: Vec<_> = (0..6)
        .map(|_| {
            Command::new(&bin)
                .args(["plan", "--trials", "0", "--out"])
                .arg(&out)
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    let mut written = 0;
    for c in children {
        let o = c.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        match o.status.code() {
            Some(0) => written += 1,
            Some(2) => assert!(stderr.contains("another process is writing it"), "{stderr}"),
            code => panic!("exit {code:?}: {stderr}"),
        }
    }
    assert!(written >= 1);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["format"], "wipinch-plan");
    let names: Vec<_> =
        std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, ["p.json"]);
}

/// Issue 40: `simulate --mu2 3` (above the pads' μ1 = 2.07) ran without a word. Where μ2 ≥ μ1,
/// Eq. 9 cannot hold: the run says that the wipe cannot work (and still runs, as a check).
#[test]
fn a_floor_gripping_harder_than_the_pads_is_said_to_defeat_the_wipe() {
    let warned = |mu2: &str| {
        let o = crate::wipinch()
            .args(["simulate", "--strip-length", "10cm", "--mu2", mu2, "--json"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
        stderr.contains("Eq. 9 cannot hold") && stderr.contains("μ2 = 3")
    };
    assert!(warned("3"));
    assert!(!warned("1.07"), "no warning where μ2 < μ1");
}

/// Issue 40: a symlinked output was replaced by a file, so `--out /dev/stdout` could not work.
/// An output that is a link is written to its target (the link stays); a pipe is written into.
#[test]
fn outputs_are_written_through_links_and_into_pipes() {
    let dir = tempfile::tempdir().unwrap();
    let (target, link) = (dir.path().join("target.json"), dir.path().join("link.json"));
    std::os::unix::fs::symlink(&target, &link).unwrap();
    std::fs::write(&target, b"old").unwrap();
    let o = crate::wipinch().args(["plan", "--trials", "0", "--out"]).arg(&link).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&target).unwrap()).unwrap();
    assert_eq!(v["format"], "wipinch-plan");
    let mut names: Vec<_> =
        std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    names.sort();
    assert_eq!(names, ["link.json", "target.json"]);
    // stdout is a pipe here.
    let o = crate::wipinch().args(["urdf", "--out", "/dev/stdout"]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("<robot name="));
}
