//! The load cases of `flexrom fit` as the tasks of a task store ([`crate::app::sweep::store`]), to run as a Slurm
//! job array (`flexrom fit --backend slurm`): task `k` solves the cases `k * per_task ..` of the design and writes
//! their solutions into its `results/cases.msgpack` (MessagePack: every `f64` bit for bit); the fit reads them
//! back in the design's order, so it fits exactly the solutions the local backend would have computed.
//!
//! A task's hash (64-bit FNV-1a, as a sweep's) covers flexrom's version, the solve settings, the decks' bytes
//! and its cases' names and loads, bit for bit. Each array task designs the cases anew from the same inputs and
//! runs only a task whose folder the submission wrote: a task never stores the solutions of other loads than those
//! the fit reads.

use crate::app::sweep::store::Store;
use crate::app::sweep::tasks::{FNV_OFFSET, Task, fnv1a};
use crate::math::Vec3;
use crate::rom::design::{DesignedCase, SolvedCase};
use crate::statics::{StaticSolution, StepRecord};
use nalgebra::{Quaternion, UnitQuaternion, Vector4};
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::path::{Path, PathBuf};

/// The file of a fit task's solutions in its results folder.
pub const SOLUTIONS_FILE: &str = "cases.msgpack";

/// Why the fit's tasks could not be listed, written or read back. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum FitTaskError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A solutions file that is not what a fit task writes.
    #[error("{path}: not the solutions of a fit task: {message}")]
    Decode {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A solutions file of other cases than the design's.
    #[error(
        "{path}: holds {found} where the design has {expected}: the task folder is of other inputs"
    )]
    Mismatch {
        /// The file.
        path: PathBuf,
        /// The design's cases of the task.
        expected: String,
        /// What the file holds.
        found: String,
    },
}

/// The design's cases that task `index` solves: `per_task` (at least 1) of the `count` cases from
/// `index * per_task`.
pub fn case_range(index: usize, per_task: usize, count: usize) -> Range<usize> {
    let per_task = per_task.max(1);
    let start = (index * per_task).min(count);
    start..(start + per_task).min(count)
}

#[derive(Serialize)]
struct CaseFile<'a> {
    decks: Vec<String>,
    settings: &'a str,
    first_case: usize,
    cases: Vec<&'a str>,
}

/// The bytes of a load: its nodal loads (grid index, force, moment) and gravity, each `f64` as its bits.
fn load_bytes(case: &DesignedCase) -> Vec<u8> {
    let mut b = Vec::new();
    let v3 = |b: &mut Vec<u8>, v: &Vec3| v.iter().for_each(|x| b.extend(x.to_le_bytes()));
    for n in &case.load.nodal {
        b.extend((n.node.0 as u64).to_le_bytes());
        v3(&mut b, &n.force);
        v3(&mut b, &n.moment);
    }
    v3(&mut b, &case.load.gravity);
    b
}

/// The tasks of the fit's `cases`, `per_task` cases a task; `settings` names what else the solves depend on (the
/// constraint set, load increments, whether the tangent response is computed), `decks` are the deck files (their
/// bytes enter the hash).
pub fn tasks(
    settings: &str,
    decks: &[PathBuf],
    cases: &[DesignedCase],
    per_task: usize,
) -> Result<Vec<Task>, FitTaskError> {
    let mut base = fnv1a(FNV_OFFSET, env!("CARGO_PKG_VERSION").as_bytes());
    base = fnv1a(base, settings.as_bytes());
    for d in decks {
        let bytes = std::fs::read(d).map_err(|source| FitTaskError::Io {
            path: d.clone(),
            source,
        })?;
        base = fnv1a(base, &(bytes.len() as u64).to_le_bytes());
        base = fnv1a(base, &bytes);
    }
    let per_task = per_task.max(1);
    let count = cases.len().div_ceil(per_task);
    Ok((0..count)
        .map(|index| {
            let range = case_range(index, per_task, cases.len());
            let mine = &cases[range.clone()];
            let mut h = base;
            for c in mine {
                h = fnv1a(h, c.name.as_bytes());
                h = fnv1a(h, &load_bytes(c));
            }
            let file = CaseFile {
                decks: decks.iter().map(|d| d.display().to_string()).collect(),
                settings,
                first_case: range.start,
                cases: mine.iter().map(|c| c.name.as_str()).collect(),
            };
            let case_text = format!(
                "# A task of `flexrom fit --backend slurm`: the corotational solves of load cases {} to {} of {}.\n{}",
                range.start,
                range.end - 1,
                cases.len(),
                toml::to_string(&file).unwrap_or_default()
            );
            Task {
                index,
                values: vec![
                    ("first_case".into(), toml::Value::Integer(range.start as i64)),
                    (
                        "last_case".into(),
                        toml::Value::Integer(range.end as i64 - 1),
                    ),
                ],
                case_text,
                hash: format!("{h:016x}"),
                label: format!("cases {}-{}", range.start, range.end - 1),
            }
        })
        .collect())
}

