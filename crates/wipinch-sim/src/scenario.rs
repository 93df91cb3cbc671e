//! The pinch scenario (every physical parameter, with explicit units in the key names) and the
//! solver tunables.
//!
//! # Scenario TOML schema
//!
//! Every key is optional; a missing key takes the paper's value (the default scenario is the
//! handkerchief buckling experiment: strip 20 cm × 3 cm centred under the fingers, L = 6 cm,
//! l = 3 cm, speeds 1 cm/s). Unknown keys are rejected. Units are part of the key names.
//!
//! ```toml
//! fabric = "handkerchief"          # a catalogue name (`wipinch fabrics`), or an inline table:
//! # \[fabric\]
//! # name = "my-cotton"
//! # areal_weight_g_per_cm2 = 0.010
//! # bending_rigidity_gf_cm2_per_cm = 0.043
//! # width_cm = 3.0
//! # mu1_pad = 2.07
//! # mu2_floor = 1.07
//!
//! [strip]
//! length_cm = 20.0                 # L_e, > pinch length + pad length
//! thickness_mm = 0.3               # t, > 0
//! offset_cm = 0.0                  # strip centre minus the midpoint of the fingers
//! segment_length_mm = 1.0          # discretisation, ≤ pad_length/2
//! seed_bump_mm = 1.0               # initial ripple between the pads, ≥ 0
//!
//! [fingers]
//! pinch_length_cm = 6.0            # L, initial distance of the pad centres
//! travel_cm = 3.0                  # L − l, how far finger i moves toward finger j
//! pad_length_mm = 10.0             # flat pad face length
//! mass_g = 50.0                    # m1, each finger
//! control = "force"                # "force" (press with m1·g + F) or "position" (touch only)
//! press_force_gf = 0.0             # F_N, extra pressing force of the moving finger i, ≥ 0
//! hold_force_gf = 0.0              # F_Nj, extra pressing force of the holding finger j, ≥ 0
//!
//! [friction]
//! mu1_kinetic = 2.07               # pad–fabric kinetic coefficient (default: μ1 static)
//! mu2_kinetic = 1.07               # fabric–floor kinetic coefficient (default: μ2 static)
//!
//! [motion]
//! approach_height_mm = 0.0         # pads start this high above the cloth, ≥ 0
//! press_speed_cm_s = 1.0           # descent speed
//! press_hold_s = 0.2               # pressing before the wipe starts, ≥ 0
//! wipe_speed_cm_s = 1.0            # speed of finger i
//! release_speed_cm_s = 1.0         # lift speed of both pads
//! lift_height_cm = 1.0             # how high the pads lift
//! settle_s = 1.0                   # time after the lift, ≥ 0
//!
//! [criteria]
//! min_wrinkle_height_mm = 3.0      # "formed": peak height before release at least this
//! min_height_kept = 0.5            # "stands": keeps this fraction of that height …
//! max_end_slip_mm = 2.0            # … and no strip end slides more than this after release
//! ```

use crate::Error;
use serde::{Deserialize, Deserializer, Serialize};
use wipinch_mech::units::{Cm, GfCm2PerCm, GfPerCm2, Mu};
use wipinch_mech::{Catalogue, Fabric, Specimen};

/// The fabric: a catalogue name or inline properties.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum FabricSpec {
    /// A name in the embedded catalogue.
    Catalogue(String),
    /// Properties given in the scenario.
    Inline(InlineFabric),
}

/// Fabric properties given inline, in the catalogue's units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InlineFabric {
    /// A name for reports.
    #[serde(default = "custom_name")]
    pub name: String,
    /// ρ, weight per area [g/cm², read as gf/cm²].
    pub areal_weight_g_per_cm2: f64,
    /// K′, KES bending rigidity per width [gf·cm²/cm].
    pub bending_rigidity_gf_cm2_per_cm: f64,
    /// Strip width w \[cm\].
    pub width_cm: f64,
    /// μ1, static friction pad–fabric.
    pub mu1_pad: f64,
    /// μ2, static friction fabric–floor.
    pub mu2_floor: f64,
}

