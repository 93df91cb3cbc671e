//! The kernels of one Newton iteration on a 201-node strip (the default scenario at 1 mm):
//! elastic energy, gradient, gradient + Hessian, banded LDLᵀ factorisation and solve, and the
//! Woodbury factorisation and solve of the friction Jacobian with four added rows (the
//! default trial adds 0–6, mostly 2–4).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use wipinch_sim::linalg::{Banded, RowUpdate};
use wipinch_sim::rod::{BANDWIDTH, Rod};

fn kernels(c: &mut Criterion) {
    let segments = 200;
    let rod = Rod::uniform(segments, 0.2, 3e-3, 1.3e-7, 500.0);
    let q: Vec<f64> = (0..=segments)
        .flat_map(|k| {
            let s = k as f64 * 1e-3;
            [s, 0.01 * (1.0 - (std::f64::consts::TAU * s / 0.2).cos())]
        })
        .collect();
    let n = q.len();
    let mut grad = vec![0.0; n];
    let mut hess = Banded::zeros(n, BANDWIDTH);
    let mut group = c.benchmark_group("kernels_201_nodes");
    group.bench_function("energy", |b| b.iter(|| rod.elastic_energy(black_box(&q))));
    group.bench_function("gradient", |b| {
        b.iter(|| rod.elastic_derivatives(black_box(&q), &mut grad, None))
    });
    group.bench_function("gradient_hessian", |b| {
        b.iter(|| rod.elastic_derivatives(black_box(&q), &mut grad, Some(&mut hess)))
    });
    for i in 0..n {
        hess.add(i, i, 1e3);
    }
    let assembled = hess.clone();
    let mut factored = hess.clone();
    group.bench_function("factor", |b| {
        b.iter(|| {
            factored.clone_from(&assembled);
            factored.factor_ldlt(1e-14).expect("positive definite")
        })
    });
    let mut x = grad.clone();
    group.bench_function("solve", |b| {
        b.iter(|| {
            x.copy_from_slice(&grad);
            factored.solve_factored(black_box(&mut x))
        })
    });
    // Friction following the normal force at four sliding nodes, two at each foot of an arch:
    // row x_k gains μ times row z_k of the Hessian.
    let mut rows = RowUpdate::default();
    group.bench_function("woodbury_4_rows", |b| {
        b.iter(|| {
            rows.clear(n);
            for k in [40, 41, 160, 161] {
                let z = 2 * k + 1;
                let cols = (z - BANDWIDTH..=(z + BANDWIDTH).min(n - 1))
                    .map(|j| (j, 1.07 * assembled.get(z, j)));
                rows.add_row(2 * k, cols);
            }
            rows.factor(&factored, 1e-14).expect("nonsingular");
            x.copy_from_slice(&grad);
            rows.solve(&factored, black_box(&mut x))
        })
    });
    group.finish();
}

criterion_group!(benches, kernels);
criterion_main!(benches);
