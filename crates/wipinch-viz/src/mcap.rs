//! A run as an MCAP log (mcap.dev, format version 0) that Foxglove opens: JSON messages with
//! JSON-schema schemas, one channel per kind of state, written by hand after the specification
//! (uncompressed, no chunks; a summary with every schema, channel and the message statistics).
//!
//! Channels, stamped with the simulated time from 0:
//! - `/wipinch/strip` (`wipinch.Strip`): every frame's nodes `[x, z]` \[m\], phase and per-node
//!   contact state;
//! - `/wipinch/pads` (`wipinch.Pads`): every frame's pads — centre, control mode, normal and
//!   tangential force \[N\], contact — and plates (the pinch's blade: the centre of its face
//!   and its length \[m\]; none in a trial that does not pinch);
//! - `/wipinch/contact_forces` (`wipinch.ContactForces`): every solver step's per-node floor and
//!   pad forces \[N\] and the step's contact residual;
//! - `/wipinch/scene` (`foxglove.SceneUpdate`): every frame as Foxglove's 3D panel draws it, the
//!   strip a line strip, the pads boxes and the blade a thin dark box under its face, in the
//!   x–z plane of frame `table`;
//! - `/wipinch/verdict` (`wipinch.Verdict`): once, at the end, the outcome.

use serde_json::{Value, json};
use wipinch_sim::{Record, RunFile};

/// MCAP's magic, at the start and the end of a file.
const MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";
/// The profile of the header: none (JSON messages are not a ROS profile).
const PROFILE: &str = "";
/// Record opcodes (MCAP specification, "Records").
const OP_HEADER: u8 = 0x01;
const OP_FOOTER: u8 = 0x02;
const OP_SCHEMA: u8 = 0x03;
const OP_CHANNEL: u8 = 0x04;
const OP_MESSAGE: u8 = 0x05;
const OP_STATISTICS: u8 = 0x0B;
const OP_SUMMARY_OFFSET: u8 = 0x0E;
const OP_DATA_END: u8 = 0x0F;
/// The topics, in channel order (channel id = index + 1).
pub const TOPICS: [&str; 5] = [
    "/wipinch/strip",
    "/wipinch/pads",
    "/wipinch/contact_forces",
    "/wipinch/scene",
    "/wipinch/verdict",
];

/// An MCAP file being written in memory: records are appended, [`Mcap::finish`] closes the
/// data section and writes the summary.
#[derive(Debug)]
struct Mcap {
    out: Vec<u8>,
    schemas: Vec<Vec<u8>>,
    channels: Vec<Vec<u8>>,
    /// Per channel, how many messages.
    counts: Vec<u64>,
    times_ns: Option<(u64, u64)>,
}

fn string(buf: &mut Vec<u8>, s: &str) {
    buf.extend_from_slice(&(s.len() as u32).to_le_bytes());
    buf.extend_from_slice(s.as_bytes());
}

fn record(out: &mut Vec<u8>, op: u8, body: &[u8]) {
    out.push(op);
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    out.extend_from_slice(body);
}

impl Mcap {
    fn new() -> Self {
        let mut out = MAGIC.to_vec();
        let mut header = Vec::new();
        string(&mut header, PROFILE);
        string(&mut header, concat!("wipinch ", env!("CARGO_PKG_VERSION")));
        record(&mut out, OP_HEADER, &header);
        Self { out, schemas: Vec::new(), channels: Vec::new(), counts: Vec::new(), times_ns: None }
    }

    /// A JSON-schema schema and a JSON channel on `topic` using it; returns the channel's id.
    fn channel(&mut self, topic: &str, schema_name: &str, schema: &Value) -> u16 {
        let schema_id = self.schemas.len() as u16 + 1;
        let mut s = schema_id.to_le_bytes().to_vec();
        string(&mut s, schema_name);
        string(&mut s, "jsonschema");
        let data = schema.to_string();
        s.extend_from_slice(&(data.len() as u32).to_le_bytes());
        s.extend_from_slice(data.as_bytes());
        record(&mut self.out, OP_SCHEMA, &s);
        self.schemas.push(s);
        let id = self.channels.len() as u16 + 1;
        let mut c = id.to_le_bytes().to_vec();
        c.extend_from_slice(&schema_id.to_le_bytes());
        string(&mut c, topic);
        string(&mut c, "json");
        c.extend_from_slice(&0u32.to_le_bytes()); // metadata: an empty map
        record(&mut self.out, OP_CHANNEL, &c);
        self.channels.push(c);
        self.counts.push(0);
        id
    }

