//! `wipinch._wipinch`: the native part of the `wipinch` Python package — a thin PyO3 layer over
//! the library crates, as the CLI is (arguments into typed configurations, the libraries' own
//! calls, the answers as Python objects and NumPy arrays). The Python part (`wipinch/`) adds
//! the sweep table's `to_pandas` and the type stubs.

mod analyze;
mod args;
mod fabric;
mod interrupt;
mod plan;
mod simulate;
mod sweep;

use pyo3::prelude::*;

/// The largest configuration file read (fabric, scenario, hand and plan-parameter TOML)
/// \[bytes\], the CLI's bound.
pub(crate) const MAX_CONFIG_BYTES: u64 = 1 << 20;

/// A serde value (an outcome, a table, a plan) as the Python objects `json.loads` makes of the
/// CLI's `--json` text for it (dicts, lists, ints, floats, strings, None), without a text
/// between: through the same `serde_json::Value` the CLI prints.
pub(crate) fn to_py<'py, T: serde::Serialize + ?Sized>(
    py: Python<'py>,
    value: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let v = serde_json::to_value(value)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    json_to_py(py, &v)
}

/// One JSON value as a Python object.
fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use pyo3::IntoPyObjectExt;
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_bound_py_any(py)?,
        Value::Number(n) => match (n.as_u64(), n.as_i64()) {
            (Some(u), _) => u.into_bound_py_any(py)?,
            (None, Some(i)) => i.into_bound_py_any(py)?,
            // Neither integer: a finite float (JSON has no other numbers).
            _ => n.as_f64().unwrap_or(f64::NAN).into_bound_py_any(py)?,
        },
        Value::String(s) => s.into_bound_py_any(py)?,
        Value::Array(items) => {
            let list = pyo3::types::PyList::empty(py);
            for item in items {
                list.append(json_to_py(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = pyo3::types::PyDict::new(py);
            for (k, item) in map {
                dict.set_item(k, json_to_py(py, item)?)?;
            }
            dict.into_any()
        }
    })
}

/// Plan, simulate and check single-arm fabric pinching by wiping deformation (the native
/// module; import `wipinch`).
#[pymodule]
mod _wipinch {
    #[pymodule_export]
    use super::analyze::{Analysis, analyze};
    #[pymodule_export]
    use super::fabric::Fabric;
    #[pymodule_export]
    use super::plan::{Plan, Trajectory, plan};
    #[pymodule_export]
    use super::simulate::{PyOutcome, RunFile, States, simulate};
    #[pymodule_export]
    use super::sweep::sweep_rows;

    use pyo3::prelude::*;

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add("CONTACT_STATES", super::simulate::CONTACT_STATES.to_vec())?;
        m.add("MODELS", wipinch_sim::model::Model::ALL.map(|m| m.name()).to_vec())?;
        m.add("__version__", env!("CARGO_PKG_VERSION"))?;
        Ok(())
    }
}
