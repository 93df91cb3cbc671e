//! `wipinch measure cantilever|incline|weigh`: bench readings → a fabric's values, with their
//! uncertainty and source, printed and written into a fabric TOML (`--into`).

use crate::bad_input;
use crate::cli::{
    CantileverArgs, InclineArgs, MeasureArgs, MeasureInto, MeasureTest, PhotoArgs, Surface,
    WeighArgs,
};
use anyhow::Result;
use std::io::Write;
use std::path::Path;
use wipinch_mech::measure::{
    Cantilever, CantileverReading, Estimate, Incline, KineticReading, Stack, Weighing,
};
use wipinch_mech::units::{Deg, GfCm2PerCm, GfPerCm2, Mm, Mu};
use wipinch_mech::{Catalogue, Measured, Specimen};

/// The name of a fabric new to a file that holds none or several.
const DEFAULT_NAME: &str = "my-fabric";

pub(crate) fn run(args: &MeasureArgs) -> Result<()> {
    match &args.test {
        MeasureTest::Cantilever(a) => cantilever(a),
        MeasureTest::Incline(a) => incline(a),
        MeasureTest::Weigh(a) => weigh(a),
        MeasureTest::Photo(a) => photo(a),
    }
}

/// A fabric file being updated: its catalogue and which entry the measurement goes to.
struct Target {
    catalogue: Catalogue,
    specimen: Specimen,
}

/// Reads `--into` (if it exists) and picks the fabric the readings go to, or starts it from
/// `--like`. Without `--into`, `None`.
fn target(into: &MeasureInto) -> Result<Option<Target>> {
    let Some(path) = &into.into else { return Ok(None) };
    super::output::printable_path("--into", path)?;
    // Claimed (locked) before it is read: two `measure --into` of one file must not both read
    // it and each write back its own update.
    super::OutputPlan::new([]).file("--into", Some(path)).check()?;
    let shown = path.display().to_string();
    let catalogue = if path.exists() {
        let text = super::read_text("--into", path, super::MAX_CONFIG_BYTES)?;
        Catalogue::from_toml(&text, Some(&shown))
            .map_err(|e| bad_input(format!("--into {shown}: {e}")))?
    } else {
        Catalogue::from_toml("fabric = []", None).expect("an empty catalogue parses")
    };
    let name = match (&into.name, catalogue.specimens()) {
        (Some(n), _) => n.trim().to_string(),
        (None, [one]) => one.fabric.name.clone(),
        (None, _) => DEFAULT_NAME.to_string(),
    };
    let specimen = match catalogue.specimens().iter().find(|s| s.fabric.name == name) {
        Some(s) => s.clone(),
        None => {
            let like = Catalogue::embedded()
                .get(&into.like)
                .map_err(|e| bad_input(format!("--like: {e}")))?
                .clone();
            let mut s = like;
            s.fabric.source = format!(
                "measured with `wipinch measure`; values without a [fabric.measured] entry are \
                 catalogue {}'s",
                s.fabric.name
            );
            s.fabric.name = name;
            s.fabric.thickness = None;
            s.fabric.kes_friction = None;
            s.fabric.bending_hysteresis = None;
            s.measured = Default::default();
            s
        }
    };
    Ok(Some(Target { catalogue, specimen }))
}

impl Target {
    /// Validates the updated fabric and writes the whole file back (other fabrics unchanged).
    fn write(mut self, into: &MeasureInto, path: &Path) -> Result<()> {
        if let Some(w) = into.width {
            self.specimen.fabric.width = w;
        }
        let name = self.specimen.fabric.name.clone();
        self.specimen
            .validate()
            .map_err(|e| bad_input(format!("--into {}: fabric `{name}`: {e}", path.display())))?;
        self.catalogue.upsert(self.specimen);
        let text = format!(
            "# A fabric file written by `wipinch measure` (the catalogue's schema: see\n\
             # crates/wipinch-mech/data/fabrics.toml). [fabric.measured] says which values were\n\
             # measured, how, and how sure they are.\n\n{}",
            self.catalogue.to_toml()
        );
        super::write_atomically("--into", path, text.as_bytes())
    }
}

/// ρ and its uncertainty: the flag's (exact as typed), else the `--into` fabric's weighed one.
fn areal_weight(flag: Option<GfPerCm2>, target: Option<&Target>) -> Result<(GfPerCm2, f64)> {
    match (
        flag,
        target.and_then(|t| t.specimen.measured.areal_weight_g_per_cm2.as_ref().map(|m| (t, m))),
    ) {
        (Some(w), _) => Ok((w, 0.0)),
        (None, Some((t, m))) => Ok((t.specimen.fabric.areal_weight, m.cv)),
        (None, None) => Err(bad_input(
            "--areal-weight: K′ = ρ·c³ needs the areal weight; give --areal-weight, or \
             `wipinch measure weigh --into FILE` first and the same --into here",
        )),
    }
}

