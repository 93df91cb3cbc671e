//! Integration tests of wipinch-mech against the paper (SPEC §3) and its own consistency.

mod catalogue;
mod paper;
mod properties;
mod taxonomy;
