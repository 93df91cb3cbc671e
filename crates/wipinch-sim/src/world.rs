//! The simulated world — a strip, a rigid flat floor, rigid flat pads, clamps and loads — and
//! its time step: a backward-Euler minimisation (`solver`) inside an active-set loop
//! over the contact state of every node.
//!
//! Contact is hard: the floor bounds `z ≥ t/2`, a pad bounds `z ≤ z_pad − t/2` for the nodes
//! under it. Friction is exact Coulomb friction: a node in stick has its `x` fixed at its
//! start-of-step value plus the motion of the surface it sticks to (so it cannot creep), and
//! stays in stick while the force that holds it is inside the friction cone `|r_t| ≤ μ_s λ_n`;
//! a slipping node feels the constant force `−μ_k λ_n sign(slip)`. After each solve the states
//! are checked (stick force outside the cone → slip; slip reversed → stick; floor or pad
//! pulling → separate; bound reached → contact) and the step is solved again until nothing
//! changes. Two devices keep the number of passes small: when a stuck node breaks loose, the
//! stuck nodes beyond it are released as far as their cumulative friction cannot absorb its
//! excess force (a nearly inextensible strip passes the load on), and when the first pass finds
//! more than a couple of changes, one pass with Huber-rounded friction (corner 1e-8 m) predicts
//! the stick/slip set of the whole strip at once. Both only propose states; the exact pass that
//! follows checks them.
//!
//! Normal forces are measured in the first exact pass of a step and frozen for the passes that
//! follow (a node that lands within the step takes its normal force from the pass that found
//! it). With fixed normal forces the step's friction problem is a fixed convex one, so the
//! stick/slip set cannot keep flipping because the normal forces moved with it — the chatter
//! that made the release phase, where the wrinkle's feet carry the arch's thrust by micro-slip,
//! take many passes per step. Stick stays exact (a stuck node does not move); the friction
//! cone of a later pass is checked against the normal forces of the first one. The first
//! pass's slip forces use the previous step's normal forces, so a step that changes no contact
//! state slides with slip forces lagged by one step.
//!
//! A step whose solution turns the strip by more than 2 rad at one node (folding it back
//! onto itself, which needs self-contact the model does not have) fails like one that does not
//! converge, and the trial retries it smaller.
//!
//! A pad in force control presses the nodes under it flat onto the floor with a given total
//! normal force, shared in proportion to their Voronoi lengths (uniform pressure under a rigid
//! flat pad on a rigid floor). A node under a pad that is also on the floor therefore has two
//! friction interfaces; when it sticks to one of them it slides on the other unless both move
//! together, in which case their capacities add.

use crate::rod::Rod;
use crate::solver::{NewtonFailure, NewtonSettings, Problem, ZBound};
use serde::Serialize;

/// A first pass that changes more contact states than this is followed by a smoothed pass that
/// predicts the whole stick/slip set; one or two changes are settled faster by another exact
/// pass (measured on the default trial: 10 % fewer instructions at 2 mm and 9 % at 1 mm than
/// never smoothing).
const SMOOTH_AFTER_CHANGES: usize = 2;

/// A turning angle beyond this \[rad\] (about 115°) at one node folds the strip back onto
/// itself, which the model (no self-contact) cannot represent: such a step fails, and is retried
/// smaller. The strips simulated here turn by at most a few tenths of a radian per node.
const FOLD_RAD: f64 = 2.0;

/// A rigid flat floor at `z = 0` with Coulomb friction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Floor {
    /// Static friction coefficient with the strip.
    pub mu_static: f64,
    /// Kinetic friction coefficient with the strip.
    pub mu_kinetic: f64,
}

