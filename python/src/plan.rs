//! `wipinch.plan`: the pinch sequence (a)–(h) for the hand, its checks and verdicts, and its
//! joint trajectory (`wipinch plan`).

use crate::args::{self, bad};
use crate::fabric::{DEFAULT_FABRIC, fabric_arg};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::path::PathBuf;
use wipinch_hand::HandModel;
use wipinch_mech::Catalogue;
use wipinch_mech::units::{Cm, Deg, Gf, Mm};
use wipinch_plan::{HandControl, PinchPose, PlanParams, PlanRequest};

/// The available length when none is given: the paper's 20 cm strip (the CLI's default).
const DEFAULT_AVAILABLE: Cm = Cm(20.0);
/// The CLI's default pinch pose: the edge 25 cm in front of the arm's base, heading +x.
const DEFAULT_POSE: PinchPose = PinchPose { edge_m: [0.25, 0.0, 0.0], yaw_rad: 0.0 };

/// Plans the pinch sequence (a)–(h) for the hand, as `wipinch plan`: L, l, forces and speeds
/// checked against Eqs. 8–15 and the simulator, and the joint trajectory for the SCARA arm and
/// the hand. A plan whose checks fail is returned with `feasible` False (the CLI's exit 1).
#[pyfunction]
#[pyo3(signature = (fabric=None, *, hand=None, at=None, available_length=None, pinch_length=None, finger_gap=None, press_force=None, hold_force=None, params=None, hand_control=None, model=None, trials=20, seed=1, segment_length=None, jobs=None, force=false))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn plan(
    py: Python<'_>,
    fabric: Option<&Bound<'_, PyAny>>,
    hand: Option<PathBuf>,
    at: Option<&Bound<'_, PyAny>>,
    available_length: Option<&Bound<'_, PyAny>>,
    pinch_length: Option<&Bound<'_, PyAny>>,
    finger_gap: Option<&Bound<'_, PyAny>>,
    press_force: Option<&Bound<'_, PyAny>>,
    hold_force: Option<&Bound<'_, PyAny>>,
    params: Option<&Bound<'_, PyAny>>,
    hand_control: Option<&str>,
    model: Option<&str>,
    trials: u32,
    seed: u64,
    segment_length: Option<&Bound<'_, PyAny>>,
    jobs: Option<usize>,
    force: bool,
) -> PyResult<Plan> {
    let fabric = fabric_arg("fabric", fabric)?;
    let specimen = match &fabric {
        Some(f) => f.specimen.clone(),
        None => Catalogue::embedded().get(DEFAULT_FABRIC).cloned().map_err(|e| bad("fabric", e))?,
    };
    let mut hand = match &hand {
        Some(path) => {
            let text = args::read_text("hand", path, crate::MAX_CONFIG_BYTES)?;
            HandModel::from_toml(&text)
                .map_err(|e| bad("hand", format!("{}: {e}", path.display())))?
        }
        None => HandModel::default(),
    };
    // The CLI's `--mu1` sets the pad's friction of the hand too.
    if fabric.as_ref().is_some_and(|f| f.overridden.mu1) {
        hand.pad.mu1 = specimen.mu1_pad;
    }
    let base = plan_params(params)?;
    if trials > 10_000 {
        return Err(bad("trials", format!("{trials}: must be from 0 to 10000")));
    }
    let hand_control = match hand_control {
        None => base.hand_control,
        Some("position") => HandControl::Position,
        Some("effort") => HandControl::Effort,
        Some(s) => {
            return Err(bad(
                "hand_control",
                format!("`{s}` is not a hand control; known: position, effort"),
            ));
        }
    };
    let params = PlanParams {
        hand_control,
        sim_model: model.map(|m| args::model("model", m)).transpose()?.unwrap_or(base.sim_model),
        sim_trials: trials as usize,
        sim_seed: seed,
        sim_segment_length: args::opt_quantity::<Mm>("segment_length", segment_length)?
            .unwrap_or(Mm(0.5)),
        ..base
    };
    let req = PlanRequest {
        fabric: specimen,
        hand,
        start_state: None,
        pose: match at.filter(|v| !v.is_none()) {
            Some(v) => pose(v)?,
            None => DEFAULT_POSE,
        },
        available_length: args::opt_quantity::<Cm>("available_length", available_length)?
            .unwrap_or(DEFAULT_AVAILABLE),
        pinch_length: args::opt_quantity::<Cm>("pinch_length", pinch_length)?,
        finger_gap: args::opt_quantity::<Cm>("finger_gap", finger_gap)?,
        press_force: args::opt_quantity_or_zero::<Gf>("press_force", press_force)?,
        hold_force: args::opt_quantity_or_zero::<Gf>("hold_force", hold_force)?,
        force,
        params,
    };
    let jobs = args::jobs(jobs)?;
    // Without the GIL; the planner's trials cannot be stopped midway, so Ctrl-C raises once
    // they end.
    let plan = crate::interrupt::run(py, |_| wipinch_plan::plan(&req, jobs))?
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(Plan { plan })
}

