//! `wipinch analyze`: the paper's mechanics (Eqs. 6–17) for one fabric and hand, with margins.

use crate::cli::AnalyzeArgs;
use anyhow::Result;
use serde_json::json;
use std::io::Write;
use wipinch_mech::units::Gf;
use wipinch_mech::{Feasibility, Setup};

pub(crate) fn run(args: &AnalyzeArgs) -> Result<()> {
    let specimen = super::specimen(&args.fabric)?;
    let mut setup = Setup::from_specimen(&specimen);
    setup.pinch_length = args.pinch_length;
    setup.strip_length = args.strip_length;
    setup.finger_mass = args.finger_mass;
    setup.press_force = args.press_force.unwrap_or(Gf(0.0));
    setup.hold_force = args.hold_force.unwrap_or(Gf(0.0));
    let f = Feasibility::analyse(setup);
    if args.json {
        super::print_json(&to_json(&specimen.fabric.name, &f))
    } else {
        print_table(&specimen.fabric.name, &f)
    }
}

fn to_json(name: &str, f: &Feasibility) -> serde_json::Value {
    let s = &f.setup;
    let ratio = &f.checks[0];
    let mut v = json!({
        "fabric": name,
        "pinch_length_cm": s.pinch_length.0,
        "mu1": s.mu1.0,
        "mu2": s.mu2.0,
        "areal_weight_g_per_cm2": s.areal_weight.0,
        "bending_rigidity_gf_cm2_per_cm": s.bending_rigidity.0,
        "width_cm": s.width.0,
        "finger_mass_g": s.finger_mass.0,
        "press_force_gf": s.press_force.0,
        "hold_force_gf": s.hold_force.0,
        "buckling_load_gf": f.buckling_load.0,
        "contact_length_cm": f.contact_length.0,
        "required_strip_length_cm": f.required_strip_length.0,
        "min_strip_length_cm": f.min_strip_length.0,
        "optimal_pinch_length_cm": f.optimal_pinch_length.0,
        "dragged_fabric_mass_g": f.dragged_fabric_mass.0,
        "pad_friction_limit_gf": f.pad_friction_limit.0,
        "floor_friction_limit_gf": f.floor_friction_limit.0,
        "friction_ratio": {"value": ratio.value, "required": ratio.bound, "ok": ratio.ok},
        "min_press_force_gf": f.min_press_force.map(|g| g.0),
        "min_hold_force_gf": f.min_hold_force.0,
        "drive_force_window_gf": f.drive_force_window.map(|(lo, hi)| [lo.0, hi.0]),
        "sensitivity": {"d_ln_le_d_ln_mu2": f.sensitivity_to_mu2, "d_ln_le_d_ln_bending_rigidity": f.sensitivity_to_bending_rigidity},
        "checks": f.checks,
        "feasible": f.feasible(),
        // What `feasible` did not check: the strip length without `--strip-length`.
        "not_checked": if s.strip_length.is_none() { json!(["strip length (15)"]) } else { json!([]) },
    });
    if let Some(avail) = s.strip_length {
        v["strip_length_cm"] = json!(avail.0);
        v["strip_length_margin_cm"] = json!(avail.0 - f.required_strip_length.0);
        v["pinch_length_interval_cm"] =
            json!(f.pinch_length_interval().flatten().map(|(lo, hi)| [lo.0, hi.0]));
    }
    v
}

fn print_table(name: &str, f: &Feasibility) -> Result<()> {
    let s = &f.setup;
    let mut o = std::io::stdout().lock();
    writeln!(
        o,
        "fabric {name}: ρ = {:.3e} g/cm², K′ = {:.3e} gf·cm²/cm, w = {:.1} cm, μ1 = {:.2}, μ2 = {:.2}",
        s.areal_weight.0, s.bending_rigidity.0, s.width.0, s.mu1.0, s.mu2.0
    )?;
    writeln!(
        o,
        "hand: L = {:.2} cm, m1 = {:.1} g, F_N = {:.2} gf, F_Nj = {:.2} gf",
        s.pinch_length.0, s.finger_mass.0, s.press_force.0, s.hold_force.0
    )?;
    writeln!(o)?;
    let rows: [(&str, String, &str); 8] = [
        ("buckling load P", format!("{:.3} gf", f.buckling_load.0), "Eq. 11"),
        ("contact length L_c (each side)", format!("{:.2} cm", f.contact_length.0), "Eq. 14"),
        ("required strip length L_e", format!("{:.2} cm", f.required_strip_length.0), "Eq. 15"),
        ("min strip length L_e,min", format!("{:.2} cm", f.min_strip_length.0), "Eq. 16"),
        ("optimal pinch length L_le", format!("{:.2} cm", f.optimal_pinch_length.0), "Eq. 17"),
        (
            "drive force window F_H",
            f.drive_force_window
                .map_or("empty".into(), |(lo, hi)| format!("({:.3}, {:.3}) gf", lo.0, hi.0)),
            "Eqs. 8, 10",
        ),
        (
            "min press force F_N",
            f.min_press_force
                .map_or("impossible (μ1 ≤ μ2)".into(), |g| format!("{:.3} gf", g.0)),
            "Eqs. 8, 10",
        ),
        ("min hold force F_Nj", format!("{:.3} gf", f.min_hold_force.0), "Eq. 12"),
    ];
    for (k, v, e) in rows {
        writeln!(o, "  {k:<32} {v:>22}   {e}")?;
    }
    writeln!(
        o,
        "  {:<32} {:>22}   Eq. 15",
        "sensitivity of L_e to μ2, K′",
        format!("{:+.2}, {:+.2}", f.sensitivity_to_mu2, f.sensitivity_to_bending_rigidity)
    )?;
    if let Some(iv) = f.pinch_length_interval() {
        let text = iv.map_or("none (strip < L_e,min)".into(), |(lo, hi)| {
            format!("{:.2} – {:.2} cm", lo.0, hi.0)
        });
        writeln!(o, "  {:<32} {:>22}   Eq. 15", "workable pinch lengths L", text)?;
    }
    writeln!(o)?;
    writeln!(
        o,
        "  {:<36} {:>10} {:>10} {:>10} {:<4} verdict",
        "check (equation)", "value", "bound", "margin", "unit"
    )?;
    for c in &f.checks {
        writeln!(
            o,
            "  {:<36} {:>10.3} {:>10.3} {:>+10.3} {:<4} {}",
            format!("{} ({})", c.name, c.equation),
            c.value,
            c.bound,
            c.margin,
            c.unit,
            if c.ok { "ok" } else { "FAILS" }
        )?;
    }
    writeln!(o)?;
    let verdict = if f.feasible() { "yes" } else { "no" };
    match s.strip_length {
        Some(_) => writeln!(o, "feasible: {verdict}")?,
        None => writeln!(
            o,
            "feasible: {verdict} by Eqs. 8–12; the strip length was not checked: Eq. 15 needs \
             {:.2} cm of fabric at L = {:.2} cm (give --strip-length)",
            f.required_strip_length.0, s.pinch_length.0
        )?,
    }
    Ok(())
}
