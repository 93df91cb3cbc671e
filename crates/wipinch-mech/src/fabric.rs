//! Fabric properties, the contact data of the paper's setup, and the embedded catalogue
//! (`data/fabrics.toml`, every specimen of SPEC §3).

use crate::Error;
use crate::units::{Cm, GfCm2PerCm, GfPerCm2, Mu};
use serde::{Deserialize, Serialize};

/// The paper's silicone-rubber pad on the handkerchief (Table 1), used when a specimen gives no μ1.
pub const DEFAULT_MU1_PAD: Mu = Mu(2.07);

/// The material of a fabric strip.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fabric {
    /// Catalogue name.
    pub name: String,
    /// Areal weight ρ [g/cm², read as gf/cm²].
    pub areal_weight: GfPerCm2,
    /// Bending rigidity per unit width K′ [gf·cm²/cm] (KES-FB2 B).
    pub bending_rigidity: GfCm2PerCm,
    /// Strip width w \[cm\].
    pub width: Cm,
    /// Thickness, if known \[cm\].
    pub thickness: Option<Cm>,
    /// KES surface friction coefficient (MIU), if measured.
    pub kes_friction: Option<Mu>,
    /// Where the numbers come from.
    pub source: String,
}

/// A fabric with the friction coefficients of the setup it was measured in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Specimen {
    /// The material.
    pub fabric: Fabric,
    /// μ1, static friction pad–fabric.
    pub mu1_pad: Mu,
    /// μ2, static friction fabric–floor.
    pub mu2_floor: Mu,
}

/// One `[\[fabric\]]` table of a catalogue TOML file, exactly as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct FabricRecord {
    name: String,
    #[serde(default)]
    source: String,
    areal_weight_g_per_cm2: f64,
    bending_rigidity_gf_cm2_per_cm: f64,
    width_cm: f64,
    mu2_floor: f64,
    mu1_pad: Option<f64>,
    thickness_mm: Option<f64>,
    kes_friction: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CatalogueFile {
    fabric: Vec<FabricRecord>,
}

fn positive(field: &str, name: &str, v: f64) -> Result<f64, Error> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(Error::OutOfRange {
            field: format!("fabric `{name}`: {field}"),
            value: v,
            allowed: "a finite number greater than zero",
        })
    }
}

impl FabricRecord {
    fn validate(self) -> Result<Specimen, Error> {
        let n = self.name.trim().to_string();
        if n.is_empty() {
            return Err(Error::FabricToml {
                origin: None,
                message: "`name` must not be empty".into(),
            });
        }
        let opt = |field: &str, v: Option<f64>| v.map(|v| positive(field, &n, v)).transpose();
        Ok(Specimen {
            fabric: Fabric {
                areal_weight: GfPerCm2(positive(
                    "areal_weight_g_per_cm2",
                    &n,
                    self.areal_weight_g_per_cm2,
                )?),
                bending_rigidity: GfCm2PerCm(positive(
                    "bending_rigidity_gf_cm2_per_cm",
                    &n,
                    self.bending_rigidity_gf_cm2_per_cm,
                )?),
                width: Cm(positive("width_cm", &n, self.width_cm)?),
                thickness: opt("thickness_mm", self.thickness_mm)?.map(|mm| Cm(mm / 10.0)),
                kes_friction: opt("kes_friction", self.kes_friction)?.map(Mu),
                source: self.source,
                name: n.clone(),
            },
            mu1_pad: opt("mu1_pad", self.mu1_pad)?.map_or(DEFAULT_MU1_PAD, Mu),
            mu2_floor: Mu(positive("mu2_floor", &n, self.mu2_floor)?),
        })
    }
}

/// A set of specimens, looked up by name.
#[derive(Debug, Clone, PartialEq)]
pub struct Catalogue {
    specimens: Vec<Specimen>,
}

const EMBEDDED: &str = include_str!("../data/fabrics.toml");

impl Catalogue {
    /// The embedded catalogue of the paper's specimens.
    pub fn embedded() -> Self {
        Self::from_toml(EMBEDDED, None).expect("the embedded catalogue is valid (tested)")
    }

    /// Parses a catalogue: one or more `[\[fabric\]]` tables (see `data/fabrics.toml` for the schema).
    /// `origin` (e.g. a path) is only used in error messages.
    pub fn from_toml(text: &str, origin: Option<&str>) -> Result<Self, Error> {
        let file: CatalogueFile = toml::from_str(text).map_err(|e| Error::FabricToml {
            origin: origin.map(str::to_string),
            message: e.to_string().trim().replace('\n', " "),
        })?;
        let mut specimens: Vec<Specimen> = Vec::with_capacity(file.fabric.len());
        for rec in file.fabric {
            let s = rec.validate().map_err(|e| match e {
                Error::FabricToml { message, .. } => {
                    Error::FabricToml { origin: origin.map(str::to_string), message }
                }
                other => other,
            })?;
            if specimens.iter().any(|o| o.fabric.name == s.fabric.name) {
                return Err(Error::DuplicateFabric { name: s.fabric.name });
            }
            specimens.push(s);
        }
        Ok(Self { specimens })
    }

    /// All specimens, in file order.
    pub fn specimens(&self) -> &[Specimen] {
        &self.specimens
    }

    /// The specimen called `name`, or an error that suggests the nearest names.
    pub fn get(&self, name: &str) -> Result<&Specimen, Error> {
        if let Some(s) = self.specimens.iter().find(|s| s.fabric.name == name) {
            return Ok(s);
        }
        let mut scored: Vec<(usize, &str)> = self
            .specimens
            .iter()
            .map(|s| (edit_distance(&name.to_lowercase(), &s.fabric.name), s.fabric.name.as_str()))
            .collect();
        scored.sort();
        let best = scored.first().map_or(usize::MAX, |b| b.0);
        let suggestions = scored
            .iter()
            .filter(|(d, n)| *d == best && *d <= (n.len() / 2).max(3))
            .map(|(_, n)| n.to_string())
            .collect();
        Err(Error::UnknownFabric {
            name: name.to_string(),
            suggestions,
            known: self.specimens.iter().map(|s| s.fabric.name.clone()).collect(),
        })
    }
}

/// Levenshtein distance, for "did you mean" suggestions.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, &cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb)).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_basics() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("cotton-a", "cotton-a"), 0);
    }
}
