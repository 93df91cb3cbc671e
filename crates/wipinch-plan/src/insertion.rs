//! Whether a thin blade slides under the cloth's free edge in step (f), and how long the near
//! foot may be: the closed-form conditions of `notes/jaw-insertion.md` (linear beam theory of a
//! heavy flexible sheet lifted by a thin wedge, t ≪ a), and the near foot's window that the
//! planner chooses in.
//!
//! Symbols as in the note: q the cloth's weight per length, EI its bending stiffness (per unit
//! width K′ = EI/w, and q = ρ·w, so the width cancels), t the blade's thickness, α its bevel,
//! μj = tan φj its friction with the cloth, μt the cloth's with the table, L_f the near foot
//! (free edge → lift-off point), h_f the cloth's thickness, r the nose's radius.

use serde::{Deserialize, Serialize};
use wipinch_mech::units::{Cm, Deg, GfCm2PerCm, GfPerCm2, Mm, Mu};

/// The largest effective wedge angle α + φj evaluated \[°\]: at 90° the edge is shoved, never
/// lifted (`tan` is unbounded there); a bound just below keeps the numbers finite.
const MAX_EFFECTIVE_ANGLE_DEG: f64 = 89.9;

/// Condition 1's detached length: lifting a free edge by `t` detaches
/// `a = (24·EI·t/q)^¼ = (24·K′·t/ρ)^¼` of it (`notes/jaw-insertion.md`, condition 1).
///
/// ```
/// use wipinch_mech::units::{Cm, GfCm2PerCm, GfPerCm2};
/// // The handkerchief (K′ 0.043 gf·cm²/cm, ρ 0.010 g/cm²) over a 1 mm blade: a ≈ 1.79 cm.
/// let a = wipinch_plan::detached_length(GfCm2PerCm(0.043), GfPerCm2(0.010), Cm(0.1));
/// assert_eq!(format!("{:.2}", a.0), "1.79");
/// ```
pub fn detached_length(
    bending_rigidity: GfCm2PerCm,
    areal_weight: GfPerCm2,
    blade_thickness: Cm,
) -> Cm {
    Cm((24.0 * bending_rigidity.0 * blade_thickness.0 / areal_weight.0).powf(0.25))
}

/// The two sides of condition 1's inequality `tan(α + φj)·a < 2·μt·L_f`
/// (`notes/jaw-insertion.md`, "Edge rides up the bevel": the horizontal push `H = V·tan(α + φj)`
/// with `V = q·a/2` must stay below the near foot's friction on the table, `μt·q·L_f`; the note
/// calls it conservative).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Climb {
    /// α + φj, the wedge's effective angle with friction.
    #[serde(rename = "effective_angle_deg")]
    pub effective_angle: Deg,
    /// `tan(α + φj)·a`: the push per unit weight of cloth, as a length.
    #[serde(rename = "push_cm")]
    pub push: Cm,
    /// `2·μt·L_f`: what the near foot's friction on the table holds, as a length.
    #[serde(rename = "hold_cm")]
    pub hold: Cm,
}

impl Climb {
    /// Condition 1: the edge climbs the bevel (α + φj < 90° and push < hold) instead of being
    /// shoved ahead.
    pub fn climbs(&self) -> bool {
        self.effective_angle.0 < 90.0 && self.push.0 < self.hold.0
    }
}

/// Condition 1 for a blade of bevel `bevel` and friction `mu_blade` under a near foot of
/// `near_foot` on a table of friction `mu_table`, with the detached length `a`
/// ([`detached_length`]).
pub fn edge_climb(bevel: Deg, mu_blade: Mu, mu_table: Mu, a: Cm, near_foot: Cm) -> Climb {
    let angle = bevel.0 + mu_blade.0.atan().to_degrees();
    let push = angle.min(MAX_EFFECTIVE_ANGLE_DEG).to_radians().tan() * a.0;
    Climb { effective_angle: Deg(angle), push: Cm(push), hold: Cm(2.0 * mu_table.0 * near_foot.0) }
}

/// The shortest near foot under which the edge climbs (condition 1 solved for L_f:
/// `L_f > tan(α + φj)·a / (2·μt)`).
pub fn min_near_foot_to_climb(bevel: Deg, mu_blade: Mu, mu_table: Mu, a: Cm) -> Cm {
    Cm(edge_climb(bevel, mu_blade, mu_table, a, Cm(0.0)).push.0 / (2.0 * mu_table.0))
}

