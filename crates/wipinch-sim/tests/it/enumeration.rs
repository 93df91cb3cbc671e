//! An enumeration oracle for the contact solve: a four-node strip on the floor, loaded so that
//! its nodes lift, stick and slide. Every one of the 4⁴ combinations of the nodes' states (off
//! the floor, stuck, sliding toward −x, sliding toward +x) is solved here — the strip's energy
//! written out in the test (stretching `½ (EA/ℓ₀)(ℓ − ℓ₀)²`, bending `½ (EI/ℓ̄) φ²` at each
//! hinge, gravity, backward Euler's inertia), Newton's method with a finite-difference Jacobian —
//! and checked against Coulomb's law and pushing-only contact. Exactly one combination is
//! consistent, and one step of the world is it (as Siconos' `fc2d_enum` checks its solvers).

use crate::{EI, G, settings};
use wipinch_sim::rod::Rod;
use wipinch_sim::{ContactState, Floor, World};

const N: usize = 4;
const DS_M: f64 = 0.01;
const T_M: f64 = 3e-4;
/// A stretchy strip (0.01 N of axial stiffness, 1 N/m a segment), so that the loads below move
/// its nodes by tenths of a millimetre and no state is decided at round-off.
const EA_N: f64 = 0.01;
/// Mass per length \[kg/m\]: the handkerchief's 10 g/m² over 3 cm.
const RHO_KG_M: f64 = 3e-3;
const MU: f64 = 0.5;
const H_S: f64 = 0.01;

/// Horizontal and vertical loads per node \[N\].
type Loads = [[f64; 2]; N];

#[derive(Debug, Clone, Copy, PartialEq)]
enum State {
    Off,
    Stick,
    /// Sliding, its motion along `dir` (±1).
    Slip(f64),
}

fn masses() -> [f64; N] {
    let m = RHO_KG_M * DS_M;
    [0.5 * m, m, m, 0.5 * m]
}

fn start() -> [f64; 2 * N] {
    let mut q = [0.0; 2 * N];
    for k in 0..N {
        q[2 * k] = k as f64 * DS_M;
        q[2 * k + 1] = 0.5 * T_M;
    }
    q
}

/// The step potential `Φ(q) = Σ m |q − q₀|²/(2h²) + E(q) + Σ m g z − f·q` (from rest).
fn phi(loads: &Loads, q: &[f64; 2 * N]) -> f64 {
    let (q0, m) = (start(), masses());
    let mut e = 0.0;
    for k in 0..N {
        let (dx, dz) = (q[2 * k] - q0[2 * k], q[2 * k + 1] - q0[2 * k + 1]);
        e += 0.5 * m[k] * (dx * dx + dz * dz) / (H_S * H_S) + m[k] * G * q[2 * k + 1]
            - loads[k][0] * q[2 * k]
            - loads[k][1] * q[2 * k + 1];
    }
    let seg = |s: usize| [q[2 * s + 2] - q[2 * s], q[2 * s + 3] - q[2 * s + 1]];
    for s in 0..N - 1 {
        let [a, b] = seg(s);
        let stretch = a.hypot(b) - DS_M;
        e += 0.5 * EA_N / DS_M * stretch * stretch;
    }
    for h in 1..N - 1 {
        let ([a0, a1], [b0, b1]) = (seg(h - 1), seg(h));
        let turn = (a0 * b1 - a1 * b0).atan2(a0 * b0 + a1 * b1);
        e += 0.5 * EI / DS_M * turn * turn;
    }
    e
}

/// ∇Φ by central differences (steps of 1e-9 m: Φ is smooth, its terms ~1e-8 J).
fn grad(loads: &Loads, q: &[f64; 2 * N]) -> [f64; 2 * N] {
    let mut g = [0.0; 2 * N];
    let d = 1e-9;
    for i in 0..2 * N {
        let (mut a, mut b) = (*q, *q);
        a[i] += d;
        b[i] -= d;
        g[i] = (phi(loads, &a) - phi(loads, &b)) / (2.0 * d);
    }
    g
}

/// The equations of a combination of states at `q`: off the floor, both forces balance; on
/// it, `z` is held at `t/2`, and stuck, `x` at its start; sliding along `dir`, the x force
/// balances the kinetic friction `−dir μ λn` of the node's own floor reaction `λn = ∂Φ/∂z`.
fn residual(loads: &Loads, states: &[State; N], q: &[f64; 2 * N]) -> [f64; 2 * N] {
    let (g, q0) = (grad(loads, q), start());
    let mut r = [0.0; 2 * N];
    for (k, s) in states.iter().enumerate() {
        let (ix, iz) = (2 * k, 2 * k + 1);
        match *s {
            State::Off => (r[ix], r[iz]) = (g[ix], g[iz]),
            State::Stick => (r[ix], r[iz]) = (q[ix] - q0[ix], q[iz] - 0.5 * T_M),
            State::Slip(dir) => (r[ix], r[iz]) = (g[ix] + dir * MU * g[iz], q[iz] - 0.5 * T_M),
        }
    }
    r
}

