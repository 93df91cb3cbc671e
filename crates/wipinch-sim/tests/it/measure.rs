//! The simulator's own cantilever read back by `measure`: a strip of a catalogue fabric
//! clamped level at a table edge and left to droop in `simulate`'s physics (its rod, its
//! gravity, its static solve), its tip's chord angle read as ASTM D1388's inclined plane reads
//! it, and `wipinch_mech::measure::Cantilever` gives back the K′ the strip was built with.

use crate::{G, settings};
use wipinch_mech::Catalogue;
use wipinch_mech::measure::{Cantilever, CantileverReading};
use wipinch_mech::units::{Cm, Deg};
use wipinch_sim::World;
use wipinch_sim::rod::Rod;

/// Segments of the simulated strip: the statics tests find the tip within 0.5 % at 100.
const SEGMENTS: usize = 200;

/// The simulated strip's tip (reach, drop) \[m\] for an overhang of `overhang_m` beyond the
/// clamp (the clamp's two nodes hold it level; the overhang is measured from their midpoint,
/// as in the statics tests).
fn droop(ei: f64, q: f64, overhang_m: f64) -> (f64, f64) {
    let len = overhang_m / (1.0 - 0.5 / SEGMENTS as f64);
    let ds = len / SEGMENTS as f64;
    let rod = Rod::uniform(SEGMENTS, len, q / G, ei, 500.0);
    let nodes: Vec<f64> = (0..=SEGMENTS).flat_map(|k| [k as f64 * ds, 0.0]).collect();
    let mut w = World::new(rod, nodes, 3e-4, G);
    for d in 0..4 {
        w.clamp(d, w.positions()[d]);
    }
    w.solve_static(&settings(300)).expect("the cantilever converges");
    let p = w.positions();
    (p[2 * SEGMENTS] - 0.5 * ds, -p[2 * SEGMENTS + 1])
}

#[test]
fn the_simulated_cantilever_reads_back_its_bending_rigidity() {
    for name in ["cotton-a", "polyester"] {
        let s = Catalogue::embedded().get(name).unwrap().clone();
        let f = &s.fabric;
        let ei = f.bending_rigidity.newton_m() * f.width.m();
        let q = f.areal_weight.newtons_per_m2() * f.width.m();
        let c = (f.bending_rigidity.0 / f.areal_weight.0).cbrt();
        let mut readings = Vec::new();
        for ratio in [1.5, 2.0, 2.5] {
            let overhang = Cm(ratio * c);
            let (reach, drop) = droop(ei, q, overhang.m());
            let angle = Deg::from_rad(drop.atan2(reach));
            readings.push(CantileverReading { overhang, angle });
        }
        let test = Cantilever {
            readings,
            areal_weight: f.areal_weight,
            areal_weight_cv: 0.0,
            length_error: Cm(0.0),
            angle_error: Deg(0.0),
            strip_length: None,
        };
        let report = test.evaluate().unwrap();
        for r in &report.readings {
            let err = r.bending_rigidity.0 / f.bending_rigidity.0 - 1.0;
            eprintln!(
                "{name}: ℓ = {:.3} cm at {:.3}°: K′ {:.5e} vs built {:.5e} ({:+.3} %)",
                r.reading.overhang.0,
                r.reading.angle.0,
                r.bending_rigidity.0,
                f.bending_rigidity.0,
                100.0 * err
            );
            // The issue asks for 1 %; the simulator agrees to 0.005 % at 200 segments.
            assert!(err.abs() < 1e-3, "{name} at ℓ/c = {}: {err}", r.overhang_ratio);
        }
    }
}
