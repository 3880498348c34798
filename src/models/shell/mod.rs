//! The shell model (shell1d) behind the driver: the case mapped to its parameters, the
//! path parameter (kappa, a pressure or an edge moment) and its scale, and the shell's own
//! record fields (every fold, the load at the fold, the symmetry check), and its path and
//! profile sampled into record rows.

pub mod branch;
pub mod branch_output;
pub mod postbuckling;
pub mod sampling;
pub mod symmetry;

use shell1d::{Assembly, Config, LoadParameter, Loads, ShellModel, ShellParams};

use crate::case::{self, Case};
use crate::continuation::{Equilibrium, Path, Settings, Verdict};
use crate::exit::Failure;
use crate::model::{
    CapModel, CapObservables, ModelSize, Refinement, STIMULUS_SCALE, Symmetry, preload_failure,
};
use crate::record::{ModelExtras, ShellExtras};

/// The cap as an [`Equilibrium`]: lambda is kappa (1/mm), a pressure (MPa) or an edge
/// moment (N mm/mm), as `[load] parameter` says. The path ends by the cap's rule
/// ([`CapModel::end_of_path`]).
#[derive(Clone, Debug)]
pub struct ShellProblem {
    pub model: ShellModel,
    /// For a bilayer case: what the one-modulus shell stands in with.
    pub modulus_note: Option<String>,
    /// The state the path starts from: the stress-free cap, or the equilibrium under the
    /// held loads ([`Preload`]).
    pub start: Option<Vec<f64>>,
    /// The preload path: lambda is then the factor t in [0, 1] of the model's held loads.
    pub ramp: bool,
    /// +1 for a pressure on the outer face, -1 on the inner (`load.surface`): the shell
    /// carries either on its midsurface, pushing into the cap.
    pub pressure_sign: f64,
    /// The symmetry check's highest harmonic (`shell.modes`; 0: off).
    pub modes: usize,
    /// The preload ramp's least force scale: the followed path's unit force
    /// ([`Equilibrium::force_scale_floor`]); 0 otherwise.
    pub force_floor: f64,
    /// Follow the non-axisymmetric branch from the first bifurcation with K harmonics
    /// (`shell.branch`, `shell.harmonics`; [`branch`]).
    pub branch: Option<usize>,
}

impl Equilibrium for ShellProblem {
    fn dim(&self) -> usize {
        self.model.ndof()
    }
    fn tangent_pattern(&self) -> &[(usize, usize)] {
        self.model.tangent_pattern()
    }
    fn unknown_scales(&self) -> &[f64] {
        self.model.unknown_scales()
    }
    /// kappa is scaled by [`STIMULUS_SCALE`]/R; a pressure by the classical buckling
    /// pressure p_cl = 2 E (h/R)^2 / sqrt(3 (1 - nu^2)), an edge moment by
    /// D (1 + nu) 10/R (the edge moment equivalent of the stimulus scale).
    fn lambda_scale(&self) -> f64 {
        if self.ramp {
            return 1.0;
        }
        parameter_scale(&self.model.params)
    }
    fn force_scale_floor(&self) -> f64 {
        self.force_floor
    }
    fn initial_state(&self) -> Vec<f64> {
        self.start
            .clone()
            .unwrap_or_else(|| self.model.reference_state())
    }
    fn evaluate(
        &self,
        u: &[f64],
        lambda: f64,
        residual: Option<&mut [f64]>,
        tangent: Option<&mut [f64]>,
        residual_lambda: Option<&mut [f64]>,
    ) {
        let (kappa, loads) = self.loads_at(lambda);
        let parameter = self.model.params.parameter;
        let (residual_kappa, residual_load) = match parameter {
            LoadParameter::Kappa if !self.ramp => (residual_lambda, None),
            _ => (None, residual_lambda),
        };
        self.model.assemble_with(
            u,
            kappa,
            &loads,
            Assembly {
                residual,
                tangent,
                residual_kappa,
            },
        );
        if let Some(rl) = residual_load {
            if self.ramp {
                // d R / d t of the held loads t (p, M).
                let held = self.model.loads;
                rl.fill(0.0);
                if held.pressure != 0.0 {
                    let f = self.model.pressure_force(u, held.pressure_kind);
                    rl.iter_mut()
                        .zip(&f)
                        .for_each(|(r, f)| *r += held.pressure * f);
                }
                if held.edge_moment != 0.0 {
                    let f = self.model.edge_moment_force(u);
                    rl.iter_mut()
                        .zip(&f)
                        .for_each(|(r, f)| *r += held.edge_moment * f);
                }
                if held.apex_force != 0.0 {
                    let f = self.model.apex_force_force();
                    rl.iter_mut()
                        .zip(&f)
                        .for_each(|(r, f)| *r += held.apex_force * f);
                }
                return;
            }
            match parameter {
                LoadParameter::Pressure => {
                    let force = self.model.pressure_force(u, loads.pressure_kind);
                    rl.iter_mut()
                        .zip(&force)
                        .for_each(|(r, f)| *r = self.pressure_sign * f);
                }
                LoadParameter::ApexForce => rl.copy_from_slice(&self.model.apex_force_force()),
                _ => rl.copy_from_slice(&self.model.edge_moment_force(u)),
            }
        }
    }
    fn check(&self, u: &[f64], _lambda: f64) -> Verdict {
        self.end_of_path(u)
    }
}

