//! Linear algebra for the step solver: a symmetric banded matrix and its LDLᵀ factorisation.

pub mod banded;

pub use banded::{Banded, NotPositiveDefinite};
