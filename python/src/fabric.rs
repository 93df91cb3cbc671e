//! `wipinch.Fabric`: a catalogue fabric or one `[[fabric]]` table of a TOML file, with keyword
//! overrides (the CLI's `--fabric`, `--fabric-file`, `--mu1 --mu2 --areal-weight
//! --bending-rigidity --width`).

use crate::args::{self, bad};
use pyo3::prelude::*;
use pyo3::types::PyString;
use std::path::PathBuf;
use wipinch_mech::units::{Cm, GfCm2PerCm, GfPerCm2};
use wipinch_mech::{Catalogue, Specimen};

/// The fabric the CLI uses when none is named: the paper's handkerchief.
pub(crate) const DEFAULT_FABRIC: &str = "handkerchief";

/// Which properties keyword overrides changed (a sweep of one measured fabric scatters each
/// measured value by its own uncertainty unless an override replaced it, as the CLI's).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct Overridden {
    pub(crate) mu1: bool,
    pub(crate) mu2: bool,
    pub(crate) areal_weight: bool,
    pub(crate) bending_rigidity: bool,
}

/// A fabric with the friction of its setup: a catalogue name (`Fabric("cotton")`), a fabric
/// TOML with one `[[fabric]]` table (`Fabric(file="cloth.toml")`), and keyword overrides with
/// units as strings or floats in SI (`mu2=0.8, bending_rigidity="0.06gf*cm2/cm", width=0.02`).
#[pyclass(module = "wipinch", frozen, eq)]
#[derive(Debug, Clone)]
pub(crate) struct Fabric {
    pub(crate) specimen: Specimen,
    pub(crate) overridden: Overridden,
}

/// Two fabrics with the same values are equal, however they were made.
impl PartialEq for Fabric {
    fn eq(&self, other: &Self) -> bool {
        self.specimen == other.specimen
    }
}

#[pymethods]
impl Fabric {
    #[new]
    #[pyo3(signature = (name=None, *, file=None, mu1=None, mu2=None, areal_weight=None, bending_rigidity=None, width=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        name: Option<&str>,
        file: Option<PathBuf>,
        mu1: Option<&Bound<'_, PyAny>>,
        mu2: Option<&Bound<'_, PyAny>>,
        areal_weight: Option<&Bound<'_, PyAny>>,
        bending_rigidity: Option<&Bound<'_, PyAny>>,
        width: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let specimen = match (name, &file) {
            (Some(_), Some(_)) => {
                return Err(bad("file", "give a catalogue name or a file, not both"));
            }
            (_, Some(path)) => from_file(path)?,
            (name, None) => catalogue_fabric("name", name.unwrap_or(DEFAULT_FABRIC))?,
        };
        let overrides = Overrides {
            mu1: mu1.filter(|v| !v.is_none()).map(|v| args::mu("mu1", v)).transpose()?,
            mu2: mu2.filter(|v| !v.is_none()).map(|v| args::mu("mu2", v)).transpose()?,
            areal_weight: args::opt_quantity::<GfPerCm2>("areal_weight", areal_weight)?,
            bending_rigidity: args::opt_quantity::<GfCm2PerCm>(
                "bending_rigidity",
                bending_rigidity,
            )?,
            width: args::opt_quantity::<Cm>("width", width)?,
        };
        Ok(overrides.apply(specimen))
    }

    /// The catalogue's fabric names.
    #[staticmethod]
    fn names() -> Vec<String> {
        Catalogue::embedded().specimens().iter().map(|s| s.fabric.name.clone()).collect()
    }

    /// The fabric's name (a fabric changed by overrides says so: `cotton (modified: --mu2 0.8)`,
    /// as the CLI names it).
    #[getter]
    fn name(&self) -> &str {
        &self.specimen.fabric.name
    }

    /// Where the numbers come from.
    #[getter]
    fn source(&self) -> &str {
        &self.specimen.fabric.source
    }

    /// μ1, static friction of the pads on the cloth.
    #[getter]
    fn mu1(&self) -> f64 {
        self.specimen.mu1_pad.0
    }

    /// μ2, static friction of the cloth on the table.
    #[getter]
    fn mu2(&self) -> f64 {
        self.specimen.mu2_floor.0
    }

    /// Areal weight ρ \[g/cm²\].
    #[getter]
    fn areal_weight_g_per_cm2(&self) -> f64 {
        self.specimen.fabric.areal_weight.0
    }

    /// Bending rigidity per width K′ \[gf·cm²/cm\].
    #[getter]
    fn bending_rigidity_gf_cm2_per_cm(&self) -> f64 {
        self.specimen.fabric.bending_rigidity.0
    }

    /// Strip width w \[cm\].
    #[getter]
    fn width_cm(&self) -> f64 {
        self.specimen.fabric.width.0
    }

    /// Thickness \[mm\], if known.
    #[getter]
    fn thickness_mm(&self) -> Option<f64> {
        self.specimen.fabric.thickness.map(|t| t.0)
    }

    /// The fabric as one `[[fabric]]` table in the catalogue's schema (a dict).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::to_py(py, &self.specimen)
    }

    /// The fabric as a fabric TOML file's text (`Fabric(file=…)` reads it back).
    fn to_toml(&self) -> PyResult<String> {
        /// A fabric TOML file of one table.
        #[derive(serde::Serialize)]
        struct File<'a> {
            fabric: [&'a Specimen; 1],
        }
        toml::to_string(&File { fabric: [&self.specimen] })
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
    }

    fn __repr__(&self) -> String {
        let s = &self.specimen;
        format!(
            "Fabric({:?}: ρ = {} g/cm², K′ = {} gf·cm²/cm, w = {} cm, μ1 = {}, μ2 = {})",
            s.fabric.name,
            s.fabric.areal_weight.0,
            s.fabric.bending_rigidity.0,
            s.fabric.width.0,
            s.mu1_pad.0,
            s.mu2_floor.0
        )
    }
}

