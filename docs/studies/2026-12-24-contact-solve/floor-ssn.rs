//! The floor's contact and Coulomb friction decided inside the Newton iterations (a semismooth
//! Newton, the primal–dual active set of Hintermüller, Ito & Kunisch, SIAM J. Optim. 13(3),
//! 2002): at every iterate, each node the caller hands over ([`Problem::set_floor_node`]) gets
//! the state its own current reactions ask for — separated, stuck, or sliding one way — and the
//! Newton system of the next iteration is that state's (a stuck node's x fixed at its anchor, a
//! sliding one's x row with its kinetic friction following its normal force, a separated one
//! free). The rules are those the caller checks a converged solve against (Alart–Curnier's
//! functions read on the iterate), so a solve that converges with these nodes' states is one the
//! caller accepts for them: a state change costs a Newton iteration, not another whole solve.

use super::{Bound, Problem};
use crate::rod::Rod;

/// A node that changed its floor state this many times in one solve keeps its state for the
/// rest of it: the caller's check after the solve decides it (a state read off an iterate far
/// from the solution can be wrong, and a node must not cycle).
const MAX_FLIPS: u8 = 3;

/// The floor state of a node the solve decides ([`FloorNode`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum FloorState {
    /// Off the floor: both coordinates free.
    Off,
    /// On the floor, stuck: `x` at its anchor.
    Stick,
    /// On the floor, sliding along `+1` or `−1` (0: landed without moving).
    Slip(f64),
}

/// A node whose contact with the floor the solve decides at every iterate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FloorNode {
    /// The node's `x` at the start of the step \[m\] (the floor does not move).
    pub(crate) anchor_x_m: f64,
    /// Static coefficient: a stuck node breaks loose beyond `μs λn`.
    pub(crate) mu_static: f64,
    /// Kinetic coefficient of the step: a sliding node feels `−μk λn sign(slip)`.
    pub(crate) mu_kinetic: f64,
    /// The state at the start of the solve, then the current one.
    pub(crate) state: FloorState,
    pub(crate) flips: u8,
}

impl FloorNode {
    /// A node at `anchor_x_m` with the floor's coefficients, starting the solve in `state`.
    pub(crate) fn new(anchor_x_m: f64, mu_static: f64, mu_kinetic: f64, state: FloorState) -> Self {
        Self { anchor_x_m, mu_static, mu_kinetic, state, flips: 0 }
    }
}

/// The thresholds of the floor states, those the caller checks a solve against \[N\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct FloorRules {
    /// A reaction pulling by more than this separates the node.
    pub(crate) separation_n: f64,
    /// A stuck node breaks loose when its holding force exceeds `μs λn (1 + cone_slack)`
    /// plus `cone_tol_n`.
    pub(crate) cone_slack: f64,
    pub(crate) cone_tol_n: f64,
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

impl Problem {
    /// Hands node `k`'s floor contact to the solve (`None`: the caller decides it). The caller
    /// sets the node's fixed `x`, following friction and active bound for `node.state` as for
    /// any node; the solve then changes them as the iterates ask.
    pub(crate) fn set_floor_node(&mut self, k: usize, node: Option<FloorNode>) {
        self.floor_nodes[k] = node;
        self.any_floor_node |= node.is_some();
    }

    /// The thresholds of [`Problem::set_floor_node`]'s states.
    pub(crate) fn set_floor_rules(&mut self, rules: FloorRules) {
        self.floor_rules = rules;
    }

    /// Node `k`'s floor state after the last solve (`None` where the caller decides it).
    pub(crate) fn floor_state(&self, k: usize) -> Option<FloorState> {
        self.floor_nodes[k].map(|n| n.state)
    }

    /// Drops every node handed over by [`Problem::set_floor_node`].
    pub(crate) fn clear_floor_nodes(&mut self) {
        self.floor_nodes.fill(None);
        self.any_floor_node = false;
    }

