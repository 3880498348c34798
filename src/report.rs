//! Derived figures of MODEL.md section 2, the machine-readable result (DESIGN.md), and
//! the CSV records of a path and of meridian profiles.

use serde::Serialize;
use shell1d::ShellParams;

use crate::shell::ShellRun;

/// The figures every report carries.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Derived {
    /// kappa_c R (dimensionless).
    pub kappa_c_r: Option<f64>,
    /// C = kappa_c R (1 + nu) sqrt(h/R) / theta (Pezzulla et al. 2018).
    pub prefactor: Option<f64>,
    /// theta / sqrt(h/R).
    pub depth: f64,
    /// theta_a / sqrt(h/R).
    pub theta_a_over_sqrt_h_r: f64,
    /// kappa_c / kappa_c^full of the same cap.
    pub kappa_c_over_full: Option<f64>,
}

impl Derived {
    pub fn new(p: &ShellParams, kappa_c: Option<f64>, kappa_c_full: Option<f64>) -> Self {
        Self::of_cap(
            [p.radius, p.h, p.theta, p.theta_a_eff(), p.nu],
            kappa_c,
            kappa_c_full,
        )
    }

    /// From the cap's `[R, h, theta, theta_a, nu]`.
    pub fn of_cap(cap: [f64; 5], kappa_c: Option<f64>, kappa_c_full: Option<f64>) -> Self {
        let [radius, h, theta, theta_a, nu] = cap;
        let s = (h / radius).sqrt();
        Derived {
            kappa_c_r: kappa_c.map(|k| k * radius),
            prefactor: kappa_c.map(|k| k * radius * (1.0 + nu) * s / theta),
            depth: theta / s,
            theta_a_over_sqrt_h_r: theta_a / s,
            kappa_c_over_full: match (kappa_c, kappa_c_full) {
                (Some(k), Some(f)) => Some(k / f),
                _ => None,
            },
        }
    }
}

/// The JSON object of `snapcap shell --json` (DESIGN.md's contract).
#[derive(Clone, Debug, Serialize)]
pub struct ShellResult {
    pub model: &'static str,
    pub config: &'static str,
    /// kappa_c (1/mm), null when there is no fold.
    pub kappa_c: Option<f64>,
    /// Estimated discretisation error of kappa_c (1/mm), from a refinement pair.
    pub kappa_c_error: Option<f64>,
    pub fold: bool,
    #[serde(rename = "kappa_c_R")]
    pub kappa_c_r: Option<f64>,
    pub prefactor: Option<f64>,
    pub depth: f64,
    #[serde(rename = "theta_a_over_sqrt_h_R")]
    pub theta_a_over_sqrt_h_r: f64,
    /// kappa_c of the same cap fully active (1/mm).
    pub kappa_c_full: Option<f64>,
    pub kappa_c_over_full: Option<f64>,
    /// At the fold (rad, rad, mm).
    pub dbeta_out: Option<f64>,
    pub dbeta_in: Option<f64>,
    pub apex_deflection: Option<f64>,
    /// Whether the fold was located by the augmented system (else: interpolated).
    pub fold_located: Option<bool>,
    pub outcome: String,
    pub dofs: usize,
    pub elements: usize,
    pub path_points: usize,
    pub folds: Vec<f64>,
    pub seconds: f64,
    /// What the path followed: "kappa", "pressure" (MPa) or "edge_moment" (N mm/mm).
    pub load_parameter: &'static str,
    /// The parameter's value at the first fold, in its units.
    pub load_c: Option<f64>,
    /// The first non-axisymmetric bifurcation (harmonics 2..=modes_checked) up to the first
    /// fold; null when none, or when not checked.
    pub bifurcation: Option<crate::stability::Bifurcation>,
    /// The highest harmonic checked (0: not checked).
    pub modes_checked: usize,
}

impl ShellResult {
    pub fn new(run: &ShellRun, kappa_c_full: Option<f64>) -> Self {
        let p = &run.problem.model.params;
        let load_c = run.snap.as_ref().map(|s| s.kappa_c);
        let is_kappa = p.parameter == shell1d::LoadParameter::Kappa;
        let kappa_c = load_c.filter(|_| is_kappa);
        let kappa_c_full = kappa_c_full.filter(|_| is_kappa);
        let d = Derived::new(p, kappa_c, kappa_c_full);
        ShellResult {
            model: "shell",
            config: p.config.name(),
            kappa_c,
            kappa_c_error: kappa_c.and_then(|k| crate::shell::kappa_c_error(p, k)),
            fold: load_c.is_some(),
            kappa_c_r: d.kappa_c_r,
            prefactor: d.prefactor,
            depth: d.depth,
            theta_a_over_sqrt_h_r: d.theta_a_over_sqrt_h_r,
            kappa_c_full,
            kappa_c_over_full: d.kappa_c_over_full,
            dbeta_out: run.snap.as_ref().map(|s| s.observables.dbeta_out),
            dbeta_in: run.snap.as_ref().and_then(|s| s.observables.dbeta_in),
            apex_deflection: run.snap.as_ref().map(|s| s.observables.apex_deflection),
            fold_located: run.snap.as_ref().map(|s| s.located),
            outcome: run.outcome(),
            dofs: run.problem.model.ndof(),
            elements: run.problem.model.n_elements(),
            path_points: run.path.points.len(),
            folds: run.path.folds.iter().map(|f| f.lambda).collect(),
            seconds: run.seconds,
            load_parameter: match p.parameter {
                shell1d::LoadParameter::Kappa => "kappa",
                shell1d::LoadParameter::Pressure => "pressure",
                shell1d::LoadParameter::EdgeMoment => "edge_moment",
            },
            load_c,
            bifurcation: None,
            modes_checked: 0,
        }
    }
}

