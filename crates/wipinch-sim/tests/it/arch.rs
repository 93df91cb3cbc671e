//! Does the released wrinkle stand? (issue 3, validation 9.) An independent static reference:
//! the heavy inextensible elastica of a symmetric arch standing on a rigid floor, shot from the
//! apex, against the simulator's settled wrinkle, and the stand criterion with the arch's weight
//! on its feet against the paper's Eq. 14/15 (which counts only the flat parts' friction).
//!
//! Reference. Arc length s from the apex, tangent angle θ(s) to the floor. Cut the arch at the
//! apex: by symmetry the left half pushes on the right half with the horizontal thrust H only.
//! The internal force on the piece [0, s] from the rest is n = (−H, q·s) (it carries the weight
//! q·s of the piece), and m′ = −(x′ n_z − z′ n_x) with m = EI θ′ gives
//!   EI θ″ = −H sin θ − q s cos θ,   θ(0) = 0.
//! At the lift-off point s = a the strip is tangent to the floor (θ = 0) and continues flat, so
//! its moment (curvature) is zero there: θ′(a) = 0. The floor then carries a point reaction q·a
//! at each foot (half the arch's weight) and the flat ends their own weight. RK4 + Newton on the
//! apex curvature κ0 and H solve these two end conditions for each detached half length a.
//!
//! Linear limit (small q a³/EI): θ = A sin ks − q s / H, k² = H/EI, and the two end conditions
//! give tan(ka) = ka, i.e. H = 20.19 EI/a² = 80.8 EI/(2a)². This, not Eq. 11's clamped–clamped
//! 4π² EI/(2a)², is the weightless limit of a strip that lifts off a floor (its feet have zero
//! moment); the shooter is checked against it and its closed-form height.
//!
//! Findings (handkerchief, 30 mm of strip wiped in): the simulator's settled arch is this
//! reference's (height, profile, thrust agree to < 1 %, converging at second order in the
//! segment length), and it stands on a 10 cm strip because the foot carries half the arch's
//! weight: H ≈ 0.132 gf against μ2 q L_e/2 = 0.161 gf. Eq. 15 (14.8 cm) counts only the flat
//! parts. On the floor friction the simulated trial agrees too: the 10 cm wrinkle collapses
//! below the static threshold μ2 = 2H/(q L_e) = 0.879 of this arch and stands above it (the
//! simulated switch lies between 0.88 and 0.89 at 0.05–0.2 mm of pad lift per release step;
//! tested at ±0.02).

use crate::{EI, G, Q};
use wipinch_mech::Catalogue;
use wipinch_mech::equations::required_strip_length;
use wipinch_mech::units::{Cm, Mm, Mu};
use wipinch_sim::{Frame, Outcome, Scenario, SimParams, run, run_outcome};

/// The handkerchief's floor friction μ2 (the paper's Tables 1, 3, 4; also in the catalogue, checked below).
const MU2: f64 = 1.07;
/// RK4 steps over the half arch: halving them changes H and the height by < 1e-8 (tested).
const STEPS: usize = 2000;

/// One equilibrium of the half arch, SI units.
#[derive(Debug, Clone, Copy)]
struct Arch {
    /// Detached half length a \[m\] (arc length apex → lift-off).
    a: f64,
    /// Apex curvature θ′(0) [1/m] (negative: the arch is concave down).
    k0: f64,
    /// Horizontal thrust H \[N\].
    thrust: f64,
}

