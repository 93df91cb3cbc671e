//! Time-parametrised joint motion: each move is a set of synchronised trapezoidal velocity
//! profiles (every joint starts and stops together, none exceeds its speed or acceleration
//! limit), sampled into a trajectory shaped like ROS 2 `trajectory_msgs/JointTrajectory`, and
//! resampled at a fixed rate for CSV. Moves start and end at rest, with no acceleration.

use crate::force::{ForceControl, JointForce};
use serde::{Deserialize, Serialize};
use wipinch_hand::{JOINT_NAMES, JointLimits, N_JOINTS};

/// Distances below this are no motion \[m or rad\]: a joint that moves less holds still.
const STILL: f64 = 1e-12;

/// One joint's rest-to-rest move of `distance` (signed) in `duration`, with acceleration `accel`
/// and cruise speed `cruise` (a triangle when it never cruises).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Profile {
    distance: f64,
    accel: f64,
    cruise: f64,
    accel_time: f64,
    duration: f64,
}

impl Profile {
    /// The fastest move of `|d|` under `v` and `a`: `|d|/v + v/a` when it reaches `v`, else
    /// `2√(|d|/a)`.
    fn min_time(d: f64, v: f64, a: f64) -> f64 {
        let d = d.abs();
        if d <= STILL {
            0.0
        } else if d >= v * v / a {
            d / v + v / a
        } else {
            2.0 * (d / a).sqrt()
        }
    }

    /// The move of `d` that takes exactly `t` ≥ [`Profile::min_time`] with the acceleration
    /// `a`: its cruise speed solves `d = v (t − v/a)`, the smaller root.
    fn with_duration(d: f64, a: f64, t: f64) -> Self {
        let m = d.abs();
        if m <= STILL || t <= 0.0 {
            return Self { distance: 0.0, accel: 0.0, cruise: 0.0, accel_time: 0.0, duration: t };
        }
        let disc = (a * a * t * t - 4.0 * a * m).max(0.0);
        let v = (a * t - disc.sqrt()) / 2.0;
        Self { distance: d, accel: a, cruise: v, accel_time: v / a, duration: t }
    }

    /// Position offset, velocity and acceleration at time `t` into the move (the acceleration
    /// of the phase that starts at `t`; at either end, where the joint is at rest, none).
    fn at(&self, t: f64) -> (f64, f64, f64) {
        if self.distance == 0.0 {
            return (0.0, 0.0, 0.0);
        }
        if t <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        if t >= self.duration {
            return (self.distance, 0.0, 0.0);
        }
        let sign = self.distance.signum();
        let (a, v, ta, tt) = (self.accel, self.cruise, self.accel_time, self.duration);
        let t = t.clamp(0.0, tt);
        let (s, vel, acc) = if t < ta {
            (0.5 * a * t * t, a * t, a)
        } else if t < tt - ta {
            (0.5 * a * ta * ta + v * (t - ta), v, 0.0)
        } else {
            let r = tt - t;
            (self.distance.abs() - 0.5 * a * r * r, a * r, -a)
        };
        (sign * s, sign * vel, sign * acc)
    }
}

/// A rest-to-rest move of all joints from `from` to `to`, synchronised.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Move {
    from: [f64; N_JOINTS],
    profiles: [Profile; N_JOINTS],
    /// The joints whose force is limited during the move (the others may use their drive's).
    pub(crate) forces: Vec<JointForce>,
    pub(crate) duration: f64,
}

impl Move {
    /// The move from `from` to `to` in the least time that keeps joint k within `speed[k]` and
    /// its acceleration limit, with the force limits `forces`; or a dwell of `hold` seconds
    /// when nothing moves.
    pub(crate) fn new(
        limits: &[JointLimits; N_JOINTS],
        from: [f64; N_JOINTS],
        to: [f64; N_JOINTS],
        speed: [f64; N_JOINTS],
        forces: Vec<JointForce>,
        hold: f64,
    ) -> Self {
        let duration = (0..N_JOINTS)
            .map(|k| Profile::min_time(to[k] - from[k], speed[k], limits[k].acceleration))
            .fold(hold, f64::max);
        let profiles = std::array::from_fn(|k| {
            Profile::with_duration(to[k] - from[k], limits[k].acceleration, duration)
        });
        Self { from, profiles, forces, duration }
    }

    /// Positions, velocities and accelerations at `t` into the move.
    fn at(&self, t: f64) -> ([f64; N_JOINTS], [f64; N_JOINTS], [f64; N_JOINTS]) {
        let mut out = ([0.0; N_JOINTS], [0.0; N_JOINTS], [0.0; N_JOINTS]);
        for k in 0..N_JOINTS {
            let (s, v, a) = self.profiles[k].at(t);
            out.0[k] = self.from[k] + s;
            out.1[k] = v;
            out.2[k] = a;
        }
        out
    }

    /// The joint positions at the end.
    pub(crate) fn end(&self) -> [f64; N_JOINTS] {
        self.at(self.duration).0
    }

    /// The most force or torque joint `k` may use during the move: its force limit, else its
    /// drive's \[N, N·m\].
    pub(crate) fn max_effort(&self, limits: &[JointLimits; N_JOINTS], k: usize) -> f64 {
        self.forces
            .iter()
            .find(|f| f.joint == k)
            .map_or(limits[k].effort, |f| f.control.max_effort_n())
    }

