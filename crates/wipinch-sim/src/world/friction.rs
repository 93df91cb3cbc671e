//! The stick/slip and separation states of every contact node, checked against a pass's
//! solution and its own normal forces (Coulomb's law with μs, μk and Stribeck).

use super::*;

impl World {
    /// Checks every node's contact state against the solution of an exact pass (`q`, the
    /// gradient `g` whose fixed entries are the constraint forces, and the bounds the solve
    /// ended on): landing on the floor or a pad's faces, separation, breaking loose and
    /// sticking, each against the normal forces of that same solution, which it also records.
    pub(super) fn check_states(
        &self,
        contacts: &mut [NodeContact],
        start: &StepStart,
        q: &[f64],
        g: &[f64],
        active: &[Bound],
    ) -> StateCheck {
        let (pb, tol) = (&self.problem, start.tol);
        let mut changes = 0;
        let mut unstuck = Vec::new();
        let mut measured = vec![[0.0; 2]; contacts.len()];
        for (k, c) in contacts.iter_mut().enumerate() {
            // Contacts found by the line search.
            let (mut landed, mut top_landed) = (None, false);
            let (ix, iz) = (2 * k, 2 * k + 1);
            if active[iz] == Bound::Lower && !c.floor && c.top.is_none() && start.over[k].is_some()
            {
                // The lower bound of a node over a pad is the pad's top. A frictionless face the
                // solution rests on needs no other pass unless it pulls (as for side faces).
                c.top = start.over[k];
                top_landed = true;
            } else if active[iz] == Bound::Lower && !c.floor && c.top.is_none() {
                if pb.upper_m(iz) <= pb.lower_m(iz) + ON_BOUND_M {
                    c.pad = start.under[k];
                }
                c.floor = true;
                landed = Some(Surface::Floor);
            } else if active[iz] == Bound::Upper && c.pad.is_none() {
                c.pad = start.under[k];
                landed = Some(Surface::Pad);
            }
            let rz = g[2 * k + 1];
            if start.pressed(k) {
                c.floor_n = rz;
                c.pad_n = start.press[k];
            } else if c.top.is_some() {
                c.top_n = rz;
                if rz < -SEPARATION_TOL * tol {
                    if !top_landed {
                        (c.top, c.top_n) = (None, 0.0);
                    }
                    changes += 1;
                }
            } else if c.floor && c.pad.is_some() {
                (c.floor_n, c.pad_n) = if rz >= 0.0 { (rz, 0.0) } else { (0.0, -rz) };
            } else if c.floor {
                c.floor_n = rz;
                if rz < -SEPARATION_TOL * tol && landed.is_none() {
                    c.floor = false;
                    changes += 1;
                }
            } else if c.pad.is_some() {
                c.pad_n = -rz;
                if -rz < -(c.pad_adhesion_n + SEPARATION_TOL * tol) && landed.is_none() {
                    c.pad = None;
                    changes += 1;
                }
            }
            measured[k] = [
                if c.floor { c.floor_n } else { 0.0 },
                if c.pad.is_some() { c.pad_n } else { 0.0 },
            ];
            if !c.floor && c.stuck == Some(Surface::Floor)
                || c.pad.is_none() && c.stuck == Some(Surface::Pad)
            {
                c.stuck = None;
            }
            // Side faces: one found by the line search needs no other pass unless it pulls (then
            // the next pass holds it from the start, like a landing on the floor); one held from
            // the start separates where it pulls.
            let side_landed = active[ix] != Bound::Free && c.side == Bound::Free;
            if side_landed {
                c.side = active[ix];
            }
            if c.side != Bound::Free && c.frame.is_some() {
                // At a bevel's foot: the table stops the node going down the face (u ≤ u_valley,
                // a push −g_u ≥ 0), and static friction holds it against being pulled up the face
                // up to μs N (the node moves with the blade, held in both of its coordinates).
                // It climbs where the pull exceeds that: sliding up, relative to the face.
                c.side_n = -g[ix];
                let mu_s = self.floor_of(c).map_or(0.0, |f| f.mu_static);
                let hold = if start.friction { mu_s * c.floor_n.max(0.0) } else { 0.0 };
                if side_landed && start.friction {
                    // Landed while sliding (with the kinetic force in the solution): solve
                    // again held there, where the pull on it is what friction must hold.
                    changes += 1;
                } else if c.side_n < -(hold + SEPARATION_TOL * tol) {
                    if !side_landed {
                        (c.side, c.side_n) = (Bound::Free, 0.0);
                        (c.stuck, c.floor_dir) = (None, -1.0);
                    }
                    changes += 1;
                }
            } else if c.side != Bound::Free {
                c.side_n = if c.side == Bound::Lower { g[ix] } else { -g[ix] };
                if c.side_n < -SEPARATION_TOL * tol {
                    if !side_landed {
                        (c.side, c.side_n) = (Bound::Free, 0.0);
                    }
                    changes += 1;
                }
            }
            if !start.friction {
                continue;
            }
            let dx = q[2 * k] - start.q0[2 * k];
            if let Some(s) = landed {
                changes += 1;
                if c.stuck.is_none() {
                    let d = sign(dx - start.shift_of(c, s));
                    match s {
                        Surface::Floor => c.floor_dir = d,
                        Surface::Pad => c.pad_dir = d,
                    }
                }
                continue;
            }
            if c.side != Bound::Free || c.top.is_some() {
                // Held by a frictionless face: it does not stick to the floor or a pad.
                continue;
            }
            match c.stuck {
                Some(_) => {
                    let (cap, with_floor, with_pad) =
                        stick_capacity(self.floor_of(c), &self.pads, c, start);
                    let rx = g[2 * k];
                    if rx.abs() > cap * (1.0 + CONE_SLACK) + tol {
                        release_stick(c, with_floor, with_pad, rx, start);
                        changes += 1;
                        unstuck.push((k, rx.abs() - cap, sign(rx)));
                    }
                }
                None => {
                    // Only a real reversal sticks a sliding node. One that did not move at all
                    // (its slide below round-off, as at the cone's edge) keeps sliding, at
                    // μ(0) = μs, which Coulomb allows; sticking it again would cycle.
                    if c.floor && (dx - start.shift_of(c, Surface::Floor)) * c.floor_dir < 0.0 {
                        c.stuck = Some(Surface::Floor);
                        changes += 1;
                    } else if let Some(p) = c.pad
                        && (dx - start.shifts[p]) * c.pad_dir < 0.0
                    {
                        c.stuck = Some(Surface::Pad);
                        changes += 1;
                    }
                }
            }
        }
        StateCheck { changes, unstuck, measured }
    }