fn custom_name() -> String {
    "custom".into()
}

impl InlineFabric {
    /// The inline form of a specimen.
    pub fn from_specimen(s: &Specimen) -> Self {
        Self {
            name: s.fabric.name.clone(),
            areal_weight_g_per_cm2: s.fabric.areal_weight.0,
            bending_rigidity_gf_cm2_per_cm: s.fabric.bending_rigidity.0,
            width_cm: s.fabric.width.0,
            mu1_pad: s.mu1_pad.0,
            mu2_floor: s.mu2_floor.0,
        }
    }
}

impl<'de> Deserialize<'de> for FabricSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        // Dispatch by hand so that a bad inline table gets the inner, key-naming message.
        let value = toml::Value::deserialize(d)?;
        match value {
            toml::Value::String(name) => Ok(Self::Catalogue(name)),
            toml::Value::Table(t) => InlineFabric::deserialize(toml::Value::Table(t))
                .map(Self::Inline)
                .map_err(|e| serde::de::Error::custom(format!("in [fabric]: {}", e.message()))),
            other => Err(serde::de::Error::custom(format!(
                "`fabric` must be a catalogue name or a table, found {}",
                other.type_str()
            ))),
        }
    }
}

impl Default for FabricSpec {
    fn default() -> Self {
        Self::Catalogue("handkerchief".into())
    }
}

/// The strip and its discretisation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StripSpec {
    /// Total strip length L_e \[cm\]. Default 20 cm: the paper's buckling experiments.
    pub length_cm: f64,
    /// Thickness t \[mm\]. Default 0.3 mm, a cotton handkerchief.
    pub thickness_mm: f64,
    /// Strip centre minus the midpoint of the fingers \[cm\]. Default 0: centred (paper).
    pub offset_cm: f64,
    /// Segment length \[mm\]. Default 1 mm: ≈16 segments per bending length of the handkerchief,
    /// converged to < 1 % in peak height.
    pub segment_length_mm: f64,
    /// Height of an initial cosine ripple of the cloth between the pads \[mm\]. Default 1 mm. A
    /// heavy strip lying perfectly flat on a rigid floor cannot lift off under any compression
    /// (its weight makes the flat state a constrained minimum), so a real wrinkle always starts
    /// from such a ripple.
    pub seed_bump_mm: f64,
}

impl Default for StripSpec {
    fn default() -> Self {
        Self {
            length_cm: 20.0,
            thickness_mm: 0.3,
            offset_cm: 0.0,
            segment_length_mm: 1.0,
            seed_bump_mm: 1.0,
        }
    }
}

/// How the fingers are driven vertically while in contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Control {
    /// The pad rests on the cloth and presses with its weight plus the extra force.
    Force,
    /// The pad is held at the height where it just touches the cloth (no squeeze).
    Position,
}

/// The two fingers (i moves, j holds).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FingerSpec {
    /// L, initial distance between the pad centres \[cm\]. Default 6 cm (paper).
    pub pinch_length_cm: f64,
    /// L − l, travel of finger i toward finger j \[cm\]. Default 3 cm (paper: l = 3 cm).
    pub travel_cm: f64,
    /// Length of each flat pad face \[mm\]. Default 10 mm, a small silicone pad.
    pub pad_length_mm: f64,
    /// m1, mass of each finger \[g\]. Default 50 g, a light gripper finger (the paper gives none).
    pub mass_g: f64,
    /// Vertical control while in contact. Default force (the paper presses with the finger).
    pub control: Control,
    /// F_N, extra pressing force of finger i \[gf\]. Default 0: its weight only (paper).
    pub press_force_gf: f64,
    /// F_Nj, extra pressing force of finger j \[gf\]. Default 0: its weight only (paper).
    pub hold_force_gf: f64,
}

