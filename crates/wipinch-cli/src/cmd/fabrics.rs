//! `wipinch fabrics`: the embedded catalogue as a table or JSON.

use crate::cli::FabricsArgs;
use anyhow::Result;
use std::io::Write;
use wipinch_mech::Catalogue;

pub(crate) fn run(args: &FabricsArgs) -> Result<()> {
    let cat = Catalogue::embedded();
    if args.json {
        // Each specimen in the catalogue's own schema (the keys of `data/fabrics.toml`).
        return super::print_json(&serde_json::to_value(cat.specimens())?);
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