/// Newton's method on [`residual`] from the start, with a finite-difference Jacobian and
/// Gaussian elimination; `None` where it does not converge.
fn solve(loads: &Loads, states: &[State; N]) -> Option<[f64; 2 * N]> {
    let mut q = start();
    for _ in 0..50 {
        let r = residual(loads, states, &q);
        if r.iter().all(|v| v.abs() < 1e-13) {
            return Some(q);
        }
        let mut jac = [[0.0; 2 * N + 1]; 2 * N];
        let d = 1e-8;
        for j in 0..2 * N {
            let mut p = q;
            p[j] += d;
            let rp = residual(loads, states, &p);
            for (row, (a, b)) in jac.iter_mut().zip(rp.iter().zip(&r)) {
                row[j] = (a - b) / d;
            }
        }
        for (row, r) in jac.iter_mut().zip(&r) {
            row[2 * N] = -r;
        }
        for c in 0..2 * N {
            let p = (c..2 * N).max_by(|&a, &b| jac[a][c].abs().total_cmp(&jac[b][c].abs()))?;
            jac.swap(c, p);
            if jac[c][c].abs() < 1e-300 {
                return None;
            }
            let pivot = jac[c];
            for row in jac.iter_mut().skip(c + 1) {
                let f = row[c] / pivot[c];
                for (x, p) in row.iter_mut().zip(&pivot).skip(c) {
                    *x -= f * p;
                }
            }
        }
        let mut dq = [0.0; 2 * N];
        for i in (0..2 * N).rev() {
            let s: f64 = (i + 1..2 * N).map(|j| jac[i][j] * dq[j]).sum();
            dq[i] = (jac[i][2 * N] - s) / jac[i][i];
        }
        for (x, d) in q.iter_mut().zip(&dq) {
            *x += d;
        }
    }
    None
}

/// Whether a solved combination obeys the contact laws, with a margin of `tol_n` \[N\] on the
/// forces and 1 nm on positions: a node off the floor above it, a node on it pushed (λn ≥ 0), a
/// stuck one held inside its cone, a sliding one moving the way it slides.
fn consistent(loads: &Loads, states: &[State; N], q: &[f64; 2 * N], tol_n: f64) -> bool {
    let (g, q0) = (grad(loads, q), start());
    states.iter().enumerate().all(|(k, s)| {
        let (ix, iz) = (2 * k, 2 * k + 1);
        match *s {
            State::Off => q[iz] >= 0.5 * T_M - 1e-9,
            State::Stick => g[iz] >= -tol_n && g[ix].abs() <= MU * g[iz] + tol_n,
            State::Slip(dir) => g[iz] >= -tol_n && dir * (q[ix] - q0[ix]) >= -1e-9,
        }
    })
}

/// Enumerates the combinations for `loads`, checks that exactly one is consistent and that one
/// step of the world is it (states, and positions to 1e-10 m); returns it.
fn the_step_is_the_one_consistent_combination(loads: &Loads) -> [State; N] {
    let choices = [State::Off, State::Stick, State::Slip(-1.0), State::Slip(1.0)];
    let mut found = Vec::new();
    for code in 0..4usize.pow(N as u32) {
        let states: [State; N] = std::array::from_fn(|k| choices[(code >> (2 * k)) & 3]);
        if let Some(q) = solve(loads, &states)
            && consistent(loads, &states, &q, 1e-10)
        {
            found.push((states, q));
        }
    }
    assert_eq!(found.len(), 1, "consistent combinations: {found:?}");
    let (states, q_ref) = found[0];
    let rod = Rod::uniform(N - 1, (N - 1) as f64 * DS_M, RHO_KG_M, EI, EA_N);
    let mut w = World::new(rod, start().to_vec(), T_M, G);
    w.set_floor(Some(Floor { mu_static: MU, mu_kinetic: MU, stribeck_m_s: 0.0 }));
    for (k, [fx, fz]) in loads.iter().enumerate() {
        w.set_load(2 * k, *fx);
        w.set_load(2 * k + 1, *fz);
    }
    w.step(H_S, &[], &settings(60)).expect("the step converges");
    for (k, (s, c)) in states.iter().zip(w.contact_states()).enumerate() {
        let want = match s {
            State::Off => ContactState::Free,
            State::Stick => ContactState::FloorStick,
            State::Slip(_) => ContactState::FloorSlip,
        };
        assert_eq!(c, want, "node {k}: {states:?}");
    }
    for (i, (a, b)) in w.positions().iter().zip(&q_ref).enumerate() {
        assert!((a - b).abs() < 1e-10, "dof {i}: world {a} m, enumeration {b} m");
    }
    states
}

/// Node 0 pushed along +x past its own friction, node 2 pulled back a little, node 3 pulled up
/// by more than its weight.
#[test]
fn a_pushed_strip_with_a_lifted_end_slides_sticks_and_lifts_as_the_enumeration_says() {
    let loads = [[2.0e-4, 0.0], [0.0, 0.0], [-0.3e-4, 0.0], [0.0, 4.0e-4]];
    let states = the_step_is_the_one_consistent_combination(&loads);
    // The loads give every kind of state (the check would say little otherwise).
    assert!(states.contains(&State::Off) && states.contains(&State::Stick), "{states:?}");
    assert!(states.contains(&State::Slip(1.0)), "{states:?}");
}

/// Node 0 pushed harder and node 2 pulled back past its friction, node 3 lifted: the strip
/// slides both ways at once.
#[test]
fn a_strip_pulled_apart_slides_both_ways_as_the_enumeration_says() {
    let loads = [[3.5e-4, 0.0], [0.0, 0.0], [-3.0e-4, 0.0], [0.0, 4.0e-4]];
    let states = the_step_is_the_one_consistent_combination(&loads);
    assert!(
        states.contains(&State::Slip(1.0)) && states.contains(&State::Slip(-1.0)),
        "{states:?}"
    );
}