/// The trial of a plan's steps (b)–(h) (`wipinch simulate --plan`): of a [`Plan`] or of a plan
/// file's path.
pub(crate) fn plan_scenario(value: &Bound<'_, PyAny>) -> PyResult<wipinch_sim::Scenario> {
    if let Ok(p) = value.cast::<Plan>() {
        return Ok(p.get().plan.scenario.clone());
    }
    let path: PathBuf = value
        .extract()
        .map_err(|_| bad("plan", "expected a wipinch.Plan or a plan file's path"))?;
    let text = args::read_text("plan", &path, args::MAX_DATA_BYTES)?;
    let plan = wipinch_plan::Plan::from_json(&text)
        .map_err(|e| bad("plan", format!("{}: {e}", path.display())))?;
    Ok(plan.scenario)
}

/// `params=`: a dict or the path of a TOML file with any subset of the plan's tunables.
fn plan_params(value: Option<&Bound<'_, PyAny>>) -> PyResult<PlanParams> {
    let Some(v) = value.filter(|v| !v.is_none()) else { return Ok(PlanParams::default()) };
    if let Ok(d) = v.cast::<PyDict>() {
        return pythonize::depythonize::<PlanParams>(d.as_any()).map_err(|e| bad("params", e));
    }
    let path: PathBuf =
        v.extract().map_err(|_| bad("params", "expected a dict or a TOML file's path"))?;
    let text = args::read_text("params", &path, crate::MAX_CONFIG_BYTES)?;
    toml::from_str::<PlanParams>(&text)
        .map_err(|e| bad("params", format!("{}: {}", path.display(), e.message())))
}

/// `at=`: the CLI's `"30cm,0cm,0deg"`, or a sequence `(x, y, yaw)` of strings with units or
/// floats in SI (m, m, rad).
fn pose(value: &Bound<'_, PyAny>) -> PyResult<PinchPose> {
    let items: Vec<Bound<'_, PyAny>> = if let Ok(s) = value.cast::<PyString>() {
        let text = &*s.to_cow()?;
        let parts: Vec<&str> = text.split(',').collect();
        if parts.len() != 3 {
            return Err(bad(
                "at",
                format!(
                    "{text}: expected X,Y,YAW with units (e.g. `30cm,0cm,0deg`), found {} item(s)",
                    parts.len()
                ),
            ));
        }
        parts.into_iter().map(|p| PyString::new(value.py(), p).into_any()).collect()
    } else {
        value
            .try_iter()
            .map_err(|_| bad("at", "expected \"X,Y,YAW\" or a sequence (x, y, yaw)"))?
            .collect::<PyResult<_>>()?
    };
    let [x, y, yaw] = items.as_slice() else {
        return Err(bad("at", format!("expected (x, y, yaw), found {} item(s)", items.len())));
    };
    let (x, y) = (args::signed::<Cm>("at", x)?, args::signed::<Cm>("at", y)?);
    let yaw = args::signed::<Deg>("at", yaw)?;
    Ok(PinchPose { edge_m: [Cm(x).m(), Cm(y).m(), 0.0], yaw_rad: Deg(yaw).rad() })
}

/// The planner's answer: what it chose, every check, both verdicts and (when feasible or
/// forced) the stages and the joint trajectory.
#[pyclass(module = "wipinch", frozen)]
#[derive(Debug)]
pub(crate) struct Plan {
    plan: wipinch_plan::Plan,
}

