//! The blade (gripper i's jaw) and the near foot's window: the insertion condition of
//! `notes/jaw-insertion.md` at the note's two examples, evaluated by the planner's check and by
//! an independent evaluation written here (SI units, the forces themselves rather than the
//! note's length form); the forward kinematics of the default plan's trajectory (the blade never
//! below the table, nor inside the wrinkle's region or the cloth before (f)); the URDF's joints
//! against the trajectory's; and a foot longer than the blade reaches, refused.

use crate::request;
use wipinch_hand::{HandModel, JOINT_NAMES, Joints};
use wipinch_mech::units::{Cm, Deg, GfCm2PerCm, GfPerCm2, Mm, Mu};
use wipinch_plan::{CheckId, FootLimit, Plan, PlanRequest, StageId, plan};

/// gf → N.
const G: f64 = 9.80665e-3;

/// The note's condition 1 from the forces, in SI: a strip of width `w` (any: it cancels) with
/// EI = K′·w and weight per length q = ρ·w g; lifting the edge by t detaches
/// `a = (24·EI·t/q)^¼`, whose weight V = q·a/2 the bevel carries; the bevel pushes
/// H = V·tan(α + φj) horizontally, and the edge climbs if the near foot's friction on the table,
/// μt·q·L_f, holds it. Returns (H, μt·q·L_f) in N.
fn climb_forces_n(
    k_gf_cm: f64,
    rho_gf_cm2: f64,
    t_m: f64,
    bevel_rad: f64,
    mu_j: f64,
    mu_t: f64,
    foot_m: f64,
) -> (f64, f64) {
    let w_m = 0.03;
    let ei = k_gf_cm * G * 1e-4 * (w_m * 100.0); // gf·cm² → N·m²
    let q = rho_gf_cm2 * G * 1e4 * w_m; // gf/cm² × width → N/m
    let a = (24.0 * ei * t_m / q).powf(0.25);
    let v = q * a / 2.0;
    let h = v * (bevel_rad + mu_j.atan()).tan();
    (h, mu_t * q * foot_m)
}

/// The handkerchief with no safety margins, a blade of `bevel`, `mu_j` and 1 mm, the table's
/// `mu_t`, and the near foot fixed at `foot`.
fn note_case(bevel: Deg, mu_j: f64, mu_t: f64, foot: Cm) -> PlanRequest {
    let mut req = request();
    req.fabric.mu2_floor = Mu(mu_t);
    req.params.mu2_safety = 0.0;
    req.params.bending_safety = 0.0;
    req.params.near_foot = Some(foot);
    req.hand.jaw.bevel = bevel;
    req.hand.jaw.mu_cloth = Mu(mu_j);
    req.hand.jaw.thickness = Mm(1.0);
    req
}

/// The planner's verdict on condition 1, with its two sides \[cm\].
fn planners_climb(req: &PlanRequest) -> (bool, f64, f64) {
    let p = plan(req, 1).unwrap();
    let c = p.check(CheckId::BladeInsertion).unwrap();
    (c.ok, c.value, c.bound)
}

#[test]
fn the_notes_steel_blade_slides_under_and_its_rubbery_jaw_pushes_the_edge() {
    let (k, rho) = (0.043, 0.010);
    let one_in_15 = Deg((1.0f64 / 15.0).atan().to_degrees());
    // A steel blade, μj 0.3 with a 1:15 bevel, under the handkerchief's 1.5 cm foot: it climbs
    // with the note's margin of 2.6–4.8× over tables from μt 0.6 to 1.07.
    for (mu_t, ratio) in [(0.6, 2.69), (1.07, 4.79)] {
        let (h, hold) = climb_forces_n(k, rho, 1e-3, one_in_15.rad(), 0.3, mu_t, 0.015);
        assert!(((hold / h) - ratio).abs() < 0.01, "μt {mu_t}: {}", hold / h);
        let (ok, value, bound) = planners_climb(&note_case(one_in_15, 0.3, mu_t, Cm(1.5)));
        assert!(ok, "μt {mu_t}");
        assert!((value / bound - hold / h).abs() < 1e-9, "{value} / {bound} vs {}", hold / h);
    }
    // A rubbery jaw, μj 0.6 at 15°, on μt 0.6: the edge is pushed.
    let (h, hold) = climb_forces_n(k, rho, 1e-3, 15f64.to_radians(), 0.6, 0.6, 0.015);
    assert!(h > hold, "{h} {hold}");
    let (ok, value, bound) = planners_climb(&note_case(Deg(15.0), 0.6, 0.6, Cm(1.5)));
    assert!(!ok && value < bound);
    assert!((value / bound - hold / h).abs() < 1e-9);
}

