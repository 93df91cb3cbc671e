//! The JSON recording format (`"format": "wipinch-tracks"`).

use super::{FingerTrack, PointCm, PointTrack, Recording};
use crate::Error;
use crate::units::{Cm, unit_factor};
use serde::Deserialize;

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

/// Parses the tracks format; `"format"` tells it from the simulator's run files, which
/// `wipinch-sim` reads.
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
        Some("wipinch-run") => Err(bad(
            "\"format\"",
            "= \"wipinch-run\": a simulator run file, which its own type reads \
             (wipinch_sim::RunFile::to_recording; `wipinch classify` does this)"
                .into(),
        )),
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
    let Some(factor) = unit_factor::<Cm>(&f.length_unit) else {
        return Err(bad(
            "\"length_unit\"",
            format!("= \"{}\"; allowed: \"mm\", \"cm\", \"m\"", f.length_unit),
        ));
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
