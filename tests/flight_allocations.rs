//! Allocations in the work of a time step: the inertia terms (evaluated at every Runge-Kutta stage), the wake's
//! far-field tree (built every step) and the far-field sums (several per step) must not allocate per mass point,
//! per block of wake rings or per group of target points. Counted by this test binary's global allocator; the
//! checks run in one test so that no other test allocates meanwhile.
//!
//! Bounds: the counts must not grow with the problem size (the same count for 10 and 80 wake rows, for 64 and
//! 2,048 target points), and one inertia evaluation stays below the number of mass points of the fixture. Before
//! these were kept to, an evaluation made about eight allocations per mass point (352 for the 42 of this fixture), the tree some per growth of each of
//! its arrays (about 1,700 per step of the X-HALE) and the sums one work space per parallel task.

use flexrom::aero::far_field::{RingTree, add_velocities};
use flexrom::aero::wake::SurfaceWake;
use flexrom::flight::FreeFlexibleBody;
use flexrom::math::Vec3;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

mod rom_common;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by `f` (after one call to warm up thread pools and per-thread work spaces).
fn allocations<T>(mut f: impl FnMut() -> T) -> usize {
    std::hint::black_box(f());
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    std::hint::black_box(f());
    ALLOCATIONS.load(Ordering::SeqCst) - before
}

/// A flat wake of `rows` ring rows and `n_span` rings per row, circulation varying along the span.
fn wake(rows: usize, n_span: usize) -> SurfaceWake {
    let points = (0..=rows)
        .flat_map(|k| (0..=n_span).map(move |j| Vec3::new(0.1 * k as f64, 0.125 * j as f64, 0.0)))
        .collect();
    let gamma = (0..rows)
        .flat_map(|_| (0..n_span).map(|j| 1.0 + 0.1 * j as f64))
        .collect();
    SurfaceWake {
        n_span,
        points,
        gamma,
    }
}

#[test]
fn step_work_does_not_allocate_per_point_block_or_group() {
    // inertia terms of a ROM with CONM2s (rotary inertia) and lumped beam masses
    let model = rom_common::cantilever_with_masses();
    let rom = rom_common::cantilever_with_masses_rom(&model, 4);
    let body = FreeFlexibleBody::new(&rom);
    let inertia = body.inertia();
    let points = inertia.masses().len();
    let w: Vec<f64> = (0..inertia.dofs())
        .map(|i| 0.1 * (i as f64 + 1.0))
        .collect();
    let q = [0.01, -0.02, 0.005, 0.001];
    let terms = allocations(|| inertia.terms(&w, &q));
    println!("inertia terms: {terms} allocations for {points} mass points");
    assert!(
        terms < points,
        "one evaluation of the inertia terms made {terms} allocations for {points} mass points"
    );

    // the wake tree: the same allocations for 10 and 80 ring rows of 4 surfaces
    let tree_allocations = |rows: usize| {
        let wakes: Vec<SurfaceWake> = (0..4).map(|_| wake(rows, 24)).collect();
        allocations(|| RingTree::of_wakes(&wakes, 1))
    };
    let (short, long) = (tree_allocations(10), tree_allocations(80));
    println!("wake tree: {short} allocations for 10 rows, {long} for 80");
    assert_eq!(
        short, long,
        "the wake tree's allocations grow with its rings"
    );

    // far-field sums: the same allocations for 64 and 2,048 target points
    let wakes = [wake(80, 24)];
    let tree = RingTree::of_wakes(&wakes, 1);
    let sum_allocations = |n: usize| {
        let targets: Vec<Vec3> = (0..n)
            .map(|i| Vec3::new(-0.5 + 0.01 * (i % 64) as f64, 0.05 * (i / 64) as f64, 0.02))
            .collect();
        let mut out = vec![Vec3::zeros(); n];
        allocations(|| add_velocities(&[&tree], &targets, 1e-6, 0.25, &mut out))
    };
    let (few, many) = (sum_allocations(64), sum_allocations(2048));
    println!("far-field sums: {few} allocations for 64 points, {many} for 2,048");
    assert!(
        many <= few + 2,
        "the far-field sums' allocations grow with the target points: {few} for 64, {many} for 2,048"
    );
}
