//! The snapcap command line: a thin layer over the harness. Each command reads its input
//! (a case with dotted-key overrides, a sweep or results file), calls the harness, writes
//! what the user asked for from the records, and ends with one exit status
//! ([`snapcap::exit::Failure`]: 0 success, 2 bad input, 3 a failed solve).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use snapcap::case::{Case, parse_value};
use snapcap::exit::{Failure, exit_code};
use snapcap::harness::{self, Solved};
use snapcap::models::shell::ShellProblem;
use snapcap::models::solid::SolidProblem;
use snapcap::output;
use snapcap::record::Model;
use snapcap::run::RunOptions;

#[derive(Parser)]
#[command(
    name = "snapcap",
    version,
    about = "When does a spherical cap snap under a localized curvature stimulus?"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Solve one cap with the 1D axisymmetric Koiter shell: kappa_c and the path.
    #[command(allow_negative_numbers = true)]
    Shell(Box<ShellArgs>),
    /// Solve one cap with the 2D axisymmetric finite-strain solid: kappa_c and the path.
    #[command(allow_negative_numbers = true)]
    Solid(Box<SolidArgs>),
    /// Solve one cap with both models: kappa_c of each with its discretisation error, and
    /// the ratio solid/shell with its uncertainty (bilayer too when the case asks for it).
    #[command(allow_negative_numbers = true)]
    Compare {
        #[command(flatten)]
        case: CaseArgs,
        #[command(flatten)]
        solid: SolidFlags,
        #[command(flatten)]
        run: RunFlags,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Run a sweep file's grid of caps in parallel, one JSON line per finished case.
    Sweep {
        /// Sweep file: a case file plus a [sweep] table.
        sweep: PathBuf,
        /// Results file (JSON lines), appended to.
        #[arg(long)]
        out: PathBuf,
        /// Skip cases already in the results file.
        #[arg(long)]
        resume: bool,
        /// Run only shard i of n (1-based), e.g. --shard 2/8 (a Slurm array task).
        #[arg(long, value_parser = parse_shard)]
        shard: Option<(usize, usize)>,
        /// Parallel jobs (default: all cores).
        #[arg(long)]
        jobs: Option<usize>,
    },
    /// Join the shards of a sweep into one results file, each case once.
    Merge {
        /// The sweep file the shards ran.
        sweep: PathBuf,
        /// Merged results file.
        #[arg(long)]
        out: PathBuf,
        /// Shard results files.
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
    },
    /// Figures (PNG, SVG) and tables (CSV, Markdown) from a results file.
    Report {
        /// Results file (JSON lines) of a sweep.
        results: PathBuf,
        /// Output directory.
        #[arg(long, default_value = "report")]
        out: PathBuf,
    },
    /// Active edge: theta_a* minimising kappa_c, and the smallest theta_a whose kappa_c
    /// stays within a tolerance of kappa_c^full.
    #[command(allow_negative_numbers = true)]
    Optimize {
        #[command(flatten)]
        case: CaseArgs,
        /// The model.
        #[arg(long, value_enum, default_value_t = Model::Shell)]
        model: Model,
        /// kappa_c may exceed kappa_c^full by this fraction (0 = not at all).
        #[arg(long, default_value_t = 0.0)]
        tolerance: f64,
        /// Precision of the brackets in theta_a / theta.
        #[arg(long, default_value_t = 1e-3)]
        precision: f64,
        /// Smallest theta_a / theta searched.
        #[arg(long, default_value_t = 0.2)]
        min_fraction: f64,
        #[arg(long)]
        json: bool,
    },
    /// The embedded default: the reference cap fully active, and its edge and bulk
    /// variants at theta_a/theta = 0.5 and 0.9, as a table (and results/ files).
    Demo {
        /// Directory for the demo's results.
        #[arg(long, default_value = "results")]
        out: PathBuf,
    },
    /// ParaView pictures (PNG) of a directory written by --vtk or the demo: the revolved
    /// cap at its reference state and at the fold (needs pvbatch, and xvfb-run without a
    /// display).
    Render {
        /// The VTK directory.
        vtk: PathBuf,
        /// Where the PNG files go (default: the VTK directory).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the script's report (pictures, each state's kappa as ParaView reads it,
        /// every .pvd series' time steps) as JSON.
        #[arg(long)]
        json: bool,
    },
}

/// `--shard i/n` with 1 <= i <= n.
fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("\"{s}\": --shard takes i/n with 1 <= i <= n, e.g. --shard 2/8");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if i >= 1 && i <= n {
        Ok((i, n))
    } else {
        Err(bad())
    }
}

