//! Integration tests of wipinch-mech against the paper (the paper's Tables 1, 3, 4) and its own consistency.

mod catalogue;
mod measure;
mod paper;
mod properties;
mod taxonomy;
