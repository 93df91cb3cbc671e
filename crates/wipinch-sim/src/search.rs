//! A search of a two-parameter grid that visits fewer points than the whole grid: the coarse
//! sub-grid first, then, from each objective's few best coarse points, the neighbours of the
//! path's best point until none of them improves on it. Each point is evaluated once and its
//! value shared by every objective, so several fits over one grid (the folds of a
//! cross-validation) cost little more than one.
//!
//! Each objective walks its own paths: a path's incumbent is the best of the points *it* has
//! visited, never a point another objective brought in. So an objective's result depends on
//! its own ordering alone — a fold's fit cannot depend on the fabric it holds out through the
//! points the in-sample fit visited — and the evaluations, not the choices, are what is shared.
//!
//! What it guarantees, for each objective: its result is the best of the points it visited
//! (the coarse sub-grid among them) under its ordering, and none of the result's eight
//! neighbours on the full grid is better. That is a local optimum of the full grid, not
//! necessarily the global one: an optimum narrower than the coarse stride, away from the basins
//! of the coarse points it starts from, can be missed (the unit tests show one).
//! [`Search::Exhaustive`] evaluates every point and so finds the global optimum.

use std::cmp::Ordering;
use std::collections::{BTreeMap, BTreeSet};

/// A point of the grid by index: `[i, j]`, the i-th value of the first parameter and the j-th
/// of the second.
pub type GridIndex = [usize; 2];

/// How a grid is searched.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Search {
    /// Every point of the grid: the global optimum of each objective, at the full cost.
    Exhaustive,
    /// Every [`COARSE_STRIDE`]-th point along each axis (both ends always included); then, from
    /// each objective's [`STARTS`] best of them, the eight neighbours of the path's best point,
    /// repeated until every path's best has no unvisited neighbour: the best of those local
    /// optima of the full grid (see the module doc).
    #[default]
    CoarseToFine,
}

/// How many of its best coarse points each objective refines, each on its own path: the search
/// ends at the best of their local optima. One start missed a fold's optimum of the hysteretic
/// cross-validation, on a plateau where three coarse points tied within a tenth of a point;
/// three found every fold's (docs/studies/2026-12-24-cross-validation.md).
pub const STARTS: usize = 3;

/// The coarse sub-grid's stride along each axis, in grid steps: every other point. Two is the
/// widest stride whose coarse points are all neighbours of the fine points between them, so the
/// first refinement around a coarse incumbent covers the whole cell it sits in.
pub const COARSE_STRIDE: usize = 2;

/// What a search did: each objective's result and the values of every point it evaluated.
#[derive(Debug, Clone, PartialEq)]
pub struct Found<V> {
    /// The best point of each objective, in the order of the objectives.
    pub best: Vec<GridIndex>,
    /// Every point evaluated, with its value, in index order.
    pub evaluated: BTreeMap<GridIndex, V>,
}

/// Searches the grid of `shape` (points along each axis) for the best point of each of
/// `objectives` orderings. `evaluate` is handed each batch of points not evaluated yet (in
/// index order, never one twice) and returns their values in the same order (a point it gives
/// no value for is skipped); `order(o, a, b)`
/// compares two evaluated points under objective `o` (`Less`: `a` is better) and must be a
/// total order for the result to be unique. The points visited and the results depend only on
/// the values, never on how `evaluate` spreads its work. An empty grid gives no result.
pub fn search<V, E>(
    shape: [usize; 2],
    how: Search,
    objectives: usize,
    mut evaluate: impl FnMut(&[GridIndex]) -> Result<Vec<V>, E>,
    order: impl Fn(usize, (GridIndex, &V), (GridIndex, &V)) -> Ordering,
) -> Result<Found<V>, E> {
    let mut evaluated: BTreeMap<GridIndex, V> = BTreeMap::new();
    if shape[0] == 0 || shape[1] == 0 {
        return Ok(Found { best: Vec::new(), evaluated });
    }
    let first: Vec<GridIndex> = match how {
        Search::Exhaustive => all(shape),
        Search::CoarseToFine => coarse(shape),
    };
    evaluated.extend(first.iter().copied().zip(evaluate(&first)?));
    // The best of `points` under objective `o`, among those evaluated.
    let best_of = |o: usize, points: &mut dyn Iterator<Item = &GridIndex>, ev: &BTreeMap<_, V>| {
        points
            .filter_map(|p| Some((*p, ev.get(p)?)))
            .min_by(|&a, &b| order(o, a, b))
            .map(|(p, _)| p)
    };
    // Each objective's paths: its STARTS best first points, each refined on its own.
    let mut paths: Vec<(usize, BTreeSet<GridIndex>)> = Vec::new();
    if how == Search::CoarseToFine {
        for o in 0..objectives {
            let mut ranked: Vec<GridIndex> = first.clone();
            ranked.sort_by(|a, b| order(o, (*a, &evaluated[a]), (*b, &evaluated[b])));
            paths.extend(ranked.into_iter().take(STARTS).map(|p| (o, BTreeSet::from([p]))));
        }
    }
    loop {
        let mut next: Vec<GridIndex> = Vec::new();
        for (o, seen) in &mut paths {
            if let Some(p) = best_of(*o, &mut seen.iter(), &evaluated) {
                next.extend(neighbours(shape, p).filter(|&q| seen.insert(q)));
            }
        }
        next.sort_unstable();
        next.dedup();
        next.retain(|p| !evaluated.contains_key(p));
        if !next.is_empty() {
            let values = evaluate(&next)?;
            evaluated.extend(next.iter().copied().zip(values));
            continue;
        }
        // No path has a new point to evaluate; a path that took in points evaluated by another
        // may still move, so stop only when every path's best has all its neighbours.
        let settled = paths.iter().all(|(o, seen)| {
            best_of(*o, &mut seen.iter(), &evaluated)
                .is_none_or(|p| neighbours(shape, p).all(|q| seen.contains(&q)))
        });
        if settled {
            break;
        }
    }
    let best = (0..objectives)
        .filter_map(|o| {
            let mine = paths.iter().filter(|(k, _)| *k == o).flat_map(|(_, seen)| seen);
            best_of(o, &mut first.iter().chain(mine), &evaluated)
        })
        .collect();
    Ok(Found { best, evaluated })
}

