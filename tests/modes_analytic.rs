//! Normal modes and linear statics of beam models against closed-form solutions: uniform
//! cantilever and free-free beams along a skewed 3-D direction (both bending planes, torsion,
//! axial), the static tip deflection, rigid links carrying masses, and the normalization of the
//! mode shapes. Every deck is written here as BDF text and read through the library.

use faer::linalg::solvers::SolveCore;
use faer::{Conj, Mat, Side};
use flexrom::fe::assembly::{LinearSystem, assemble, expand_linear, load_vector};
use flexrom::fe::beam::MassKind;
use flexrom::fe::modes::{Modes, lowest_modes};
use flexrom::fe::structure::{Structure, StructureOptions};
use flexrom::math::{Mat3, Vec3};
use flexrom::model::{GridId, Model};
use std::f64::consts::PI;
use std::fmt::Write;

/// beta_n L of the clamped-free Euler-Bernoulli beam.
const CANTILEVER_BL: [f64; 4] = [1.875104, 4.694091, 7.854757, 10.995541];
/// beta_n L of the free-free Euler-Bernoulli beam (first two elastic roots).
const FREE_FREE_BL: [f64; 2] = [4.730041, 7.853205];

// Beam data (SI). I1 != I2 by a factor 2.5 so that the two bending planes have distinct
// frequencies; J is unrelated to I1 + I2 so that a mix-up of J and the polar inertia shows.
const L: f64 = 2.0;
const NEL: usize = 20;
const E: f64 = 7.0e10;
const NU: f64 = 0.3;
const RHO: f64 = 2700.0;
const AREA: f64 = 1.0e-3;
const I1: f64 = 3.0e-8;
const I2: f64 = 1.2e-8;
const J: f64 = 2.0e-8;

fn g_modulus() -> f64 {
    E / (2.0 * (1.0 + NU))
}

/// A real number as a BDF field (always with a decimal point).
fn r(x: f64) -> String {
    format!("{x:.15e}")
}

fn model(text: &str) -> Model {
    let deck = flexrom::bdf::parse_str(text, "test.bdf").expect("deck parses");
    Model::from_deck(&deck).expect("model builds")
}

/// Axis of the skewed beam and the orientation vector (neither aligned with a basic axis).
fn axis() -> Vec3 {
    Vec3::new(1.0, 2.0, 3.0).normalize()
}
fn orientation() -> Vec3 {
    Vec3::new(0.3, -1.0, 0.45)
}

/// Element frame expected from the Nastran definition: x along the beam, v in the x-y plane.
fn element_axes() -> [Vec3; 3] {
    let ex = axis();
    let ez = ex.cross(&orientation()).normalize();
    let ey = ez.cross(&ex);
    [ex, ey, ez]
}

/// Axes (columns, basic) of the CORD2R system 7 that the beam grids use as CD frame: origin A,
/// z towards B, x-z plane through C.
fn cd_frame() -> Mat3 {
    let a = Vec3::new(0.5, -0.2, 0.1);
    let b = Vec3::new(0.7, -0.5, 1.1);
    let c = Vec3::new(1.5, 0.2, 0.2);
    let ez = (b - a).normalize();
    let ex = ((c - a) - ez * (c - a).dot(&ez)).normalize();
    Mat3::from_columns(&[ex, ez.cross(&ex), ez])
}

/// A straight beam of `NEL` elements along the skewed axis, grids 1..=NEL+1 (grid 1 at the
/// origin), every grid with its displacements in a rotated CORD2R system 7, with `prop`
/// the property card(s) (id 1, material 1). `extra` is appended.
fn skewed_beam(card: &str, prop: &str, extra: &str) -> String {
    let mut t = String::new();
    // System 7: origin off the beam, z towards (0.2,-0.3,1), x-z plane through (1,0.4,0.1).
    t.push_str("CORD2R,7,,0.5,-0.2,0.1,0.7,-0.5,1.1\n,1.5,0.2,0.2\n");
    let d = axis();
    for i in 0..=NEL {
        let x = d * (L * i as f64 / NEL as f64);
        writeln!(
            t,
            "GRID,{},,{:.16e},{:.16e},{:.16e},7",
            i + 1,
            x.x,
            x.y,
            x.z
        )
        .unwrap();
    }
    // Nastran reads the orientation vector in the displacement system of grid A (OFFT "GGG").
    let v = cd_frame().transpose() * orientation();
    for i in 0..NEL {
        writeln!(
            t,
            "{card},{},1,{},{},{},{},{}",
            i + 1,
            i + 1,
            i + 2,
            r(v.x),
            r(v.y),
            r(v.z)
        )
        .unwrap();
    }
    t.push_str(prop);
    writeln!(t, "MAT1,1,{},,{},{}", r(E), r(NU), r(RHO)).unwrap();
    t.push_str(extra);
    t
}

