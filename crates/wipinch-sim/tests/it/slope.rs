//! A block on a slope of 0.115 with μ = 0.2, pushed along it by a high-friction pad: the case
//! where a contact solve that lags the normal forces is known to alternate between two active
//! sets (FrontISTR's frictional-contact work item 859; see `shared/notes/contact-solve.md`).
//! The slope is the floor with gravity tilted: `g cos θ` along −z and a load `m g sin θ` down
//! the slope on every node. The block is a stiff 10 mm strip under a pad face that covers it,
//! pressing with a set force; the pad drags it up (then down) the slope at a constant speed.
//!
//! Reference, written here from the statics of the block (Coulomb on the floor, inertia zero at
//! constant speed): the floor carries `N = F + W cos θ` and slides at `μ N` against the motion,
//! so the pad must supply `T = ±μ N + W sin θ` along +x (up the slope; ± the motion), while its own
//! friction capacity `μ_pad F` exceeds that by far, so the block sticks to it.

use crate::{EI, G, Q, face_pad, settings};
use wipinch_sim::rod::Rod;
use wipinch_sim::{Floor, PadControl, PadPose, World};

const SLOPE: f64 = 0.115;
const MU_FLOOR: f64 = 0.2;
const SEGMENTS: usize = 10;
const LENGTH_M: f64 = 0.010;
const T_M: f64 = 3e-4;
/// The pad's press \[N\]: about three times the block's weight.
const PRESS_N: f64 = 1e-3;
const SPEED_M_S: f64 = 0.01;
const H_S: f64 = 0.01;

fn pose(center_x_m: f64) -> PadPose {
    PadPose { center_x_m, bottom_z_m: T_M, control: PadControl::Force { press_n: PRESS_N } }
}

/// The block on the slope under the pad, at rest; and its weight \[N\].
fn block() -> (World, f64) {
    // A stiff block: a thousand times the handkerchief's bending rigidity.
    let rod = Rod::uniform(SEGMENTS, LENGTH_M, Q / G, 1e3 * EI, 500.0);
    let weight_n = rod.node_masses_kg().iter().sum::<f64>() * G;
    let (sin, cos) = (SLOPE.atan().sin(), SLOPE.atan().cos());
    let masses = rod.node_masses_kg().to_vec();
    let ds = LENGTH_M / SEGMENTS as f64;
    let q = (0..=SEGMENTS).flat_map(|k| [k as f64 * ds, 0.5 * T_M]).collect();
    let mut w = World::new(rod, q, T_M, G * cos);
    for (k, m) in masses.iter().enumerate() {
        w.set_load(2 * k, -m * G * sin);
    }
    w.set_floor(Some(Floor { mu_static: MU_FLOOR, mu_kinetic: MU_FLOOR, stribeck_m_s: 0.0 }));
    // A face 2 mm longer than the block, centred over it.
    w.add_pad(face_pad(LENGTH_M + 0.002, 0.0, pose(0.5 * LENGTH_M)));
    (w, weight_n)
}

/// Drags the block for 0.3 s along `dir` (±1) and checks every step from the second on
/// against the reference: the pad's tangential force, the floor's normal force, the block moving
/// with the pad, and few active-set passes (no alternation).
fn drag(dir: f64) {
    let (mut w, weight_n) = block();
    let (sin, cos) = (SLOPE.atan().sin(), SLOPE.atan().cos());
    let normal_n = PRESS_N + weight_n * cos;
    // The floor's friction against the motion, and the pad holding the weight along the slope.
    let expected_n = dir * MU_FLOOR * normal_n + weight_n * sin;
    let mut x_m = 0.5 * LENGTH_M;
    for step in 0..30 {
        x_m += dir * SPEED_M_S * H_S;
        let stats = w
            .step(H_S, &[pose(x_m)], &settings(60))
            .unwrap_or_else(|e| panic!("step {step} along {dir}: {e}"));
        assert!(stats.passes <= 4, "step {step} along {dir} took {} passes", stats.passes);
        if step == 0 {
            continue; // the step that starts the block moving carries its acceleration
        }
        let pad = w.pad_forces()[0];
        let floor_n: f64 = w.node_forces().iter().map(|f| f.floor_normal_n).sum();
        assert!(
            (pad.tangential_n - expected_n).abs() <= 1e-6 * expected_n.abs(),
            "step {step} along {dir}: the pad pushes with {} N, expected {expected_n} N",
            pad.tangential_n
        );
        assert!(
            (floor_n - normal_n).abs() <= 1e-9,
            "step {step}: the floor carries {floor_n} N, expected {normal_n} N"
        );
        assert!((pad.normal_n - PRESS_N).abs() <= 1e-9, "the pad presses {} N", pad.normal_n);
        // Stuck to the pad: the block's first node has moved exactly with it.
        let moved = w.positions()[0] - (x_m - 0.5 * LENGTH_M);
        assert!(moved.abs() <= 1e-12, "step {step}: the block lags the pad by {moved} m");
    }
    let r = w.contact_residual();
    assert!(r.coulomb_n <= 1e-9 && r.pull_n == 0.0, "{r:?}");
}

#[test]
fn a_block_pushed_up_a_slope_slides_at_the_floors_friction_plus_its_weight_along_it() {
    drag(1.0);
}

#[test]
fn a_block_pushed_down_a_slope_is_held_back_by_the_floors_friction_less_its_weight_along_it() {
    drag(-1.0);
}
