//! The JSON recording format (`"format": "wipinch-tracks"`) and the simulator's run file
//! (`"format": "wipinch-run"`, the `wipinch simulate --out` contract).

use super::{FingerTrack, PointCm, PointTrack, Recording};
use crate::Error;
use serde::Deserialize;

/// At most this many evenly spaced strip nodes of a run file become extra object points for
/// Eq. 4 (the first and the last node included). A distance between two of them changes
/// wherever the strip deforms between them, so a few nodes see any wrinkle; with the two pads'
/// nodes, 16 give 153 distances to track.
pub const MAX_RUN_OBJECT_POINTS: usize = 16;

#[derive(Deserialize)]
struct Probe {
    format: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TracksFile {
    #[allow(dead_code)]
    format: String,
    version: u32,
    length_unit: String,
    t_s: Vec<f64>,
    fingers: Vec<FingerJson>,
    #[serde(default)]
    object_points: Vec<PointJson>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FingerJson {
    name: Option<String>,
    tip: Vec<Vec<f64>>,
    object: Vec<Vec<f64>>,
    #[serde(default)]
    floor: Option<Vec<Vec<f64>>>,
    #[serde(default)]
    in_contact: Option<Vec<bool>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PointJson {
    name: Option<String>,
    track: Vec<Vec<f64>>,
}

/// The parts of a run file the classifier reads; other keys are the simulator's business.
#[derive(Deserialize)]
struct RunFile {
    version: u32,
    pad_names: Vec<String>,
    frames: Vec<RunFrame>,
}

#[derive(Deserialize)]
struct RunFrame {
    t_s: f64,
    phase: String,
    nodes_m: Vec<[f64; 2]>,
    pads: Vec<RunPad>,
}

#[derive(Deserialize)]
struct RunPad {
    center_m: [f64; 2],
    in_contact: bool,
}

/// Parses either JSON format, told apart by `"format"`.
pub(super) fn parse(text: &str, origin: Option<&str>) -> Result<Recording, Error> {
    let bad = |location: &str, problem: String| Error::Recording {
        origin: origin.map(str::to_string),
        location: location.to_string(),
        problem,
    };
    let syntax = |e: serde_json::Error| bad("JSON", format!("is not valid here: {e}"));
    let probe: Probe = serde_json::from_str(text).map_err(syntax)?;
    match probe.format.as_deref() {
        Some("wipinch-tracks") => {
            let f: TracksFile = serde_json::from_str(text).map_err(syntax)?;
            tracks(f, &bad)
        }
        Some("wipinch-run") => {
            let f: RunFile = serde_json::from_str(text).map_err(syntax)?;
            run(f, &bad)
        }
        other => Err(bad(
            "\"format\"",
            format!(
                "= {}; allowed: \"wipinch-tracks\" (tracked points) or \"wipinch-run\" (wipinch simulate --out)",
                other.map_or("missing".to_string(), |s| format!("\"{s}\""))
            ),
        )),
    }
}

type Bad<'a> = &'a dyn Fn(&str, String) -> Error;

fn tracks(f: TracksFile, bad: Bad<'_>) -> Result<Recording, Error> {
    if f.version != 1 {
        return Err(bad("\"version\"", format!("= {}; this reader knows version 1", f.version)));
    }
    let factor = match f.length_unit.as_str() {
        "mm" => 0.1,
        "cm" => 1.0,
        "m" => 100.0,
        u => {
            return Err(bad(
                "\"length_unit\"",
                format!("= \"{u}\"; allowed: \"mm\", \"cm\", \"m\""),
            ));
        }
    };
    let dimension = f.fingers.first().and_then(|g| g.tip.first()).map_or(2, Vec::len);
    let points = |name: String, raw: Vec<Vec<f64>>| -> Result<Vec<PointCm>, Error> {
        raw.into_iter()
            .enumerate()
            .map(|(k, p)| {
                if p.len() != dimension || !(p.len() == 2 || p.len() == 3) {
                    return Err(bad(
                        &format!("{name}[{k}]"),
                        format!(
                            "has {} coordinates; points have 2 (x, y) or 3 (x, y, z), the same \
                             in the whole file (the first has {dimension})",
                            p.len()
                        ),
                    ));
                }
                Ok([p[0] * factor, p[1] * factor, p.get(2).map_or(0.0, |z| z * factor)])
            })
            .collect()
    };
    let mut fingers = Vec::with_capacity(f.fingers.len());
    for (i, g) in f.fingers.into_iter().enumerate() {
        fingers.push(FingerTrack {
            name: g.name.unwrap_or_else(|| i.to_string()),
            tip_cm: points(format!("fingers[{i}].tip"), g.tip)?,
            object_cm: points(format!("fingers[{i}].object"), g.object)?,
            floor_cm: g.floor.map(|fl| points(format!("fingers[{i}].floor"), fl)).transpose()?,
            in_contact: g.in_contact,
        });
    }
    let mut object_points = Vec::with_capacity(f.object_points.len());
    for (k, p) in f.object_points.into_iter().enumerate() {
        object_points.push(PointTrack {
            name: p.name.unwrap_or_else(|| format!("pt{k}")),
            track_cm: points(format!("object_points[{k}].track"), p.track)?,
        });
    }
    Ok(Recording { times_s: f.t_s, dimension, fingers, object_points, phases: None })
}

fn run(f: RunFile, bad: Bad<'_>) -> Result<Recording, Error> {
    if f.version != 1 {
        return Err(bad("\"version\"", format!("= {}; this reader knows version 1", f.version)));
    }
    let pads = f.pad_names.len();
    let Some(first) = f.frames.first() else {
        return Err(bad("\"frames\"", "is empty".into()));
    };
    let nodes = first.nodes_m.len();
    if nodes == 0 {
        return Err(bad("frames[0].nodes_m", "is empty; the strip needs nodes".into()));
    }
    for (k, fr) in f.frames.iter().enumerate() {
        if fr.nodes_m.len() != nodes {
            return Err(bad(
                &format!("frames[{k}].nodes_m"),
                format!("has {} nodes but frames[0] has {nodes}", fr.nodes_m.len()),
            ));
        }
        if fr.pads.len() != pads {
            return Err(bad(
                &format!("frames[{k}].pads"),
                format!("has {} pads but pad_names has {pads}", fr.pads.len()),
            ));
        }
    }
    let cm = |p: &[f64; 2]| -> PointCm { [p[0] * 100.0, p[1] * 100.0, 0.0] };
    let node_track =
        |n: usize| -> Vec<PointCm> { f.frames.iter().map(|fr| cm(&fr.nodes_m[n])).collect() };
    let fingers = f
        .pad_names
        .iter()
        .enumerate()
        .map(|(p, name)| {
            // The node nearest the pad centre when the pad first touches (frame 0 if never).
            let k = f.frames.iter().position(|fr| fr.pads[p].in_contact).unwrap_or(0);
            let c = cm(&f.frames[k].pads[p].center_m);
            let dist = |n: usize| {
                let q = cm(&f.frames[k].nodes_m[n]);
                (q[0] - c[0]).hypot(q[1] - c[1])
            };
            let node = (0..nodes).min_by(|&a, &b| dist(a).total_cmp(&dist(b))).unwrap_or(0);
            FingerTrack {
                name: name.clone(),
                tip_cm: f.frames.iter().map(|fr| cm(&fr.pads[p].center_m)).collect(),
                object_cm: node_track(node),
                floor_cm: None,
                in_contact: Some(f.frames.iter().map(|fr| fr.pads[p].in_contact).collect()),
            }
        })
        .collect();
    let m = MAX_RUN_OBJECT_POINTS.min(nodes);
    let object_points = (0..m)
        .map(|k| if m == 1 { 0 } else { (k * (nodes - 1) + (m - 1) / 2) / (m - 1) })
        .map(|n| PointTrack { name: format!("node{n}"), track_cm: node_track(n) })
        .collect();
    Ok(Recording {
        times_s: f.frames.iter().map(|fr| fr.t_s).collect(),
        dimension: 2,
        fingers,
        object_points,
        phases: Some(f.frames.iter().map(|fr| fr.phase.clone()).collect()),
    })
}