#[test]
fn the_insertion_boundary_lies_where_the_forces_balance() {
    // For each case, under the note's 1.5 cm foot, the table's friction at which
    // H = μt·q·L_f, found by the independent forces (linear in μt); the planner's check flips
    // there, and its shortest foot is then that 1.5 cm.
    let one_in_15 = Deg((1.0f64 / 15.0).atan().to_degrees());
    let foot = Cm(1.5);
    for (bevel, mu_j) in [(one_in_15, 0.3), (Deg(15.0), 0.6)] {
        let (h, hold_per_mu) = climb_forces_n(0.043, 0.010, 1e-3, bevel.rad(), mu_j, 1.0, foot.m());
        let mu_t = h / hold_per_mu;
        let above = planners_climb(&note_case(bevel, mu_j, mu_t * 1.001, foot));
        let below = planners_climb(&note_case(bevel, mu_j, mu_t * 0.999, foot));
        assert!(above.0 && !below.0, "{bevel:?} μj {mu_j}: boundary at μt {mu_t}");
        let p = plan(&note_case(bevel, mu_j, mu_t, foot), 1).unwrap();
        let min = p.choices.near_foot.climbs_min;
        assert!((min.0 - foot.0).abs() < 1e-9, "{min:?}");
    }
    // The steel blade's boundary lies far below both tables of the note, the rubbery jaw's just
    // above μt 0.6 (the note: it fails there).
    let (h, hold) = climb_forces_n(0.043, 0.010, 1e-3, one_in_15.rad(), 0.3, 1.0, 0.015);
    assert!(h / hold < 0.25, "{}", h / hold);
    let (h, hold) = climb_forces_n(0.043, 0.010, 1e-3, 15f64.to_radians(), 0.6, 1.0, 0.015);
    assert!(h / hold > 0.6 && h / hold < 0.63, "{}", h / hold);
    // The library's closed forms agree with the forces too (the rubbery jaw's shortest foot on
    // μt 0.6).
    let a = wipinch_plan::detached_length(GfCm2PerCm(0.043), GfPerCm2(0.010), Cm(0.1));
    let min = wipinch_plan::min_near_foot_to_climb(Deg(15.0), Mu(0.6), Mu(0.6), a);
    let (h, hold_per_m) = climb_forces_n(0.043, 0.010, 1e-3, 15f64.to_radians(), 0.6, 0.6, 1.0);
    assert!((min.m() - h / hold_per_m).abs() < 1e-12);
}

/// Along the pinch direction from the edge point \[m\].
fn along(p: &Plan, point: [f64; 3]) -> f64 {
    let r = &p.request.pose;
    (point[0] - r.edge_m[0]) * r.yaw_rad.cos() + (point[1] - r.edge_m[1]) * r.yaw_rad.sin()
}

