//! The solid model behind the path follower, and its snap-through driver.

use solid2d::cap::{SolidCap, SolidCapParams, SolidObservables};
use solid2d::model::SolidError;

use crate::continuation::{self, Equilibrium, Path, PathPoint, Settings, Verdict};
use crate::shell::{EVERSION_MARGIN, STIMULUS_SCALE};

/// The solid cap as an [`Equilibrium`]; lambda is the growth parameter (kappa for the
/// gradient stimulus, eps for the bilayer). The end-of-path criterion is the shell's:
/// the midsurface edge rotated past the mirrored orientation by the same margin; a
/// self-contacting midsurface is inadmissible.
pub struct SolidProblem {
    pub cap: SolidCap,
}

impl Equilibrium for SolidProblem {
    fn dim(&self) -> usize {
        self.cap.model.ndof()
    }
    fn tangent_pattern(&self) -> &[(usize, usize)] {
        self.cap.model.tangent_pattern()
    }
    fn unknown_scales(&self) -> &[f64] {
        self.cap.model.unknown_scales()
    }
    /// As for the shell: the stimulus that everts a cap, 10/R in kappa.
    fn lambda_scale(&self) -> f64 {
        STIMULUS_SCALE / self.cap.params.radius / self.cap.params.kappa_per_parameter()
    }
    fn initial_state(&self) -> Vec<f64> {
        self.cap.model.reference_state()
    }
    fn evaluate(
        &self,
        u: &[f64],
        lambda: f64,
        residual: Option<&mut [f64]>,
        tangent: Option<&mut [f64]>,
        residual_lambda: Option<&mut [f64]>,
    ) {
        self.cap
            .model
            .assemble(u, lambda, residual, tangent, residual_lambda);
    }
    fn check(&self, u: &[f64], _lambda: f64) -> Verdict {
        if let Some(why) = self.cap.self_contact(u) {
            return Verdict::Inadmissible(why);
        }
        let theta = self.cap.params.theta;
        let o = self.cap.observe(u);
        if o.dbeta_out > (2.0 + EVERSION_MARGIN) * theta {
            return Verdict::Finished(format!(
                "everted: dbeta_out = {:.4} rad is past 2 theta = {:.4} rad",
                o.dbeta_out,
                2.0 * theta
            ));
        }
        Verdict::Continue
    }
}

/// The state at the first fold of the solid.
#[derive(Clone, Debug)]
pub struct SolidSnap {
    /// kappa_c (1/mm): the natural curvature of the stimulus at the fold.
    pub kappa_c: f64,
    /// The path parameter at the fold (kappa, or eps for the bilayer).
    pub parameter_c: f64,
    pub observables: SolidObservables,
    pub located: bool,
}

/// One solid computation.
pub struct SolidRun {
    pub problem: SolidProblem,
    pub path: Path,
    pub snap: Option<SolidSnap>,
    pub seconds: f64,
}

/// Path-following settings for the solid cap (kappa R up to 40).
pub fn default_settings(params: &SolidCapParams) -> Settings {
    let lmax = 40.0 / params.radius / params.kappa_per_parameter();
    Settings {
        lambda_max: lmax,
        lambda_min: -lmax,
        ..Settings::default()
    }
}

/// Follows the solid cap's path and extracts its first fold.
pub fn run_solid(
    params: SolidCapParams,
    settings: &Settings,
    progress: &mut dyn FnMut(&PathPoint),
) -> Result<SolidRun, SolidError> {
    let t0 = std::time::Instant::now();
    let cap = SolidCap::new(params)?;
    let mut run = run_solid_cap(cap, settings, progress);
    run.seconds = t0.elapsed().as_secs_f64();
    Ok(run)
}

/// Follows the path of an already built cap (any mesh).
pub fn run_solid_cap(
    cap: SolidCap,
    settings: &Settings,
    progress: &mut dyn FnMut(&PathPoint),
) -> SolidRun {
    let t0 = std::time::Instant::now();
    let problem = SolidProblem { cap };
    let path = continuation::follow(&problem, settings, progress);
    let k = problem.cap.params.kappa_per_parameter();
    let snap = path.first_fold().map(|f| SolidSnap {
        kappa_c: f.lambda * k,
        parameter_c: f.lambda,
        observables: problem.cap.observe(&f.u),
        located: f.located,
    });
    SolidRun {
        problem,
        path,
        snap,
        seconds: t0.elapsed().as_secs_f64(),
    }
}

