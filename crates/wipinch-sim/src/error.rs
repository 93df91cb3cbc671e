//! The simulator's error type.

/// Everything that can go wrong in `wipinch-sim`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A scenario field is outside its allowed range.
    #[error("scenario field `{field}` = {value} is not allowed: it must be {allowed}")]
    OutOfRange {
        /// The TOML key (dotted path).
        field: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed, in words.
        allowed: String,
    },
    /// The scenario TOML could not be parsed (syntax, unknown or missing key, wrong type).
    #[error("invalid scenario TOML: {message}")]
    ScenarioToml {
        /// The parser's message (names the key and the line).
        message: String,
    },
    /// The fabric could not be resolved.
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
        phase: &'static str,
        /// The last step size tried \[s\].
        step_s: f64,
        /// Why the last try failed.
        reason: String,
    },
}