#[pymethods]
impl Plan {
    /// Whether every check holds.
    #[getter]
    fn feasible(&self) -> bool {
        self.plan.feasible
    }
    /// Every check: id, equation, value, bound, margin, unit, ok, detail, fixes.
    #[getter]
    fn checks<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::to_py(py, &self.plan.checks)
    }
    /// Each check's margin by its id (positive is good).
    #[getter]
    fn margins<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for c in &self.plan.checks {
            d.set_item(c.id.name(), c.margin)?;
        }
        Ok(d)
    }
    /// What was chosen: L, l, forces, the near foot (a dict).
    #[getter]
    fn choices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::to_py(py, &self.plan.choices)
    }
    /// Eq. 15's and the simulator's verdicts (a dict).
    #[getter]
    fn verdicts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::to_py(py, &self.plan.verdicts)
    }
    /// The stages (a)–(h) (dicts; empty when infeasible and not forced).
    #[getter]
    fn stages<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::to_py(py, &self.plan.stages)
    }
    /// The joints of the trajectory's columns.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.plan.joint_names.clone()
    }
    /// The joint trajectory as arrays, or None without one.
    #[getter]
    fn trajectory(&self, py: Python<'_>) -> Option<Trajectory> {
        self.plan.trajectory.as_ref().map(|t| Trajectory::new(py, t))
    }
    /// The plan as `wipinch plan --json` prints it (the same keys and numbers).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::to_py(py, &self.plan)
    }
    /// Writes the plan file (`wipinch plan --out`), which `wipinch simulate --plan` runs.
    fn write(&self, path: PathBuf) -> PyResult<()> {
        let text = serde_json::to_string_pretty(&self.plan)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?
            + "\n";
        std::fs::write(&path, text).map_err(|e| bad("path", format!("{}: {e}", path.display())))
    }
    /// The trajectory at a fixed rate as CSV text (`wipinch plan --csv`).
    #[pyo3(signature = (rate_hz=100.0))]
    fn to_csv(&self, rate_hz: f64) -> PyResult<String> {
        self.plan.to_csv(rate_hz).map_err(|e| bad("rate_hz", e))
    }
    fn __repr__(&self) -> String {
        let c = &self.plan.choices;
        format!(
            "Plan(feasible={}, L = {:.2} cm, l = {:.2} cm, {} stages)",
            if self.plan.feasible { "True" } else { "False" },
            c.pinch_length.0,
            c.finger_gap.0,
            self.plan.stages.len()
        )
    }
}

/// A joint trajectory as arrays: P points, J joints (SI: m, rad, m/s, rad/s, m/s², rad/s²).
#[pyclass(module = "wipinch", frozen, get_all)]
#[derive(Debug)]
pub(crate) struct Trajectory {
    /// The joints, in the columns' order.
    joint_names: Vec<String>,
    /// Each point's time from the start \[s\], shape (P,), float64.
    time_s: Py<PyArray1<f64>>,
    /// Joint positions, shape (P, J), float64.
    positions: Py<PyArray2<f64>>,
    /// Joint velocities, shape (P, J), float64.
    velocities: Py<PyArray2<f64>>,
    /// Joint accelerations, shape (P, J), float64.
    accelerations: Py<PyArray2<f64>>,
}

impl Trajectory {
    fn new(py: Python<'_>, t: &wipinch_plan::JointTrajectory) -> Self {
        let (p, j) = (t.points.len(), t.joint_names.len());
        let matrix = |f: fn(&wipinch_plan::TrajectoryPoint) -> &Vec<f64>| {
            let flat: Vec<f64> = t.points.iter().flat_map(|q| f(q).iter().copied()).collect();
            Array2::from_shape_vec((p, j), flat)
                .expect("every point has one entry per joint (the plan checks its shapes)")
                .into_pyarray(py)
                .unbind()
        };
        Self {
            joint_names: t.joint_names.clone(),
            time_s: Array1::from_iter(t.points.iter().map(|q| q.time_from_start.secs()))
                .into_pyarray(py)
                .unbind(),
            positions: matrix(|q| &q.positions),
            velocities: matrix(|q| &q.velocities),
            accelerations: matrix(|q| &q.accelerations),
        }
    }
}
