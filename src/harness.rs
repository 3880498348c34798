//! The harness: the only caller of the driver. A case is solved by the models it asks for
//! and recorded ([`CaseRecord`], [`CompareRecord`]); every command is a thin layer over
//! these functions.

use crate::case::{Case, StimulusKind};
use crate::continuation::PathPoint;
use crate::exit::Failure;
use crate::model::CapModel;
use crate::models::shell::ShellProblem;
use crate::models::solid::SolidProblem;
pub use crate::record::Model;
pub use crate::record::case_id;
use crate::record::{BilayerComparison, CapResult, CaseRecord, CompareRecord, ModelOutcome, Ratio};
pub use crate::run::RunOptions;
use crate::run::{CapRun, Twins};

/// One model's run of a case: the path (for fields, CSV and VTK) and its record.
pub struct Solved<M> {
    pub run: CapRun<M>,
    pub result: CapResult,
}

impl<M: CapModel> Solved<M> {
    /// Why the solve failed before any fold, if it did.
    pub fn failed(&self) -> Option<String> {
        self.run
            .failed()
            .map(|why| format!("{} solve failed: {why}", M::NAME))
    }
}

/// Solves `case` with model `M`. Bad input (a key the model cannot honour, a mesh that
/// cannot be read) is an error; a solve that fails is a [`Solved`] whose
/// [`Solved::failed`] says why, with what it computed.
pub fn solve<M: CapModel>(
    case: &Case,
    options: &RunOptions,
    progress: &mut dyn FnMut(&PathPoint),
) -> Result<Solved<M>, Failure> {
    solve_with::<M>(case, options, None, progress)
}

/// As [`solve`], with kappa_c^full from `twins` where known.
pub fn solve_with<M: CapModel>(
    case: &Case,
    options: &RunOptions,
    twins: Option<&Twins>,
    progress: &mut dyn FnMut(&PathPoint),
) -> Result<Solved<M>, Failure> {
    let run = CapRun::<M>::of_case(case, options, progress)?;
    let result = run.result_with(case, options, twins);
    Ok(Solved { run, result })
}

/// One model's part of a record.
pub fn outcome<M: CapModel>(case: &Case, options: &RunOptions) -> ModelOutcome {
    outcome_from(solve::<M>(case, options, &mut |_| {}))
}

/// The outcome of `model` on `case` with shared twins.
pub fn outcome_with(
    model: Model,
    case: &Case,
    options: &RunOptions,
    twins: Option<&Twins>,
) -> ModelOutcome {
    match model {
        Model::Shell => outcome_from(solve_with::<ShellProblem>(
            case,
            options,
            twins,
            &mut |_| {},
        )),
        Model::Solid => outcome_from(solve_with::<SolidProblem>(
            case,
            options,
            twins,
            &mut |_| {},
        )),
    }
}

/// Computes, in parallel, the fully active twins the cases of a sweep need (one per
/// distinct twin and model), so that every case takes its kappa_c^full from `twins`.
pub fn fill_twins(cases: &[&Case], models: &[Model], twins: &Twins) {
    use rayon::prelude::*;
    let mut todo: Vec<(String, Model, Case)> = Vec::new();
    for c in cases {
        if c.active.config == crate::case::ActiveConfig::Full {
            continue;
        }
        for &m in models {
            let key = Twins::key(m.name(), c);
            if twins.get(&key).is_none() && !todo.iter().any(|(k, _, _)| *k == key) {
                todo.push((key, m, c.fully_active()));
            }
        }
    }
    let found: Vec<(String, crate::run::Twin)> = todo
        .into_par_iter()
        .map(|(key, m, case)| {
            let twin = match m {
                Model::Shell => CapRun::<ShellProblem>::twin(&case),
                Model::Solid => CapRun::<SolidProblem>::twin(&case),
            };
            (key, twin)
        })
        .collect();
    for (key, k) in found {
        twins.insert(key, k);
    }
}

/// The part of a record a solve gives.
pub fn outcome_from<M: CapModel>(solved: Result<Solved<M>, Failure>) -> ModelOutcome {
    match solved {
        Ok(s) => match s.failed() {
            Some(error) => ModelOutcome::Failed { error },
            None => ModelOutcome::Solved(Box::new(s.result)),
        },
        Err(e) => ModelOutcome::Failed {
            error: e.to_string(),
        },
    }
}

/// The outcome of `model` on `case`.
pub fn outcome_of(model: Model, case: &Case, options: &RunOptions) -> ModelOutcome {
    match model {
        Model::Shell => outcome::<ShellProblem>(case, options),
        Model::Solid => outcome::<SolidProblem>(case, options),
    }
}

/// kappa_c of `case` by `model`, the path stopped at the first fold (None without a
/// fold, or when the case cannot be solved).
pub fn kappa_c(model: Model, case: &Case) -> Option<f64> {
    match model {
        Model::Shell => CapRun::<ShellProblem>::kappa_c(case).ok().flatten(),
        Model::Solid => CapRun::<SolidProblem>::kappa_c(case).ok().flatten(),
    }
}

/// The global snap-through's kappa (1/mm) of `case` by `model` (docs/MODEL.md §2), from
/// the whole path; None without one, or when the case cannot be solved.
pub fn kappa_global(model: Model, case: &Case) -> Option<f64> {
    match model {
        Model::Shell => CapRun::<ShellProblem>::snaps(case).kappa_global,
        Model::Solid => CapRun::<SolidProblem>::snaps(case).kappa_global,
    }
}