/// The state (θ, θ′, x, z) along the half arch, every `1/STEPS` of it (apex first).
fn profile(a: f64, k0: f64, h: f64, steps: usize) -> Vec<[f64; 4]> {
    let f = |s: f64, y: [f64; 4]| {
        let (sn, cs) = y[0].sin_cos();
        [y[1], -(h * sn + Q * s * cs) / EI, cs, sn]
    };
    let add =
        |y: [f64; 4], k: [f64; 4], c: f64| -> [f64; 4] { std::array::from_fn(|j| y[j] + c * k[j]) };
    let ds = a / steps as f64;
    let mut y = [0.0, k0, 0.0, 0.0];
    let mut out = vec![y];
    for i in 0..steps {
        let s = i as f64 * ds;
        let k1 = f(s, y);
        let k2 = f(s + 0.5 * ds, add(y, k1, 0.5 * ds));
        let k3 = f(s + 0.5 * ds, add(y, k2, 0.5 * ds));
        let k4 = f(s + ds, add(y, k3, ds));
        y = std::array::from_fn(|j| y[j] + ds / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
        out.push(y);
    }
    out
}

/// End residuals (θ(a), a·θ′(a)).
fn residual(a: f64, k0: f64, h: f64, steps: usize) -> [f64; 2] {
    let y = *profile(a, k0, h, steps).last().unwrap();
    [y[0], a * y[1]]
}

/// Newton on (κ0, H) from a guess; finite-difference Jacobian.
fn solve(a: f64, guess: (f64, f64), steps: usize) -> Arch {
    let (mut k0, mut h) = guess;
    for _ in 0..60 {
        let r = residual(a, k0, h, steps);
        if r[0].abs().max(r[1].abs()) < 1e-12 {
            return Arch { a, k0, thrust: h };
        }
        let (dk, dh) = (1e-7 * (k0.abs() + 1.0 / a), 1e-7 * (h.abs() + EI / (a * a)));
        let (rk, rh) = (residual(a, k0 + dk, h, steps), residual(a, k0, h + dh, steps));
        let j = [
            [(rk[0] - r[0]) / dk, (rh[0] - r[0]) / dh],
            [(rk[1] - r[1]) / dk, (rh[1] - r[1]) / dh],
        ];
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        k0 -= (r[0] * j[1][1] - r[1] * j[0][1]) / det;
        h -= (j[0][0] * r[1] - j[1][0] * r[0]) / det;
    }
    panic!("shooting did not converge at a = {a} m");
}

/// The first positive root of tan x = x (Newton on sin x − x cos x).
fn tan_root() -> f64 {
    let mut x = 4.5_f64;
    for _ in 0..50 {
        x -= (x.sin() - x * x.cos()) / (x * x.sin());
    }
    x
}

/// The linear solution at half length `a`: (κ0, H, height).
fn linear(a: f64) -> (f64, f64, f64) {
    let x1 = tan_root();
    let (k, h) = (x1 / a, x1 * x1 * EI / (a * a));
    let amp = Q / (h * k * x1.cos());
    let height = -amp * (1.0 - x1.cos()) / k + Q * a * a / (2.0 * h);
    (amp * k - Q / h, h, height)
}

impl Arch {
    fn profile(&self) -> Vec<[f64; 4]> {
        profile(self.a, self.k0, self.thrust, STEPS)
    }
    /// Height of the apex above the flat strip \[m\].
    fn height(&self) -> f64 {
        -self.profile().last().unwrap()[3]
    }
    /// Excess length 2a − span \[m\]: how much strip the arch has taken in.
    fn excess(&self) -> f64 {
        2.0 * (self.a - self.profile().last().unwrap()[2])
    }
    /// Height above the floor at arc distance `s` from the apex \[m\] (linear interpolation).
    fn height_at(&self, s: f64) -> f64 {
        let p = self.profile();
        if s >= self.a {
            return 0.0;
        }
        let u = s / self.a * STEPS as f64;
        let (i, t) = (u.floor() as usize, u.fract());
        let z_end = p[STEPS][3];
        (1.0 - t) * p[i][3] + t * p[i + 1][3] - z_end
    }
}

/// The family member at half length `a`, from the neighbour `p` (H ∝ 1/a², κ0 ∝ 1/a).
fn next(p: &Arch, a: f64) -> Arch {
    solve(a, (p.k0 * p.a / a, p.thrust * (p.a / a).powi(2)), STEPS)
}

/// The start of the continuation: a = 5 mm, from the linear solution.
fn small_arch() -> Arch {
    let (k0, h, _) = linear(0.005);
    solve(0.005, (k0, h), STEPS)
}

/// Continuation in a from the linear limit up to the arch whose excess length is `excess`
/// (then bisection on a between the two bracketing family members).
fn arch_with_excess(excess: f64) -> Arch {
    let mut prev = small_arch();
    loop {
        let cur = next(&prev, prev.a * 1.05);
        if cur.excess() >= excess {
            let (mut lo, mut hi) = (prev, cur);
            while hi.a - lo.a > 1e-9 {
                let m = next(&lo, 0.5 * (lo.a + hi.a));
                if m.excess() < excess { lo = m } else { hi = m }
            }
            return lo;
        }
        prev = cur;
    }
}

#[test]
fn shooter_matches_the_linear_heavy_arch_and_converges_in_the_step() {
    // a = 5 mm: q a³/EI = 0.036, apex height 6 µm, nonlinear terms O(θ²) ≈ 1e-5.
    let a = 0.005;
    let (k0, h_lin, height_lin) = linear(a);
    let arch = solve(a, (k0 * 1.2, h_lin * 0.9), STEPS);
    let x1 = tan_root();
    assert!((x1 - 4.493_409_457_909).abs() < 1e-10, "{x1}");
    assert!((arch.thrust / h_lin - 1.0).abs() < 1e-4, "{} vs {h_lin}", arch.thrust);
    assert!((arch.height() / height_lin - 1.0).abs() < 1e-3, "{} vs {height_lin}", arch.height());
    // Not the clamped–clamped Euler load of Eq. 11 over 2a: that is 2.05 times lower.
    let euler = 4.0 * std::f64::consts::PI.powi(2) * EI / (2.0 * a).powi(2);
    assert!(arch.thrust / euler > 2.0, "{} vs {euler}", arch.thrust);
    // The simulated size (a ≈ 45 mm, q a³/EI ≈ 21, far from linear): halving the RK4 step.
    let big = arch_with_excess(0.030);
    let coarse = solve(big.a, (big.k0, big.thrust), STEPS / 2);
    assert!((coarse.thrust / big.thrust - 1.0).abs() < 1e-8, "{coarse:?} vs {big:?}");
    let hc = -profile(big.a, coarse.k0, coarse.thrust, STEPS / 2).last().unwrap()[3];
    assert!((hc / big.height() - 1.0).abs() < 1e-8, "{hc} vs {}", big.height());
}

/// The settled wrinkle of a simulated trial, measured from the last frame.
struct Settled {
    /// Excess length L_e − (x_last − x_first) \[m\].
    excess: f64,
    /// Apex height above the flat strip \[m\].
    height: f64,
    /// Largest deviation of any node's height from the reference profile at the same arc
    /// distance from the apex \[m\].
    profile_error: f64,
    /// Arc length between the last floor nodes either side of the arch \[m\].
    detached: f64,
    /// Thrust from the axial strain of the two segments at the apex \[N\].
    thrust: f64,
}

fn settled(frame: &Frame, seg: f64, half_t: f64, arch: Option<&Arch>) -> Settled {
    let n = &frame.nodes_m;
    let apex = (0..n.len()).max_by(|&i, &j| n[i][1].total_cmp(&n[j][1])).unwrap();
    let on_floor = |k: usize| n[k][1] - half_t < 1e-9;
    let left = (0..apex).rev().find(|&k| on_floor(k)).unwrap();
    let right = (apex..n.len()).find(|&k| on_floor(k)).unwrap();
    let strain = |s: usize| (n[s + 1][0] - n[s][0]).hypot(n[s + 1][1] - n[s][1]) / seg - 1.0;
    let ea = SimParams::default().axial_stiffness_n;
    // The apex need not sit on a node: place it by a parabola through the top three.
    let [zl, zc, zr] = [n[apex - 1][1], n[apex][1], n[apex + 1][1]];
    let s_apex = (apex as f64 + 0.5 * (zl - zr) / (zl - 2.0 * zc + zr)) * seg;
    let profile_error = arch.map_or(0.0, |a| {
        (0..n.len())
            .map(|k| (n[k][1] - half_t - a.height_at((k as f64 * seg - s_apex).abs())).abs())
            .fold(0.0, f64::max)
    });
    Settled {
        excess: seg * (n.len() - 1) as f64 - (n[n.len() - 1][0] - n[0][0]),
        height: n[apex][1] - half_t,
        profile_error,
        detached: (right - left) as f64 * seg,
        thrust: -0.5 * ea * (strain(apex - 1) + strain(apex)),
    }
}

/// How a simulated arch compares with the reference.
struct Comparison {
    /// |H_sim / H_ref − 1|.
    thrust_error: f64,
    /// Largest node height deviation from the reference profile over the reference height.
    profile_error: f64,
    /// Whether the paper's flat-part-only criterion (Eq. 13/14) would let it stand.
    flat_only_holds: bool,
}

/// Runs the default scenario with an `length_cm` strip and checks the settled wrinkle against
/// the reference arch with the same excess length and the weight-on-feet stand criterion.
fn simulated_arch_against_reference(length_cm: f64, segment_mm: f64) -> Comparison {
    let mut sc = Scenario::default();
    sc.strip.segment_length = Mm(segment_mm);
    sc.strip.length = Cm(length_cm);
    let params = SimParams { frame_interval_s: Some(100.0), ..SimParams::default() };
    let r = run(&sc, &params).unwrap();
    let (seg, half_t) = (segment_mm * 1e-3, 0.5 * sc.thickness().m());
    let frame = r.frames().last().unwrap();
    let first = settled(frame, seg, half_t, None);
    let arch = arch_with_excess(first.excess);
    let sim = settled(frame, seg, half_t, Some(&arch));
    let (height, l_e) = (arch.height(), length_cm / 100.0);
    // Foot friction capacity: μ2 × (half the arch's weight on the foot + the flat end).
    let flat = 0.5 * l_e - arch.a;
    let capacity = MU2 * Q * (arch.a + flat);
    let flat_only = MU2 * Q * flat; // the paper's Eq. 13 with the same thrust
    eprintln!(
        "L_e {length_cm} cm, {segment_mm} mm segments: sim excess {:.2} mm, height {:.2} mm, \
         detached {:.1} mm, thrust {:.4} gf, profile error {:.3} mm, slips {:.3}/{:.3} mm, \
         stands {} | reference a {:.2} mm (2a {:.1} mm), height {:.2} mm, H {:.4} gf = {:.2} \
         EI/a², flat end {:.1} mm, foot capacity {:.4} gf (flat part only {:.4} gf)",
        sim.excess * 1e3,
        sim.height * 1e3,
        sim.detached * 1e3,
        sim.thrust / G * 1e3,
        sim.profile_error * 1e3,
        r.outcome.slip_left.0,
        r.outcome.slip_right.0,
        r.outcome.stands,
        arch.a * 1e3,
        2e3 * arch.a,
        height * 1e3,
        arch.thrust / G * 1e3,
        arch.thrust * arch.a * arch.a / EI,
        flat * 1e3,
        capacity / G * 1e3,
        flat_only / G * 1e3,
    );
    // Shape. Halving the segment length changes the simulated peak height by < 1 % (trial.rs)
    // and the test below shows the errors against this reference shrinking at second order
    // (2 → 1 mm: 0.029 → 0.011 mm in profile), so they are the rod's discretisation error:
    // bound the height by 1 % and every node's height by 0.5 % of it (≥ 4× margin at 2 mm; a
    // 5 % error in EI, which moves the profile by 1.4 %, fails this).
    let profile_error = sim.profile_error / height;
    assert!((sim.height / height - 1.0).abs() < 0.01, "{} vs {height}", sim.height);
    assert!(profile_error < 0.005, "{profile_error}");
    // Lift-off: within 2 mm of the foot the reference rises only q a (2 mm)³/(6 EI) ≈ 0.01 mm,
    // below what a 2 mm rod resolves, so the last floor nodes may sit up to a segment inside
    // the reference feet on either side.
    assert!((sim.detached - 2.0 * arch.a).abs() <= 2.0 * seg + 1e-9, "{}", sim.detached);
    // Thrust: the simulator's (from the apex strain, EA = 500 N) is the reference's. 2 %: the
    // shape error enters H ∝ EI/a² about twice; the solver's 1e-9 N residual is 1e-6 of H.
    let thrust_error = (sim.thrust / arch.thrust - 1.0).abs();
    assert!(thrust_error < 0.02, "{} vs {}", sim.thrust, arch.thrust);
    // Stand: the reference foot can hold the thrust iff the simulator says the wrinkle stands
    // (and then the ends barely move: stick, not a slow creep).
    assert!(flat > 0.0, "the arch does not fit in the strip");
    assert_eq!(arch.thrust <= capacity, r.outcome.stands, "{:?}", r.outcome);
    assert!(r.outcome.slip_left.0.max(r.outcome.slip_right.0) < 0.1, "{:?}", r.outcome);
    Comparison { thrust_error, profile_error, flat_only_holds: arch.thrust <= flat_only }
}

#[test]
fn ten_cm_strip_settles_into_the_heavy_elastica_arch_and_stands_on_its_feet() {
    // The paper's criterion says the opposite: the 5 mm flat ends alone cannot hold H.
    assert!(!simulated_arch_against_reference(10.0, 2.0).flat_only_holds);
}

/// The simulator converges to the reference: halving the segment length (2 → 1 mm, 5 s)
/// shrinks both the thrust and the profile error.
#[test]
fn halving_the_segment_length_brings_the_simulated_arch_closer_to_the_reference() {
    let coarse = simulated_arch_against_reference(10.0, 2.0);
    let fine = simulated_arch_against_reference(10.0, 1.0);
    assert!(fine.thrust_error < 0.5 * coarse.thrust_error, "{}", fine.thrust_error);
    assert!(fine.profile_error < 0.5 * coarse.profile_error, "{}", fine.profile_error);
}

/// The 20 cm strip (the default scenario at 2 mm): same arch, and its flat parts alone hold it.
#[test]
fn twenty_cm_strip_settles_into_the_same_arch_and_stands() {
    assert!(simulated_arch_against_reference(20.0, 2.0).flat_only_holds);
}

/// The shortest strip that can hold the arch the wipe makes (L − l = 3 cm of strip taken in),
/// and the shortest over the whole family of arches, against Eq. 15's 14.8 cm.
#[test]
fn weight_on_feet_lets_a_much_shorter_strip_stand_than_eq_15() {
    let spec = Catalogue::embedded().get("handkerchief").unwrap().clone();
    assert_eq!(spec.mu2_floor.0, MU2);
    let f = &spec.fabric;
    let eq15 = required_strip_length(
        f.bending_rigidity,
        spec.mu2_floor,
        f.areal_weight,
        wipinch_mech::units::Cm(6.0),
    )
    .0 / 100.0;
    // Each half of the strip rests its whole weight q L_e/2 on the floor (flat end + foot), so
    // it stands iff H ≤ μ2 q L_e / 2, and the arch must fit: L_e ≥ 2a.
    let need = |a: &Arch| (2.0 * a.a).max(2.0 * a.thrust / (MU2 * Q));
    let wiped = arch_with_excess(0.030);
    let wiped_need = need(&wiped);
    // The whole family: friction governs small arches (H ∝ 1/a²), fit governs large ones.
    let mut family = vec![small_arch()];
    while family.last().unwrap().a < 0.06 {
        let p = *family.last().unwrap();
        family.push(next(&p, p.a * 1.02));
    }
    assert!(family.windows(2).all(|p| p[1].thrust < p[0].thrust), "H falls with a");
    let best = family.iter().min_by(|x, y| need(x).total_cmp(&need(y))).unwrap();
    eprintln!(
        "wiped arch (excess 30 mm): 2a {:.1} mm, H {:.4} gf, needs L_e ≥ {:.1} cm (friction \
         alone {:.1} cm; flat-part-only criterion with this H {:.1} cm) | family minimum L_e \
         {:.1} cm at 2a {:.1} mm, height {:.1} mm, excess {:.1} mm | Eq. 15: {:.1} cm",
        2e3 * wiped.a,
        wiped.thrust / G * 1e3,
        wiped_need * 100.0,
        2.0 * wiped.thrust / (MU2 * Q) * 100.0,
        (2.0 * wiped.a + 2.0 * wiped.thrust / (MU2 * Q)) * 100.0,
        need(best) * 100.0,
        2e3 * best.a,
        best.height() * 1e3,
        best.excess() * 1e3,
        eq15 * 100.0,
    );
    assert!((eq15 - 0.148).abs() < 5e-4, "{eq15}");
    assert!(wiped_need < 0.10 && 0.10 < eq15, "{wiped_need}");
    assert!(need(best) <= wiped_need);
}

/// The other direction of "stands iff the feet hold": on a slippery floor (μ2 = 0.6) no arch of
/// the family that fits in a 10 cm strip (a ≤ 5 cm, H ≥ H(5 cm)) can be held by the whole
/// half strip's weight, so the simulated wrinkle must collapse.
#[test]
fn on_a_floor_too_slippery_for_every_arch_the_ten_cm_wrinkle_collapses() {
    let (mu2, l_e) = (0.6, 0.10);
    let mut a = arch_with_excess(0.030);
    while a.a < 0.5 * l_e {
        a = next(&a, (a.a * 1.02).min(0.5 * l_e));
    }
    // H falls with a (checked along the way in `weight_on_feet_…`): the least μ2 any fitting
    // arch needs is that of the one filling the strip.
    let least_mu2 = 2.0 * a.thrust / (Q * l_e);
    eprintln!("least μ2 for any arch on a 10 cm strip: {least_mu2:.3}");
    assert!(mu2 < least_mu2, "{least_mu2}");
    let o = trial_on_floor(l_e, mu2);
    assert!(o.formed && !o.stands && o.peak_height_after.0 < 1.0, "{o:?}");
}

/// The default trial (2 mm segments) with a strip of `l_e` \[m\] on a floor of friction `mu2`,
/// with pads that do not obstruct the spreading arch (the pad faces only: the strip passes
/// beside the fingertips). Rigid fingertips sit inside the arch as it spreads after the lift
/// starts, and their tops lift it: a different release from the free one these tests compare
/// with the static arch.
fn trial_on_floor(l_e: f64, mu2: f64) -> Outcome {
    let mut sc = Scenario::default();
    sc.fingers.pad_height = Mm(0.0);
    sc.strip.segment_length = Mm(2.0);
    sc.strip.length = Cm::from_m(l_e);
    sc.fabric.mu2_floor = Mu(mu2);
    run_outcome(&sc, &SimParams::default()).unwrap()
}

/// The 10 cm strip's stand/collapse threshold in floor friction. The arch the wipe makes
/// (30 mm of strip taken in) stands on its own weight iff μ2 ≥ μ* = 2H/(q L_e) (the whole half
/// strip's weight on each foot). The simulated trial — press, wipe, release, settle — must
/// collapse a little below μ* and stand a little above it: the release passes through no shape
/// that needs more friction than the settled arch.
#[test]
fn ten_cm_wrinkle_stands_exactly_above_the_static_friction_threshold() {
    let l_e = 0.10;
    let threshold = 2.0 * arch_with_excess(0.030).thrust / (Q * l_e);
    eprintln!("static threshold for the wiped arch on a 10 cm strip: μ2 = {threshold:.4}");
    assert!((0.8..0.95).contains(&threshold), "{threshold}");
    let (below, above) =
        (trial_on_floor(l_e, threshold - 0.02), trial_on_floor(l_e, threshold + 0.02));
    assert!(below.formed && !below.stands, "μ2 = {:.3}: {below:?}", threshold - 0.02);
    assert!(above.formed && above.stands, "μ2 = {:.3}: {above:?}", threshold + 0.02);
}

/// The friction the settled arch needs, as the trial reports it (`floor_mu_needed`, the lighter
/// foot's `|ΣT| / ΣN`), is the reference's static threshold μ* = 2H/(q L_e) of the same arch:
/// to 0.5 % at 2 mm segments and to 0.2 % at 1 mm, on a floor that holds it easily (μ2 = 1.5).
#[test]
fn the_settled_arch_needs_the_reference_floor_friction() {
    let l_e = 0.10;
    let reference = 2.0 * arch_with_excess(0.030).thrust / (Q * l_e);
    for (mm, tol) in [(2.0, 5e-3), (1.0, 2e-3)] {
        let mut sc = Scenario::default();
        sc.fingers.pad_height = Mm(0.0);
        sc.strip.segment_length = Mm(mm);
        sc.strip.length = Cm::from_m(l_e);
        sc.fabric.mu2_floor = Mu(1.5);
        let o = run_outcome(&sc, &SimParams::default()).unwrap();
        let needed = o.floor_mu_needed.expect("a standing arch");
        eprintln!("{mm} mm: the settled arch needs μ2 = {needed:.4} (reference {reference:.4})");
        assert!((needed / reference - 1.0).abs() <= tol, "{mm} mm: {needed} vs {reference}");
    }
}