/// Where a pad is and how it is driven vertically.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PadPose {
    /// Horizontal position of the centre of the flat bottom face \[m\].
    pub center_x_m: f64,
    /// Height of the bottom face above the floor \[m\] (ignored while pressing).
    pub bottom_z_m: f64,
    /// `Some(N)`: force control — the pad rests on the cloth and presses the nodes under it onto
    /// the floor with total normal force `N` \[N\]. `None`: position control at `bottom_z_m`.
    pub press_force_n: Option<f64>,
}

/// A rigid pad with a flat bottom face, driven kinematically.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pad {
    /// Length of the flat face along x \[m\].
    pub length_m: f64,
    /// Static friction coefficient pad–strip.
    pub mu_static: f64,
    /// Kinetic friction coefficient pad–strip.
    pub mu_kinetic: f64,
    /// Current pose.
    pub pose: PadPose,
}

/// The contact state of one node, as written to run files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactState {
    /// Touches nothing.
    Free,
    /// On the floor, not sliding on it.
    FloorStick,
    /// On the floor, sliding.
    FloorSlip,
    /// Under a pad and moving with it.
    PadStick,
    /// Under a pad and sliding relative to it.
    PadSlip,
}

/// Force the strip receives from one pad over the last step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PadForce {
    /// Total normal (pressing) force on the strip \[N\], ≥ 0.
    pub normal_n: f64,
    /// Total tangential force on the strip along +x \[N\]. Where a node sticks to both the pad
    /// and the floor the split between them is statically indeterminate; it is taken in
    /// proportion to their friction capacities.
    pub tangential_n: f64,
    /// Whether any node touches the pad.
    pub in_contact: bool,
}

/// What one accepted step cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StepStats {
    /// Newton iterations over all passes.
    pub newton_iterations: usize,
    /// Active-set passes (1 when no contact state changed).
    pub passes: usize,
    /// Contact state changes found (stick/slip/separation/landing).
    pub state_changes: usize,
}

/// Why a step failed (the caller retries with a smaller step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepError {
    /// Newton's method did not bring the residual force below tolerance.
    NotConverged {
        /// Remaining residual force \[N\].
        residual_n: f64,
    },
    /// The contact states kept changing.
    ActiveSetCycling {
        /// Passes tried.
        passes: usize,
    },
    /// A non-finite number appeared.
    NonFinite,
    /// The solution folds the strip back onto itself at a node (self-contact is not
    /// modelled, so such a state is not a valid answer).
    Folded {
        /// The node.
        node: usize,
        /// Its turning angle \[rad\].
        angle_rad: f64,
    },
}

impl std::fmt::Display for StepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NotConverged { residual_n } => {
                write!(f, "Newton did not converge (residual force {residual_n:.3e} N)")
            }
            Self::ActiveSetCycling { passes } => {
                write!(f, "contact states still changing after {passes} passes")
            }
            Self::NonFinite => write!(f, "a non-finite value appeared"),
            Self::Folded { node, angle_rad } => write!(
                f,
                "the strip folds onto itself at node {node} (turning angle {:.0}°; self-contact \
                 is not modelled)",
                angle_rad.to_degrees()
            ),
        }
    }
}

/// Solver tunables used by [`World::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSettings {
    /// Newton iteration limit per pass.
    pub max_newton_iterations: usize,
    /// Convergence tolerance on the residual force of every free degree of freedom \[N\].
    pub force_tol_n: f64,
    /// Active-set pass limit per step.
    pub max_passes: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Surface {
    Floor,
    Pad,
}

#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct NodeContact {
    floor: bool,
    pad: Option<usize>,
    floor_n: f64,
    pad_n: f64,
    stuck: Option<Surface>,
    floor_dir: f64,
    pad_dir: f64,
}

