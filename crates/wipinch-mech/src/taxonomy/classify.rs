//! The classifier proper: windowed changes of the channel groups, per-sample labels (Eqs. 2–5),
//! blip merging and boundary placement. The method is described in the `taxonomy` module docs.

use super::{
    Changes, Classification, ClassifyParams, Evidence, Motion, PointCm, Recording, Segment,
};
use crate::units::Cm;
use crate::{Error, OutOfRange};
use std::collections::HashMap;

/// Which of the taxonomy's quantities a channel measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Group {
    /// `Pf_i − Pd_i` (Eqs. 2, 3).
    Slip,
    /// `Pd_i − P_i` (Eqs. 2, 3).
    Floor,
    /// `‖Pf_i − Pf_j‖` (Eq. 5).
    Tips,
    /// `‖P_A − P_B‖` (Eq. 4).
    Object,
}

/// One time series that the taxonomy compares before and after a displacement.
#[derive(Debug)]
struct Channel {
    group: Group,
    /// Components per sample (the point dimension, or 1 for a distance).
    dims: usize,
    /// `values[k * dims + d]` \[cm\].
    values: Vec<f64>,
    /// Whether the channel is defined at each sample (its fingers touch the object).
    active: Option<Vec<bool>>,
    /// `in_contact[k]` = number of active samples before sample `k` (prefix counts).
    in_contact: Option<Vec<usize>>,
}

impl Channel {
    fn new(group: Group, dims: usize, values: Vec<f64>, active: Option<Vec<bool>>) -> Self {
        let in_contact = active.as_ref().map(|a| {
            std::iter::once(0)
                .chain(a.iter().scan(0, |c, &x| {
                    *c += usize::from(x);
                    Some(*c)
                }))
                .collect()
        });
        Self { group, dims, values, active, in_contact }
    }

    /// Whether the channel takes part over samples `lo..=hi`: its fingers are in contact for at
    /// least half of them (so that contact chatter of a frame or two does not drop a finger).
    fn active_over(&self, lo: usize, hi: usize) -> bool {
        self.in_contact.as_ref().is_none_or(|c| 2 * (c[hi + 1] - c[lo]) > hi - lo)
    }
}

fn sub(a: &PointCm, b: &PointCm) -> PointCm {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: &PointCm) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

fn and_masks(a: Option<&Vec<bool>>, b: Option<&Vec<bool>>) -> Option<Vec<bool>> {
    match (a, b) {
        (None, None) => None,
        (Some(m), None) | (None, Some(m)) => Some(m.clone()),
        (Some(x), Some(y)) => Some(x.iter().zip(y).map(|(&p, &q)| p && q).collect()),
    }
}

fn build_channels(rec: &Recording) -> Vec<Channel> {
    let dims = rec.dimension;
    let vector = |group, points: Vec<PointCm>, active: Option<Vec<bool>>| {
        Channel::new(group, dims, points.iter().flat_map(|p| p[..dims].to_vec()).collect(), active)
    };
    let distance = |group, a: &[PointCm], b: &[PointCm], active| {
        Channel::new(group, 1, a.iter().zip(b).map(|(p, q)| norm(&sub(p, q))).collect(), active)
    };
    let mut out = Vec::new();
    for f in &rec.fingers {
        let slip = f.tip_cm.iter().zip(&f.object_cm).map(|(p, q)| sub(p, q)).collect();
        out.push(vector(Group::Slip, slip, f.in_contact.clone()));
        let floor = match &f.floor_cm {
            Some(fl) => f.object_cm.iter().zip(fl).map(|(p, q)| sub(p, q)).collect(),
            None => f.object_cm.iter().map(|p| sub(p, &f.object_cm[0])).collect(),
        };
        out.push(vector(Group::Floor, floor, None));
    }
    for (i, a) in rec.fingers.iter().enumerate() {
        for b in &rec.fingers[i + 1..] {
            let active = and_masks(a.in_contact.as_ref(), b.in_contact.as_ref());
            out.push(distance(Group::Tips, &a.tip_cm, &b.tip_cm, active));
        }
    }
    let objects: Vec<&[PointCm]> = rec
        .fingers
        .iter()
        .map(|f| f.object_cm.as_slice())
        .chain(rec.object_points.iter().map(|p| p.track_cm.as_slice()))
        .collect();
    for (i, a) in objects.iter().enumerate() {
        for b in &objects[i + 1..] {
            out.push(distance(Group::Object, a, b, None));
        }
    }
    out
}