#[test]
fn the_blade_stays_out_of_the_wrinkle_and_the_cloth_until_it_slides_in_along_the_table() {
    let p = plan(&request(), 1).unwrap();
    assert!(p.feasible, "{:#?}", p.failures().collect::<Vec<_>>());
    let hand = HandModel::embedded();
    let (table, tc, eps) = (p.request.pose.edge_m[2], 0.3e-3, 1e-9);
    let half_pad = hand.pad.length.m() / 2.0;
    let t = p.trajectory.as_ref().unwrap();
    let stage = |id: StageId| p.stages.iter().find(|s| s.stage == id).unwrap();
    let fk =
        |k: usize| hand.forward(&Joints::from_array(t.points[k].positions[..].try_into().unwrap()));
    // (b)–(e): every point; the wrinkle's region lies between the pads' inner edges, from the
    // table up to where gripper j passes over it.
    let (from, to) = (stage(StageId::Press).points[0], stage(StageId::Lift).points[1]);
    let top = table + p.choices.j_pass_height.m();
    for k in from..=to {
        let h = fk(k);
        let (tip, tail) = (along(&p, h.jaw_tip_m), along(&p, h.jaw_tail_m));
        let region = (along(&p, h.pad_i_m) + half_pad, along(&p, h.pad_j_m) - half_pad);
        assert!(tail < tip);
        for z in [h.jaw_tip_m[2], h.jaw_tail_m[2]] {
            assert!(z >= table + tc - eps, "point {k}: the blade below the cloth's top, {z}");
            // Below the wrinkle's top, the blade must lie wholly outside the region.
            if z < top {
                assert!(tip <= region.0 + eps || tail >= region.1 - eps, "point {k}: {tip}");
            }
        }
        // Retracted: behind gripper i's pad altogether.
        assert!(tip <= along(&p, h.pad_i_m) - half_pad + eps, "point {k}");
    }
    // (f)–(h): never below the table; wherever its tip is past the free edge, over the cloth's
    // near foot, the blade is above the cloth or on the table under it, never in the cloth's
    // layer; and where gripper i sits lower than the cloth's top, it is behind the edge.
    let open =
        hand.forward(&Joints::from_array(stage(StageId::Open).set_points[..].try_into().unwrap()));
    let c = &p.choices;
    let edge = c.pinch_length.m() - c.finger_gap.m() - p.request.params.open_distance.m();
    let lift_off = along(&p, open.pad_i_m) + half_pad;
    for k in stage(StageId::Insert).points[0]..t.points.len() {
        let h = fk(k);
        assert!(h.jaw_tip_m[2] >= table - eps && h.pad_i_m[2] >= table - eps, "point {k}");
        let z = h.jaw_tip_m[2] - table;
        if along(&p, h.jaw_tip_m) > edge - eps && k <= stage(StageId::Pinch).points[1] {
            assert!(z < eps || z > tc - eps, "point {k}: the blade in the cloth, {z}");
        }
        if z < tc - eps {
            assert!(along(&p, h.pad_i_m) + half_pad <= edge - 2e-3 + eps, "point {k}");
        }
    }
    // The slide ends past the lift-off point, in the tunnel: L_f of cloth lay over the blade.
    let f = hand
        .forward(&Joints::from_array(stage(StageId::Insert).set_points[..].try_into().unwrap()));
    assert!(along(&p, f.jaw_tip_m) > lift_off + hand.pad.length.m());
    assert!((lift_off - edge - c.near_foot.length.m()).abs() < eps);
}

#[test]
fn the_urdfs_movable_joints_are_the_trajectorys() {
    let p = plan(&request(), 1).unwrap();
    let robot = urdf_rs::read_from_string(&wipinch_hand::to_urdf(&p.request.hand)).unwrap();
    let mut movable: Vec<&str> = robot
        .joints
        .iter()
        .filter(|j| !matches!(j.joint_type, urdf_rs::JointType::Fixed))
        .map(|j| j.name.as_str())
        .collect();
    let mut names: Vec<&str> =
        p.trajectory.as_ref().unwrap().joint_names.iter().map(String::as_str).collect();
    assert_eq!(names, JOINT_NAMES);
    movable.sort_unstable();
    names.sort_unstable();
    assert_eq!(movable, names);
}