/// The case keys every command takes as flags of the same name; a flag overrides the case
/// file (through the dotted-key overrides a sweep uses), and `--set KEY=VALUE` reaches any
/// key.
#[derive(Args, Clone, Debug, Default)]
struct CaseArgs {
    /// Case file (TOML); without it the source paper's reference cap.
    case: Option<PathBuf>,
    /// [cap] R: midsurface radius (mm), > 0.
    #[arg(allow_hyphen_values = true, long = "R")]
    radius: Option<f64>,
    /// [cap] h: thickness (mm), 0 < h < R.
    #[arg(long, allow_hyphen_values = true)]
    h: Option<f64>,
    /// [cap] theta: opening angle (rad), 0 < theta < pi.
    #[arg(long, allow_hyphen_values = true)]
    theta: Option<f64>,
    /// [active] config: edge | bulk | full.
    #[arg(long)]
    config: Option<String>,
    /// [active] theta_a: active region size (rad), 0 < theta_a <= theta.
    #[arg(allow_hyphen_values = true, long = "theta_a")]
    theta_a: Option<f64>,
    /// [active] fraction: theta_a / theta, in (0, 1].
    #[arg(long, allow_hyphen_values = true)]
    fraction: Option<f64>,
    /// [material] nu: Poisson ratio, -1 < nu <= 0.5.
    #[arg(long, allow_hyphen_values = true)]
    nu: Option<f64>,
    /// [material] E_active (MPa), > 0.
    #[arg(allow_hyphen_values = true, long = "E_active")]
    e_active: Option<f64>,
    /// [material] E_passive (MPa), > 0.
    #[arg(allow_hyphen_values = true, long = "E_passive")]
    e_passive: Option<f64>,
    /// [shell] elements: meridian elements.
    #[arg(long)]
    elements: Option<usize>,
    /// [shell] grading: mesh grading strength, 0 = uniform.
    #[arg(long, allow_hyphen_values = true)]
    grading: Option<f64>,
    /// [shell] gauss_points: Gauss points per element, 1..=5.
    #[arg(long = "gauss_points")]
    gauss_points: Option<usize>,
    /// [path] max_steps: largest number of continuation steps.
    #[arg(long = "max_steps")]
    max_steps: Option<usize>,
    /// [path] kappa_max_R: largest |kappa R| followed.
    #[arg(allow_hyphen_values = true, long = "kappa_max_R")]
    kappa_max_r: Option<f64>,
    /// Any case key as a dotted key and a TOML value, e.g. --set load.pressure=0.01
    /// --set edge.support=clamped (repeatable, applied after the named flags).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

/// The solid's keys as flags (of `solid` and `compare`).
#[derive(Args, Clone, Debug, Default)]
struct SolidFlags {
    /// [solid] n_thick: elements through the thickness.
    #[arg(long = "n_thick")]
    n_thick: Option<usize>,
    /// [solid] n_merid: elements along the meridian.
    #[arg(long = "n_merid")]
    n_merid: Option<usize>,
    /// [stimulus] kind: gradient | bilayer | layers (a layer list needs a case file).
    #[arg(long)]
    stimulus: Option<String>,
    /// [solid] mesher: builtin | gmsh.
    #[arg(long)]
    mesher: Option<String>,
    /// [solid] mesh: a MSH 4.1 file of the cap section (overrides the mesher).
    #[arg(long)]
    mesh: Option<String>,
    /// [solid] solver: auto | skyline | sparse (the tangent's factorisation).
    #[arg(long)]
    solver: Option<String>,
    /// [solid] modes: the solid's symmetry check, harmonics n = 2..=MODES (0: off; unset: 16
    /// where it applies, off under a follower pressure or an edge moment).
    #[arg(long = "modes")]
    modes: Option<usize>,
}

#[derive(Args)]
struct SolidOutputs {
    /// Write the solid's first bifurcation mode on the revolved body (VTU: hexahedra and
    /// wedges, point data `mode`), if its check (--modes) found one.
    #[arg(long)]
    mode: Option<PathBuf>,
    /// Write the path as CSV (with the symmetry check: each harmonic's eigenvalue of K_n
    /// nearest zero, lambda_n2..lambda_nN, up to the first fold).
    #[arg(long)]
    path: Option<PathBuf>,
}

#[derive(Args)]
struct ShellArgs {
    #[command(flatten)]
    case: CaseArgs,
    #[command(flatten)]
    run: RunFlags,
    /// Print one JSON object on stdout (everything else goes to stderr).
    #[arg(long)]
    json: bool,
    /// Write the path as CSV.
    #[arg(long)]
    path: Option<PathBuf>,
    /// Write the meridian at the start and at the fold as CSV.
    #[arg(long)]
    profile: Option<PathBuf>,
    /// Write VTU files (meridian polyline and revolved surface) and .pvd series here.
    #[arg(long)]
    vtk: Option<PathBuf>,
    /// Write the first bifurcation's mode on the revolved surface (VTU), if there is one.
    #[arg(long)]
    mode: Option<PathBuf>,
    /// Check the harmonics n = 2..=MODES for symmetry breaking up to the fold (0: off).
    #[arg(long, default_value_t = snapcap::case::limits::DEFAULT_MODES)]
    modes: usize,
}

#[derive(Args)]
struct SolidArgs {
    #[command(flatten)]
    case: CaseArgs,
    #[command(flatten)]
    solid: SolidFlags,
    #[command(flatten)]
    outputs: SolidOutputs,
    #[command(flatten)]
    run: RunFlags,
    /// Write VTU files of the reference state, the fold and every path point, with .pvd
    /// series (kappa as time; arclength as time) into this directory.
    #[arg(long)]
    vtk: Option<PathBuf>,
    /// Print one JSON object on stdout (everything else goes to stderr).
    #[arg(long)]
    json: bool,
}

type Overrides = Vec<(String, toml::Value)>;

impl CaseArgs {
    /// The named flags and `--set` as dotted-key overrides, in that order.
    fn overrides(&self) -> Result<Overrides, Failure> {
        if self.theta_a.is_some() && self.fraction.is_some() {
            return Err(Failure::BadInput(
                "active.theta_a: give either --theta_a or --fraction, not both".into(),
            ));
        }
        let mut o: Overrides = Vec::new();
        let mut float = |key: &str, v: Option<f64>| {
            if let Some(v) = v {
                o.push((key.into(), toml::Value::Float(v)));
            }
        };
        float("cap.R", self.radius);
        float("cap.h", self.h);
        float("cap.theta", self.theta);
        float("active.theta_a", self.theta_a);
        float("active.fraction", self.fraction);
        float("material.nu", self.nu);
        float("material.E_active", self.e_active);
        float("material.E_passive", self.e_passive);
        float("shell.grading", self.grading);
        float("path.kappa_max_R", self.kappa_max_r);
        if let Some(v) = &self.config {
            o.push(("active.config".into(), toml::Value::String(v.clone())));
        }
        for (key, v) in [
            ("shell.elements", self.elements),
            ("shell.gauss_points", self.gauss_points),
            ("path.max_steps", self.max_steps),
        ] {
            if let Some(v) = v {
                o.push((key.into(), integer(v)));
            }
        }
        for s in &self.set {
            let (k, v) = s.split_once('=').ok_or_else(|| {
                Failure::BadInput(format!(
                    "--set \"{s}\": use --set KEY=VALUE with a dotted case key, e.g. --set cap.h=0.5"
                ))
            })?;
            o.push((k.trim().into(), parse_value(v.trim())));
        }
        Ok(o)
    }

