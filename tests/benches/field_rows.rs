//! One evaluation of ROM field rows (value, Jacobian and its rate along qdot), the structure's inner kernel in
//! free flight, at the X-HALE's size: 12 modal coordinates, the 1,312 quartic monomials of the fit, 534 rows (the
//! inertia's mass points) and 934 (with the coupling grids). Synthetic components (the time does not depend on
//! their values). Both cores (the rayon pool) and one. Run: `cargo bench --bench field_rows`; figures quoted in
//! outputs/benchmarks/flight.md.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use flexrom::flight::field_rows::FieldRows;
use flexrom::rom::model::Matrix;
use flexrom::rom::monomials::Monomials;
use std::time::Duration;

fn rows(n: usize) -> (FieldRows, Vec<f64>, Vec<f64>) {
    let m = 12;
    let monomials = Monomials::new(m, 2..=4, 3);
    let mut phi = Matrix::zeros(n, m);
    let mut phi_higher = Matrix::zeros(n, monomials.len());
    for r in 0..n {
        for c in 0..m {
            phi.set(r, c, ((r * m + c) as f64 * 0.37).sin());
        }
        for a in 0..monomials.len() {
            phi_higher.set(r, a, ((r + 3 * a) as f64 * 0.11).cos());
        }
    }
    let all: Vec<usize> = (0..n).collect();
    let fr = FieldRows::from_components(&phi, &phi_higher, &monomials, &all);
    let q = (0..m).map(|p| 0.1 * (1.0 + p as f64).sin()).collect();
    let qd = (0..m).map(|p| 0.2 * (2.0 + p as f64).cos()).collect();
    (fr, q, qd)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("field_rows");
    g.sample_size(20)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_millis(500));
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool");
    for n in [534, 934] {
        let (fr, q, qd) = rows(n);
        g.bench_function(BenchmarkId::new("pool", n), |b| {
            b.iter(|| fr.evaluate(&q, &qd))
        });
        g.bench_function(BenchmarkId::new("one_thread", n), |b| {
            b.iter(|| one.install(|| fr.evaluate(&q, &qd)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
