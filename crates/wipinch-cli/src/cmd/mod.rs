//! One module per subcommand: each validates its arguments into a library configuration, runs it
//! and prints the result.

mod analyze;
mod classify;
mod demo;
mod detect;
mod experiments;
mod fabrics;
mod measure;
pub(crate) mod output;
mod plan;
mod scene;
mod simulate;
mod sweep;
mod urdf;
mod view;

use crate::bad_input;
use crate::cli::{Cli, Command, FabricArgs, FabricOverrides};
use anyhow::Result;
use wipinch_mech::{Catalogue, Specimen};
use wipinch_sim::model::Model;

/// Runs the chosen subcommand.
pub(crate) fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Fabrics(a) => fabrics::run(&a),
        Command::Analyze(a) => analyze::run(&a),
        Command::Classify(a) => classify::run(&a),
        Command::Demo(a) => demo::run(&a),
        Command::Detect(a) => detect::run(&a),
        Command::Scene(a) => scene::run(&a),
        Command::Simulate(a) => simulate::run(&a),
        Command::Sweep(a) => sweep::run(&a),
        Command::View(a) => view::run(&a),
        Command::Experiments(a) => experiments::run(&a),
        Command::Plan(a) => plan::run(&a),
        Command::Urdf(a) => urdf::run(&a),
        Command::Measure(a) => measure::run(&a),
    }
}

/// Resolves `--fabric NAME | --fabric-file PATH` plus overrides into a specimen. Without either
/// flag the paper's handkerchief is used.
pub(crate) fn specimen(args: &FabricArgs) -> Result<Specimen> {
    let mut s = match (&args.fabric, &args.fabric_file) {
        (_, Some(path)) => {
            let shown = path.display().to_string();
            let text = read_text("--fabric-file", path, MAX_CONFIG_BYTES)?;
            let cat = Catalogue::from_toml(&text, Some(&shown))
                .map_err(|e| bad_input(format!("--fabric-file {shown}: {e}")))?;
            match cat.specimens() {
                [one] => one.clone(),
                many => {
                    return Err(bad_input(format!(
                        "--fabric-file {shown}: expected exactly one [[fabric]] table, found {}",
                        many.len()
                    )));
                }
            }
        }
        (name, None) => {
            let name = name.as_deref().unwrap_or("handkerchief");
            Catalogue::embedded()
                .get(name)
                .map_err(|e| bad_input(format!("--fabric: {e}")))?
                .clone()
        }
    };
    apply_overrides(&args.overrides, &mut s);
    Ok(s)
}

/// Applies `--mu1 --mu2 --areal-weight --bending-rigidity --width` (each parsed finite and
/// positive by its flag's parser). A fabric they change is no longer the one its name names:
/// its name says so (`handkerchief (modified: --mu2 0.8)`) and its source records the flags.
pub(crate) fn apply_overrides(args: &FabricOverrides, s: &mut Specimen) {
    let mut changed = Vec::new();
    let mut set = |flag: &str, unit: &str, target: &mut f64, v: Option<f64>| {
        if let Some(v) = v
            && v != *target
        {
            *target = v;
            changed.push(format!("{flag} {v}{unit}"));
        }
    };
    let f = &mut s.fabric;
    set("--mu1", "", &mut s.mu1_pad.0, args.mu1.map(|v| v.0));
    set("--mu2", "", &mut s.mu2_floor.0, args.mu2.map(|v| v.0));
    set("--areal-weight", "g/cm2", &mut f.areal_weight.0, args.areal_weight.map(|v| v.0));
    let k = args.bending_rigidity.map(|v| v.0);
    set("--bending-rigidity", "gf*cm2/cm", &mut f.bending_rigidity.0, k);
    set("--width", "cm", &mut f.width.0, args.width.map(|v| v.0));
    if !changed.is_empty() {
        let flags = changed.join(", ");
        f.name = format!("{} (modified: {flags})", f.name);
        f.source = format!("{}; changed by {flags}", f.source);
    }
}

/// Says, on stderr, that a wipe cannot work on `s`: where the floor holds the cloth at least as
/// hard as the pads do (μ2 ≥ μ1), Eq. 9 (μ1/μ2 > 1 + m2·g/(m1·g + F_N), its right side above 1)
/// fails whatever the masses and forces, and the pads slide over the cloth instead of dragging
/// it. The run goes on (its verdict is the check); the warning keeps it from being read as a
/// result about the fabric.
pub(crate) fn warn_if_wipe_cannot_work(s: &Specimen) {
    use std::io::Write;
    let (mu1, mu2) = (s.mu1_pad.0, s.mu2_floor.0);
    if mu2 >= mu1 {
        let _ = writeln!(
            std::io::stderr(),
            "warning: {}: μ2 = {mu2} (floor) is not below μ1 = {mu1} (pads): Eq. 9 cannot hold, \
             the pads cannot drag the cloth and the wipe cannot work",
            s.fabric.name
        );
    }
}