/// Every tracked point (fingertips while in contact, object points, given floor points, extra
/// points) as a channel of its own, for placing boundaries (its group is not used).
fn point_channels(rec: &Recording) -> Vec<Channel> {
    let dims = rec.dimension;
    let point = |track: &[PointCm], active: Option<Vec<bool>>| {
        let values = track.iter().flat_map(|p| p[..dims].to_vec()).collect();
        Channel::new(Group::Floor, dims, values, active)
    };
    let mut out = Vec::new();
    for f in &rec.fingers {
        out.push(point(&f.tip_cm, f.in_contact.clone()));
        out.push(point(&f.object_cm, None));
        if let Some(fl) = &f.floor_cm {
            out.push(point(fl, None));
        }
    }
    out.extend(rec.object_points.iter().map(|p| point(&p.track_cm, None)));
    out
}

/// The samples `lo..=hi` of a window of length `d` centred on `t`, shifted inward so that it
/// stays within `times[first..=last]`, and widened to at least two samples.
fn window(times: &[f64], t: f64, d: f64, first: usize, last: usize) -> (usize, usize) {
    let (t0, t1) = (times[first], times[last]);
    let (mut a, mut b) = (t - d / 2.0, t + d / 2.0);
    if a < t0 {
        b += t0 - a;
        a = t0;
    }
    if b > t1 {
        a = (a - (b - t1)).max(t0);
        b = t1;
    }
    // A sample exactly on an edge is in, whatever the rounding of its time.
    let eps = 1e-9 * d;
    let seg = &times[first..=last];
    let lo = first + seg.partition_point(|&x| x < a - eps);
    let hi = (first + seg.partition_point(|&x| x <= b + eps)).saturating_sub(1).max(lo);
    if hi > lo {
        (lo, hi)
    } else if hi < last {
        (lo, hi + 1)
    } else {
        (lo.saturating_sub(1).max(first), hi)
    }
}

/// Prefix sums of one channel over samples `lo..=hi`, for least-squares lines through any
/// sub-range in O(1). Times and values are taken relative to sample `lo` to limit cancellation.
struct Sums {
    lo: usize,
    t0: f64,
    y0: [f64; 3],
    dims: usize,
    /// `[Σt, Σt²]` and per component `[Σy, Σty, Σy²]` over samples `lo..lo + i`.
    t: Vec<[f64; 2]>,
    y: Vec<[[f64; 3]; 3]>,
}

/// Sums over one range: count, Σt, Σt² and per component Σy, Σty, Σy² (relative values).
struct Moments {
    n: f64,
    t: f64,
    tt: f64,
    y: [[f64; 3]; 3],
}

impl Sums {
    fn new(times: &[f64], ch: &Channel, lo: usize, hi: usize) -> Self {
        let (t0, dims) = (times[lo], ch.dims);
        let mut y0 = [0.0; 3];
        y0[..dims].copy_from_slice(&ch.values[lo * dims..(lo + 1) * dims]);
        let (mut t, mut y) = (vec![[0.0; 2]], vec![[[0.0; 3]; 3]]);
        for (j, &tj) in times.iter().enumerate().take(hi + 1).skip(lo) {
            let x = tj - t0;
            let (pt, mut py) = (t[t.len() - 1], y[y.len() - 1]);
            t.push([pt[0] + x, pt[1] + x * x]);
            for d in 0..dims {
                let v = ch.values[j * dims + d] - y0[d];
                py[d] = [py[d][0] + v, py[d][1] + x * v, py[d][2] + v * v];
            }
            y.push(py);
        }
        Self { lo, t0, y0, dims, t, y }
    }

    /// The sums over samples `a..=b`.
    fn moments(&self, a: usize, b: usize) -> Moments {
        let (i, j) = (a - self.lo, b + 1 - self.lo);
        let mut y = [[0.0; 3]; 3];
        for (d, yd) in y.iter_mut().enumerate().take(self.dims) {
            *yd = [0, 1, 2].map(|m| self.y[j][d][m] - self.y[i][d][m]);
        }
        Moments {
            n: (b + 1 - a) as f64,
            t: self.t[j][0] - self.t[i][0],
            tt: self.t[j][1] - self.t[i][1],
            y,
        }
    }