/// A strip with its surroundings and its state.
#[derive(Debug, Clone)]
pub struct World {
    /// The strip's material and rest geometry.
    pub rod: Rod,
    /// Node positions `[x0, z0, x1, z1, …]` \[m\]; `z` is the height of the strip's centreline.
    pub q: Vec<f64>,
    /// Node velocities [m/s].
    pub v: Vec<f64>,
    /// Simulated time \[s\].
    pub t_s: f64,
    /// Strip thickness \[m\]: the centreline keeps `t/2` from the floor and from pad faces.
    pub thickness_m: f64,
    /// Gravitational acceleration [m/s²], acting along −z.
    pub gravity_m_s2: f64,
    /// The floor, if any.
    pub floor: Option<Floor>,
    /// The pads.
    pub pads: Vec<Pad>,
    /// Prescribed degrees of freedom `(index into q, value \[m\])` (clamps).
    pub clamps: Vec<(usize, f64)>,
    /// Constant applied force per degree of freedom \[N\].
    pub loads_n: Vec<f64>,
    contacts: Vec<NodeContact>,
    pad_forces: Vec<PadForce>,
    /// Node accelerations over the last step [m/s²] (for the next step's initial guess).
    accel: Vec<f64>,
    problem: Problem,
}

fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl World {
    /// A world with the strip at `q`, at rest, with no floor, pads, clamps or loads.
    pub fn new(rod: Rod, q: Vec<f64>, thickness_m: f64, gravity_m_s2: f64) -> Self {
        let n = rod.nodes();
        assert_eq!(q.len(), 2 * n, "q must hold x and z of every node");
        Self {
            rod,
            v: vec![0.0; 2 * n],
            q,
            t_s: 0.0,
            thickness_m,
            gravity_m_s2,
            floor: None,
            pads: Vec::new(),
            clamps: Vec::new(),
            loads_n: vec![0.0; 2 * n],
            contacts: vec![NodeContact::default(); n],
            pad_forces: Vec::new(),
            accel: vec![0.0; 2 * n],
            problem: Problem::new(n),
        }
    }

    /// Contact state of every node after the last step.
    pub fn contact_states(&self) -> Vec<ContactState> {
        self.contacts
            .iter()
            .map(|c| match (c.pad.is_some(), c.floor, c.stuck) {
                (true, _, Some(Surface::Pad)) => ContactState::PadStick,
                (true, true, Some(Surface::Floor)) => ContactState::FloorStick,
                (true, _, _) => ContactState::PadSlip,
                (false, true, Some(_)) => ContactState::FloorStick,
                (false, true, None) => ContactState::FloorSlip,
                (false, false, _) => ContactState::Free,
            })
            .collect()
    }

    /// Normal force of the floor on every node after the last step \[N\].
    pub fn floor_normal_forces_n(&self) -> Vec<f64> {
        self.contacts.iter().map(|c| if c.floor { c.floor_n } else { 0.0 }).collect()
    }

    /// Force on the strip from each pad over the last step.
    pub fn pad_forces(&self) -> &[PadForce] {
        &self.pad_forces
    }

    /// Nodes below the face of pad `p` and within its length, for pose `pose`.
    fn under_pad(&self, p: usize, pose: &PadPose, q: &[f64]) -> Vec<usize> {
        let pad = &self.pads[p];
        let face = if pose.press_force_n.is_some() { self.thickness_m } else { pose.bottom_z_m };
        (0..self.rod.nodes())
            .filter(|&k| {
                (q[2 * k] - pose.center_x_m).abs() <= 0.5 * pad.length_m + 1e-12
                    && q[2 * k + 1] <= face - 0.5 * self.thickness_m + 1e-9
            })
            .collect()
    }

    /// The smallest clearance between a node and the floor or a pad face \[m\] (negative means
    /// penetration).
    pub fn min_gap_m(&self) -> f64 {
        let half = 0.5 * self.thickness_m;
        let mut gap = f64::INFINITY;
        if self.floor.is_some() {
            for k in 0..self.rod.nodes() {
                gap = gap.min(self.q[2 * k + 1] - half);
            }
        }
        for (p, pad) in self.pads.iter().enumerate() {
            let face = if pad.pose.press_force_n.is_some() {
                self.thickness_m
            } else {
                pad.pose.bottom_z_m
            };
            // Nodes within the face's span that are below the face's top surface count as under it.
            for k in 0..self.rod.nodes() {
                if (self.q[2 * k] - pad.pose.center_x_m).abs() <= 0.5 * pad.length_m
                    && self.q[2 * k + 1] <= face
                    && self.contacts[k].pad == Some(p)
                {
                    gap = gap.min(face - half - self.q[2 * k + 1]);
                }
            }
        }
        gap
    }

    /// Static equilibrium (no inertia, frictionless contact) from the current state.
    pub fn solve_static(&mut self, settings: &StepSettings) -> Result<StepStats, StepError> {
        let poses: Vec<PadPose> = self.pads.iter().map(|p| p.pose).collect();
        self.advance(None, &poses, settings)
    }

    /// One backward-Euler step of length `h_s`, with the pads moving to `next` by its end.
    pub fn step(
        &mut self,
        h_s: f64,
        next: &[PadPose],
        settings: &StepSettings,
    ) -> Result<StepStats, StepError> {
        self.advance(Some(h_s), next, settings)
    }

    fn advance(
        &mut self,
        h_s: Option<f64>,
        next: &[PadPose],
        settings: &StepSettings,
    ) -> Result<StepStats, StepError> {
        assert_eq!(next.len(), self.pads.len(), "one pose per pad");
        let nn = self.rod.nodes();
        let half = 0.5 * self.thickness_m;
        let friction = h_s.is_some();
        let q0 = self.q.clone();
        let mut contacts = self.contacts.clone();
        let shifts: Vec<f64> =
            self.pads.iter().zip(next).map(|(p, n)| n.center_x_m - p.pose.center_x_m).collect();
        let shift_of = |c: &NodeContact, s: Surface| match s {
            Surface::Floor => 0.0,
            Surface::Pad => c.pad.map_or(0.0, |p| shifts[p]),
        };

        // Which nodes are under which pad (start-of-step positions), and the pressing shares.
        let mut under: Vec<Option<usize>> = vec![None; nn];
        let mut press = vec![0.0; nn];
        for p in 0..self.pads.len() {
            let members = self.under_pad(p, &self.pads[p].pose, &q0);
            if let Some(force) = next[p].press_force_n {
                let total: f64 = members.iter().map(|&k| self.rod.voronoi_length_m(k)).sum();
                for &k in &members {
                    press[k] = force * self.rod.voronoi_length_m(k) / total;
                }
            }
            for k in members {
                under[k] = Some(p);
            }
        }
        let pb = &mut self.problem;
        for k in 0..nn {
            pb.lower_m[k] = if self.floor.is_some() { half } else { f64::NEG_INFINITY };
            pb.upper_m[k] = match under[k] {
                Some(p) if next[p].press_force_n.is_some() => half,
                Some(p) => next[p].bottom_z_m - half,
                None => f64::INFINITY,
            };
        }

        // Contact flags at the start of the step.
        let pred: Vec<f64> = match h_s {
            Some(h) => (0..2 * nn).map(|i| h * self.v[i]).collect(),
            None => vec![0.0; 2 * nn],
        };
        for k in 0..nn {
            let c = &mut contacts[k];
            let old = *c;
            if c.pad.is_some() && c.pad != under[k] {
                c.pad = None;
            }
            if let Some(p) = under[k] {
                if next[p].press_force_n.is_some() {
                    c.pad = Some(p);
                    c.floor = true;
                    c.pad_n = press[k];
                } else if c.pad != Some(p) {
                    if q0[2 * k + 1] >= pb.upper_m[k] - 1e-12 {
                        c.pad = Some(p);
                    }
                } else if next[p].bottom_z_m > self.pads[p].pose.bottom_z_m
                    && (self.pads[p].pose.press_force_n.is_some()
                        || c.pad_n <= 10.0 * settings.force_tol_n)
                {
                    // The face rises and nothing pushed against it: the node is free to stay
                    // behind (no adhesion). A node that pushed up on it stays in contact until
                    // its reaction says otherwise.
                    c.pad = None;
                }
            }
            if self.floor.is_none() {
                c.floor = false;
            } else if q0[2 * k + 1] <= half + 1e-12 {
                c.floor = true;
            }
            if c.pad.is_some() && c.floor && pb.upper_m[k] > pb.lower_m[k] + 1e-12 {
                // Cannot touch both a raised pad face and the floor.
                c.pad = None;
            }
            if old.pad.is_some() && c.pad.is_none() {
                // The pad's push no longer reaches the floor through this node.
                c.floor_n = (c.floor_n - old.pad_n).max(0.0);
                c.pad_n = 0.0;
            }
            if !friction {
                c.stuck = None;
                continue;
            }
            // Tangential state for new interfaces (and for all, if the one stuck to is gone).
            let lost = c.stuck == Some(Surface::Pad) && c.pad.is_none()
                || c.stuck == Some(Surface::Floor) && !c.floor;
            if lost {
                c.stuck = None;
            }
            if c.stuck.is_none() {
                for (s, present, was) in [
                    (Surface::Floor, c.floor, old.floor),
                    (Surface::Pad, c.pad.is_some(), old.pad.is_some() && old.pad == c.pad),
                ] {
                    if present && (!was || lost) {
                        let rel = pred[2 * k] - shift_of(c, s);
                        if rel.abs() <= 1e-15 {
                            c.stuck = Some(s);
                            break;
                        }
                        match s {
                            Surface::Floor => c.floor_dir = sign(rel),
                            Surface::Pad => c.pad_dir = sign(rel),
                        }
                    }
                }
            }
        }

        // Inertia target and initial guess.
        let mut q = q0.clone();
        match h_s {
            Some(h) => {
                let target: Vec<f64> = (0..2 * nn).map(|i| q0[i] + pred[i]).collect();
                // Initial guess: the trajectory extrapolated to second order.
                for i in 0..2 * nn {
                    q[i] = target[i] + 0.5 * h * h * self.accel[i];
                }
                self.problem.inertia = Some((1.0 / (h * h), target));
            }
            None => self.problem.inertia = None,
        }
        self.problem.gravity_m_s2 = self.gravity_m_s2;
        let newton = NewtonSettings {
            max_iterations: settings.max_newton_iterations,
            force_tol_n: settings.force_tol_n,
        };
        let tol = settings.force_tol_n;
        // A smoothed pass only predicts the stick/slip set: a looser tolerance does.
        let smooth_newton = NewtonSettings { force_tol_n: 100.0 * tol, ..newton };
        let mut stats = StepStats::default();
        let mut released = vec![false; nn];
        let mut unstuck: Vec<(usize, f64, f64)> = Vec::new();
        let mut smooth = false;
        // Normal forces are frozen after the first exact pass (module docs).
        let mut frozen = false;
        loop {
            if stats.passes == settings.max_passes {
                return Err(StepError::ActiveSetCycling { passes: stats.passes });
            }
            stats.passes += 1;
            let pb = &mut self.problem;
            pb.fixed.fill(false);
            pb.ext_n.copy_from_slice(&self.loads_n);
            for &(d, val) in &self.clamps {
                pb.fixed[d] = true;
                q[d] = val;
            }
            for k in 0..nn {
                let c = &contacts[k];
                pb.active[k] = if c.floor {
                    ZBound::Lower
                } else if c.pad.is_some() {
                    ZBound::Upper
                } else {
                    ZBound::Free
                };
                pb.ext_n[2 * k + 1] -= press[k];
                if let Some(s) = c.stuck {
                    pb.fixed[2 * k] = true;
                    q[2 * k] = q0[2 * k] + shift_of(c, s);
                }
                pb.smoothed[k].clear();
                if smooth {
                    // Smoothed pass: every interface as a rounded Coulomb term, x free.
                    pb.fixed[2 * k] = false;
                    if c.floor {
                        let mu = self.floor.map_or(0.0, |f| f.mu_static);
                        pb.smoothed[k].push((q0[2 * k], mu * c.floor_n.max(0.0)));
                    }
                    if let Some(p) = c.pad {
                        pb.smoothed[k].push((
                            q0[2 * k] + shifts[p],
                            self.pads[p].mu_static * c.pad_n.max(0.0),
                        ));
                    }
                } else if friction {
                    let xs = c.stuck.map(|s| shift_of(c, s));
                    for (s, present, n, dir, mu) in [
                        (
                            Surface::Floor,
                            c.floor,
                            c.floor_n,
                            c.floor_dir,
                            self.floor.map(|f| f.mu_kinetic),
                        ),
                        (
                            Surface::Pad,
                            c.pad.is_some(),
                            c.pad_n,
                            c.pad_dir,
                            c.pad.map(|p| self.pads[p].mu_kinetic),
                        ),
                    ] {
                        if !present {
                            continue;
                        }
                        let d = match xs {
                            Some(xs) => sign(xs - shift_of(c, s)),
                            None => dir,
                        };
                        pb.ext_n[2 * k] -= mu.unwrap_or(0.0) * n.max(0.0) * d;
                    }
                }
                let z = &mut q[2 * k + 1];
                *z = match pb.active[k] {
                    ZBound::Lower => pb.lower_m[k],
                    ZBound::Upper => pb.upper_m[k],
                    ZBound::Free => z.max(pb.lower_m[k]).min(pb.upper_m[k]),
                };
            }
            stats.newton_iterations += pb
                .minimize(&self.rod, &mut q, if smooth { smooth_newton } else { newton })
                .map_err(|e| match e {
                    NewtonFailure::NotConverged { residual_n } => {
                        StepError::NotConverged { residual_n }
                    }
                    NewtonFailure::NonFinite => StepError::NonFinite,
                })?;
            let active = pb.active.clone();
            let g = pb.solution_gradient().to_vec();
            if smooth {
                // Take the stick/slip states from the smoothed solution, then solve exactly.
                smooth = false;
                let eps = pb.smoothing_m;
                for k in 0..nn {
                    let c = &mut contacts[k];
                    let dx = q[2 * k] - q0[2 * k];
                    let u_floor = if c.floor { dx } else { f64::INFINITY };
                    let u_pad = c.pad.map_or(f64::INFINITY, |p| dx - shifts[p]);
                    c.stuck = if u_floor.abs() <= eps && u_floor.abs() <= u_pad.abs() {
                        Some(Surface::Floor)
                    } else if u_pad.abs() <= eps {
                        Some(Surface::Pad)
                    } else {
                        None
                    };
                    if c.floor {
                        c.floor_dir = sign(u_floor);
                    }
                    if c.pad.is_some() {
                        c.pad_dir = sign(u_pad);
                    }
                }
                continue;
            }
            let mut changes = 0;
            for k in 0..nn {
                let c = &mut contacts[k];
                // Contacts found by the line search.
                let mut landed = None;
                if active[k] == ZBound::Lower && !c.floor {
                    if pb.upper_m[k] <= pb.lower_m[k] + 1e-12 {
                        c.pad = under[k];
                    }
                    c.floor = true;
                    landed = Some(Surface::Floor);
                } else if active[k] == ZBound::Upper && c.pad.is_none() {
                    c.pad = under[k];
                    landed = Some(Surface::Pad);
                }
                let rz = g[2 * k + 1];
                let (floor_n0, pad_n0) = (c.floor_n, c.pad_n);
                if press[k] > 0.0 {
                    c.floor_n = rz;
                    c.pad_n = press[k];
                } else if c.floor && c.pad.is_some() {
                    (c.floor_n, c.pad_n) = if rz >= 0.0 { (rz, 0.0) } else { (0.0, -rz) };
                } else if c.floor {
                    c.floor_n = rz;
                    if rz < -10.0 * tol && !released[k] && landed.is_none() {
                        c.floor = false;
                        released[k] = true;
                        changes += 1;
                    }
                } else if c.pad.is_some() {
                    c.pad_n = -rz;
                    if -rz < -10.0 * tol && !released[k] && landed.is_none() {
                        c.pad = None;
                        released[k] = true;
                        changes += 1;
                    }
                }
                if !c.floor && c.stuck == Some(Surface::Floor)
                    || c.pad.is_none() && c.stuck == Some(Surface::Pad)
                {
                    c.stuck = None;
                }
                if !friction {
                    continue;
                }
                if frozen && landed.is_none() {
                    // Frozen normal forces: friction is then a fixed convex problem.
                    (c.floor_n, c.pad_n) = (floor_n0, pad_n0);
                }
                let dx = q[2 * k] - q0[2 * k];
                if let Some(s) = landed {
                    changes += 1;
                    if c.stuck.is_none() {
                        let d = sign(dx - shift_of(c, s));
                        match s {
                            Surface::Floor => c.floor_dir = d,
                            Surface::Pad => c.pad_dir = d,
                        }
                    }
                    continue;
                }
                match c.stuck {
                    Some(_) => {
                        let (cap, with_floor, with_pad) =
                            stick_capacity(self.floor, &self.pads, c, &shifts);
                        let rx = g[2 * k];
                        if rx.abs() > cap * (1.0 + 1e-9) + 10.0 * tol {
                            release_stick(c, with_floor, with_pad, rx, &shifts);
                            changes += 1;
                            unstuck.push((k, rx.abs() - cap, sign(rx)));
                        }
                    }
                    None => {
                        if c.floor && dx * c.floor_dir <= 0.0 {
                            c.stuck = Some(Surface::Floor);
                            changes += 1;
                        } else if let Some(p) = c.pad
                            && (dx - shifts[p]) * c.pad_dir <= 0.0
                        {
                            c.stuck = Some(Surface::Pad);
                            changes += 1;
                        }
                    }
                }
            }
            // A nearly inextensible strip passes the excess force of a node that broke loose to
            // the stuck nodes beyond it: release them too, as far as their cumulative friction
            // does not absorb it. This only predicts the next pass's states (the solve checks
            // them), but saves one pass per node along a long sliding region.
            for (k, excess, s) in std::mem::take(&mut unstuck) {
                let stuck_at = |j: usize, cs: &[NodeContact]| cs[j].stuck.is_some();
                let left_free = k == 0 || !stuck_at(k - 1, &contacts);
                let right_free = k == nn - 1 || !stuck_at(k + 1, &contacts);
                let step: isize = match (left_free, right_free) {
                    (true, false) => 1,
                    (false, true) => -1,
                    _ => continue,
                };
                let mut excess = excess;
                let mut j = k as isize + step;
                while excess > 0.0 && j >= 0 && (j as usize) < nn {
                    let ju = j as usize;
                    let cj = contacts[ju];
                    if cj.stuck.is_none() {
                        break;
                    }
                    let (cap, with_floor, with_pad) =
                        stick_capacity(self.floor, &self.pads, &cj, &shifts);
                    let demand = g[2 * ju] + excess * s;
                    if demand.abs() <= cap {
                        break;
                    }
                    release_stick(&mut contacts[ju], with_floor, with_pad, demand, &shifts);
                    excess = demand.abs() - cap;
                    j += step;
                }
            }
            stats.state_changes += changes;
            if changes > SMOOTH_AFTER_CHANGES && friction && !frozen {
                smooth = true;
            }
            frozen = true;
            if changes == 0 {
                self.pad_forces = self.measure_pad_forces(&contacts, &g, &shifts, friction);
                break;
            }
        }
        if let Some((node, angle_rad)) = self.rod.turn_beyond(&q, FOLD_RAD) {
            return Err(StepError::Folded { node, angle_rad });
        }
        if let Some(h) = h_s {
            let inv_h = 1.0 / h;
            for i in 0..2 * nn {
                let v = (q[i] - q0[i]) * inv_h;
                self.accel[i] = (v - self.v[i]) * inv_h;
                self.v[i] = v;
            }
            self.t_s += h;
        }
        self.q = q;
        self.contacts = contacts;
        for (pad, pose) in self.pads.iter_mut().zip(next) {
            pad.pose = *pose;
        }
        Ok(stats)
    }

    fn measure_pad_forces(
        &self,
        contacts: &[NodeContact],
        g: &[f64],
        shifts: &[f64],
        friction: bool,
    ) -> Vec<PadForce> {
        let mut out = vec![PadForce::default(); self.pads.len()];
        for (k, c) in contacts.iter().enumerate() {
            let Some(p) = c.pad else { continue };
            let pad = &self.pads[p];
            let f = &mut out[p];
            f.in_contact = true;
            f.normal_n += c.pad_n.max(0.0);
            if !friction {
                continue;
            }
            let kinetic = |d: f64| -pad.mu_kinetic * c.pad_n.max(0.0) * d;
            f.tangential_n += match c.stuck {
                Some(Surface::Pad) | Some(Surface::Floor) if c.floor && shifts[p] == 0.0 => {
                    let cap_pad = pad.mu_static * c.pad_n.max(0.0);
                    let cap_floor = self.floor.map_or(0.0, |fl| fl.mu_static) * c.floor_n.max(0.0);
                    let total = cap_pad + cap_floor;
                    if total > 0.0 { g[2 * k] * cap_pad / total } else { 0.0 }
                }
                Some(Surface::Pad) => g[2 * k],
                Some(Surface::Floor) => kinetic(sign(0.0 - shifts[p])),
                None => kinetic(c.pad_dir),
            };
        }
        out
    }
}

