//! The MCAP log read back by the `mcap` crate (Foxglove's own reader): every channel with its
//! schema, every message parsed and compared with the run file it came from.

use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};
use std::collections::BTreeMap;
use std::io::Read;
use wipinch_sim::Record;
use wipinch_viz::mcap::{TOPICS, run_to_mcap};

#[test]
fn the_mcap_log_reads_back_with_every_channel_and_message_of_the_run() {
    let run = crate::run_file(&crate::coarse());
    let bytes = run_to_mcap(&run);
    let mut by_topic: BTreeMap<String, Vec<(u64, serde_json::Value)>> = BTreeMap::new();
    let mut schemas: BTreeMap<String, serde_json::Value> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let schema = m.channel.schema.as_ref().expect("every channel has a schema");
        assert_eq!(
            (m.channel.message_encoding.as_str(), schema.encoding.as_str()),
            ("json", "jsonschema")
        );
        let schema: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
        assert_eq!(schema["title"], m.channel.schema.as_ref().unwrap().name.as_str());
        schemas.insert(m.channel.topic.clone(), schema);
        assert_eq!(m.log_time, m.publish_time);
        let value = serde_json::from_slice(&m.data).unwrap();
        by_topic.entry(m.channel.topic.clone()).or_default().push((m.log_time, value));
    }
    assert_eq!(by_topic.keys().collect::<Vec<_>>(), {
        let mut t: Vec<&str> = TOPICS.to_vec();
        t.sort();
        t
    });
    let frames: Vec<_> = run.frames().collect();
    let steps: Vec<_> = run.steps().collect();
    let ns = |t: f64| (t * 1e9).round() as u64;
    // Strip, pads and scene: one message per frame, at its time, with its nodes and pads.
    for topic in ["/wipinch/strip", "/wipinch/pads", "/wipinch/scene"] {
        assert_eq!(by_topic[topic].len(), frames.len(), "{topic}");
    }
    for (k, f) in frames.iter().enumerate() {
        let (t, strip) = &by_topic["/wipinch/strip"][k];
        assert_eq!(*t, ns(f.t_s));
        let nodes: Vec<[f64; 2]> = serde_json::from_value(strip["nodes_m"].clone()).unwrap();
        assert_eq!(nodes, f.nodes_m);
        assert_eq!(strip["contacts"], serde_json::to_value(&f.contacts).unwrap());
        let (_, pads) = &by_topic["/wipinch/pads"][k];
        for (p, (want, name)) in
            pads["pads"].as_array().unwrap().iter().zip(f.pads.iter().zip(&run.pad_names))
        {
            assert_eq!(p["name"], name.as_str());
            assert_eq!(p["normal_force_n"].as_f64(), Some(want.normal_force_n));
            assert_eq!(p["in_contact"].as_bool(), Some(want.in_contact));
        }
        let (_, scene) = &by_topic["/wipinch/scene"][k];
        let entity = &scene["entities"][0];
        assert_eq!(entity["frame_id"], "table");
        let line = entity["lines"][0]["points"].as_array().unwrap();
        assert_eq!(line.len(), f.nodes_m.len());
        assert_eq!(line[3]["x"].as_f64(), Some(f.nodes_m[3][0]));
        assert_eq!(line[3]["z"].as_f64(), Some(f.nodes_m[3][1]));
        assert_eq!(entity["cubes"].as_array().unwrap().len(), f.pads.len() + f.plates.len());
        // Every field written is one the schema declares (Foxglove reads fields by schema).
        let declared = &schemas["/wipinch/scene"]["properties"]["entities"]["items"]["properties"];
        for key in entity.as_object().unwrap().keys() {
            let known = declared.get(key).is_some();
            let empty = entity[key].as_array().is_some_and(|a| a.is_empty());
            assert!(known || empty, "{key} is not in the schema");
        }
    }
    // Contact forces: one per solver step, with its per-node forces.
    assert_eq!(by_topic["/wipinch/contact_forces"].len(), steps.len());
    for ((t, v), s) in by_topic["/wipinch/contact_forces"].iter().zip(&steps) {
        assert_eq!(*t, ns(s.t_s));
        let floor: Vec<[f64; 2]> = serde_json::from_value(v["floor_forces_n"].clone()).unwrap();
        assert_eq!(floor, s.floor_forces_n);
    }
    // The verdict, once, at the end.
    let verdict = &by_topic["/wipinch/verdict"];
    assert_eq!(verdict.len(), 1);
    assert_eq!(verdict[0].1["stands"].as_bool(), Some(run.outcome.stands));
    let last = run.records.iter().map(|r| match r {
        Record::Frame(f) => f.t_s,
        Record::Step(s) => s.t_s,
    });
    assert_eq!(verdict[0].0, ns(last.fold(0.0, f64::max)));
    // The data section's and the summary's CRCs are the ones the reader computes: a flipped
    // byte in a message fails.
    validate_crcs(&bytes).unwrap();
    let mut bad = bytes.clone();
    let at = bytes.windows(4).position(|w| w == b"\"t_s").unwrap();
    bad[at + 1] = b'T';
    assert!(matches!(validate_crcs(&bad), Err(mcap::McapError::BadDataCrc { .. })));
    // The summary: every schema and channel, and the counts.
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
    assert_eq!(summary.channels.len(), TOPICS.len());
    assert_eq!(summary.schemas.len(), TOPICS.len());
    let stats = summary.stats.expect("statistics");
    let total: usize = by_topic.values().map(Vec::len).sum();
    assert_eq!(stats.message_count, total as u64);
    assert_eq!(stats.channel_message_counts.values().sum::<u64>(), total as u64);
}

