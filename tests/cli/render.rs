//! ParaView's view of the output: `snapcap render` draws the revolved cap at the reference
//! state and at the fold (PNG) and reads every .pvd series and each state's field data
//! back with ParaView itself. Needs pvbatch and xvfb-run, which scripts/test.sh installs
//! (Debian's paraview, python3-paraview, xvfb): without them this test says so and checks
//! only the refusal.

use crate::common::{run, s, tmp};

fn paraview_installed() -> bool {
    std::env::var_os("PATH").is_some_and(|p| {
        std::env::split_paths(&p).any(|d| d.join("pvbatch").is_file())
            && std::env::split_paths(&p).any(|d| d.join("xvfb-run").is_file())
    })
}

/// Width and height from a PNG's IHDR chunk.
fn png_size(bytes: &[u8]) -> Option<(u32, u32)> {
    let signature = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
    if bytes.len() < 24 || bytes[..8] != signature || &bytes[12..16] != b"IHDR" {
        return None;
    }
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    Some((be(&bytes[16..20]), be(&bytes[20..24])))
}

#[test]
fn render_refuses_without_paraview_saying_how_to_get_it() {
    let d = tmp("render-missing");
    // A directory with a series (an empty directory is refused before ParaView is sought).
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("path.pvd"), "<VTKFile/>").unwrap();
    let (code, _, err) = crate::common::bin_with_path("/nonexistent", &["render", s(&d)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("pvbatch was not found"), "{err}");
    assert!(
        err.contains("apt-get install paraview python3-paraview xvfb"),
        "{err}"
    );
    let (code, _, err) = run(&["render", s(&d.join("missing"))]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("is not a directory"), "{err}");
}

#[test]
fn render_draws_both_models_and_paraview_reads_the_series_in_path_order() {
    if !paraview_installed() {
        eprintln!(
            "pvbatch or xvfb-run not on PATH: the rendering is not checked here (scripts/test.sh installs them)"
        );
        return;
    }
    let d = tmp("render");
    let vtk = d.join("vtk");
    let (code, shell, err) = run(&["shell", "--modes", "0", "--json", "--vtk", s(&vtk)]);
    assert_eq!(code, 0, "{err}");
    let (code, solid, err) = run(&[
        "solid",
        "--n_merid",
        "12",
        "--n_thick",
        "1",
        "--json",
        "--vtk",
        s(&vtk),
    ]);
    assert_eq!(code, 0, "{err}");
    let out = d.join("pictures");
    // A DISPLAY that names no X server (as a CI runner may set): the drawing must not
    // depend on it (pvbatch aborted with "bad X server connection" on one).
    let rendered = crate::common::bin()
        .env("DISPLAY", ":97")
        .args(["render", s(&vtk), "--out", s(&out), "--json"])
        .output()
        .expect("the snapcap binary runs");
    let (code, report, err) = (
        rendered.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&rendered.stdout).into_owned(),
        String::from_utf8_lossy(&rendered.stderr).into_owned(),
    );
    assert_eq!(code, 0, "{err}");
    let r: serde_json::Value = serde_json::from_str(&report).expect("one JSON report");
    let pictures = r["pictures"].as_array().unwrap();
    assert_eq!(pictures.len(), 2, "{report}");
    for (kind, record) in [("solid", &solid), ("shell", &shell)] {
        let rec: serde_json::Value = serde_json::from_str(record).unwrap();
        let file = out.join(format!("render_{kind}.png"));
        let bytes = std::fs::read(&file).expect("the picture is written");
        assert_eq!(png_size(&bytes), Some((1600, 760)), "{}", file.display());
        // A drawn picture, not a blank one: a white 1600 x 760 PNG is about 10 kB.
        assert!(
            bytes.len() > 50_000,
            "{}: {} bytes",
            file.display(),
            bytes.len()
        );
        let p = pictures
            .iter()
            .find(|p| {
                p["file"]
                    .as_str()
                    .is_some_and(|f| f.ends_with(&format!("render_{kind}.png")))
            })
            .unwrap_or_else(|| panic!("no {kind} picture in {report}"));
        // ParaView reads each state's kappa from the pieces' field data: 0 at the
        // reference state and the record's kappa_c at the fold.
        let kappa = p["kappa"].as_array().unwrap();
        assert_eq!(kappa[0].as_f64(), Some(0.0));
        let kc = rec["kappa_c"].as_f64().unwrap();
        assert!(
            (kappa[1].as_f64().unwrap() - kc).abs() <= 1e-12 * kc,
            "{kind}: {kappa:?} vs {kc}"
        );
        let range = p["range"].as_array().unwrap();
        assert!(range[0].as_f64().unwrap() <= range[1].as_f64().unwrap());
        if kind == "solid" {
            assert!(
                range[0].as_f64().unwrap() >= 0.0,
                "von Mises is never negative: {range:?}"
            );
        }
    }
    let series = r["series"].as_object().unwrap();
    for name in [
        "path.pvd",
        "path_to_fold.pvd",
        "shell_meridian.pvd",
        "shell_surface.pvd",
        "shell_meridian_to_fold.pvd",
        "shell_surface_to_fold.pvd",
    ] {
        let v = &series[name];
        assert_eq!(v["strictly_increasing"], true, "{name}: {v}");
        assert_eq!(
            v["steps"], v["paraview_steps"],
            "{name}: ParaView sees every step: {v}"
        );
        assert!(v["steps"].as_u64().unwrap() > 2, "{name}: {v}");
    }
}