/// PBAR without shear factors: a shear-rigid (Euler-Bernoulli) bar.
fn pbar() -> String {
    format!("PBAR,1,1,{},{},{},{}\n", r(AREA), r(I1), r(I2), r(J))
}

/// PBEAM with K1 = K2 = 0 (shear-rigid) in the footer after the stress-point line.
fn pbeam_shear_rigid() -> String {
    format!(
        "PBEAM,1,1,{},{},{},0.,{},0.\n,0.,0.,0.,0.,0.,0.,0.,0.\n,0.,0.\n",
        r(AREA),
        r(I1),
        r(I2),
        r(J)
    )
}

struct Solved<'m> {
    s: Structure<'m>,
    sys: LinearSystem,
    modes: Modes,
}

fn solve_modes(m: &Model, spc: Option<u32>, mass: MassKind, n: usize) -> Solved<'_> {
    let s = Structure::new(m, StructureOptions { spc_set: spc, mass }).expect("structure");
    let sys = assemble(&s).expect("assembly");
    let modes = lowest_modes(&sys.stiffness, &sys.mass, n).expect("modes");
    Solved { s, sys, modes }
}

fn shape(sol: &Solved, j: usize) -> Vec<[Vec3; 2]> {
    let phi: Vec<f64> = (0..sol.s.n_free())
        .map(|i| sol.modes.shapes[(i, j)])
        .collect();
    expand_linear(&sol.s, &phi)
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Family {
    Axial,
    Plane1,
    Plane2,
    Torsion,
}

/// Family of a mode by the element-frame components of its shape: the translation direction
/// that dominates, or torsion when the translations vanish against the axial rotation.
fn family(sh: &[[Vec3; 2]]) -> Family {
    let [ex, ey, ez] = element_axes();
    let (mut a, mut y, mut z, mut t) = (0.0, 0.0, 0.0, 0.0);
    for [u, r] in sh {
        a += u.dot(&ex).powi(2);
        y += u.dot(&ey).powi(2);
        z += u.dot(&ez).powi(2);
        t += (r.dot(&ex) * L).powi(2);
    }
    if a.max(y).max(z) < 1e-10 * t {
        Family::Torsion
    } else if a > y && a > z {
        Family::Axial
    } else if y > z {
        Family::Plane1
    } else {
        Family::Plane2
    }
}

fn freqs_of(sol: &Solved, fam: Family, skip_rigid: bool) -> Vec<f64> {
    let f = sol.modes.frequencies_hz();
    (0..f.len())
        .filter(|&j| !(skip_rigid && j < 6))
        .filter(|&j| family(&shape(sol, j)) == fam)
        .map(|j| f[j])
        .collect()
}

fn bending_hz(bl: f64, i: f64) -> f64 {
    bl * bl / (2.0 * PI * L * L) * (E * i / (RHO * AREA)).sqrt()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b) / b
}

