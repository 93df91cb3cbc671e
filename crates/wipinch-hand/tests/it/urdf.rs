//! The URDF read back by `urdf-rs`, and its kinematic chain walked with a transform written
//! here (rotation about or translation along each joint's axis, from its origin): the pads land
//! where the crate's own forward kinematics puts them.

use std::collections::HashMap;
use wipinch_hand::{HandModel, JOINT_NAMES, JointKind, Joints, to_urdf};

type Mat = [[f64; 3]; 3];

fn mul(a: &Mat, b: &Mat) -> Mat {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn apply(a: &Mat, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2])
}

/// Rodrigues' rotation by `angle` about the unit `axis`.
fn rotation(axis: [f64; 3], angle: f64) -> Mat {
    let (s, c) = angle.sin_cos();
    let [x, y, z] = axis;
    [
        [c + x * x * (1.0 - c), x * y * (1.0 - c) - z * s, x * z * (1.0 - c) + y * s],
        [y * x * (1.0 - c) + z * s, c + y * y * (1.0 - c), y * z * (1.0 - c) - x * s],
        [z * x * (1.0 - c) - y * s, z * y * (1.0 - c) + x * s, c + z * z * (1.0 - c)],
    ]
}

/// The position of `link`'s origin in base_link for the joint positions `q` (by name).
fn link_origin(robot: &urdf_rs::Robot, link: &str, q: &HashMap<&str, f64>) -> [f64; 3] {
    let mut chain = Vec::new();
    let mut at = link.to_string();
    while let Some(j) = robot.joints.iter().find(|j| j.child.link == at) {
        chain.push(j);
        at = j.parent.link.clone();
    }
    assert_eq!(at, "base_link");
    let (mut r, mut p): (Mat, [f64; 3]) =
        ([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], [0.0; 3]);
    for j in chain.iter().rev() {
        assert_eq!(*j.origin.rpy, [0.0; 3]);
        let o = apply(&r, *j.origin.xyz);
        p = [p[0] + o[0], p[1] + o[1], p[2] + o[2]];
        let v = q.get(j.name.as_str()).copied().unwrap_or(0.0);
        let axis = *j.axis.xyz;
        match j.joint_type {
            urdf_rs::JointType::Revolute => r = mul(&r, &rotation(axis, v)),
            urdf_rs::JointType::Prismatic => {
                let d = apply(&r, axis.map(|a| a * v));
                p = [p[0] + d[0], p[1] + d[1], p[2] + d[2]];
            }
            urdf_rs::JointType::Fixed => {}
            ref other => panic!("unexpected joint type {other:?}"),
        }
    }
    p
}

#[test]
fn the_urdf_reads_back_with_the_models_joints_limits_and_boxes() {
    let hand = HandModel::embedded();
    let robot = urdf_rs::read_from_string(&to_urdf(&hand)).unwrap();
    assert_eq!(robot.name, "wipinch-hand");
    for limits in hand.joints() {
        let j = robot.joints.iter().find(|j| j.name == limits.name).expect(limits.name);
        let kind = match j.joint_type {
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            ref t => panic!("{}: {t:?}", limits.name),
        };
        assert_eq!(kind, limits.kind);
        assert_eq!(j.limit.lower, limits.lower);
        assert_eq!(j.limit.upper, limits.upper);
        assert_eq!(j.limit.velocity, limits.velocity);
        assert_eq!(j.limit.effort, limits.effort);
    }
    let boxes = |name: &str| {
        let link = robot.links.iter().find(|l| l.name == name).expect(name);
        link.collision
            .iter()
            .map(|c| match &c.geometry {
                urdf_rs::Geometry::Box { size } => **size,
                g => panic!("{name}: {g:?}"),
            })
            .collect::<Vec<_>>()
    };
    // Each finger: rod and fingertip with pad face 10 × 20 mm; the blade is a link of its own,
    // 120 × 10 × 1 mm, on a prismatic joint along the hand's x axis, a child of gripper i's finger.
    let i = boxes("hand_i_finger");
    assert_eq!(i.len(), 2);
    assert!(i.contains(&[0.01, 0.02, 0.01]), "{i:?}");
    assert_eq!(boxes("hand_j_finger").len(), 2);
    assert_eq!(boxes("hand_i_blade"), [[0.12, 0.01, 0.001]]);
    let blade = robot.joints.iter().find(|j| j.name == "hand_i_blade_joint").unwrap();
    assert_eq!((blade.parent.link.as_str(), *blade.axis.xyz), ("hand_i_finger", [1.0, 0.0, 0.0]));
    // Every movable joint of the URDF is a trajectory joint, in number and by name.
    let movable: Vec<&str> = robot
        .joints
        .iter()
        .filter(|j| !matches!(j.joint_type, urdf_rs::JointType::Fixed))
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(movable.len(), JOINT_NAMES.len());
    assert!(JOINT_NAMES.iter().all(|n| movable.contains(n)), "{movable:?}");
}

