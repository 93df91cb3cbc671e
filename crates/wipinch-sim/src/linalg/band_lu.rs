//! A general (non-symmetric) banded matrix with an in-place LU factorisation with partial
//! pivoting, for Newton systems whose Jacobian is not a Hessian (friction forces that follow
//! the normal force, see `solver`).
//!
//! The layout follows LAPACK's `dgbtrf`/`dgbtrs`: row interchanges are applied to the part of
//! the matrix not yet eliminated and recorded, the multipliers stay where they were computed,
//! and the solve applies the interchanges interleaved with the multipliers. With `kl`
//! sub-diagonals and `ku` super-diagonals, U has `kl + ku` super-diagonals after pivoting.

/// The factorisation met a pivot that is zero (or NaN) relative to the matrix: it is
/// numerically singular.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("matrix is numerically singular: pivot {pivot:e} at row {row}")]
pub struct Singular {
    /// Row of the failed pivot.
    pub row: usize,
    /// The pivot value.
    pub pivot: f64,
}

/// A square `n × n` matrix with entries only where `i − kl ≤ j ≤ i + ku`, stored row by row:
/// row `i` holds columns `i − kl ..= i + kl + ku` (the extra `kl` for the fill of pivoting).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BandLu {
    n: usize,
    kl: usize,
    ku: usize,
    data: Vec<f64>,
    piv: Vec<usize>,
    /// After [`BandLu::factor`]: one past the last column of each row of U that may be
    /// nonzero.
    reach: Vec<usize>,
}

impl BandLu {
    /// A zero matrix of size `n` with `kl` sub- and `ku` super-diagonals.
    pub fn zeros(n: usize, kl: usize, ku: usize) -> Self {
        let mut a = Self::default();
        a.reset(n, kl, ku);
        a
    }

    /// Makes `self` the zero matrix of size `n` with `kl` sub- and `ku` super-diagonals,
    /// reusing its storage.
    pub fn reset(&mut self, n: usize, kl: usize, ku: usize) {
        (self.n, self.kl, self.ku) = (n, kl, ku);
        self.data.clear();
        self.data.resize(n * self.width(), 0.0);
        self.piv.clear();
    }

    /// Size of the matrix.
    pub fn n(&self) -> usize {
        self.n
    }

    fn width(&self) -> usize {
        2 * self.kl + self.ku + 1
    }

    fn idx(&self, i: usize, j: usize) -> usize {
        debug_assert!(j + self.kl >= i && j <= i + self.kl + self.ku && i < self.n && j < self.n);
        i * self.width() + (j + self.kl - i)
    }

