//! `wipinch.sweep`: Monte Carlo success rates of the pinch trial over a grid of conditions
//! (`wipinch sweep`), run on the CLI's threads and stopped by Ctrl-C between trials.

use crate::args::{self, bad};
use crate::fabric::{Fabric, Overridden, fabric_arg};
use crate::interrupt::{self, Cancel};
use pyo3::prelude::*;
use pyo3::types::PyString;
use std::path::PathBuf;
use wipinch_mech::units::{Cm, Mm};
use wipinch_sim::SimParams;
use wipinch_sim::sweep::{MAX_JOBS, MAX_JOBS_PER_CORE, SweepSpec, TrialRecord, Uncertainty, table};

/// The most trials per cell (the CLI's bound).
const MAX_TRIALS: usize = 100_000;

/// Runs a sweep as `wipinch sweep --json` does and returns its model's name and its table's
/// rows (dicts, as the CLI's `"rows"`); `wipinch.sweep` wraps them in a `SweepTable`.
#[pyfunction]
#[pyo3(signature = (scenario=None, *, strip_lengths, fabrics=None, pinch_lengths=None, finger_gaps=None, finger_travels=None, model=None, segment_length=None, trials=10, seed=1, jobs=None, deterministic=false, cv_mu2=None, cv_mu1=None, cv_bending_rigidity=None, cv_areal_weight=None, placement_sd=None, cut_sd=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn sweep_rows<'py>(
    py: Python<'py>,
    scenario: Option<PathBuf>,
    strip_lengths: &Bound<'py, PyAny>,
    fabrics: Option<&Bound<'py, PyAny>>,
    pinch_lengths: Option<&Bound<'py, PyAny>>,
    finger_gaps: Option<&Bound<'py, PyAny>>,
    finger_travels: Option<&Bound<'py, PyAny>>,
    model: Option<&str>,
    segment_length: Option<&Bound<'py, PyAny>>,
    trials: usize,
    seed: u64,
    jobs: Option<usize>,
    deterministic: bool,
    cv_mu2: Option<&Bound<'py, PyAny>>,
    cv_mu1: Option<&Bound<'py, PyAny>>,
    cv_bending_rigidity: Option<&Bound<'py, PyAny>>,
    cv_areal_weight: Option<&Bound<'py, PyAny>>,
    placement_sd: Option<&Bound<'py, PyAny>>,
    cut_sd: Option<&Bound<'py, PyAny>>,
) -> PyResult<(&'static str, Bound<'py, PyAny>)> {
    let mut base = crate::simulate::base_scenario(model, scenario.as_deref())?;
    let fabrics = fabric_list(fabrics, &base.fabric)?;
    let pinch_lengths = match pinch_lengths.filter(|v| !v.is_none()) {
        Some(v) => args::lengths("pinch_lengths", v)?,
        None => vec![base.fingers.pinch_length],
    };
    let finger_gaps =
        match (finger_gaps.filter(|v| !v.is_none()), finger_travels.filter(|v| !v.is_none())) {
            (Some(_), Some(_)) => {
                return Err(bad("finger_gaps", "give finger_gaps or finger_travels, not both"));
            }
            (Some(v), None) => args::lengths("finger_gaps", v)?,
            (None, Some(v)) => {
                let [big_l] = pinch_lengths[..] else {
                    return Err(bad(
                        "finger_travels",
                        "give one pinch length with it (or use finger_gaps)",
                    ));
                };
                args::lengths("finger_travels", v)?.into_iter().map(|d| big_l - d).collect()
            }
            (None, None) => vec![base.finger_gap()],
        };
    if !(1..=MAX_TRIALS).contains(&trials) {
        return Err(bad("trials", format!("{trials}: must be between 1 and {MAX_TRIALS}")));
    }
    if let Some(v) = args::opt_quantity::<Mm>("segment_length", segment_length)? {
        base.strip.segment_length = v;
    }
    let scatter = Scatter {
        cv_mu2: opt_fraction("cv_mu2", cv_mu2)?,
        cv_mu1: opt_fraction("cv_mu1", cv_mu1)?,
        cv_bending_rigidity: opt_fraction("cv_bending_rigidity", cv_bending_rigidity)?,
        cv_areal_weight: opt_fraction("cv_areal_weight", cv_areal_weight)?,
        placement_sd: args::opt_quantity_or_zero::<Cm>("placement_sd", placement_sd)?,
        cut_sd: args::opt_quantity_or_zero::<Cm>("cut_sd", cut_sd)?,
    };
    let uncertainty = scatter.uncertainty(deterministic, &fabrics)?;
    for f in &fabrics {
        args::warn_if_wipe_cannot_work(py, &f.specimen)?;
    }
    let spec = SweepSpec {
        base,
        params: SimParams { frame_interval_s: None, ..SimParams::default() },
        fabrics: fabrics.into_iter().map(|f| f.specimen).collect(),
        pinch_lengths,
        finger_gaps,
        strip_lengths: args::lengths("strip_lengths", strip_lengths)?,
        trials,
        seed,
        uncertainty,
    };
    // Every nominal cell must be a valid scenario (the values that set it are named).
    for cell in spec.cells() {
        let sc = spec.nominal(&cell);
        sc.validate().and_then(|()| wipinch_sim::check_work_bound(&sc, &spec.params)).map_err(
            |e| {
                pyo3::exceptions::PyValueError::new_err(format!(
                    "the cell L = {}, l = {}, L_e = {}: {e}",
                    cell.pinch_length, cell.finger_gap, cell.strip_length
                ))
            },
        )?;
    }
    let jobs = args::jobs(jobs)?;
    let records = interrupt::run(py, |cancel| run_trials(&spec, jobs, cancel))??;
    let model = wipinch_sim::model::Model::of(&spec.base).name();
    Ok((model, crate::to_py(py, &table(&spec, &records))?))
}