    fn message(&mut self, channel: u16, t_ns: u64, value: &Value) {
        let k = usize::from(channel - 1);
        let mut m = channel.to_le_bytes().to_vec();
        m.extend_from_slice(&(self.counts[k] as u32).to_le_bytes());
        m.extend_from_slice(&t_ns.to_le_bytes());
        m.extend_from_slice(&t_ns.to_le_bytes());
        m.extend_from_slice(value.to_string().as_bytes());
        record(&mut self.out, OP_MESSAGE, &m);
        self.counts[k] += 1;
        self.times_ns =
            Some(self.times_ns.map_or((t_ns, t_ns), |(a, b)| (a.min(t_ns), b.max(t_ns))));
    }

    /// Closes the data section (with its CRC), writes the summary (schemas, channels,
    /// statistics), its offsets and the footer.
    fn finish(mut self) -> Vec<u8> {
        let crc = crc32fast::hash(&self.out);
        record(&mut self.out, OP_DATA_END, &crc.to_le_bytes());
        let summary_start = self.out.len() as u64;
        let mut groups = Vec::new();
        for (op, bodies) in [(OP_SCHEMA, &self.schemas), (OP_CHANNEL, &self.channels)] {
            let start = self.out.len() as u64;
            for b in bodies.iter() {
                record(&mut self.out, op, b);
            }
            groups.push((op, start, self.out.len() as u64 - start));
        }
        let (first, last) = self.times_ns.unwrap_or((0, 0));
        let mut st = self.counts.iter().sum::<u64>().to_le_bytes().to_vec();
        st.extend_from_slice(&(self.schemas.len() as u16).to_le_bytes());
        st.extend_from_slice(&(self.channels.len() as u32).to_le_bytes());
        for none in [0u32; 3] {
            st.extend_from_slice(&none.to_le_bytes()); // attachments, metadata, chunks
        }
        st.extend_from_slice(&first.to_le_bytes());
        st.extend_from_slice(&last.to_le_bytes());
        st.extend_from_slice(&((self.counts.len() * 10) as u32).to_le_bytes());
        for (k, n) in self.counts.iter().enumerate() {
            st.extend_from_slice(&(k as u16 + 1).to_le_bytes());
            st.extend_from_slice(&n.to_le_bytes());
        }
        let start = self.out.len() as u64;
        record(&mut self.out, OP_STATISTICS, &st);
        groups.push((OP_STATISTICS, start, self.out.len() as u64 - start));
        let offsets_start = self.out.len() as u64;
        for (op, start, len) in groups {
            let mut o = vec![op];
            o.extend_from_slice(&start.to_le_bytes());
            o.extend_from_slice(&len.to_le_bytes());
            record(&mut self.out, OP_SUMMARY_OFFSET, &o);
        }
        // The footer's CRC covers the summary up to and including its own offset fields.
        let mut footer = summary_start.to_le_bytes().to_vec();
        footer.extend_from_slice(&offsets_start.to_le_bytes());
        let mut covered = self.out[summary_start as usize..].to_vec();
        covered.push(OP_FOOTER);
        covered.extend_from_slice(&20u64.to_le_bytes());
        covered.extend_from_slice(&footer);
        footer.extend_from_slice(&crc32fast::hash(&covered).to_le_bytes());
        record(&mut self.out, OP_FOOTER, &footer);
        self.out.extend_from_slice(MAGIC);
        self.out
    }
}

/// Nanoseconds of a simulated time \[s\] (from 0; negative or non-finite times are 0).
fn nanos(t_s: f64) -> u64 {
    (t_s * 1e9).round().max(0.0) as u64
}