    /// Adds `v` to entry `(i, j)`.
    ///
    /// # Panics
    /// If `(i, j)` lies outside the band.
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        assert!(
            j + self.kl >= i && j <= i + self.ku && i < self.n && j < self.n,
            "entry ({i}, {j}) outside the band ({} below, {} above) of a {} matrix",
            self.kl,
            self.ku,
            self.n
        );
        let k = self.idx(i, j);
        self.data[k] += v;
    }

    /// The stored row `i`: offset `a` holds column `i − kl + a`, for `a` up to
    /// `2 kl + ku` (the first `kl + ku + 1` are the band before factorisation; the others
    /// must stay zero). Entries before column 0 or past column `n − 1` must stay zero.
    pub fn row_mut(&mut self, i: usize) -> &mut [f64] {
        let w = self.width();
        &mut self.data[i * w..(i + 1) * w]
    }

    /// Factorises in place into `P L U`. Fails at the first pivot whose magnitude is at most
    /// `rel_tol ×` the largest diagonal entry of the matrix.
    ///
    /// Threshold partial pivoting: rows are interchanged only where the diagonal entry is
    /// below [`PIVOT_THRESHOLD`] times the largest entry of its column (LAPACK's rule is a
    /// threshold of 1). Each row's reach (one past its last column that may be nonzero) is
    /// tracked, so rows that no interchange has lengthened are eliminated over their `ku + 1`
    /// columns instead of `kl + ku + 1`.
    pub fn factor(&mut self, rel_tol: f64) -> Result<(), Singular> {
        let (n, kl, ku, w) = (self.n, self.kl, self.ku, self.width());
        let scale = (0..n).fold(0.0_f64, |m, i| m.max(self.data[i * w + kl].abs()));
        let data = &mut self.data;
        self.piv.clear();
        self.reach.clear();
        self.reach.extend((0..n).map(|i| (i + ku + 1).min(n)));
        for i in 0..n {
            // Column j sits at offset j + kl − r of row r: the diagonal of row i at kl.
            let last_row = (i + kl).min(n - 1);
            let mut r = i;
            let mut best = data[i * w + kl].abs();
            for rr in i + 1..=last_row {
                let v = data[rr * w + i + kl - rr].abs();
                if v > best {
                    (r, best) = (rr, v);
                }
            }
            // Threshold pivoting: the diagonal stays the pivot while it is within a factor
            // of the largest entry of its column.
            if r != i && data[i * w + kl].abs() >= PIVOT_THRESHOLD * best {
                (r, best) = (i, data[i * w + kl].abs());
            }
            self.piv.push(r);
            if best.is_nan() || best <= rel_tol * scale {
                return Err(Singular { row: i, pivot: data[r * w + i + kl - r] });
            }
            if r != i {
                let cols = self.reach[i].max(self.reach[r]) - i;
                for t in 0..cols {
                    data.swap(i * w + kl + t, r * w + i + kl - r + t);
                }
                self.reach.swap(i, r);
            }
            let cols = self.reach[i] - i;
            for reach in &mut self.reach[i + 1..=last_row] {
                *reach = (*reach).max(i + cols);
            }
            let (top, below) = data.split_at_mut((i + 1) * w);
            let pivot_row = &top[i * w + kl..i * w + kl + cols];
            if (kl, ku) == (ROD_KL, ROD_KU) && last_row == i + kl {
                let fixed = match cols {
                    7 => Some(eliminate_fixed::<ROD_KL, 7> as fn(&[f64], &mut [f64], usize)),
                    8 => Some(eliminate_fixed::<ROD_KL, 8> as _),
                    9 => Some(eliminate_fixed::<ROD_KL, 9> as _),
                    10 => Some(eliminate_fixed::<ROD_KL, 10> as _),
                    11 => Some(eliminate_fixed::<ROD_KL, 11> as _),
                    12 => Some(eliminate_fixed::<ROD_KL, 12> as _),
                    _ => None,
                };
                if let Some(eliminate) = fixed {
                    eliminate(pivot_row, below, w);
                    continue;
                }
            }
            let inv = 1.0 / pivot_row[0];
            for (rr, row) in (i + 1..=last_row).zip(below.chunks_exact_mut(w)) {
                let off = i + kl - rr;
                let l = row[off] * inv;
                row[off] = l;
                if l != 0.0 {
                    for (x, p) in row[off + 1..off + cols].iter_mut().zip(&pivot_row[1..]) {
                        *x -= l * p;
                    }
                }
            }
        }
        Ok(())
    }

    /// Solves `A x = b` in place with a matrix already factorised by [`BandLu::factor`].
    pub fn solve_factored(&self, b: &mut [f64]) {
        let (n, kl, w) = (self.n, self.kl, self.width());
        debug_assert_eq!(self.piv.len(), n, "factor before solving");
        for i in 0..n {
            if self.piv[i] != i {
                b.swap(i, self.piv[i]);
            }
            let bi = b[i];
            // Row r holds the multiplier of column i at offset i + kl − r.
            let below = &mut b[i + 1..(i + kl + 1).min(n)];
            for (a, x) in below.iter_mut().enumerate() {
                *x -= self.data[(i + 1 + a) * w + kl - 1 - a] * bi;
            }
        }
        for i in (0..n).rev() {
            let cols = self.reach[i] - i;
            let row = &self.data[i * w + kl..i * w + kl + cols];
            let after = &b[i + 1..i + cols];
            let s: f64 = if let (Ok(r), Ok(x)) =
                (<&[f64; ROD_KU]>::try_from(&row[1..]), <&[f64; ROD_KU]>::try_from(after))
            {
                // The usual reach of the rod's band, at a fixed length.
                r.iter().zip(x).map(|(a, x)| a * x).sum()
            } else {
                row[1..].iter().zip(after).map(|(a, x)| a * x).sum()
            };
            b[i] = (b[i] - s) / row[0];
        }
    }
}

/// The least ratio of a pivot to the largest entry of its column that [`BandLu::factor`]
/// accepts without an interchange. 0.1 is UMFPACK's default (`UMFPACK_PIVOT_TOLERANCE`): the
/// growth of the entries stays bounded by `1 + 1/0.1` per elimination step. The step solver's Jacobians (a Hessian and the
/// friction that follows the normal force) needed interchanges in 65 % of the rows with a
/// threshold of 1 and need them in 2 % with 0.1.
pub const PIVOT_THRESHOLD: f64 = 0.1;

/// The band of the friction Jacobian of the step solver: the rod's half-bandwidth below, one
/// more above.
const ROD_KL: usize = crate::rod::BANDWIDTH;
const ROD_KU: usize = crate::rod::BANDWIDTH + 1;