/// The sweep's fabrics: a [`Fabric`], names (`"cotton-a,polyester"`), a list of them, or the
/// scenario's fabric.
fn fabric_list(
    value: Option<&Bound<'_, PyAny>>,
    scenario_fabric: &wipinch_mech::Specimen,
) -> PyResult<Vec<Fabric>> {
    let Some(v) = value.filter(|v| !v.is_none()) else {
        return Ok(vec![Fabric {
            specimen: scenario_fabric.clone(),
            overridden: Overridden::default(),
        }]);
    };
    if let Ok(names) = v.cast::<PyString>() {
        // The CLI's `--fabric NAME[,NAME…]`.
        return names.to_cow()?.split(',').map(|n| Fabric::from_catalogue("fabrics", n)).collect();
    }
    if v.cast::<Fabric>().is_ok() {
        return Ok(fabric_arg("fabrics", Some(v))?.into_iter().collect());
    }
    let mut out = Vec::new();
    for item in
        v.try_iter().map_err(|_| bad("fabrics", "expected a Fabric, a name or a list of them"))?
    {
        out.extend(fabric_arg("fabrics", Some(&item?))?);
    }
    if out.is_empty() {
        return Err(bad("fabrics", "no fabric given"));
    }
    Ok(out)
}

fn opt_fraction(param: &str, value: Option<&Bound<'_, PyAny>>) -> PyResult<Option<f64>> {
    value.filter(|v| !v.is_none()).map(|v| args::fraction(param, v)).transpose()
}

/// The scatter arguments as given.
#[derive(Debug)]
struct Scatter {
    cv_mu2: Option<f64>,
    cv_mu1: Option<f64>,
    cv_bending_rigidity: Option<f64>,
    cv_areal_weight: Option<f64>,
    placement_sd: Option<Cm>,
    cut_sd: Option<Cm>,
}

