//! `flexrom fit` then `flexrom validate --json` end to end on bdf-examples/cantilever.bdf (4 modes): the ROM file
//! is written, the held-out cases come back with errors, and the free-flight check of the ROM's mass model is
//! in the report (its first elastic free-flight frequency within 1 % of the full model's free-free one, from
//! above). The ROM is a small JSON header beside its tensor file; a whole-model JSON file of schema version 1
//! validates the same. A damaged ROM file exits with status 1 and says what is wrong. When the rotation limit
//! holds the first mode below the requested deflection, `fit` says so on stderr.

use std::path::PathBuf;
use std::process::Command;

fn flexrom(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args(args)
        .output()
        .expect("run flexrom")
}

#[test]
fn fit_then_validate_json() {
    let deck = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("bdf-examples/cantilever.bdf");
    let tmp = std::env::temp_dir().join(format!("flexrom-rom-cli-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let rom = tmp.join("rom.json");
    let (d, r) = (deck.to_str().unwrap(), rom.to_str().unwrap());
    let o = flexrom(&["fit", d, "--modes", "4", "--out", r]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = flexrom(&["validate", d, r, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value =
        serde_json::from_slice(&o.stdout).expect("one JSON document on stdout");
    assert_eq!(v["modes"], 4);
    let cases = v["cases"].as_array().unwrap();
    assert!(cases.len() >= 5, "{} held-out cases", cases.len());
    let ff = &v["free_flight"];
    let rom_hz: Vec<f64> = serde_json::from_value(ff["rom_hz"].clone()).unwrap();
    let fe_hz: Vec<f64> = serde_json::from_value(ff["full_model_hz"].clone()).unwrap();
    assert_eq!(rom_hz.len(), 10);
    assert_eq!(fe_hz.len(), 10);
    let e = rom_hz[6] / fe_hz[6] - 1.0;
    assert!(
        (-1e-6..0.01).contains(&e),
        "first free-flight mode {} vs {} Hz",
        rom_hz[6],
        fe_hz[6]
    );

    // the header is small and names the tensor file beside it
    let header: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&rom).unwrap()).unwrap();
    assert!(std::fs::metadata(&rom).unwrap().len() < 20_000);
    assert_eq!(header["tensors"]["file"], "rom.tensors.msgpack");
    assert!(tmp.join("rom.tensors.msgpack").is_file());

    // the same model as one JSON document (schema version 1, as earlier versions wrote it) validates the same
    let mut model = flexrom::app::rom_file::read_rom(&rom).unwrap();
    model.schema_version = 1;
    let mut old = serde_json::to_value(&model).unwrap();
    let old_path = tmp.join("old.json");
    std::fs::write(&old_path, old.to_string()).unwrap();
    let o = flexrom(&["validate", d, old_path.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let w: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(w["summary"], v["summary"]);
    assert_eq!(w["free_flight"], v["free_flight"]);

    // a damaged file: a matrix cut short
    old["phi"]["data"].as_array_mut().unwrap().pop();
    let bad_path = tmp.join("bad.json");
    std::fs::write(&bad_path, old.to_string()).unwrap();
    let o = flexrom(&["validate", d, bad_path.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("bad.json") && err.contains("phi"), "{err}");
    std::fs::remove_dir_all(&tmp).ok();
}

/// The cantilever's first mode rotates its tip 1.377 rad per free length of tip deflection, so the default
/// rotation limit of 0.8 rad holds it at 0.8 / 1.377 = 58.1 % of the free length (1.162 m of 2 m): a request
/// of 70 % is capped (and said), one of 50 % is not; `--max-rotation 1.0` (72.6 %) lifts the cap.
#[test]
fn fit_says_when_the_rotation_limit_caps_the_deflection() {
    let deck = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("bdf-examples/cantilever.bdf");
    let tmp = std::env::temp_dir().join(format!("flexrom-rom-cap-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let rom = tmp.join("rom.json");
    let (d, r) = (deck.to_str().unwrap(), rom.to_str().unwrap());
    let fit = |extra: &[&str]| {
        let mut a = vec!["fit", d, "--modes", "1", "--out", r];
        a.extend_from_slice(extra);
        let o = flexrom(&a);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let capped = fit(&["--max-tip-deflection", "0.7"]);
    assert!(
        capped.contains(
            "warning: the rotation limit 0.8 rad (--max-rotation) holds one mode below the requested deflection \
             1.4000 m (70.0 % of the free length 2.0000 m): mode 1 1.16"
        ),
        "{capped}"
    );
    assert!(!fit(&["--max-tip-deflection", "0.5"]).contains("rotation limit"));
    assert!(
        !fit(&["--max-tip-deflection", "0.7", "--max-rotation", "1.0"]).contains("rotation limit")
    );
    let o = flexrom(&["fit", d, "--modes", "1", "--out", r, "--max-rotation", "0"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--max-rotation 0:"));
    std::fs::remove_dir_all(&tmp).ok();
}