/// Every point of the grid, in index order.
fn all(shape: [usize; 2]) -> Vec<GridIndex> {
    (0..shape[0]).flat_map(|i| (0..shape[1]).map(move |j| [i, j])).collect()
}

/// The indices `0, COARSE_STRIDE, 2·COARSE_STRIDE, …` along an axis of `n` points, and the
/// last one, so the coarse sub-grid spans the whole range.
fn coarse_axis(n: usize) -> Vec<usize> {
    let mut v: Vec<usize> = (0..n).step_by(COARSE_STRIDE).collect();
    if n > 0 && v.last() != Some(&(n - 1)) {
        v.push(n - 1);
    }
    v
}

/// The coarse sub-grid, in index order.
fn coarse(shape: [usize; 2]) -> Vec<GridIndex> {
    let js = coarse_axis(shape[1]);
    coarse_axis(shape[0]).into_iter().flat_map(|i| js.iter().map(move |&j| [i, j])).collect()
}

/// The up to eight points next to `p` on the grid (sides and diagonals).
fn neighbours(shape: [usize; 2], p: GridIndex) -> impl Iterator<Item = GridIndex> {
    let near = |k: usize, n: usize| k.saturating_sub(1)..=(k + 1).min(n - 1);
    near(p[0], shape[0])
        .flat_map(move |i| near(p[1], shape[1]).map(move |j| [i, j]))
        .filter(move |&q| q != p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::convert::Infallible;

    /// Runs `how` on `f` (smaller is better, ties to the smaller index), counting evaluations.
    fn minimise(shape: [usize; 2], how: Search, f: &dyn Fn(GridIndex) -> f64) -> Found<f64> {
        search(
            shape,
            how,
            1,
            |batch| Ok::<_, Infallible>(batch.iter().map(|&p| f(p)).collect()),
            |_, a, b| a.1.total_cmp(b.1).then(a.0.cmp(&b.0)),
        )
        .unwrap_or_else(|never| match never {})
    }

    /// The grid of the hysteretic calibration: 11 ratios × 5 hysteresis values.
    const SHAPE: [usize; 2] = [11, 5];

    /// A smooth bowl whose minimum lies between coarse points: found, at a fraction of the grid.
    #[test]
    fn finds_a_bowls_minimum_between_coarse_points() {
        let bowl = |p: GridIndex| {
            (p[0] as f64 - 7.0).powi(2) + 2.0 * (p[1] as f64 - 3.0).powi(2) + 0.3 * p[0] as f64
        };
        let found = minimise(SHAPE, Search::CoarseToFine, &bowl);
        assert_eq!(found.best, vec![[7, 3]]);
        // 18 coarse points and the neighbours along three paths: 33 of the 55.
        assert_eq!(found.evaluated.len(), 33);
        assert_eq!(minimise(SHAPE, Search::Exhaustive, &bowl).best, vec![[7, 3]]);
    }

    /// A descent from one corner stops in a shallow dip near it; the coarse sub-grid sees the
    /// deeper valley across the grid and the search ends there, at the global minimum.
    #[test]
    fn the_coarse_start_escapes_a_dip_a_greedy_descent_stops_in() {
        let f = |p: GridIndex| match p {
            [1, 1] => -1.0,
            [8, 3] => -10.0,
            [i, j] if (7..=9).contains(&i) && (2..=4).contains(&j) => -5.0,
            [i, j] => (i + j) as f64,
        };
        // A steepest descent over the eight neighbours from [0, 0] ends at [1, 1].
        let mut at = [0, 0];
        while let Some(q) = neighbours(SHAPE, at)
            .filter(|&q| f(q) < f(at))
            .min_by(|&a, &b| f(a).total_cmp(&f(b)).then(a.cmp(&b)))
        {
            at = q;
        }
        assert_eq!(at, [1, 1]);
        assert_eq!(minimise(SHAPE, Search::CoarseToFine, &f).best, vec![[8, 3]]);
    }

    /// What the search does not guarantee: a one-point optimum between coarse points whose
    /// neighbours are no better than elsewhere is missed. The result is then a local optimum
    /// (no neighbour better, best of all evaluated), and only the exhaustive grid finds it.
    #[test]
    fn a_needle_between_coarse_points_is_missed_and_the_result_is_a_local_optimum() {
        let f = |p: GridIndex| match p {
            [5, 1] => -100.0,
            [i, j] => i as f64 + (j as f64 - 4.0).abs(),
        };
        let found = minimise(SHAPE, Search::CoarseToFine, &f);
        assert_eq!(found.best, vec![[0, 4]]);
        assert!(!found.evaluated.contains_key(&[5, 1]));
        let best = found.best[0];
        assert!(
            neighbours(SHAPE, best).all(|q| found.evaluated.contains_key(&q) && f(q) > f(best))
        );
        assert!(found.evaluated.values().all(|&v| v >= f(best)));
        let full = minimise(SHAPE, Search::Exhaustive, &f);
        assert_eq!(full.best, vec![[5, 1]]);
        assert_eq!(full.evaluated.len(), 55);
    }

    /// Several objectives share one set of evaluations: no point is evaluated twice, and each
    /// objective gets its own optimum.
    #[test]
    fn objectives_share_evaluations() {
        let targets = [[2, 1], [9, 4], [2, 1]];
        let mut calls = Vec::new();
        let found = search(
            SHAPE,
            Search::CoarseToFine,
            targets.len(),
            |batch| {
                calls.extend_from_slice(batch);
                Ok::<_, Infallible>(batch.to_vec())
            },
            |o, a, b| {
                let d = |p: GridIndex| p[0].abs_diff(targets[o][0]) + p[1].abs_diff(targets[o][1]);
                d(*a.1).cmp(&d(*b.1)).then(a.0.cmp(&b.0))
            },
        )
        .unwrap_or_else(|never: Infallible| match never {});
        assert_eq!(found.best, targets.to_vec());
        let mut unique = calls.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), calls.len());
        assert_eq!(found.evaluated.len(), calls.len());
    }

    /// An objective's result is the best of the points it visited itself: a better point that
    /// only another objective's path reached is evaluated once, shared, but not taken.
    #[test]
    fn an_objective_does_not_take_a_point_only_another_visited() {
        // Objective 0: a dip at [2, 2] (coarse) and a deeper one at [7, 1], next to no coarse
        // point that objective 0 would refine. Objective 1 is drawn to [8, 0] and so visits
        // [7, 1].
        let f0 = |p: GridIndex| match p {
            [7, 1] => -10.0,
            [2, 2] => -1.0,
            _ => 0.0,
        };
        let f1 = |p: GridIndex| (p[0].abs_diff(8) + p[1]) as f64;
        let fs: [&dyn Fn(GridIndex) -> f64; 2] = [&f0, &f1];
        let found = search(
            SHAPE,
            Search::CoarseToFine,
            2,
            |batch| Ok::<_, Infallible>(batch.to_vec()),
            |o, a, b| fs[o](*a.1).total_cmp(&fs[o](*b.1)).then(a.0.cmp(&b.0)),
        )
        .unwrap_or_else(|never| match never {});
        assert!(found.evaluated.contains_key(&[7, 1]));
        assert_eq!(found.best, vec![[2, 2], [8, 0]]);
        // Alone, objective 0 finds the same.
        assert_eq!(minimise(SHAPE, Search::CoarseToFine, &f0).best, vec![[2, 2]]);
    }

    /// A one-row grid (the kinetic model: μk/μs alone) and degenerate shapes.
    #[test]
    fn one_axis_and_empty_grids() {
        let f = |p: GridIndex| (p[0] as f64 - 3.0).abs();
        let found = minimise([11, 1], Search::CoarseToFine, &f);
        assert_eq!(found.best, vec![[3, 0]]);
        assert_eq!(found.evaluated.len(), 9);
        assert_eq!(minimise([1, 1], Search::CoarseToFine, &f).best, vec![[0, 0]]);
        assert!(minimise([0, 5], Search::CoarseToFine, &f).best.is_empty());
        assert_eq!(coarse_axis(4), vec![0, 2, 3]);
        assert_eq!(coarse_axis(1), vec![0]);
    }
}