impl ShellProblem {
    pub fn new(params: ShellParams) -> Result<Self, shell1d::ParamError> {
        Ok(ShellProblem {
            model: ShellModel::new(params)?,
            modulus_note: None,
            start: None,
            ramp: false,
            pressure_sign: 1.0,
            modes: case::limits::DEFAULT_MODES,
            force_floor: 0.0,
            branch: None,
        })
    }

    /// The stimulus (1/mm) and the loads at path parameter `lambda`: the model's held
    /// loads with the followed one (pressure or edge moment) set to `lambda`; on the
    /// preload path, the held loads times lambda and no stimulus.
    pub fn loads_at(&self, lambda: f64) -> (f64, Loads) {
        let held = self.model.loads;
        if self.ramp {
            return (
                0.0,
                Loads {
                    pressure: lambda * held.pressure,
                    edge_moment: lambda * held.edge_moment,
                    apex_force: lambda * held.apex_force,
                    ..held
                },
            );
        }
        match self.model.params.parameter {
            LoadParameter::Kappa => (lambda, held),
            LoadParameter::Pressure => (
                0.0,
                Loads {
                    pressure: self.pressure_sign * lambda,
                    ..held
                },
            ),
            LoadParameter::EdgeMoment => (
                0.0,
                Loads {
                    edge_moment: lambda,
                    ..held
                },
            ),
            LoadParameter::ApexForce => (
                0.0,
                Loads {
                    apex_force: lambda,
                    ..held
                },
            ),
        }
    }
}

impl CapModel for ShellProblem {
    const NAME: &'static str = "shell";

