//! The JSON contract (the README's `--json` key lists): scripts depend on the keys of
//! `shell --json`, `solid --json`, `compare --json` and of a sweep's result lines, so the
//! set of key paths of each is compared with the stored list in tests/data/json_keys/.
//! A deliberate change of the contract rewrites the lists with SNAPCAP_BLESS_KEYS=1 and
//! says so in its commit.

use std::collections::BTreeSet;

use crate::common::{run, tmp};

/// Every key path of a JSON value ("shell.bifurcation.n"), objects only (array elements
/// are data, not keys).
fn key_paths(v: &serde_json::Value, prefix: &str, out: &mut BTreeSet<String>) {
    if let Some(map) = v.as_object() {
        for (k, x) in map {
            let p = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            key_paths(x, &p, out);
            out.insert(p);
        }
    }
}

fn check(name: &str, json: &str) {
    let v: serde_json::Value = serde_json::from_str(json.trim()).expect("one JSON object");
    let mut keys = BTreeSet::new();
    key_paths(&v, "", &mut keys);
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/json_keys")
        .join(format!("{name}.txt"));
    let text: String = keys.iter().map(|k| format!("{k}\n")).collect();
    if std::env::var_os("SNAPCAP_BLESS_KEYS").is_some() {
        std::fs::write(&file, &text).unwrap();
        return;
    }
    let stored: BTreeSet<String> = std::fs::read_to_string(&file)
        .unwrap_or_else(|e| panic!("{}: {e}", file.display()))
        .lines()
        .map(String::from)
        .collect();
    let added: Vec<_> = keys.difference(&stored).collect();
    let lost: Vec<_> = stored.difference(&keys).collect();
    assert!(
        added.is_empty() && lost.is_empty(),
        "{name}: keys added {added:?}, keys lost {lost:?}"
    );
}

#[test]
fn shell_json_keys_are_the_contract() {
    let (code, out, err) = run(&["shell", "--json", "--config", "edge", "--fraction", "0.5"]);
    assert_eq!(code, 0, "{err}");
    check("shell_edge", &out);
    let clamped = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/cases/clamped_pressure.toml"
    );
    let (code, out, err) = run(&["shell", clamped, "--json"]);
    assert_eq!(code, 0, "{err}");
    check("shell_clamped_pressure", &out);
}

#[test]
fn solid_json_keys_are_the_contract() {
    let (code, out, err) = run(&["solid", "--json", "--n_merid", "12"]);
    assert_eq!(code, 0, "{err}");
    check("solid", &out);
}

#[test]
fn compare_and_sweep_keys_are_the_contract() {
    let d = tmp("json-keys");
    let case = d.join("bilayer.toml");
    std::fs::write(
        &case,
        "[stimulus]\nkind = \"bilayer\"\n[solid]\nn_merid = 12\n",
    )
    .unwrap();
    let (code, out, err) = run(&["compare", case.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    check("compare_bilayer", &out);
    let sweep = d.join("sweep.toml");
    std::fs::write(
        &sweep,
        "[solid]\nn_merid = 12\n[sweep]\n\"cap.h\" = [1.0]\nmodels = [\"shell\", \"solid\"]\nkeep_path = true\nerror_estimates = true\n",
    )
    .unwrap();
    let results = d.join("results.jsonl");
    let _ = std::fs::remove_file(&results);
    let (code, _, err) = run(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        results.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let line = std::fs::read_to_string(&results).unwrap();
    check("sweep_line", line.lines().next().unwrap());
}

/// GOAL: a record read back is the model's that wrote it: each model's `--json` parses
/// into a `CapResult` whose own fields are that model's (the untagged extras once read a
/// solid record as a shell's, every shell key being one a solid record has too).
#[test]
fn each_models_record_reads_back_as_its_own() {
    let (code, out, err) = run(&["shell", "--json", "--no-error-estimate", "--modes", "0"]);
    assert_eq!(code, 0, "{err}");
    let shell: snapcap::record::CapResult = serde_json::from_str(out.trim()).unwrap();
    assert!(shell.shell().is_some() && shell.solid().is_none());
    let (code, out, err) = run(&["solid", "--json", "--no-error-estimate", "--n_merid", "16"]);
    assert_eq!(code, 0, "{err}");
    let solid: snapcap::record::CapResult = serde_json::from_str(out.trim()).unwrap();
    assert!(solid.solid().is_some() && solid.shell().is_none());
    // And what it wrote comes back unchanged.
    assert_eq!(
        serde_json::to_value(&solid).unwrap(),
        serde_json::from_str::<serde_json::Value>(out.trim()).unwrap()
    );
}

/// GOAL: a record whose depth is NaN (a general body's: no cap depth) is written with null
/// there and reads back, NaN again (issue 23 #2: body records did not read back, so resume
/// re-ran them, merge and report refused them and Python's sweep returned nothing).
#[test]
fn a_record_with_nan_depth_reads_back() {
    let (code, out, err) = run(&["shell", "--json", "--no-error-estimate", "--modes", "0"]);
    assert_eq!(code, 0, "{err}");
    let mut v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    v["depth"] = serde_json::Value::Null;
    v["theta_a_over_sqrt_h_R"] = serde_json::Value::Null;
    let r: snapcap::record::CapResult = serde_json::from_value(v.clone()).unwrap();
    assert!(r.depth.is_nan() && r.theta_a_over_sqrt_h_r.is_nan());
    assert_eq!(serde_json::to_value(&r).unwrap(), v);
}