impl Default for FingerSpec {
    fn default() -> Self {
        Self {
            pinch_length_cm: 6.0,
            travel_cm: 3.0,
            pad_length_mm: 10.0,
            mass_g: 50.0,
            control: Control::Force,
            press_force_gf: 0.0,
            hold_force_gf: 0.0,
        }
    }
}

/// Kinetic friction coefficients (default: equal to the static ones).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FrictionSpec {
    /// Pad–fabric kinetic coefficient; default μ1 (no static/kinetic data in the paper).
    pub mu1_kinetic: Option<f64>,
    /// Fabric–floor kinetic coefficient; default μ2.
    pub mu2_kinetic: Option<f64>,
}

/// Speeds and durations of the phases press → wipe → release → settle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotionSpec {
    /// Start height of the pad faces above the cloth \[mm\]. Default 0: the pads start touching
    /// the cloth, so that the ripple between them is trapped (a shallow ripple cannot carry
    /// its own weight and would flatten before the pads arrive).
    pub approach_height_mm: f64,
    /// Descent speed [cm/s]. Default 1 cm/s (the paper's speeds).
    pub press_speed_cm_s: f64,
    /// Time pressing before the wipe \[s\]. Default 0.2 s, lets the cloth settle.
    pub press_hold_s: f64,
    /// Speed of finger i during the wipe [cm/s]. Default 1 cm/s (paper).
    pub wipe_speed_cm_s: f64,
    /// Lift speed of both pads [cm/s]. Default 1 cm/s (paper).
    pub release_speed_cm_s: f64,
    /// Lift height \[cm\]. Default 1 cm: well clear of the cloth.
    pub lift_height_cm: f64,
    /// Time after the lift before judging \[s\]. Default 1 s.
    pub settle_s: f64,
}

impl Default for MotionSpec {
    fn default() -> Self {
        Self {
            approach_height_mm: 0.0,
            press_speed_cm_s: 1.0,
            press_hold_s: 0.2,
            wipe_speed_cm_s: 1.0,
            release_speed_cm_s: 1.0,
            lift_height_cm: 1.0,
            settle_s: 1.0,
        }
    }
}

/// What "formed" and "stands" mean.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Criteria {
    /// A wrinkle formed if its peak height before release is at least this \[mm\]. Default 3 mm:
    /// about what a gripper jaw needs to slide under.
    pub min_wrinkle_height_mm: f64,
    /// It stands if it keeps at least this fraction of that height after settling… Default 0.5.
    pub min_height_kept: f64,
    /// …and neither strip end slid more than this after release \[mm\]. Default 2 mm.
    pub max_end_slip_mm: f64,
}

impl Default for Criteria {
    fn default() -> Self {
        Self { min_wrinkle_height_mm: 3.0, min_height_kept: 0.5, max_end_slip_mm: 2.0 }
    }
}

/// A complete pinch trial. `Default` is the paper's handkerchief experiment.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// The fabric (catalogue name or inline).
    pub fabric: FabricSpec,
    /// The strip.
    pub strip: StripSpec,
    /// The fingers.
    pub fingers: FingerSpec,
    /// Kinetic friction.
    pub friction: FrictionSpec,
    /// The motion.
    pub motion: MotionSpec,
    /// Outcome criteria.
    pub criteria: Criteria,
}