    /// Every key of the case is the shell's except `[solid]` (the solid's discretisation).
    /// A laminate stimulus (a bilayer or `[[stimulus.layers]]`) is the layered section of
    /// docs/MODEL.md §3 (the same layers as the solid's, driven by the stimulus s, the
    /// mismatch eps of a bilayer; kappa_c is the free laminate's curvature at s_c), the
    /// passive region its own laminate when the case gives one; the one-modulus stand-in
    /// is [`bilayer_equivalent_case`].
    /// A pressure on the inner face (`load.surface = "inner"`) acts on the midsurface with
    /// the opposite sign. A load held at a non-zero value while another parameter is
    /// followed is applied first by a preload path ([`preload`]).
    fn from_case(case: &Case) -> Result<Self, Failure> {
        if case.is_body() {
            return Err(Failure::BadInput(
                "solid.regions: a general body is the solid's alone; the shell solves the case's cap (run `snapcap solid`)".into(),
            ));
        }
        if let Some(why) = case.load_factor_refusal(Self::NAME) {
            return Err(Failure::BadInput(why));
        }
        let params = shell_params(case);
        let model = ShellModel::new(params).map_err(Failure::bad)?;
        let mut problem = ShellProblem {
            model,
            modulus_note: None,
            start: None,
            ramp: false,
            pressure_sign: pressure_sign(case),
            modes: case.shell_modes(),
            force_floor: 0.0,
            branch: case.shell.branch.then(|| {
                case.shell
                    .harmonics
                    .unwrap_or(shell1d::coupled::DEFAULT_HARMONICS)
            }),
        };
        let held = problem.model.loads;
        if held.pressure != 0.0 || held.edge_moment != 0.0 || held.apex_force != 0.0 {
            problem.start = Some(preload(&problem, case)?);
        }
        Ok(problem)
    }

    fn energy(&self, u: &[f64], lambda: f64) -> f64 {
        let e = self.model.assemble(
            u,
            self.loads_at(lambda).0,
            Assembly {
                residual: None,
                tangent: None,
                residual_kappa: None,
            },
        );
        e.membrane + e.bending
    }

    fn reference_shape(&self) -> crate::model::ReferenceShape {
        crate::model::ReferenceShape {
            height: self.model.reference_height(),
            edge_angle: self.model.edge_tangent_angle(),
        }
    }

    fn observe(&self, u: &[f64]) -> CapObservables {
        let o = self.model.observe(u);
        CapObservables {
            dbeta_out: o.dbeta_out,
            dbeta_in: o.dbeta_in,
            apex_deflection: o.apex_deflection,
        }
    }

    fn self_contact(&self, u: &[f64]) -> Option<String> {
        self.model
            .folded_over(u)
            .or_else(|| self.model.self_contact(u))
    }

    fn kappa_per_parameter(&self) -> Option<f64> {
        (self.model.params.parameter == LoadParameter::Kappa)
            .then(|| self.model.params.kappa_per_stimulus())
    }

    fn follows_past_eversion(&self) -> bool {
        self.model.params.parameter == LoadParameter::Kappa
    }

    fn path_parameter(&self) -> crate::record::PathParameter {
        let parameter = match self.model.params.parameter {
            LoadParameter::Kappa => case::LoadParameter::Kappa,
            LoadParameter::Pressure => case::LoadParameter::Pressure,
            LoadParameter::EdgeMoment => case::LoadParameter::EdgeMoment,
            LoadParameter::ApexForce => case::LoadParameter::ApexForce,
        };
        let laminate = self.model.params.active_layers.is_some();
        crate::record::PathParameter::of_cap(parameter, laminate)
    }

    /// kappa_max_R / R for the stimulus; 4 p_cl for a pressure, 4 times the scale of an
    /// edge moment.
    fn lambda_max(&self, case: &Case) -> f64 {
        lambda_max(&self.model.params, case.path.kappa_max_r)
    }

    /// Half the elements, fourth order (Richardson: |k(N) - k(N/2)| / 15), as the mesh
    /// studies show (tests/shell/convergence.rs).
    fn refinements(&self, case: &Case) -> Vec<Refinement> {
        let mut coarse = case.clone();
        coarse.shell.elements = Some((self.model.params.elements / 2).max(4));
        vec![Refinement {
            case: coarse,
            order: Some(4),
        }]
    }

    fn size(&self) -> ModelSize {
        ModelSize {
            dofs: self.model.ndof(),
            elements: self.model.n_elements(),
            pressure_dofs: 0,
        }
    }

    /// The harmonics 2..=`shell.modes` of shell1d::fourier along the path ([`symmetry`]).
    fn symmetry(&self, path: &Path, settings: &Settings) -> Symmetry {
        let modes = self.modes;
        if modes < 2 {
            return Symmetry::default();
        }
        Symmetry {
            modes_checked: modes,
            loss: symmetry::first_bifurcation(self, path, modes, settings),
        }
    }