/// The commands' physics when neither `--model` nor a scenario file names one: the calibrated
/// model of real cloth.
pub(crate) const DEFAULT_MODEL: Model = Model::Hysteretic;

/// The scenario of `SCENARIO.toml` (or the default one) read on its model: the file's
/// `model = "…"`, else `--model`, else [`DEFAULT_MODEL`]. A file and a flag that name different
/// models are refused.
pub(crate) fn scenario_for(
    model: Option<Model>,
    path: Option<&std::path::Path>,
) -> Result<wipinch_sim::Scenario> {
    let chosen = model.unwrap_or(DEFAULT_MODEL);
    let Some(path) = path else {
        let mut sc = wipinch_sim::Scenario::default();
        chosen.apply(&mut sc);
        return Ok(sc);
    };
    let text = read_text("scenario", path, MAX_CONFIG_BYTES)?;
    let (sc, named) = wipinch_sim::Scenario::from_toml_for(&text, chosen)
        .map_err(|e| bad_input(format!("scenario {}: {e}", path.display())))?;
    if let Some(m) = model
        && m != named
    {
        return Err(bad_input(format!(
            "--model {}: the scenario {} names model = \"{}\"; give one of the two",
            m.name(),
            path.display(),
            named.name()
        )));
    }
    Ok(sc)
}

/// The largest configuration file read (fabric, scenario, camera and scene TOML) \[bytes\]: a
/// catalogue of thousands of fabrics fits in a tenth of it.
pub(crate) const MAX_CONFIG_BYTES: u64 = 1 << 20;
/// The largest recording, run file, image or point cloud read \[bytes\]: parsed, such a file
/// takes a few times its size in memory, which stays within a shared machine's means.
pub(crate) const MAX_DATA_BYTES: u64 = 256 << 20;

/// Reads at most `limit` bytes of an input file: a missing, unreadable or larger file (or an
/// endless device such as `/dev/zero`) is bad input named by `what` (the flag), and so are a
/// folder, a named pipe and a socket: the file is opened without blocking (a named pipe with no
/// writer would block `open` forever) and refused by its type.
pub(crate) fn read_bounded(what: &str, path: &std::path::Path, limit: u64) -> Result<Vec<u8>> {
    use std::io::Read;
    use std::os::unix::fs::{FileTypeExt, OpenOptionsExt};
    let cannot =
        |e: std::io::Error| bad_input(format!("{what} {}: cannot read: {e}", path.display()));
    output::printable_path(what, path)?;
    let file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
        .map_err(cannot)?;
    let meta = file.metadata().map_err(cannot)?;
    let ft = meta.file_type();
    if ft.is_dir() || ft.is_fifo() || ft.is_socket() {
        return Err(bad_input(format!(
            "{what} {}: is {}; give a regular file",
            path.display(),
            output::kind_of(ft)
        )));
    }
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes).map_err(cannot)?;
    if bytes.len() as u64 > limit {
        return Err(bad_input(format!(
            "{what} {}: larger than {} MiB, the most this input may hold",
            path.display(),
            limit >> 20
        )));
    }
    Ok(bytes)
}

/// Reads a UTF-8 text input file of at most `limit` bytes (see [`read_bounded`]).
pub(crate) fn read_text(what: &str, path: &std::path::Path, limit: u64) -> Result<String> {
    String::from_utf8(read_bounded(what, path, limit)?)
        .map_err(|_| bad_input(format!("{what} {}: not UTF-8 text", path.display())))
}

/// Parses the TOML file at `path` with `parse`, or returns `T::default()` without one; read and
/// parse errors are bad input named by `what` (the flag or argument).
pub(crate) fn toml_or_default<T: Default, E: std::fmt::Display>(
    what: &str,
    path: Option<&std::path::Path>,
    parse: impl FnOnce(&str) -> Result<T, E>,
) -> Result<T> {
    let Some(path) = path else { return Ok(T::default()) };
    parse(&read_text(what, path, MAX_CONFIG_BYTES)?)
        .map_err(|e| bad_input(format!("{what} {}: {e}", path.display())))
}

pub(crate) use output::{OutputPlan, Pending, write_atomically};

/// Writes `value` as pretty JSON and a newline to stdout.
pub(crate) fn print_json(value: &serde_json::Value) -> Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    // Through io::Error so that main sees a broken pipe as one (and exits 0).
    serde_json::to_writer_pretty(&mut out, value).map_err(std::io::Error::from)?;
    writeln!(out)?;
    Ok(())
}
