//! Integration tests of wipinch-percept: accuracy against the generator's ground truth.

mod accuracy;
mod cantilever;
mod robustness;
mod view_limits;
