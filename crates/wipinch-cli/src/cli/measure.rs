//! `wipinch measure`'s flags: one subcommand per bench test.

use crate::args;
use clap::{Args, Subcommand, ValueEnum};
use std::path::PathBuf;
use wipinch_mech::units::{Cm, Deg, GfPerCm2, Grams, Mm, MmPerS2};

#[derive(Debug, Args)]
pub(crate) struct MeasureArgs {
    #[command(subcommand)]
    pub(crate) test: MeasureTest,
}

#[derive(Debug, Subcommand)]
pub(crate) enum MeasureTest {
    /// Bending rigidity K′ from the cantilever test (ASTM D1388 option A, at any plane angle),
    /// by the exact heavy elastica.
    Cantilever(CantileverArgs),
    /// Friction μs (and μk) from a board tilted until a strip of the fabric slides on it.
    Incline(InclineArgs),
    /// Areal weight ρ from weighing a cut piece (ASTM D3776); thickness from a stack.
    Weigh(WeighArgs),
    /// Bending rigidity K′ from a side photo of the cantilever: its centreline's shape, and a
    /// first look at whether the bending is linear.
    Photo(PhotoArgs),
}

/// Where the measured values go.
#[derive(Debug, Args)]
pub(crate) struct MeasureInto {
    /// Write the measured values into this fabric TOML (catalogue schema; created if missing,
    /// else the fabric `--name` in it is updated and every other table kept).
    #[arg(long, value_name = "PATH")]
    pub(crate) into: Option<PathBuf>,
    /// The fabric's name in `--into`; default: the file's only fabric, else `my-fabric`.
    #[arg(long, value_name = "NAME", requires = "into")]
    pub(crate) name: Option<String>,
    /// For a fabric new to `--into`: the catalogue fabric whose values stand in for those not
    /// measured yet (each measured value gets a [fabric.measured] entry; the others have none).
    #[arg(long, value_name = "NAME", default_value = "handkerchief", requires = "into")]
    pub(crate) like: String,
    /// The width w of the strips the fabric file describes (the strips you will pinch; mm |
    /// cm | m); default: the fabric's, or `--like`'s for a new one.
    #[arg(long, allow_hyphen_values = true, value_parser = args::quantity::<Cm>, requires = "into")]
    pub(crate) width: Option<Cm>,
    /// Print one JSON object instead of a report.
    #[arg(long)]
    pub(crate) json: bool,
}

#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub(crate) struct CantileverArgs {
    /// Overhang ℓ of each reading, when the tip touches the plane (mm | cm | m): a list
    /// `4.2cm,4.4cm` or the flag repeated (both faces, both ends, as the standard asks).
    #[arg(long, required = true, value_delimiter = ',', allow_hyphen_values = true, value_parser = args::quantity::<Cm>)]
    pub(crate) overhang: Vec<Cm>,
    /// The plane's angle below the platform (deg | rad), above 0 and below 90: one for every
    /// reading, or one per reading.
    #[arg(long, default_value = "41.5deg", value_delimiter = ',', allow_hyphen_values = true, value_parser = args::angle)]
    pub(crate) angle: Vec<Deg>,
    /// Areal weight ρ (g/cm2 | kg/m2 | g/m2); default: the weighed ρ of the fabric in
    /// `--into` (`wipinch measure weigh` first).
    #[arg(long, allow_hyphen_values = true, value_parser = args::quantity::<GfPerCm2>)]
    pub(crate) areal_weight: Option<GfPerCm2>,
    /// The strip's cut length (mm | cm | m): no overhang may exceed it.
    #[arg(long, allow_hyphen_values = true, value_parser = args::quantity::<Cm>)]
    pub(crate) strip_length: Option<Cm>,
    /// Reading error of an overhang (mm | cm | m; a ruler: 1 mm).
    #[arg(long, default_value = "1mm", allow_hyphen_values = true, value_parser = args::quantity_or_zero::<Cm>)]
    pub(crate) length_error: Cm,
    /// Reading error of the plane's angle (deg | rad; a phone's inclinometer: 0.5°).
    #[arg(long, default_value = "0.5deg", allow_hyphen_values = true, value_parser = args::quantity_or_zero::<Deg>)]
    pub(crate) angle_error: Deg,
    #[command(flatten)]
    pub(crate) into: MeasureInto,
}

/// Which contact an incline reading measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Surface {
    /// The fabric on the floor material under its own weight: μ2 (and μk).
    Floor,
    /// A sled of the pad material on the fabric: μ1.
    Pad,
}

