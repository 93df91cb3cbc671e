//! The pinch trial (SPEC §4, steps b–e): press, wipe, release, settle — with adaptive time
//! steps, the outcome (did a wrinkle form, does it stand) and optional stored frames.
//!
//! Steps: press, wipe and release start at `first_step_s` (their start is an event: the pads
//! begin to press, drag or lift), and so does the settle phase if a pad still touches the
//! cloth; a step whose contact states settle within six active-set passes lets the next
//! grow by half, up to `max_step_s` (0.1 s: the motion is quasi-static) or, in the release while
//! a pad still touches the cloth, `release_lift_per_step_mm` of lift; ten or more passes halve
//! it; a failed step is retried at half the size down to `min_step_s`.

use crate::Error;
use crate::rod::Rod;
use crate::scenario::{Control, Scenario, SimParams};
use crate::world::{ContactState, Floor, Pad, PadPose, StepSettings, World};
use serde::Serialize;
use wipinch_mech::units::{G_STANDARD, Gf, Grams};

/// A phase of the trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    /// Both pads descend onto the cloth and press.
    Press,
    /// Finger i moves toward finger j, which holds.
    Wipe,
    /// Both pads lift straight up.
    Release,
    /// Nothing touches the cloth but the floor.
    Settle,
}

impl Phase {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Press => "press",
            Self::Wipe => "wipe",
            Self::Release => "release",
            Self::Settle => "settle",
        }
    }
}

/// What a trial found. Lengths in the key names' units; "left" is the end of the strip on the
/// side of the moving finger i (node 0), "right" the end beyond the holding finger j.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    /// The peak height before release reached `criteria.min_wrinkle_height_mm`.
    pub formed: bool,
    /// Formed, kept `criteria.min_height_kept` of its height after settling, and neither end
    /// slid more than `criteria.max_end_slip_mm` after release began.
    pub stands: bool,
    /// Highest rise of the strip's centreline above its lying height at the end of the wipe \[mm\].
    pub peak_height_before_mm: f64,
    /// The same at the end of the settle phase \[mm\].
    pub peak_height_after_mm: f64,
    /// Distance the left end slid from the start of the release to the end \[mm\].
    pub slip_left_mm: f64,
    /// Distance the right end slid from the start of the release to the end \[mm\].
    pub slip_right_mm: f64,
    /// Distance the left end moved during the wipe (dragged along by finger i) \[mm\].
    pub wipe_slip_left_mm: f64,
    /// Distance the right end moved during the wipe \[mm\].
    pub wipe_slip_right_mm: f64,
    /// Smallest clearance of any node to the floor or a pad face over the run \[m\]; ≥ −1e-9.
    pub min_gap_m: f64,
    /// Largest axial strain of any segment over the run.
    pub max_strain: f64,
    /// Phase in which the stand criterion was first violated, if it formed but did not stand.
    pub collapse_phase: Option<Phase>,
    /// Time at which the stand criterion was first violated \[s\].
    pub collapse_time_s: Option<f64>,
    /// Simulated time \[s\].
    pub sim_time_s: f64,
    /// Accepted time steps.
    pub steps: usize,
    /// Steps retried with a smaller size.
    pub rejected_steps: usize,
    /// Newton iterations over all accepted steps.
    pub newton_iterations: usize,
}

/// One pad in a stored frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FramePad {
    /// Centre of the flat bottom face `[x, z]` \[m\].
    pub center_m: [f64; 2],
    /// Normal force the pad puts on the cloth \[N\].
    pub normal_force_n: f64,
    /// Tangential force the pad puts on the cloth, along +x \[N\].
    pub tangential_force_n: f64,
    /// Whether any node touches the pad.
    pub in_contact: bool,
}

/// A stored state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Frame {
    /// Time \[s\].
    pub t_s: f64,
    /// Phase.
    pub phase: Phase,
    /// Every node `[x, z]` \[m\] (z of the centreline; the floor is z = 0).
    pub nodes_m: Vec<[f64; 2]>,
    /// Pad 0 = finger i (moving), pad 1 = finger j (holding).
    pub pads: Vec<FramePad>,
    /// Contact state per node.
    pub contacts: Vec<ContactState>,
}

/// A finished trial.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The outcome.
    pub outcome: Outcome,
    /// Frames are stored at every multiple of this \[s\] (plus the final state). Node positions
    /// and pad poses are those at the frame's time (backward Euler moves every node at constant
    /// velocity within a step, so they are interpolated linearly); contact states and pad
    /// forces are those of the step that contains it.
    pub frame_interval_s: Option<f64>,
    /// Stored frames (first and last state included), empty without a frame interval.
    pub frames: Vec<Frame>,
}