/// Reads `bytes` through the crate's linear reader with both CRC checks on.
fn validate_crcs(bytes: &[u8]) -> mcap::McapResult<()> {
    let options = LinearReaderOptions::default()
        .with_validate_data_section_crc(true)
        .with_validate_summary_section_crc(true);
    let mut reader = LinearReader::new_with_options(options);
    let mut cursor = std::io::Cursor::new(bytes);
    while let Some(event) = reader.next_event() {
        match event? {
            LinearReadEvent::ReadRequest(n) => {
                let written = cursor.read(reader.insert(n))?;
                reader.notify_read(written);
            }
            LinearReadEvent::Record { data, opcode } => {
                mcap::parse_record(opcode, data)?;
            }
        }
    }
    Ok(())
}

/// A trial that pinches logs the blade: every frame's plates on `/wipinch/pads` as the run file
/// has them, and a thin box under the blade's face in the scene.
#[test]
fn the_mcap_log_of_a_pinch_carries_the_blade() {
    let mut sc = crate::coarse();
    sc.pinch = Some(wipinch_sim::PinchSpec::default());
    let run = crate::run_file(&sc);
    assert!(run.outcome.pinch.is_some(), "the trial pinches");
    let bytes = run_to_mcap(&run);
    let (mut pads, mut scenes) = (Vec::new(), Vec::new());
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let value: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        match m.channel.topic.as_str() {
            "/wipinch/pads" => pads.push(value),
            "/wipinch/scene" => scenes.push(value),
            _ => {}
        }
    }
    let frames: Vec<_> = run.frames().collect();
    assert_eq!((pads.len(), scenes.len()), (frames.len(), frames.len()));
    let mut blades_seen = 0;
    for ((f, p), s) in frames.iter().zip(&pads).zip(&scenes) {
        assert_eq!(p["plates"], serde_json::to_value(&f.plates).unwrap());
        let cubes = s["entities"][0]["cubes"].as_array().unwrap();
        for (plate, cube) in f.plates.iter().zip(&cubes[f.pads.len()..]) {
            assert_eq!(cube["size"]["x"].as_f64(), Some(plate.length_m));
            assert_eq!(cube["pose"]["position"]["x"].as_f64(), Some(plate.center_m[0]));
            assert!(cube["pose"]["position"]["z"].as_f64().unwrap() < plate.center_m[1]);
            blades_seen += 1;
        }
    }
    assert_eq!(blades_seen, frames.len(), "one blade in every frame");
}