/// Friction capacity of a stuck node: the static limits of every interface that moves with
/// the surface it sticks to; and whether the floor and the pad are among them.
fn stick_capacity(
    floor: Option<Floor>,
    pads: &[Pad],
    c: &NodeContact,
    shifts: &[f64],
) -> (f64, bool, bool) {
    let xs = match c.stuck {
        Some(Surface::Floor) | None => 0.0,
        Some(Surface::Pad) => c.pad.map_or(0.0, |p| shifts[p]),
    };
    let mut cap = 0.0;
    let (mut with_floor, mut with_pad) = (false, false);
    if c.floor && xs.abs() <= 1e-15 {
        cap += floor.map_or(0.0, |f| f.mu_static) * c.floor_n.max(0.0);
        with_floor = true;
    }
    if let Some(p) = c.pad
        && (shifts[p] - xs).abs() <= 1e-15
    {
        cap += pads[p].mu_static * c.pad_n.max(0.0);
        with_pad = true;
    }
    (cap, with_floor, with_pad)
}

/// Turns a stuck node loose: the interfaces that held it slide against the holding force `rx`;
/// any other interface keeps the direction it was already sliding in.
fn release_stick(c: &mut NodeContact, with_floor: bool, with_pad: bool, rx: f64, shifts: &[f64]) {
    let xs = match c.stuck {
        Some(Surface::Pad) => c.pad.map_or(0.0, |p| shifts[p]),
        _ => 0.0,
    };
    c.floor_dir = if with_floor { -sign(rx) } else { sign(xs) };
    c.pad_dir = if with_pad { -sign(rx) } else { sign(xs - c.pad.map_or(0.0, |p| shifts[p])) };
    c.stuck = None;
}
