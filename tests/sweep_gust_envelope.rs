//! The X-HALE's 1-cos gust envelope (`bdf-examples/flight/xhale_gust_envelope.toml`: 8 gust lengths from 5 to
//! 60 m, 3 intensities, from the 16 m/s trim) swept with the local backend on a 6-mode ROM fitted here, on a
//! corner of the grid (5, 15 and 60 m; 0.5 and 2 m/s: 6 tasks) and with the flights shortened: 2.2 s of flight (every task's peak root moment comes by 1.4 s in the bundled 10-s, 12-mode
//! sweep, outputs/benchmarks/sweep.md; the test checks each comes at least half a second before the end) and a
//! 30-row wake (6 m, 30 chords; the bundled case keeps 12 m). The case's 12.5-ms step is kept: at 25 and 50 ms
//! the flight leaves the ROM's range within three steps of the start.
//!
//! The root bending moment is the right wing root's `My` (station axes: x along the beam, y along the chord; the
//! lift bends the wing up, a negative `My`, about -6.2 N m at trim), the envelope's `min` of
//! `mon_root_wing_right_My_Nm`. Checked: at every length the peak grows in magnitude with the intensity; the
//! envelope's extreme is the largest of the tasks' peaks, at the highest intensity; it is attained at the
//! shortest gust, 5 m, not inside the range, and from 15 m on the peak falls with the length at every intensity.
//! That is the light aircraft's plunge: its time constant 2 m / (rho U S a) is about 0.17 s (2.6 m of travel), so
//! a longer gust lifts the whole aircraft with it and relieves the wing (the gust alleviation of a small mass
//! ratio), while the lift's build-up over a few chords spares only gusts much shorter than 5 m (the tuned gust is
//! near 2 m, below the range: outputs/benchmarks/sweep.md, which has the whole 24-task grid). About 11 s a task
//! in the test profile on 2 loaded cores.

mod sweep_common;
use flexrom::app::sweep::envelope::read_history;
use sweep_common::*;

/// The flights' duration [s] and wake rows in this test (the bundled case: 10 s, 60 rows).
const DURATION_S: f64 = 2.2;
const WAKE_ROWS: i64 = 30;
/// The root station's flapwise bending moment column.
const ROOT_MY: &str = "mon_root_wing_right_My_Nm";

