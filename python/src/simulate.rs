//! `wipinch.simulate` and `wipinch.RunFile`: the pinch trial in the planar strip simulator,
//! kept in memory as the CLI's run file (`wipinch simulate --out`) is, with its frames and
//! solver steps as NumPy arrays.

use crate::args::{self, bad};
use crate::fabric::fabric_arg;
use crate::interrupt::{self, Cancel};
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use std::path::{Path, PathBuf};
use wipinch_mech::units::{Cm, Mm};
use wipinch_sim::model::Model;
use wipinch_sim::{
    ContactState, FramePad, Outcome, Record, RunHeader, RunObserver, Scenario, SimParams,
};

use crate::MAX_CONFIG_BYTES;

/// The commands' physics when neither `model=` nor a scenario file names one (the CLI's
/// default): the calibrated model of real cloth.
pub(crate) const DEFAULT_MODEL: Model = Model::Hysteretic;

/// The contact states' names, in the order of their codes in the arrays (`contacts[t, i]`).
pub(crate) const CONTACT_STATES: [&str; 6] =
    ["free", "floor-stick", "floor-slip", "pad-stick", "pad-slip", "pad-face"];

/// A contact state's code: its index in [`CONTACT_STATES`].
fn contact_code(c: ContactState) -> u8 {
    match c {
        ContactState::Free => 0,
        ContactState::FloorStick => 1,
        ContactState::FloorSlip => 2,
        ContactState::PadStick => 3,
        ContactState::PadSlip => 4,
        ContactState::PadFace => 5,
    }
}

/// The scenario of a scenario TOML (or the default one) on its model: the file's
/// `model = "…"`, else `model=`, else [`DEFAULT_MODEL`]; a file and an argument that name
/// different models are refused (the CLI's `scenario_for`).
pub(crate) fn base_scenario(model: Option<&str>, path: Option<&Path>) -> PyResult<Scenario> {
    let model = model.map(|m| args::model("model", m)).transpose()?;
    let chosen = model.unwrap_or(DEFAULT_MODEL);
    let Some(path) = path else {
        let mut sc = Scenario::default();
        chosen.apply(&mut sc);
        return Ok(sc);
    };
    let text = args::read_text("scenario", path, MAX_CONFIG_BYTES)?;
    let (sc, named) = Scenario::from_toml_for(&text, chosen)
        .map_err(|e| bad("scenario", format!("{}: {e}", path.display())))?;
    if let Some(m) = model
        && m != named
    {
        return Err(bad(
            "model",
            format!(
                "{}: the scenario {} names model = \"{}\"; give one of the two",
                m.name(),
                path.display(),
                named.name()
            ),
        ));
    }
    Ok(sc)
}

/// A run that is refused before it starts (out of range, its work bound) is a `ValueError`; one
/// that fails (a step that does not converge) a `RuntimeError`.
pub(crate) fn run_error(e: wipinch_sim::Error) -> PyErr {
    match e {
        wipinch_sim::Error::OutOfRange(_) => pyo3::exceptions::PyValueError::new_err(e.to_string()),
        e => PyRuntimeError::new_err(e.to_string()),
    }
}

/// Keeps every record in memory, and stops the trial when told to.
struct Collect<'a> {
    records: Vec<Record>,
    cancel: &'a Cancel,
}

impl RunObserver for Collect<'_> {
    fn wants_steps(&self) -> bool {
        true
    }
    fn record(&mut self, record: Record) -> std::io::Result<()> {
        if self.cancel.is_set() {
            return Err(interrupt::cancelled());
        }
        self.records.push(record);
        Ok(())
    }
}

