//! The solid model (solid2d) behind the driver: the case mapped to the solid cap on the
//! mesh it asks for (built-in, gmsh on the embedded template, or the user's MSH file),
//! the keys the solid cannot honour yet refused, the solid's own record fields and its
//! path sampled into record rows.

pub mod body_problem;
pub mod params;
pub mod postbuckling;
pub mod sampling;
pub mod solver;
pub mod symmetry;

pub use body_problem::{BodyProblem, StopRule};
use params::lambda_max;
pub use params::{build_cap, check_mesh, solid_params};
pub use solver::{
    AUTO_PROFILE_RATIO, AUTO_SPARSE_DIM, REUSE_FACTORISATION_DIM, resolve_solver, solid_solver,
};

use solid2d::cap::{CapLoading, SolidCap, SolidCapParams, Stimulus};
use solid2d::model::{Affine, LoadPath};

use crate::case::{self, Case};
use crate::continuation::{Equilibrium, Path, Settings, Verdict};
use crate::exit::Failure;
use crate::linalg::{LinalgError, SymmetricSolver};
use crate::model::{
    CapModel, CapObservables, ModelSize, Refinement, STIMULUS_SCALE, Symmetry, preload_failure,
};
use crate::record::{ModelExtras, PathParameter, SolidExtras};

/// The solid cap as an [`Equilibrium`]; lambda is the growth parameter (kappa for the
/// gradient stimulus, eps for the bilayer), a pressure (MPa) or an edge moment (N mm/mm),
/// as `[load] parameter` says (the cap model's [`solid2d::model::LoadPath`]). The path
/// ends by the cap's rule ([`CapModel::end_of_path`]) measured on the midsurface.
pub struct SolidProblem {
    pub cap: SolidCap,
    /// The factorisation of the tangent (`[solid] solver`).
    pub solver: case::SolverChoice,
    /// What lambda is.
    pub parameter: case::LoadParameter,
    /// The scale of a load parameter in the arclength ([`crate::model::load_scale`]), the
    /// shell's too; unused for the stimulus.
    pub load_scale: f64,
    /// The state the path starts from: the stress-free cap, or the equilibrium under the
    /// held loads ([`crate::continuation::preload`]).
    pub start: Option<Vec<f64>>,
    /// A general body ([`super::body`]): what it reports; None for the cap.
    pub body: Option<super::body::BodyObserve>,
    /// Whether a body's stimulus is kappa (its regions grow by the gradient or not at all).
    pub body_kappa: bool,
    /// The largest |lambda| of a body's load factor (`path.load_factor_max`).
    pub load_factor_max: f64,
    /// The symmetry check's highest harmonic (`solid.modes`; 0: off).
    pub modes: usize,
}

impl SolidProblem {
    /// The cap followed in its stimulus from the stress-free state (no mechanical load).
    pub fn stimulus(cap: SolidCap, solver: case::SolverChoice) -> Self {
        SolidProblem {
            cap,
            solver,
            parameter: case::LoadParameter::Kappa,
            load_scale: 0.0,
            start: None,
            body: None,
            body_kappa: false,
            load_factor_max: 0.0,
            modes: 0,
        }
    }

    /// The general body of a case with `[[solid.regions]]` ([`super::body`]): held
    /// boundary loads applied first by a preload path.
    fn body_of_case(case: &Case) -> Result<Self, Failure> {
        let built = super::body::build(case)?;
        let cap = SolidCap::from_model(solid_params(case), built.model);
        let solver = resolve_solver(&cap.model, case.solid.solver)
            .map_err(|e| Failure::Solve(format!("solid.solver: {e}")))?;
        let mut problem = SolidProblem {
            cap,
            solver,
            parameter: case.load.parameter,
            load_scale: 1.0,
            start: None,
            body: Some(built.observe),
            body_kappa: Self::body_stimulus_is_kappa(case),
            load_factor_max: case.path.load_factor_max,
            modes: case.solid_modes(),
        };
        if built.held.iter().any(|&v| v != 0.0) {
            let ramp = SolidPreload {
                path: LoadPath {
                    growth: Affine::default(),
                    loads: built
                        .held
                        .iter()
                        .map(|&v| Affine {
                            at_zero: 0.0,
                            per_lambda: v,
                        })
                        .collect(),
                },
                force_floor: crate::continuation::unit_force(&problem),
                problem: &problem,
            };
            problem.start = Some(
                crate::continuation::preload::preload(&ramp, case.path.max_steps)
                    .map_err(|e| preload_failure(e, case))?,
            );
        }
        Ok(problem)
    }

