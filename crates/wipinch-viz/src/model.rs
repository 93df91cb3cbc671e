//! The model panel: the physics a run, a plan's trial or a sweep ran with — bending (elastic or
//! hysteretic), friction (kinetic equal to static, or below it with its Stribeck law), the stand
//! criteria, the fabric in the paper's units, the strip's discretisation and the solver's
//! tunables — read from the scenario its run file, plan or sweep spec holds, so the panel is
//! never a second copy of a fact.

use crate::encode::sig;
use serde::Serialize;
use wipinch_mech::Specimen;
use wipinch_mech::units::{Mu, Quantity};
use wipinch_sim::model::Model;
use wipinch_sim::sweep::SweepSpec;
use wipinch_sim::{Control, Scenario, SimParams};

/// One parameter as the panel shows it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Param {
    /// What it is, with the paper's symbol (`K′ bending rigidity`).
    pub name: String,
    /// Its value, in `unit`, to four significant digits; or a word (`none`, `force`).
    pub value: String,
    /// The unit (empty for a ratio or a word).
    pub unit: String,
    /// Where it is set: the scenario TOML key (`friction.kinetic_over_static`), or how it
    /// follows from others.
    pub key: String,
}

/// A titled group of parameters.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ParamGroup {
    /// `model`, `fabric: handkerchief`, …
    pub title: String,
    /// Its parameters.
    pub rows: Vec<Param>,
}

/// The panel.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ModelView {
    /// The physics ([`Model::of`]).
    pub kind: Model,
    /// One line: the bending, the friction and the stand criterion.
    pub summary: String,
    /// The parameters, by group.
    pub groups: Vec<ParamGroup>,
}

/// A number to four significant digits, in exponent form outside 1e-3 to 1e5.
fn num(x: f64) -> String {
    let v = sig(x);
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) { format!("{v:e}") } else { format!("{v}") }
}

/// A quantity's paper unit as printed (`gf*cm2/cm` → `gf·cm²/cm`).
fn unit_of<Q: Quantity>() -> String {
    Q::UNITS[0].0.replace("cm2", "cm²").replace("m2", "m²").replace('*', "·")
}

fn q<Q: Quantity>(name: &str, x: Q, key: &str) -> Param {
    Param { name: name.into(), value: num(x.paper()), unit: unit_of::<Q>(), key: key.into() }
}

fn plain(name: &str, value: impl Into<String>, key: &str) -> Param {
    with_unit(name, value, "", key)
}

fn with_unit(name: &str, value: impl Into<String>, unit: &str, key: &str) -> Param {
    Param { name: name.into(), value: value.into(), unit: unit.into(), key: key.into() }
}

fn mu(name: &str, m: Mu, key: &str) -> Param {
    plain(name, num(m.0), key)
}

fn group(title: impl Into<String>, rows: Vec<Param>) -> ParamGroup {
    ParamGroup { title: title.into(), rows }
}

/// The kinetic coefficient's row: the scenario's own, else μs × μk/μs.
fn kinetic_row(name: &str, value: Mu, own: Option<Mu>, key: &str, stat: &str) -> Param {
    match own {
        Some(_) => mu(name, value, key),
        None => mu(name, value, &format!("{stat} × friction.kinetic_over_static")),
    }
}