/// Puts a measured K′ and the ρ it was read with into the target fabric.
fn set_bending_rigidity(t: &mut Target, k: &Estimate<GfCm2PerCm>, rho: GfPerCm2, source: String) {
    t.specimen.fabric.bending_rigidity = GfCm2PerCm(four_digits(k.value.0));
    if t.specimen.fabric.areal_weight != rho {
        // A typed-in ρ replaces the file's, and whatever it said about how ρ was measured.
        t.specimen.fabric.areal_weight = rho;
        t.specimen.measured.areal_weight_g_per_cm2 = None;
    }
    t.specimen.measured.bending_rigidity_gf_cm2_per_cm = Some(measured(k, source));
}

/// `Measured` from an estimate and its source line; the cv to three decimals (0.1 %).
fn measured<T>(e: &Estimate<T>, source: String) -> Measured {
    let cv = (e.cv * 1e3).round() / 1e3;
    Measured { cv: cv.min(wipinch_mech::fabric::MAX_MEASURED_CV), source }
}

/// `v` to four significant digits: what a fabric file keeps of a value known to a few per cent.
fn four_digits(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let scale = 10f64.powi(3 - v.abs().log10().floor() as i32);
    (v * scale).round() / scale
}

/// A library error about readings as bad input, prefixed with the flag it concerns: the first
/// of `flags` (`(word in the error's field, flag)`) whose word the field holds, else `fallback`.
fn reading_error(flags: &[(&str, &str)], fallback: &str, e: wipinch_mech::Error) -> anyhow::Error {
    let flag = match &e {
        wipinch_mech::Error::OutOfRange(o) => {
            flags.iter().find(|(word, _)| o.field.contains(word)).map_or(fallback, |f| f.1)
        }
        _ => fallback,
    };
    bad_input(format!("{flag}: {e}"))
}

/// `"±6.1 % (spread 2.0 %, readings 5.6 %, ρ 1.0 %)"`.
fn uncertainty<T>(e: &Estimate<T>, input: &str) -> String {
    let mut parts = vec![
        format!("spread {:.1} %", 100.0 * e.spread_cv),
        format!("readings {:.1} %", 100.0 * e.reading_cv),
    ];
    if !input.is_empty() {
        parts.push(format!("{input} {:.1} %", 100.0 * e.input_cv));
    }
    format!("±{:.1} % ({})", 100.0 * e.cv, parts.join(", "))
}

fn cantilever(args: &CantileverArgs) -> Result<()> {
    let n = args.overhang.len();
    let angles: Vec<Deg> = match args.angle.len() {
        1 => vec![args.angle[0]; n],
        m if m == n => args.angle.clone(),
        m => {
            return Err(bad_input(format!(
                "--angle: {m} angles for {n} overhangs; give one angle for all readings or one \
                 per reading"
            )));
        }
    };
    let mut target = target(&args.into)?;
    let (areal_weight, areal_weight_cv) = areal_weight(args.areal_weight, target.as_ref())?;
    let test = Cantilever {
        readings: args
            .overhang
            .iter()
            .zip(&angles)
            .map(|(&overhang, &angle)| CantileverReading { overhang, angle })
            .collect(),
        areal_weight,
        areal_weight_cv,
        length_error: args.length_error,
        angle_error: args.angle_error,
        strip_length: args.strip_length,
    };
    let report = test.evaluate().map_err(|e| {
        let flags = [
            ("angle reading error", "--angle-error"),
            ("length reading error", "--length-error"),
            ("angle", "--angle"),
            ("overhang", "--overhang"),
        ];
        reading_error(&flags, "--overhang/--areal-weight", e)
    })?;
    let k = &report.bending_rigidity;
    let source = report.source();
    if let Some(t) = target.as_mut() {
        set_bending_rigidity(t, k, areal_weight, source.clone());
    }
    let peirce_excess = report.peirce_bending_rigidity.0 / k.value.0 - 1.0;
    if args.into.json {
        super::print_json(&serde_json::json!({
            "test": "cantilever",
            "areal_weight_g_per_cm2": areal_weight.0,
            "report": report,
            "source": source,
            "fabric": target.as_ref().map(|t| &t.specimen),
        }))?;
    } else {
        let mut out = std::io::stdout().lock();
        writeln!(
            out,
            "cantilever (ASTM D1388 option A, exact heavy elastica), ρ = {:.4e} g/cm2",
            areal_weight.0
        )?;
        writeln!(out, "reading  overhang   angle    ℓ/c   c [cm]  K′ [gf·cm²/cm]  Peirce's K′")?;
        for (i, r) in report.readings.iter().enumerate() {
            writeln!(
                out,
                "{:>7}  {:>5.2} cm  {:>5.1}°  {:>5.3}  {:>7.3}  {:>14.4e}  {:>11.4e}",
                i + 1,
                r.reading.overhang.0,
                r.reading.angle.0,
                r.overhang_ratio,
                r.bending_length.0,
                r.bending_rigidity.0,
                r.peirce_bending_rigidity.0
            )?;
        }
        writeln!(out, "K′ = {:.4e} gf·cm²/cm {}", k.value.0, uncertainty(k, "ρ"))?;
        writeln!(
            out,
            "Peirce's closed form would give {:.4e} ({:+.1} %)",
            report.peirce_bending_rigidity.0,
            100.0 * peirce_excess
        )?;
    }
    finish(target, &args.into, "K′")
}