    /// Least-squares line through samples `a..=b`: its value at time `t` and its slope, per
    /// component.
    fn fit(&self, a: usize, b: usize, t: f64) -> ([f64; 3], [f64; 3]) {
        let m = self.moments(a, b);
        let stt = m.tt - m.t * m.t / m.n;
        let (mut value, mut slope) = (self.y0, [0.0; 3]);
        for d in 0..self.dims {
            let s = if stt > 1e-12 * m.tt.max(1e-300) {
                (m.y[d][1] - m.t * m.y[d][0] / m.n) / stt
            } else {
                0.0 // one sample, or all at one time: no slope
            };
            value[d] += m.y[d][0] / m.n + s * (t - self.t0 - m.t / m.n);
            slope[d] = s;
        }
        (value, slope)
    }
}

/// Per-sample largest windowed change of each group \[cm\]; `None` where no channel of the group is
/// active.
#[derive(Debug, Clone, Copy, Default)]
struct Rates {
    slip: Option<f64>,
    floor: Option<f64>,
    tips: Option<f64>,
    object: Option<f64>,
}

impl Rates {
    fn add(&mut self, group: Group, v: f64) {
        let slot = match group {
            Group::Slip => &mut self.slip,
            Group::Floor => &mut self.floor,
            Group::Tips => &mut self.tips,
            Group::Object => &mut self.object,
        };
        *slot = Some(slot.map_or(v, |s: f64| s.max(v)));
    }

    fn changes(&self) -> Changes {
        Changes {
            slip: self.slip.map(Cm),
            floor_displacement: self.floor.map(Cm),
            tip_distance_change: self.tips.map(Cm),
            object_distance_change: self.object.map(Cm),
        }
    }

    /// Eqs. 2–4 with "=" read as "within `tol`".
    fn motion(&self, tol: f64) -> Motion {
        let moves = |x: Option<f64>| x.is_some_and(|v| v > tol);
        let (slip, floor) = (moves(self.slip), moves(self.floor));
        if self.slip.is_none() {
            // No finger touches the object: it is not one of the paper's motions if it moves.
            return if floor { Motion::Mixed } else { Motion::Static };
        }
        match (slip, floor) {
            (false, false) => Motion::Static,
            (false, true) if moves(self.object) => Motion::WipingDeformation,
            (false, true) => Motion::WipingSlide,
            (true, false) => Motion::PathTracking,
            (true, true) => Motion::Mixed,
        }
    }
}

/// Which groups a boundary between `a` and `b` is defined by: slip, floor, object distances.
fn differing_groups(a: Motion, b: Motion) -> Vec<Group> {
    // (slip, floor, deforms) — deformation is only defined for wiping motions.
    let state = |m| match m {
        Motion::Static => (false, false, None),
        Motion::WipingSlide => (false, true, Some(false)),
        Motion::WipingDeformation => (false, true, Some(true)),
        Motion::PathTracking => (true, false, None),
        Motion::Mixed => (true, true, None),
    };
    let (sa, sb) = (state(a), state(b));
    let mut g = Vec::new();
    if sa.0 != sb.0 {
        g.push(Group::Slip);
    }
    if sa.1 != sb.1 {
        g.push(Group::Floor);
    }
    if matches!((sa.2, sb.2), (Some(x), Some(y)) if x != y) {
        g.push(Group::Object);
    }
    g
}

/// Sum of squared residuals of continuous two-piece lines with their corner at `times[c]`, fitted
/// to every component of the channels (their sums over `lo..=hi`).
fn hinge_cost(times: &[f64], sums: &[Sums], lo: usize, hi: usize, c: usize) -> f64 {
    let Some(first) = sums.first() else { return f64::INFINITY };
    let tc = times[c] - first.t0;
    // Basis 1, min(t − tc, 0), max(t − tc, 0): the left part is lo..=c, the right c+1..=hi.
    let (l, r) = (first.moments(lo, c), first.moments(c + 1, hi));
    let (xl, xr) = (l.t - l.n * tc, r.t - r.n * tc);
    let xxl = l.tt - 2.0 * tc * l.t + l.n * tc * tc;
    let xxr = r.tt - 2.0 * tc * r.t + r.n * tc * tc;
    let a = [[l.n + r.n, xl, xr], [xl, xxl, 0.0], [xr, 0.0, xxr]];
    let Some(inv) = invert3(&a) else { return f64::INFINITY };
    let mut cost = 0.0;
    for s in sums {
        let (l, r) = (s.moments(lo, c), s.moments(c + 1, hi));
        for d in 0..s.dims {
            let b = [l.y[d][0] + r.y[d][0], l.y[d][1] - tc * l.y[d][0], r.y[d][1] - tc * r.y[d][0]];
            let yy = l.y[d][2] + r.y[d][2];
            let fit: f64 =
                (0..3).map(|i| b[i] * (0..3).map(|j| inv[i][j] * b[j]).sum::<f64>()).sum();
            cost += (yy - fit).max(0.0);
        }
    }
    cost
}

