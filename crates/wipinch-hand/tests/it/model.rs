use wipinch_hand::{Error, HandModel, JOINT_NAMES};

#[test]
fn the_embedded_hand_is_valid_and_an_empty_file_is_it() {
    let hand = HandModel::embedded();
    hand.validate().unwrap();
    assert_eq!(HandModel::from_toml("").unwrap(), hand);
    let names: Vec<_> = hand.joints().iter().map(|j| j.name).collect();
    assert_eq!(names, JOINT_NAMES);
}

#[test]
fn a_partial_file_overrides_only_its_keys() {
    let hand =
        HandModel::from_toml("[pad]\nmu1 = 1.5\n[gripper_i.vertical]\nmax_force_n = 4\n").unwrap();
    let base = HandModel::embedded();
    assert_eq!(hand.pad.mu1.0, 1.5);
    assert_eq!(hand.gripper_i.vertical.max_force.0, 4.0);
    assert_eq!(hand.gripper_i.vertical.upper, base.gripper_i.vertical.upper);
    assert_eq!(hand.arm, base.arm);
}

#[test]
fn bad_files_name_the_field_and_what_is_allowed() {
    let err = |text: &str| HandModel::from_toml(text).unwrap_err().to_string();
    let e = err("[pad]\nfriction = 2\n");
    assert!(e.contains("friction"), "{e}");
    let e = err("[gripper_j.horizontal]\nmax_speed_mm_s = -5\n");
    assert!(e.contains("gripper_j.horizontal.max_speed_mm_s") && e.contains("-5"), "{e}");
    let e = err("[arm.quill]\nlower_mm = 300\n");
    assert!(e.contains("arm.quill.upper_mm"), "{e}");
    let e = err("name = \"a b\"\n");
    assert!(e.contains("name"), "{e}");
    let e = err("[jaw]\ntip = \"wedge\"\n");
    assert!(e.contains("tip"), "the version-2 hand's jaw keys are refused: {e}");
    let e = err("[jaw]\nmu_cloth = -0.1\n");
    assert!(e.contains("jaw.mu_cloth"), "{e}");
    // A stroke longer than the blade would pull its tail out of the groove.
    let e = err("[jaw]\nlength_mm = 80\n");
    assert!(e.contains("jaw.extension.upper_mm") && e.contains("80"), "{e}");
    let e = err("[jaw.extension]\nlower_mm = -5\n");
    assert!(e.contains("jaw.extension.lower_mm"), "{e}");
    let e = err("[jaw]\nnose_radius_mm = 0.8\n");
    assert!(e.contains("jaw.nose_radius_mm"), "{e}");
    assert!(matches!(HandModel::from_toml("[pad"), Err(Error::Toml(_))));
    let e = err("[arm.elbow]\nlower_deg = 10\nupper_deg = 100\n");
    assert!(e.contains("arm.elbow"), "{e}");
}
