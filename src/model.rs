//! The contract between a cap model and the driver (`run::CapRun`), beyond the path
//! follower's [`Equilibrium`]: how a model is built from a case (refusing what it cannot
//! honour), the observables of docs/MODEL.md §2, what its path parameter means and its
//! scale, the end-of-path rule every cap shares, its symmetry check, its discretisation
//! for error estimates, and the fields of its own in the result record.
//!
//! Adding a model means implementing [`CapModel`]; following the path, running the
//! symmetry check, the snap point, kappa_c, its error estimate, the fully active twin and
//! the record are the driver's.

use crate::case::{Case, LoadParameter, short};
use crate::continuation::preload::PreloadError;
use crate::continuation::scan::ModeLoss;
use crate::continuation::{Equilibrium, Path, Settings, Verdict};
use crate::exit::Failure;
pub use crate::record::CapObservables;
use crate::record::ModelExtras;

/// Margin past the mirrored, inverted shape (in units of theta for the edge rotation, of
/// the cap height for the apex) that ends a path: a cap that gets there without a fold
/// everts smoothly (docs/MODEL.md §7.4).
pub const EVERSION_MARGIN: f64 = 0.25;

/// kappa R that serves as the stimulus' scale in the arclength: the stimulus that everts
/// a cap (kappa_c R is 1 to 10 over the source paper's range), so that kappa and the
/// displacements (over R) weigh alike. Weighting kappa more makes the fold a sharp corner
/// of the scaled path and costs 2-3 times the steps, for the same kappa_c.
pub const STIMULUS_SCALE: f64 = 10.0;

pub use crate::case::derived::classical_pressure;

/// The reference cap's height H0 = Z0(0) - Z0(L) (mm) and its edge's tangent angle
/// Phi0(L) (rad): R (1 - cos theta) and theta on the sphere (docs/MODEL.md §3c).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferenceShape {
    pub height: f64,
    pub edge_angle: f64,
}

/// The scale of an edge moment path in the arclength (N mm/mm): D (1 + nu) STIMULUS_SCALE / R,
/// the edge moment equivalent of the stimulus scale, with D = E h^3 / (12 (1 - nu^2)) of
/// the stiffer modulus `e`.
pub fn edge_moment_scale(e: f64, h: f64, radius: f64, nu: f64) -> f64 {
    let d = e * h.powi(3) / (12.0 * (1.0 - nu * nu));
    d * (1.0 + nu) * STIMULUS_SCALE / radius
}

/// The scale of an apex force (N): the force that moves the apex of a shallow spherical
/// shell by the cap's height H = R (1 - cos theta) in linear theory (Reissner's point load
/// on a shallow shell, w(0) = F R sqrt(3 (1 - nu^2)) / (4 E h^2)).
pub fn apex_force_scale(e: f64, h: f64, radius: f64, theta: f64, nu: f64) -> f64 {
    let height = radius * (1.0 - theta.cos());
    4.0 * e * h * h * height / (radius * (3.0 * (1.0 - nu * nu)).sqrt())
}

/// The scale in the arclength of a case's mechanical load parameter: [`classical_pressure`]
/// with the passive modulus for a pressure, [`edge_moment_scale`] with the stiffer modulus
/// for an edge moment; `None` on a stimulus path (each model scales its own stimulus).
pub fn load_scale(case: &Case) -> Option<f64> {
    let (c, m) = (&case.cap, &case.material);
    match case.load.parameter {
        LoadParameter::Kappa => None,
        LoadParameter::Pressure => Some(classical_pressure(m.e_passive, c.h, c.radius, m.nu)),
        LoadParameter::EdgeMoment => Some(edge_moment_scale(
            m.e_passive.max(m.e_active),
            c.h,
            c.radius,
            m.nu,
        )),
        LoadParameter::ApexForce => {
            Some(apex_force_scale(m.e_passive, c.h, c.radius, c.theta, m.nu))
        }
    }
}

