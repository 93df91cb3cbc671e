//! `wipinch fabrics`: the embedded catalogue as a table or JSON.

use crate::cli::FabricsArgs;
use anyhow::Result;
use serde_json::json;
use std::io::Write;
use wipinch_mech::Catalogue;

pub(crate) fn run(args: &FabricsArgs) -> Result<()> {
    let cat = Catalogue::embedded();
    if args.json {
        let rows: Vec<_> = cat
            .specimens()
            .iter()
            .map(|s| {
                let f = &s.fabric;
                json!({
                    "name": f.name,
                    "areal_weight_g_per_cm2": f.areal_weight.0,
                    "bending_rigidity_gf_cm2_per_cm": f.bending_rigidity.0,
                    "width_cm": f.width.0,
                    "thickness_mm": f.thickness.map(|t| t.mm()),
                    "mu1_pad": s.mu1_pad.0,
                    "mu2_floor": s.mu2_floor.0,
                    "kes_friction": f.kes_friction.map(|m| m.0),
                    "source": f.source,
                })
            })
            .collect();
        return super::print_json(&serde_json::Value::Array(rows));
    }
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "{:<13} {:>10} {:>14} {:>8} {:>6} {:>6} {:>6}  source",
        "name", "ρ [g/cm²]", "K′ [gf·cm²/cm]", "w [cm]", "μ1", "μ2", "KES μ"
    )?;
    for s in cat.specimens() {
        let f = &s.fabric;
        writeln!(
            out,
            "{:<13} {:>10.3e} {:>14.3e} {:>8.1} {:>6.2} {:>6.2} {:>6}  {}",
            f.name,
            f.areal_weight.0,
            f.bending_rigidity.0,
            f.width.0,
            s.mu1_pad.0,
            s.mu2_floor.0,
            f.kes_friction.map_or("-".to_string(), |m| format!("{:.2}", m.0)),
            f.source
        )?;
    }
    Ok(())
}
