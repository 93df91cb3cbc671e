//! The phases of a pinch trial (the paper's §4, steps b–e), shared by the simulator, the planner, the
//! motion taxonomy and the reports.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A phase of the pinch trial, as the simulator runs it and a run file records it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    /// Both pads descend onto the cloth and press (step b).
    Press,
    /// Finger i moves toward finger j, which holds (step c, the wiping deformation).
    Wipe,
    /// Both pads move apart, still pressing (step d, opening the grippers); only in trials
    /// that open them.
    Open,
    /// Both pads lift (step e).
    Release,
    /// Nothing touches the cloth but the floor: does the wrinkle stand by itself?
    Settle,
    /// The blade slides in under the cloth from its free edge (step f); only in trials that
    /// pinch.
    Insert,
    /// The upper jaw closes on the cloth over the blade (step g).
    Close,
    /// The hand lifts the cloth in its jaws and holds it (step h).
    Lift,
}

impl Phase {
    /// Every phase, in the order a trial runs them.
    pub const ALL: [Self; 8] = [
        Self::Press,
        Self::Wipe,
        Self::Open,
        Self::Release,
        Self::Settle,
        Self::Insert,
        Self::Close,
        Self::Lift,
    ];

    /// The lower-case name written in tables and files (`"press"`, …).
    pub fn name(self) -> &'static str {
        match self {
            Self::Press => "press",
            Self::Wipe => "wipe",
            Self::Open => "open",
            Self::Release => "release",
            Self::Settle => "settle",
            Self::Insert => "insert",
            Self::Close => "close",
            Self::Lift => "lift",
        }
    }
}

impl fmt::Display for Phase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