/// What a model's symmetry check found along a path.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Symmetry {
    /// The highest harmonic checked (0: not checked).
    pub modes_checked: usize,
    /// The first loss of axisymmetry, with its state.
    pub loss: Option<ModeLoss>,
}

/// Sizes of a discretised model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModelSize {
    pub dofs: usize,
    pub elements: usize,
    /// Pressure unknowns of a mixed formulation (0 without).
    pub pressure_dofs: usize,
}

/// One refinement of a case for the error estimate of kappa_c: the case with another
/// discretisation, and the convergence order p that turns the difference into an error
/// (|dk| / (2^p - 1) for a halved mesh, Richardson), or `None` to take |dk| itself.
pub struct Refinement {
    pub case: Case,
    pub order: Option<i32>,
}

/// A cap model behind the driver.
pub trait CapModel: Equilibrium + Sized {
    /// The model's name in records and messages ("shell", "solid").
    const NAME: &'static str;

    /// The model of `case`. Every case key is honoured with its documented meaning or
    /// refused here, naming the key and the model (exit 2): never accepted and ignored.
    fn from_case(case: &Case) -> Result<Self, Failure>;

    /// Observables at state `u`.
    fn observe(&self, u: &[f64]) -> CapObservables;

    /// Why state `u` is inadmissible (the meridian touching the axis or itself, or folded
    /// over onto itself through a vanishing stretch), if it is.
    fn self_contact(&self, u: &[f64]) -> Option<String>;

    /// Whether this is a general body rather than a cap: the record's cap-derived fields
    /// (depth, prefactor, theta_a / sqrt(h/R)) then do not apply.
    fn is_body(&self) -> bool {
        false
    }

    /// kappa (1/mm) per unit of the path parameter: 1 when the path follows kappa, the
    /// free-bilayer curvature per unit mismatch for a bilayer; `None` when the path
    /// follows a mechanical load (then there is no kappa_c).
    fn kappa_per_parameter(&self) -> Option<f64>;

    /// kappa (1/mm) at path parameter `lambda`: kappa_per_parameter lambda on a stimulus
    /// path (a laminate's free curvature per unit eps), 0 on a load path.
    fn kappa_at(&self, lambda: f64) -> f64 {
        self.kappa_per_parameter().map_or(0.0, |k| k * lambda)
    }

    /// Where state (lambda, s) lies on its path, for its field frame.
    fn tag(&self, lambda: f64, arclength: f64) -> crate::record::fields::StateTag {
        crate::record::fields::StateTag {
            kappa: self.kappa_at(lambda),
            parameter: lambda,
            arclength,
        }
    }

    /// Whether a path without a fold goes on past the cap's eversion to the end of its
    /// range ([`crate::continuation::Settings::past_soft_end`]), so that the symmetry
    /// check sees the everted cap too.
    fn follows_past_eversion(&self) -> bool {
        false
    }

    /// The stored elastic energy of state `u` at path parameter `lambda` (N mm): the
    /// shell's membrane and bending energy, the solid's strain energy of the revolved
    /// section (the stimulus enters both as a natural state, so on a stimulus path this
    /// is the whole potential).
    fn energy(&self, u: &[f64], lambda: f64) -> f64;

    /// The reference cap's height and edge angle (the sphere's, or its imperfect
    /// shape's, docs/MODEL.md §3c), against which eversion is measured.
    fn reference_shape(&self) -> ReferenceShape;

    /// Whether the cap at `o` has landed inverted (docs/MODEL.md §2): its rim turned past
    /// the flat state (dbeta_out > Phi0(L), theta on the sphere) and its apex moved past
    /// the plane of the rim at the start (apex deflection > the cap height H0, R (1 - cos
    /// theta) on the sphere); both halfway to the mirrored shape at which the eversion rule
    /// of [`CapModel::end_of_path`] ends a path.
    fn is_inverted(&self, o: &CapObservables) -> bool {
        let shape = self.reference_shape();
        o.dbeta_out > shape.edge_angle && o.apex_deflection > shape.height
    }