    fn extras(&self, case: &Case, path: &Path, symmetry: &Symmetry) -> ModelExtras {
        let branch = self.branch.map(|k| {
            let settings = crate::model::settings(self, case, false);
            branch_output::branch_record(
                self,
                symmetry.loss.as_ref(),
                k,
                &case.shell.imperfections,
                &settings,
            )
        });
        ModelExtras::Shell(ShellExtras {
            branch,
            load_parameter: self.path_parameter(),
            load_c: path.first_fold().map(|f| f.lambda),
            bifurcation: symmetry.loss.as_ref().map(Into::into),
            postbuckling: symmetry
                .loss
                .as_ref()
                .map(|l| postbuckling::postbuckling(self, l, path.first_fold().map(|f| f.lambda))),
            modes_checked: symmetry.modes_checked,
            shell_modulus: self.modulus_note.clone(),
            eps_c: path
                .first_fold()
                .filter(|_| {
                    self.model.params.active_layers.is_some()
                        && self.model.params.parameter == LoadParameter::Kappa
                })
                .map(|f| f.lambda),
        })
    }
}

/// The equilibrium under the held loads of `problem` (its `[load]` pressure and edge
/// moment at their values), from which the path in the followed parameter starts
/// ([`crate::continuation::preload`] on the shell's preload path t (p, M)).
fn preload(problem: &ShellProblem, case: &Case) -> Result<Vec<f64>, Failure> {
    let ramp = ShellProblem {
        ramp: true,
        start: None,
        modulus_note: None,
        model: problem.model.clone(),
        modes: 0,
        pressure_sign: problem.pressure_sign,
        force_floor: crate::continuation::unit_force(problem),
        branch: None,
    };
    crate::continuation::preload::preload(&ramp, case.path.max_steps)
        .map_err(|e| preload_failure(e, case))
}

/// The shell's parameters of a case (its `[cap]`, `[active]`, `[material]`, `[shell]`,
/// `[edge]` and `[load]`), before the bilayer stand-in of [`CapModel::from_case`].
pub fn shell_params(case: &Case) -> ShellParams {
    ShellParams {
        radius: case.cap.radius,
        h: case.cap.h,
        theta: case.cap.theta,
        config: match case.active.config {
            case::ActiveConfig::Edge => Config::Edge,
            case::ActiveConfig::Bulk => Config::Bulk,
            case::ActiveConfig::Full => Config::Full,
        },
        theta_a: case.theta_a_eff(),
        nu: case.material.nu,
        e_active: case.material.e_active,
        e_passive: case.material.e_passive,
        profile: case.active.profile.as_ref().map(|p| {
            p.psi
                .iter()
                .copied()
                .zip(p.factor.iter().copied())
                .collect()
        }),
        elements: case.shell.elements.unwrap_or_else(|| {
            shell1d::default_elements(case.cap.radius, case.cap.h, case.cap.theta)
        }),
        grading: case.shell.grading,
        gauss_points: case.shell.gauss_points,
        support: match case.edge.support {
            case::Support::Free => shell1d::Support::Free,
            case::Support::Hinged => shell1d::Support::Hinged,
            case::Support::Clamped => shell1d::Support::Clamped,
        },
        pressure: pressure_sign(case) * case.load.pressure,
        pressure_kind: match case.load.pressure_kind {
            case::PressureKind::Follower => shell1d::PressureKind::Follower,
            case::PressureKind::Dead => shell1d::PressureKind::Dead,
        },
        edge_moment: case.load.edge_moment,
        apex_force: case.load.apex_force,
        parameter: match case.load.parameter {
            case::LoadParameter::Kappa => LoadParameter::Kappa,
            case::LoadParameter::Pressure => LoadParameter::Pressure,
            case::LoadParameter::EdgeMoment => LoadParameter::EdgeMoment,
            case::LoadParameter::ApexForce => LoadParameter::ApexForce,
        },
        active_layers: case
            .plies()
            .map(|p| crate::laminate::shell_layers(&p, case.cap.h)),
        passive_layers: case
            .passive_plies()
            .map(|p| crate::laminate::shell_layers(&p, case.cap.h)),
        grown_section: case.shell.section == case::ShellSectionKind::Grown,
        continuous_stretch: case.shell.continuous_stretch,
        imperfection: case
            .imperfection
            .to_model(case.cap.h, case.cap.radius, case.material.nu),
    }
}