/// The physics: bending, friction, criteria (and the strip's variation where it has one),
/// under `title`.
fn physics(title: String, sc: &Scenario) -> ParamGroup {
    let (f, b, fr, cr) = (&sc.fabric.fabric, &sc.bending, &sc.friction, &sc.criteria);
    let mut rows = Vec::new();
    match sc.bending_hysteresis() {
        None => rows.push(plain(
            "bending",
            "elastic",
            "no fabric.bending_hysteresis_gf_cm_per_cm nor bending.hysteresis_over_rigidity_per_cm",
        )),
        Some(two_hb) => {
            rows.push(plain(
                "bending",
                "hysteretic",
                "fabric.bending_hysteresis_gf_cm_per_cm or bending.hysteresis_over_rigidity_per_cm",
            ));
            let key = match f.bending_hysteresis {
                Some(_) => "fabric.bending_hysteresis_gf_cm_per_cm (measured)",
                None => "bending.hysteresis_over_rigidity_per_cm × K′",
            };
            rows.push(q("2HB bending hysteresis", two_hb, key));
            if f.bending_hysteresis.is_none()
                && let Some(r) = b.hysteresis_ratio
            {
                rows.push(q("2HB/B", r, "bending.hysteresis_over_rigidity_per_cm"));
            }
            rows.push(q(
                "κ_y yield curvature",
                b.yield_curvature,
                "bending.yield_curvature_per_cm",
            ));
        }
    }
    let ratio = fr.kinetic_over_static.unwrap_or(1.0);
    let ratio_key = match fr.kinetic_over_static {
        Some(_) => "friction.kinetic_over_static",
        None => "friction.kinetic_over_static (default 1: kinetic = static)",
    };
    rows.push(plain("μk/μs", num(ratio), ratio_key));
    rows.push(kinetic_row(
        "μ1 kinetic, pad–fabric",
        sc.mu1_kinetic(),
        fr.mu1_kinetic,
        "friction.mu1_kinetic",
        "μ1",
    ));
    rows.push(kinetic_row(
        "μ2 kinetic, fabric–floor",
        sc.mu2_kinetic(),
        fr.mu2_kinetic,
        "friction.mu2_kinetic",
        "μ2",
    ));
    rows.push(match fr.stribeck_velocity {
        Some(v) => q("v_s Stribeck velocity", v, "friction.stribeck_velocity_mm_s"),
        None => {
            plain("v_s Stribeck velocity", "none: a sharp drop", "friction.stribeck_velocity_mm_s")
        }
    });
    rows.push(q(
        "min wrinkle height (formed)",
        cr.min_wrinkle_height,
        "criteria.min_wrinkle_height_mm",
    ));
    rows.push(plain(
        "min height kept (stands)",
        num(cr.min_height_kept),
        "criteria.min_height_kept",
    ));
    rows.push(q(
        "max end slip after release (stands)",
        cr.max_end_slip,
        "criteria.max_end_slip_mm",
    ));
    let va = &sc.variation;
    if !va.is_uniform() {
        rows.push(plain(
            "K′ CV along the strip",
            num(va.bending_rigidity_cv),
            "variation.bending_rigidity_cv",
        ));
        rows.push(plain(
            "ρ CV along the strip",
            num(va.areal_weight_cv),
            "variation.areal_weight_cv",
        ));
        rows.push(q(
            "variation correlation length",
            va.correlation_length,
            "variation.correlation_length_cm",
        ));
        rows.push(plain("variation seed", va.seed.to_string(), "variation.seed"));
    }
    group(title, rows)
}

/// The one line under the panel's heading.
fn summary(sc: &Scenario) -> String {
    let bending = match sc.bending_hysteresis() {
        None => "elastic bending".to_owned(),
        Some(h) => format!(
            "bending hysteresis 2HB = {} {} (κ_y = {} {})",
            num(h.0),
            unit_of::<wipinch_mech::units::GfCmPerCm>(),
            num(sc.bending.yield_curvature.0),
            unit_of::<wipinch_mech::units::PerCm>()
        ),
    };
    let kinetic_below_static =
        sc.mu1_kinetic() < sc.fabric.mu1_pad || sc.mu2_kinetic() < sc.fabric.mu2_floor;
    let friction = if kinetic_below_static {
        let drop = match sc.friction.stribeck_velocity {
            Some(v) => format!("through a Stribeck law, v_s = {} mm/s", num(v.0)),
            None => "sharply".to_owned(),
        };
        format!(
            "kinetic friction below static (μ1 {} → {}, μ2 {} → {}, falling {drop})",
            num(sc.fabric.mu1_pad.0),
            num(sc.mu1_kinetic().0),
            num(sc.fabric.mu2_floor.0),
            num(sc.mu2_kinetic().0)
        )
    } else {
        "Coulomb friction, kinetic = static".to_owned()
    };
    format!(
        "{bending}; {friction}; stands if it keeps {} % of its height and no end slides more \
         than {} mm after release",
        num(100.0 * sc.criteria.min_height_kept),
        num(sc.criteria.max_end_slip.0)
    )
}