/// An end-of-path rule of a body: (model, state, lambda) -> verdict.
pub type StopRule = dyn Fn(&solid2d::model::SolidModel, &[f64], f64) -> Verdict;

/// Any meshed body as an [`Equilibrium`], with its own end-of-path criterion (used for
/// validation problems such as the pressurised thick sphere).
pub struct BodyProblem {
    pub model: solid2d::model::SolidModel,
    pub lambda_scale: f64,
    pub stop: Box<StopRule>,
}

impl Equilibrium for BodyProblem {
    fn dim(&self) -> usize {
        self.model.ndof()
    }
    fn tangent_pattern(&self) -> &[(usize, usize)] {
        self.model.tangent_pattern()
    }
    fn unknown_scales(&self) -> &[f64] {
        self.model.unknown_scales()
    }
    fn lambda_scale(&self) -> f64 {
        self.lambda_scale
    }
    fn initial_state(&self) -> Vec<f64> {
        self.model.reference_state()
    }
    fn evaluate(
        &self,
        u: &[f64],
        lambda: f64,
        residual: Option<&mut [f64]>,
        tangent: Option<&mut [f64]>,
        residual_lambda: Option<&mut [f64]>,
    ) {
        self.model
            .assemble(u, lambda, residual, tangent, residual_lambda);
    }
    fn check(&self, u: &[f64], lambda: f64) -> Verdict {
        (self.stop)(&self.model, u, lambda)
    }
}

impl SolidRun {
    /// A plain statement of the outcome.
    pub fn outcome(&self) -> String {
        crate::shell::outcome_text(
            self.snap.as_ref().map(|s| s.kappa_c),
            &self.path.termination,
        )
    }

    pub fn failed(&self) -> bool {
        matches!(
            self.path.termination,
            crate::continuation::Termination::Failed(_)
        ) && self.snap.is_none()
    }

    /// The JSON record (DESIGN.md's contract).
    pub fn result(
        &self,
        kappa_c_full: Option<f64>,
        kappa_c_error: Option<f64>,
    ) -> crate::report::SolidResult {
        use solid2d::cap::{ActiveRegion, Stimulus};
        let p = &self.problem.cap.params;
        let kappa_c = self.snap.as_ref().map(|s| s.kappa_c);
        let theta_a = if p.config == ActiveRegion::Full {
            p.theta
        } else {
            p.theta_a
        };
        let d = crate::report::Derived::of_cap(
            [p.radius, p.h, p.theta, theta_a, p.nu],
            kappa_c,
            kappa_c_full,
        );
        let bilayer = matches!(p.stimulus, Stimulus::Bilayer { .. });
        crate::report::SolidResult {
            model: "solid",
            config: match p.config {
                ActiveRegion::Edge => "edge",
                ActiveRegion::Bulk => "bulk",
                ActiveRegion::Full => "full",
            },
            stimulus: if bilayer { "bilayer" } else { "gradient" },
            kappa_c,
            kappa_c_error,
            eps_c: self
                .snap
                .as_ref()
                .filter(|_| bilayer)
                .map(|s| s.parameter_c),
            fold: kappa_c.is_some(),
            kappa_c_r: d.kappa_c_r,
            prefactor: d.prefactor,
            depth: d.depth,
            theta_a_over_sqrt_h_r: d.theta_a_over_sqrt_h_r,
            kappa_c_full,
            kappa_c_over_full: d.kappa_c_over_full,
            dbeta_out: self.snap.as_ref().map(|s| s.observables.dbeta_out),
            dbeta_in: self.snap.as_ref().and_then(|s| s.observables.dbeta_in),
            apex_deflection: self.snap.as_ref().map(|s| s.observables.apex_deflection),
            fold_located: self.snap.as_ref().map(|s| s.located),
            outcome: self.outcome(),
            dofs: self.problem.cap.model.ndof(),
            pressure_dofs: self.problem.cap.model.n_pressure(),
            elements: self.problem.cap.model.n_cells(),
            path_points: self.path.points.len(),
            seconds: self.seconds,
        }
    }
}

