//! The paper's motion taxonomy (the paper's §2, Eqs. 1–5) as a classifier over recorded time series:
//! fingertip points, the object points under them, the floor, and optional extra object points.
//!
//! # What is classified
//!
//! For every finger *i* the recording holds, per sample, the fingertip point `Pf_i`, the
//! material point of the object under it `Pd_i` and, optionally, the floor point `P_i` (by
//! default the object point at the first sample: Eq. 1). Extra tracked object points (markers,
//! simulated strip nodes) can be added for Eq. 4. Points are 2-D or 3-D. From these the
//! classifier builds four groups of *channels*, each compared with the tolerance δ:
//!
//! | group | channel | meaning |
//! |---|---|---|
//! | slip | `Pf_i − Pd_i` per finger | finger/object relative displacement (Eqs. 2, 3) |
//! | floor | `Pd_i − P_i` per finger | object/floor displacement (Eqs. 2, 3) |
//! | tips | `‖Pf_i − Pf_j‖` per finger pair | fingertip distances (Eq. 5, evidence only) |
//! | object | `‖P_A − P_B‖` per pair of object points (`Pd_i` and extras) | Eq. 4 |
//!
//! Markers never coincide physically (a fingertip marker sits above the cloth marker), so only
//! *changes* of these channels count, never their absolute values.
//!
//! # Before and after: the time scale
//!
//! The paper compares a state *before* a displacement with one *after* it. In a time series the
//! classifier takes the two states half the minimum duration `D` before and after each sample:
//! the change of a channel over a window of length `D` centred on the sample, estimated from the
//! slope of a least-squares line through the window's samples (which averages marker noise out),
//! is compared with δ. A channel "moves" at a sample when that change exceeds δ, i.e. when it
//! moves faster than δ / D (2.5 mm/s with the defaults). Per sample:
//!
//! - no finger slips and the object does not move on the floor → `static`;
//! - no finger slips, the object moves (Eq. 2) → `wiping-slide` if no object-point distance
//!   changes (Eq. 4), else `wiping-deformation`;
//! - some finger slips, the object stays (Eq. 3) → `path-tracking`;
//! - some finger slips *and* the object moves → `mixed` (none of the paper's classes).
//!
//! A finger that is known to be out of contact (optional contact flags) is not one of the
//! taxonomy's contact points and takes no part in the slip test (nor in Eq. 5) for a window in
//! which it touches the object at fewer than half of the samples; if no finger is in contact and
//! the object moves, the sample is `mixed`.
//!
//! Runs of equal per-sample labels are then *settled*: each run is relabelled from the median,
//! over its interior samples (those whose whole window lies inside the run), of each group's
//! windowed change, so that isolated noise does not decide; a run without an interior sample is
//! shorter than `D`, a blip, and is merged into its neighbour (the one on both sides, else the
//! longer one). Each boundary is then placed precisely: a continuous two-piece line with its
//! corner at the boundary is fitted to every tracked point whose velocity changes there by more
//! than δ per `D` (raw points are half as noisy as the channels, which are differences of
//! points), and the corner that fits best wins. Settling and placing repeat until nothing
//! changes (placing can shrink a run that was only the window's view of a transition).
//!
//! Sample *k* belongs to the motion that brought it there, between `t_{k−1}` and `t_k` (sample 0
//! to the first segment). A segment runs from the last sample before its motion (the corner) to
//! its own last sample, so consecutive segments share their end and start times.
//!
//! # Input formats
//!
//! All coordinates are in one frame, in the length unit written in the column name (CSV) or in
//! `length_unit` (JSON): `mm`, `cm` or `m`. Time is in seconds and strictly increasing.
//!
//! **CSV.** Lines starting with `#` and blank lines are ignored; the first other line is the
//! header. Columns:
//!
//! - `t_s` — time \[s\] (required);
//! - `tip<i>_<axis>_<unit>` and `obj<i>_<axis>_<unit>` — fingertip and object point of finger
//!   `<i>` (required for every finger; axes `x`, `y` and optionally `z`, the same for all points);
//! - `floor<i>_<axis>_<unit>` — the floor point of finger `<i>` (optional; default: the object
//!   point at the first sample);
//! - `pt<k>_<axis>_<unit>` — extra tracked object point `<k>` (optional, for Eq. 4);
//! - `contact<i>` — `1`/`0` (or `true`/`false`): finger `<i>` is in contact (optional).
//!
//! ```text
//! t_s,tip0_x_mm,tip0_y_mm,obj0_x_mm,obj0_y_mm,tip1_x_mm,tip1_y_mm,obj1_x_mm,obj1_y_mm
//! 0.00,0.0,0.0,0.0,-0.5,60.0,0.0,60.0,-0.5
//! 0.01,0.1,0.0,0.1,-0.5,60.0,0.0,60.0,-0.5
//! ```
//!
//! **JSON** (unknown keys are rejected):
//!
//! ```json
//! { "format": "wipinch-tracks", "version": 1, "length_unit": "mm",
//!   "t_s": [0.0, 0.01],
//!   "fingers": [
//!     { "name": "i", "tip": [[0.0, 0.0], [0.1, 0.0]], "object": [[0.0, -0.5], [0.1, -0.5]],
//!       "floor": null, "in_contact": [true, true] },
//!     { "name": "j", "tip": [[60.0, 0.0], [60.0, 0.0]], "object": [[60.0, -0.5], [60.0, -0.5]] } ],
//!   "object_points": [ { "name": "corner", "track": [[80.0, 0.0], [80.0, 0.0]] } ] }
//! ```
//!
//! **Simulator run files** (`wipinch simulate --out`) belong to the simulator: its `RunFile`
//! type turns one into a [`Recording`] (`wipinch_sim::RunFile::to_recording`).