/// One case's solution as stored: translations, rotations (quaternion `[i, j, k, w]`), the solver's record and
/// the modal response; or why the solve failed.
#[derive(Debug, Serialize, Deserialize)]
struct StoredCase {
    name: String,
    translations: Vec<[f64; 3]>,
    rotations: Vec<[f64; 4]>,
    steps: Vec<StepRecord>,
    modal_response: Option<Vec<f64>>,
    error: Option<String>,
}

fn store_case(name: &str, r: &Result<SolvedCase, String>) -> StoredCase {
    let mut c = StoredCase {
        name: name.to_string(),
        translations: vec![],
        rotations: vec![],
        steps: vec![],
        modal_response: None,
        error: None,
    };
    match r {
        Ok((sol, response)) => {
            c.translations = sol.translations.iter().map(|t| [t.x, t.y, t.z]).collect();
            c.rotations = sol
                .rotations
                .iter()
                .map(|q| {
                    let v = q.as_ref().coords;
                    [v[0], v[1], v[2], v[3]]
                })
                .collect();
            c.steps = sol.steps.clone();
            c.modal_response = response.clone();
        }
        Err(e) => c.error = Some(e.clone()),
    }
    c
}

fn solved(c: StoredCase) -> Result<SolvedCase, String> {
    if let Some(e) = c.error {
        return Err(e);
    }
    let sol = StaticSolution {
        translations: c
            .translations
            .iter()
            .map(|t| Vec3::new(t[0], t[1], t[2]))
            .collect(),
        rotations: c
            .rotations
            .iter()
            .map(|q| {
                UnitQuaternion::new_unchecked(Quaternion::from_vector(Vector4::new(
                    q[0], q[1], q[2], q[3],
                )))
            })
            .collect(),
        steps: c.steps,
    };
    Ok((sol, c.modal_response))
}

/// Write the solutions `sols` of `cases` (or why each solve failed) into `dir/cases.msgpack`, whole or not at all.
pub fn write_solutions(
    dir: &Path,
    cases: &[DesignedCase],
    sols: &[Result<SolvedCase, String>],
) -> Result<(), FitTaskError> {
    let stored: Vec<StoredCase> = cases
        .iter()
        .zip(sols)
        .map(|(c, r)| store_case(&c.name, r))
        .collect();
    let p = dir.join(SOLUTIONS_FILE);
    let bytes = rmp_serde::to_vec_named(&stored).map_err(|e| FitTaskError::Decode {
        path: p.clone(),
        message: e.to_string(),
    })?;
    crate::output::write_atomic(&p, &bytes).map_err(|source| FitTaskError::Io { path: p, source })
}