/// The record of one case: one part per model, and the solid/shell ratio where both ran.
pub fn evaluate_case(case: &Case, models: &[Model], options: RunOptions) -> CaseRecord {
    evaluate_case_with(case, models, options, None)
}

/// As [`evaluate_case`], with kappa_c^full from `twins` where known.
pub fn evaluate_case_with(
    case: &Case,
    models: &[Model],
    options: RunOptions,
    twins: Option<&Twins>,
) -> CaseRecord {
    let shell = models
        .contains(&Model::Shell)
        .then(|| outcome_with(Model::Shell, case, &options, twins));
    let solid = models
        .contains(&Model::Solid)
        .then(|| outcome_with(Model::Solid, case, &options, twins));
    let mut r = record(case, models, shell, solid);
    if case.is_laminate()
        && let Some(solid) = &r.solid
        && r.shell.is_some()
    {
        let eq = one_modulus_shell(case, &options);
        r.ratio_bilayer_shell = Some(Ratio::of(solid, &eq));
        r.shell_bilayer_equivalent = Some(eq);
    }
    r
}

/// The one-modulus stand-in of a bilayer case ([`crate::models::shell::bilayer_equivalent_case`]),
/// its record saying which modulus it stands in with.
fn one_modulus_shell(case: &Case, options: &RunOptions) -> ModelOutcome {
    let (eq_case, note) = crate::models::shell::bilayer_equivalent_case(case);
    let mut eq = outcome::<ShellProblem>(&eq_case, options);
    if let ModelOutcome::Solved(r) = &mut eq
        && let crate::record::ModelExtras::Shell(x) = &mut r.extras
    {
        x.shell_modulus = Some(note);
    }
    eq
}

/// The record of a case from its models' outcomes.
pub fn record(
    case: &Case,
    models: &[Model],
    shell: Option<ModelOutcome>,
    solid: Option<ModelOutcome>,
) -> CaseRecord {
    let ratio = match (&shell, &solid) {
        (Some(sh), Some(so)) => Some(Ratio::of(so, sh).into()),
        _ => None,
    };
    CaseRecord {
        case_id: case_id(case, models),
        case: case.clone(),
        models: models.to_vec(),
        shell,
        solid,
        ratio,
        index: None,
        values: None,
        shell_bilayer_equivalent: None,
        ratio_bilayer_shell: None,
    }
}

/// Why `compare` refuses `case`, if it does: its two models must solve the same problem,
/// and a general body (`[[solid.regions]]`) is the solid's alone.
pub fn comparable(case: &Case) -> Result<(), Failure> {
    if case.is_body() {
        return Err(Failure::BadInput(
            "solid.regions: compare solves the case's cap with the shell and the solid; a general body is the solid's alone (run `snapcap solid`)".into(),
        ));
    }
    Ok(())
}

/// `snapcap compare`: the shell and the solid with the gradient stimulus, and for a
/// bilayer case also the solid bilayer against the layered shell of the same bilayer (at
/// the same eps: kappa_c is Timoshenko's curvature of eps_c in both, so the ratio of
/// kappa_c is that of eps_c) and against the bending-equivalent one-modulus shell.
pub fn compare(case: &Case, options: RunOptions) -> CompareRecord {
    let mut gradient = case.clone();
    gradient.stimulus.kind = StimulusKind::Gradient;
    // The gradient twin is a homogeneous cap: no layers (an eps calibration has no
    // meaning for it; a kappa one keeps its).
    gradient.stimulus.layers = None;
    gradient.stimulus.passive_layers = None;
    if let Some(c) = &gradient.stimulus.calibration
        && c.calibrated() == crate::case::calibration::Calibrated::Eps
    {
        gradient.stimulus.calibration = None;
    }
    let shell = outcome::<ShellProblem>(&gradient, &options);
    let solid = outcome::<SolidProblem>(&gradient, &options);
    let ratio = Ratio::of(&solid, &shell).into();
    let bilayer = case.is_laminate().then(|| {
        // The same bilayer in both models (the layered shell), and the source paper's
        // one-modulus stand-in driven by Timoshenko's kappa.
        let laminate = outcome::<ShellProblem>(case, &options);
        let solid_bilayer = outcome::<SolidProblem>(case, &options);
        let shell_eq = one_modulus_shell(case, &options);
        let r = Ratio::of(&solid_bilayer, &shell_eq);
        let rl = Ratio::of(&solid_bilayer, &laminate);
        BilayerComparison {
            shell_laminate: laminate,
            shell_bilayer_equivalent: shell_eq,
            solid_bilayer,
            ratio_bilayer_laminate: rl.value,
            ratio_bilayer_laminate_uncertainty: rl.uncertainty,
            ratio_bilayer_shell: r.value,
            ratio_bilayer_uncertainty: r.uncertainty,
        }
    });
    let symmetry = match (shell.result(), solid.result()) {
        (Some(a), Some(b)) if b.solid().is_some_and(|x| x.modes_checked >= 2) => {
            let (ba, bb) = (
                a.shell().and_then(|x| x.bifurcation.as_ref()),
                b.solid().and_then(|x| x.bifurcation.as_ref()),
            );
            Some(crate::record::SymmetryComparison {
                n_shell: ba.map(|x| x.n),
                n_solid: bb.map(|x| x.n),
                ratio_bifurcation: match (ba, bb) {
                    (Some(x), Some(y)) if x.n == y.n => Some(y.value / x.value),
                    _ => None,
                },
            })
        }
        _ => None,
    };
    CompareRecord {
        case_id: case_id(case, &[Model::Shell, Model::Solid]),
        case: case.clone(),
        shell,
        solid,
        ratio,
        bilayer,
        symmetry,
    }
}