fn incline(args: &InclineArgs) -> Result<()> {
    let kinetic = match (args.stop_angle.as_slice(), args.slide_acceleration) {
        ([], None) => KineticReading::None,
        ([], Some(a)) => KineticReading::Acceleration(a),
        (stops, _) => KineticReading::StopAngles(stops.to_vec()),
    };
    let test =
        Incline { slide_angles: args.slide_angle.clone(), kinetic, angle_error: args.angle_error };
    let report = test.evaluate().map_err(|e| {
        let flags = [
            ("reading error", "--angle-error"),
            ("stop angle", "--stop-angle"),
            ("slide angle", "--slide-angle"),
            ("acceleration", "--slide-acceleration"),
        ];
        reading_error(&flags, "--slide-angle", e)
    })?;
    let what = match args.surface {
        Surface::Floor => "incline, the strip on the floor material under its own weight",
        Surface::Pad => "sled of the pad material on the fabric",
    };
    let source = report.source(what);
    let mut target = target(&args.into)?;
    if let Some(t) = target.as_mut() {
        let entry = Some(measured(&report.static_mu, source.clone()));
        match args.surface {
            Surface::Floor => {
                t.specimen.mu2_floor = Mu(four_digits(report.static_mu.value.0));
                t.specimen.measured.mu2_floor = entry;
                t.specimen.measured.mu2_floor_kinetic =
                    report.kinetic_mu.map(|k| four_digits(k.value.0));
            }
            Surface::Pad => {
                t.specimen.mu1_pad = Mu(four_digits(report.static_mu.value.0));
                t.specimen.measured.mu1_pad = entry;
            }
        }
    }
    let (symbol, field) = match args.surface {
        Surface::Floor => ("μ2", "mu2_floor"),
        Surface::Pad => ("μ1", "mu1_pad"),
    };
    if args.into.json {
        super::print_json(&serde_json::json!({
            "test": "incline",
            "surface": field,
            "report": report,
            "source": source,
            "fabric": target.as_ref().map(|t| &t.specimen),
        }))?;
    } else {
        let mut out = std::io::stdout().lock();
        writeln!(out, "{what}")?;
        let s = &report.static_mu;
        writeln!(out, "{symbol} = μs = tan θs = {:.3} {}", s.value.0, uncertainty(s, ""))?;
        if let Some(k) = &report.kinetic_mu {
            writeln!(
                out,
                "μk = {:.3} {} (μk/μs = {:.2})",
                k.value.0,
                uncertainty(k, ""),
                k.value.0 / s.value.0
            )?;
        }
        if args.surface == Surface::Floor {
            writeln!(
                out,
                "(the strip's own weight is the pressure a wrinkle's foot carries, ≈ ρ·g; a \
                 sled reads another contact: use it for μ1, `--surface pad`)"
            )?;
        }
    }
    finish(target, &args.into, symbol)
}