/// Simulates the pinch trial (press, wipe, release, settle), as `wipinch simulate`: does a
/// wrinkle form and stand? Returns the whole run, as its run file holds it.
#[pyfunction]
#[pyo3(signature = (scenario=None, *, model=None, fabric=None, strip_length=None, pinch_length=None, finger_travel=None, finger_gap=None, segment_length=None, plan=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn simulate(
    py: Python<'_>,
    scenario: Option<PathBuf>,
    model: Option<&str>,
    fabric: Option<&Bound<'_, PyAny>>,
    strip_length: Option<&Bound<'_, PyAny>>,
    pinch_length: Option<&Bound<'_, PyAny>>,
    finger_travel: Option<&Bound<'_, PyAny>>,
    finger_gap: Option<&Bound<'_, PyAny>>,
    segment_length: Option<&Bound<'_, PyAny>>,
    plan: Option<&Bound<'_, PyAny>>,
) -> PyResult<RunFile> {
    let sc = match plan.filter(|p| !p.is_none()) {
        Some(p) => {
            let others =
                [fabric, strip_length, pinch_length, finger_travel, finger_gap, segment_length];
            if scenario.is_some()
                || model.is_some()
                || others.iter().any(|v| v.is_some_and(|v| !v.is_none()))
            {
                return Err(bad(
                    "plan",
                    "the plan's trial is the plan's: give no scenario, model, fabric or lengths with it",
                ));
            }
            crate::plan::plan_scenario(p)?
        }
        None => scenario_of(
            model,
            scenario.as_deref(),
            fabric,
            [strip_length, pinch_length, finger_travel, finger_gap, segment_length],
        )?,
    };
    args::warn_if_wipe_cannot_work(py, &sc.fabric)?;
    let params = SimParams::default();
    let result = interrupt::run(py, |cancel| {
        let mut collect = Collect { records: Vec::new(), cancel };
        let outcome = wipinch_sim::simulate(&sc, &params, &mut collect);
        (outcome, collect.records)
    })?;
    let outcome = result.0.map_err(run_error)?;
    let run = wipinch_sim::RunFile::new(RunHeader::new(&sc, &params), result.1, outcome);
    Ok(RunFile::new(run))
}

/// The scenario of a scenario file (or the default) with `simulate`'s arguments applied, as
/// the CLI's `simulate` builds it.
fn scenario_of(
    model: Option<&str>,
    scenario: Option<&Path>,
    fabric: Option<&Bound<'_, PyAny>>,
    [strip_length, pinch_length, finger_travel, finger_gap, segment_length]: [Option<&Bound<'_, PyAny>>;
        5],
) -> PyResult<Scenario> {
    let mut sc = base_scenario(model, scenario)?;
    if let Some(f) = fabric_arg("fabric", fabric)? {
        sc.fabric = f.specimen;
    }
    if let Some(v) = args::opt_quantity::<Cm>("strip_length", strip_length)? {
        sc.strip.length = v;
    }
    if let Some(v) = args::opt_quantity::<Cm>("pinch_length", pinch_length)? {
        sc.fingers.pinch_length = v;
    }
    let travel = args::opt_quantity::<Cm>("finger_travel", finger_travel)?;
    let gap = args::opt_quantity::<Cm>("finger_gap", finger_gap)?;
    match (travel, gap) {
        (Some(_), Some(_)) => {
            return Err(bad("finger_gap", "give finger_gap or finger_travel, not both"));
        }
        (Some(v), None) => sc.fingers.travel = v,
        (None, Some(l)) => {
            let big_l = sc.fingers.pinch_length;
            // The pads (their faces' length apart at l = pad length) must stay 1 mm apart.
            let min_gap = sc.fingers.pad_length.to_cm() + Cm(0.1);
            if l >= big_l || l < min_gap {
                return Err(bad(
                    "finger_gap",
                    format!(
                        "{l}: must be at least {min_gap:.2} (pads 1 mm apart) and less than the \
                         pinch length L = {big_l} (the moving finger travels L − l)"
                    ),
                ));
            }
            sc.fingers.travel = big_l - l;
        }
        (None, None) => {}
    }
    if let Some(v) = args::opt_quantity::<Mm>("segment_length", segment_length)? {
        sc.strip.segment_length = v;
    }
    sc.validate().map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    Ok(sc)
}

/// A whole run: the scenario, the solver tunables, every solver step and every frame, the
/// outcome. `wipinch.simulate` returns one; `RunFile.read` reads the file
/// `wipinch simulate --out` writes.
#[pyclass(module = "wipinch", frozen)]
pub(crate) struct RunFile {
    run: wipinch_sim::RunFile,
    frames: PyOnceLock<Py<States>>,
    steps: PyOnceLock<Py<States>>,
}

