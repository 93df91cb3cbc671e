//! Linear algebra for the step solver: a symmetric banded matrix with its LDLᵀ factorisation,
//! and a general banded matrix with LU and partial pivoting.

pub mod band_lu;
pub mod banded;

pub use band_lu::{BandLu, Singular};
pub use banded::{Banded, NotPositiveDefinite};