/// Runs a trial and returns only its outcome (no frames: for sweeps).
pub fn run_outcome(scenario: &Scenario, params: &SimParams) -> Result<Outcome, Error> {
    let params = SimParams { frame_interval_s: None, ..params.clone() };
    Ok(run(scenario, &params)?.outcome)
}

/// The trial set up in SI units.
struct Setup {
    world: World,
    half_t: f64,
    phases: [(Phase, f64); 4],
    descent_s: f64,
    approach_m: f64,
    x_i0: f64,
    x_j: f64,
    wipe_speed: f64,
    travel_m: f64,
    lift_speed: f64,
    lift_m: f64,
    press_n: [Option<f64>; 2],
}

impl Setup {
    fn new(sc: &Scenario, params: &SimParams) -> Result<Self, Error> {
        sc.validate()?;
        params.validate()?;
        let spec = sc.specimen()?;
        let f = &spec.fabric;
        let w = f.width.m();
        let ei = f.bending_rigidity.times_width(f.width).newton_m2();
        let mass_per_len = f.areal_weight.kg_per_m2() * w;
        let len = sc.strip.length_cm / 100.0;
        let segments =
            (sc.strip.length_cm * 10.0 / sc.strip.segment_length_mm).round().max(2.0) as usize;
        let rod = Rod::uniform(segments, len, mass_per_len, ei, params.axial_stiffness_n);
        let t = sc.strip.thickness_mm / 1000.0;
        let half_t = 0.5 * t;
        let big_l = sc.fingers.pinch_length_cm / 100.0;
        let pad = sc.fingers.pad_length_mm / 1000.0;
        let (x_i0, x_j) = (-0.5 * big_l, 0.5 * big_l);
        // Strip with a cosine ripple between the pads' inner edges, by arc length.
        let x_start = sc.strip.offset_cm / 100.0 - 0.5 * len;
        let (bump_a, bump_w) = (x_i0 + 0.5 * pad - x_start, big_l - pad);
        let b = sc.strip.seed_bump_mm / 1000.0;
        let ds = len / segments as f64;
        let z_of = |s: f64| {
            let u = (s - bump_a) / bump_w;
            if (0.0..=1.0).contains(&u) {
                half_t + 0.5 * b * (1.0 - (2.0 * std::f64::consts::PI * u).cos())
            } else {
                half_t
            }
        };
        let mut q = Vec::with_capacity(2 * (segments + 1));
        let (mut x, mut z_prev) = (x_start, half_t);
        for k in 0..=segments {
            let z = z_of(k as f64 * ds);
            if k > 0 {
                x += (ds * ds - (z - z_prev).powi(2)).sqrt();
            }
            q.extend([x, z]);
            z_prev = z;
        }
        let mut world = World::new(rod, q, t, G_STANDARD);
        let mu2 = spec.mu2_floor.0;
        let mu1 = spec.mu1_pad.0;
        world.floor =
            Some(Floor { mu_static: mu2, mu_kinetic: sc.friction.mu2_kinetic.unwrap_or(mu2) });
        let approach_m = sc.motion.approach_height_mm / 1000.0;
        let weight = Grams(sc.fingers.mass_g).weight();
        let press_n = match sc.fingers.control {
            Control::Force => [
                Some((weight + Gf(sc.fingers.press_force_gf)).newtons()),
                Some((weight + Gf(sc.fingers.hold_force_gf)).newtons()),
            ],
            Control::Position => [None, None],
        };
        for x in [x_i0, x_j] {
            world.pads.push(Pad {
                length_m: pad,
                mu_static: mu1,
                mu_kinetic: sc.friction.mu1_kinetic.unwrap_or(mu1),
                pose: PadPose { center_x_m: x, bottom_z_m: t + approach_m, press_force_n: None },
            });
        }
        let mo = &sc.motion;
        let descent_s = mo.approach_height_mm / 10.0 / mo.press_speed_cm_s;
        let travel_m = sc.fingers.travel_cm / 100.0;
        let wipe_speed = mo.wipe_speed_cm_s / 100.0;
        let lift_speed = mo.release_speed_cm_s / 100.0;
        let lift_m = mo.lift_height_cm / 100.0;
        Ok(Self {
            world,
            half_t,
            phases: [
                (Phase::Press, descent_s + mo.press_hold_s),
                (Phase::Wipe, travel_m / wipe_speed),
                (Phase::Release, lift_m / lift_speed),
                (Phase::Settle, mo.settle_s),
            ],
            descent_s,
            approach_m,
            x_i0,
            x_j,
            wipe_speed,
            travel_m,
            lift_speed,
            lift_m,
            press_n,
        })
    }

