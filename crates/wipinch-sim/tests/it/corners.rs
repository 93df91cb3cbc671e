//! Contact between the fingertips' corners and the strip's segments (`fingers.corner_contact`),
//! checked from the run file alone: the distance from every corner in play to every segment's
//! centreline, the corner forces' direction, and the energy books they enter.

use wipinch_mech::Catalogue;
use wipinch_mech::units::{Cm, Mm, Mu};
use wipinch_sim::energy::energy_budget;
use wipinch_sim::{PadControl, RunFile, Scenario, SimParams, run};

/// A trial of the handkerchief with 1 mm segments: the short wipe whose segments cut the
/// lifting fingertips' corners by up to `t/2` without corner contact (10 cm strip, 1 cm of
/// travel, μ2 = 1.28), or the default trial (20 cm, 3 cm, μ2 = 1.07).
fn trial(short: bool, corner_contact: bool) -> RunFile {
    let mut sc = Scenario {
        fabric: Catalogue::embedded().get("handkerchief").unwrap().clone(),
        ..Scenario::default()
    };
    if short {
        sc.fabric.mu2_floor = Mu(1.28);
        sc.strip.length = Cm(10.0);
        sc.fingers.travel = Cm(1.0);
    }
    sc.strip.segment_length = Mm(1.0);
    sc.fingers.corner_contact = corner_contact;
    run(&sc, &SimParams::default()).unwrap()
}

/// The least clearance over the release and settle steps between a segment's centreline and
/// a lifting fingertip's bottom corner, less `t/2` \[m\] (negative: the segment cuts the
/// corner), recomputed from the nodes and pad poses of the step records.
fn least_corner_clearance_m(r: &RunFile) -> f64 {
    let sc = &r.scenario;
    let (half_pad, half_t) = (0.5 * sc.fingers.pad_length.m(), 0.5 * sc.thickness().m());
    let mut least = f64::INFINITY;
    for s in r.steps() {
        for pad in s.pads.iter().filter(|p| p.control == PadControl::Position) {
            for dx in [-half_pad, half_pad] {
                let c = [pad.center_m[0] + dx, pad.center_m[1]];
                for w in s.nodes_m.windows(2) {
                    let (a, b) = (w[0], w[1]);
                    let (ex, ez) = (b[0] - a[0], b[1] - a[1]);
                    let u = (((c[0] - a[0]) * ex + (c[1] - a[1]) * ez) / (ex * ex + ez * ez))
                        .clamp(0.0, 1.0);
                    let d = (c[0] - a[0] - u * ex).hypot(c[1] - a[1] - u * ez);
                    least = least.min(d - half_t);
                }
            }
        }
    }
    least
}

#[test]
fn segments_keep_half_the_thickness_from_the_lifting_fingertips_corners() {
    let t = 0.3e-3;
    for short in [true, false] {
        let cut = least_corner_clearance_m(&trial(short, false));
        assert!(cut < -0.3 * t, "without corner contact the segments cut a corner: {cut:e} m");
        let with = trial(short, true);
        let clearance = least_corner_clearance_m(&with);
        assert!(clearance >= -1e-9, "corner contact keeps t/2 to 1 nm: {clearance:e} m");
        // The corners pushed, and their forces (in the face forces) do the work the books need.
        let pushed = with.steps().any(|s| s.face_forces_n.iter().any(|f| f[1] < -1e-6));
        assert!(pushed, "a bottom corner pushed some node down");
        let r = with.outcome.max_contact_residual;
        assert!(r.pull_n <= 1e-9 && r.penetration_m <= 1e-9, "{r:?}");
        let budget = energy_budget(&with).unwrap();
        assert!(
            budget.imbalance_j.abs() <= 1e-6 * budget.scale_j,
            "energy balance with corner forces: {budget:?}"
        );
    }
}