/// Cantilever: Euler-Bernoulli bending in both planes, torsion and axial frequencies.
fn check_cantilever(card: &str, prop: &str) {
    let text = skewed_beam(card, prop, "SPC1,1,123456,1\n");
    let m = model(&text);
    // 120 free DOFs; 40 modes reach beyond the first two torsion and axial modes.
    let sol = solve_modes(&m, Some(1), MassKind::Consistent, 40);
    for (fam, inertia) in [(Family::Plane1, I1), (Family::Plane2, I2)] {
        let got = freqs_of(&sol, fam, false);
        assert!(got.len() >= 4, "{fam:?}: only {} modes found", got.len());
        for (n, bl) in CANTILEVER_BL.iter().enumerate() {
            let want = bending_hz(*bl, inertia);
            let e = rel(got[n], want);
            println!(
                "cantilever {fam:?} mode {}: {:.6} Hz vs {:.6} Hz ({:+.2e})",
                n + 1,
                got[n],
                want,
                e
            );
            // Cubic Hermite elements with consistent mass converge as h^4: with 20 elements
            // the 4th mode (beta h = 0.55) is within 1e-5; 0.1 % also absorbs the 7 digits
            // of beta_n L. Consistent mass bounds from above: the error must not be negative
            // beyond the rounding of beta_n L (1e-6 relative).
            assert!(e.abs() < 1e-3 && e > -2e-6, "{fam:?} mode {}: {e:e}", n + 1);
        }
    }
    // Torsion and axial: linear fields with consistent mass, error (k h)^2 / 24 from above with
    // k = (2n-1) pi / (2L): 2.6e-4 for n = 1, 2.3e-3 for n = 2. The tolerance is that bound
    // plus 20 %, and the error must be positive.
    let g = g_modulus();
    for (fam, c) in [
        (Family::Torsion, (g * J / (RHO * (I1 + I2))).sqrt()),
        (Family::Axial, (E / RHO).sqrt()),
    ] {
        let got = freqs_of(&sol, fam, false);
        assert!(got.len() >= 2, "{fam:?}: only {} modes found", got.len());
        for n in 1..=2 {
            let want = (2 * n - 1) as f64 / (4.0 * L) * c;
            let kh = (2 * n - 1) as f64 * PI / (2.0 * L) * (L / NEL as f64);
            let bound = 1.2 * kh * kh / 24.0;
            let e = rel(got[n - 1], want);
            println!(
                "cantilever {fam:?} mode {n}: {:.5} Hz vs {want:.5} Hz ({e:+.2e}, bound {bound:.2e})",
                got[n - 1]
            );
            assert!(e > 0.0 && e < bound, "{fam:?} mode {n}: {e:e}");
        }
    }
}

#[test]
fn cantilever_pbar_skewed_both_planes_torsion_axial() {
    check_cantilever("CBAR", &pbar());
}

#[test]
fn cantilever_pbeam_shear_rigid_skewed() {
    check_cantilever("CBEAM", &pbeam_shear_rigid());
}

/// Lumped mass (translational mass at the grids, no rotary inertia): the bending frequencies
/// converge as h^2 from below; the first mode is 0.1 % low with 20 elements. Tolerance 0.5 %,
/// and the error must be negative.
#[test]
fn cantilever_lumped_first_modes() {
    let m = model(&skewed_beam("CBAR", &pbar(), "SPC1,1,123456,1\n"));
    let sol = solve_modes(&m, Some(1), MassKind::Lumped, 12);
    for (fam, inertia) in [(Family::Plane1, I1), (Family::Plane2, I2)] {
        let got = freqs_of(&sol, fam, false);
        let e = rel(got[0], bending_hz(CANTILEVER_BL[0], inertia));
        println!("lumped {fam:?} mode 1: {e:+.2e}");
        assert!(e < 0.0 && e > -5e-3, "{fam:?}: {e:e}");
    }
}