    /// A nearly inextensible strip passes the excess force of a node that broke loose to the
    /// stuck nodes beyond it: release them too, as far as their cumulative friction does not
    /// absorb it. This only predicts the next pass's states (the solve checks them), but saves
    /// one pass per node along a long sliding region.
    pub(super) fn release_beyond(
        &self,
        contacts: &mut [NodeContact],
        start: &StepStart,
        g: &[f64],
        unstuck: Vec<(usize, f64, f64)>,
    ) {
        let nn = contacts.len();
        for (k, excess, s) in unstuck {
            let stuck_at = |j: usize, cs: &[NodeContact]| cs[j].stuck.is_some();
            let left_free = k == 0 || !stuck_at(k - 1, contacts);
            let right_free = k == nn - 1 || !stuck_at(k + 1, contacts);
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
                    stick_capacity(self.floor_of(&cj), &self.pads, &cj, start);
                let demand = g[2 * ju] + excess * s;
                if demand.abs() <= cap {
                    break;
                }
                release_stick(&mut contacts[ju], with_floor, with_pad, demand, start);
                excess = demand.abs() - cap;
                j += step;
            }
        }
    }
}

/// What checking the contact states against an exact pass's solution found.
pub(super) struct StateCheck {
    /// Contact state changes.
    pub(super) changes: usize,
    /// Nodes that broke loose: index, excess force over their capacity \[N\], its sign.
    pub(super) unstuck: Vec<(usize, f64, f64)>,
    /// Per node, the solution's normal forces `[floor, pad]` \[N\] (zero where not in contact).
    pub(super) measured: Vec<[f64; 2]>,
}