/// +1 for a pressure on the outer face, -1 on the inner: the sign with which the shell's
/// midsurface carries `load.pressure` (positive pushing into the cap).
pub fn pressure_sign(case: &Case) -> f64 {
    match case.load.surface {
        case::LoadSurface::Outer => 1.0,
        case::LoadSurface::Inner => -1.0,
    }
}

/// The source paper's homogeneous stand-in for a laminate case: the one-modulus shell
/// under the gradient stimulus (kappa), its active modulus E_eq matching the laminate's
/// bending stiffness about its neutral axis ([`crate::laminate::equivalent_modulus`]),
/// and the note saying so. A passive laminate is replaced by its own E_eq.
pub fn bilayer_equivalent_case(case: &Case) -> (Case, String) {
    let h = case.cap.h;
    let e_eq = crate::laminate::equivalent_modulus(&case.plies().unwrap_or_default(), h);
    let mut c = case.clone();
    c.stimulus = case::StimulusSection::default();
    // Driven by kappa: the mismatch's bound and a grown section are not its.
    c.path.eps_max = None;
    c.shell.section = case::ShellSectionKind::Linear;
    c.material.e_active = e_eq;
    if let Some(p) = case.passive_plies() {
        c.material.e_passive = crate::laminate::equivalent_modulus(&p, h);
    }
    (
        c,
        format!(
            "active modulus E_eq = {e_eq:.6} MPa: the laminate's bending stiffness about its neutral axis, driven by kappa"
        ),
    )
}

/// The scale of the path parameter in the arclength (see [`ShellProblem`]).
pub fn parameter_scale(p: &ShellParams) -> f64 {
    match p.parameter {
        LoadParameter::Kappa => STIMULUS_SCALE / p.radius / p.kappa_per_stimulus(),
        LoadParameter::Pressure => classical_pressure(p),
        LoadParameter::EdgeMoment => {
            crate::model::edge_moment_scale(p.e_passive.max(p.e_active), p.h, p.radius, p.nu)
        }
        LoadParameter::ApexForce => {
            crate::model::apex_force_scale(p.e_passive, p.h, p.radius, p.theta, p.nu)
        }
    }
}

/// The classical buckling pressure of a complete sphere, p_cl = 2 E (h/R)^2 / sqrt(3 (1 - nu^2))
/// (MPa), with the passive modulus.
pub fn classical_pressure(p: &ShellParams) -> f64 {
    crate::model::classical_pressure(p.e_passive, p.h, p.radius, p.nu)
}

/// The largest |lambda| followed: kappa_max_R / R for the stimulus, 4 p_cl for a pressure,
/// 4 times the scale of an edge moment.
fn lambda_max(p: &ShellParams, kappa_max_r: f64) -> f64 {
    match p.parameter {
        LoadParameter::Kappa => kappa_max_r / p.radius / p.kappa_per_stimulus(),
        _ => 4.0 * parameter_scale(p),
    }
}

/// Default path-following settings of shell parameters (for studies that build
/// [`ShellParams`] directly): the ranges of [`lambda_max`] with the default kappa_max_R.
pub fn default_settings(params: &ShellParams) -> Settings {
    let max = lambda_max(params, case::PathSection::default().kappa_max_r);
    Settings {
        lambda_max: max,
        lambda_min: -max,
        ..Settings::default()
    }
}
