//! Design quantities a user asks for, built on the equations: the `Feasibility` report of a
//! pinch (which inequalities hold, by how much), the interval of workable pinch lengths for a given
//! strip, and the sensitivity of `L_e` to μ2 and K′.

use crate::equations as eq;
use crate::fabric::Specimen;
use crate::units::{Cm, Gf, GfCm2PerCm, GfPerCm2, Grams, Mu};
use serde::Serialize;

/// The hand and contact data of one pinch (the paper's §3), in paper units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Setup {
    /// Areal weight ρ.
    pub areal_weight: GfPerCm2,
    /// Bending rigidity per width K′.
    pub bending_rigidity: GfCm2PerCm,
    /// Strip width w.
    pub width: Cm,
    /// μ1, pad–fabric static friction.
    pub mu1: Mu,
    /// μ2, fabric–floor static friction.
    pub mu2: Mu,
    /// m1, mass of each finger (both equal).
    pub finger_mass: Grams,
    /// F_N, extra pressing force of the moving finger i (beyond its weight).
    pub press_force: Gf,
    /// F_Nj, extra pressing force of the holding finger j.
    pub hold_force: Gf,
    /// L, the pinch length (initial finger distance).
    pub pinch_length: Cm,
    /// The strip length available, if known (sets the fabric mass dragged, and the verdict of Eq. 15).
    pub strip_length: Option<Cm>,
}

impl Setup {
    /// Default finger mass m1: the paper does not give it; 50 g is a light gripper finger with its
    /// silicone pad. With it, the pressing forces the paper's fabrics need are zero.
    pub const DEFAULT_FINGER_MASS: Grams = Grams(50.0);
    /// The paper's pinch length (§4).
    pub const DEFAULT_PINCH_LENGTH: Cm = Cm(6.0);

    /// The setup of a catalogue specimen with the defaults (L = 6 cm, m1 = 50 g, F_N = F_Nj = 0).
    pub fn from_specimen(s: &Specimen) -> Self {
        Self {
            areal_weight: s.fabric.areal_weight,
            bending_rigidity: s.fabric.bending_rigidity,
            width: s.fabric.width,
            mu1: s.mu1_pad,
            mu2: s.mu2_floor,
            finger_mass: Self::DEFAULT_FINGER_MASS,
            press_force: Gf(0.0),
            hold_force: Gf(0.0),
            pinch_length: Self::DEFAULT_PINCH_LENGTH,
            strip_length: None,
        }
    }

    /// Eq. 15 at this setup's pinch length.
    pub fn required_strip_length(&self) -> Cm {
        eq::required_strip_length(
            self.bending_rigidity,
            self.mu2,
            self.areal_weight,
            self.pinch_length,
        )
    }

    /// m2, the fabric dragged over the floor by finger i: the flat part on its side, i.e.
    /// `(L_avail − L)/2` of strip when the available length is known, else the contact length
    /// `L_c` of Eq. 14, times w ρ.
    pub fn dragged_fabric_mass(&self) -> Grams {
        let flat = match self.strip_length {
            Some(le) => Cm(((le.0 - self.pinch_length.0) / 2.0).max(0.0)),
            None => eq::min_contact_length(
                self.bending_rigidity,
                self.mu2,
                self.areal_weight,
                self.pinch_length,
            ),
        };
        Grams(self.areal_weight.0 * self.width.0 * flat.0)
    }
}

/// One inequality of the analysis with its value, bound, margin and verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// Short name.
    pub name: &'static str,
    /// The paper's equation(s).
    pub equation: &'static str,
    /// The left-hand side.
    pub value: f64,
    /// The bound it must exceed (or meet, for `≥` conditions).
    pub bound: f64,
    /// `value − bound` (positive is good).
    pub margin: f64,
    /// The unit of value, bound and margin.
    pub unit: &'static str,
    /// Whether the inequality holds.
    pub ok: bool,
}

impl Check {
    fn greater(
        name: &'static str,
        equation: &'static str,
        value: f64,
        bound: f64,
        unit: &'static str,
    ) -> Self {
        Self { name, equation, value, bound, margin: value - bound, unit, ok: value > bound }
    }
}

/// The full analysis of one pinch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Feasibility {
    /// The inputs.
    pub setup: Setup,
    /// Eq. 11 buckling load P.
    pub buckling_load: Gf,
    /// Eq. 14 contact length L_c on each side.
    pub contact_length: Cm,
    /// Eq. 15 required strip length L_e.
    pub required_strip_length: Cm,
    /// Eq. 16 L_e,min.
    pub min_strip_length: Cm,
    /// Eq. 17 L_le.
    pub optimal_pinch_length: Cm,
    /// m2 used in Eqs. 7, 9 and 12.
    pub dragged_fabric_mass: Grams,
    /// Eq. 6 F_a.
    pub pad_friction_limit: Gf,
    /// Eq. 7 F_b.
    pub floor_friction_limit: Gf,
    /// The window of drive forces F_H satisfying Eqs. 8 and 10: (P + F_b, F_a); `None` if empty.
    pub drive_force_window: Option<(Gf, Gf)>,
    /// The smallest F_N for which that window is non-empty (`None`: impossible, μ1 ≤ μ2).
    pub min_press_force: Option<Gf>,
    /// The smallest F_Nj satisfying Eq. 12.
    pub min_hold_force: Gf,
    /// d ln L_e / d ln μ2 at this L (Eq. 15): −2L_c/L_e.
    pub sensitivity_to_mu2: f64,
    /// d ln L_e / d ln K′ at this L (Eq. 15): +2L_c/L_e.
    pub sensitivity_to_bending_rigidity: f64,
    /// The inequalities: friction ratio (9), drive window (8, 10), hold (12) and, if the strip
    /// length is given, strip length (15).
    pub checks: Vec<Check>,
}