/// Writes the path as CSV: arclength, kappa (1/mm), kappa R, dbeta_out, dbeta_in (rad),
/// apex deflection (mm), energies (N mm), stability (no negative pivot), fold flag, and with
/// `modes` >= 2 the lowest eigenvalue of K_n per harmonic n = 2..=modes (`lambda_n2`, ...;
/// unit-free, its sign and zero crossing matter).
pub fn write_path_csv(run: &ShellRun, path: &std::path::Path) -> anyhow::Result<()> {
    write_path_csv_with_modes(run, path, 0)
}

/// As [`write_path_csv`], with the harmonics' lowest eigenvalues up to `modes`.
pub fn write_path_csv_with_modes(
    run: &ShellRun,
    path: &std::path::Path,
    modes: usize,
) -> anyhow::Result<()> {
    let m = &run.problem.model;
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_path(path)?;
    let mut header: Vec<String> = [
        "s",
        "kappa",
        "kappa_R",
        "dbeta_out",
        "dbeta_in",
        "apex_deflection",
        "membrane_energy",
        "bending_energy",
        "stable",
        "negative_pivots",
        "fold",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    if modes >= 2 {
        header.extend((2..=modes).map(|n| format!("lambda_n{n}")));
    }
    w.write_record(&header)?;
    let mut check = (modes >= 2).then(|| crate::stability::HarmonicCheck::new(&run.problem, modes));
    for q in &run.path.points {
        let o = m.observe(&q.u);
        let kappa = if m.params.parameter == shell1d::LoadParameter::Kappa {
            q.lambda
        } else {
            0.0
        };
        let e = m.assemble(
            &q.u,
            kappa,
            shell1d::Assembly {
                residual: None,
                tangent: None,
                residual_kappa: None,
            },
        );
        let mut row = vec![
            q.s.to_string(),
            q.lambda.to_string(),
            (q.lambda * m.params.radius).to_string(),
            o.dbeta_out.to_string(),
            o.dbeta_in.map(|v| v.to_string()).unwrap_or_default(),
            o.apex_deflection.to_string(),
            e.membrane.to_string(),
            e.bending.to_string(),
            (q.negative_pivots == 0).to_string(),
            q.negative_pivots.to_string(),
            q.is_fold.to_string(),
        ];
        if let Some(c) = check.as_mut() {
            row.extend(
                crate::stability::lowest_eigenvalues(&run.problem, c, &q.u, q.lambda)
                    .iter()
                    .map(|v| v.to_string()),
            );
        }
        w.write_record(&row)?;
    }
    w.flush()?;
    Ok(())
}

#[derive(Serialize)]
struct ProfileRow {
    state: &'static str,
    kappa: f64,
    #[serde(rename = "S")]
    s: f64,
    psi: f64,
    r: f64,
    z: f64,
    phi: f64,
    lambda: f64,
}

/// Writes the deformed meridian (r, z in mm; phi in rad; stretch) at the start and at the
/// fold (8 points per element).
pub fn write_profile_csv(run: &ShellRun, path: &std::path::Path) -> anyhow::Result<()> {
    let m = &run.problem.model;
    let mut w = csv::Writer::from_path(path)?;
    let mut states = vec![("start", 0.0, run.path.points[0].u.clone())];
    if let Some(s) = &run.snap {
        states.push(("fold", s.kappa_c, s.u.clone()));
    }
    for (state, kappa, u) in states {
        for p in m.meridian(&u, 8) {
            w.serialize(ProfileRow {
                state,
                kappa,
                s: p.s,
                psi: p.s / m.params.radius,
                r: p.r,
                z: p.z,
                phi: p.phi,
                lambda: p.lambda,
            })?;
        }
    }
    w.flush()?;
    Ok(())
}

/// The JSON object of `snapcap solid --json`.
#[derive(Clone, Debug, Serialize)]
pub struct SolidResult {
    pub model: &'static str,
    pub config: &'static str,
    /// "gradient" | "bilayer".
    pub stimulus: &'static str,
    /// kappa_c (1/mm): for the bilayer, the natural curvature of the free bilayer at eps_c.
    pub kappa_c: Option<f64>,
    /// Estimated discretisation error of kappa_c (1/mm), from the mesh with half the
    /// meridional elements (fourth order).
    pub kappa_c_error: Option<f64>,
    /// Bilayer only: the layer mismatch strain at the fold.
    pub eps_c: Option<f64>,
    pub fold: bool,
    #[serde(rename = "kappa_c_R")]
    pub kappa_c_r: Option<f64>,
    pub prefactor: Option<f64>,
    pub depth: f64,
    #[serde(rename = "theta_a_over_sqrt_h_R")]
    pub theta_a_over_sqrt_h_r: f64,
    pub kappa_c_full: Option<f64>,
    pub kappa_c_over_full: Option<f64>,
    pub dbeta_out: Option<f64>,
    pub dbeta_in: Option<f64>,
    pub apex_deflection: Option<f64>,
    pub fold_located: Option<bool>,
    pub outcome: String,
    pub dofs: usize,
    pub pressure_dofs: usize,
    pub elements: usize,
    pub path_points: usize,
    pub seconds: f64,
}
