//! The paper's measurements as data: Table 2 (success rates of the pinch, handkerchief,
//! L = 6 cm, 10 trials per cell), shipped in `data/paper-table2.json`, and Table 3b (cotton A,
//! cotton B and polyester at L = 6 cm, l = 4 cm on a wood floor), in `data/paper-table3b.json`.
//! Together they are the paper's whole evidence; [`measured_pct`] looks a cell up in either.

use serde::Deserialize;
use std::collections::BTreeMap;

const TABLE2_JSON: &str = include_str!("../data/paper-table2.json");
const TABLE3B_JSON: &str = include_str!("../data/paper-table3b.json");

/// Table 2 of the paper: for each gap l, the measured success rate per strip length.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Table2 {
    /// Citation.
    pub source: String,
    /// Catalogue name of the fabric measured.
    pub fabric: String,
    /// How the experiment was set up.
    pub setup: String,
    /// Pinch length L \[cm\].
    pub pinch_length_cm: f64,
    /// Trials per cell.
    pub trials_per_cell: usize,
    /// The paper's success criterion.
    pub success: String,
    /// What l means.
    pub l_note: String,
    /// One row per gap l.
    pub rows: Vec<Table2Row>,
    /// What the keys of `success_rate_pct` are.
    pub keys_of_success_rate_pct: String,
}

/// One row of Table 2.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Table2Row {
    /// Gap l between the fingertips after the wipe \[cm\].
    pub l_cm: f64,
    /// Success rate \[%\] by strip length L_e in cm (the keys are whole centimetres).
    pub success_rate_pct: BTreeMap<String, f64>,
}

/// Strip lengths, gaps and pinch lengths closer than this are the same \[cm\].
const SAME_CM: f64 = 1e-6;

impl Table2Row {
    /// The row's cells as `(strip length [cm], success rate [%])`, by strip length.
    pub fn cells(&self) -> Vec<(f64, f64)> {
        let mut cells: Vec<(f64, f64)> = self
            .success_rate_pct
            .iter()
            .filter_map(|(k, &v)| Some((k.parse::<f64>().ok()?, v)))
            .collect();
        cells.sort_by(|a, b| a.0.total_cmp(&b.0));
        cells
    }
}

impl Table2 {
    /// The embedded table.
    pub fn embedded() -> Self {
        serde_json::from_str(TABLE2_JSON).expect("the embedded Table 2 is valid (tested)")
    }

    /// The row of this fabric, L and l (all in cm), if the paper measured it.
    pub fn row(&self, fabric: &str, pinch_cm: f64, l_cm: f64) -> Option<&Table2Row> {
        if fabric != self.fabric || (pinch_cm - self.pinch_length_cm).abs() > SAME_CM {
            return None;
        }
        self.rows.iter().find(|r| (r.l_cm - l_cm).abs() < SAME_CM)
    }

    /// The measured success rate \[%\] for this fabric, L, l and strip length (all in cm), if
    /// the paper measured that cell.
    pub fn success_rate_pct(
        &self,
        fabric: &str,
        pinch_cm: f64,
        l_cm: f64,
        strip_cm: f64,
    ) -> Option<f64> {
        rate_at(&self.row(fabric, pinch_cm, l_cm)?.success_rate_pct, strip_cm)
    }
}

/// The rate \[%\] of a table row's cell at `strip_cm` (its keys are strip lengths in cm).
fn rate_at(rates: &BTreeMap<String, f64>, strip_cm: f64) -> Option<f64> {
    rates
        .iter()
        .find(|(k, _)| k.parse::<f64>().is_ok_and(|len| (len - strip_cm).abs() < SAME_CM))
        .map(|(_, &v)| v)
}