impl Feasibility {
    /// Analyses a setup.
    ///
    /// ```
    /// use wipinch_mech::{Catalogue, Setup, Feasibility};
    /// let cat = Catalogue::embedded();
    /// let f = Feasibility::analyse(Setup::from_specimen(cat.get("handkerchief")?));
    /// assert_eq!(format!("{:.1}", f.required_strip_length.0), "14.8"); // Table 1
    /// assert!(f.feasible());
    /// # Ok::<(), wipinch_mech::Error>(())
    /// ```
    pub fn analyse(setup: Setup) -> Self {
        let s = &setup;
        let (k, mu1, mu2, rho, l) =
            (s.bending_rigidity, s.mu1, s.mu2, s.areal_weight, s.pinch_length);
        let p = eq::buckling_load(k, s.width, l);
        let lc = eq::min_contact_length(k, mu2, rho, l);
        let le = eq::required_strip_length(k, mu2, rho, l);
        let m2 = s.dragged_fabric_mass();
        let fa = eq::pad_friction_limit(mu1, s.finger_mass, s.press_force);
        let fb = eq::floor_friction_limit(mu2, s.finger_mass, m2, s.press_force);
        let low = eq::drive_lower_bound(p, fb);
        let window = (fa.0 > low.0).then_some((low, fa));
        // F_a > P + F_b  ⇔  F_N (μ1 − μ2) > μ2 m2 g + P − (μ1 − μ2) m1 g.
        let dmu = mu1.0 - mu2.0;
        let min_press = (dmu > 0.0)
            .then(|| Gf(((mu2.0 * m2.weight().0 + p.0) / dmu - s.finger_mass.weight().0).max(0.0)));
        // Eq. 12: P < μ2 (m1 g + m2 g + F_Nj).
        let min_hold = Gf((p.0 / mu2.0 - s.finger_mass.weight().0 - m2.weight().0).max(0.0));
        let held = eq::holding_friction(mu2, s.finger_mass, m2, s.hold_force);
        let share = 2.0 * lc.0 / le.0;
        let mut checks = vec![
            Check::greater(
                "friction ratio mu1/mu2",
                "9",
                mu1.0 / mu2.0,
                eq::required_friction_ratio(s.finger_mass, m2, s.press_force),
                "",
            ),
            Check::greater("drive force F_a > P + F_b", "8, 10", fa.0, low.0, "gf"),
            Check::greater("hold friction of finger j", "12", held.0, p.0, "gf"),
        ];
        if let Some(avail) = s.strip_length {
            let mut c = Check::greater("strip length", "15", avail.0, le.0, "cm");
            c.ok = avail.0 >= le.0;
            checks.push(c);
        }
        Self {
            buckling_load: p,
            contact_length: lc,
            required_strip_length: le,
            min_strip_length: eq::min_strip_length(k, mu2, rho),
            optimal_pinch_length: eq::optimal_pinch_length(k, mu2, rho),
            dragged_fabric_mass: m2,
            pad_friction_limit: fa,
            floor_friction_limit: fb,
            drive_force_window: window,
            min_press_force: min_press,
            min_hold_force: min_hold,
            sensitivity_to_mu2: -share,
            sensitivity_to_bending_rigidity: share,
            checks,
            setup,
        }
    }

    /// Whether every check holds.
    pub fn feasible(&self) -> bool {
        self.checks.iter().all(|c| c.ok)
    }

    /// The pinch lengths workable with this setup's available strip (Eq. 15), if one is given.
    pub fn pinch_length_interval(&self) -> Option<Option<(Cm, Cm)>> {
        let s = &self.setup;
        s.strip_length
            .map(|avail| pinch_length_interval(s.bending_rigidity, s.mu2, s.areal_weight, avail))
    }
}

/// The interval `[L_lo, L_hi]` of pinch lengths L with `L_e(L) ≤ available` (Eq. 15), or `None`
/// when the strip is shorter than `L_e,min` (Eq. 16). `L_e(L) = A/L² + L` is convex with its
/// minimum at `L_le` (Eq. 17), so each end is found by bisection on one side of `L_le`.
pub fn pinch_length_interval(
    k_prime: GfCm2PerCm,
    mu2: Mu,
    areal_weight: GfPerCm2,
    available: Cm,
) -> Option<(Cm, Cm)> {
    let le = |l: f64| eq::required_strip_length(k_prime, mu2, areal_weight, Cm(l)).0;
    let l_opt = eq::optimal_pinch_length(k_prime, mu2, areal_weight).0;
    if le(l_opt) > available.0 {
        return None;
    }
    // L_e decreases on (0, L_le] and increases on [L_le, ∞); L_e(L) > L, so L_hi < available.
    let bisect = |mut ok: f64, mut bad: f64| {
        for _ in 0..200 {
            let mid = 0.5 * (ok + bad);
            if le(mid) <= available.0 { ok = mid } else { bad = mid }
        }
        ok
    };
    let lo = bisect(l_opt, l_opt * 1e-9);
    let hi = bisect(l_opt, available.0.max(l_opt));
    Some((Cm(lo), Cm(hi)))
}