    /// The end-of-path rule of every cap model (docs/MODEL.md §7.4): a self-contacting
    /// meridian is inadmissible (nothing from it is reported); a cap whose apex has moved
    /// past (2 + margin) times the cap height H0 (R (1 - cos theta) on the sphere), or whose
    /// edge has rotated past (2 + margin) Phi0(L) (theta), has everted past its mirrored
    /// shape (the follower's soft end).
    fn end_of_path(&self, u: &[f64]) -> Verdict {
        if let Some(why) = self.self_contact(u) {
            return Verdict::Inadmissible(why);
        }
        let o = self.observe(u);
        let ReferenceShape {
            height: h0,
            edge_angle: theta,
        } = self.reference_shape();
        if o.apex_deflection > (2.0 + EVERSION_MARGIN) * h0 {
            return Verdict::SoftEnd(format!(
                "inverted: the apex has moved {:.4} mm, past twice the cap height {:.4} mm",
                o.apex_deflection, h0
            ));
        }
        if o.dbeta_out > (2.0 + EVERSION_MARGIN) * theta {
            return Verdict::SoftEnd(format!(
                "everted: dbeta_out = {:.4} rad is past the mirrored orientation 2 theta = {:.4} rad",
                o.dbeta_out,
                2.0 * theta
            ));
        }
        Verdict::Continue
    }

    /// The model's symmetry check along `path` (followed with `settings`), harmonics
    /// 2..=the case's `shell.modes` or `solid.modes` (docs/MODEL.md §5). By default: none.
    fn symmetry(&self, _path: &Path, _settings: &Settings) -> Symmetry {
        Symmetry::default()
    }

    /// What the path follows (docs/MODEL.md §2): kappa, a laminate's eps, a load, or a
    /// body's growth parameter or load factor.
    fn path_parameter(&self) -> crate::record::PathParameter;

    /// The path parameter's symbol and unit ("kappa", "1/mm"; "p", "MPa").
    fn parameter_label(&self) -> (&'static str, &'static str) {
        self.path_parameter().label()
    }

    /// The largest |lambda| followed: kappa_max_R / R in kappa for a stimulus path.
    fn lambda_max(&self, case: &Case) -> f64;

    /// The discretisations whose kappa_c estimate the error of this one's; empty when the
    /// model cannot refine itself (a user's own mesh).
    fn refinements(&self, case: &Case) -> Vec<Refinement>;

    fn size(&self) -> ModelSize;

    /// The model's own record fields for a followed path, with what its symmetry check
    /// found.
    fn extras(&self, case: &Case, path: &Path, symmetry: &Symmetry) -> ModelExtras;
}

/// The failure of a case's preload ramp (docs/MODEL.md §7.5), in the case's terms: held
/// loads beyond the first fold under them are bad input (hold less), a ramp that did not
/// reach them a failed solve.
pub fn preload_failure(e: PreloadError, case: &Case) -> Failure {
    // What is held: a cap's load.pressure, load.edge_moment and load.apex_force, a body's
    // loaded boundaries.
    let held = if case.is_body() {
        let loads: Vec<String> = case
            .solid
            .boundaries
            .iter()
            .enumerate()
            .filter_map(|(i, b)| {
                let what = match (b.value, b.traction) {
                    (Some(v), _) => format!("pressure {} MPa", short(v)),
                    (None, Some([tr, tz])) => {
                        format!("traction ({}, {}) MPa", short(tr), short(tz))
                    }
                    (None, None) => return None,
                };
                Some(format!(
                    "solid.boundaries[{i}] (group \"{}\", {what})",
                    b.group
                ))
            })
            .collect();
        loads.join(", ")
    } else {
        format!(
            "load.pressure = {}, load.edge_moment = {}, load.apex_force = {}",
            short(case.load.pressure),
            short(case.load.edge_moment),
            short(case.load.apex_force)
        )
    };
    let (body, them) = if case.is_body() {
        ("body", "the held loads")
    } else {
        ("cap", "them")
    };
    match e {
        PreloadError::FoldAt(t) => Failure::BadInput(format!(
            "{held}: the {body} snaps under {them} before they are reached (a fold at {t:.6} of them): no preloaded equilibrium on the first branch; hold less",
        )),
        PreloadError::StoppedAt(t, why) => Failure::Solve(format!(
            "the preload path under the held loads stopped at {t:.6} of them: {why}"
        )),
        PreloadError::NoPoint => Failure::Solve("the preload path has no point".into()),
        PreloadError::Landing => Failure::Solve(
            "Newton at the full held loads did not converge on the preload path".into(),
        ),
    }
}

