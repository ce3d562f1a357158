//! Dense symmetric eigen-problems through faer (sequential: no thread pool inside a job).

use crate::error::{Error, Result};
use faer::{Mat, Side};

/// Eigen-decomposition of a dense symmetric matrix given row-major (`n x n`).
/// Returns eigenvalues in non-decreasing order and the eigenvectors as columns
/// (`vectors[k]` is the k-th eigenvector, unit Euclidean norm).
pub fn symmetric_eigen(n: usize, a: &[f64]) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
    let m = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (a[i * n + j] + a[j * n + i]));
    let evd = m
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| Error::numerical("dense symmetric eigen-solver", format!("{e:?}")))?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let values = (0..n).map(|k| s[k]).collect();
    let vectors = (0..n)
        .map(|k| (0..n).map(|i| u[(i, k)]).collect())
        .collect();
    Ok((values, vectors))
}

/// Generalized symmetric-definite eigen-problem `K x = lambda M x` (dense, row-major).
/// `M` must be positive definite. Eigenvectors are mass-normalised (`x^T M x = 1`),
/// eigenvalues sorted in non-decreasing order.
pub fn generalized_eigen(n: usize, k: &[f64], m: &[f64]) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
    let mm = Mat::<f64>::from_fn(n, n, |i, j| m[i * n + j]);
    let llt = mm
        .llt(Side::Lower)
        .map_err(|e| Error::numerical("dense mass Cholesky", format!("{e:?}")))?;
    let l = llt.L();
    // A = L^-1 K L^-T, computed column by column with triangular solves written out.
    let lower = |i: usize, j: usize| l[(i, j)];
    let solve_l = |b: &mut [f64]| {
        for i in 0..n {
            let mut s = b[i];
            for j in 0..i {
                s -= lower(i, j) * b[j];
            }
            b[i] = s / lower(i, i);
        }
    };
    let solve_lt = |b: &mut [f64]| {
        for i in (0..n).rev() {
            let mut s = b[i];
            for j in i + 1..n {
                s -= lower(j, i) * b[j];
            }
            b[i] = s / lower(i, i);
        }
    };
    // B = L^-1 K (columns of K are rows by symmetry)
    let mut b = vec![0.0; n * n]; // column-major: b[c * n + r]
    for c in 0..n {
        let col = &mut b[c * n..(c + 1) * n];
        for r in 0..n {
            col[r] = k[r * n + c];
        }
        solve_l(col);
    }
    // A = B L^-T  <=>  A^T = L^-1 B^T ; A symmetric, so solve rows of B.
    let mut a = vec![0.0; n * n];
    let mut row = vec![0.0; n];
    for r in 0..n {
        for c in 0..n {
            row[c] = b[c * n + r];
        }
        solve_l(&mut row);
        for c in 0..n {
            a[r * n + c] = row[c];
        }
    }
    let (values, vectors) = symmetric_eigen(n, &a)?;
    let vectors = vectors
        .into_iter()
        .map(|mut y| {
            solve_lt(&mut y);
            y
        })
        .collect();
    Ok((values, vectors))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generalized_two_by_two() {
        // K = diag(2, 8), M = diag(1, 2): lambda = 2, 4
        let k = [2.0, 0.0, 0.0, 8.0];
        let m = [1.0, 0.0, 0.0, 2.0];
        let (v, x) = generalized_eigen(2, &k, &m).unwrap();
        assert!((v[0] - 2.0).abs() < 1e-12 && (v[1] - 4.0).abs() < 1e-12);
        // mass normalisation of the second vector: 2 x1^2 = 1
        assert!((2.0 * x[1][1] * x[1][1] - 1.0).abs() < 1e-12);
    }
}