/// The fabric in the catalogue's schema, in the paper's units.
fn fabric(sp: &Specimen) -> ParamGroup {
    let f = &sp.fabric;
    let mut rows = vec![
        q("ρ areal weight", f.areal_weight, "fabric.areal_weight_g_per_cm2"),
        q("K′ bending rigidity", f.bending_rigidity, "fabric.bending_rigidity_gf_cm2_per_cm"),
        q("w width", f.width, "fabric.width_cm"),
        mu("μ1 static, pad–fabric", sp.mu1_pad, "fabric.mu1_pad"),
        mu("μ2 static, fabric–floor", sp.mu2_floor, "fabric.mu2_floor"),
    ];
    if let Some(t) = f.thickness {
        rows.push(q("t thickness", t, "fabric.thickness_mm"));
    }
    if let Some(k) = f.kes_friction {
        rows.push(mu("KES friction (MIU)", k, "fabric.kes_friction"));
    }
    if let Some(h) = f.bending_hysteresis {
        rows.push(q("2HB (measured)", h, "fabric.bending_hysteresis_gf_cm_per_cm"));
    }
    if !f.source.is_empty() {
        rows.push(plain("source", f.source.clone(), "fabric.source"));
    }
    group(format!("fabric: {}", f.name), rows)
}

/// The fingers; with `lengths`, also the pinch length and the travel (a sweep sets them per
/// cell).
fn fingers(sc: &Scenario, lengths: bool) -> Vec<Param> {
    let fi = &sc.fingers;
    let mut rows = Vec::new();
    if lengths {
        rows.push(q("L pinch length", fi.pinch_length, "fingers.pinch_length_cm"));
        rows.push(q("L − l travel of finger i", fi.travel, "fingers.travel_cm"));
        rows.push(q("l gap after the wipe", sc.finger_gap(), "L − travel"));
    }
    let control = match fi.control {
        Control::Force => "force",
        Control::Position => "position",
    };
    rows.extend([
        q("pad length", fi.pad_length, "fingers.pad_length_mm"),
        q("fingertip height", fi.pad_height, "fingers.pad_height_mm"),
        q("m1 finger mass", fi.mass, "fingers.mass_g"),
        plain("vertical control", control, "fingers.control"),
        q("F_N extra press of finger i", fi.press_force, "fingers.press_force_gf"),
        q("F_Nj extra press of finger j", fi.hold_force, "fingers.hold_force_gf"),
        q("pad adhesion", fi.pad_adhesion, "fingers.pad_adhesion_pa"),
    ]);
    rows
}

fn motion(sc: &Scenario) -> ParamGroup {
    let mo = &sc.motion;
    group(
        "motion",
        vec![
            q("approach height", mo.approach_height, "motion.approach_height_mm"),
            q("press speed", mo.press_speed, "motion.press_speed_cm_s"),
            q("press hold", mo.press_hold, "motion.press_hold_s"),
            q("wipe speed", mo.wipe_speed, "motion.wipe_speed_cm_s"),
            q("opening (d)", mo.open_distance, "motion.open_distance_mm"),
            q("release speed", mo.release_speed, "motion.release_speed_cm_s"),
            q("lift height", mo.lift_height, "motion.lift_height_cm"),
            q("settle", mo.settle, "motion.settle_s"),
        ],
    )
}

fn solver(sc: &Scenario, p: &SimParams) -> ParamGroup {
    group(
        "discretisation and solver",
        vec![
            q("segment length", sc.strip.segment_length, "strip.segment_length_mm"),
            q("t strip thickness", sc.thickness(), "strip.thickness_mm, else the fabric's"),
            q("seed ripple", sc.strip.seed_bump, "strip.seed_bump_mm"),
            with_unit("EA axial stiffness", num(p.axial_stiffness_n), "N", "sim.axial_stiffness_n"),
            with_unit("largest step", num(p.max_step_s), "s", "sim.max_step_s"),
            q("release lift per step", p.release_lift_per_step, "sim.release_lift_per_step_mm"),
            with_unit("force tolerance", num(p.force_tol_n), "N", "sim.force_tol_n"),
        ],
    )
}