/// Solver tunables (not physics). `Default` is what the tests and the benchmark use.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimParams {
    /// Axial stiffness EA of the strip \[N\], a penalty that keeps it nearly inextensible.
    /// Default 700 N: the default trial's largest strain is 2.0e-5 / 4.0e-5 / 8.1e-5 at 2 / 1 /
    /// 0.5 mm segments (500 N gave 1.1e-4 at 0.5 mm), and the step systems stay well conditioned.
    pub axial_stiffness_n: f64,
    /// Largest time step \[s\]. Default 0.1 s: press, wipe and settle are quasi-static (1 mm of
    /// finger travel per step at 1 cm/s); each phase that starts with an event starts at
    /// `first_step_s`, and steps whose contact states take many passes shrink.
    pub max_step_s: f64,
    /// Largest pad lift per step during the release while a pad still touches the cloth \[mm\].
    /// Default 0.2 mm (20 ms at 1 cm/s): the release decides whether the wrinkle stands. On the
    /// 10 cm strip, 0.05–0.2 mm steps put the floor friction below which the wrinkle collapses
    /// between μ2 = 0.88 and 0.89 (the heavy-elastica threshold is 0.879), 0.3–0.4 mm steps
    /// between 0.90 and 0.91.
    pub release_lift_per_step_mm: f64,
    /// Smallest time step before a run fails \[s\]. Default 1 µs.
    pub min_step_s: f64,
    /// First time step of the press, wipe and release (and of the settle phase if a pad still
    /// touches the cloth) \[s\]. Default 2 ms.
    pub first_step_s: f64,
    /// Newton iteration limit per active-set pass. Default 40.
    pub max_newton_iterations: usize,
    /// Residual force tolerance \[N\]. Default 1e-9 N (3e-5 of the weight of a 1 mm node of the
    /// handkerchief).
    pub force_tol_n: f64,
    /// Active-set pass limit per step. Default 40.
    pub max_passes: usize,
    /// Store the state at every multiple of this \[s\] (and the final one); `None` stores none
    /// (sweeps). Default 0.02 s.
    pub frame_interval_s: Option<f64>,
}

impl Default for SimParams {
    fn default() -> Self {
        Self {
            axial_stiffness_n: 700.0,
            max_step_s: 0.1,
            release_lift_per_step_mm: 0.2,
            min_step_s: 1e-6,
            first_step_s: 2e-3,
            max_newton_iterations: 40,
            force_tol_n: 1e-9,
            max_passes: 40,
            frame_interval_s: Some(0.02),
        }
    }
}

fn check(field: &'static str, v: f64, ok: bool, allowed: impl Into<String>) -> Result<(), Error> {
    if v.is_finite() && ok {
        Ok(())
    } else {
        Err(Error::OutOfRange { field, value: v, allowed: allowed.into() })
    }
}

fn positive(field: &'static str, v: f64) -> Result<(), Error> {
    check(field, v, v > 0.0, "a finite number > 0")
}

fn non_negative(field: &'static str, v: f64) -> Result<(), Error> {
    check(field, v, v >= 0.0, "a finite number ≥ 0")
}

impl Scenario {
    /// Parses a scenario TOML (see the module docs for the schema) and validates it.
    pub fn from_toml(text: &str) -> Result<Self, Error> {
        let s: Self = toml::from_str(text).map_err(|e| Error::ScenarioToml {
            message: e.to_string().trim().replace('\n', " "),
        })?;
        s.validate()?;
        Ok(s)
    }

    /// The fabric with the setup's friction coefficients.
    pub fn specimen(&self) -> Result<Specimen, Error> {
        match &self.fabric {
            FabricSpec::Catalogue(name) => Ok(Catalogue::embedded().get(name)?.clone()),
            FabricSpec::Inline(f) => Ok(Specimen {
                fabric: Fabric {
                    name: f.name.clone(),
                    areal_weight: GfPerCm2(f.areal_weight_g_per_cm2),
                    bending_rigidity: GfCm2PerCm(f.bending_rigidity_gf_cm2_per_cm),
                    width: Cm(f.width_cm),
                    thickness: None,
                    kes_friction: None,
                    source: "scenario".into(),
                },
                mu1_pad: Mu(f.mu1_pad),
                mu2_floor: Mu(f.mu2_floor),
            }),
        }
    }

    /// The same scenario with the fabric written out inline (for run files).
    pub fn resolved(&self) -> Result<Self, Error> {
        let mut s = self.clone();
        s.fabric = FabricSpec::Inline(InlineFabric::from_specimen(&self.specimen()?));
        Ok(s)
    }