#[test]
fn walking_the_urdf_puts_the_pads_where_the_forward_kinematics_does() {
    let hand = HandModel::embedded();
    let robot = urdf_rs::read_from_string(&to_urdf(&hand)).unwrap();
    for q in [
        [0.0; 9],
        [0.4, -1.1, 0.12, 2.5, -0.05, 0.02, 0.04, 0.03, 0.0],
        [-2.0, 2.4, 0.2, -6.0, 0.02, 0.0, -0.02, 0.04, 0.07],
    ] {
        let named: HashMap<&str, f64> = JOINT_NAMES.iter().copied().zip(q).collect();
        let p = hand.forward(&Joints::from_array(q));
        for (link, want) in
            [("hand_i_pad", p.pad_i_m), ("hand_j_pad", p.pad_j_m), ("hand_i_jaw_tip", p.jaw_tip_m)]
        {
            let got = link_origin(&robot, link, &named);
            for k in 0..3 {
                assert!((got[k] - want[k]).abs() < 1e-12, "{link} at {q:?}: {got:?} vs {want:?}");
            }
        }
    }
}

/// The inertia tensor about the centre of mass of a uniform solid over `boxes` (centre, size),
/// by summing a fine grid of point masses: an independent reference for the URDF's inertials.
fn grid_inertia(boxes: &[([f64; 3], [f64; 3])], kg: f64) -> ([f64; 3], [[f64; 3]; 3]) {
    let n = 40;
    let mut points = Vec::new();
    for (c, s) in boxes {
        let cell = s[0] * s[1] * s[2] / (n * n * n) as f64;
        for a in 0..n {
            for b in 0..n {
                for d in 0..n {
                    let f = |k: usize, i: usize| c[k] + s[k] * ((i as f64 + 0.5) / n as f64 - 0.5);
                    points.push(([f(0, a), f(1, b), f(2, d)], cell));
                }
            }
        }
    }
    let volume: f64 = points.iter().map(|p| p.1).sum();
    let mut com = [0.0; 3];
    for (p, v) in &points {
        for k in 0..3 {
            com[k] += p[k] * v / volume;
        }
    }
    let mut i = [[0.0; 3]; 3];
    for (p, v) in &points {
        let m = kg * v / volume;
        let d = [p[0] - com[0], p[1] - com[1], p[2] - com[2]];
        let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        for r in 0..3 {
            for q in 0..3 {
                i[r][q] += m * (if r == q { d2 } else { 0.0 } - d[r] * d[q]);
            }
        }
    }
    (com, i)
}

