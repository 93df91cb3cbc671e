//! `wipinch.analyze`: the paper's mechanics (Eqs. 6–17) for one fabric and hand, with margins
//! (`wipinch analyze`).

use crate::args;
use crate::fabric::{DEFAULT_FABRIC, fabric_arg};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::json;
use wipinch_mech::units::{Cm, Gf, Grams};
use wipinch_mech::{Catalogue, Feasibility, Setup};

/// The answer of [`analyze`]: every check of Eqs. 8–15 with its value, bound and margin, and the
/// lengths and forces the equations give.
#[pyclass(module = "wipinch", frozen)]
#[derive(Debug)]
pub(crate) struct Analysis {
    fabric: String,
    feasibility: Feasibility,
}

#[pymethods]
impl Analysis {
    /// Whether every check holds (the strip length only when `strip_length` was given).
    #[getter]
    fn feasible(&self) -> bool {
        self.feasibility.feasible()
    }

    /// The fabric's name.
    #[getter]
    fn fabric(&self) -> &str {
        &self.fabric
    }

    /// Each check's margin `value − bound` by its name (positive is good), in its unit.
    #[getter]
    fn margins<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for c in &self.feasibility.checks {
            d.set_item(c.name, c.margin)?;
        }
        Ok(d)
    }

    /// Every check: name, equation, value, bound, margin, unit, ok.
    #[getter]
    fn checks<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::to_py(py, &self.feasibility.checks)
    }

    /// Eq. 11's buckling load P \[gf\].
    #[getter]
    fn buckling_load_gf(&self) -> f64 {
        self.feasibility.buckling_load.0
    }

    /// Eq. 14's contact length L_c on each side \[cm\].
    #[getter]
    fn contact_length_cm(&self) -> f64 {
        self.feasibility.contact_length.0
    }

    /// Eq. 15's required strip length L_e \[cm\].
    #[getter]
    fn required_strip_length_cm(&self) -> f64 {
        self.feasibility.required_strip_length.0
    }

    /// Eq. 16's shortest strip length \[cm\].
    #[getter]
    fn min_strip_length_cm(&self) -> f64 {
        self.feasibility.min_strip_length.0
    }

    /// Eq. 17's optimal pinch length \[cm\].
    #[getter]
    fn optimal_pinch_length_cm(&self) -> f64 {
        self.feasibility.optimal_pinch_length.0
    }

    /// The whole answer as `wipinch analyze --json` prints it (the same keys and numbers).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::to_py(py, &to_json(&self.fabric, &self.feasibility))
    }

    fn __repr__(&self) -> String {
        let f = &self.feasibility;
        format!(
            "Analysis({:?}, feasible={}, L = {} cm, L_e = {:.2} cm)",
            self.fabric,
            if f.feasible() { "True" } else { "False" },
            f.setup.pinch_length.0,
            f.required_strip_length.0
        )
    }
}

/// Can this fabric be pinched with this hand? The paper's Eqs. 6–17 with margins, as
/// `wipinch analyze`.
#[pyfunction]
#[pyo3(signature = (fabric=None, *, pinch_length=None, strip_length=None, finger_mass=None, press_force=None, hold_force=None))]
pub(crate) fn analyze(
    fabric: Option<&Bound<'_, PyAny>>,
    pinch_length: Option<&Bound<'_, PyAny>>,
    strip_length: Option<&Bound<'_, PyAny>>,
    finger_mass: Option<&Bound<'_, PyAny>>,
    press_force: Option<&Bound<'_, PyAny>>,
    hold_force: Option<&Bound<'_, PyAny>>,
) -> PyResult<Analysis> {
    let specimen = match fabric_arg("fabric", fabric)? {
        Some(f) => f.specimen,
        None => Catalogue::embedded()
            .get(DEFAULT_FABRIC)
            .cloned()
            .map_err(|e| args::bad("fabric", e))?,
    };
    let mut setup = Setup::from_specimen(&specimen);
    setup.pinch_length = args::opt_quantity::<Cm>("pinch_length", pinch_length)?
        .unwrap_or(Setup::DEFAULT_PINCH_LENGTH);
    setup.strip_length = args::opt_quantity::<Cm>("strip_length", strip_length)?;
    setup.finger_mass = args::opt_quantity::<Grams>("finger_mass", finger_mass)?
        .unwrap_or(Setup::DEFAULT_FINGER_MASS);
    setup.press_force =
        args::opt_quantity_or_zero::<Gf>("press_force", press_force)?.unwrap_or(Gf(0.0));
    setup.hold_force =
        args::opt_quantity_or_zero::<Gf>("hold_force", hold_force)?.unwrap_or(Gf(0.0));
    Ok(Analysis { fabric: specimen.fabric.name.clone(), feasibility: Feasibility::analyse(setup) })
}

/// `wipinch analyze --json`'s object (the CLI's `to_json`, key for key).
fn to_json(name: &str, f: &Feasibility) -> serde_json::Value {
    let s = &f.setup;
    let ratio = &f.checks[0];
    let mut v = json!({
        "fabric": name,
        "pinch_length_cm": s.pinch_length.0,
        "mu1": s.mu1.0,
        "mu2": s.mu2.0,
        "areal_weight_g_per_cm2": s.areal_weight.0,
        "bending_rigidity_gf_cm2_per_cm": s.bending_rigidity.0,
        "width_cm": s.width.0,
        "finger_mass_g": s.finger_mass.0,
        "press_force_gf": s.press_force.0,
        "hold_force_gf": s.hold_force.0,
        "buckling_load_gf": f.buckling_load.0,
        "contact_length_cm": f.contact_length.0,
        "required_strip_length_cm": f.required_strip_length.0,
        "min_strip_length_cm": f.min_strip_length.0,
        "optimal_pinch_length_cm": f.optimal_pinch_length.0,
        "dragged_fabric_mass_g": f.dragged_fabric_mass.0,
        "pad_friction_limit_gf": f.pad_friction_limit.0,
        "floor_friction_limit_gf": f.floor_friction_limit.0,
        "friction_ratio": {"value": ratio.value, "required": ratio.bound, "ok": ratio.ok},
        "min_press_force_gf": f.min_press_force.map(|g| g.0),
        "min_hold_force_gf": f.min_hold_force.0,
        "drive_force_window_gf": f.drive_force_window.map(|(lo, hi)| [lo.0, hi.0]),
        "sensitivity": {"d_ln_le_d_ln_mu2": f.sensitivity_to_mu2, "d_ln_le_d_ln_bending_rigidity": f.sensitivity_to_bending_rigidity},
        "checks": f.checks,
        "feasible": f.feasible(),
        "not_checked": if s.strip_length.is_none() { json!(["strip length (15)"]) } else { json!([]) },
    });
    if let Some(avail) = s.strip_length {
        v["strip_length_cm"] = json!(avail.0);
        v["strip_length_margin_cm"] = json!(avail.0 - f.required_strip_length.0);
        v["pinch_length_interval_cm"] =
            json!(f.pinch_length_interval().flatten().map(|(lo, hi)| [lo.0, hi.0]));
    }
    v
}