    /// The force each joint is commanded to press with: a grip's, else none \[N\] (the effort
    /// of an effort-commanded hand, [`crate::HandControl::Effort`]).
    fn desired_effort(&self) -> [f64; N_JOINTS] {
        let mut e = [0.0; N_JOINTS];
        for f in &self.forces {
            if let ForceControl::Grip { command, .. } = f.control {
                e[f.joint] = command.max_effort;
            }
        }
        e
    }
}

/// `time_from_start` as ROS writes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Duration {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds, `0..1e9`.
    pub nanosec: u32,
}

impl Duration {
    /// From seconds, rounded to the nanosecond.
    pub fn from_secs(t: f64) -> Self {
        let ns = (t * 1e9).round() as i64;
        Self { sec: (ns / 1_000_000_000) as i32, nanosec: (ns % 1_000_000_000) as u32 }
    }

    /// In seconds.
    pub fn secs(self) -> f64 {
        f64::from(self.sec) + f64::from(self.nanosec) * 1e-9
    }
}

/// One point of a [`JointTrajectory`] (SI: m, rad, m/s, rad/s, m/s², rad/s², N).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryPoint {
    /// Joint positions.
    pub positions: Vec<f64>,
    /// Joint velocities.
    pub velocities: Vec<f64>,
    /// Joint accelerations.
    pub accelerations: Vec<f64>,
    /// Empty (and left out of the JSON) for a hand on position interfaces, which a
    /// `joint_trajectory_controller` requires. For [`crate::HandControl::Effort`]: the force
    /// each joint is commanded to press with, as ROS means it (a desired effort, not a limit):
    /// a grip's force on the joints that grip, 0 on the others. Limits are in
    /// [`crate::ForceLimit`]s.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub effort: Vec<f64>,
    /// Time of the point from the start of the trajectory.
    pub time_from_start: Duration,
}

/// A trajectory laid out like ROS 2 `trajectory_msgs/JointTrajectory`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointTrajectory {
    /// The joints, in the order of every point's vectors ([`JOINT_NAMES`]).
    pub joint_names: Vec<String>,
    /// The points, at strictly increasing times.
    pub points: Vec<TrajectoryPoint>,
}

/// Samples `moves` (run one after the other) every `interval` seconds and at each move's end,
/// with the desired efforts when `with_effort`. Returns the trajectory and, per move, the index
/// of its last point.
pub(crate) fn sample(
    moves: &[Move],
    interval: f64,
    with_effort: bool,
) -> (JointTrajectory, Vec<usize>) {
    let mut points = Vec::new();
    let mut ends = Vec::with_capacity(moves.len());
    let mut t0 = 0.0;
    let point = |m: &Move, t: f64, at: f64| {
        let (q, v, a) = m.at(t);
        TrajectoryPoint {
            positions: q.to_vec(),
            velocities: v.to_vec(),
            accelerations: a.to_vec(),
            effort: if with_effort { m.desired_effort().to_vec() } else { Vec::new() },
            time_from_start: Duration::from_secs(at),
        }
    };
    if let Some(first) = moves.first() {
        points.push(point(first, 0.0, 0.0));
    }
    for m in moves {
        let n = (m.duration / interval).ceil().max(1.0) as usize;
        for k in 1..=n {
            let t = (k as f64 * interval).min(m.duration);
            let p = point(m, t, t0 + t);
            if points
                .last()
                .is_none_or(|last: &TrajectoryPoint| last.time_from_start < p.time_from_start)
            {
                points.push(p);
            }
        }
        t0 += m.duration;
        ends.push(points.len() - 1);
    }
    let joint_names = JOINT_NAMES.iter().map(|s| s.to_string()).collect();
    (JointTrajectory { joint_names, points }, ends)
}

/// Positions of `moves` at a fixed `rate_hz`, from 0 to the end: `(time, move index,
/// positions)`.
pub(crate) fn resample(moves: &[Move], rate_hz: f64) -> Vec<(f64, usize, [f64; N_JOINTS])> {
    let total: f64 = moves.iter().map(|m| m.duration).sum();
    let n = (total * rate_hz).floor() as usize;
    let mut rows = Vec::with_capacity(n + 2);
    let (mut k, mut t0) = (0, 0.0);
    for i in 0..=n {
        let t = i as f64 / rate_hz;
        while k + 1 < moves.len() && t > t0 + moves[k].duration {
            t0 += moves[k].duration;
            k += 1;
        }
        rows.push((t, k, moves[k].at(t - t0).0));
    }
    if let Some(last) = moves.last()
        && rows.last().is_none_or(|r| r.0 < total)
    {
        rows.push((total, moves.len() - 1, last.end()));
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_profile_covers_its_distance_within_its_limits() {
        for (d, v, a) in [(0.1, 0.05, 0.5), (-0.003, 0.05, 0.5), (1.0, 2.0, 0.1)] {
            let t = Profile::min_time(d, v, a);
            for stretch in [1.0, 1.7] {
                let p = Profile::with_duration(d, a, t * stretch);
                assert!((p.at(p.duration).0 - d).abs() < 1e-12);
                assert!(p.cruise <= v * (1.0 + 1e-9), "{p:?}");
                let steps = 1000;
                for i in 0..=steps {
                    let s = p.duration * i as f64 / steps as f64;
                    let (_, vel, acc) = p.at(s);
                    assert!(vel.abs() <= v * (1.0 + 1e-9) && acc.abs() <= a);
                }
            }
        }
    }

    #[test]
    fn durations_round_to_the_nanosecond() {
        let d = Duration::from_secs(12.345_678_901_4);
        assert_eq!(d, Duration { sec: 12, nanosec: 345_678_901 });
        assert!((d.secs() - 12.345_678_901).abs() < 1e-12);
    }
}