/// Condition 0, the nose under the edge: the contact normal on a rounded edge (a node of radius
/// h_f/2, the stricter of the note's two edges) rises above the friction angle only if
/// `r < (h_f/2)·(1 − sin φj)/(1 + sin φj)`. Returns that largest nose radius.
pub fn max_nose_radius(fabric_thickness: Mm, mu_blade: Mu) -> Mm {
    let s = mu_blade.0.atan().sin();
    Mm(fabric_thickness.0 / 2.0 * (1.0 - s) / (1.0 + s))
}

/// Which limit of the near foot's window binds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FootLimit {
    /// Eq. 14: the near foot's friction on the table holds the wrinkle's thrust (L_f ≥ L_c).
    Stands,
    /// Condition 1: the edge climbs the blade's bevel (L_f > tan(α + φj)·a/(2·μt)).
    Climbs,
    /// The blade reaches from beyond the free edge past the lift-off point, far enough into the
    /// tunnel to carry gripper j's pad.
    Reach,
}

impl FootLimit {
    /// The name written in tables and JSON (`stands`, `climbs`, `reach`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Stands => "stands",
            Self::Climbs => "climbs",
            Self::Reach => "reach",
        }
    }
}

/// The near foot L_f (free edge → lift-off point) the plan chose, the window it must lie in,
/// and which limit binds by how much.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NearFoot {
    /// L_f, the chosen near foot: gripper i's pad centre from the edge plus half a pad (the
    /// cloth lifts off at the pad's inner edge).
    #[serde(rename = "length_cm")]
    pub length: Cm,
    /// Eq. 14's L_c at the plan's margins: the shortest foot on which the wrinkle stands.
    #[serde(rename = "stands_min_cm")]
    pub stands_min: Cm,
    /// Condition 1's shortest foot under which the edge climbs the bevel.
    #[serde(rename = "climbs_min_cm")]
    pub climbs_min: Cm,
    /// The longest foot the blade reaches past (its stroke less two pads, the fingertip's
    /// clearance behind the edge and the tunnel's margins).
    #[serde(rename = "reach_max_cm")]
    pub reach_max: Cm,
    /// Condition 1's detached length a.
    #[serde(rename = "detached_length_cm")]
    pub detached_length: Cm,
    /// The limit with the least margin.
    pub binding: FootLimit,
    /// Its margin (negative: violated, no plan).
    #[serde(rename = "binding_margin_cm")]
    pub binding_margin: Cm,
}

impl NearFoot {
    /// The window's limits around `length`, with the binding one found.
    pub(crate) fn new(length: Cm, stands_min: Cm, climbs_min: Cm, reach_max: Cm, a: Cm) -> Self {
        let margins = [
            (FootLimit::Stands, length.0 - stands_min.0),
            (FootLimit::Climbs, length.0 - climbs_min.0),
            (FootLimit::Reach, reach_max.0 - length.0),
        ];
        let (binding, m) =
            margins.into_iter().min_by(|x, y| x.1.total_cmp(&y.1)).expect("three limits");
        Self {
            length,
            stands_min,
            climbs_min,
            reach_max,
            detached_length: a,
            binding,
            binding_margin: Cm(m),
        }
    }

    /// The shortest foot that both stands and climbs.
    pub fn shortest(&self) -> Cm {
        Cm(self.stands_min.0.max(self.climbs_min.0))
    }
}

/// The near foot the planner takes: `preferred` (the sequence's rule, never more cloth than
/// there is) when the blade reaches past it; else the middle of the window
/// `[shortest, reach_max]`, margin on both sides; else, when no foot works, the shortest that
/// stands and climbs, within `preferred` (and the reach fails, with that reason).
pub(crate) fn choose_near_foot(preferred: Cm, shortest: Cm, reach_max: Cm) -> Cm {
    if preferred.0 <= reach_max.0 {
        preferred
    } else if shortest.0 <= reach_max.0 {
        Cm(0.5 * (shortest.0 + reach_max.0))
    } else {
        Cm(shortest.0.min(preferred.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_takes_the_preference_the_middle_or_the_shortest() {
        let c = |p, s, r| choose_near_foot(Cm(p), Cm(s), Cm(r)).0;
        assert_eq!(c(4.0, 2.0, 6.0), 4.0);
        assert_eq!(c(7.0, 5.0, 6.0), 5.5);
        assert_eq!(c(7.0, 6.5, 6.0), 6.5);
        assert_eq!(c(7.0, 250.0, 6.0), 7.0);
        let f = NearFoot::new(Cm(5.5), Cm(5.0), Cm(0.3), Cm(6.0), Cm(1.8));
        assert_eq!(f.binding, FootLimit::Stands);
        assert!((f.binding_margin.0 - 0.5).abs() < 1e-12);
    }
}