/// A `builtin_interfaces/Time`-like stamp.
fn stamp(t_s: f64) -> Value {
    let ns = nanos(t_s);
    json!({"sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000})
}

fn object_schema(title: &str, properties: Value) -> Value {
    json!({"title": title, "type": "object", "properties": properties})
}

/// The run as an MCAP file (see the module doc for its channels).
pub fn run_to_mcap(run: &RunFile) -> Vec<u8> {
    let mut m = Mcap::new();
    let pair = json!({"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2});
    let pairs = json!({"type": "array", "items": pair});
    let strip = m.channel(
        TOPICS[0],
        "wipinch.Strip",
        &object_schema(
            "wipinch.Strip",
            json!({"t_s": {"type": "number"}, "phase": {"type": "string"}, "nodes_m": pairs,
                   "contacts": {"type": "array", "items": {"type": "string"}}}),
        ),
    );
    let pad = object_schema(
        "wipinch.Pad",
        json!({"name": {"type": "string"}, "center_m": pair, "control": {},
               "normal_force_n": {"type": "number"}, "tangential_force_n": {"type": "number"},
               "in_contact": {"type": "boolean"}}),
    );
    let plate =
        object_schema("wipinch.Plate", json!({"center_m": pair, "length_m": {"type": "number"}}));
    let pads = m.channel(
        TOPICS[1],
        "wipinch.Pads",
        &object_schema(
            "wipinch.Pads",
            json!({"t_s": {"type": "number"}, "pads": {"type": "array", "items": pad},
                   "plates": {"type": "array", "items": plate}}),
        ),
    );
    let forces = m.channel(
        TOPICS[2],
        "wipinch.ContactForces",
        &object_schema(
            "wipinch.ContactForces",
            json!({"t_s": {"type": "number"}, "step_s": {"type": "number"},
                   "newton_iterations": {"type": "integer"}, "floor_forces_n": pairs,
                   "pad_forces_n": pairs, "residual": {"type": "object"}}),
        ),
    );
    // Foxglove's 3D panel knows the message by its schema's name.
    let scene = m.channel(TOPICS[3], "foxglove.SceneUpdate", &scene_schema());
    let verdict = m.channel(
        TOPICS[4],
        "wipinch.Verdict",
        &object_schema(
            "wipinch.Verdict",
            json!({"formed": {"type": "boolean"}, "stands": {"type": "boolean"}}),
        ),
    );
    let fingers = &run.scenario.fingers;
    let (pad_l, pad_h) = (fingers.pad_length.m(), fingers.pad_height.m().max(1e-3));
    let width = run.scenario.fabric.fabric.width.m();
    let mut end_s: f64 = 0.0;
    for r in &run.records {
        match r {
            Record::Frame(f) => {
                let t = nanos(f.t_s);
                end_s = end_s.max(f.t_s);
                m.message(
                    strip,
                    t,
                    &json!({"t_s": f.t_s, "phase": f.phase, "nodes_m": f.nodes_m,
                            "contacts": f.contacts}),
                );
                let named: Vec<Value> = f
                    .pads
                    .iter()
                    .zip(&run.pad_names)
                    .map(|(p, name)| {
                        let mut v = serde_json::to_value(p).unwrap_or(Value::Null);
                        v["name"] = json!(name);
                        v
                    })
                    .collect();
                m.message(pads, t, &json!({"t_s": f.t_s, "pads": named, "plates": f.plates}));
                m.message(scene, t, &scene_update(f, (pad_l, pad_h, width)));
            }
            Record::Step(s) => {
                end_s = end_s.max(s.t_s);
                m.message(
                    forces,
                    nanos(s.t_s),
                    &json!({"t_s": s.t_s, "step_s": s.step_s,
                            "newton_iterations": s.newton_iterations,
                            "floor_forces_n": s.floor_forces_n, "pad_forces_n": s.pad_forces_n,
                            "residual": s.residual}),
                );
            }
        }
    }
    let outcome = serde_json::to_value(&run.outcome).unwrap_or(Value::Null);
    m.message(verdict, nanos(end_s), &outcome);
    m.finish()
}

/// The JSON schema of the part of `foxglove.SceneUpdate` that [`scene_update`] writes: entities
/// with a stamp, a frame, metadata, boxes and line strips (Foxglove's field names and types).
fn scene_schema() -> Value {
    let number = json!({"type": "number"});
    let xyz = |title: &str| object_schema(title, json!({"x": number, "y": number, "z": number}));
    let quaternion = object_schema(
        "foxglove.Quaternion",
        json!({"x": number, "y": number, "z": number, "w": number}),
    );
    let pose = object_schema(
        "foxglove.Pose",
        json!({"position": xyz("foxglove.Vector3"), "orientation": quaternion}),
    );
    let color = object_schema(
        "foxglove.Color",
        json!({"r": number, "g": number, "b": number, "a": number}),
    );
    let time = |title: &str| {
        object_schema(title, json!({"sec": {"type": "integer"}, "nsec": {"type": "integer"}}))
    };
    let array = |items: Value| json!({"type": "array", "items": items});
    let cube = object_schema(
        "foxglove.CubePrimitive",
        json!({"pose": pose, "size": xyz("foxglove.Vector3"), "color": color}),
    );
    let line = object_schema(
        "foxglove.LinePrimitive",
        json!({"type": {"type": "integer", "description": "0: a line strip"}, "pose": pose,
               "thickness": number, "scale_invariant": {"type": "boolean"},
               "points": array(xyz("foxglove.Point3")), "color": color,
               "colors": array(color.clone()), "indices": array(json!({"type": "integer"}))}),
    );
    let pair = object_schema(
        "foxglove.KeyValuePair",
        json!({"key": {"type": "string"}, "value": {"type": "string"}}),
    );
    let entity = object_schema(
        "foxglove.SceneEntity",
        json!({"timestamp": time("time"), "frame_id": {"type": "string"},
               "id": {"type": "string"}, "lifetime": time("duration"),
               "frame_locked": {"type": "boolean"}, "metadata": array(pair),
               "cubes": array(cube), "lines": array(line)}),
    );
    object_schema(
        "foxglove.SceneUpdate",
        json!({"deletions": array(json!({"type": "object"})), "entities": array(entity)}),
    )
}

/// The thickness the blade is drawn with, under its face \[m\] (the simulated blade has none).
const BLADE_DRAWN_M: f64 = 0.5e-3;

/// A frame as `foxglove.SceneUpdate`: the strip's centreline as a line strip, each pad's
/// fingertip as a box and each plate as a thin box under its face, in frame `table` (x along
/// the strip, z up, y across).
fn scene_update(f: &wipinch_sim::Frame, (pad_l, pad_h, width): (f64, f64, f64)) -> Value {
    let point = |x: f64, z: f64| json!({"x": x, "y": 0.0, "z": z});
    let pose = |x: f64, z: f64| json!({"position": point(x, z), "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}});
    let points: Vec<Value> = f.nodes_m.iter().map(|n| point(n[0], n[1])).collect();
    let blades = f.plates.iter().map(|p| {
        json!({"pose": pose(p.center_m[0], p.center_m[1] - BLADE_DRAWN_M / 2.0),
               "size": {"x": p.length_m, "y": width, "z": BLADE_DRAWN_M},
               "color": {"r": 0.1, "g": 0.1, "b": 0.12, "a": 1.0}})
    });
    let cubes: Vec<Value> = f
        .pads
        .iter()
        .map(|p| {
            json!({"pose": pose(p.center_m[0], p.center_m[1] + pad_h / 2.0),
                   "size": {"x": pad_l, "y": width, "z": pad_h},
                   "color": if p.in_contact { json!({"r": 0.85, "g": 0.45, "b": 0.25, "a": 0.9}) }
                            else { json!({"r": 0.6, "g": 0.6, "b": 0.65, "a": 0.9}) }})
        })
        .chain(blades)
        .collect();
    json!({
        "deletions": [],
        "entities": [{
            "timestamp": stamp(f.t_s),
            "frame_id": "table",
            "id": "wipinch",
            "lifetime": {"sec": 0, "nsec": 0},
            "frame_locked": false,
            "metadata": [{"key": "phase", "value": serde_json::to_value(f.phase).unwrap_or(Value::Null)}],
            "arrows": [], "spheres": [], "cylinders": [], "triangles": [], "texts": [], "models": [],
            "cubes": cubes,
            "lines": [{
                "type": 0,
                "pose": pose(0.0, 0.0),
                "thickness": 0.001,
                "scale_invariant": false,
                "points": points,
                "color": {"r": 0.2, "g": 0.4, "b": 0.9, "a": 1.0},
                "colors": [],
                "indices": []
            }]
        }]
    })
}