mod classify;
mod csv;
mod json;

pub use classify::classify;

use crate::units::{Cm, Quantity, Seconds};
use crate::{Error, Phase, unprintable};

/// The most channel-samples a classification may hold \[channels × samples\]: the classifier
/// keeps one channel per finger (slip, floor), per pair of fingertips and per pair of object
/// points, each over every sample, so its memory and time grow with the square of the points
/// tracked. 2·10⁷ is about 0.5 GB of channel data at most (three coordinates a sample), and
/// seconds of work: 2 fingers over 2 million samples, or 60 object points over 10 000 samples.
pub const MAX_CHANNEL_SAMPLES: u64 = 20_000_000;

/// The channels [`classify`] builds for `fingers` fingers and `points` object points in all
/// (each finger's object point included).
pub fn channel_count(fingers: usize, points: usize) -> u64 {
    let pairs = |n: usize| (n as u64) * (n as u64).saturating_sub(1) / 2;
    2 * fingers as u64 + pairs(fingers) + pairs(points)
}

use serde::{Deserialize, Serialize};

/// A point in centimetres; 2-D data has `z = 0`.
pub type PointCm = [f64; 3];

/// A recording: sample times and, per sample, every tracked point. Build one by hand and call
/// [`Recording::validate`], or read one with [`Recording::parse`].
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Sample times \[s\], strictly increasing.
    pub times_s: Vec<f64>,
    /// 2 or 3: the dimension of the points as given (2-D points have `z = 0`).
    pub dimension: usize,
    /// The fingers (at least one).
    pub fingers: Vec<FingerTrack>,
    /// Extra tracked object points for Eq. 4.
    pub object_points: Vec<PointTrack>,
    /// The phase of the trial at each sample, where the source knows it (simulator run files);
    /// not used by the classifier.
    pub phases: Option<Vec<Phase>>,
}

/// The three points of one finger (the paper's §2), one entry per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct FingerTrack {
    /// The finger's name (`"0"`, `"i"`, …).
    pub name: String,
    /// `Pf_i`: the point on the fingertip \[cm\].
    pub tip_cm: Vec<PointCm>,
    /// `Pd_i`: the material point of the object under the fingertip \[cm\].
    pub object_cm: Vec<PointCm>,
    /// `P_i`: the floor point under the finger \[cm\]; `None` = the object point at the first
    /// sample (Eq. 1), held fixed.
    pub floor_cm: Option<Vec<PointCm>>,
    /// Whether the finger touches the object at each sample; `None` = always.
    pub in_contact: Option<Vec<bool>>,
}