/// Linear static tip deflection P L^3 / (3 E I) in both planes, P L / (E A) axially and
/// T L / (G J) in torsion, from a sparse Cholesky solve of K u = f.
#[test]
fn cantilever_static_tip_deflection() {
    let [ex, ey, ez] = element_axes();
    let (p, t) = (25.0, 3.0);
    let tip = NEL + 1;
    let mut loads = String::from("SPC1,1,123456,1\n");
    for (sid, dir) in [(11, ey), (12, ez), (13, ex)] {
        let f = dir * p;
        writeln!(
            loads,
            "FORCE,{sid},{tip},,1.,{:.16e},{:.16e},{:.16e}",
            f.x, f.y, f.z
        )
        .unwrap();
    }
    let mt = ex * t;
    writeln!(
        loads,
        "MOMENT,14,{tip},,1.,{:.16e},{:.16e},{:.16e}",
        mt.x, mt.y, mt.z
    )
    .unwrap();
    let m = model(&skewed_beam("CBAR", &pbar(), &loads));
    let s = Structure::new(
        &m,
        StructureOptions {
            spc_set: Some(1),
            mass: MassKind::Consistent,
        },
    )
    .unwrap();
    let sys = assemble(&s).unwrap();
    let llt = sys
        .stiffness
        .sp_cholesky(Side::Lower)
        .expect("K positive definite");
    let tip_node = m.node(GridId(tip as u32)).unwrap().0;
    let g = g_modulus();
    let cases = [
        (11, ey, p * L.powi(3) / (3.0 * E * I1), false),
        (12, ez, p * L.powi(3) / (3.0 * E * I2), false),
        (13, ex, p * L / (E * AREA), false),
        (14, ex, t * L / (g * J), true),
    ];
    for (sid, dir, want, rotation) in cases {
        let lc = m.loads.load_case(sid).unwrap();
        let f = load_vector(&s, &lc);
        let mut x = Mat::from_fn(f.len(), 1, |i, _| f[i]);
        llt.solve_in_place_with_conj(Conj::No, x.as_mut());
        let xv: Vec<f64> = (0..f.len()).map(|i| x[(i, 0)]).collect();
        let u = expand_linear(&s, &xv)[tip_node];
        let v = if rotation { u[1] } else { u[0] };
        let along = v.dot(&dir);
        let across = (v - dir * along).norm();
        println!("static case {sid}: {along:.9e} vs {want:.9e}");
        // The beam kernel is exact for a uniform shear-rigid element, so only round-off
        // remains: K has a condition number near 1e9 here, so 1e-8 relative.
        assert!(
            rel(along, want).abs() < 1e-8,
            "case {sid}: {along} vs {want}"
        );
        assert!(across < 1e-8 * want, "case {sid}: off-axis {across}");
    }
}

/// Free-free beam: six rigid-body modes near zero, then the first elastic modes of both
/// bending planes from beta L = 4.730041, and the first free-free torsion mode.
#[test]
fn free_free_beam() {
    let m = model(&skewed_beam("CBAR", &pbar(), ""));
    let sol = solve_modes(&m, None, MassKind::Consistent, 30);
    let lam = &sol.modes.eigenvalues;
    let first_elastic = bending_hz(FREE_FREE_BL[0], I2);
    let w1 = (2.0 * PI * first_elastic).powi(2);
    for (j, l) in lam.iter().take(6).enumerate() {
        println!(
            "rigid mode {}: lambda = {l:.3e} (first elastic {w1:.3e})",
            j + 1
        );
        // Round-off of the factorization of K - sigma M: far below 1e-6 of the first
        // elastic eigenvalue (a frequency below 1e-3 of the first elastic frequency).
        assert!(l.abs() < 1e-6 * w1, "rigid mode {}: {l}", j + 1);
    }
    assert!(lam[6] > 0.5 * w1);
    for (fam, inertia) in [(Family::Plane1, I1), (Family::Plane2, I2)] {
        let got = freqs_of(&sol, fam, true);
        for (n, bl) in FREE_FREE_BL.iter().enumerate() {
            let want = bending_hz(*bl, inertia);
            let e = rel(got[n], want);
            println!(
                "free-free {fam:?} mode {}: {:.6} vs {want:.6} Hz ({e:+.2e})",
                n + 1,
                got[n]
            );
            // As for the cantilever: h^4 convergence from above, 0.1 %.
            assert!(e.abs() < 1e-3 && e > -2e-6, "{fam:?} mode {}: {e:e}", n + 1);
        }
    }
    // Free-free torsion: f = n / (2L) sqrt(G J / (rho Ip)); linear elements, (k h)^2/24 with
    // k = pi / L: 1.0e-3, tolerance 1.2 times that, from above.
    let got = freqs_of(&sol, Family::Torsion, true);
    let want = 1.0 / (2.0 * L) * (g_modulus() * J / (RHO * (I1 + I2))).sqrt();
    let kh = PI / NEL as f64;
    let e = rel(got[0], want);
    println!(
        "free-free torsion: {:.5} vs {want:.5} Hz ({e:+.2e})",
        got[0]
    );
    assert!(e > 0.0 && e < 1.2 * kh * kh / 24.0, "torsion {e:e}");
    // The rigid-body modes are rigid: each is a combination of the six rigid motions, so the
    // strain energy phi^T K phi = lambda is tiny (checked above) and the modes are M-orthogonal
    // to the elastic ones (checked in `mass_normalization_and_orthogonality`).
}