/// The solutions of every case of the design from the done `tasks` of `store`, in the design's order.
pub fn read_solutions(
    store: &Store,
    tasks: &[Task],
    cases: &[DesignedCase],
    per_task: usize,
) -> Result<Vec<Result<SolvedCase, String>>, FitTaskError> {
    let mut out = Vec::with_capacity(cases.len());
    for t in tasks {
        let p = store.results(t).join(SOLUTIONS_FILE);
        let bytes = std::fs::read(&p).map_err(|source| FitTaskError::Io {
            path: p.clone(),
            source,
        })?;
        let stored: Vec<StoredCase> =
            rmp_serde::from_slice(&bytes).map_err(|e| FitTaskError::Decode {
                path: p.clone(),
                message: e.to_string(),
            })?;
        let mine = &cases[case_range(t.index, per_task, cases.len())];
        let names = |v: &mut dyn Iterator<Item = &str>| v.collect::<Vec<_>>().join(", ");
        let (expected, found) = (
            names(&mut mine.iter().map(|c| c.name.as_str())),
            names(&mut stored.iter().map(|c| c.name.as_str())),
        );
        if expected != found {
            return Err(FitTaskError::Mismatch {
                path: p,
                expected: format!("cases [{expected}]"),
                found: format!("cases [{found}]"),
            });
        }
        out.extend(stored.into_iter().map(solved));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::NodeIndex;
    use crate::model::loads::{LoadCase, NodalLoad};

    fn case(name: &str, f: f64) -> DesignedCase {
        DesignedCase {
            name: name.into(),
            coefficients: vec![f],
            level: 1.0,
            load: LoadCase {
                nodal: vec![NodalLoad {
                    node: NodeIndex(1),
                    force: Vec3::new(0.0, 0.0, f),
                    moment: Vec3::zeros(),
                }],
                gravity: Vec3::zeros(),
            },
        }
    }

    #[test]
    fn the_cases_are_cut_into_tasks_and_a_load_changes_only_its_tasks_hash() {
        assert_eq!(case_range(0, 4, 10), 0..4);
        assert_eq!(case_range(2, 4, 10), 8..10);
        assert_eq!(case_range(3, 4, 10), 10..10);
        assert_eq!(case_range(1, 0, 3), 1..2);
        let cases: Vec<_> = (0..5).map(|k| case(&format!("c{k}"), k as f64)).collect();
        let a = tasks("steps=8", &[], &cases, 2).unwrap();
        assert_eq!(a.len(), 3);
        assert_eq!(a[2].label, "cases 4-4");
        assert!(a[1].case_text.contains("\"c2\"") && a[1].case_text.contains("first_case = 2"));
        let mut other = cases.clone();
        other[3].load.nodal[0].force.z = f64::from_bits(3.0f64.to_bits() + 1);
        let b = tasks("steps=8", &[], &other, 2).unwrap();
        assert_eq!(a[0].hash, b[0].hash);
        assert_ne!(
            a[1].hash, b[1].hash,
            "one bit of a load must change the hash"
        );
        assert_eq!(a[2].hash, b[2].hash);
        let c = tasks("steps=9", &[], &cases, 2).unwrap();
        assert_ne!(a[0].hash, c[0].hash);
    }

    #[test]
    fn solutions_come_back_bit_for_bit() {
        let dir = std::env::temp_dir().join(format!("flexrom-fit-tasks-{}", std::process::id()));
        let store = Store::open(&dir).unwrap();
        let cases = vec![case("a", 1.0), case("b", 2.0)];
        let t = tasks("", &[], &cases, 2).unwrap();
        let q = UnitQuaternion::from_euler_angles(0.1, -0.7, 1.3);
        let sol = StaticSolution {
            translations: vec![Vec3::new(1.0 / 3.0, -2e-300, 7.0)],
            rotations: vec![q],
            steps: vec![StepRecord {
                load_factor: 1.0,
                iterations: 3,
                residuals: vec![1.0, 1e-9],
                corrections: vec![0.1],
            }],
        };
        let sols = vec![
            Ok((sol.clone(), Some(vec![std::f64::consts::PI]))),
            Err("did not converge".to_string()),
        ];
        let results = store.results(&t[0]);
        std::fs::create_dir_all(&results).unwrap();
        write_solutions(&results, &cases, &sols).unwrap();
        let back = read_solutions(&store, &t, &cases, 2).unwrap();
        let (s, r) = back[0].as_ref().unwrap();
        assert_eq!(s.translations, sol.translations);
        assert_eq!(s.rotations[0].as_ref().coords, q.as_ref().coords);
        assert_eq!(s.steps, sol.steps);
        assert_eq!(r.as_deref(), Some(&[std::f64::consts::PI][..]));
        assert_eq!(back[1].as_ref().unwrap_err(), "did not converge");
        // the solutions of other cases are refused, naming the file
        let renamed = vec![case("a", 1.0), case("z", 2.0)];
        let e = read_solutions(&store, &t, &renamed, 2)
            .unwrap_err()
            .to_string();
        assert!(e.contains("cases.msgpack") && e.contains("[a, z]"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