impl std::fmt::Debug for RunFile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunFile").field("run", &self.run).finish_non_exhaustive()
    }
}

impl RunFile {
    fn new(run: wipinch_sim::RunFile) -> Self {
        Self { run, frames: PyOnceLock::new(), steps: PyOnceLock::new() }
    }
}

#[pymethods]
impl RunFile {
    /// Reads a run file (`wipinch simulate --out r.json`); the error names what is wrong.
    #[staticmethod]
    fn read(path: PathBuf) -> PyResult<Self> {
        let text = args::read_text("path", &path, args::MAX_DATA_BYTES)?;
        let run = wipinch_sim::RunFile::from_json(&text)
            .map_err(|e| bad("path", format!("{}: {e}", path.display())))?;
        Ok(Self::new(run))
    }

    /// Writes the run as a run file (what `wipinch simulate --out` writes for it).
    fn write(&self, path: PathBuf) -> PyResult<()> {
        let text =
            serde_json::to_string(&self.run).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        std::fs::write(&path, text).map_err(|e| bad("path", format!("{}: {e}", path.display())))
    }

    /// What the trial found.
    #[getter]
    fn outcome(&self) -> PyOutcome {
        PyOutcome(self.run.outcome.clone())
    }

    /// The physics the run used (`hysteretic`, `kinetic` or `ideal`).
    #[getter]
    fn model(&self) -> &'static str {
        Model::of(&self.run.scenario).name()
    }

    /// The scenario that ran (a dict, the scenario file's schema).
    #[getter]
    fn scenario<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::to_py(py, &self.run.scenario)
    }

    /// The solver tunables it ran with (a dict).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::to_py(py, &self.run.params)
    }

    /// The pads' names, in the arrays' pad order: `["i", "j"]` (moving, holding).
    #[getter]
    fn pad_names(&self) -> Vec<String> {
        self.run.pad_names.clone()
    }

    /// The frames (every `params["frame_interval_s"]`, interpolated for playback) as arrays.
    #[getter]
    fn frames(&self, py: Python<'_>) -> PyResult<Py<States>> {
        self.frames
            .get_or_try_init(py, || Py::new(py, States::frames(py, &self.run)))
            .map(|s| s.clone_ref(py))
    }

    /// The accepted solver steps as arrays, with their per-node contact forces.
    #[getter]
    fn steps(&self, py: Python<'_>) -> PyResult<Py<States>> {
        self.steps
            .get_or_try_init(py, || Py::new(py, States::steps(py, &self.run)))
            .map(|s| s.clone_ref(py))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<RunFile>().is_ok_and(|o| o.get().run == self.run)
    }

    fn __repr__(&self) -> String {
        let o = &self.run.outcome;
        format!(
            "RunFile({} model, {:?}: formed={}, stands={}, {} frames, {} steps)",
            self.model(),
            self.run.scenario.fabric.fabric.name,
            py_bool(o.formed),
            py_bool(o.stands),
            self.run.frames().count(),
            self.run.steps().count()
        )
    }
}

fn py_bool(b: bool) -> &'static str {
    if b { "True" } else { "False" }
}

/// What a trial found: whether a wrinkle formed and stands, its height, the slips, the cost.
#[pyclass(module = "wipinch", name = "Outcome", frozen)]
#[derive(Debug)]
pub(crate) struct PyOutcome(pub(crate) Outcome);

