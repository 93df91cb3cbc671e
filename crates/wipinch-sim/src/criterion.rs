//! The paper's success criterion, as an option of a scenario's `[criteria.shape]`: a trial
//! succeeds when, at rest after the settle, the wrinkle has kept the shape it had when the hand
//! let go. The paper's failure is "a distortion of the shape of the wrinkle, due to an inability
//! to stand up under its own weight" (Shibata & Hirai 2016, §3.3); feet that slide a little and
//! stop are not a failure (their slips stay in the outcome as numbers).
//!
//! - **The shape** ([`Shape::of`]) is the wrinkle's height (the highest rise of the centreline
//!   above the lying strip) and its span (the distance between its feet: the nearest nodes on
//!   the floor on either side of the highest one). A strip whose highest node lies on the floor
//!   has no wrinkle.
//! - **When the hand let go**: the first accepted step of the release or the settle after which
//!   no pad touches the cloth (or the end of the release, if a pad never lets go).
//! - **At rest** ([`RestWindow`]): no node moved faster than `rest_speed_mm_s` in any step of the
//!   last [`REST_WINDOW_S`]. A strip still rolling or creeping at the end of the settle is
//!   settled on, up to `max_extra_settle_s` more; one that is still moving then has no verdict
//!   (unresolved).
//! - **Kept** ([`judge`]): its height and its span at rest each within `tolerance` (a fraction)
//!   of their values when the hand let go.

use serde::{Deserialize, Serialize};
use wipinch_mech::units::{Mm, MmPerS, Seconds};

/// The time over which the strip must stay slower than the rest speed \[s\]: a tenth of the
/// default one-second settle, longer than the few steps in which an oscillating arch turns
/// round.
pub const REST_WINDOW_S: f64 = 0.1;

/// The options of the shape criterion (`[criteria.shape]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ShapeCriterion {
    /// How far the height and the span at rest may differ from their values when the hand let
    /// go, as a fraction of them. Default 0.1: a tenth of a 20 mm wrinkle is 2 mm, about what
    /// an observer of a standing wrinkle would call unchanged and less than the gripper jaw's
    /// clearance needs (fixed from that reading, before any trial was judged by it).
    pub tolerance: f64,
    /// The strip is at rest when no node moves faster than this. Default 0.1 mm/s: a foot
    /// creeping that fast slides 6 mm a minute, more than a jaw's insertion lasts.
    #[serde(rename = "rest_speed_mm_s")]
    pub rest_speed: MmPerS,
    /// How much longer than `motion.settle_s` a strip still moving is settled on before the
    /// trial is called unresolved. Default 10 s.
    #[serde(rename = "max_extra_settle_s")]
    pub max_extra_settle: Seconds,
}

impl Default for ShapeCriterion {
    fn default() -> Self {
        Self { tolerance: 0.1, rest_speed: MmPerS(0.1), max_extra_settle: Seconds(10.0) }
    }
}

/// A wrinkle's shape.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Shape {
    /// The highest rise of the centreline above the lying strip.
    #[serde(rename = "height_mm")]
    pub height: Mm,
    /// The distance between its feet.
    #[serde(rename = "span_mm")]
    pub span: Mm,
}

impl Shape {
    /// The shape of the strip with node positions `xz` (x, z pairs \[m\]) lying `half_thickness_m`
    /// above the floor, `on_floor[k]` where node k touches it; `None` if the highest node is on
    /// the floor or the arch has no foot on one side.
    pub fn of(xz: &[f64], half_thickness_m: f64, on_floor: &[bool]) -> Option<Self> {
        let z = |k: usize| xz[2 * k + 1];
        let n = xz.len() / 2;
        let peak = (0..n).max_by(|&a, &b| z(a).total_cmp(&z(b)))?;
        if on_floor[peak] {
            return None;
        }
        let left = (0..peak).rev().find(|&k| on_floor[k])?;
        let right = (peak + 1..n).find(|&k| on_floor[k])?;
        Some(Self {
            height: Mm::from_m(z(peak) - half_thickness_m),
            span: Mm::from_m(xz[2 * right] - xz[2 * left]),
        })
    }
}

/// What the shape criterion says of a trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShapeVerdict {
    /// At rest with the shape it had when the hand let go.
    Kept,
    /// At rest with another shape, or no wrinkle at all (flattened, or none when the hand let
    /// go).
    Distorted,
    /// Still moving at the end of the extended settle: no verdict.
    NotAtRest,
}

/// Judges a trial from its shape when the hand let go, its shape at the end and whether it is
/// at rest.
pub fn judge(
    let_go: Option<&Shape>,
    end: Option<&Shape>,
    at_rest: bool,
    c: &ShapeCriterion,
) -> ShapeVerdict {
    let within = |now: Mm, then: Mm| (now.0 - then.0).abs() <= c.tolerance * then.0;
    match (at_rest, let_go, end) {
        (false, ..) => ShapeVerdict::NotAtRest,
        (true, Some(a), Some(b)) if within(b.height, a.height) && within(b.span, a.span) => {
            ShapeVerdict::Kept
        }
        _ => ShapeVerdict::Distorted,
    }
}

/// The fastest node speed of each recent step, over the last [`REST_WINDOW_S`].
#[derive(Debug, Clone, Default)]
pub struct RestWindow {
    /// (start \[s\], end \[s\], fastest node \[m/s\]) of the steps that reach into the window,
    /// oldest first.
    steps: std::collections::VecDeque<(f64, f64, f64)>,
}

