//! The solution does not depend on the number of threads: element contributions are summed in
//! element order whatever the rayon split.

mod statics_common;

use flexrom::math::Vec3;
use flexrom::statics::{SolverOptions, solve};
use statics_common::*;

#[test]
fn same_bits_with_one_and_several_threads() {
    let n = 300;
    let m = model(&cantilever_deck(n, ""));
    let s = structure(&m);
    let p = 3.0 * EI / (LENGTH * LENGTH);
    let load = point_load(
        &m,
        n as u32 + 1,
        Vec3::new(0.0, 0.2 * p, p),
        Vec3::new(0.1 * p, 0.0, 0.0),
    );
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            solve(
                &s,
                &load,
                &SolverOptions {
                    steps: 4,
                    ..Default::default()
                },
            )
            .expect("converges")
        })
    };
    let a = run(1);
    let b = run(3);
    assert_eq!(a.steps, b.steps, "same convergence history");
    for g in 0..m.grids.len() {
        assert_eq!(a.translations[g], b.translations[g], "grid {g}");
        assert_eq!(a.rotations[g], b.rotations[g], "grid {g}");
    }
}