#[pymethods]
impl PyOutcome {
    /// A wrinkle formed during the wipe.
    #[getter]
    fn formed(&self) -> bool {
        self.0.formed
    }
    /// It still stands after the hand let go and the strip settled.
    #[getter]
    fn stands(&self) -> bool {
        self.0.stands
    }
    /// Peak height before release \[mm\].
    #[getter]
    fn peak_height_before_mm(&self) -> f64 {
        self.0.peak_height_before.0
    }
    /// Peak height after settling \[mm\].
    #[getter]
    fn peak_height_after_mm(&self) -> f64 {
        self.0.peak_height_after.0
    }
    /// Slip of the strip's left and right ends after release \[mm\].
    #[getter]
    fn end_slip_mm(&self) -> (f64, f64) {
        (self.0.slip_left.0, self.0.slip_right.0)
    }
    /// The phase in which the wrinkle began to collapse, if it did.
    #[getter]
    fn collapse_phase(&self) -> Option<String> {
        self.0.collapse_phase.map(|p| p.to_string())
    }
    /// The floor friction the final arch needs (its lighter foot's |ΣT|/ΣN), if it stands.
    #[getter]
    fn floor_mu_needed(&self) -> Option<f64> {
        self.0.floor_mu_needed
    }
    /// Steps (f)–(h) of a scenario with a `[pinch]` table: whether the hand pinched and lifted
    /// the wrinkle, and what failed (a dict); None for the trial that ends with the settle.
    #[getter]
    fn pinch<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::to_py(py, &self.0.pinch)
    }
    /// Simulated time \[s\].
    #[getter]
    fn sim_time_s(&self) -> f64 {
        self.0.sim_time_s
    }
    /// Accepted solver steps.
    #[getter]
    fn steps(&self) -> usize {
        self.0.steps
    }
    /// Every field, as in `wipinch simulate --json` (without the wall time, model and energy
    /// budget the CLI adds around it).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::to_py(py, &self.0)
    }
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyOutcome>().is_ok_and(|o| o.get().0 == self.0)
    }
    fn __repr__(&self) -> String {
        format!(
            "Outcome(formed={}, stands={}, peak {:.2} mm before release, {:.2} mm after)",
            py_bool(self.0.formed),
            py_bool(self.0.stands),
            self.0.peak_height_before.0,
            self.0.peak_height_after.0
        )
    }
}

/// States of a run as arrays, time along the first axis: the frames (`RunFile.frames`) or
/// the solver steps (`RunFile.steps`). T states, N nodes, P pads; SI units.
#[pyclass(module = "wipinch", frozen, get_all)]
#[derive(Debug)]
pub(crate) struct States {
    /// Time of each state \[s\], shape (T,), float64.
    t_s: Py<PyArray1<f64>>,
    /// Phase of each state (`press`, `wipe`, `open`, `release`, `settle`, and `insert`, `close`,
    /// `lift` in a trial that pinches), T strings.
    phase: Vec<String>,
    /// Node positions `[x, z]` \[m\], shape (T, N, 2), float64; z of the centreline, the table is
    /// z = 0.
    nodes_m: Py<PyArray3<f64>>,
    /// Contact state of each node, shape (T, N), uint8: an index into `CONTACT_STATES`.
    contacts: Py<PyArray2<u8>>,
    /// Centre of each pad's bottom face `[x, z]` \[m\], shape (T, P, 2), float64.
    pad_center_m: Py<PyArray3<f64>>,
    /// Normal force each pad puts on the cloth \[N\], shape (T, P), float64.
    pad_normal_force_n: Py<PyArray2<f64>>,
    /// Tangential force each pad puts on the cloth, along +x \[N\], shape (T, P), float64.
    pad_tangential_force_n: Py<PyArray2<f64>>,
    /// Whether any node touches each pad, shape (T, P), bool.
    pad_in_contact: Py<PyArray2<bool>>,
    /// Steps only (None for frames): the floor's force on each node `[normal +z, tangential
    /// +x]` \[N\], shape (T, N, 2), float64.
    floor_forces_n: Option<Py<PyArray3<f64>>>,
    /// Steps only: the pads' force on each node `[normal −z (pressing), tangential +x]` \[N\],
    /// shape (T, N, 2), float64.
    pad_forces_n: Option<Py<PyArray3<f64>>>,
    /// Steps only: each step's size \[s\], shape (T,), float64.
    step_s: Option<Py<PyArray1<f64>>>,
}

/// The per-state fields shared by frames and steps.
struct Common<'a> {
    t_s: f64,
    phase: wipinch_sim::Phase,
    nodes_m: &'a [[f64; 2]],
    pads: &'a [FramePad],
    contacts: &'a [ContactState],
}

