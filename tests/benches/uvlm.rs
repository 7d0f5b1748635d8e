//! Time per UVLM step vs bound panels and wake length (prescribed wake, rigid wing: the factorization is
//! reused, so a step is O(N (N + N_wake))). Run: `cargo bench --bench uvlm`; results in outputs/benchmarks/uvlm.md.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use flexrom::aero::geometry::{Spacing, SurfaceSpec};
use flexrom::aero::{SolverSettings, SurfaceState, UniformFlow, UvlmSolver};
use flexrom::math::Vec3;
use std::time::Duration;

/// A flat rectangular wing, chord 1 m, span `n_span / n_chord * 1` chords scaled so panels are square-ish.
fn setup(
    n_chord: usize,
    n_span: usize,
    wake_rows: usize,
) -> (UvlmSolver, SurfaceState, UniformFlow, f64) {
    let span = 10.0;
    let spec = SurfaceSpec::rectangular("wing", 1.0, span, n_chord, n_span, Spacing::Uniform);
    let state = SurfaceState {
        surfaces: vec![spec.grid(0.0)],
    };
    let settings = SolverSettings {
        max_wake_rows: wake_rows.max(1),
        ..Default::default()
    };
    let mut solver = UvlmSolver::new(&state, settings, 0.0).expect("solver");
    let a = 5f64.to_radians();
    let air = UniformFlow(Vec3::new(10.0 * a.cos(), 0.0, 10.0 * a.sin()));
    let dt = 1.0 / n_chord as f64 / 10.0;
    for _ in 0..wake_rows {
        solver.step(&state, &air, dt).expect("step");
    }
    (solver, state, air, dt)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("uvlm_step");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_millis(500));
    for &(nc, ns, rows) in &[
        (5, 50, 20),
        (5, 50, 100),
        (10, 100, 0),
        (10, 100, 10),
        (10, 100, 50),
        (10, 100, 200),
        (10, 200, 100),
        (20, 200, 100),
    ] {
        let (mut solver, state, air, dt) = setup(nc, ns, rows);
        let id = BenchmarkId::from_parameter(format!("{}panels_{}wake", nc * ns, rows * ns));
        g.bench_function(id, |b| {
            b.iter(|| solver.step(&state, &air, dt).expect("step"))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
