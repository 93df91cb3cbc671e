//! The command line as given (clap derive); `cmd::*` validates it into library configurations.

use crate::args;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use wipinch_mech::units::{Cm, Gf, GfCm2PerCm, GfPerCm2, Grams, Mu};

/// Plan, simulate and check single-arm fabric pinching by wiping deformation.
#[derive(Debug, Parser)]
#[command(name = "wipinch", version, about, max_term_width = 100)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Debug, Subcommand)]
pub(crate) enum Command {
    /// List the embedded fabric catalogue (the paper's specimens).
    Fabrics(FabricsArgs),
    /// Can this fabric be pinched with this hand? The paper's Eqs. 6–17 with margins.
    Analyze(AnalyzeArgs),
    /// Simulate the pinch trial (press, wipe, release, settle): does a wrinkle form and stand?
    Simulate(SimulateArgs),
}

#[derive(Debug, Args)]
pub(crate) struct FabricsArgs {
    /// Print JSON instead of a table.
    #[arg(long)]
    pub(crate) json: bool,
}

/// Which fabric, from the catalogue or a TOML file, with per-property overrides.
#[derive(Debug, Args)]
pub(crate) struct FabricArgs {
    /// Catalogue fabric name (see `wipinch fabrics`).
    #[arg(long, value_name = "NAME", conflicts_with = "fabric_file")]
    pub(crate) fabric: Option<String>,
    /// A TOML file with one [[fabric]] table in the catalogue's schema.
    #[arg(long, value_name = "PATH")]
    pub(crate) fabric_file: Option<PathBuf>,
    /// Override μ1, pad–fabric static friction (> 0).
    #[arg(long, value_parser = args::mu)]
    pub(crate) mu1: Option<Mu>,
    /// Override μ2, fabric–floor static friction (> 0).
    #[arg(long, value_parser = args::mu)]
    pub(crate) mu2: Option<Mu>,
    /// Override areal weight ρ (g/cm2 | kg/m2 | g/m2).
    #[arg(long, value_parser = args::quantity::<GfPerCm2>)]
    pub(crate) areal_weight: Option<GfPerCm2>,
    /// Override bending rigidity per width K′ (gf*cm2/cm).
    #[arg(long, value_parser = args::quantity::<GfCm2PerCm>)]
    pub(crate) bending_rigidity: Option<GfCm2PerCm>,
    /// Override strip width (mm | cm | m).
    #[arg(long, value_parser = args::quantity::<Cm>)]
    pub(crate) width: Option<Cm>,
}

#[derive(Debug, Args)]
pub(crate) struct AnalyzeArgs {
    #[command(flatten)]
    pub(crate) fabric: FabricArgs,
    /// Pinch length L, the initial finger distance (mm | cm | m).
    #[arg(long, default_value = "6cm", value_parser = args::quantity::<Cm>)]
    pub(crate) pinch_length: Cm,
    /// Available strip length along the pinch direction; adds the Eq. 15 verdict and margin.
    #[arg(long, value_parser = args::quantity::<Cm>)]
    pub(crate) strip_length: Option<Cm>,
    /// Finger mass m1, each finger (g | kg). Not in the paper; 50 g is a light gripper finger.
    #[arg(long, default_value = "50g", value_parser = args::quantity::<Grams>)]
    pub(crate) finger_mass: Grams,
    /// Extra pressing force F_N of the moving finger, beyond its weight (gf | mN | N); default 0.
    #[arg(long, value_parser = args::quantity::<Gf>)]
    pub(crate) press_force: Option<Gf>,
    /// Extra pressing force F_Nj of the holding finger, beyond its weight (gf | mN | N); default 0.
    #[arg(long, value_parser = args::quantity::<Gf>)]
    pub(crate) hold_force: Option<Gf>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub(crate) json: bool,
}

#[derive(Debug, Args)]
pub(crate) struct SimulateArgs {
    /// Scenario TOML (schema: crates/wipinch-sim/scenarios/default.toml); default: the paper's.
    #[arg(value_name = "SCENARIO.toml")]
    pub(crate) scenario: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) fabric: FabricArgs,
    /// Override the strip length L_e (mm | cm | m).
    #[arg(long, value_parser = args::quantity::<Cm>)]
    pub(crate) strip_length: Option<Cm>,
    /// Override the pinch length L, the initial pad distance (mm | cm | m).
    #[arg(long, value_parser = args::quantity::<Cm>)]
    pub(crate) pinch_length: Option<Cm>,
    /// Override the travel L − l of the moving finger (mm | cm | m).
    #[arg(long, value_parser = args::quantity::<Cm>)]
    pub(crate) finger_travel: Option<Cm>,
    /// Override the segment length of the discretisation (mm | cm | m).
    #[arg(long, value_parser = args::quantity::<Cm>)]
    pub(crate) segment_length: Option<Cm>,
    /// Print one JSON object (the outcome) instead of a summary.
    #[arg(long)]
    pub(crate) json: bool,
    /// Write the full run (scenario, outcome, frames every 0.02 s) as JSON to this file.
    #[arg(long, value_name = "PATH")]
    pub(crate) out: Option<PathBuf>,
}