    /// The case: the file (or the reference cap) with every override, validated.
    fn load(&self, extra: Overrides) -> Result<Case, Failure> {
        let mut o = self.overrides()?;
        o.extend(extra);
        let file = self.case.as_ref().map(|p| p.display().to_string());
        Ok(Case::load(file.as_deref(), &o)?)
    }
}

/// What a single run computes beyond kappa_c (both on by default; sweeps have their own
/// defaults, both off).
#[derive(clap::Args, Debug)]
struct RunFlags {
    /// Skip kappa_c's discretisation-error estimate (the refined runs): kappa_c alone.
    #[arg(long)]
    no_error_estimate: bool,
    /// Stop the path once the first fold is located (no inverted branch).
    #[arg(long)]
    stop_at_fold: bool,
}

impl RunFlags {
    fn options(&self, base: RunOptions) -> RunOptions {
        RunOptions {
            error_estimates: base.error_estimates && !self.no_error_estimate,
            after_fold: base.after_fold && !self.stop_at_fold,
            ..base
        }
    }
}

fn integer(v: usize) -> toml::Value {
    toml::Value::Integer(i64::try_from(v).unwrap_or(i64::MAX))
}

impl SolidFlags {
    fn overrides(&self) -> Overrides {
        let mut o: Overrides = Vec::new();
        if let Some(v) = self.n_thick {
            o.push(("solid.n_thick".into(), integer(v)));
        }
        if let Some(v) = self.n_merid {
            o.push(("solid.n_merid".into(), integer(v)));
        }
        if let Some(v) = self.modes {
            o.push(("solid.modes".into(), integer(v)));
        }
        for (key, v) in [
            ("stimulus.kind", &self.stimulus),
            ("solid.mesher", &self.mesher),
            ("solid.mesh", &self.mesh),
            ("solid.solver", &self.solver),
        ] {
            if let Some(v) = v {
                o.push((key.into(), toml::Value::String(v.clone())));
            }
        }
        o
    }
}

/// A spinner on a terminal's stderr (hidden otherwise: output stays clean in pipes).
fn spinner() -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new_spinner();
    if let Ok(style) = ProgressStyle::with_template("{spinner} {msg} [{elapsed}]") {
        pb.set_style(style);
    }
    pb
}