    /// Pad poses at time `t` (absolute).
    fn poses(&self, t: f64) -> [PadPose; 2] {
        let thick = 2.0 * self.half_t;
        let t_wipe = self.phases[0].1;
        let t_release = t_wipe + self.phases[1].1;
        let mut out = [0, 1].map(|p| {
            let (bottom, press) = if t < self.descent_s {
                (thick + self.approach_m * (1.0 - t / self.descent_s), None)
            } else if t <= t_release + 1e-12 {
                (thick, self.press_n[p])
            } else {
                (thick + (self.lift_speed * (t - t_release)).min(self.lift_m), None)
            };
            PadPose { center_x_m: self.x_j, bottom_z_m: bottom, press_force_n: press }
        });
        let moved = (self.wipe_speed * (t - t_wipe).max(0.0)).min(self.travel_m);
        out[0].center_x_m = self.x_i0 + moved;
        out
    }
}

fn peak_height(w: &World, half_t: f64) -> f64 {
    (0..w.rod.nodes()).map(|k| w.q[2 * k + 1] - half_t).fold(f64::NEG_INFINITY, f64::max)
}

fn max_strain(w: &World) -> f64 {
    w.rod
        .rest_lengths_m()
        .iter()
        .enumerate()
        .map(|(s, &l0)| {
            let d = crate::rod::seg(&w.q, s);
            ((d[0] * d[0] + d[1] * d[1]).sqrt() / l0 - 1.0).abs()
        })
        .fold(0.0, f64::max)
}

/// The state at time `t_s` within the last step, which started from the positions `q_start`
/// at `t_start`; `pads` are the pad poses at `t_s`.
fn frame(
    w: &World,
    q_start: &[f64],
    t_start: f64,
    t_s: f64,
    pads: &[PadPose],
    phase: Phase,
) -> Frame {
    let span = w.t_s - t_start;
    let u = if span > 0.0 { ((t_s - t_start) / span).clamp(0.0, 1.0) } else { 1.0 };
    Frame {
        t_s,
        phase,
        nodes_m: w
            .q
            .chunks(2)
            .zip(q_start.chunks(2))
            .map(|(p, p0)| [p0[0] + u * (p[0] - p0[0]), p0[1] + u * (p[1] - p0[1])])
            .collect(),
        pads: pads
            .iter()
            .enumerate()
            .map(|(p, pose)| {
                let f = w.pad_forces().get(p).copied().unwrap_or_default();
                FramePad {
                    center_m: [pose.center_x_m, pose.bottom_z_m],
                    normal_force_n: f.normal_n,
                    tangential_force_n: f.tangential_n,
                    in_contact: f.in_contact,
                }
            })
            .collect(),
        contacts: w.contact_states(),
    }
}