/// An extra tracked material point of the object.
#[derive(Debug, Clone, PartialEq)]
pub struct PointTrack {
    /// The point's name.
    pub name: String,
    /// Its position at each sample \[cm\].
    pub track_cm: Vec<PointCm>,
}

/// The classes of the paper's §2, plus `static` and `mixed`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Motion {
    /// Nothing moves relative to anything (within the tolerance).
    Static,
    /// Wiping motion (Eq. 2) of a rigid object: object-point distances kept (Eq. 4).
    WipingSlide,
    /// Wiping motion (Eq. 2) in which the object deforms (Eq. 4 fails).
    WipingDeformation,
    /// Fingers slide over an object that stays put (Eq. 3).
    PathTracking,
    /// Fingers slip on the object and the object moves on the floor: none of the paper's classes.
    Mixed,
}

impl Motion {
    /// The label as written in tables and JSON (`"wiping-slide"`, …).
    pub fn as_str(self) -> &'static str {
        match self {
            Motion::Static => "static",
            Motion::WipingSlide => "wiping-slide",
            Motion::WipingDeformation => "wiping-deformation",
            Motion::PathTracking => "path-tracking",
            Motion::Mixed => "mixed",
        }
    }
}

impl std::fmt::Display for Motion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The classifier's tunables.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClassifyParams {
    /// δ: two points are "equal" in Eqs. 1–5 when they differ by no more than this \[cm\].
    ///
    /// Default 0.5 mm. Optical motion capture and tracked fiducial markers are noisy at about
    /// 0.1 mm RMS per coordinate and robot encoders far less, so δ = 0.5 mm puts typical marker
    /// noise at σ ≈ δ/5 — the noise level the classifier is tested at (≥ 99 % of samples right).
    /// It is also about the thickness of the cloth the paper handles (0.2–0.4 mm), far below the
    /// motions that matter (a 30 mm wipe, a 60 mm pinch length).
    pub tolerance: Cm,
    /// D \[s\]: the time over which "before" and "after" are compared, and the shortest segment
    /// kept; shorter blips are merged into their neighbours.
    ///
    /// Default 0.2 s: the phases of a pinch (press, wipe, release) each last well over half a
    /// second, while contact chatter and tracking glitches last a few frames; at a typical
    /// capture rate of 100 Hz the window holds about 20 samples, enough to average marker noise
    /// down (the windowed change of a channel then has about a fifth of δ of noise). With δ it
    /// sets the slowest motion that counts, δ / D = 2.5 mm/s.
    pub min_duration_s: f64,
}

impl Default for ClassifyParams {
    fn default() -> Self {
        Self { tolerance: Cm(0.05), min_duration_s: 0.2 }
    }
}

/// Changes of the four channel groups within a segment \[cm\] (the largest over the group's
/// channels). `None` where the group has no channel (one finger: no fingertip distance; no
/// finger in contact: no slip).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Changes {
    /// Finger/object relative displacement, any finger (Eqs. 2, 3).
    pub slip: Option<Cm>,
    /// Object/floor displacement, any finger's object point (Eqs. 2, 3).
    pub floor_displacement: Option<Cm>,
    /// Change of a fingertip distance (Eq. 5).
    pub tip_distance_change: Option<Cm>,
    /// Change of a distance between tracked object points (Eq. 4).
    pub object_distance_change: Option<Cm>,
}

/// Why a segment got its label.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Evidence {
    /// The median, over the segment's interior samples, of the change within a window of length
    /// D: the values the label compares with the tolerance.
    pub window: Changes,
    /// The largest change from the segment's start (the "before" state) to any later sample of
    /// it, on noise-averaged values (line fits over windows D kept inside the segment).
    pub net: Changes,
}