/// Phi^T M Phi = I and Phi^T K Phi = diag(lambda) for the cantilever and the free-free beam.
#[test]
fn mass_normalization_and_orthogonality() {
    for (spc, n) in [(Some(1), 20), (None, 20)] {
        let m = model(&skewed_beam("CBAR", &pbar(), "SPC1,1,123456,1\n"));
        let sol = solve_modes(&m, spc, MassKind::Consistent, n);
        let phi = &sol.modes.shapes;
        let mm = phi.transpose() * (&sol.sys.mass * phi);
        let kk = phi.transpose() * (&sol.sys.stiffness * phi);
        let lmax = sol.modes.eigenvalues[n - 1];
        let (mut em, mut ek) = (0.0f64, 0.0f64);
        for a in 0..n {
            for b in 0..n {
                let id = if a == b { 1.0 } else { 0.0 };
                em = em.max((mm[(a, b)] - id).abs());
                let lam = if a == b {
                    sol.modes.eigenvalues[a]
                } else {
                    0.0
                };
                ek = ek.max((kk[(a, b)] - lam).abs() / lmax);
            }
        }
        println!(
            "spc {spc:?}: max |Phi'M Phi - I| = {em:.2e}, max |Phi'K Phi - L| / lmax = {ek:.2e}"
        );
        // The Lanczos vectors are orthonormal to ~1e-14 in the C inner product; the recovery
        // through L^-T loses at most the conditioning of K - sigma M in the low modes, so 1e-8.
        assert!(em < 1e-8, "mass normalization {em:e}");
        assert!(ek < 1e-8, "stiffness orthogonality {ek:e}");
        // Ascending eigenvalues.
        assert!(sol.modes.eigenvalues.windows(2).all(|w| w[0] <= w[1]));
    }
}

fn skew(a: &Vec3) -> Mat3 {
    Mat3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// Rigid mass matrix of a point mass `m` with inertia `jc` about its centre at arm `r` from the
/// reference point: [[m I, -m S], [m S, Jc - m S S]], S = skew(r).
fn hand_mass(m: f64, r: &Vec3, jc: &Mat3) -> nalgebra::Matrix6<f64> {
    let s = skew(r);
    let mut out = nalgebra::Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Mat3::identity() * m));
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s * m));
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(s * m));
    out.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(jc - s * s * m));
    out
}

fn dense6(sys: &LinearSystem) -> nalgebra::Matrix6<f64> {
    let m = sys.mass.to_dense();
    assert_eq!((m.nrows(), m.ncols()), (6, 6));
    nalgebra::Matrix6::from_fn(|i, j| m[(i, j)])
}