fn axis_values(sweep: &toml::Table, key: &str) -> Vec<f64> {
    sweep["axis"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["key"].as_str() == Some(key))
        .unwrap_or_else(|| panic!("no axis {key}"))["values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_float().unwrap())
        .collect()
}

#[test]
fn the_xhale_gust_envelope_grows_with_intensity_and_peaks_at_the_shortest_gust() {
    let dir = scratch("gust-envelope");
    let rom = dir.join("xhale.rom.json");
    flexrom::app::rom_file::write_rom(&rom, &rom_common::xhale(6)).unwrap();
    let bundled = root().join("bdf-examples/flight/xhale_gust_envelope.toml");
    let mut sweep: toml::Table = std::fs::read_to_string(&bundled).unwrap().parse().unwrap();
    let bundled_lengths = axis_values(&sweep, "gust.0.length_m");
    let bundled_amplitudes = axis_values(&sweep, "gust.0.amplitude_m_s");
    assert_eq!(bundled_lengths.len(), 8);
    assert_eq!((bundled_lengths[0], bundled_lengths[7]), (5.0, 60.0));
    assert_eq!(bundled_amplitudes.len(), 3);
    // the test flies a corner of the bundled grid: its shortest, a middle and its longest length, its lowest
    // and highest intensity (6 of the 24 tasks; the whole grid in outputs/benchmarks/sweep.md)
    let lengths = vec![bundled_lengths[0], bundled_lengths[2], bundled_lengths[7]];
    let amplitudes = vec![bundled_amplitudes[0], bundled_amplitudes[2]];
    for (key, values) in [
        ("gust.0.length_m", &lengths),
        ("gust.0.amplitude_m_s", &amplitudes),
    ] {
        let axis = sweep["axis"]
            .as_array_mut()
            .unwrap()
            .iter_mut()
            .find(|a| a["key"].as_str() == Some(key))
            .unwrap();
        axis["values"] = toml::Value::Array(values.iter().map(|v| (*v).into()).collect());
    }
    assert_eq!(lengths[1], 15.0);
    let base = bundled
        .parent()
        .unwrap()
        .join(sweep["base"].as_str().unwrap());
    sweep.insert("base".into(), base.display().to_string().into());
    sweep.insert("rom".into(), rom.display().to_string().into());
    let axes = sweep.get_mut("axis").unwrap().as_array_mut().unwrap();
    for (key, value) in [
        ("time.duration_s", toml::Value::from(DURATION_S)),
        ("time.wake_rows", WAKE_ROWS.into()),
        ("time.vtk_every", 0.into()),
    ] {
        let mut a = toml::Table::new();
        a.insert("key".into(), key.into());
        a.insert("values".into(), toml::Value::Array(vec![value]));
        axes.push(a.into());
    }
    let file = dir.join("envelope.toml");
    std::fs::write(&file, toml::to_string(&sweep).unwrap()).unwrap();
    let (s, out) = (file.to_str().unwrap(), dir.join("out"));
    let o = out.to_str().unwrap();
    let text = ok(&["sweep", s, "--out", o]);
    assert!(text.contains("6 done, 0 failed"), "{text}");
    ok(&["sweep", "collect", s, "--out", o]);

    // each task's peak root moment (most negative My) and its time; tasks in grid order, intensity fastest
    let tasks = task_dirs(&out);
    assert_eq!(tasks.len(), 6);
    let mut peaks = vec![vec![(0.0, 0.0); amplitudes.len()]; lengths.len()];
    for (k, t) in tasks.iter().enumerate() {
        let cols = read_history(&t.join("results/history.csv")).unwrap();
        let c = cols.iter().find(|c| c.name == ROOT_MY).expect(ROOT_MY);
        let (tp, m) = c
            .points
            .iter()
            .map(|p| (p.0.unwrap(), p.1))
            .fold((0.0, f64::INFINITY), |a, p| if p.1 < a.1 { p } else { a });
        peaks[k / amplitudes.len()][k % amplitudes.len()] = (m, tp);
    }
    println!("peak root bending moment My [N m] (time [s]) by gust length and intensity:");
    for (l, row) in lengths.iter().zip(&peaks) {
        let cells: Vec<String> = row
            .iter()
            .map(|(m, t)| format!("{m:9.4} ({t:4.2})"))
            .collect();
        println!("  L = {l:4.0} m: {}", cells.join("  "));
    }
    // every peak inside the flight, not at its end: the shortened flight holds it
    for (l, row) in lengths.iter().zip(&peaks) {
        for (m, t) in row {
            assert!(*t < DURATION_S - 0.5, "L = {l} m: peak {m} N m at {t} s");
        }
    }
    // growth with intensity at every length
    for (l, row) in lengths.iter().zip(&peaks) {
        for w in row.windows(2) {
            assert!(w[1].0 < w[0].0, "L = {l} m: {row:?}");
        }
    }
    // the envelope's extreme: the largest of the tasks' peaks, at a length strictly inside the range
    let env: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("envelope.json")).unwrap()).unwrap();
    let root = env
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["column"] == ROOT_MY)
        .unwrap();
    let task = root["min"]["task"].as_u64().unwrap() as usize;
    let value = root["min"]["value"].as_f64().unwrap();
    let (li, ai) = (task / amplitudes.len(), task % amplitudes.len());
    assert_eq!(value, peaks[li][ai].0, "{root}");
    let lowest = peaks
        .iter()
        .flatten()
        .map(|p| p.0)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(value, lowest, "{root}");
    assert_eq!(ai, amplitudes.len() - 1, "{root}");
    assert_eq!(
        li, 0,
        "peak root moment {value} N m at L = {} m",
        lengths[li]
    );
    // the plunge's relief: from 15 m on, the longer the gust the smaller the peak
    let from = lengths.iter().position(|l| *l >= 15.0).unwrap();
    for ai in 0..amplitudes.len() {
        for li in from..lengths.len() - 1 {
            assert!(
                peaks[li + 1][ai].0 > peaks[li][ai].0,
                "U = {} m/s: L = {} m {:?}, L = {} m {:?}",
                amplitudes[ai],
                lengths[li],
                peaks[li][ai],
                lengths[li + 1],
                peaks[li + 1][ai]
            );
        }
    }
    println!(
        "envelope: {value:.4} N m at L = {} m, U = {} m/s, t = {}",
        lengths[li], amplitudes[ai], root["min"]["t_s"]
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
