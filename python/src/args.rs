//! Python arguments into typed values: quantities as strings with a unit (`"6cm"`, the CLI's
//! flags' syntax and messages) or as floats in SI, friction coefficients, fractions, lists and
//! ranges of lengths.
//!
//! A float in SI is written with its SI unit (`0.06` → `"0.06m"`) and read by the same parser
//! as a string, so the conversion stays in `wipinch_mech::units` and the error names the value
//! and what is allowed exactly as the CLI's does.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyInt, PyString};
use wipinch_mech::units::{
    Cm, Deg, Gf, GfCm2PerCm, GfPerCm2, Grams, Mm, Mu, ParseQuantityError, Quantity, parse_positive,
};

/// A `ValueError` whose message names the Python parameter first (`pinch_length: …`).
pub(crate) fn bad(param: &str, message: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(format!("{param}: {message}"))
}

/// A quantity type together with the SI unit a bare float is read in.
pub(crate) trait SiQuantity: Quantity {
    /// The suffix of [`Quantity::UNITS`] that is the SI unit (`"m"` for a length).
    const SI: &'static str;
}

impl SiQuantity for Cm {
    const SI: &'static str = "m";
}
impl SiQuantity for Mm {
    const SI: &'static str = "m";
}
impl SiQuantity for Gf {
    const SI: &'static str = "N";
}
impl SiQuantity for Grams {
    const SI: &'static str = "kg";
}
impl SiQuantity for GfPerCm2 {
    const SI: &'static str = "kg/m2";
}
impl SiQuantity for GfCm2PerCm {
    const SI: &'static str = "N*m2/m";
}
impl SiQuantity for Deg {
    const SI: &'static str = "rad";
}

/// "a" or "an" before `word`, as the CLI writes it.
fn article(word: &str) -> &'static str {
    if word.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" }
}

/// The CLI's parser of a strictly positive quantity (`wipinch --pinch-length`), message and all.
pub(crate) fn parse_quantity<Q: Quantity>(text: &str) -> Result<Q, String> {
    parse_positive::<Q>(text).map_err(|e| match e {
        ParseQuantityError::MissingUnit { .. } | ParseQuantityError::UnknownUnit { .. } => {
            e.to_string()
        }
        _ => format!("{e}, {} {} in {}", article(Q::KIND), Q::KIND, Q::allowed_units()),
    })
}

/// The CLI's parser of a quantity that may also be zero (`0gf`).
pub(crate) fn parse_quantity_or_zero<Q: Quantity>(text: &str) -> Result<Q, String> {
    let is_zero = Q::UNITS.iter().any(|(u, _)| {
        text.trim().strip_suffix(u).is_some_and(|n| n.trim().parse::<f64>() == Ok(0.0))
    });
    if is_zero { Ok(Q::from_paper(0.0)) } else { parse_quantity(text) }
}

/// The text of a quantity argument: a string as given, a float (or int) with `Q`'s SI unit.
fn quantity_text<Q: SiQuantity>(param: &str, value: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(s.to_cow()?.into_owned());
    }
    if value.is_instance_of::<PyFloat>() || value.is_instance_of::<PyInt>() {
        let v: f64 = value.extract()?;
        return Ok(format!("{v}{}", Q::SI));
    }
    Err(bad(
        param,
        format!(
            "expected a string with a unit ({}) or a float in {}, found {}",
            Q::allowed_units(),
            Q::SI,
            value.get_type().name()?
        ),
    ))
}

/// A strictly positive quantity: `"6cm"` or a float in SI.
pub(crate) fn quantity<Q: SiQuantity>(param: &str, value: &Bound<'_, PyAny>) -> PyResult<Q> {
    parse_quantity::<Q>(&quantity_text::<Q>(param, value)?).map_err(|e| bad(param, e))
}