#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub(crate) struct InclineArgs {
    /// The board's angle when the strip starts to slide (deg | rad), above 0 and below 90: a
    /// list or the flag repeated.
    #[arg(long, required = true, value_delimiter = ',', allow_hyphen_values = true, value_parser = args::angle)]
    pub(crate) slide_angle: Vec<Deg>,
    /// The highest angle at which a nudged strip comes to rest (deg | rad): μk. Hold the board
    /// there and push the strip off gently; do not lower the board during a slide (that stop
    /// lies as far below the kinetic angle as the slide began above it).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = args::angle, conflicts_with = "slide_acceleration")]
    pub(crate) stop_angle: Vec<Deg>,
    /// The slide's acceleration at the slide angle (mm/s2 | m/s2): μk = tan θ − a/(g cos θ).
    #[arg(long, allow_hyphen_values = true, value_parser = args::quantity::<MmPerS2>)]
    pub(crate) slide_acceleration: Option<MmPerS2>,
    /// `floor`: a strip of the fabric on the floor material, under its own weight (μ2, the
    /// pressure a wrinkle's foot carries); `pad`: a sled of the pad material on the fabric (μ1).
    #[arg(long, value_enum, default_value = "floor")]
    pub(crate) surface: Surface,
    /// Reading error of an angle (deg | rad; a phone's inclinometer: 0.5°).
    #[arg(long, default_value = "0.5deg", allow_hyphen_values = true, value_parser = args::quantity_or_zero::<Deg>)]
    pub(crate) angle_error: Deg,
    #[command(flatten)]
    pub(crate) into: MeasureInto,
}

#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub(crate) struct WeighArgs {
    /// The cut piece's mass (g | kg).
    #[arg(long, allow_hyphen_values = true, value_parser = args::quantity::<Grams>)]
    pub(crate) mass: Grams,
    /// The piece's area: its sides `10cm*10cm` (or `10cmx10cm`), or the area `100cm2` (mm2 |
    /// cm2 | m2).
    #[arg(long, allow_hyphen_values = true, value_parser = args::cut)]
    pub(crate) area: wipinch_mech::measure::Cut,
    /// The scale's reading error (g | kg; a kitchen scale: 0.1 g).
    #[arg(long, default_value = "0.1g", allow_hyphen_values = true, value_parser = args::quantity_or_zero::<Grams>)]
    pub(crate) scale_error: Grams,
    /// The ruler's reading error on each side (mm | cm | m).
    #[arg(long, default_value = "1mm", allow_hyphen_values = true, value_parser = args::quantity_or_zero::<Cm>)]
    pub(crate) length_error: Cm,
    /// A caliper's reading of a folded stack of `--layers` layers (mm | cm | m): the thickness.
    #[arg(long, allow_hyphen_values = true, value_parser = args::quantity::<Mm>, requires = "layers")]
    pub(crate) stack: Option<Mm>,
    /// Layers in `--stack` (1 to 1000).
    #[arg(long, requires = "stack", value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub(crate) layers: Option<u32>,
    /// The caliper's reading error (mm | cm | m).
    #[arg(long, default_value = "0.05mm", allow_hyphen_values = true, value_parser = args::quantity_or_zero::<Mm>)]
    pub(crate) caliper_error: Mm,
    #[command(flatten)]
    pub(crate) into: MeasureInto,
}

#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub(crate) struct PhotoArgs {
    /// The side photo (PNG, grey or colour): the strip dark on a light background or light on
    /// a dark one, the camera level and square to the strip.
    #[arg(value_name = "PHOTO.png")]
    pub(crate) photo: PathBuf,
    /// The photo's scale in the plane of the strip: `90px/cm` (px/mm | px/cm | px/m), from a
    /// ruler in the picture.
    #[arg(long, value_parser = args::px_per_cm)]
    pub(crate) scale: f64,
    /// Where the strip's centreline leaves the platform edge, in pixels: `COLUMN,ROW` (the
    /// strip overhangs to the right, rows count down).
    #[arg(long, value_name = "X,Y", value_parser = args::pixel)]
    pub(crate) edge: [f64; 2],
    /// Areal weight ρ (g/cm2 | kg/m2 | g/m2); default: the weighed ρ of the fabric in `--into`.
    #[arg(long, allow_hyphen_values = true, value_parser = args::quantity::<GfPerCm2>)]
    pub(crate) areal_weight: Option<GfPerCm2>,
    #[command(flatten)]
    pub(crate) into: MeasureInto,
}
