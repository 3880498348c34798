//! Helpers shared by the root's integration tests: running the binary as a user does, and
//! scratch directories.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The snapcap binary as a command.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_snapcap"))
}

/// Runs the snapcap binary with `args`: (exit code, stdout, stderr).
pub fn run(args: &[&str]) -> (i32, String, String) {
    let out = bin().args(args).output().expect("the snapcap binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh scratch directory for one test.
pub fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snapcap-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A path as &str (the test paths are UTF-8).
pub fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

/// The linear response of a solid model at its reference state to the load parameter
/// `p`: u = u0 - p K^-1 dR/dlambda (one Newton step from the stress-free state, exact in
/// the small-strain limit).
pub fn linear_response(m: &solid2d::model::SolidModel, p: f64) -> Vec<f64> {
    let n = m.ndof();
    let u0 = m.reference_state();
    let mut k = vec![0.0; m.tangent_pattern().len()];
    let mut rl = vec![0.0; n];
    m.assemble(&u0, 0.0, None, Some(&mut k), Some(&mut rl));
    let mut ldlt = snapcap::linalg::SkylineLdlt::from_pattern(n, m.tangent_pattern());
    ldlt.load(&k);
    ldlt.factor()
        .expect("a regular tangent at the reference state");
    let mut du: Vec<f64> = rl.iter().map(|v| -p * v).collect();
    ldlt.solve_in_place(&mut du);
    u0.iter().zip(&du).map(|(a, b)| a + b).collect()
}

/// The names of a VTK piece's point data arrays.
pub fn point_data_names(piece: &vtkio::model::UnstructuredGridPiece) -> Vec<String> {
    use vtkio::model::Attribute;
    piece
        .data
        .point
        .iter()
        .map(|a| match a {
            Attribute::DataArray(d) => d.name.clone(),
            Attribute::Field { name, .. } => name.clone(),
        })
        .collect()
}

/// The timesteps of a .pvd collection, in file order.
pub fn pvd_times(path: &Path) -> Vec<f64> {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .filter_map(|l| l.split("timestep=\"").nth(1))
        .filter_map(|t| t.split('"').next())
        .map(|t| t.parse().expect("a number"))
        .collect()
}

/// Writes the sweep file `name`.toml with `text` into `dir` and runs it into a fresh
/// `name`.jsonl: (exit code, stderr, the results file).
pub fn run_sweep(dir: &Path, name: &str, text: &str) -> (i32, String, PathBuf) {
    let sweep = dir.join(format!("{name}.toml"));
    std::fs::write(&sweep, text).unwrap();
    let out = dir.join(format!("{name}.jsonl"));
    let _ = std::fs::remove_file(&out);
    let (code, _, err) = run(&["sweep", s(&sweep), "--out", s(&out)]);
    (code, err, out)
}

/// Runs the snapcap binary with `args` and the environment's PATH set to `path`.
pub fn bin_with_path(path: &str, args: &[&str]) -> (i32, String, String) {
    let out = bin()
        .env("PATH", path)
        .args(args)
        .output()
        .expect("the snapcap binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