fn weigh(args: &WeighArgs) -> Result<()> {
    let weighing = Weighing {
        mass: args.mass,
        cut: args.area,
        scale_error: args.scale_error,
        length_error: args.length_error,
    };
    let rho = weighing.areal_weight().map_err(|e| {
        let flags =
            [("cut area", "--area"), ("scale", "--scale-error"), ("length", "--length-error")];
        reading_error(&flags, "--mass/--area", e)
    })?;
    let thickness = match (args.stack, args.layers) {
        (Some(height), Some(layers)) => {
            let stack = Stack { height, layers, caliper_error: args.caliper_error };
            let t = stack.thickness().map_err(|e| {
                reading_error(&[("caliper", "--caliper-error")], "--stack/--layers", e)
            })?;
            Some((t, stack.source(&t)))
        }
        _ => None,
    };
    let source = weighing.source(&rho);
    let mut target = target(&args.into)?;
    if let Some(t) = target.as_mut() {
        t.specimen.fabric.areal_weight = GfPerCm2(four_digits(rho.value.0));
        t.specimen.measured.areal_weight_g_per_cm2 = Some(measured(&rho, source.clone()));
        if let Some((th, src)) = &thickness {
            t.specimen.fabric.thickness = Some(Mm(four_digits(th.value.0)));
            t.specimen.measured.thickness_mm = Some(measured(th, src.clone()));
        }
    }
    if args.into.json {
        super::print_json(&serde_json::json!({
            "test": "weigh",
            "areal_weight": rho,
            "source": source,
            "thickness": thickness.as_ref().map(|(t, s)| serde_json::json!({"estimate": t, "source": s})),
            "fabric": target.as_ref().map(|t| &t.specimen),
        }))?;
    } else {
        let mut out = std::io::stdout().lock();
        writeln!(
            out,
            "ρ = {:.4e} g/cm2 ({:.1} g/m2) {}",
            rho.value.0,
            rho.value.0 * 1e4,
            uncertainty(&rho, "")
        )?;
        if let Some((t, _)) = &thickness {
            writeln!(out, "thickness = {:.3} mm {}", t.value.0, uncertainty(t, ""))?;
        }
    }
    let what = if thickness.is_some() { "ρ and the thickness" } else { "ρ" };
    finish(target, &args.into, what)
}

fn photo(args: &PhotoArgs) -> Result<()> {
    let shown = args.photo.display().to_string();
    let bytes = super::read_bounded("photo", &args.photo, super::MAX_DATA_BYTES)?;
    let img = wipinch_percept::GreyImage::from_png("photo", &bytes)
        .map_err(|e| bad_input(format!("photo {shown}: {e}")))?;
    let frame =
        wipinch_percept::cantilever::PhotoFrame { edge_px: args.edge, px_per_cm: args.scale };
    let points = wipinch_percept::cantilever::centreline(&img, frame).map_err(|e| {
        bad_input(format!("photo {shown} (--edge {},{}): {e}", args.edge[0], args.edge[1]))
    })?;
    let mut target = target(&args.into)?;
    let (areal_weight, areal_weight_cv) = areal_weight(args.areal_weight, target.as_ref())?;
    let columns = points.len();
    let profile = wipinch_mech::measure::Profile {
        points_cm: points,
        areal_weight,
        areal_weight_cv,
        resolution: wipinch_mech::units::Cm(1.0 / args.scale),
    };
    let report = profile.evaluate().map_err(|e| bad_input(format!("photo {shown}: {e}")))?;
    let k = &report.bending_rigidity;
    let source = report.source();
    if let Some(t) = target.as_mut() {
        set_bending_rigidity(t, k, areal_weight, source.clone());
    }
    if args.into.json {
        super::print_json(&serde_json::json!({
            "test": "photo",
            "areal_weight_g_per_cm2": areal_weight.0,
            "columns": columns,
            "report": report,
            "source": source,
            "fabric": target.as_ref().map(|t| &t.specimen),
        }))?;
    } else {
        let mut out = std::io::stdout().lock();
        writeln!(
            out,
            "photo of the cantilever: {columns} columns, overhang {:.3} cm, tip {:.2}° below the \
             edge, ρ = {:.4e} g/cm2",
            report.overhang.0, report.chord_angle.0, areal_weight.0
        )?;
        writeln!(
            out,
            "K′ = {:.4e} gf·cm²/cm ±{:.1} % (shape against tip {:.1} %, one pixel {:.1} %, ρ {:.1} %)",
            k.value.0,
            100.0 * k.cv,
            100.0 * k.spread_cv,
            100.0 * k.reading_cv,
            100.0 * k.input_cv
        )?;
        writeln!(
            out,
            "the tip alone (exact heavy elastica): {:.4e}; inner / outer half: {:.4e} / {:.4e} \
             (linear strips differ by up to 13 %: the outer half turns little)",
            report.tip_bending_rigidity.0,
            report.inner_half_bending_rigidity.0,
            report.outer_half_bending_rigidity.0
        )?;
    }
    finish(target, &args.into, "K′")
}

/// Writes the updated fabric into `--into` and says so on stderr (stdout stays the report).
fn finish(target: Option<Target>, into: &MeasureInto, what: &str) -> Result<()> {
    let (Some(t), Some(path)) = (target, &into.into) else { return Ok(()) };
    let name = t.specimen.fabric.name.clone();
    t.write(into, path)?;
    let _ = writeln!(std::io::stderr(), "wrote {what} of fabric `{name}` into {}", path.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn four_significant_digits() {
        assert_eq!(super::four_digits(0.29792807327107457), 0.2979);
        assert_eq!(super::four_digits(1.0004063628658812), 1.0);
        assert_eq!(super::four_digits(0.035221906), 0.03522);
    }
}