    /// Checks every field; the error names the field, the value and what is allowed.
    pub fn validate(&self) -> Result<(), Error> {
        if let FabricSpec::Inline(f) = &self.fabric {
            positive("fabric.areal_weight_g_per_cm2", f.areal_weight_g_per_cm2)?;
            positive("fabric.bending_rigidity_gf_cm2_per_cm", f.bending_rigidity_gf_cm2_per_cm)?;
            positive("fabric.width_cm", f.width_cm)?;
            positive("fabric.mu1_pad", f.mu1_pad)?;
            positive("fabric.mu2_floor", f.mu2_floor)?;
        }
        let spec = self.specimen()?;
        let (st, fi, mo, cr) = (&self.strip, &self.fingers, &self.motion, &self.criteria);
        positive("strip.thickness_mm", st.thickness_mm)?;
        check("strip.thickness_mm", st.thickness_mm, st.thickness_mm <= 10.0, "≤ 10 mm")?;
        positive("fingers.pinch_length_cm", fi.pinch_length_cm)?;
        positive("fingers.pad_length_mm", fi.pad_length_mm)?;
        positive("fingers.mass_g", fi.mass_g)?;
        non_negative("fingers.press_force_gf", fi.press_force_gf)?;
        non_negative("fingers.hold_force_gf", fi.hold_force_gf)?;
        let pad_cm = fi.pad_length_mm / 10.0;
        check(
            "fingers.pad_length_mm",
            fi.pad_length_mm,
            pad_cm < fi.pinch_length_cm,
            format!("< the pinch length ({} cm)", fi.pinch_length_cm),
        )?;
        let max_travel = fi.pinch_length_cm - pad_cm - 0.1;
        check(
            "fingers.travel_cm",
            fi.travel_cm,
            fi.travel_cm > 0.0 && fi.travel_cm <= max_travel,
            format!("> 0 and ≤ {max_travel:.3} cm (pads must stay 1 mm apart)"),
        )?;
        positive("strip.length_cm", st.length_cm)?;
        let reach = 0.5 * fi.pinch_length_cm + 0.5 * pad_cm;
        let min_len = 2.0 * (reach + st.offset_cm.abs());
        check(
            "strip.length_cm",
            st.length_cm,
            st.length_cm > min_len,
            format!("> {min_len:.3} cm so that both pads start on the strip"),
        )?;
        check("strip.offset_cm", st.offset_cm, true, "finite")?;
        positive("strip.segment_length_mm", st.segment_length_mm)?;
        check(
            "strip.segment_length_mm",
            st.segment_length_mm,
            st.segment_length_mm <= 0.5 * fi.pad_length_mm && st.segment_length_mm >= 0.05,
            format!("between 0.05 mm and half the pad length ({} mm)", 0.5 * fi.pad_length_mm),
        )?;
        let segments = st.length_cm * 10.0 / st.segment_length_mm;
        check(
            "strip.segment_length_mm",
            st.segment_length_mm,
            segments <= 20_000.0,
            "at most 20000 segments along the strip",
        )?;
        let gap_mm = (fi.pinch_length_cm - pad_cm) * 10.0;
        check(
            "strip.seed_bump_mm",
            st.seed_bump_mm,
            st.seed_bump_mm >= 0.0 && st.seed_bump_mm <= 0.2 * gap_mm,
            format!("≥ 0 and ≤ {:.2} mm (a fifth of the gap between the pads)", 0.2 * gap_mm),
        )?;
        for (field, v, mu_s) in [
            ("friction.mu1_kinetic", self.friction.mu1_kinetic, spec.mu1_pad.0),
            ("friction.mu2_kinetic", self.friction.mu2_kinetic, spec.mu2_floor.0),
        ] {
            if let Some(v) = v {
                check(
                    field,
                    v,
                    v > 0.0 && v <= mu_s,
                    format!("> 0 and ≤ the static coefficient {mu_s}"),
                )?;
            }
        }
        non_negative("motion.approach_height_mm", mo.approach_height_mm)?;
        positive("motion.press_speed_cm_s", mo.press_speed_cm_s)?;
        non_negative("motion.press_hold_s", mo.press_hold_s)?;
        positive("motion.wipe_speed_cm_s", mo.wipe_speed_cm_s)?;
        positive("motion.release_speed_cm_s", mo.release_speed_cm_s)?;
        positive("motion.lift_height_cm", mo.lift_height_cm)?;
        non_negative("motion.settle_s", mo.settle_s)?;
        let total = mo.approach_height_mm / 10.0 / mo.press_speed_cm_s
            + mo.press_hold_s
            + fi.travel_cm / mo.wipe_speed_cm_s
            + mo.lift_height_cm / mo.release_speed_cm_s
            + mo.settle_s;
        check("motion (total duration)", total, total <= 600.0, "≤ 600 s of simulated time")?;
        positive("criteria.min_wrinkle_height_mm", cr.min_wrinkle_height_mm)?;
        check(
            "criteria.min_height_kept",
            cr.min_height_kept,
            cr.min_height_kept > 0.0 && cr.min_height_kept <= 1.0,
            "in (0, 1]",
        )?;
        non_negative("criteria.max_end_slip_mm", cr.max_end_slip_mm)?;
        Ok(())
    }
}