/// A maximal interval of one motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// Index of the segment's first sample (the first one its motion has moved).
    pub first_sample: usize,
    /// Index one past its last sample.
    pub end_sample: usize,
    /// Start time \[s\]: the time of the sample before `first_sample` (the "before" state), or of
    /// sample 0 for the first segment.
    pub t_start_s: f64,
    /// End time \[s\]: the time of its last sample (the next segment's start time).
    pub t_end_s: f64,
    /// The motion.
    pub motion: Motion,
    /// Why.
    pub evidence: Evidence,
}

/// The result of [`classify`]: segments in time order, covering every sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Classification {
    /// The parameters used.
    pub params: ClassifyParams,
    /// The segments.
    pub segments: Vec<Segment>,
}

impl Segment {
    /// The groups that the label says stay put but whose net change over the segment exceeds
    /// `tolerance` — a creep slower than δ / D (e.g. a finger slipping slowly during a wipe).
    /// Names as in [`Changes`]: `"slip"`, `"floor_displacement"`, `"object_distance_change"`.
    /// A larger minimum duration classifies such slow motions.
    pub fn creep(&self, tolerance: Cm) -> Vec<&'static str> {
        let net = &self.evidence.net;
        let still: &[(&'static str, Option<Cm>)] = match self.motion {
            Motion::Static => &[("slip", net.slip), ("floor_displacement", net.floor_displacement)],
            Motion::WipingSlide => {
                &[("slip", net.slip), ("object_distance_change", net.object_distance_change)]
            }
            Motion::WipingDeformation => &[("slip", net.slip)],
            Motion::PathTracking => &[("floor_displacement", net.floor_displacement)],
            Motion::Mixed => &[],
        };
        still
            .iter()
            .filter(|(_, v)| v.is_some_and(|v| v.0 > tolerance.0))
            .map(|(n, _)| *n)
            .collect()
    }
}

impl Classification {
    /// The label of every sample.
    pub fn labels(&self) -> Vec<Motion> {
        self.segments
            .iter()
            .flat_map(|s| std::iter::repeat_n(s.motion, s.end_sample - s.first_sample))
            .collect()
    }
}

