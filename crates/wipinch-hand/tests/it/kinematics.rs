use proptest::prelude::*;
use std::f64::consts::PI;
use wipinch_hand::{ArmJoints, Elbow, Error, FlangePose, HandModel, Joints};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// The angle difference wrapped into (−π, π].
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    if d > PI { d - 2.0 * PI } else { d }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, rng_seed: proptest::test_runner::RngSeed::Fixed(15), ..ProptestConfig::default() })]

    /// IK then FK gives the pose back, for every pose the arm can reach with either elbow.
    #[test]
    fn fk_of_ik_is_the_identity(r in 0.06f64..0.449, phi in -PI..PI, z in 0.1f64..0.3, yaw in -PI..PI) {
        let hand = HandModel::embedded();
        let pose = FlangePose { x_m: r * phi.cos(), y_m: r * phi.sin(), z_m: z, yaw_rad: yaw };
        for elbow in [Elbow::Left, Elbow::Right] {
            match hand.arm.inverse(&pose, elbow) {
                Ok(q) => {
                    hand.arm.check(&q).unwrap();
                    prop_assert_eq!(q.elbow_rad >= 0.0, elbow == Elbow::Left);
                    let back = hand.arm.forward(&q);
                    prop_assert!(close(back.x_m, pose.x_m, 1e-12) && close(back.y_m, pose.y_m, 1e-12));
                    prop_assert!(close(back.z_m, pose.z_m, 1e-15));
                    prop_assert!(angle_diff(back.yaw_rad, yaw).abs() < 1e-12);
                }
                // Only a joint limit may refuse a pose inside the annulus.
                Err(e) => prop_assert!(matches!(e, Error::JointLimit { .. }), "{e}"),
            }
        }
    }

    /// FK then IK with the same elbow gives the joints back (the wrist up to a turn).
    #[test]
    fn ik_of_fk_is_the_identity(t1 in -2.2f64..2.2, t2 in 0.05f64..2.5, sign in prop::bool::ANY, q in 0.0f64..0.2, t4 in -6.0f64..6.0) {
        let hand = HandModel::embedded();
        let t2 = if sign { t2 } else { -t2 };
        let joints = ArmJoints { shoulder_rad: t1, elbow_rad: t2, quill_m: q, wrist_rad: t4 };
        let elbow = if sign { Elbow::Left } else { Elbow::Right };
        let back = hand.arm.inverse(&hand.arm.forward(&joints), elbow).unwrap();
        prop_assert!(close(back.shoulder_rad, t1, 1e-9) && close(back.elbow_rad, t2, 1e-9));
        prop_assert!(close(back.quill_m, q, 1e-15));
        prop_assert!(angle_diff(back.wrist_rad, t4).abs() < 1e-9);
    }
}

#[test]
fn out_of_reach_and_out_of_limits_are_named() {
    let hand = HandModel::embedded();
    let far = FlangePose { x_m: 0.5, y_m: 0.0, z_m: 0.2, yaw_rad: 0.0 };
    let e = hand.arm.inverse(&far, Elbow::Left).unwrap_err();
    assert!(matches!(e, Error::Unreachable { max_m, .. } if close(max_m, 0.45, 1e-12)), "{e}");
    let near = FlangePose { x_m: 0.01, y_m: 0.0, z_m: 0.2, yaw_rad: 0.0 };
    assert!(matches!(hand.arm.inverse(&near, Elbow::Left), Err(Error::Unreachable { .. })));
    // Below the quill's stroke: the flange 20 cm under the table.
    let low = FlangePose { x_m: 0.3, y_m: 0.0, z_m: -0.2, yaw_rad: 0.0 };
    let e = hand.arm.inverse(&low, Elbow::Left).unwrap_err().to_string();
    assert!(e.contains("arm_quill_joint") && e.contains("500.000 mm"), "{e}");
    // Behind the robot (x < 0 on its axis) the shoulder's ±130° cannot turn there.
    let behind = FlangePose { x_m: -0.4, y_m: 0.0, z_m: 0.2, yaw_rad: 0.0 };
    let e = hand.arm.inverse_any(&behind, Elbow::Left).unwrap_err().to_string();
    assert!(e.contains("arm_shoulder_joint"), "{e}");
}

#[test]
fn the_pads_and_the_jaw_sit_where_the_geometry_says() {
    let hand = HandModel::embedded();
    let q = Joints::from_array([0.3, -0.6, 0.05, 0.2, -0.03, 0.01, 0.03, 0.02, 0.04]);
    let p = hand.forward(&q);
    let yaw = 0.3 - 0.6 + 0.2;
    let flange = hand.arm.forward(&q.arm);
    assert!(close(p.flange.yaw_rad, yaw, 1e-15));
    // The pads are L = 6 cm apart along the hand's x axis, at their own heights.
    let d = [p.pad_j_m[0] - p.pad_i_m[0], p.pad_j_m[1] - p.pad_i_m[1]];
    assert!(close(d[0], 0.06 * yaw.cos(), 1e-12) && close(d[1], 0.06 * yaw.sin(), 1e-12));
    assert!(close(p.pad_i_m[2], flange.z_m - 0.08 - 0.01, 1e-12));
    assert!(close(p.pad_j_m[2], flange.z_m - 0.08 - 0.02, 1e-12));
    // The blade tip is its joint's 40 mm ahead of pad i's outer edge (half a pad behind its
    // centre), the tail a blade's 120 mm behind the tip, both in the pad face's plane.
    let ahead = |pt: [f64; 3]| {
        ((pt[0] - p.pad_i_m[0]) * yaw.cos() + (pt[1] - p.pad_i_m[1]) * yaw.sin(), pt[2])
    };
    let (tip, tip_z) = ahead(p.jaw_tip_m);
    let (tail, tail_z) = ahead(p.jaw_tail_m);
    assert!(close(tip, -0.005 + 0.04, 1e-12) && close(tail, tip - 0.12, 1e-12), "{tip} {tail}");
    assert!(close(tip_z, p.pad_i_m[2], 1e-15) && close(tail_z, p.pad_i_m[2], 1e-15));
    hand.check(&q).unwrap();
    let mut bad = q;
    bad.hand.j_vertical_m = 0.07;
    let e = hand.check(&bad).unwrap_err().to_string();
    assert!(e.contains("hand_j_vertical_joint") && e.contains("70.000 mm"), "{e}");
    let mut bad = q;
    bad.hand.i_blade_m = 0.115;
    let e = hand.check(&bad).unwrap_err().to_string();
    assert!(e.contains("hand_i_blade_joint") && e.contains("115.000 mm"), "{e}");
}
