//! Integration tests of wipinch-mech against the paper (SPEC §3).
mod taxonomy;