/// Solves `case` with model `M`, showing the path's progress.
fn solve_with_progress<M: snapcap::model::CapModel>(
    case: &Case,
    options: &RunOptions,
) -> Result<Solved<M>, Failure> {
    let pb = spinner();
    let radius = case.cap.radius;
    let solved = harness::solve::<M>(case, options, &mut |q| {
        pb.set_message(format!(
            "{}: lambda R = {:.4}, s = {:.3}",
            M::NAME,
            q.lambda * radius,
            q.s
        ));
        pb.tick();
    });
    pb.finish_and_clear();
    solved
}

/// Prints a record as JSON or text, then says whether the solve failed.
fn finish<M: snapcap::model::CapModel>(
    case: &Case,
    solved: &Solved<M>,
    json: bool,
) -> Result<(), Failure> {
    if json {
        println!(
            "{}",
            serde_json::to_string(&solved.result).expect("serialisable")
        );
    } else {
        println!("{}", output::text::single(case, &solved.result));
    }
    match solved.failed() {
        Some(why) => Err(Failure::Solve(why)),
        None => Ok(()),
    }
}

fn shell(args: ShellArgs) -> Result<(), Failure> {
    let case = args.case.load(Vec::new())?;
    let options = args.run.options(RunOptions {
        modes: args.modes,
        ..RunOptions::single()
    });
    let solved = solve_with_progress::<ShellProblem>(&case, &options)?;
    let (run, result) = (&solved.run, &solved.result);
    if let Some(file) = &args.mode
        && let Some(b) = result.shell().and_then(|s| s.bifurcation.as_ref())
    {
        let b = run
            .symmetry
            .loss
            .as_ref()
            .filter(|l| l.n == b.n)
            .ok_or_else(|| Failure::Solve("the bifurcation state is not in the run".into()))?;
        let local = snapcap::models::shell::symmetry::bifurcation_mode(&run.model, b)
            .ok_or_else(|| Failure::Solve("the mode's inverse iteration failed".into()))?;
        // The bifurcation lies between path points: no arclength of its own.
        let tag = output::shell_vtk::StateTag {
            kappa: run.model.loads_at(b.value).0,
            parameter: b.value,
            arclength: f64::NAN,
        };
        output::shell_vtk::write_mode(file, &run.model.model, &b.state, tag, b.n, &local)
            .map_err(|e| Failure::write(file, e))?;
    }
    if let Some(p) = &args.path {
        output::csv::write_path(&run.model.path_rows(&run.path, args.modes), p)
            .map_err(|e| Failure::write(p, e))?;
    }
    if let Some(d) = &args.vtk {
        output::shell_vtk::write_shell_vtk(run, d).map_err(|e| Failure::write(d, e))?;
    }
    if let Some(p) = &args.profile {
        output::csv::write_profile(
            &run.model
                .profile_rows(run.snap.as_ref().map(|s| (s.value, s.u.as_slice()))),
            p,
        )
        .map_err(|e| Failure::write(p, e))?;
    }
    finish(&case, &solved, args.json)
}