/// Rigid links: a CONM2 (mass, offset, full inertia) on a grid carried by an RBE2, by an RBAR
/// and by an RBAR1 chained behind the RBE2: the 6x6 mass matrix at the only independent grid is
/// the rigid-body transfer of the CONM2, computed by hand.
#[test]
fn rigid_link_mass_coupling() {
    let (mass, x1, x2, x3) = (3.5, 0.1, -0.05, 0.2);
    let (i11, i21, i22, i31, i32, i33) = (0.8, 0.05, 0.6, -0.03, 0.02, 0.4);
    // Nastran CONM2 tensor: off-diagonal entries are minus the I21, I31, I32 fields.
    let jc = Mat3::new(i11, -i21, -i31, -i21, i22, -i32, -i31, -i32, i33);
    let conm2 = format!(
        "CONM2,50,3,,{},{},{},{}\n,{},{},{},{},{},{}\n",
        r(mass),
        r(x1),
        r(x2),
        r(x3),
        r(i11),
        r(i21),
        r(i22),
        r(i31),
        r(i32),
        r(i33)
    );
    let x_ind = Vec3::new(1.0, 2.0, -0.5);
    let x_dep = Vec3::new(1.7, 1.2, 0.4);
    let x_mid = Vec3::new(1.3, 2.5, -0.1);
    let grid = |id: u32, x: &Vec3| format!("GRID,{id},,{},{},{}\n", r(x.x), r(x.y), r(x.z));
    let cases = [
        (
            "RBE2",
            format!("{}{}RBE2,90,1,123456,3\n", grid(1, &x_ind), grid(3, &x_dep)),
            x_dep,
        ),
        (
            "RBAR",
            format!(
                "{}{}RBAR,90,1,3,123456,,,123456\n",
                grid(1, &x_ind),
                grid(3, &x_dep)
            ),
            x_dep,
        ),
        (
            "RBE2 + RBAR1 chain",
            format!(
                "{}{}{}RBE2,90,1,123456,2\nRBAR1,91,2,3,123456\n",
                grid(1, &x_ind),
                grid(2, &x_mid),
                grid(3, &x_dep)
            ),
            x_dep,
        ),
    ];
    for (name, text, xd) in cases {
        let m = model(&format!("{text}{conm2}"));
        let s = Structure::new(&m, StructureOptions::default()).unwrap();
        assert_eq!(
            s.n_free(),
            6,
            "{name}: only the independent grid keeps DOFs"
        );
        let sys = assemble(&s).unwrap();
        let got = dense6(&sys);
        let arm = xd + Vec3::new(x1, x2, x3) - x_ind;
        let want = hand_mass(mass, &arm, &jc);
        let err = (got - want).abs().max();
        println!("{name}: max |M - M_hand| = {err:.2e}");
        // Exact arithmetic on O(1) numbers: round-off only.
        assert!(err < 1e-12 * want.abs().max(), "{name}:\n{got}\nvs\n{want}");
    }
}

/// The same coupling with the independent grid's DOFs in a rotated system: M_cd = T^T M T,
/// T = diag(Q, Q), Q from the CORD2R definition (origin A, z towards B, x-z plane through C).
#[test]
fn rigid_link_mass_coupling_in_cd_frame() {
    let (a, b, c) = (
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(0.3, 0.4, 1.0),
        Vec3::new(1.0, -0.2, 0.5),
    );
    let ez = (b - a).normalize();
    let ex = ((c - a) - ez * (c - a).dot(&ez)).normalize();
    let ey = ez.cross(&ex);
    let q = Mat3::from_columns(&[ex, ey, ez]);
    let text = format!(
        "CORD2R,4,,{},{},{},{},{},{}\n,{},{},{}\nGRID,1,,1.,2.,-0.5,4\nGRID,3,,1.7,1.2,0.4\nRBAR1,90,1,3,123456\nCONM2,50,3,,2.0\n,0.3,,0.2,,,0.1\n",
        r(a.x),
        r(a.y),
        r(a.z),
        r(b.x),
        r(b.y),
        r(b.z),
        r(c.x),
        r(c.y),
        r(c.z)
    );
    let m = model(&text);
    let s = Structure::new(&m, StructureOptions::default()).unwrap();
    let sys = assemble(&s).unwrap();
    let got = dense6(&sys);
    let arm = Vec3::new(0.7, -0.8, 0.9);
    let basic = hand_mass(2.0, &arm, &Mat3::from_diagonal(&Vec3::new(0.3, 0.2, 0.1)));
    let mut t = nalgebra::Matrix6::zeros();
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(&q);
    t.fixed_view_mut::<3, 3>(3, 3).copy_from(&q);
    let want = t.transpose() * basic * t;
    let err = (got - want).abs().max();
    println!("CD frame: max |M - M_hand| = {err:.2e}");
    assert!(err < 1e-12 * want.abs().max(), "\n{got}\nvs\n{want}");
}

