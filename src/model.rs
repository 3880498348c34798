//! What a cap model gives the driver ([`crate::run::CapRun`]) beyond the path follower's
//! [`Equilibrium`]: how it is built from a case (refusing what it cannot honour), the
//! observables of MODEL.md section 2, what its path parameter means, its discretisation
//! for error estimates, and the fields of its own in the result record.
//!
//! Adding a model means implementing this trait; the stop rules, the snap point, kappa_c,
//! its error estimate, the fully active twin and the record are the driver's.

use crate::case::Case;
use crate::continuation::{Equilibrium, Path, Settings};
use crate::exit::Failure;
use crate::record::ModelExtras;

/// The observables of MODEL.md section 2 at one equilibrium state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CapObservables {
    /// Edge rotation theta - phi(L) (rad), positive when the edge curls up.
    pub dbeta_out: f64,
    /// Rotation at the active/passive interface (rad), when there is one.
    pub dbeta_in: Option<f64>,
    /// Apex deflection (mm), positive downwards.
    pub apex_deflection: f64,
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

    /// Why state `u` is inadmissible (the meridian touching the axis or itself), if it is.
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

    /// Whether a path without a fold goes on past the cap's eversion to the end of its
    /// range ([`crate::continuation::Settings::past_eversion`]), so that the symmetry
    /// check sees the everted cap too. The shell does on a stimulus path (milliseconds);
    /// the solid stops at the eversion (it has no symmetry check yet).
    fn follows_past_eversion(&self) -> bool {
        false
    }

    /// The path parameter's symbol and unit when it is a load ("p", "MPa").
    fn parameter_label(&self) -> (&'static str, &'static str);

    /// The largest |lambda| followed: kappa_max_R / R in kappa for a stimulus path.
    fn lambda_max(&self, case: &Case) -> f64;

    /// The discretisations whose kappa_c estimate the error of this one's; empty when the
    /// model cannot refine itself (a user's own mesh).
    fn refinements(&self, case: &Case) -> Vec<Refinement>;

    fn size(&self) -> ModelSize;

    /// The model's own record fields for a followed path (`settings` as followed).
    fn extras(&self, case: &Case, path: &Path, settings: &Settings, modes: usize) -> ModelExtras;
}
