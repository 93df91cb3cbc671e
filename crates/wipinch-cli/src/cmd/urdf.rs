//! `wipinch urdf`: the robot description of the SCARA arm and the hand.

use crate::cli::UrdfArgs;
use anyhow::Result;
use std::io::Write;

pub(crate) fn run(args: &UrdfArgs) -> Result<()> {
    let hand = super::plan::hand(args.hand.as_deref())?;
    super::OutputPlan::new([args.hand.as_deref()]).file("--out", args.out.as_deref()).check()?;
    let text = wipinch_hand::to_urdf(&hand);
    match &args.out {
        Some(path) => super::write_atomically("--out", path, text.as_bytes()),
        None => Ok(std::io::stdout().lock().write_all(text.as_bytes())?),
    }
}