/// An optional [`quantity`] (`None` stays `None`).
pub(crate) fn opt_quantity<Q: SiQuantity>(
    param: &str,
    value: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<Q>> {
    value.filter(|v| !v.is_none()).map(|v| quantity::<Q>(param, v)).transpose()
}

/// An optional quantity that may be zero (an extra force that is off by default).
pub(crate) fn opt_quantity_or_zero<Q: SiQuantity>(
    param: &str,
    value: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<Q>> {
    value
        .filter(|v| !v.is_none())
        .map(|v| {
            parse_quantity_or_zero::<Q>(&quantity_text::<Q>(param, v)?).map_err(|e| bad(param, e))
        })
        .transpose()
}

/// A friction coefficient within [`Mu::RANGE`] (a float, or its text), with the CLI's message.
pub(crate) fn mu(param: &str, value: &Bound<'_, PyAny>) -> PyResult<Mu> {
    let text = match value.cast::<PyString>() {
        Ok(s) => s.to_cow()?.into_owned(),
        Err(_) => value.extract::<f64>().map_err(|_| bad(param, "expected a number"))?.to_string(),
    };
    let (min, max) = Mu::RANGE;
    match text.trim().parse::<f64>() {
        Ok(v) if (min..=max).contains(&v) => Ok(Mu(v)),
        Ok(_) => Err(bad(
            param,
            format!(
                "friction coefficient `{text}` must be a number greater than zero, between {min} \
                 and {max}"
            ),
        )),
        Err(_) => Err(bad(
            param,
            format!("`{text}` is not a number (a friction coefficient, greater than zero)"),
        )),
    }
}

/// A coefficient of variation: `"10%"` or `0.1`, from 0 up to (not including) 1/3, as the
/// CLI's `--cv-*`.
pub(crate) fn fraction(param: &str, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    let text = match value.cast::<PyString>() {
        Ok(s) => s.to_cow()?.into_owned(),
        Err(_) => value.extract::<f64>().map_err(|_| bad(param, "expected a number"))?.to_string(),
    };
    let t = text.trim();
    let (number, scale) = match t.strip_suffix('%') {
        Some(n) => (n.trim(), 0.01),
        None => (t, 1.0),
    };
    let v = number
        .parse::<f64>()
        .map_err(|_| bad(param, format!("`{text}` is not a fraction (write `10%` or `0.1`)")))?
        * scale;
    if (0.0..1.0 / 3.0).contains(&v) {
        Ok(v)
    } else {
        Err(bad(param, format!("`{text}` must be at least 0 and below 33.3 %")))
    }
}

/// The most values a list or range of lengths may hold (the CLI's bound).
const MAX_VALUES: usize = 1000;

/// Lengths of a sweep axis: a string as the CLI's (`"10cm,15cm"` or `"10cm..30cm/2cm"`, both
/// ends included) or a sequence of strings with units and floats in metres.
pub(crate) fn lengths(param: &str, value: &Bound<'_, PyAny>) -> PyResult<Vec<Cm>> {
    if let Ok(s) = value.cast::<PyString>() {
        let text = &*s.to_cow()?;
        return lengths_text(text).map_err(|m| bad(param, format!("{text}: {m}")));
    }
    if value.is_instance_of::<PyFloat>() || value.is_instance_of::<PyInt>() {
        return Ok(vec![quantity::<Cm>(param, value)?]);
    }
    let mut out = Vec::new();
    for item in value.try_iter().map_err(|_| {
        bad(
            param,
            "expected lengths: a list such as [\"10cm\", 0.15] or a range \"10cm..30cm/2cm\"",
        )
    })? {
        out.push(quantity::<Cm>(param, &item?)?);
        if out.len() > MAX_VALUES {
            return Err(bad(param, format!("more than {MAX_VALUES} values")));
        }
    }
    if out.is_empty() {
        return Err(bad(param, "no lengths given"));
    }
    Ok(out)
}

/// The CLI's `10cm,15cm,20cm` or `10cm..30cm/2cm`, with its messages.
fn lengths_text(text: &str) -> Result<Vec<Cm>, String> {
    let one = |t: &str| parse_quantity::<Cm>(t);
    if let Some((start, rest)) = text.split_once("..") {
        let (end, step) =
            rest.split_once('/').ok_or("a range needs a step: `10cm..30cm/2cm`".to_string())?;
        let (start, end, step) = (one(start)?, one(end)?, one(step)?);
        if end < start {
            return Err("the range ends before it starts".into());
        }
        // The CLI's rounding allowance: a range that ends on a step boundary includes its end.
        let count = ((end.0 - start.0) / step.0 + 1e-9).floor() as usize + 1;
        if count > MAX_VALUES {
            return Err(format!("{count} values; at most {MAX_VALUES}"));
        }
        Ok((0..count).map(|k| Cm(start.0 + k as f64 * step.0)).collect())
    } else {
        let v: Vec<Cm> = text.split(',').map(|t| one(t.trim())).collect::<Result<_, _>>()?;
        if v.len() > MAX_VALUES {
            return Err(format!("{} values; at most {MAX_VALUES}", v.len()));
        }
        Ok(v)
    }
}

/// A model by name (`"hysteretic"`, `"kinetic"`, `"ideal"`), with the CLI's message.
pub(crate) fn model(param: &str, name: &str) -> PyResult<wipinch_sim::model::Model> {
    use wipinch_sim::model::Model;
    Model::from_name(name).ok_or_else(|| {
        let known = Model::ALL.map(|m| m.name()).join(", ");
        bad(param, format!("`{name}` is not a model; known: {known}"))
    })
}

/// A signed quantity (`"-12cm"`, `"0deg"`) in the paper unit, as the CLI's `--at`.
pub(crate) fn signed<Q: SiQuantity>(param: &str, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    let text = quantity_text::<Q>(param, value)?;
    let t = text.trim();
    let parsed = match t.strip_prefix('-') {
        Some(rest) => parse_quantity_or_zero::<Q>(rest).map(|q| -q.paper()),
        None => parse_quantity_or_zero::<Q>(t.strip_prefix('+').unwrap_or(t)).map(|q| q.paper()),
    };
    parsed.map_err(|e| bad(param, e))
}

/// The largest configuration or data file read \[bytes\] (the CLI's bound for run and plan
/// files).
pub(crate) const MAX_DATA_BYTES: u64 = 256 << 20;

/// Reads a UTF-8 file of at most `limit` bytes; errors name `param` and the path.
pub(crate) fn read_text(param: &str, path: &std::path::Path, limit: u64) -> PyResult<String> {
    use std::io::Read;
    let shown = path.display();
    let cannot = |e: std::io::Error| bad(param, format!("{shown}: cannot read: {e}"));
    let file = std::fs::File::open(path).map_err(cannot)?;
    if file.metadata().map_err(cannot)?.is_dir() {
        return Err(bad(param, format!("{shown}: is a folder; give a regular file")));
    }
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes).map_err(cannot)?;
    if bytes.len() as u64 > limit {
        return Err(bad(
            param,
            format!("{shown}: larger than {} MiB, the most this input may hold", limit >> 20),
        ));
    }
    String::from_utf8(bytes).map_err(|_| bad(param, format!("{shown}: not UTF-8 text")))
}

/// The CLI's `--jobs` bound.
const MAX_JOBS: usize = 1024;

/// `jobs=`: worker threads, 1 to [`MAX_JOBS`] as the CLI's `--jobs`; default: the machine's
/// cores.
pub(crate) fn jobs(value: Option<usize>) -> PyResult<usize> {
    match value {
        None => Ok(std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)),
        Some(j) if (1..=MAX_JOBS).contains(&j) => Ok(j),
        Some(j) => Err(bad("jobs", format!("{j} is not in 1..={MAX_JOBS}"))),
    }
}

/// Warns (a Python `UserWarning`, as the CLI's `warning:` line) that a wipe cannot work on
/// `s`: where the floor holds the cloth at least as hard as the pads do (μ2 ≥ μ1), Eq. 9
/// fails whatever the masses and forces. The run goes on; its verdict is the check.
pub(crate) fn warn_if_wipe_cannot_work(py: Python<'_>, s: &wipinch_mech::Specimen) -> PyResult<()> {
    let (mu1, mu2) = (s.mu1_pad.0, s.mu2_floor.0);
    if mu2 < mu1 {
        return Ok(());
    }
    let message = std::ffi::CString::new(format!(
        "{}: μ2 = {mu2} (floor) is not below μ1 = {mu1} (pads): Eq. 9 cannot hold, the pads \
         cannot drag the cloth and the wipe cannot work",
        s.fabric.name
    ))
    .map_err(|e| bad("fabric", e))?;
    let category = py.get_type::<pyo3::exceptions::PyUserWarning>();
    PyErr::warn(py, category.as_any(), &message, 1)
}