    /// Whether a body's path follows kappa (its stimulus, the regions' gradient growth).
    fn body_kappa_path(&self) -> bool {
        self.parameter == case::LoadParameter::Kappa && self.body_kappa
    }

    /// Whether every region of a body grows by the gradient stimulus (or not at all), so
    /// that its stimulus is kappa.
    fn body_stimulus_is_kappa(case: &Case) -> bool {
        case.solid
            .regions
            .iter()
            .all(|r| matches!(r.growth, case::Growth::Named(_)))
    }
}

/// The preload path of a solid problem: lambda = t times its held pressure and edge
/// moment, no growth.
struct SolidPreload<'a> {
    problem: &'a SolidProblem,
    path: LoadPath,
    /// The followed path's unit force ([`Equilibrium::force_scale_floor`]).
    force_floor: f64,
}

impl Equilibrium for SolidPreload<'_> {
    fn dim(&self) -> usize {
        self.problem.dim()
    }
    fn tangent_pattern(&self) -> &[(usize, usize)] {
        self.problem.tangent_pattern()
    }
    fn unknown_scales(&self) -> &[f64] {
        self.problem.unknown_scales()
    }
    fn lambda_scale(&self) -> f64 {
        1.0
    }
    fn force_scale_floor(&self) -> f64 {
        self.force_floor
    }
    fn initial_state(&self) -> Vec<f64> {
        self.problem.cap.model.reference_state()
    }
    fn evaluate(
        &self,
        u: &[f64],
        lambda: f64,
        residual: Option<&mut [f64]>,
        tangent: Option<&mut [f64]>,
        residual_lambda: Option<&mut [f64]>,
    ) {
        self.problem.cap.model.assemble_on(
            u,
            lambda,
            &self.path,
            residual,
            tangent,
            residual_lambda,
        );
    }
    fn check(&self, u: &[f64], lambda: f64) -> Verdict {
        let model = &self.problem.cap.model;
        if let Some(v) = material_verdict(model, u, lambda, &self.path) {
            return v;
        }
        self.problem.end_of_path(u)
    }
    fn solver(&self) -> Result<Box<dyn SymmetricSolver>, LinalgError> {
        self.problem.solver()
    }
    fn reuses_factorisation(&self) -> bool {
        self.problem.reuses_factorisation()
    }
}