    /// Gives every handed-over node the state the iterate `q` asks for, from the gradient at
    /// `q` (fresh on `fresh`, a node range; the gradient of the two nodes on either side is
    /// evaluated here). A node that sticks again is put back on its anchor. Whether any state
    /// changed (the Newton system is then another one).
    pub(crate) fn update_floor_states(
        &mut self,
        rod: &Rod,
        q: &mut [f64],
        fresh: std::ops::Range<usize>,
    ) -> bool {
        if !self.any_floor_node {
            return false;
        }
        let nn = rod.nodes();
        // The gradient is fresh inside `fresh` and, outside it plus two nodes (the reach of the
        // hinge terms), as it was when nothing there moved; only the flanks need evaluating.
        let lo = fresh.start.saturating_sub(2);
        let hi = (fresh.end + 2).min(nn);
        if fresh.is_empty() {
            self.derivatives(rod, q, 0..nn, false);
        } else {
            if lo < fresh.start {
                self.derivatives(rod, q, lo..fresh.start, false);
            }
            if fresh.end < hi {
                self.derivatives(rod, q, fresh.end..hi, false);
            }
        }
        let rules = self.floor_rules;
        let inv_h2 = self.inertia.as_ref().map_or(0.0, |(c, _)| *c);
        let mut changed = false;
        // Nodes that broke loose: index, excess over their capacity \[N\], its sign.
        let mut loose = Vec::new();
        for k in 0..nn {
            let Some(node) = self.floor_nodes[k] else { continue };
            if node.flips >= MAX_FLIPS || self.touched[k] {
                continue;
            }
            let (ix, iz) = (2 * k, 2 * k + 1);
            let on_floor = self.active[iz] == Bound::Lower;
            let dx = q[ix] - node.anchor_x_m;
            let next = match node.state {
                FloorState::Off if on_floor => FloorState::Slip(sign(dx)),
                FloorState::Off => FloorState::Off,
                _ if !on_floor => FloorState::Off,
                _ if self.grad[iz] < -rules.separation_n => FloorState::Off,
                FloorState::Stick => {
                    let (rx, cap) = (self.grad[ix], node.mu_static * self.grad[iz].max(0.0));
                    if rx.abs() > cap * (1.0 + rules.cone_slack) + rules.cone_tol_n {
                        loose.push((k, rx.abs() - cap, sign(rx)));
                        FloorState::Slip(-sign(rx))
                    } else {
                        FloorState::Stick
                    }
                }
                FloorState::Slip(d) => {
                    // Alart–Curnier: the friction force acting, less ρ times the slip, inside the
                    // static cone sticks; beyond it on the other side reverses.
                    let rho = rod.node_masses_kg()[k] * inv_h2;
                    let normal = self.grad[iz].max(0.0);
                    let trial = -node.mu_kinetic * d * normal - rho * dx;
                    if trial.abs() <= node.mu_static * normal {
                        FloorState::Stick
                    } else if trial * d > 0.0 {
                        FloorState::Slip(-d)
                    } else {
                        FloorState::Slip(d)
                    }
                }
            };
            if next == node.state {
                continue;
            }
            changed = true;
            self.set_floor_state(k, next, q);
        }
        // A nearly inextensible strip passes the excess force of a node that broke loose on to
        // the stuck nodes beyond it: they go too, as far as their friction cannot absorb it
        // (otherwise each would take an iteration of its own).
        for (k, excess, s) in loose {
            let stuck = |pb: &Self, j: usize| {
                pb.floor_nodes[j].is_some_and(|n| n.state == FloorState::Stick && !pb.touched[j])
            };
            let step: isize =
                match (k == 0 || !stuck(self, k - 1), k + 1 == nn || !stuck(self, k + 1)) {
                    (true, false) => 1,
                    (false, true) => -1,
                    _ => continue,
                };
            let (mut excess, mut j) = (excess, k as isize + step);
            while excess > 0.0 && j >= 0 && (j as usize) < nn && stuck(self, j as usize) {
                let ju = j as usize;
                let node = self.floor_nodes[ju].expect("a stuck node");
                let cap = node.mu_static * self.grad[2 * ju + 1].max(0.0);
                let demand = self.grad[2 * ju] + excess * s;
                if demand.abs() <= cap || node.flips >= MAX_FLIPS {
                    break;
                }
                self.set_floor_state(ju, FloorState::Slip(-sign(demand)), q);
                excess = demand.abs() - cap;
                j += step;
            }
        }
        changed
    }

    /// Puts handed-over node `k` in floor state `next`: its fixed `x`, active bound and
    /// following friction.
    fn set_floor_state(&mut self, k: usize, next: FloorState, q: &mut [f64]) {
        let Some(mut node) = self.floor_nodes[k] else { return };
        let (ix, iz) = (2 * k, 2 * k + 1);
        node.flips += 1;
        node.state = next;
        self.floor_nodes[k] = Some(node);
        {
            match next {
                FloorState::Off => {
                    self.active[iz] = Bound::Free;
                    self.fixed[ix] = false;
                    self.following[k] = 0.0;
                }
                FloorState::Stick => {
                    self.fixed[ix] = true;
                    self.following[k] = 0.0;
                    q[ix] = node.anchor_x_m;
                }
                FloorState::Slip(d) => {
                    self.fixed[ix] = false;
                    self.following[k] = node.mu_kinetic * d;
                }
            }
        }
    }
}