fn solid(args: SolidArgs) -> Result<(), Failure> {
    let case = args.case.load(args.solid.overrides())?;
    let solved =
        solve_with_progress::<SolidProblem>(&case, &args.run.options(RunOptions::single()))?;
    if let Some(dir) = &args.vtk {
        output::solid_vtk::write_vtk(&solved.run, dir).map_err(|e| Failure::write(dir, e))?;
    }
    if let Some(p) = &args.outputs.path {
        output::csv::write_solid_path(&solved.run.model.path_rows(&solved.run.path), p)
            .map_err(|e| Failure::write(p, e))?;
    }
    if let Some(file) = &args.outputs.mode
        && let Some(b) = solved.result.solid().and_then(|s| s.bifurcation.as_ref())
    {
        let model = &solved.run.model;
        let b = solved
            .run
            .symmetry
            .loss
            .as_ref()
            .filter(|l| l.n == b.n)
            .ok_or_else(|| Failure::Solve("the bifurcation state is not in the run".into()))?;
        let abc = snapcap::models::solid::symmetry::solid_bifurcation_mode(model, b)
            .ok_or_else(|| Failure::Solve("the mode's inverse iteration failed".into()))?;
        let radius = case.cap.radius;
        let kpp = model.cap.params.kappa_per_parameter();
        let tag = output::vtk::StateTag {
            kappa: b.value * kpp,
            parameter: b.value,
            arclength: f64::NAN,
        };
        output::solid_vtk::write_mode(file, &model.cap.model, &b.state, radius, tag, b.n, &abc)
            .map_err(|e| Failure::write(file, e))?;
    }
    finish(&case, &solved, args.json)
}

fn compare(args: CaseArgs, solid: SolidFlags, run: RunFlags, json: bool) -> Result<(), Failure> {
    let case = args.load(solid.overrides())?;
    let pb = spinner();
    pb.set_message("compare: shell and solid, with refinement pairs");
    pb.enable_steady_tick(std::time::Duration::from_millis(200));
    harness::comparable(&case)?;
    let r = harness::compare(&case, run.options(RunOptions::single()));
    pb.finish_and_clear();
    if json {
        println!("{}", serde_json::to_string(&r).expect("serialisable"));
    } else {
        println!("{}", output::text::compare(&case, &r));
    }
    match [&r.shell, &r.solid].iter().find_map(|o| o.error()) {
        Some(e) => Err(Failure::Solve(e.to_string())),
        None => Ok(()),
    }
}

fn sweep_cmd(
    sweep: &Path,
    out: &Path,
    resume: bool,
    shard: Option<(usize, usize)>,
    jobs: Option<usize>,
) -> Result<(), Failure> {
    let spec = snapcap::sweep::SweepSpec::from_file(sweep).map_err(Failure::bad)?;
    let s = snapcap::sweep::run_sweep(
        &spec,
        out,
        resume,
        shard,
        jobs,
        std::io::stderr().is_terminal(),
    )?;
    eprintln!(
        "sweep: {} cases, {} in this shard, {} already done, {} run ({} with a failed model) -> {}",
        s.total,
        s.in_shard,
        s.skipped,
        s.ran,
        s.failed,
        out.display()
    );
    Ok(())
}

fn merge_cmd(sweep: &Path, out: &Path, inputs: &[PathBuf]) -> Result<(), Failure> {
    let spec = snapcap::sweep::SweepSpec::from_file(sweep).map_err(Failure::bad)?;
    let paths: Vec<&Path> = inputs.iter().map(|p| p.as_path()).collect();
    let s = snapcap::sweep::merge(&spec, &paths, out).map_err(Failure::bad)?;
    for (f, l, e) in &s.bad_lines {
        eprintln!("warning: {f} line {l} is not a valid record ({e}); skipped");
    }
    eprintln!(
        "merge: {} of {} cases written to {}",
        s.written,
        s.cases,
        out.display()
    );
    if s.missing.is_empty() {
        return Ok(());
    }
    for (i, v) in &s.missing {
        eprintln!("missing case {i}: {v}");
    }
    Err(Failure::Solve(format!(
        "{} cases are missing",
        s.missing.len()
    )))
}

fn report_cmd(results: &Path, out: &Path) -> Result<(), Failure> {
    if !results.exists() {
        return Err(Failure::BadInput(format!(
            "results file {} does not exist",
            results.display()
        )));
    }
    let r = snapcap::sweep::read_results(results).map_err(Failure::bad)?;
    for (l, e) in &r.bad_lines {
        eprintln!(
            "warning: {} line {l} is not a valid record ({e}); the rest is used",
            results.display()
        );
    }
    if r.records.is_empty() {
        return Err(Failure::BadInput(format!(
            "{} holds no valid record: nothing to report",
            results.display()
        )));
    }
    let (written, skipped, _) =
        snapcap::figures::report(&r.records, out).map_err(|e| Failure::write(out, e))?;
    for s in &skipped {
        eprintln!("skipped {s}");
    }
    eprintln!(
        "report: {} records -> {}: figures {} (PNG and SVG), cases.csv, cases.md, summary.json",
        r.records.len(),
        out.display(),
        written.join(", ")
    );
    Ok(())
}