/// Table 3b of the paper: the success rates of the other fabrics, one row per fabric, all at
/// one L and l.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Table3b {
    /// Citation.
    pub source: String,
    /// How the experiment was set up.
    pub setup: String,
    /// Pinch length L \[cm\].
    pub pinch_length_cm: f64,
    /// Gap l between the fingertips after the wipe \[cm\].
    pub l_cm: f64,
    /// Trials per cell.
    pub trials_per_cell: usize,
    /// The paper's success criterion.
    pub success: String,
    /// What the paper remarks on these results.
    pub paper_remark: String,
    /// The fabrics' properties as Table 3 prints them (the catalogue holds the same values).
    pub fabrics: BTreeMap<String, BTreeMap<String, f64>>,
    /// One row per fabric.
    pub rows: Vec<Table3bRow>,
    /// What the keys of `success_rate_pct` are.
    pub keys_of_success_rate_pct: String,
}

/// One row of Table 3b.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Table3bRow {
    /// Catalogue name of the fabric.
    pub fabric: String,
    /// Success rate \[%\] by strip length L_e in cm (the keys are whole centimetres).
    pub success_rate_pct: BTreeMap<String, f64>,
}

impl Table3b {
    /// The embedded table.
    pub fn embedded() -> Self {
        serde_json::from_str(TABLE3B_JSON).expect("the embedded Table 3b is valid (tested)")
    }

    /// The measured success rate \[%\] for this fabric, L, l and strip length (all in cm), if
    /// the paper measured that cell.
    pub fn success_rate_pct(
        &self,
        fabric: &str,
        pinch_cm: f64,
        l_cm: f64,
        strip_cm: f64,
    ) -> Option<f64> {
        if (pinch_cm - self.pinch_length_cm).abs() > SAME_CM || (l_cm - self.l_cm).abs() > SAME_CM {
            return None;
        }
        let row = self.rows.iter().find(|r| r.fabric == fabric)?;
        rate_at(&row.success_rate_pct, strip_cm)
    }
}

/// The paper's measured success rate \[%\] of a cell — fabric, L, l and strip length, all in
/// cm — from Table 2 or Table 3b, if the paper measured it.
pub fn measured_pct(fabric: &str, pinch_cm: f64, l_cm: f64, strip_cm: f64) -> Option<f64> {
    use std::sync::OnceLock;
    static TABLES: OnceLock<(Table2, Table3b)> = OnceLock::new();
    let (t2, t3) = TABLES.get_or_init(|| (Table2::embedded(), Table3b::embedded()));
    t2.success_rate_pct(fabric, pinch_cm, l_cm, strip_cm)
        .or_else(|| t3.success_rate_pct(fabric, pinch_cm, l_cm, strip_cm))
}

#[cfg(test)]
mod tests {
    use super::{Table2, Table3b, measured_pct};

    #[test]
    fn embedded_table3b_holds_the_papers_twenty_one_cells() {
        let t = Table3b::embedded();
        assert_eq!((t.trials_per_cell, t.l_cm), (10, 4.0));
        let cells: usize = t.rows.iter().map(|r| r.success_rate_pct.len()).sum();
        assert_eq!(cells, 21);
        assert_eq!(t.success_rate_pct("polyester", 6.0, 4.0, 16.0), Some(30.0));
        assert_eq!(t.success_rate_pct("cotton-b", 6.0, 4.0, 12.0), Some(20.0));
        assert_eq!(t.success_rate_pct("cotton-b", 6.0, 3.0, 12.0), None);
        assert_eq!(measured_pct("cotton-a", 6.0, 4.0, 10.0), Some(0.0));
        assert_eq!(measured_pct("handkerchief", 6.0, 3.0, 15.0), Some(80.0));
        assert_eq!(measured_pct("handkerchief", 6.0, 4.0, 16.0), None);
    }

    #[test]
    fn embedded_table2_holds_the_papers_nine_cells() {
        let t = Table2::embedded();
        assert_eq!(t.trials_per_cell, 10);
        assert_eq!(t.rows.len(), 3);
        assert_eq!(t.success_rate_pct("handkerchief", 6.0, 3.0, 15.0), Some(80.0));
        assert_eq!(t.success_rate_pct("handkerchief", 6.0, 4.0, 20.0), Some(100.0));
        assert_eq!(t.success_rate_pct("handkerchief", 6.0, 3.0, 12.0), None);
        assert_eq!(t.success_rate_pct("polyester", 6.0, 3.0, 15.0), None);
    }
}