impl ModelView {
    /// The panel of one trial: the scenario `sc` a run file or a plan holds, run with `params`.
    pub fn of_trial(sc: &Scenario, params: &SimParams) -> Self {
        let mut strip = vec![
            q("L_e strip length", sc.strip.length, "strip.length_cm"),
            q("strip offset", sc.strip.offset, "strip.offset_cm"),
        ];
        strip.extend(fingers(sc, true));
        Self {
            kind: Model::of(sc),
            summary: summary(sc),
            groups: vec![
                physics("model".into(), sc),
                fabric(&sc.fabric),
                group("strip and fingers", strip),
                motion(sc),
                solver(sc, params),
            ],
        }
    }

    /// The panel of a sweep: the physics of its trials (its base scenario with each fabric, as
    /// [`SweepSpec::nominal`] builds a cell's; the kind and the summary are the first
    /// fabric's), each fabric, the grid and the scatter its trials draw.
    pub fn of_sweep(spec: &SweepSpec) -> Self {
        let list = |v: &[wipinch_mech::units::Cm]| {
            v.iter().map(|c| num(c.0)).collect::<Vec<_>>().join(", ")
        };
        // Each fabric's nominal scenario, at the grid's first cell of that fabric.
        let per_fabric =
            spec.pinch_lengths.len() * spec.finger_gaps.len() * spec.strip_lengths.len();
        let nominal: Vec<Scenario> = match per_fabric {
            0 => Vec::new(),
            n => (0..spec.fabrics.len()).map(|k| spec.nominal(&spec.cell(k * n))).collect(),
        };
        let sc = nominal.first().unwrap_or(&spec.base);
        let u = &spec.uncertainty;
        let mut groups = Vec::new();
        for (n, f) in nominal.iter().zip(&spec.fabrics) {
            let title = if nominal.len() == 1 {
                "model".to_owned()
            } else {
                format!("model, {}", f.fabric.name)
            };
            groups.push(physics(title, n));
            groups.push(fabric(f));
        }
        groups.push(group(
            "grid",
            vec![
                with_unit("L pinch lengths", list(&spec.pinch_lengths), "cm", "pinch_lengths_cm"),
                with_unit("l gaps after the wipe", list(&spec.finger_gaps), "cm", "finger_gaps_cm"),
                with_unit("L_e strip lengths", list(&spec.strip_lengths), "cm", "strip_lengths_cm"),
                plain("trials per cell", spec.trials.to_string(), "trials"),
                plain("seed", spec.seed.to_string(), "seed"),
            ],
        ));
        groups.push(group(
            "scatter between trials",
            vec![
                plain("μ2 CV", num(u.cv_mu2), "uncertainty.cv_mu2"),
                plain("μ1 CV", num(u.cv_mu1), "uncertainty.cv_mu1"),
                plain("K′ CV", num(u.cv_bending_rigidity), "uncertainty.cv_bending_rigidity"),
                plain("ρ CV", num(u.cv_areal_weight), "uncertainty.cv_areal_weight"),
                q(
                    "finger placement SD",
                    u.finger_placement_sd,
                    "uncertainty.finger_placement_sd_mm",
                ),
                q("strip cut SD", u.strip_cut_sd, "uncertainty.strip_cut_sd_mm"),
            ],
        ));
        groups.push(group("fingers", fingers(sc, false)));
        groups.push(motion(sc));
        groups.push(solver(sc, &spec.params));
        Self { kind: Model::of(sc), summary: summary(sc), groups }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_four_digits_and_units_print_as_the_paper_writes_them() {
        assert_eq!(num(0.043), "0.043");
        assert_eq!(num(2.07 * 0.9), "1.863");
        assert_eq!(num(1e-9), "1e-9");
        assert_eq!(unit_of::<wipinch_mech::units::GfCm2PerCm>(), "gf·cm²/cm");
        assert_eq!(unit_of::<wipinch_mech::units::GfPerCm2>(), "g/cm²");
    }
}
