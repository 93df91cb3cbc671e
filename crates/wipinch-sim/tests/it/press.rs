//! The split of a force-controlled pad's press among the nodes under it.

use crate::{Q, face_pad, settings, straight};
use wipinch_sim::{Floor, PadControl, PadPose, World};

/// The light press \[N\].
const LIGHT_N: f64 = 1e-4;

/// The nodes under the pad below: its 10 mm face centred at 10 mm over 1 mm segments.
const UNDER: std::ops::RangeInclusive<usize> = 5..=15;

fn pose(press_n: f64) -> PadPose {
    PadPose { center_x_m: 0.010, bottom_z_m: 3e-4, control: PadControl::Force { press_n } }
}

/// A 40 mm handkerchief strip of 1 mm segments on the floor under a 10 mm pad face centred at
/// 10 mm, its right end pulled up by 1 mN.
fn pressed() -> World {
    let (segments, len, t) = (40, 0.040, 3e-4);
    let mut w = straight(segments, len, Q, 0.5 * t);
    w.set_floor(Some(Floor { mu_static: 1.07, mu_kinetic: 1.07, stribeck_m_s: 0.0 }));
    w.add_pad(face_pad(0.010, 0.0, pose(0.0)));
    w.set_load(2 * segments + 1, 1e-3);
    w
}

/// A light press leaves most nodes under the pad without a share (the pulled strip lifts the
/// pad's edge node harder than the whole force); a strong one that follows must give them one
/// again, though each step starts from the last step's split. The split is checked against its
/// rule from the forces the step reports: every node the floor still pushes on carries the same
/// share (the nodes are 1 mm apart), a node the floor does not push on at least that share, the
/// shares sum to the pad's force, and no surface pulls.
#[test]
fn a_node_left_without_a_share_of_the_press_gets_one_back_when_the_press_grows() {
    let mut w = pressed();
    for _ in 0..10 {
        w.step(0.01, &[pose(LIGHT_N)], &settings(60)).expect("the light press converges");
    }
    let unpressed = UNDER.filter(|&k| w.node_forces()[k].pad_normal_n == 0.0).count();
    assert!(unpressed >= 8, "the light press left only {unpressed} nodes without a share");
    // The nodes left with a share then hold the strip down with more than the pad's force:
    // reported as the over-press.
    let pushed: f64 = UNDER.map(|k| w.node_forces()[k].pad_normal_n).sum();
    let over = w.contact_residual().overpress_n;
    assert!(pushed > 2.0 * LIGHT_N, "the light pad pushed {pushed} N");
    assert!((over - (pushed - LIGHT_N)).abs() <= 1e-12, "over-press {over} N, pushed {pushed} N");
    let force = 0.1;
    w.step(0.01, &[pose(force)], &settings(60)).expect("the strong press converges");
    let nf = w.node_forces();
    let tol = 1e-9;
    let pushed: Vec<usize> = UNDER.filter(|&k| nf[k].floor_normal_n > tol).collect();
    assert!(pushed.len() >= 8, "the floor pushes on only {pushed:?}");
    let uniform = nf[pushed[0]].pad_normal_n;
    assert!(uniform > 0.0);
    for k in UNDER {
        let (share, floor) = (nf[k].pad_normal_n, nf[k].floor_normal_n);
        assert!(floor >= -tol, "node {k}: the floor pulls with {floor} N");
        if pushed.contains(&k) {
            assert!((share - uniform).abs() <= 1e-6 * force, "node {k}: {share} N vs {uniform} N");
        } else {
            assert!(share >= uniform - 1e-6 * force, "node {k}: {share} N below {uniform} N");
        }
    }
    let total: f64 = UNDER.map(|k| nf[k].pad_normal_n).sum();
    assert!((total - force).abs() <= 1e-6 * force, "the shares sum to {total} N, not {force} N");
    assert_eq!(w.contact_residual().pull_n, 0.0);
    assert_eq!(w.contact_residual().overpress_n, 0.0);
}