impl RestWindow {
    /// Records a step of `h_s` ending at `t_s` that took the nodes from `before` to `after`
    /// (x, z pairs \[m\]).
    pub fn push(&mut self, t_s: f64, h_s: f64, before: &[f64], after: &[f64]) {
        let fastest = before
            .chunks_exact(2)
            .zip(after.chunks_exact(2))
            .map(|(a, b)| (b[0] - a[0]).hypot(b[1] - a[1]) / h_s)
            .fold(0.0, f64::max);
        self.steps.push_back((t_s - h_s, t_s, fastest));
        // Keep the newest steps that cover the window, and no older one.
        while self.steps.get(1).is_some_and(|&(start, ..)| start <= t_s - REST_WINDOW_S) {
            self.steps.pop_front();
        }
    }

    /// Whether the steps cover the last [`REST_WINDOW_S`] and no node moved faster than
    /// `speed` in any of them.
    pub fn at_rest(&self, speed: MmPerS) -> bool {
        let covered = match (self.steps.front(), self.steps.back()) {
            (Some(first), Some(last)) => first.0 <= last.1 - REST_WINDOW_S,
            _ => false,
        };
        covered && self.steps.iter().all(|&(.., v)| v <= speed.m_per_s())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A strip of `n` nodes 1 mm apart lying on the floor (z = half thickness), with an arch
    /// between nodes `a` and `b` of height `h` \[m\] and the whole strip shifted by `dx` \[m\].
    fn strip(n: usize, a: usize, b: usize, h: f64, dx: f64) -> (Vec<f64>, Vec<bool>) {
        let half_t = 0.15e-3;
        let mut xz = Vec::new();
        let mut on = Vec::new();
        for k in 0..n {
            let rise = if k > a && k < b {
                h * (std::f64::consts::PI * (k - a) as f64 / (b - a) as f64).sin()
            } else {
                0.0
            };
            xz.extend([k as f64 * 1e-3 + dx, half_t + rise]);
            on.push(rise == 0.0);
        }
        (xz, on)
    }

    #[test]
    fn the_shape_is_the_arch_between_its_feet() {
        let (xz, on) = strip(101, 30, 70, 0.02, 0.0);
        let s = Shape::of(&xz, 0.15e-3, &on).unwrap();
        assert!((s.height.0 - 20.0).abs() < 1e-9 && (s.span.0 - 40.0).abs() < 1e-9, "{s:?}");
        let (flat, on) = strip(101, 30, 70, 0.0, 0.0);
        assert_eq!(Shape::of(&flat, 0.15e-3, &on), None);
    }

    /// The hand-made states: feet that slid 3 mm and stopped keep the shape; a flattened
    /// strip and a spread, lowered arch do not; a strip still moving has no verdict.
    #[test]
    fn the_verdict_follows_the_shape_and_the_rest() {
        let c = ShapeCriterion::default();
        let (xz, on) = strip(101, 30, 70, 0.02, 0.0);
        let let_go = Shape::of(&xz, 0.15e-3, &on).unwrap();
        let (slid, on_slid) = strip(101, 30, 70, 0.02, 3e-3);
        let after = Shape::of(&slid, 0.15e-3, &on_slid);
        assert_eq!(judge(Some(&let_go), after.as_ref(), true, &c), ShapeVerdict::Kept);
        assert_eq!(judge(Some(&let_go), None, true, &c), ShapeVerdict::Distorted);
        let (spread, on_spread) = strip(101, 25, 75, 0.015, 0.0);
        let spread = Shape::of(&spread, 0.15e-3, &on_spread);
        assert_eq!(judge(Some(&let_go), spread.as_ref(), true, &c), ShapeVerdict::Distorted);
        assert_eq!(judge(None, after.as_ref(), true, &c), ShapeVerdict::Distorted);
        assert_eq!(judge(Some(&let_go), after.as_ref(), false, &c), ShapeVerdict::NotAtRest);
        // Within the tolerance both ways: 9 % lower and 9 % wider is kept, 11 % is not.
        let near = Shape { height: Mm(20.0 * 0.91), span: Mm(40.0 * 1.09) };
        let far = Shape { height: Mm(20.0 * 0.89), span: Mm(40.0) };
        assert_eq!(judge(Some(&let_go), Some(&near), true, &c), ShapeVerdict::Kept);
        assert_eq!(judge(Some(&let_go), Some(&far), true, &c), ShapeVerdict::Distorted);
    }

    /// A rolling arch (the whole arch moving 1 mm/s) is not at rest; the same arch still is,
    /// once the window is covered; a window not yet covered is not at rest.
    #[test]
    fn a_rolling_arch_is_not_at_rest() {
        let (a, _) = strip(101, 30, 70, 0.02, 0.0);
        let (rolled, _) = strip(101, 30, 70, 0.02, 0.02e-3);
        let mut rolling = RestWindow::default();
        let mut still = RestWindow::default();
        for k in 1..=5 {
            let t = 0.02 * k as f64;
            rolling.push(t, 0.02, &a, &rolled);
            still.push(t, 0.02, &a, &a);
        }
        assert!(!rolling.at_rest(MmPerS(0.1)));
        assert!(still.at_rest(MmPerS(0.1)));
        let mut short = RestWindow::default();
        short.push(0.02, 0.02, &a, &a);
        assert!(!short.at_rest(MmPerS(0.1)));
        // The window forgets what is older than it.
        for k in 6..=12 {
            rolling.push(0.02 * k as f64, 0.02, &a, &a);
        }
        assert!(rolling.at_rest(MmPerS(0.1)));
    }
}
