//! Does a trial's verdict hold under refinement? A verdict counts only once it converges with
//! finer segments and smaller steps, so [`check_convergence`] runs the trial twice more: with
//! half its segment length, and with half its largest time step and half its pad lift per
//! release step (the two step limits of [`SimParams`]). The verdict has converged when all
//! three runs agree on whether the wrinkle formed and whether it stands.
//!
//! This is a check, not a proof: a marginal trial (near its μ2 threshold) can agree at three
//! resolutions and change at a fourth (`tests/it/convergence.rs` pins one such short wipe;
//! `docs/studies/2026-12-18-elastic-threshold-convergence.md` says where else the verdict moves).

use crate::{Outcome, Phase, Scenario, SimParams, run_outcome};
use serde::{Deserialize, Serialize};
use wipinch_mech::units::{Mm, Seconds};

/// How a run of a convergence check is resolved, relative to the trial as given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Refinement {
    /// The trial as given.
    AsGiven,
    /// Half the segment length.
    HalfSegments,
    /// Half the largest time step and half the pad lift per release step.
    HalfSteps,
}

impl std::fmt::Display for Refinement {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::AsGiven => "as given",
            Self::HalfSegments => "half segments",
            Self::HalfSteps => "half steps",
        })
    }
}

/// One run of a convergence check: its resolution and its verdict, or why it has none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckRun {
    /// How this run is refined.
    pub refinement: Refinement,
    /// Its segment length.
    #[serde(rename = "segment_length_mm")]
    pub segment_length: Mm,
    /// Its largest time step.
    #[serde(rename = "max_step_s")]
    pub max_step: Seconds,
    /// Its largest pad lift per release step.
    #[serde(rename = "release_lift_per_step_mm")]
    pub release_lift_per_step: Mm,
    /// The verdict, `None` when the run failed.
    pub verdict: Option<Verdict>,
    /// Why the run failed (the simulator's message), `None` when it ran.
    pub error: Option<String>,
}

/// The part of an [`Outcome`] a convergence check compares, and what it shows beside it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Verdict {
    /// [`Outcome::formed`].
    pub formed: bool,
    /// [`Outcome::stands`].
    pub stands: bool,
    /// [`Outcome::peak_height_after`].
    #[serde(rename = "peak_height_after_mm")]
    pub peak_height_after: Mm,
    /// [`Outcome::collapse_phase`].
    pub collapse_phase: Option<Phase>,
    /// [`Outcome::floor_mu_needed`]: a continuous measure beside the yes/no verdict.
    pub floor_mu_needed: Option<f64>,
}

impl From<&Outcome> for Verdict {
    fn from(o: &Outcome) -> Self {
        Self {
            formed: o.formed,
            stands: o.stands,
            peak_height_after: o.peak_height_after,
            collapse_phase: o.collapse_phase,
            floor_mu_needed: o.floor_mu_needed,
        }
    }
}

/// The result of [`check_convergence`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConvergenceCheck {
    /// Every run ran and all agree on `formed` and `stands`.
    pub converged: bool,
    /// The trial as given first, then the refined ones.
    pub runs: Vec<CheckRun>,
}

impl ConvergenceCheck {
    /// The check of `runs`: converged when every run has a verdict and all agree on `formed`
    /// and `stands`.
    pub fn of(runs: Vec<CheckRun>) -> Self {
        let verdicts: Option<Vec<(bool, bool)>> =
            runs.iter().map(|r| r.verdict.map(|v| (v.formed, v.stands))).collect();
        let converged = verdicts.is_some_and(|v| v.windows(2).all(|w| w[0] == w[1]));
        Self { converged, runs }
    }
}

/// The scenario and tunables of the run `refinement` of the trial (`scenario`, `params`).
pub fn refined(
    scenario: &Scenario,
    params: &SimParams,
    refinement: Refinement,
) -> (Scenario, SimParams) {
    let (mut sc, mut p) = (scenario.clone(), params.clone());
    match refinement {
        Refinement::AsGiven => {}
        Refinement::HalfSegments => sc.strip.segment_length = Mm(sc.strip.segment_length.0 / 2.0),
        Refinement::HalfSteps => {
            p.max_step_s /= 2.0;
            p.release_lift_per_step = Mm(p.release_lift_per_step.0 / 2.0);
        }
    }
    (sc, p)
}