/// Torsional pendulum: a shaft (clamped at grid 1) turning grid 2 about its axis, which carries
/// a CONM2 on a rigid arm (RBAR) of length a. One DOF: omega^2 = (G J / L) / (Jxx + m a^2 +
/// rho Ip L / 3), the last term the shaft's consistent torsional inertia at its free end.
#[test]
fn rigid_arm_torsional_pendulum() {
    let (ls, a, mass, jxx) = (0.8, 0.35, 1.5, 0.02);
    let (jt, ip) = (4.0e-9, 6.0e-9);
    let text = format!(
        "GRID,1,,0.,0.,0.,,123456\nGRID,2,,{ls},0.,0.,,12356\nGRID,3,,{ls},{a},0.\n\
         CBAR,1,1,1,2,0.,0.,1.\nPBAR,1,1,1.e-4,{i1},{i2},{jt}\nMAT1,1,{e},,{nu},{rho}\n\
         RBAR,5,2,3,123456,,,123456\nCONM2,6,3,,{mass}\n,{jxx},,0.1,,,0.1\n",
        ls = r(ls),
        a = r(a),
        i1 = r(0.5 * ip),
        i2 = r(0.5 * ip),
        jt = r(jt),
        e = r(E),
        nu = r(NU),
        rho = r(RHO),
        mass = r(mass),
        jxx = r(jxx),
    );
    let m = model(&text);
    let s = Structure::new(&m, StructureOptions::default()).unwrap();
    assert_eq!(s.n_free(), 1, "grid 2 keeps only R1");
    let sys = assemble(&s).unwrap();
    let modes = lowest_modes(&sys.stiffness, &sys.mass, 1).expect("modes of a 1-DOF model");
    let f = modes.frequencies_hz();
    let k = g_modulus() * jt / ls;
    let inertia = jxx + mass * a * a + RHO * ip * ls / 3.0;
    let want = (k / inertia).sqrt() / (2.0 * PI);
    println!("pendulum: {:.9} Hz vs {want:.9} Hz", f[0]);
    // Single DOF: exact up to round-off.
    assert!(rel(f[0], want).abs() < 1e-10, "{} vs {want}", f[0]);
}

/// Every mode of a 120-DOF cantilever (the dense path of the eigensolver) agrees with the
/// lowest five from the Krylov-Schur iteration, and all 120 are mass-orthonormal.
#[test]
fn all_modes_of_a_small_model() {
    let mut t = String::from("SPC1,1,123456,1\nMAT1,1,7.e10,,0.3,2700.\n");
    t.push_str(&format!(
        "PBAR,1,1,{},{},{},{}\n",
        r(AREA),
        r(I1),
        r(I2),
        r(J)
    ));
    for i in 0..=20 {
        writeln!(t, "GRID,{},,{},0.,0.", i + 1, r(0.05 * i as f64)).unwrap();
    }
    for i in 0..20 {
        writeln!(t, "CBAR,{},1,{},{},0.,1.,0.3", i + 1, i + 1, i + 2).unwrap();
    }
    let m = model(&t);
    let all = solve_modes(&m, Some(1), MassKind::Consistent, 120);
    let few = solve_modes(&m, Some(1), MassKind::Consistent, 5);
    assert_eq!(all.modes.eigenvalues.len(), 120);
    for k in 0..5 {
        let (a, b) = (all.modes.eigenvalues[k], few.modes.eigenvalues[k]);
        // Both converge to 1e-13 in the shift-inverted operator: 1e-9 relative.
        assert!(rel(a, b).abs() < 1e-9, "mode {}: {a} vs {b}", k + 1);
    }
    let phi = &all.modes.shapes;
    let mm = phi.transpose() * (&all.sys.mass * phi);
    let err = (0..120)
        .flat_map(|a| (0..120).map(move |b| (a, b)))
        .map(|(a, b)| (mm[(a, b)] - if a == b { 1.0 } else { 0.0 }).abs())
        .fold(0.0, f64::max);
    println!("all 120 modes: max |Phi'M Phi - I| = {err:.2e}");
    // The highest modes of a 1e8-conditioned pencil: 1e-6.
    assert!(err < 1e-6, "{err:e}");
    assert!(all.modes.eigenvalues.windows(2).all(|w| w[0] <= w[1]));
}