/// The end of every solid path where its material loses stability: a state with a
/// quadrature point of non-positive margin ([`solid2d::material::stability_margin`]) is
/// inadmissible, so that no fold the material's instability causes is reported as a
/// snap-through (docs/MODEL.md §4).
pub fn material_verdict(
    model: &solid2d::model::SolidModel,
    u: &[f64],
    lambda: f64,
    path: &LoadPath,
) -> Option<Verdict> {
    let (margin, cell) = model.material_margin_on(u, lambda, path);
    (margin <= 0.0).then(|| {
        Verdict::Inadmissible(format!(
            "the material loses stability in cell {cell} (margin {margin:.3e}: past this \
             state the neo-Hookean energy is not strongly elliptic, docs/MODEL.md §4)"
        ))
    })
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
    /// As for the shell: the stimulus that everts a cap, [`STIMULUS_SCALE`]/R in kappa;
    /// the shell's scale of a pressure or an edge moment.
    fn lambda_scale(&self) -> f64 {
        if self.body.is_some() && !self.body_kappa_path() {
            // A load factor (or a stimulus that is not kappa) followed to its range.
            return 0.25 * self.load_factor_max;
        }
        match self.parameter {
            case::LoadParameter::Kappa => {
                STIMULUS_SCALE / self.cap.params.radius / self.cap.params.kappa_per_parameter()
            }
            _ => self.load_scale,
        }
    }
    fn initial_state(&self) -> Vec<f64> {
        self.start
            .clone()
            .unwrap_or_else(|| self.cap.model.reference_state())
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
    fn check(&self, u: &[f64], lambda: f64) -> Verdict {
        if let Some(v) = material_verdict(&self.cap.model, u, lambda, &self.cap.model.load_path) {
            return v;
        }
        self.end_of_path(u)
    }
    fn solver(&self) -> Result<Box<dyn SymmetricSolver>, LinalgError> {
        solid_solver(&self.cap.model, self.solver)
    }
    fn reuses_factorisation(&self) -> bool {
        self.dim() >= REUSE_FACTORISATION_DIM
    }
}

/// How the case's cap is held and loaded in the solid (`[edge]`, the surfaces `[load]`
/// needs, `active.profile`), and how its growth, pressure and edge moment follow lambda
/// (`[load] parameter`, the held pressure and edge moment; a pressure on either face
/// pushes into the cap).
pub fn solid_loading(case: &Case) -> (CapLoading, [Affine; 3]) {
    use case::LoadParameter as P;
    let l = &case.load;
    let pressure_acts = l.parameter == P::Pressure || l.pressure != 0.0;
    let moment_acts = l.parameter == P::EdgeMoment || l.edge_moment != 0.0;
    let loading = CapLoading {
        support: match case.edge.support {
            case::Support::Free => solid2d::cap::Support::Free,
            case::Support::Hinged => solid2d::cap::Support::Hinged,
            case::Support::Clamped => solid2d::cap::Support::Clamped,
        },
        pressure: pressure_acts.then_some((
            match l.surface {
                case::LoadSurface::Outer => solid2d::cap::Surface::Outer,
                case::LoadSurface::Inner => solid2d::cap::Surface::Inner,
            },
            match l.pressure_kind {
                case::PressureKind::Follower => solid2d::loads::PressureKind::Follower,
                case::PressureKind::Dead => solid2d::loads::PressureKind::Dead,
            },
        )),
        edge_moment: moment_acts,
        profile: case.active.profile.as_ref().map(|p| {
            p.psi
                .iter()
                .copied()
                .zip(p.factor.iter().copied())
                .collect()
        }),
    };
    let follow = |p: P, held: f64| {
        if l.parameter == p {
            Affine::LAMBDA
        } else {
            Affine::held(held)
        }
    };
    let path = [
        follow(P::Kappa, 0.0),
        follow(P::Pressure, l.pressure),
        follow(P::EdgeMoment, l.edge_moment),
    ];
    (loading, path)
}

impl CapModel for SolidProblem {
    const NAME: &'static str = "solid";

    /// The solid honours every key but `[shell]` (the shell's discretisation), with the
    /// shell's meaning: `[cap]`, `[active]` (with its profile), `[material]`,
    /// `[stimulus]`, `[solid]`, `[path]`, `[edge]` ([`solid2d::cap::Support`]) and
    /// `[load]` (pressure on the outer or inner face, follower or dead; the edge moment as
    /// a couple on the edge face; held loads applied first by a preload path).
    fn from_case(case: &Case) -> Result<Self, Failure> {
        if case.is_body() {
            return Self::body_of_case(case);
        }
        if case.load.parameter == case::LoadParameter::ApexForce || case.load.apex_force != 0.0 {
            return Err(Failure::BadInput(
                "load.apex_force: the solid has no concentrated force: on a continuum its displacement under the point is infinite (Boussinesq's 1/r), so it would have to be spread over a small disc whose size the answer depends on; the apex force is the shell's (snapcap shell)".into(),
            ));
        }
        if let Some(why) = case.solid_thinness_refusal() {
            return Err(Failure::BadInput(why));
        }
        if let Some(why) = case.load_factor_refusal(Self::NAME) {
            return Err(Failure::BadInput(why));
        }
        let params = solid_params(case);
        let (loading, [growth, pressure, moment]) = solid_loading(case);
        let mut cap = build_cap(case, &params, loading)?;
        cap.model.load_path = cap.load_path(growth, pressure, moment);
        let c = &case.cap;
        let height = c.radius * (1.0 - c.theta.cos());
        if case.load.parameter != case::LoadParameter::Kappa {
            // As the shell's: a mechanical load on a shallow cap moves it by about its
            // height, which against R would be invisible in the arclength.
            cap.model.set_length_scale(height.max(c.h));
        } else {
            // The stimulus everts the cap, moving its apex by twice its height: against R
            // that is invisible in the arclength of a thin shallow cap (2 (1 - cos theta)
            // = 1.6e-3 at h/R = 1e-4, depth 4), whose steps then jumped from the loading
            // branch across the fold onto the everted one, both stable, and reported a
            // smooth eversion.
            cap.model
                .set_length_scale((2.0 * height).min(c.radius).max(c.h));
        }
        let solver = resolve_solver(&cap.model, case.solid.solver)
            .map_err(|e| Failure::Solve(format!("solid.solver: {e}")))?;
        let mut problem = SolidProblem {
            cap,
            solver,
            parameter: case.load.parameter,
            // Unused on a stimulus path (the solid scales its own stimulus).
            load_scale: crate::model::load_scale(case).unwrap_or(1.0),
            start: None,
            body: None,
            body_kappa: false,
            load_factor_max: 0.0,
            modes: case.solid_modes(),
        };
        let (p, m) = (pressure.at_zero, moment.at_zero);
        if p != 0.0 || m != 0.0 {
            let ramp_of = |v: f64| Affine {
                at_zero: 0.0,
                per_lambda: v,
            };
            let ramp = SolidPreload {
                path: problem
                    .cap
                    .load_path(Affine::default(), ramp_of(p), ramp_of(m)),
                force_floor: crate::continuation::unit_force(&problem),
                problem: &problem,
            };
            problem.start = Some(
                crate::continuation::preload::preload(&ramp, case.path.max_steps)
                    .map_err(|e| preload_failure(e, case))?,
            );
        }
        Ok(problem)
    }

    fn energy(&self, u: &[f64], lambda: f64) -> f64 {
        self.cap.model.energy(u, lambda)
    }

    fn reference_shape(&self) -> crate::model::ReferenceShape {
        let p = &self.cap.params;
        crate::model::ReferenceShape {
            height: p.midsurface_point(0.0)[1] - p.midsurface_point(p.theta)[1],
            edge_angle: p.tangent_angle(p.theta),
        }
    }

    fn observe(&self, u: &[f64]) -> CapObservables {
        if let Some(b) = &self.body {
            return b.observe(&self.cap.model, u);
        }
        let o = self.cap.observe(u);
        CapObservables {
            dbeta_out: o.dbeta_out,
            dbeta_in: o.dbeta_in,
            apex_deflection: o.apex_deflection,
        }
    }

    fn self_contact(&self, u: &[f64]) -> Option<String> {
        if self.body.is_some() {
            return None;
        }
        self.cap.self_contact(u)
    }

    fn is_body(&self) -> bool {
        self.body.is_some()
    }

    fn kappa_per_parameter(&self) -> Option<f64> {
        if self.parameter != case::LoadParameter::Kappa {
            return None;
        }
        if self.body.is_some() {
            return self.body_kappa.then_some(1.0);
        }
        Some(self.cap.params.kappa_per_parameter())
    }

    /// With its symmetry check on (`solid.modes`), a cap's stimulus path without a fold
    /// goes on past the eversion, as the shell's, so that the check sees the everted cap.
    fn follows_past_eversion(&self) -> bool {
        self.modes >= 2 && self.body.is_none() && self.parameter == case::LoadParameter::Kappa
    }

    fn path_parameter(&self) -> PathParameter {
        if self.body.is_some() {
            return match (self.parameter, self.body_kappa) {
                (case::LoadParameter::Kappa, true) => PathParameter::Kappa,
                (case::LoadParameter::Kappa, false) => PathParameter::Growth,
                _ => PathParameter::LoadFactor,
            };
        }
        let laminate = matches!(self.cap.params.stimulus, Stimulus::Layers { .. });
        PathParameter::of_cap(self.parameter, laminate)
    }

    /// kappa_max_R / R in kappa for the stimulus; 4 times the load's scale, as the shell.
    fn lambda_max(&self, case: &Case) -> f64 {
        if self.body.is_some() && !self.body_kappa_path() {
            return self.load_factor_max;
        }
        match self.parameter {
            case::LoadParameter::Kappa => lambda_max(&self.cap.params, case.path.kappa_max_r),
            _ => 4.0 * self.load_scale,
        }
    }

    /// Half the meridional elements (Richardson, fourth order: |k(N) - k(N/2)| / 15) plus
    /// twice the elements through the thickness (|k(2 n) - k(n)|, no order assumed: the
    /// thickness error saturates early and dominates on fine meridians). Measured in
    /// tests/solid/cap.rs. A user's own mesh cannot be refined here: no estimate.
    fn refinements(&self, case: &Case) -> Vec<Refinement> {
        if case.solid.mesh.is_some() || self.body.is_some() {
            return Vec::new();
        }
        let p = &self.cap.params;
        let mut coarse = case.clone();
        coarse.solid.n_merid = Some((p.n_merid / 2).max(4));
        coarse.solid.n_thick = Some(p.n_thick);
        let mut thick = case.clone();
        thick.solid.n_merid = Some(p.n_merid);
        thick.solid.n_thick = Some(2 * p.n_thick);
        vec![
            Refinement {
                case: coarse,
                order: Some(4),
            },
            Refinement {
                case: thick,
                order: None,
            },
        ]
    }

    fn size(&self) -> ModelSize {
        let m = &self.cap.model;
        ModelSize {
            dofs: m.ndof(),
            elements: m.n_cells(),
            pressure_dofs: m.n_pressure(),
        }
    }

    /// The solid's own check, harmonics 2..=solid.modes (the case's key: the run's
    /// `modes` is the shell's), where its K_n can be built.
    fn symmetry(&self, path: &Path, settings: &Settings) -> Symmetry {
        let check = (self.modes >= 2)
            .then(|| symmetry::SolidHarmonicCheck::of(self, (2..=self.modes).collect()).ok())
            .flatten();
        match check {
            Some(c) => Symmetry {
                modes_checked: self.modes,
                loss: crate::continuation::scan::scan_path(self, c, path, settings),
            },
            None => Symmetry::default(),
        }
    }

    fn extras(&self, case: &Case, path: &Path, symmetry: &Symmetry) -> ModelExtras {
        let bilayer = case.is_laminate() && self.parameter == case::LoadParameter::Kappa;
        ModelExtras::Solid(SolidExtras {
            bifurcation: symmetry.loss.as_ref().map(Into::into),
            postbuckling: symmetry
                .loss
                .as_ref()
                .filter(|_| self.body.is_none())
                .map(|l| postbuckling::postbuckling(self, l, path.first_fold().map(|f| f.lambda))),
            modes_checked: symmetry.modes_checked,
            stimulus: case.stimulus.kind,
            eps_c: path.first_fold().filter(|_| bilayer).map(|f| f.lambda),
            load_parameter: self.path_parameter(),
            load_c: path.first_fold().map(|f| f.lambda),
            observed: self.body.as_ref().map(|b| {
                let at = |u: &[f64]| crate::record::BodyObservation {
                    point: b.point.as_ref().map(|p| p.0.clone()),
                    displacement: b.displacement(&self.cap.model, u),
                    curve: b.curve.as_ref().map(|c| c.0.clone()),
                    rotation: b.rotation(&self.cap.model, u),
                };
                let last = path.points.last().map(|p| p.u.as_slice());
                crate::record::BodyObserved {
                    at_fold: path.first_fold().map(|f| at(&f.u)),
                    at_end: last.map(at),
                    lambda_end: path.points.last().map(|p| p.lambda),
                }
            }),
            pressure_dofs: self.cap.model.n_pressure(),
            solver: self.solver,
        })
    }
}

/// Path-following settings of solid parameters (the default kappa_max_R), for studies
/// that build [`SolidCapParams`] directly.
pub fn default_settings(params: &SolidCapParams) -> Settings {
    let lmax = lambda_max(params, case::PathSection::default().kappa_max_r);
    Settings {
        lambda_max: lmax,
        lambda_min: -lmax,
        ..Settings::default()
    }
}

#[cfg(test)]
mod fold_derivatives {
    //! GOAL: the Newton matrix of (6) is the derivative of (6): g_u of (7) and g_lambda of
    //! (8) against central differences of g itself (the bordered solve at perturbed
    //! states, border fixed), near the fold of a thick solid cap (mixed u-p, nu = 1/2),
    //! along the null vector and along an arbitrary direction.
    //! (In the solid's adapter because it needs a mixed model; the follower's own tests
    //! use model-free samples.)
    use super::{SolidProblem, default_settings};
    use crate::continuation::fold::{DerivativeScratch, g_derivatives};
    use crate::continuation::{Equilibrium, Workspace};
    use solid2d::cap::{SolidCap, SolidCapParams};

    #[test]
    fn g_derivatives_match_differences_of_g() {
        let params = SolidCapParams {
            radius: 10.0,
            h: 1.35,
            theta: 1.0,
            n_thick: 2,
            n_merid: 40,
            ..SolidCapParams::reference_cap()
        };
        let mut settings = default_settings(&params);
        settings.stop_at_first_fold = true;
        let p = SolidProblem::stimulus(
            SolidCap::new(params).unwrap(),
            crate::case::SolverChoice::Skyline,
        );
        let path = crate::continuation::follow(&p, &settings, &mut |_| {});
        let fold = path.first_fold().expect("the thick cap folds").clone();
        assert!(fold.located);
        let n = p.dim();
        let mut ws = Workspace::new(&p).unwrap();
        ws.linearise(&p, &fold.u, fold.lambda).unwrap();
        let border: Vec<f64> = fold
            .null_vector
            .iter()
            .zip(&ws.w)
            .map(|(t, w)| t * w)
            .collect();
        let zeros = vec![0.0; n];
        let g_at = |ws: &mut Workspace, u: &[f64], l: f64| {
            ws.linearise(&p, u, l).unwrap();
            ws.ldlt.solve_bordered(&border, &border, 0.0, &zeros, 1.0)
        };
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let arbitrary: Vec<f64> = (0..n)
            .map(|i| {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                ((seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0) * p.unknown_scales()[i]
            })
            .collect();
        for delta in [1e-3, -1e-4] {
            // A state off the fold.
            let u0: Vec<f64> = fold
                .u
                .iter()
                .zip(&fold.null_vector)
                .map(|(a, b)| a + delta * b)
                .collect();
            let (v, _) = g_at(&mut ws, &u0, fold.lambda);
            let nv = ws.dot_u(&v, &v).sqrt();
            let vh: Vec<f64> = v.iter().map(|x| x / nv).collect();
            // (7) and (8) as solve_augmented forms them.
            let mut scratch = DerivativeScratch::new(&p);
            let (g_u, g_l) = g_derivatives(&p, &u0, fold.lambda, &vh, nv, &mut scratch);
            let h = 1e-5;
            for (name, d) in [
                ("null vector", &fold.null_vector),
                ("arbitrary", &arbitrary),
            ] {
                let analytic: f64 = g_u.iter().zip(d).map(|(a, b)| a * b).sum();
                let a: Vec<f64> = u0.iter().zip(d).map(|(x, y)| x + h * y).collect();
                let b: Vec<f64> = u0.iter().zip(d).map(|(x, y)| x - h * y).collect();
                let fd = (g_at(&mut ws, &a, fold.lambda).1 - g_at(&mut ws, &b, fold.lambda).1)
                    / (2.0 * h);
                let err = (fd - analytic).abs() / analytic.abs();
                assert!(
                    err < 1e-3,
                    "delta {delta}, {name}: g_u.d {analytic:e}, fd {fd:e}"
                );
            }
            let hl = 1e-5 * fold.lambda;
            let fd = (g_at(&mut ws, &u0, fold.lambda + hl).1
                - g_at(&mut ws, &u0, fold.lambda - hl).1)
                / (2.0 * hl);
            let err = (fd - g_l).abs() / g_l.abs();
            assert!(err < 1e-4, "delta {delta}: g_lambda {g_l:e}, fd {fd:e}");
        }
    }
}