/// Checks the verdict `given` of the trial (`scenario`, `params`) against the same trial with
/// half the segment length and with half the step limits. The two refined runs go on two
/// threads (each is deterministic, so the result does not depend on them).
pub fn check_convergence(
    scenario: &Scenario,
    params: &SimParams,
    given: &Outcome,
) -> ConvergenceCheck {
    let record =
        |refinement, sc: &Scenario, p: &SimParams, result: Result<Verdict, String>| CheckRun {
            refinement,
            segment_length: sc.strip.segment_length,
            max_step: Seconds(p.max_step_s),
            release_lift_per_step: p.release_lift_per_step,
            verdict: result.as_ref().ok().copied(),
            error: result.err(),
        };
    let refine = |refinement| {
        let (sc, p) = refined(scenario, params, refinement);
        let result = run_outcome(&sc, &p).map(|o| Verdict::from(&o)).map_err(|e| e.to_string());
        record(refinement, &sc, &p, result)
    };
    let (segments, steps) = std::thread::scope(|s| {
        let segments = s.spawn(|| refine(Refinement::HalfSegments));
        let steps = refine(Refinement::HalfSteps);
        // A panic in the other thread (a bug) is that run's failure, not the caller's.
        let segments = segments.join().unwrap_or_else(|_| {
            let (sc, p) = refined(scenario, params, Refinement::HalfSegments);
            record(Refinement::HalfSegments, &sc, &p, Err("the refined run panicked".into()))
        });
        (segments, steps)
    });
    let as_given = record(Refinement::AsGiven, scenario, params, Ok(Verdict::from(given)));
    ConvergenceCheck::of(vec![as_given, segments, steps])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_run(verdict: Option<(bool, bool)>) -> CheckRun {
        CheckRun {
            refinement: Refinement::AsGiven,
            segment_length: Mm(1.0),
            max_step: Seconds(0.1),
            release_lift_per_step: Mm(0.2),
            verdict: verdict.map(|(formed, stands)| Verdict {
                formed,
                stands,
                peak_height_after: Mm(10.0),
                collapse_phase: None,
                floor_mu_needed: None,
            }),
            error: verdict.is_none().then(|| "failed".into()),
        }
    }

    #[test]
    fn converged_only_when_every_run_ran_and_all_agree() {
        let of = |v: &[Option<(bool, bool)>]| {
            ConvergenceCheck::of(v.iter().map(|&v| check_run(v)).collect()).converged
        };
        let (stands, collapses, flat) =
            (Some((true, true)), Some((true, false)), Some((false, false)));
        assert!(of(&[stands, stands, stands]));
        assert!(of(&[collapses, collapses, collapses]));
        assert!(!of(&[stands, collapses, stands]));
        assert!(!of(&[stands, stands, collapses]));
        assert!(!of(&[collapses, flat, collapses]));
        assert!(!of(&[stands, None, stands]));
    }

    #[test]
    fn refinements_halve_what_they_name_and_nothing_else() {
        let (sc, p) = (Scenario::default(), SimParams::default());
        assert_eq!(refined(&sc, &p, Refinement::AsGiven), (sc.clone(), p.clone()));
        let (s2, p2) = refined(&sc, &p, Refinement::HalfSegments);
        assert_eq!(s2.strip.segment_length.0, sc.strip.segment_length.0 / 2.0);
        assert_eq!(p2, p);
        let (s3, p3) = refined(&sc, &p, Refinement::HalfSteps);
        assert_eq!(s3, sc);
        assert_eq!(p3.max_step_s, p.max_step_s / 2.0);
        assert_eq!(p3.release_lift_per_step.0, p.release_lift_per_step.0 / 2.0);
        assert_eq!(
            SimParams {
                max_step_s: p.max_step_s,
                release_lift_per_step: p.release_lift_per_step,
                ..p3
            },
            p
        );
    }
}