fn invert3(m: &[[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let c = |r: usize, s: usize| {
        let (r1, r2, s1, s2) = ((r + 1) % 3, (r + 2) % 3, (s + 1) % 3, (s + 2) % 3);
        m[r1][s1] * m[r2][s2] - m[r1][s2] * m[r2][s1]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    if det.abs() <= 1e-300 || !det.is_finite() {
        return None;
    }
    let mut inv = [[0.0; 3]; 3];
    for (r, row) in inv.iter_mut().enumerate() {
        for (s, v) in row.iter_mut().enumerate() {
            *v = c(s, r) / det;
        }
    }
    Some(inv)
}

/// Classifies a recording into segments of one [`Motion`] each (the paper's §2, Eqs. 1–5).
///
/// ```
/// use wipinch_mech::taxonomy::{classify, ClassifyParams, FingerTrack, Motion, Recording};
/// // Finger 0 drags the cloth 30 mm toward finger 1 in 1.5 s, after 0.5 s of pressing.
/// let times_s: Vec<f64> = (0..=200).map(|k| k as f64 * 0.01).collect();
/// let x0 = |t: f64| if t < 0.5 { 0.0 } else { 2.0 * (t - 0.5) }; // cm
/// let finger = |name: &str, x: &dyn Fn(f64) -> f64| FingerTrack {
///     name: name.into(),
///     tip_cm: times_s.iter().map(|&t| [x(t), 0.0, 0.0]).collect(),
///     object_cm: times_s.iter().map(|&t| [x(t), -0.05, 0.0]).collect(),
///     floor_cm: None,
///     in_contact: None,
/// };
/// let rec = Recording {
///     fingers: vec![finger("i", &x0), finger("j", &|_| 6.0)],
///     object_points: vec![],
///     phases: None,
///     dimension: 2,
///     times_s,
/// };
/// let c = classify(&rec, &ClassifyParams::default())?;
/// let motions: Vec<Motion> = c.segments.iter().map(|s| s.motion).collect();
/// assert_eq!(motions, [Motion::Static, Motion::WipingDeformation]);
/// assert_eq!(c.segments[1].first_sample, 51); // the first sample that has moved
/// assert_eq!(c.segments[1].t_start_s, 0.5);
/// # Ok::<(), wipinch_mech::Error>(())
/// ```
pub fn classify(rec: &Recording, params: &ClassifyParams) -> Result<Classification, Error> {
    rec.validate()?;
    let tol = params.tolerance.0;
    let d = params.min_duration_s;
    if !(tol.is_finite() && tol > 0.0) {
        return Err(OutOfRange::new("tolerance", tol, "a finite length greater than zero").into());
    }
    if !(d.is_finite() && d > 0.0) {
        return Err(
            OutOfRange::new("min_duration_s", d, "a finite duration greater than zero").into()
        );
    }
    let times = &rec.times_s;
    let n = times.len();
    let channels = build_channels(rec);

    // 1. Per sample: the largest change of each group over a window of length D.
    let windows: Vec<(usize, usize)> =
        times.iter().map(|&t| window(times, t, d, 0, n - 1)).collect();
    let mut rates = vec![Rates::default(); n];
    for ch in &channels {
        let sums = Sums::new(times, ch, 0, n - 1);
        for (k, &(lo, hi)) in windows.iter().enumerate() {
            if ch.active_over(lo, hi) {
                let (_, slope) = sums.fit(lo, hi, times[k]);
                rates[k].add(ch.group, d * slope.iter().map(|s| s * s).sum::<f64>().sqrt());
            }
        }
    }

    // 2. Runs of equal labels, settled (see `settle`), with their boundaries placed at the
    //    corners of the changing channels; placing boundaries can shrink a run that was only
    //    the window's view of a transition (such as the `mixed` between path tracking and a
    //    wiping slide), so settle and place again until nothing changes.
    let mut runs: Vec<(Motion, usize)> = Vec::new();
    for (k, r) in rates.iter().enumerate() {
        let m = r.motion(tol);
        if runs.last().is_none_or(|&(last, _)| last != m) {
            runs.push((m, k));
        }
    }
    let points = point_channels(rec);
    let ctx = Context {
        times,
        windows: &windows,
        rates: &rates,
        channels: &channels,
        points: &points,
        tol,
        d,
    };
    for _ in 0..4 {
        ctx.settle(&mut runs);
        ctx.place_boundaries(&mut runs);
        let placed = runs.clone();
        ctx.settle(&mut runs);
        if runs == placed {
            break;
        }
    }

    // 3. Segments with their evidence, each from the sample before its motion to its last one.
    let segments = (0..runs.len())
        .map(|b| {
            let (motion, s) = runs[b];
            let e = runs.get(b + 1).map_or(n, |r| r.1);
            let (first, last) = (s.saturating_sub(1), e - 1);
            let (t_start_s, t_end_s) = (times[first], times[last]);
            let interior = ctx.interior(&runs, b);
            let interior = if interior.is_empty() { vec![(first + last) / 2] } else { interior };
            let window = ctx.median_rates(&interior);
            let net = net_changes(times, &channels, first, last, d);
            Segment {
                first_sample: s,
                end_sample: e,
                t_start_s,
                t_end_s,
                motion,
                evidence: Evidence { window: window.changes(), net: net.changes() },
            }
        })
        .collect();
    Ok(Classification { params: *params, segments })
}

/// What settling and boundary placement work on.
struct Context<'a> {
    times: &'a [f64],
    /// Each sample's window `lo..=hi` (length D).
    windows: &'a [(usize, usize)],
    rates: &'a [Rates],
    channels: &'a [Channel],
    /// Every tracked point as a channel (for placing boundaries only).
    points: &'a [Channel],
    tol: f64,
    d: f64,
}

impl<'a> Context<'a> {
    /// Samples of run `i` whose whole window lies inside the run (from the sample before its
    /// first to its last): the ones that see only the run's own motion.
    fn interior(&self, runs: &[(Motion, usize)], i: usize) -> Vec<usize> {
        let (s, e) = (runs[i].1, runs.get(i + 1).map_or(self.times.len(), |r| r.1));
        let (first, last) = (s.saturating_sub(1), e - 1);
        (s..e).filter(|&k| self.windows[k].0 >= first && self.windows[k].1 <= last).collect()
    }

    /// Per group, the median windowed change over `samples`; `None` where the group is active
    /// in fewer than half of them.
    fn median_rates(&self, samples: &[usize]) -> Rates {
        let median = |f: fn(&Rates) -> Option<f64>| {
            let mut v: Vec<f64> = samples.iter().filter_map(|&k| f(&self.rates[k])).collect();
            if 2 * v.len() < samples.len() || v.is_empty() {
                return None;
            }
            v.sort_by(f64::total_cmp);
            Some(v[v.len() / 2])
        };
        Rates {
            slip: median(|r| r.slip),
            floor: median(|r| r.floor),
            tips: median(|r| r.tips),
            object: median(|r| r.object),
        }
    }

    /// Until nothing changes: a run is relabelled from the median of each group's windowed
    /// change over its interior samples (so that isolated noise does not decide); a run with no
    /// interior sample — shorter than D — is a blip and takes the label of its neighbour (the
    /// one on both sides, else the longer one), shortest first.
    fn settle(&self, runs: &mut Vec<(Motion, usize)>) {
        // The verdict on a run depends only on its extent: `None` for a blip.
        let mut verdicts: HashMap<(usize, usize), Option<Motion>> = HashMap::new();
        for _ in 0..4 * runs.len() + 4 {
            runs.dedup_by_key(|r| r.0);
            if runs.len() < 2 {
                return;
            }
            let verdict: Vec<Option<Motion>> = (0..runs.len())
                .map(|i| {
                    let key = (runs[i].1, runs.get(i + 1).map_or(self.times.len(), |r| r.1));
                    *verdicts.entry(key).or_insert_with(|| {
                        let inner = self.interior(runs, i);
                        (!inner.is_empty()).then(|| self.median_rates(&inner).motion(self.tol))
                    })
                })
                .collect();
            let mut changed = false;
            for (run, m) in runs.iter_mut().zip(&verdict) {
                if let Some(m) = *m {
                    changed |= m != run.0;
                    run.0 = m;
                }
            }
            if changed {
                continue;
            }
            let dur = |i: usize| {
                let e = runs.get(i + 1).map_or(self.times.len(), |r| r.1);
                self.times[e - 1] - self.times[runs[i].1.saturating_sub(1)]
            };
            let Some(i) = (0..runs.len())
                .filter(|&i| verdict[i].is_none())
                .min_by(|&a, &b| dur(a).total_cmp(&dur(b)))
            else {
                return;
            };
            let into = if i == 0 {
                1
            } else if i + 1 == runs.len() || dur(i - 1) >= dur(i + 1) {
                i - 1
            } else {
                i + 1
            };
            // Relabelled; `dedup_by_key` then keeps the earlier start of the two.
            runs[i].0 = runs[into].0;
        }
    }

    /// Moves each boundary to the corner where continuous two-piece lines fit the tracked points
    /// (or channels) that change velocity there best; the new run starts at the first sample
    /// after the corner.
    fn place_boundaries(&self, runs: &mut [(Motion, usize)]) {
        let (times, channels, tol, d) = (self.times, self.channels, self.tol, self.d);
        let n = times.len();
        for b in 1..runs.len() {
            let (prev, c) = (runs[b - 1].1, runs[b].1 - 1);
            let next = runs.get(b + 1).map_or(n, |r| r.1);
            let reach = 1.5 * d;
            let lo = prev.saturating_sub(1).max(times.partition_point(|&x| x < times[c] - reach));
            let hi = (next - 1).min(times.partition_point(|&x| x <= times[c] + reach) - 1);
            // The corner is carried by every tracked point whose velocity changes there by more
            // than δ per window D (compared D before and D after the coarse boundary): raw
            // points are half as noisy as the differences between them. If none does (a moving
            // floor frame), by the channels that change so; else by the groups that tell the
            // two labels apart.
            if hi < lo + 4 {
                continue;
            }
            let slope = |s: &Sums, t: f64, first: usize, last: usize| {
                let (a, z) = window(times, t, d, first, last);
                s.fit(a, z, t).1
            };
            let changes = |s: &Sums| {
                let (l, r) = (slope(s, times[c] - d, lo, c), slope(s, times[c] + d, c, hi));
                d * (0..3).map(|i| (l[i] - r[i]).powi(2)).sum::<f64>().sqrt() > tol
            };
            let sums = |list: &'a [Channel]| -> Vec<(&'a Channel, Sums)> {
                list.iter()
                    .filter(|ch| ch.active_over(lo, hi))
                    .map(|ch| (ch, Sums::new(times, ch, lo, hi)))
                    .collect()
            };
            let mut used: Vec<Sums> =
                sums(self.points).into_iter().map(|x| x.1).filter(&changes).collect();
            if used.is_empty() {
                let (changing, rest): (Vec<_>, Vec<_>) =
                    sums(channels).into_iter().partition(|(_, s)| changes(s));
                let groups = differing_groups(runs[b - 1].0, runs[b].0);
                used = if changing.is_empty() {
                    rest.into_iter()
                        .filter(|(ch, _)| groups.contains(&ch.group))
                        .map(|x| x.1)
                        .collect()
                } else {
                    changing.into_iter().map(|x| x.1).collect()
                };
            }
            if used.is_empty() {
                continue;
            }
            let (corner, _) = (lo + 2..=hi - 2)
                .map(|j| (j, hinge_cost(times, &used, lo, hi, j)))
                .fold((c, f64::INFINITY), |acc, x| if x.1 < acc.1 { x } else { acc });
            runs[b].1 = (corner + 1).clamp(prev + 1, next - 1);
        }
    }
}

/// Largest change of each group from the segment's first sample to any later one, on line fits
/// over windows of length `d` kept inside the segment `s..=last`. A channel with contact flags
/// is measured within each stretch of contact (a lifted finger's motion is not slip).
fn net_changes(times: &[f64], channels: &[Channel], s: usize, last: usize, d: f64) -> Rates {
    let mut r = Rates::default();
    for ch in channels {
        let stretches: Vec<(usize, usize)> = match &ch.active {
            None => vec![(s, last)],
            Some(a) => {
                let mut out: Vec<(usize, usize)> = Vec::new();
                for k in (s..=last).filter(|&k| a[k]) {
                    match out.last_mut() {
                        Some(run) if run.1 + 1 == k => run.1 = k,
                        _ => out.push((k, k)),
                    }
                }
                out
            }
        };
        let mut largest: Option<f64> = None;
        for &(a, b) in stretches.iter().filter(|(a, b)| b > a) {
            let sums = Sums::new(times, ch, a, b);
            let smooth = |k: usize| {
                let (lo, hi) = window(times, times[k], d, a, b);
                sums.fit(lo, hi, times[k]).0
            };
            let start = smooth(a);
            for k in a..=b {
                let v = smooth(k);
                let change = (0..ch.dims).map(|i| (v[i] - start[i]).powi(2)).sum::<f64>().sqrt();
                largest = Some(largest.map_or(change, |l| l.max(change)));
            }
        }
        if let Some(v) = largest {
            r.add(ch.group, v);
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    fn channel(values: Vec<f64>, dims: usize) -> Channel {
        Channel::new(Group::Floor, dims, values, None)
    }

    #[test]
    fn prefix_sum_fit_matches_a_direct_least_squares_line() {
        // Irregular times far from zero, two components.
        let times: Vec<f64> =
            (0..40).map(|k| 500.0 + 0.01 * k as f64 + 0.003 * (k % 3) as f64).collect();
        let values: Vec<f64> = times
            .iter()
            .flat_map(|&t| [3.0 + 0.7 * (t - 500.0) + 0.01 * (t * 37.0).sin(), -2.0 * t])
            .collect();
        let ch = channel(values.clone(), 2);
        let sums = Sums::new(&times, &ch, 5, 35);
        let (a, b, at) = (9, 27, times[14]);
        let (value, slope) = sums.fit(a, b, at);
        for d in 0..2 {
            // Direct normal equations, centred.
            let n = (b - a + 1) as f64;
            let tm = times[a..=b].iter().sum::<f64>() / n;
            let ym = (a..=b).map(|j| values[2 * j + d]).sum::<f64>() / n;
            let stt: f64 = times[a..=b].iter().map(|t| (t - tm).powi(2)).sum();
            let sty: f64 = (a..=b).map(|j| (times[j] - tm) * (values[2 * j + d] - ym)).sum();
            let s = sty / stt;
            assert!((slope[d] - s).abs() < 1e-6 * s.abs().max(1.0), "{} vs {s}", slope[d]);
            assert!((value[d] - (ym + s * (at - tm))).abs() < 1e-9 * ym.abs().max(1.0));
        }
    }

    #[test]
    fn hinge_cost_is_zero_at_the_true_corner_and_positive_elsewhere() {
        let times: Vec<f64> = (0..60).map(|k| 0.01 * k as f64).collect();
        let values: Vec<f64> =
            times.iter().map(|&t| 1.0 + if t < 0.25 { 0.0 } else { t - 0.25 }).collect();
        let sums = [Sums::new(&times, &channel(values, 1), 0, 59)];
        let costs: Vec<f64> = (2..=57).map(|c| hinge_cost(&times, &sums, 0, 59, c)).collect();
        let best = (2..=57).min_by(|&a, &b| costs[a - 2].total_cmp(&costs[b - 2])).unwrap();
        assert_eq!(best, 25);
        assert!(costs[best - 2] < 1e-12, "{}", costs[best - 2]);
        assert!(costs[best - 1] > 1e-8 && costs[best - 3] > 1e-8);
    }

    #[test]
    fn windows_are_shifted_inward_and_hold_two_samples_at_least() {
        let times: Vec<f64> = (0..11).map(|k| 0.1 * k as f64).collect();
        assert_eq!(window(&times, 0.5, 0.4, 0, 10), (3, 7));
        assert_eq!(window(&times, 0.0, 0.4, 0, 10), (0, 4)); // shifted right
        assert_eq!(window(&times, 1.0, 0.4, 0, 10), (6, 10)); // shifted left
        assert_eq!(window(&times, 0.5, 0.01, 0, 10), (5, 6)); // widened
        assert_eq!(window(&times, 1.0, 0.01, 0, 10), (9, 10));
    }
}
