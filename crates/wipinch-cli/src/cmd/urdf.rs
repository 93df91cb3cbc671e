//! `wipinch urdf`: the robot description of the SCARA arm and the hand, and the controllers of
//! ros2_control that run a plan on it.

use crate::cli::UrdfArgs;
use anyhow::Result;
use std::io::Write;

pub(crate) fn run(args: &UrdfArgs) -> Result<()> {
    let hand = super::plan::hand(args.hand.as_deref())?;
    super::OutputPlan::new([args.hand.as_deref()])
        .file("--out", args.out.as_deref())
        .file("--controllers", args.controllers.as_deref())
        .check()?;
    if let Some(path) = &args.controllers {
        let yaml = wipinch_hand::controllers_yaml(&hand);
        super::write_atomically("--controllers", path, yaml.as_bytes())?;
    }
    let text = wipinch_hand::to_urdf(&hand);
    match &args.out {
        Some(path) => super::write_atomically("--out", path, text.as_bytes()),
        None => Ok(std::io::stdout().lock().write_all(text.as_bytes())?),
    }
}
