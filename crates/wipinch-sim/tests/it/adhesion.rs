//! Pad–cloth adhesion: a lifting pad carries the cloth under it while the pull per area stays
//! below the adhesive stress, and lets go of it beyond.

use crate::{G, face_pad, settings, straight};
use wipinch_sim::{Floor, PadControl, PadPose};

/// An 8 mm strip of areal weight ρ lying wholly under a 10 mm pad face that touches it, lifted
/// 2 mm at 1 mm/s (its inertia then adds 1 % to its weight), with adhesion `stress` \[Pa\] over
/// the 3 cm width: how high the strip ends up, with the world.
fn lifted(stress_pa: f64) -> (f64, wipinch_sim::World) {
    // The handkerchief: ρ = 0.010 g/cm² = 0.1 kg/m², 3 cm wide.
    let (width, rho) = (0.03, 0.1);
    let (segments, len, t) = (16, 0.008, 3e-4);
    let mut w = straight(segments, len, rho * G * width, 0.5 * t);
    w.set_floor(Some(Floor { mu_static: 1.07, mu_kinetic: 1.07, stribeck_m_s: 0.0 }));
    let pose =
        |z: f64| PadPose { center_x_m: 0.5 * len, bottom_z_m: z, control: PadControl::Position };
    w.add_pad(face_pad(0.010, stress_pa * width, pose(t)));
    for i in 1..=200 {
        w.step(0.01, &[pose(t + 1e-5 * i as f64)], &settings(60)).expect("the lift converges");
    }
    let lowest = w.positions().chunks(2).map(|p| p[1]).fold(f64::INFINITY, f64::min);
    (lowest - 0.5 * t, w)
}

#[test]
fn a_lifting_pad_carries_the_cloth_while_its_weight_is_below_the_adhesion() {
    // The cloth's weight per area, ρ g = 0.98 Pa, is the stress the adhesion must exceed.
    let weight_pa = 0.1 * G;
    let (height, w) = lifted(1.1 * weight_pa);
    assert!((height - 2e-3).abs() < 1e-9, "1.1 ρg: the strip rose {height} m with the pad");
    // The pad pulls the strip with its weight (the normal force is negative), within capacity.
    let pulled: f64 = w.node_forces().iter().map(|f| f.pad_normal_n).sum();
    let weight: f64 = w.rod().node_masses_kg().iter().sum::<f64>() * G;
    assert!((pulled + weight).abs() <= 1e-3 * weight, "pull {pulled} N vs weight {weight} N");
    assert_eq!(w.contact_residual().pull_n, 0.0, "no pull beyond the capacity");
    let (height, w) = lifted(0.9 * weight_pa);
    assert!(height.abs() < 1e-9, "0.9 ρg: the strip stayed on the floor, at {height} m");
    assert!(w.node_forces().iter().all(|f| f.pad_normal_n == 0.0));
    let (height, _) = lifted(0.0);
    assert!(height.abs() < 1e-9, "no adhesion: the strip stays, at {height} m");
}