/// The property overrides, each parsed finite, positive and within its physical range.
#[derive(Debug, Default)]
struct Overrides {
    mu1: Option<wipinch_mech::units::Mu>,
    mu2: Option<wipinch_mech::units::Mu>,
    areal_weight: Option<GfPerCm2>,
    bending_rigidity: Option<GfCm2PerCm>,
    width: Option<Cm>,
}

impl Overrides {
    /// The CLI's `apply_overrides`: a fabric they change is no longer the one its name names;
    /// its name says so (`handkerchief (modified: --mu2 0.8)`, the CLI's words, so that tables
    /// from Python and from the CLI agree) and its source records the changes.
    fn apply(self, mut s: Specimen) -> Fabric {
        let mut changed = Vec::new();
        let mut set = |flag: &str, unit: &str, target: &mut f64, v: Option<f64>| {
            if let Some(v) = v
                && v != *target
            {
                *target = v;
                changed.push(format!("{flag} {v}{unit}"));
            }
        };
        let f = &mut s.fabric;
        set("--mu1", "", &mut s.mu1_pad.0, self.mu1.map(|v| v.0));
        set("--mu2", "", &mut s.mu2_floor.0, self.mu2.map(|v| v.0));
        set("--areal-weight", "g/cm2", &mut f.areal_weight.0, self.areal_weight.map(|v| v.0));
        let k = self.bending_rigidity.map(|v| v.0);
        set("--bending-rigidity", "gf*cm2/cm", &mut f.bending_rigidity.0, k);
        set("--width", "cm", &mut f.width.0, self.width.map(|v| v.0));
        if !changed.is_empty() {
            let flags = changed.join(", ");
            f.name = format!("{} (modified: {flags})", f.name);
            f.source = format!("{}; changed by {flags}", f.source);
        }
        let overridden = Overridden {
            mu1: self.mu1.is_some(),
            mu2: self.mu2.is_some(),
            areal_weight: self.areal_weight.is_some(),
            bending_rigidity: self.bending_rigidity.is_some(),
        };
        Fabric { specimen: s, overridden }
    }
}

impl Fabric {
    /// The catalogue's fabric `name`, unchanged; the error names `param`.
    pub(crate) fn from_catalogue(param: &str, name: &str) -> PyResult<Self> {
        Ok(Self { specimen: catalogue_fabric(param, name)?, overridden: Overridden::default() })
    }
}

/// The catalogue's fabric `name`; the error suggests the nearest names.
fn catalogue_fabric(param: &str, name: &str) -> PyResult<Specimen> {
    Catalogue::embedded().get(name.trim()).cloned().map_err(|e| bad(param, e))
}

/// The one `[[fabric]]` table of a fabric TOML file.
fn from_file(path: &std::path::Path) -> PyResult<Specimen> {
    let shown = path.display().to_string();
    let text = args::read_text("file", path, crate::MAX_CONFIG_BYTES)?;
    let cat = Catalogue::from_toml(&text, Some(&shown))
        .map_err(|e| bad("file", format!("{shown}: {e}")))?;
    match cat.specimens() {
        [one] => Ok(one.clone()),
        many => Err(bad(
            "file",
            format!("{shown}: expected exactly one [[fabric]] table, found {}", many.len()),
        )),
    }
}

/// A `fabric=` argument: a [`Fabric`], a catalogue name, or `None`.
pub(crate) fn fabric_arg(
    param: &str,
    value: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<Fabric>> {
    let Some(v) = value.filter(|v| !v.is_none()) else { return Ok(None) };
    if let Ok(f) = v.cast::<Fabric>() {
        return Ok(Some(f.get().clone()));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Fabric::from_catalogue(param, &s.to_cow()?).map(Some);
    }
    Err(bad(
        param,
        format!("expected a wipinch.Fabric or a catalogue name, found {}", v.get_type().name()?),
    ))
}