impl Scatter {
    /// The CLI's rule: `deterministic` is no scatter (and takes no coefficient); a sweep of one
    /// measured fabric scatters each measured value by its own uncertainty unless an argument
    /// says otherwise or an override replaced the value; otherwise the defaults.
    fn uncertainty(&self, deterministic: bool, fabrics: &[Fabric]) -> PyResult<Uncertainty> {
        if deterministic {
            let given = [
                self.cv_mu2.is_some(),
                self.cv_mu1.is_some(),
                self.cv_bending_rigidity.is_some(),
                self.cv_areal_weight.is_some(),
                self.placement_sd.is_some(),
                self.cut_sd.is_some(),
            ];
            if given.iter().any(|&g| g) {
                return Err(bad(
                    "deterministic",
                    "no scatter: give it without cv_*, placement_sd and cut_sd",
                ));
            }
            return Ok(Uncertainty::none());
        }
        let d = Uncertainty::default();
        let one = match fabrics {
            [one] => Some(one),
            _ => None,
        };
        let measured = |pick: fn(&wipinch_mech::Provenance) -> Option<&wipinch_mech::Measured>,
                        overridden: fn(&Overridden) -> bool| {
            one.filter(|f| !overridden(&f.overridden))
                .and_then(|f| pick(&f.specimen.measured))
                .map(|m| m.cv)
        };
        Ok(Uncertainty {
            cv_mu2: self
                .cv_mu2
                .or(measured(|p| p.mu2_floor.as_ref(), |o| o.mu2))
                .unwrap_or(d.cv_mu2),
            cv_mu1: self.cv_mu1.or(measured(|p| p.mu1_pad.as_ref(), |o| o.mu1)).unwrap_or(d.cv_mu1),
            cv_bending_rigidity: self
                .cv_bending_rigidity
                .or(measured(|p| p.bending_rigidity_gf_cm2_per_cm.as_ref(), |o| o.bending_rigidity))
                .unwrap_or(d.cv_bending_rigidity),
            cv_areal_weight: self
                .cv_areal_weight
                .or(measured(|p| p.areal_weight_g_per_cm2.as_ref(), |o| o.areal_weight))
                .unwrap_or(d.cv_areal_weight),
            finger_placement_sd: self.placement_sd.map_or(d.finger_placement_sd, Cm::to_mm),
            strip_cut_sd: self.cut_sd.map_or(d.strip_cut_sd, Cm::to_mm),
        })
    }
}

/// The sweep was stopped (Python raises the signal's exception instead).
#[derive(Debug)]
struct Stopped;

impl From<Stopped> for PyErr {
    fn from(_: Stopped) -> Self {
        pyo3::exceptions::PyKeyboardInterrupt::new_err("the sweep was interrupted")
    }
}

/// Every trial of the sweep on `jobs` threads, clamped as `wipinch_sim::sweep::run_trials`
/// clamps the CLI's `--jobs`, in index order (the records do not depend on `jobs`); each
/// trial first looks at `cancel`, so a stop waits for the trials in flight only.
fn run_trials(spec: &SweepSpec, jobs: usize, cancel: &Cancel) -> Result<Vec<TrialRecord>, Stopped> {
    use rayon::prelude::*;
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    let wanted = jobs.clamp(1, MAX_JOBS.min(MAX_JOBS_PER_CORE * cores));
    let pool = std::iter::successors(Some(wanted), |&j| (j > 1).then_some(j / 2))
        .find_map(|j| rayon::ThreadPoolBuilder::new().num_threads(j).build().ok());
    let one = |i: usize| (!cancel.is_set()).then(|| spec.run_trial(i));
    let records: Vec<Option<TrialRecord>> = match &pool {
        Some(pool) => pool.install(|| (0..spec.total_trials()).into_par_iter().map(one).collect()),
        None => (0..spec.total_trials()).map(one).collect(),
    };
    records.into_iter().collect::<Option<Vec<_>>>().ok_or(Stopped)
}