/// `[x, z]` pairs of every state into one (T, N, 2) array (the one copy).
fn pairs(states: usize, per_state: usize, rows: impl Iterator<Item = [f64; 2]>) -> Array3<f64> {
    let flat: Vec<f64> = rows.flatten().collect();
    Array3::from_shape_vec((states, per_state, 2), flat)
        .expect("every record has one entry per node (RunFile checks the shapes)")
}

impl States {
    fn build(py: Python<'_>, states: &[Common<'_>], extra: Option<StepExtra>) -> Self {
        let t = states.len();
        let n = states.first().map_or(0, |s| s.nodes_m.len());
        let p = states.first().map_or(0, |s| s.pads.len());
        let per_pad = |f: &dyn Fn(&FramePad) -> f64| {
            let v: Vec<f64> = states.iter().flat_map(|s| s.pads.iter().map(f)).collect();
            Array2::from_shape_vec((t, p), v).expect("every record has one entry per pad")
        };
        let contacts: Vec<u8> =
            states.iter().flat_map(|s| s.contacts.iter().map(|&c| contact_code(c))).collect();
        let in_contact: Vec<bool> =
            states.iter().flat_map(|s| s.pads.iter().map(|pad| pad.in_contact)).collect();
        Self {
            t_s: Array1::from_iter(states.iter().map(|s| s.t_s)).into_pyarray(py).unbind(),
            phase: states.iter().map(|s| s.phase.to_string()).collect(),
            nodes_m: pairs(t, n, states.iter().flat_map(|s| s.nodes_m.iter().copied()))
                .into_pyarray(py)
                .unbind(),
            contacts: Array2::from_shape_vec((t, n), contacts)
                .expect("one contact state per node")
                .into_pyarray(py)
                .unbind(),
            pad_center_m: pairs(
                t,
                p,
                states.iter().flat_map(|s| s.pads.iter().map(|q| q.center_m)),
            )
            .into_pyarray(py)
            .unbind(),
            pad_normal_force_n: per_pad(&|q| q.normal_force_n).into_pyarray(py).unbind(),
            pad_tangential_force_n: per_pad(&|q| q.tangential_force_n).into_pyarray(py).unbind(),
            pad_in_contact: Array2::from_shape_vec((t, p), in_contact)
                .expect("one flag per pad")
                .into_pyarray(py)
                .unbind(),
            floor_forces_n: extra
                .as_ref()
                .map(|e| pairs(t, n, e.floor.iter().copied()).into_pyarray(py).unbind()),
            pad_forces_n: extra
                .as_ref()
                .map(|e| pairs(t, n, e.pad.iter().copied()).into_pyarray(py).unbind()),
            step_s: extra.map(|e| Array1::from_vec(e.step_s).into_pyarray(py).unbind()),
        }
    }

    fn frames(py: Python<'_>, run: &wipinch_sim::RunFile) -> Self {
        let states: Vec<Common<'_>> = run
            .frames()
            .map(|f| Common {
                t_s: f.t_s,
                phase: f.phase,
                nodes_m: &f.nodes_m,
                pads: &f.pads,
                contacts: &f.contacts,
            })
            .collect();
        Self::build(py, &states, None)
    }

    fn steps(py: Python<'_>, run: &wipinch_sim::RunFile) -> Self {
        let steps: Vec<&wipinch_sim::StepState> = run.steps().collect();
        let states: Vec<Common<'_>> = steps
            .iter()
            .map(|s| Common {
                t_s: s.t_s,
                phase: s.phase,
                nodes_m: &s.nodes_m,
                pads: &s.pads,
                contacts: &s.contacts,
            })
            .collect();
        let extra = StepExtra {
            floor: steps.iter().flat_map(|s| s.floor_forces_n.iter().copied()).collect(),
            pad: steps.iter().flat_map(|s| s.pad_forces_n.iter().copied()).collect(),
            step_s: steps.iter().map(|s| s.step_s).collect(),
        };
        Self::build(py, &states, Some(extra))
    }
}

/// The step records' contact forces, flattened in state order.
struct StepExtra {
    floor: Vec<[f64; 2]>,
    pad: Vec<[f64; 2]>,
    step_s: Vec<f64>,
}

#[pymethods]
impl States {
    fn __len__(&self) -> usize {
        self.phase.len()
    }
}
