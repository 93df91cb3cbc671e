//! `wipinch scene`: write a synthetic depth frame, its mask, camera TOML and ground truth.

use crate::bad_input;
use crate::cli::{SceneArgs, SceneFeature};
use anyhow::{Context, Result};
use serde_json::json;
use std::io::Write;
use wipinch_percept::synth::{BoxObject, Fold, Hole, Scene};

/// Validates the flags into a scene.
fn scene(args: &SceneArgs) -> Result<Scene> {
    let mut s = super::toml_or_default("--config", args.config.as_deref(), Scene::from_toml)?;
    if let Some(v) = args.seed {
        s.seed = v;
    }
    if let Some(v) = args.cloth_rotation_deg {
        s.cloth_rotation_deg = v;
    }
    if let Some(v) = args.camera_height {
        s.camera_height_m = v.m();
    }
    if let Some(v) = args.camera_tilt_deg {
        s.camera_tilt_deg = v;
    }
    if let Some(v) = args.thickness {
        s.thickness_mm = v.mm();
        s.fold_height_mm = s.fold_height_mm.max(2.0 * s.thickness_mm);
    }
    for f in &args.with {
        match f {
            SceneFeature::Hole => s.holes.push(Hole { centre_m: [0.05, -0.06], radius_m: 0.03 }),
            SceneFeature::Fold => s.fold = Some(Fold { corner: 0, leg_m: 0.12 }),
            SceneFeature::Clutter => s.clutter.push(BoxObject {
                centre_m: [0.33, 0.05],
                size_m: [0.08, 0.12, 0.06],
                yaw_deg: 20.0,
            }),
        }
    }
    Ok(s)
}

/// The files `scene` writes into its folder.
const FILES: [&str; 4] = ["depth.png", "mask.png", "camera.toml", "truth.json"];

pub(crate) fn run(args: &SceneArgs) -> Result<()> {
    let ply = args.ply.then_some("cloud.ply");
    super::OutputPlan::new([args.config.as_deref()])
        .folder("--out", &args.out, FILES.into_iter().chain(ply))
        .check()?;
    let s = scene(args)?;
    let (frame, truth) = s.render().map_err(|e| bad_input(format!("scene: {e}")))?;
    let mask = s.render_mask()?;
    let dir = &args.out;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let write = |name: &str, bytes: &[u8]| -> Result<String> {
        let path = dir.join(name);
        super::write_atomically("--out", &path, bytes)?;
        Ok(path.display().to_string())
    };
    let mut files = vec![
        write("depth.png", &frame.depth.to_png()?)?,
        write("mask.png", &mask.to_png()?)?,
        write("camera.toml", frame.camera.to_toml().as_bytes())?,
        write(
            "truth.json",
            serde_json::to_string_pretty(&json!({"scene": s, "truth": truth}))?.as_bytes(),
        )?,
    ];
    if args.ply {
        let pts = wipinch_percept::ply::points_from_depth(&frame.depth, &frame.camera);
        files.push(write("cloud.ply", &wipinch_percept::ply::write_ply(&pts))?);
    }
    // Through io::Error, so that a closed pipe ends the command quietly (main).
    let mut out = std::io::stdout().lock();
    for f in files {
        writeln!(out, "{f}")?;
    }
    Ok(())
}