impl Recording {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.times_s.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.times_s.is_empty()
    }

    /// How many object points Eq. 4 compares: every finger's `Pd_i` plus the extras.
    pub fn object_point_count(&self) -> usize {
        self.fingers.len() + self.object_points.len()
    }

    /// Parses a recording: JSON (`"format": "wipinch-tracks"`) when the text starts with `{`,
    /// CSV otherwise (a simulator run file is read by `wipinch_sim::RunFile`). `origin` (a path) is named in errors.
    pub fn parse(text: &str, origin: Option<&str>) -> Result<Self, Error> {
        let rec = if text.trim_start().starts_with('{') {
            json::parse(text, origin)?
        } else {
            csv::parse(text, origin)?
        };
        rec.validate().map_err(|e| match e {
            Error::Recording { origin: None, location, problem } => {
                Error::Recording { origin: origin.map(str::to_string), location, problem }
            }
            e => e,
        })?;
        Ok(rec)
    }

    /// Checks the invariants the classifier relies on: at least two samples, strictly increasing
    /// finite times, every track as long as `times_s`, finite coordinates, at least one finger,
    /// and at least two object points (Eq. 4 compares pairs).
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |location: String, problem: String| Error::Recording {
            origin: None,
            location,
            problem,
        };
        let n = self.times_s.len();
        if n < 2 {
            return Err(bad("t_s".into(), format!("has {n} samples; at least 2 are needed")));
        }
        for (k, w) in self.times_s.windows(2).enumerate() {
            if !w[0].is_finite() || !w[1].is_finite() {
                let j = if w[0].is_finite() { k + 1 } else { k };
                return Err(bad(format!("t_s[{j}]"), "must be a finite number".into()));
            }
            if w[1] <= w[0] {
                return Err(bad(
                    format!("t_s[{}]", k + 1),
                    format!(
                        "= {} s is not after t_s[{k}] = {} s; time must increase strictly",
                        w[1], w[0]
                    ),
                ));
            }
        }
        if !(self.dimension == 2 || self.dimension == 3) {
            return Err(bad("dimension".into(), format!("= {}; must be 2 or 3", self.dimension)));
        }
        if self.fingers.is_empty() {
            return Err(bad("fingers".into(), "is empty; at least one finger is needed".into()));
        }
        // Samples closer than a duration's smallest value (or times beyond its largest) are a
        // unit mix-up: rates over them overflow or vanish.
        let (min_dt, max_t) = Seconds::RANGE;
        if let Some(k) = self.times_s.iter().position(|t| t.abs() > max_t) {
            return Err(bad(format!("t_s[{k}]"), format!("must be within ±{max_t:e} s")));
        }
        if let Some(k) = self.times_s.windows(2).position(|w| w[1] - w[0] < min_dt) {
            return Err(bad(
                format!("t_s[{}]", k + 1),
                format!(
                    "is less than {min_dt:e} s after t_s[{k}]; samples must be at least that far apart (are the times in seconds?)"
                ),
            ));
        }
        let names =
            self.fingers.iter().map(|f| &f.name).chain(self.object_points.iter().map(|p| &p.name));
        for (k, name) in names.enumerate() {
            if let Some(c) = unprintable(name) {
                let what = if k < self.fingers.len() {
                    format!("fingers[{k}].name")
                } else {
                    format!("object_points[{}].name", k - self.fingers.len())
                };
                return Err(bad(
                    what,
                    format!("holds the character {:?}; names must be printable text", c),
                ));
            }
        }
        let channels = channel_count(self.fingers.len(), self.object_point_count());
        let work = channels.saturating_mul(n as u64);
        if work > MAX_CHANNEL_SAMPLES {
            return Err(bad(
                "object_points".into(),
                format!(
                    "{} fingers and {} object points over {n} samples make {channels} channels × {n} samples, more than the {MAX_CHANNEL_SAMPLES:e} channel-samples the classifier may hold (its memory grows with the square of the points); track fewer points or fewer samples",
                    self.fingers.len(),
                    self.object_point_count()
                ),
            ));
        }
        let check = |name: String, track: &[PointCm]| -> Result<(), Error> {
            if track.len() != n {
                return Err(bad(
                    name,
                    format!(
                        "has {} samples but t_s has {n}; every track needs one per sample",
                        track.len()
                    ),
                ));
            }
            // Beyond a length's largest value a difference of two coordinates can overflow.
            let max = Cm::RANGE.1;
            if let Some(k) =
                track.iter().position(|p| p.iter().any(|c| !c.is_finite() || c.abs() > max))
            {
                return Err(bad(
                    format!("{name}[{k}]"),
                    format!("has a coordinate that is not a finite number within ±{max:e} cm"),
                ));
            }
            Ok(())
        };
        for (i, f) in self.fingers.iter().enumerate() {
            check(format!("fingers[{i}].tip"), &f.tip_cm)?;
            check(format!("fingers[{i}].object"), &f.object_cm)?;
            if let Some(floor) = &f.floor_cm {
                check(format!("fingers[{i}].floor"), floor)?;
            }
            if let Some(c) = &f.in_contact
                && c.len() != n
            {
                return Err(bad(
                    format!("fingers[{i}].in_contact"),
                    format!("has {} samples but t_s has {n}", c.len()),
                ));
            }
        }
        for (k, p) in self.object_points.iter().enumerate() {
            check(format!("object_points[{k}].track"), &p.track_cm)?;
        }
        if let Some(p) = &self.phases
            && p.len() != n
        {
            return Err(bad("phases".into(), format!("has {} samples but t_s has {n}", p.len())));
        }
        if self.object_point_count() < 2 {
            return Err(Error::TooFewObjectPoints {
                fingers: self.fingers.len(),
                extra: self.object_points.len(),
            });
        }
        Ok(())
    }
}
