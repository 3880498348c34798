//! `snapcap demo`: the embedded default run, five caps of the source paper by both models,
//! the shell's kappa_c/kappa_c^full curves, figures, VTK and ParaView's pictures; the
//! binary's `demo` command calls [`demo`].

use std::path::Path;

use crate::case::Case;
use crate::exit::Failure;
use crate::harness;
use crate::models::shell::ShellProblem;
use crate::models::solid::SolidProblem;
use crate::output;
use crate::record::Model;
use crate::run::RunOptions;

/// The demo's caps: (name, case) solved by both models, then the shell alone over
/// theta_a/theta for the source paper's curves.
pub fn demo_caps() -> (Vec<(&'static str, Case)>, Vec<Case>) {
    let cap = |radius: f64, h: f64, theta: f64, config: &str, fraction: Option<f64>| {
        let mut o: Vec<(String, toml::Value)> = vec![
            ("cap.R".into(), toml::Value::Float(radius)),
            ("cap.h".into(), toml::Value::Float(h)),
            ("cap.theta".into(), toml::Value::Float(theta)),
            ("active.config".into(), toml::Value::String(config.into())),
        ];
        if let Some(f) = fraction {
            o.push(("active.fraction".into(), toml::Value::Float(f)));
        }
        Case::default()
            .with_overrides(&o)
            .expect("the demo's caps are valid")
    };
    let both = vec![
        ("reference, full", cap(25.0, 1.0, 0.8, "full", None)),
        (
            "reference, edge 0.6",
            cap(25.0, 1.0, 0.8, "edge", Some(0.6)),
        ),
        (
            "reference, bulk 0.9",
            cap(25.0, 1.0, 0.8, "bulk", Some(0.9)),
        ),
        (
            "thin (h/R 0.015), full",
            cap(45.25, 0.7, 0.52, "full", None),
        ),
        (
            "thick (h/R 0.135), full",
            cap(9.65, 1.3, 1.14, "full", None),
        ),
    ];
    let mut shell_only = Vec::new();
    for config in ["edge", "bulk"] {
        for k in 0..=12 {
            let f = 0.4 + 0.05 * k as f64;
            if f < 1.0 - 1e-9 {
                shell_only.push(cap(25.0, 1.0, 0.8, config, Some(f)));
            }
        }
    }
    (both, shell_only)
}

/// Runs the demo into `out`: solves its caps (both models on five, the shell alone on the
/// kappa_c/kappa_c^full curves; in parallel), prints the summary table, writes
/// `demo.jsonl`, the report's figures and tables in `figures/` (drawn from the records),
/// the reference cap's ParaView series in `vtk/` (from its field records), its path table
/// and ParaView's pictures when ParaView is installed. `show_progress` shows a spinner on
/// stderr.
pub fn demo(out: &Path, show_progress: bool) -> Result<(), Failure> {
    use rayon::prelude::*;
    let t0 = std::time::Instant::now();
    let (both, shell_only) = demo_caps();
    eprintln!(
        "snapcap demo: {} caps with shell and solid, {} with the shell alone ...",
        both.len(),
        shell_only.len()
    );
    let full = RunOptions {
        keep_path: true,
        ..RunOptions::single()
    };
    let quick = RunOptions {
        error_estimates: false,
        ..RunOptions::single()
    };
    let pb = if show_progress {
        let pb = indicatif::ProgressBar::new_spinner();
        if let Ok(style) = indicatif::ProgressStyle::with_template("{spinner} {msg} [{elapsed}]") {
            pb.set_style(style);
        }
        pb
    } else {
        indicatif::ProgressBar::hidden()
    };
    pb.set_message("demo: solving");
    pb.enable_steady_tick(std::time::Duration::from_millis(200));
    // The reference cap is solved once, its runs kept for ParaView.
    let reference = &both[0].1;
    let (ref_shell, ref_solid) = rayon::join(
        || harness::solve::<ShellProblem>(reference, &full, &mut |_| {}),
        || harness::solve::<SolidProblem>(reference, &full, &mut |_| {}),
    );
    let (ref_shell, ref_solid) = (ref_shell?, ref_solid?);
    let mut records = vec![harness::record(
        reference,
        &[Model::Shell, Model::Solid],
        Some(crate::record::ModelOutcome::Solved(Box::new(
            ref_shell.result.clone(),
        ))),
        Some(crate::record::ModelOutcome::Solved(Box::new(
            ref_solid.result.clone(),
        ))),
    )];
    records.extend(
        both[1..]
            .par_iter()
            .map(|(_, c)| harness::evaluate_case(c, &[Model::Shell, Model::Solid], full))
            .collect::<Vec<_>>(),
    );
    records.extend(
        shell_only
            .par_iter()
            .map(|c| harness::evaluate_case(c, &[Model::Shell], quick))
            .collect::<Vec<_>>(),
    );
    pb.finish_and_clear();
    let names: Vec<&str> = both.iter().map(|(n, _)| *n).collect();
    println!("{}", output::text::demo(&names, &records));
    std::fs::create_dir_all(out).map_err(|e| Failure::write(out, e))?;
    let lines: String = records
        .iter()
        .map(|r| serde_json::to_string(r).expect("serialisable") + "\n")
        .collect();
    let jsonl = out.join("demo.jsonl");
    std::fs::write(&jsonl, lines).map_err(|e| Failure::write(&jsonl, e))?;
    let figures = out.join("figures");
    crate::figures::report(&records, &figures).map_err(|e| Failure::write(&figures, e))?;
    let vtk = out.join("vtk");
    let (shell, solid) = (&ref_shell.run, &ref_solid.run);
    let snap = shell.snap.as_ref().map(|s| (s.value, s.u.as_slice()));
    output::series::write_shell_series(&vtk, &shell.model.path_fields(&shell.path, snap))
        .map_err(|e| Failure::write(&vtk, e))?;
    let csv = out.join("reference_shell_path.csv");
    output::csv::write_path(&shell.model.path_table(&shell.path), &csv)
        .map_err(|e| Failure::write(&csv, e))?;
    output::series::write_solid_series(&vtk, &solid.model.path_fields(&solid.path))
        .map_err(|e| Failure::write(&vtk, e))?;
    let solved = t0.elapsed().as_secs_f64();
    let pictures = match output::render::render(&vtk, &figures) {
        Ok(r) => format!(
            "; ParaView pictures of the snap: {}",
            r.pictures
                .iter()
                .filter_map(|p| p["file"].as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Err(output::render::RenderError::NotInstalled(what)) => {
            eprintln!(
                "ParaView pictures not drawn: {what} was not found; {}",
                output::render::INSTALL_HINT.replace("DIR", &vtk.display().to_string())
            );
            String::new()
        }
        Err(e) => {
            eprintln!("warning: ParaView pictures not drawn: {e}");
            String::new()
        }
    };
    println!(
        "results in {}: demo.jsonl (JSON lines), figures/ (PNG, SVG, cases.csv, cases.md), vtk/ (ParaView: path.pvd, shell_surface.pvd), reference_shell_path.csv; solved in {solved:.1} s{pictures}",
        out.display(),
    );
    Ok(())
}
