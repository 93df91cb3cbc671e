//! # wipinch-sim
//!
//! A planar (x–z) simulator of a fabric strip on a table, pressed and dragged by two rigid flat
//! finger pads: does a wrinkle form under wiping deformation, and does it keep standing after
//! release (the paper's §3, §4)?
//!
//! - The strip is a discrete elastic rod ([`rod`]): nearly inextensible, bending from the
//!   turning angle at each interior node, gravity, lumped masses.
//! - Each time step is a backward-Euler energy minimisation (`solver`) solved by Newton with
//!   a line search on a hand-written banded LDLᵀ ([`linalg::banded`]); where kinetic friction
//!   follows the solution's own normal force, on the non-symmetric Jacobian: that LDLᵀ plus
//!   the few rows the friction adds ([`linalg::row_update`]).
//! - Contact is hard (bounds on single degrees of freedom) and friction is exact Coulomb
//!   friction by an active-set stick/slip/separation loop per node ([`world`]): a node in stick
//!   does not move relative to its surface at all.
//! - [`trial`] runs the strip under a [`PadTrajectory`] (the paper's press → wipe → release →
//!   settle is [`PinchMotion`]) with adaptive steps, handing every state to a [`RunObserver`].
//! - [`run_file`] is the simulator's contract with its readers: the typed, versioned
//!   [`RunFile`], written as the run goes ([`RunFileWriter`]) and read back through the same
//!   type.
//! - [`sweep`] runs Monte Carlo sweeps of trials with scattered parameters (seeded per trial,
//!   parallel, in a deterministic order) and tables their success rates.
//! - [`convergence`] runs a trial again at half its segment length and at half its step
//!   limits and says whether the verdict holds.
//!
//! The fingertips are rigid rectangles (a frictional bottom face, frictionless sides and top;
//! they do not rotate). Each step reports how far its forces are from Coulomb's law, from
//! pushing-only surfaces and from non-penetration ([`ContactResidual`], also in the outcome and
//! the run file). The strip's layers keep a thickness apart (self-contact, on by default).
//! Known limitations: contact with the fingertips' corners is an experimental option, off by
//! default; the verdict of a trial near its μ2 threshold can change with the
//! resolution ([`convergence`] checks a given trial; `docs/studies/` has the measured tables).
//!
//! ```no_run
//! use wipinch_mech::units::Mm;
//! use wipinch_sim::{Scenario, SimParams, run_outcome};
//! let mut scenario = Scenario::default(); // the paper's handkerchief, L = 6 cm, l = 3 cm
//! scenario.strip.segment_length = Mm(2.0);
//! let outcome = run_outcome(&scenario, &SimParams::default())?;
//! assert!(outcome.formed && outcome.stands);
//! # Ok::<(), wipinch_sim::Error>(())
//! ```
#![warn(missing_docs)]
// Numeric kernels index several arrays by the same degree of freedom; index loops read clearer.
#![allow(clippy::needless_range_loop)]

pub mod convergence;
pub mod criterion;
pub mod energy;
mod error;
pub mod experiments;
pub mod linalg;
pub mod model;
pub mod pinch;
pub mod rod;
pub mod run_file;
pub mod scenario;
pub mod search;
pub(crate) mod solver;
pub mod sweep;
pub mod trial;
pub mod world;

pub use error::Error;
pub use pinch::{PinchFailure, PinchOutcome, PinchSpec};
pub use run_file::{
    Frame, FramePad, FramePlate, Record, RunFile, RunFileWriter, RunHeader, StepState,
};
pub use scenario::{Control, Scenario, SimParams};
pub use trial::{
    Discard, Outcome, PadTrajectory, PinchMotion, RunObserver, ShapeOutcome, Stage,
    check_work_bound, run, run_outcome, simulate, simulate_with, strip_rod,
};
pub use wipinch_mech::Phase;
pub use world::{
    ContactResidual, ContactState, Floor, NodeForces, Pad, PadControl, PadPose, Plate, PlatePose,
    PlateShape, StepError, StepSettings, World, stribeck_mu,
};
