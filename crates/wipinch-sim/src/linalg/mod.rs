//! Linear algebra for the step solver: a symmetric banded matrix with its LDLᵀ factorisation,
//! and the same with a few rows added to it (solved by Sherman–Morrison–Woodbury).

pub mod banded;
pub mod row_update;

pub use banded::{Banded, NotPositiveDefinite};
pub use row_update::{RowUpdate, Singular};

/// Dense Gaussian elimination with partial pivoting: the independent reference the banded
/// solvers are tested against.
#[cfg(test)]
pub(crate) fn dense_solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for c in 0..n {
        let piv = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs())).unwrap();
        a.swap(c, piv);
        b.swap(c, piv);
        for r in c + 1..n {
            let f = a[r][c] / a[c][c];
            for k in c..n {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    x
}