impl SimParams {
    /// Checks the tunables.
    pub fn validate(&self) -> Result<(), Error> {
        positive("sim.axial_stiffness_n", self.axial_stiffness_n)?;
        positive("sim.max_step_s", self.max_step_s)?;
        positive("sim.release_lift_per_step_mm", self.release_lift_per_step_mm)?;
        positive("sim.min_step_s", self.min_step_s)?;
        check(
            "sim.first_step_s",
            self.first_step_s,
            self.first_step_s >= self.min_step_s && self.first_step_s <= self.max_step_s,
            "between min_step_s and max_step_s",
        )?;
        positive("sim.force_tol_n", self.force_tol_n)?;
        check(
            "sim.max_newton_iterations",
            self.max_newton_iterations as f64,
            self.max_newton_iterations > 0,
            "≥ 1",
        )?;
        check("sim.max_passes", self.max_passes as f64, self.max_passes > 0, "≥ 1")?;
        if let Some(f) = self.frame_interval_s {
            positive("sim.frame_interval_s", f)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn example_file_is_the_default_scenario() {
        let text = include_str!("../scenarios/default.toml");
        assert_eq!(Scenario::from_toml(text).unwrap(), Scenario::default());
    }

    #[test]
    fn bad_fields_are_named() {
        let e = Scenario::from_toml("[strip]\nlength_cm = -3.0\n").unwrap_err().to_string();
        assert!(e.contains("strip.length_cm") && e.contains("-3"), "{e}");
        let e = Scenario::from_toml("[strip]\nlenght_cm = 3.0\n").unwrap_err().to_string();
        assert!(e.contains("lenght_cm"), "{e}");
        let e = Scenario::from_toml("[fingers]\ntravel_cm = 5.5\n").unwrap_err().to_string();
        assert!(e.contains("fingers.travel_cm"), "{e}");
        let e = Scenario::from_toml("fabric = \"silk\"\n").unwrap_err().to_string();
        assert!(e.contains("silk"), "{e}");
        let e = Scenario::from_toml("[fabric]\nname = \"x\"\nwidth_cm = 2.0\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("fabric"), "{e}");
        let inline = "[fabric]\nareal_weight_g_per_cm2 = 0.01\nbending_rigidity_gf_cm2_per_cm = 0.043\nwidth_cm = 3.0\nmu1_pad = 2.07\nmu2_floor = 1.07\n";
        let s = Scenario::from_toml(inline).unwrap();
        assert_eq!(s.specimen().unwrap().fabric.width, Cm(3.0));
    }
}