fn optimize_cmd(
    args: CaseArgs,
    settings: snapcap::optimize::OptimizeSettings,
    json: bool,
) -> Result<(), Failure> {
    let case = args.load(Vec::new())?;
    settings.validate()?;
    let pb = spinner();
    let model = settings.model.name();
    let opt = snapcap::optimize::optimize_case(&case, &settings, &|f| {
        pb.set_message(format!("optimize ({model}): theta_a/theta = {f:.4}"));
        pb.tick();
    });
    pb.finish_and_clear();
    let opt = opt?;
    if json {
        println!("{}", serde_json::to_string(&opt).expect("serialisable"));
    } else {
        println!(
            "{}",
            output::text::optimum(&case, model, &opt, settings.min_fraction)
        );
    }
    Ok(())
}

/// The demo's caps: (name, case) solved by both models, then the shell alone over
/// theta_a/theta for the source paper's curves.
fn demo_caps() -> (Vec<(&'static str, Case)>, Vec<Case>) {
    let cap = |radius: f64, h: f64, theta: f64, config: &str, fraction: Option<f64>| {
        let mut o: Overrides = vec![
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

fn demo(out: &Path) -> Result<(), Failure> {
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
    let pb = spinner();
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
        Some(snapcap::record::ModelOutcome::Solved(Box::new(
            ref_shell.result.clone(),
        ))),
        Some(snapcap::record::ModelOutcome::Solved(Box::new(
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
    snapcap::figures::report(&records, &figures).map_err(|e| Failure::write(&figures, e))?;
    let vtk = out.join("vtk");
    output::shell_vtk::write_shell_vtk(&ref_shell.run, &vtk)
        .map_err(|e| Failure::write(&vtk, e))?;
    let csv = out.join("reference_shell_path.csv");
    output::csv::write_path(&ref_shell.run.model.path_rows(&ref_shell.run.path, 0), &csv)
        .map_err(|e| Failure::write(&csv, e))?;
    output::solid_vtk::write_vtk(&ref_solid.run, &vtk).map_err(|e| Failure::write(&vtk, e))?;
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

/// `snapcap render`: ParaView's pictures of a VTK directory.
fn render_cmd(vtk: &Path, out: Option<&Path>, json: bool) -> Result<(), Failure> {
    if !vtk.is_dir() {
        return Err(Failure::BadInput(format!(
            "{} is not a directory: give the directory `--vtk` or the demo wrote",
            vtk.display()
        )));
    }
    let out = out.unwrap_or(vtk);
    let r = output::render::render(vtk, out).map_err(|e| match e {
        output::render::RenderError::NotInstalled(_) => Failure::BadInput(e.to_string()),
        output::render::RenderError::Failed(_) => Failure::Solve(e.to_string()),
    })?;
    if json {
        println!("{}", serde_json::to_string(&r).expect("serialisable"));
        return Ok(());
    }
    for p in &r.pictures {
        if let Some(f) = p["file"].as_str() {
            println!("{f}");
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::new().filter("SNAPCAP_LOG")).init();
    let cli = Cli::parse();
    exit_code(match cli.command {
        Command::Shell(a) => shell(*a),
        Command::Solid(a) => solid(*a),
        Command::Demo { out } => demo(&out),
        Command::Render { vtk, out, json } => render_cmd(&vtk, out.as_deref(), json),
        Command::Compare {
            case,
            solid,
            run,
            json,
        } => compare(case, solid, run, json),
        Command::Sweep {
            sweep,
            out,
            resume,
            shard,
            jobs,
        } => sweep_cmd(&sweep, &out, resume, shard, jobs),
        Command::Merge { sweep, out, inputs } => merge_cmd(&sweep, &out, &inputs),
        Command::Report { results, out } => report_cmd(&results, &out),
        Command::Optimize {
            case,
            model,
            tolerance,
            precision,
            min_fraction,
            json,
        } => optimize_cmd(
            case,
            snapcap::optimize::OptimizeSettings {
                model,
                tolerance,
                precision,
                min_fraction,
            },
            json,
        ),
    })
}