/// Takes the stick/slip states from a smoothed solution: a node whose motion relative to a
/// surface stayed within the rounding corner sticks to it.
pub(super) fn stick_slip_from_smoothed(contacts: &mut [NodeContact], q: &[f64], start: &StepStart) {
    let eps = FRICTION_SMOOTHING_M;
    for (k, c) in contacts.iter_mut().enumerate() {
        let dx = q[2 * k] - start.q0[2 * k];
        let u_floor = if c.floor { dx - start.shift_of(c, Surface::Floor) } else { f64::INFINITY };
        let u_pad = c.pad.map_or(f64::INFINITY, |p| dx - start.shifts[p]);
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
}

/// Friction capacity of a stuck node: the static limits of every interface that moves with
/// the surface it sticks to; and whether the floor and the pad are among them.
pub(super) fn stick_capacity(
    floor: Option<Floor>,
    pads: &[Pad],
    c: &NodeContact,
    start: &StepStart,
) -> (f64, bool, bool) {
    let xs = start.shift_of(c, c.stuck.unwrap_or(Surface::Floor));
    let mut cap = 0.0;
    let (mut with_floor, mut with_pad) = (false, false);
    if c.floor && motion_sign(xs - start.shift_of(c, Surface::Floor)) == 0.0 {
        cap += floor.map_or(0.0, |f| f.mu_static) * c.floor_n.max(0.0);
        with_floor = true;
    }
    if let Some(p) = c.pad
        && motion_sign(start.shifts[p] - xs) == 0.0
    {
        cap += pads[p].mu_static * c.pad_friction_n();
        with_pad = true;
    }
    (cap, with_floor, with_pad)
}

/// Turns a stuck node loose: the interfaces that held it slide against the holding force `rx`;
/// any other interface keeps the direction it was already sliding in.
pub(super) fn release_stick(
    c: &mut NodeContact,
    with_floor: bool,
    with_pad: bool,
    rx: f64,
    start: &StepStart,
) {
    let xs = start.shift_of(c, c.stuck.unwrap_or(Surface::Floor));
    let floor_shift = start.shift_of(c, Surface::Floor);
    c.floor_dir = if with_floor { -sign(rx) } else { motion_sign(xs - floor_shift) };
    c.pad_dir =
        if with_pad { -sign(rx) } else { motion_sign(xs - start.shift_of(c, Surface::Pad)) };
    c.stuck = None;
}

#[cfg(test)]
mod tests {
    use super::*;

    const FLOOR: Floor = Floor { mu_static: 0.5, mu_kinetic: 0.4, stribeck_m_s: 0.0 };

    fn pad(mu_static: f64) -> Pad {
        let pose = PadPose { center_x_m: 0.0, bottom_z_m: 0.0, control: PadControl::Position };
        test_pad(0.01, 0.0, mu_static, pose)
    }

    /// A node between the floor (2 N) and a pad (1 N, μ 2): stuck to a surface, it holds by
    /// the static limits of the interfaces that move with that surface, and by both where the
    /// pad moves with its floor (still, or with the plate its floor is).
    #[test]
    fn a_stuck_node_holds_by_the_interfaces_moving_with_its_surface() {
        let pads = [pad(2.0)];
        let c = NodeContact {
            floor: true,
            pad: Some(0),
            floor_n: 2.0,
            pad_n: 1.0,
            stuck: Some(Surface::Floor),
            ..NodeContact::default()
        };
        assert_eq!(
            stick_capacity(Some(FLOOR), &pads, &c, &test_start(&[1e-3], &[])),
            (1.0, true, false)
        );
        let on_pad = NodeContact { stuck: Some(Surface::Pad), ..c };
        assert_eq!(
            stick_capacity(Some(FLOOR), &pads, &on_pad, &test_start(&[1e-3], &[])),
            (2.0, false, true)
        );
        assert_eq!(
            stick_capacity(Some(FLOOR), &pads, &c, &test_start(&[0.0], &[])),
            (3.0, true, true)
        );
        // On a plate moving with the pad (a jaw closed on the cloth): both again.
        let jaws = NodeContact { plate: Some(0), ..c };
        let moving = test_start(&[1e-3], &[1e-3]);
        assert_eq!(stick_capacity(Some(FLOOR), &pads, &jaws, &moving), (3.0, true, true));
        // A pulling floor holds nothing.
        let pulled = NodeContact { floor_n: -1.0, pad: None, ..c };
        assert_eq!(
            stick_capacity(Some(FLOOR), &pads, &pulled, &test_start(&[0.0], &[])),
            (0.0, true, false)
        );
    }

    /// Broken loose where holding it took `∂Φ/∂x = +0.3 N` (the load pushes it toward −x), the
    /// node slides toward −x on the floor that held it; on the pad it was not stuck to, which
    /// moves toward −x, it slides toward +x relative to the pad.
    #[test]
    fn a_released_node_slides_the_way_the_load_pushes_it() {
        let mut c = NodeContact {
            floor: true,
            pad: Some(0),
            stuck: Some(Surface::Floor),
            ..NodeContact::default()
        };
        release_stick(&mut c, true, false, 0.3, &test_start(&[-1e-3], &[]));
        assert_eq!((c.stuck, c.floor_dir, c.pad_dir), (None, -1.0, 1.0));
    }
}
