//! Integration tests of wipinch-sim: each physics check against an independent reference
//! computed in the test (closed forms, elliptic integrals, a shooting solution).

mod adhesion;
mod arch;
mod balance;
mod buckling;
mod contact;
mod convergence;
mod corners;
mod criterion;
mod enumeration;
mod extremes;
mod friction;
mod hysteresis;
mod insertion;
mod measure;
mod pinch;
mod press;
mod run_file;
mod self_contact;
mod settle;
mod slope;
mod statics;
mod trial;

use wipinch_sim::rod::Rod;
use wipinch_sim::{Pad, PadPose, StepSettings, World};

/// The handkerchief strip (the paper's Tables 1, 3, 4): EI = K′·w [N·m²] and weight per length q = ρ·w [N/m].
pub(crate) const EI: f64 = 0.043 * 3.0 * 9.80665e-3 * 1e-4;
pub(crate) const Q: f64 = 0.010 * 3.0 * 9.80665e-3 * 1e2;
pub(crate) const G: f64 = 9.80665;

pub(crate) fn settings(max_newton_iterations: usize) -> StepSettings {
    StepSettings { max_newton_iterations, force_tol_n: 1e-11, max_passes: 60 }
}

/// A straight strip of `segments` segments from `x0` along +x at height `z`.
pub(crate) fn straight(segments: usize, length_m: f64, weight_per_len: f64, z: f64) -> World {
    let rod = Rod::uniform(segments, length_m, weight_per_len / G, EI, 500.0);
    let ds = length_m / segments as f64;
    let q = (0..=segments).flat_map(|k| [k as f64 * ds, z]).collect();
    World::new(rod, q, 3e-4, G)
}

/// A fingertip's bottom face alone (no body), `length_m` long, with the paper's μ1 = 2.07 and
/// no Stribeck drop.
pub(crate) fn face_pad(length_m: f64, adhesion_n_per_m: f64, pose: PadPose) -> Pad {
    Pad {
        length_m,
        height_m: 0.0,
        mu_static: 2.07,
        mu_kinetic: 2.07,
        stribeck_m_s: 0.0,
        adhesion_n_per_m,
        pose,
    }
}