/// kappa_c of a solid cap (None without a fold), stopping at the fold.
pub fn kappa_c(params: SolidCapParams) -> Result<Option<f64>, SolidError> {
    let mut s = default_settings(&params);
    s.stop_at_first_fold = true;
    Ok(run_solid(params, &s, &mut |_| {})?.snap.map(|s| s.kappa_c))
}

/// Estimate of kappa_c's discretisation error (1/mm), from two refinement pairs: half
/// the meridional elements (Richardson, fourth order: |k(N) - k(N/2)| / 15) plus twice the
/// elements through the thickness (|k(2 n) - k(n)|, no order assumed: the thickness error
/// saturates early and dominates on fine meridians). Measured in tests/solid_cap.rs.
pub fn kappa_c_error(params: &SolidCapParams, kappa_c: f64) -> Option<f64> {
    let coarse = SolidCapParams {
        n_merid: (params.n_merid / 2).max(4),
        ..params.clone()
    };
    let thick = SolidCapParams {
        n_thick: 2 * params.n_thick,
        ..params.clone()
    };
    let k_half = self::kappa_c(coarse).ok()??;
    let k_thick = self::kappa_c(thick).ok()??;
    Some((kappa_c - k_half).abs() / 15.0 + (kappa_c - k_thick).abs())
}

/// Writes `reference.vtu`, `fold.vtu` (if any), `path_NNNN.vtu` for every path point, and
/// the series `path.pvd` (kappa as time: ParaView sorts by time, so it reads naturally up
/// to the first fold) and `path_arclength.pvd` (arclength as time: the whole path in order).
pub fn write_vtk(run: &SolidRun, dir: &std::path::Path) -> Result<(), String> {
    use solid2d::vtk::{write_pvd, write_vtu};
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let m = &run.problem.cap.model;
    let k = run.problem.cap.params.kappa_per_parameter();
    write_vtu(&dir.join("reference.vtu"), m, &m.reference_state(), 0.0)?;
    if let Some(f) = run.path.first_fold() {
        write_vtu(&dir.join("fold.vtu"), m, &f.u, f.lambda)?;
    }
    let mut by_kappa = Vec::new();
    let mut by_s = Vec::new();
    for (i, q) in run.path.points.iter().enumerate() {
        let name = format!("path_{i:04}.vtu");
        write_vtu(&dir.join(&name), m, &q.u, q.lambda)?;
        by_kappa.push((q.lambda * k, name.clone()));
        by_s.push((q.s, name));
    }
    write_pvd(&dir.join("path.pvd"), &by_kappa).map_err(|e| e.to_string())?;
    write_pvd(&dir.join("path_arclength.pvd"), &by_s).map_err(|e| e.to_string())
}

/// The solid cap on the mesh the case asks for: a user's MSH file, gmsh on the embedded
/// template, or the built-in mesher.
pub fn build_cap(
    case: &crate::case::Case,
    params: &solid2d::cap::SolidCapParams,
) -> Result<solid2d::cap::SolidCap, String> {
    use solid2d::cap::{GmshElements, SolidCap};
    let mesh = if let Some(file) = &case.solid.mesh {
        Some(solid2d::gmsh::read_msh(std::path::Path::new(file)).map_err(|e| e.to_string())?)
    } else if case.solid.mesher == "gmsh" {
        let kind = match case.solid.gmsh_elements.as_str() {
            "quad8" => GmshElements::Quad8,
            "tri6" => GmshElements::Tri6,
            _ => GmshElements::Quad9,
        };
        Some(params.gmsh_mesh(kind).map_err(|e| e.to_string())?)
    } else {
        None
    };
    match mesh {
        Some(m) => SolidCap::with_mesh(params.clone(), m).map_err(|e| e.to_string()),
        None => SolidCap::new(params.clone()).map_err(|e| e.to_string()),
    }
}