/// One elimination step of [`BandLu::factor`] for a band known at compile time, away from the
/// matrix's last rows: the `KL` rows below the pivot row (`below`, rows of width `w`) lose their
/// entry in the pivot column against the pivot row's `C = KL + KU + 1` entries from the
/// diagonal on.
fn eliminate_fixed<const KL: usize, const C: usize>(
    pivot_row: &[f64],
    below: &mut [f64],
    w: usize,
) {
    let pivot: &[f64; C] = pivot_row.try_into().expect("C entries");
    let inv = 1.0 / pivot[0];
    for (r, row) in below.chunks_exact_mut(w).take(KL).enumerate() {
        // Row i + 1 + r holds the pivot column at offset KL − 1 − r.
        let off = KL - 1 - r;
        let seg: &mut [f64; C] = (&mut row[off..off + C]).try_into().expect("C entries");
        let l = seg[0] * inv;
        seg[0] = l;
        for t in 1..C {
            seg[t] -= l * pivot[t];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::dense_solve;
    use proptest::prelude::*;

    proptest! {
        /// Random band matrices with a weak diagonal (so rows are interchanged) solve like the
        /// dense reference, and the solution satisfies A x = b.
        #[test]
        fn band_lu_matches_dense_solve(
            n in 1usize..30,
            kl in 0usize..6,
            ku in 0usize..7,
            vals in prop::collection::vec(-1.0f64..1.0, 30 * 14),
            rhs in prop::collection::vec(-1.0f64..1.0, 30),
        ) {
            let mut a = BandLu::zeros(n, kl, ku);
            let mut dense = vec![vec![0.0; n]; n];
            for i in 0..n {
                for j in i.saturating_sub(kl)..=(i + ku).min(n - 1) {
                    let mut v = vals[i * 14 + (j + kl - i)];
                    if i == j {
                        v *= 0.1;
                    }
                    a.add(i, j, v);
                    dense[i][j] = v;
                }
            }
            let b = rhs[..n].to_vec();
            let reference = dense_solve(dense.clone(), b.clone());
            // Only well-conditioned draws say something about the banded code.
            let residual = (0..n)
                .map(|i| ((0..n).map(|j| dense[i][j] * reference[j]).sum::<f64>() - b[i]).abs())
                .fold(0.0, f64::max);
            let size = reference.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            prop_assume!(residual < 1e-10 && size < 1e6);
            let mut x = b;
            a.factor(1e-14).unwrap();
            a.solve_factored(&mut x);
            for i in 0..n {
                prop_assert!(
                    (x[i] - reference[i]).abs() <= 1e-9 * (1.0 + size),
                    "{} vs {}", x[i], reference[i]
                );
            }
        }
    }

    #[test]
    fn a_zero_pivot_column_is_singular() {
        let mut a = BandLu::zeros(3, 1, 1);
        a.add(0, 0, 1.0);
        a.add(0, 1, 1.0);
        a.add(1, 0, 1.0);
        a.add(1, 1, 1.0);
        a.add(2, 2, 1.0);
        assert_eq!(a.factor(1e-14).unwrap_err().row, 1);
    }

    /// The diagonal stays the pivot while it is at least a tenth of its column's largest
    /// entry, and only then: [[d, 1], [1, 0]] keeps row 0 for d = 0.5 and interchanges for
    /// d = 0.05; both solve `A x = [1, 2]` (x = [2, 1 − 2d]).
    #[test]
    fn threshold_pivoting_keeps_a_diagonal_within_a_tenth_of_its_column() {
        for (d, interchanged) in [(0.5, false), (0.05, true)] {
            let mut a = BandLu::zeros(2, 1, 1);
            a.add(0, 0, d);
            a.add(0, 1, 1.0);
            a.add(1, 0, 1.0);
            a.factor(1e-14).unwrap();
            assert_eq!(a.piv[0] != 0, interchanged, "d = {d}");
            let mut b = [1.0, 2.0];
            a.solve_factored(&mut b);
            assert!((b[0] - 2.0).abs() < 1e-15 && (b[1] - (1.0 - 2.0 * d)).abs() < 1e-15, "{b:?}");
        }
    }

    #[test]
    fn a_permutation_needs_its_interchanges() {
        // [[0, 1], [1, 0]] x = [2, 3] ⇒ x = [3, 2]: no pivot without an interchange.
        let mut a = BandLu::zeros(2, 1, 1);
        a.add(0, 1, 1.0);
        a.add(1, 0, 1.0);
        a.factor(1e-14).unwrap();
        let mut b = [2.0, 3.0];
        a.solve_factored(&mut b);
        assert_eq!(b, [3.0, 2.0]);
    }
}