#[test]
fn a_foot_longer_than_the_blade_reaches_is_refused_with_that_reason_and_the_fixes() {
    // A 60 mm stroke reaches past 60 − 10 (pad) − 2 (edge clearance) − 15 (the tip into the
    // tunnel) = 33 mm of foot; the handkerchief's wrinkle needs 53.9 mm.
    let mut req = request();
    req.hand.jaw.extension.upper = Mm(60.0);
    req.hand.jaw.length = Mm(70.0);
    req.force = true;
    let p = plan(&req, 1).unwrap();
    assert!(!p.feasible && p.trajectory.is_none(), "no trajectory, even forced");
    let reach = p.check(CheckId::BladeReach).unwrap();
    assert!(!reach.ok && reach.detail.contains("longer than"), "{reach:?}");
    let f = &p.choices.near_foot;
    assert_eq!(f.binding, FootLimit::Reach);
    assert!((f.reach_max.0 - 3.3).abs() < 1e-9 && f.binding_margin.0 < 0.0, "{f:?}");
    // The foot stays what the wrinkle needs (Eq. 14 at the margins), and the fix is the stroke
    // that reaches past it: 60 mm + (L_f − 33 mm).
    assert!(
        (f.length.0 - f.stands_min.0).abs() < 1e-12 && p.check(CheckId::NearFootStands).unwrap().ok
    );
    let stroke = (60.0 + (f.length.0 - 3.3) * 10.0).ceil();
    assert!(
        reach.fixes.iter().any(|x| x.contains(&format!("a {stroke:.0} mm stroke"))),
        "{reach:?}"
    );
    assert!(reach.fixes.iter().any(|x| x.contains("no placement works")), "{reach:?}");
    // That blade makes the plan.
    req.hand.jaw.extension.upper = Mm(stroke);
    req.hand.jaw.length = Mm(stroke);
    assert!(plan(&req, 1).unwrap().check(CheckId::BladeReach).unwrap().ok);
    // With the embedded blade, a foot fixed too long is refused, and a window is offered.
    let mut req = request();
    req.params.near_foot = Some(Cm(9.0));
    let p = plan(&req, 1).unwrap();
    let reach = p.check(CheckId::BladeReach).unwrap();
    assert!(
        !reach.ok && reach.fixes.iter().any(|x| x.contains("pinch nearer the edge")),
        "{reach:?}"
    );
    // Unfixed, the planner's rule (twice Eq. 14's L_c, within the strip: 7.5 cm) fits, and the
    // binding limit is the reach.
    let p = plan(&request(), 1).unwrap();
    let f = &p.choices.near_foot;
    assert!((f.length.0 - 7.5).abs() < 1e-9, "{f:?}");
    assert_eq!(f.binding, FootLimit::Reach);
    assert!((f.binding_margin.0 - (f.reach_max.0 - 7.5)).abs() < 1e-12);
}

/// Condition 2 in closed form, recomputed here: the pad's static friction on the near foot,
/// μ1·F, against what the blade drags while it slides under it, μj·(F + W) + P, with W the cloth
/// on the blade (the foot and 15 mm into the tunnel, the fabric's width) and P the plan's
/// buckling load. The default press holds with room; a press below the bound is refused with
/// the press that would hold; a blade that grips more than the pad can hold at no press.
#[test]
fn the_foot_press_holds_the_near_foot_against_the_blades_drag_or_is_refused() {
    use wipinch_mech::units::Newtons;
    let p = plan(&request(), 1).unwrap();
    let held = p.check(CheckId::FootHeld).unwrap();
    let (c, f) = (&p.choices, &p.request.fabric.fabric);
    let gf = |n: f64| n / 9.80665e-3;
    let weight = f.areal_weight.0 * f.width.0 * (c.near_foot.length.0 + 1.5);
    let drag = 0.3 * (gf(0.05) + weight) + c.buckling_load.0;
    assert!((held.value - 2.07 * gf(0.05)).abs() < 1e-9 && (held.bound - drag).abs() < 1e-9);
    assert!(held.ok && p.feasible, "{held:?}");
    // The press that just holds: (μj W + P)/(μ1 − μj).
    let needed = (0.3 * weight + c.buckling_load.0) / (2.07 - 0.3) * 9.80665e-3;
    let mut req = request();
    req.params.foot_press = Newtons(0.9 * needed);
    let p = plan(&req, 1).unwrap();
    let held = p.check(CheckId::FootHeld).unwrap();
    assert!(!held.ok && !p.feasible, "{held:?}");
    assert!(held.fixes[0].contains(&format!("{needed:.4} N")), "{:?}", held.fixes);
    req.hand.jaw.mu_cloth = Mu(2.5);
    let p = plan(&req, 1).unwrap();
    let held = p.check(CheckId::FootHeld).unwrap();
    assert!(!held.ok && held.fixes[0].contains("μj < μ1"), "{held:?}");
}