#[test]
fn every_moving_link_has_an_inertial_that_a_solid_over_its_boxes_has_and_every_visual_a_material() {
    let hand = HandModel::embedded();
    let robot = urdf_rs::read_from_string(&to_urdf(&hand)).unwrap();
    let defined: Vec<&str> = robot.materials.iter().map(|m| m.name.as_str()).collect();
    let frames = ["base_link", "hand_i_pad", "hand_j_pad", "hand_i_jaw_tip"];
    for link in &robot.links {
        for v in &link.visual {
            let m = v.material.as_ref().unwrap_or_else(|| panic!("{}: no material", link.name));
            assert!(defined.contains(&m.name.as_str()), "{}: {}", link.name, m.name);
        }
        if frames.contains(&link.name.as_str()) {
            continue;
        }
        let inertial = &link.inertial;
        let i = &inertial.inertia;
        let (ixx, iyy, izz) = (i.ixx, i.iyy, i.izz);
        assert!(inertial.mass.value > 0.0, "{}", link.name);
        // Positive and physical: each principal sum at least the third (here axis-aligned).
        assert!(ixx > 0.0 && iyy > 0.0 && izz > 0.0, "{}", link.name);
        assert!(ixx + iyy >= izz && iyy + izz >= ixx && ixx + izz >= iyy, "{}", link.name);
        // The tensor is the one of a uniform solid over the link's boxes (a carriage has none:
        // a 30 × 30 × 20 mm box).
        let boxes: Vec<([f64; 3], [f64; 3])> = link
            .collision
            .iter()
            .map(|c| match &c.geometry {
                urdf_rs::Geometry::Box { size } => (*c.origin.xyz, **size),
                g => panic!("{g:?}"),
            })
            .collect();
        let boxes =
            if boxes.is_empty() { vec![(*inertial.origin.xyz, [0.03, 0.03, 0.02])] } else { boxes };
        let (com, want) = grid_inertia(&boxes, inertial.mass.value);
        for (got, want) in inertial.origin.xyz.iter().zip(com) {
            assert!((got - want).abs() < 1e-9, "{} centre", link.name);
        }
        let got = [[i.ixx, i.ixy, i.ixz], [i.ixy, i.iyy, i.iyz], [i.ixz, i.iyz, i.izz]];
        let scale = ixx.max(iyy).max(izz);
        for r in 0..3 {
            for q in 0..3 {
                assert!((got[r][q] - want[r][q]).abs() < 2e-3 * scale, "{} I[{r}][{q}]", link.name);
            }
        }
    }
    // The fingers weigh hand.toml's m1.
    let finger = robot.links.iter().find(|l| l.name == "hand_i_finger").unwrap();
    assert_eq!(finger.inertial.mass.value, 0.05);
}

#[test]
fn the_ros2_control_block_and_the_controllers_name_every_joint_with_the_exports_interfaces() {
    let hand = HandModel::embedded();
    let urdf = to_urdf(&hand);
    let block = &urdf[urdf.find("<ros2_control").unwrap()..urdf.find("</ros2_control>").unwrap()];
    for (k, limits) in hand.joints().iter().enumerate() {
        let at = block.find(&format!(r#"<joint name="{}">"#, limits.name)).expect(limits.name);
        let joint = &block[at..at + block[at..].find("</joint>").unwrap()];
        assert!(joint.contains(r#"<command_interface name="position">"#), "{joint}");
        assert!(joint.contains(&format!(r#"<param name="max">{}</param>"#, limits.upper)));
        assert_eq!(joint.contains(r#"<command_interface name="effort">"#), k >= 4, "{joint}");
        for state in ["position", "velocity", "effort"] {
            assert!(joint.contains(&format!(r#"<state_interface name="{state}""#)), "{joint}");
        }
    }
    let yaml = wipinch_hand::controllers_yaml(&hand);
    let jtc = &yaml[yaml.find("\njoint_trajectory_controller:").unwrap()..];
    let listed: Vec<&str> = jtc
        .lines()
        .skip_while(|l| !l.contains("joints:"))
        .skip(1)
        .map_while(|l| l.trim().strip_prefix("- "))
        .collect();
    assert_eq!(listed, JOINT_NAMES);
    assert!(jtc.contains("command_interfaces: [position]\n"), "{jtc}");
    assert!(yaml.contains("joint: hand_j_vertical_joint") && yaml.contains("allow_stalling: true"));
}
