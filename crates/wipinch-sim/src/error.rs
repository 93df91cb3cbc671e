//! The simulator's error type.

use crate::world::StepError;
use wipinch_mech::{OutOfRange, Phase};

/// Everything that can go wrong in `wipinch-sim`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A scenario field or solver tunable is outside its allowed range.
    #[error("scenario field {0}")]
    OutOfRange(#[from] OutOfRange),
    /// The scenario TOML could not be parsed (syntax, unknown or missing key, wrong type).
    #[error("invalid scenario TOML: {message}")]
    ScenarioToml {
        /// The parser's message (names the key and the line).
        message: String,
    },
    /// The fabric could not be resolved or is invalid.
    #[error("scenario field `fabric`: {0}")]
    Fabric(#[from] wipinch_mech::Error),
    /// A step would not converge even at the smallest allowed step size.
    #[error(
        "simulation failed at t = {time_s:.6} s (phase {phase}) with step {step_s:.3e} s: {reason}"
    )]
    StepFailed {
        /// Simulated time at the start of the failing step \[s\].
        time_s: f64,
        /// Phase of the trial.
        phase: Phase,
        /// The last step size tried \[s\].
        step_s: f64,
        /// Why the last try failed.
        reason: StepError,
    },
    /// A run spent more work than any trial may ([`crate::trial::MAX_RUN_NODE_STEPS`]): its
    /// steps kept shrinking.
    #[error(
        "simulation stopped at t = {time_s:.6} s (phase {phase}): it took {node_steps:.2e} \
         node-steps, more than the {limit:.0e} a trial may (steps kept shrinking: try longer \
         segments or a stiffer fabric)"
    )]
    WorkExceeded {
        /// Simulated time when it stopped \[s\].
        time_s: f64,
        /// Phase of the trial.
        phase: Phase,
        /// Node-steps spent, retried steps included.
        node_steps: f64,
        /// The limit.
        limit: f64,
    },
    /// A run file could not be read (JSON syntax, unknown key, wrong format or version).
    #[error("invalid run file: {message}")]
    RunFile {
        /// What is wrong, naming the key.
        message: String,
    },
    /// Writing a run to its sink failed.
    #[error("writing the run failed: {0}")]
    Output(#[from] std::io::Error),
}