/// Runs the trial, storing frames every `params.frame_interval_s`.
pub fn run(scenario: &Scenario, params: &SimParams) -> Result<Run, Error> {
    let mut s = Setup::new(scenario, params)?;
    let settings = StepSettings {
        max_newton_iterations: params.max_newton_iterations,
        force_tol_n: params.force_tol_n,
        max_passes: params.max_passes,
    };
    let cr = &scenario.criteria;
    let last = s.world.rod.nodes() - 1;
    let mut frames = Vec::new();
    // Frame k is the state at k × frame interval.
    let mut next_frame = 0usize;
    if params.frame_interval_s.is_some() {
        frames.push(frame(&s.world, &s.world.q, 0.0, 0.0, &s.poses(0.0), Phase::Press));
        next_frame = 1;
    }
    let mut h = params.first_step_s;
    let (mut steps, mut rejected, mut newton) = (0, 0, 0);
    let mut min_gap = s.world.min_gap_m();
    let mut strain = max_strain(&s.world);
    let (mut before, mut ends_wipe, mut ends_release) = (0.0, [0.0; 2], [0.0; 2]);
    let mut collapse: Option<(Phase, f64)> = None;
    let mut phase_end = 0.0;
    let ends = |w: &World| [w.q[0], w.q[2 * last]];
    let touching = |w: &World| w.pad_forces().iter().any(|f| f.in_contact);
    // The release decides whether the wrinkle stands: while a pad still touches the cloth its
    // steps are limited by the lift.
    let release_step = params.max_step_s.min(params.release_lift_per_step_mm / 1e3 / s.lift_speed);
    for (phase, duration) in s.phases {
        phase_end += duration;
        // Press, wipe and release start with an event (the pads start to press, drag or lift):
        // small steps. The settle phase starts with one only if a pad still touches the cloth.
        if phase != Phase::Settle || touching(&s.world) {
            h = h.min(params.first_step_s);
        }
        match phase {
            Phase::Wipe => ends_wipe = ends(&s.world),
            Phase::Release => {
                before = peak_height(&s.world, s.half_t);
                ends_release = ends(&s.world);
            }
            _ => {}
        }
        while s.world.t_s < phase_end - 1e-12 {
            let t_start = s.world.t_s;
            let q_start =
                if params.frame_interval_s.is_some() { s.world.q.clone() } else { Vec::new() };
            let remaining = phase_end - s.world.t_s;
            let mut h_try = if remaining <= h * 1.000_001 {
                remaining
            } else if remaining < 2.0 * h {
                0.5 * remaining
            } else {
                h
            };
            let stats = loop {
                let next = s.poses(s.world.t_s + h_try);
                match s.world.step(h_try, &next, &settings) {
                    Ok(stats) => break stats,
                    Err(e) => {
                        rejected += 1;
                        if h_try <= params.min_step_s * 1.000_001 {
                            return Err(Error::StepFailed {
                                time_s: s.world.t_s,
                                phase: phase.name(),
                                step_s: h_try,
                                reason: e.to_string(),
                            });
                        }
                        h_try = (0.5 * h_try).max(params.min_step_s);
                        h = h_try;
                    }
                }
            };
            steps += 1;
            newton += stats.newton_iterations;
            // Large steps while the contact states settle in one or two passes, smaller ones
            // while they keep changing (slip onset, lift-off).
            h = if stats.passes <= 6 {
                let max_step = if phase == Phase::Release && touching(&s.world) {
                    release_step
                } else {
                    params.max_step_s
                };
                (h_try.max(h) * 1.5).min(max_step)
            } else if stats.passes >= 10 {
                (0.5 * h_try).max(params.min_step_s)
            } else {
                h_try.max(h)
            };
            if let Some(dt) = params.frame_interval_s {
                while next_frame as f64 * dt <= s.world.t_s + 1e-12 {
                    let t = next_frame as f64 * dt;
                    frames.push(frame(&s.world, &q_start, t_start, t, &s.poses(t), phase));
                    next_frame += 1;
                }
            }
            min_gap = min_gap.min(s.world.min_gap_m());
            strain = strain.max(max_strain(&s.world));
            if matches!(phase, Phase::Release | Phase::Settle) && collapse.is_none() {
                let e = ends(&s.world);
                let slip = (e[0] - ends_release[0]).abs().max((e[1] - ends_release[1]).abs());
                let low = peak_height(&s.world, s.half_t) < cr.min_height_kept * before;
                if slip * 1e3 > cr.max_end_slip_mm || low {
                    collapse = Some((phase, s.world.t_s));
                }
            }
            if !s.world.q.iter().all(|v| v.is_finite()) {
                return Err(Error::StepFailed {
                    time_s: s.world.t_s,
                    phase: phase.name(),
                    step_s: h_try,
                    reason: "non-finite node position".into(),
                });
            }
        }
    }
    if frames.last().is_some_and(|f| f.t_s < s.world.t_s - 1e-12) {
        let t = s.world.t_s;
        frames.push(frame(&s.world, &s.world.q, t, t, &s.poses(t), Phase::Settle));
    }
    let end = ends(&s.world);
    let after = peak_height(&s.world, s.half_t);
    let slip_left = (end[0] - ends_release[0]).abs() * 1e3;
    let slip_right = (end[1] - ends_release[1]).abs() * 1e3;
    let formed = before * 1e3 >= cr.min_wrinkle_height_mm;
    let stands = formed
        && after >= cr.min_height_kept * before
        && slip_left <= cr.max_end_slip_mm
        && slip_right <= cr.max_end_slip_mm;
    let collapse = collapse.filter(|_| formed && !stands);
    Ok(Run {
        outcome: Outcome {
            formed,
            stands,
            peak_height_before_mm: before * 1e3,
            peak_height_after_mm: after * 1e3,
            slip_left_mm: slip_left,
            slip_right_mm: slip_right,
            wipe_slip_left_mm: (ends_release[0] - ends_wipe[0]).abs() * 1e3,
            wipe_slip_right_mm: (ends_release[1] - ends_wipe[1]).abs() * 1e3,
            min_gap_m: min_gap,
            max_strain: strain,
            collapse_phase: collapse.map(|c| c.0),
            collapse_time_s: collapse.map(|c| c.1),
            sim_time_s: s.world.t_s,
            steps,
            rejected_steps: rejected,
            newton_iterations: newton,
        },
        frame_interval_s: params.frame_interval_s,
        frames,
    })
}
