//! `wipinch detect`: ranked pinch candidates at the fabric edge in one depth frame.

use crate::bad_input;
use crate::cli::DetectArgs;
use anyhow::Result;
use serde_json::json;
use std::io::Write;
use std::path::Path;
use wipinch_percept::{
    Camera, DepthImage, DetectParams, Detection, Frame, GreyImage, Mask, detect, overlay, ply,
};

fn read(flag: &str, path: &Path) -> Result<Vec<u8>> {
    super::read_bounded(flag, path, super::MAX_DATA_BYTES)
}

/// Reads the files named by the flags into a frame.
fn frame(args: &DetectArgs) -> Result<Frame> {
    let shown = |p: &Path| p.display().to_string();
    let text = super::read_text("--camera", &args.camera, super::MAX_CONFIG_BYTES)?;
    let camera = Camera::from_toml(&text)
        .map_err(|e| bad_input(format!("--camera {}: {e}", shown(&args.camera))))?;
    let bytes = read("DEPTH", &args.depth)?;
    let is_ply = args.depth.extension().is_some_and(|e| e.eq_ignore_ascii_case("ply"));
    let depth = if is_ply {
        let pts =
            ply::read_ply(&bytes).map_err(|e| bad_input(format!("{}: {e}", shown(&args.depth))))?;
        ply::depth_from_points(&pts, &camera)
    } else {
        DepthImage::from_png(&bytes)
            .map_err(|e| bad_input(format!("{}: {e}", shown(&args.depth))))?
    };
    let mask = match &args.mask {
        Some(p) => Some(
            Mask::from_png(&read("--mask", p)?)
                .map_err(|e| bad_input(format!("--mask {}: {e}", shown(p))))?,
        ),
        None => None,
    };
    let image = match &args.image {
        Some(p) => Some(
            GreyImage::from_png("image PNG", &read("--image", p)?)
                .map_err(|e| bad_input(format!("--image {}: {e}", shown(p))))?,
        ),
        None => None,
    };
    // Name the files whose sizes or contents disagree.
    let mut files = vec![format!("{} (depth)", shown(&args.depth))];
    files.push(format!("--camera {}", shown(&args.camera)));
    for (flag, path) in [("--mask", &args.mask), ("--image", &args.image)] {
        if let Some(p) = path {
            files.push(format!("{flag} {}", shown(p)));
        }
    }
    Frame::new(camera, depth, mask, image)
        .map_err(|e| bad_input(format!("{}: {e}", files.join(", "))))
}

pub(crate) fn run(args: &DetectArgs) -> Result<()> {
    let inputs = [
        Some(args.depth.as_path()),
        Some(args.camera.as_path()),
        args.mask.as_deref(),
        args.image.as_deref(),
    ];
    super::OutputPlan::new(inputs)
        .file("--overlay", args.overlay.as_deref())
        .file("--view", args.view.as_deref())
        .check()?;
    let frame = frame(args)?;
    let specimen = super::specimen(&args.fabric)?;
    let params = DetectParams {
        specimen: specimen.clone(),
        pinch_length: args.pinch_length,
        finger_width_m: args.finger_width.m(),
        edge_margin_m: args.edge_margin.m(),
        mu2_safety: args.mu2_safety,
        ..DetectParams::default()
    };
    // Every library error here comes from the inputs (images, camera, parameters).
    let det = detect(&frame, &params).map_err(|e| match e {
        wipinch_percept::Error::PoseAgainstTable { .. }
        | wipinch_percept::Error::CameraBelowTable { .. } => {
            bad_input(format!("--camera {}: {e}", args.camera.display()))
        }
        e => bad_input(e.to_string()),
    })?;
    if let Some(path) = &args.overlay {
        let rgb = overlay::render(&frame, &det, args.max_candidates);
        let png = wipinch_percept::depth::rgb_to_png(frame.depth.width, frame.depth.height, &rgb)?;
        super::write_atomically("--overlay", path, &png)?;
    }
    if let Some(path) = &args.view {
        let v = wipinch_viz::DetectionView::new(
            &frame,
            &det,
            args.max_candidates,
            args.finger_width.m(),
        )
        .map_err(|e| bad_input(format!("--view: {e}")))?;
        super::view::write_report("--view", path, &[wipinch_viz::View::Detection(Box::new(v))])?;
    }
    if args.json {
        super::print_json(&to_json(&specimen.fabric.name, &params, &det, args.max_candidates))
    } else {
        print_table(&specimen.fabric.name, &params, &det, args.max_candidates)
    }
}

/// The `--json` output: the detection with its best `max` candidates.
pub(crate) fn to_json(
    name: &str,
    p: &DetectParams,
    det: &Detection,
    max: usize,
) -> serde_json::Value {
    let mut v = serde_json::to_value(det).expect("detection serialises");
    v["candidates"] = json!(det.candidates.iter().take(max).collect::<Vec<_>>());
    v["candidates_total"] = json!(det.candidates.len());
    v["fabric"] = json!(name);
    v["pinch_length_m"] = json!(p.pinch_length.m());
    v["required_length_m"] = json!(p.required_length_m());
    v
}

fn print_table(name: &str, p: &DetectParams, det: &Detection, max: usize) -> Result<()> {
    let mut o = std::io::stdout().lock();
    let pl = &det.plane_camera;
    writeln!(
        o,
        "table: camera {:.1} mm above, normal (camera) [{:.4}, {:.4}, {:.4}], depth noise σ {:.2} mm, {:.0} % of pixels",
        pl.plane.offset_m * 1e3,
        pl.plane.normal[0],
        pl.plane.normal[1],
        pl.plane.normal[2],
        pl.sigma_m * 1e3,
        pl.inlier_fraction * 100.0
    )?;
    writeln!(
        o,
        "fabric {name}: L = {:.0} mm, required strip {:.1} mm (Eq. 15 at μ2·(1 − {}) + {:.0} mm), seen {:.2} mm above the table",
        p.pinch_length.mm(),
        p.required_length_m() * 1e3,
        p.mu2_safety,
        p.length_margin_m * 1e3,
        det.fabric_height_m * 1e3
    )?;
    let r = det.rejected;
    writeln!(
        o,
        "{} feasible candidates (frame: {}); left out: {} too short, {} fingertip off fabric, {} at image border, {} occluded, {} corner, {} rough",
        det.candidates.len(),
        det.frame.name(),
        r.too_short,
        r.fingertip,
        r.image_border,
        r.occluded,
        r.corner,
        r.rough
    )?;
    if let Some(reason) = &det.reason {
        writeln!(o, "{reason}")?;
    }
    if det.candidates.is_empty() {
        return Ok(());
    }
    writeln!(o)?;
    writeln!(o, "rank  x_mm     y_mm     yaw_deg  avail_mm  margin_mm  score  pixel")?;
    for (k, c) in det.candidates.iter().take(max).enumerate() {
        writeln!(
            o,
            "{:<5} {:<8.1} {:<8.1} {:<8.1} {:<9.1} {:<10.1} {:<6.3} [{:.0}, {:.0}]",
            k + 1,
            c.point_m[0] * 1e3,
            c.point_m[1] * 1e3,
            c.yaw_rad.to_degrees(),
            c.available_length_m * 1e3,
            c.margin_m * 1e3,
            c.score,
            c.pixel[0],
            c.pixel[1]
        )?;
    }
    Ok(())
}