/// One second-order share of Koiter's b (docs/MODEL.md §5b): with K_k (harmonic `n`, its
/// stream loaded in `f`) factored, v_k = -K_k^-1 r / 2 and the share D3Pi[phi, phi, v_k] =
/// r . v_k. Refused where K_k has more negative pivots than `baseline` (its own, such as
/// a mixed operator's pressure block): the harmonic is itself unstable there.
pub fn second_order_share(
    f: &mut dyn crate::linalg::SymmetricSolver,
    n: usize,
    baseline: usize,
    r: &[f64],
) -> Result<f64, String> {
    let v = second_order_field(f, n, baseline, r)?;
    Ok(r.iter().zip(&v).map(|(a, b)| a * b).sum::<f64>())
}

/// The second-order field v = -K^-1 r / 2 of harmonic `n` (K in `f`, not yet factored;
/// r = D3Pi[phi, phi, .] in its unknowns), refused where K has more than `baseline`
/// negative pivots; D3Pi[phi, phi, v] = r . v is [`second_order_share`].
pub fn second_order_field(
    f: &mut dyn crate::linalg::SymmetricSolver,
    n: usize,
    baseline: usize,
    r: &[f64],
) -> Result<Vec<f64>, String> {
    f.factor()
        .map_err(|e| format!("K_{n} at the bifurcation: {e}"))?;
    if f.negative_pivots() > baseline {
        return Err(format!(
            "harmonic {n} is itself unstable at the bifurcation: the second-order field is not defined"
        ));
    }
    let mut v = r.to_vec();
    f.solve_in_place(&mut v);
    v.iter_mut().for_each(|x| *x *= -0.5);
    Ok(v)
}

/// b's three shares, lambda_2 / lambda_b = -(D4/6 + sum of the second-order shares) /
/// (phi^T K_n' phi lambda_b), split as (quartic, harmonic 0, harmonic 2n).
pub fn koiter_parts(quartic: f64, shares: [f64; 2], rate: f64, lambda_b: f64) -> [f64; 3] {
    let denom = rate * lambda_b;
    [
        -(quartic / 6.0) / denom,
        -shares[0] / denom,
        -shares[1] / denom,
    ]
}

/// The path-following settings of `case` for `model`: `[path]` max_steps, and the
/// parameter range from `[path]` kappa_max_R (or the model's load range), a laminate's
/// mismatch bounded by `path.eps_max` too.
pub fn settings<M: CapModel>(
    model: &M,
    case: &Case,
    stop_at_first_fold: bool,
) -> crate::continuation::Settings {
    let mut lmax = model.lambda_max(case);
    if model.path_parameter() == crate::record::PathParameter::Eps
        && let Some(e) = case.eps_max()
    {
        lmax = lmax.min(e);
    }
    crate::continuation::Settings {
        lambda_max: lmax,
        lambda_min: -lmax,
        max_steps: case.path.max_steps,
        stop_at_first_fold,
        past_soft_end: model.follows_past_eversion(),
        // Which fold is the snap needs each fold's landing on the path (src/snaps.rs).
        regain_fold_parameter: model.kappa_per_parameter().is_some() && !model.is_body(),
        ..crate::continuation::Settings::default()
    }
}
