//! Rows of the tables a run writes: the observables of a state, a path's points, a
//! deformed meridian. The models sample their paths into these; output only formats them.

/// The observables of docs/MODEL.md §2 at one equilibrium state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CapObservables {
    /// Edge rotation theta - phi(L) (rad), positive when the edge curls up.
    pub dbeta_out: f64,
    /// Rotation at the active/passive interface (rad), when there is one.
    pub dbeta_in: Option<f64>,
    /// Apex deflection (mm), positive downwards.
    pub apex_deflection: f64,
}

/// One point of a shell path with what the path CSV shows (`models::shell::ShellProblem::path_rows`).
#[derive(Clone, Debug)]
pub struct ShellPathRow {
    /// Arclength of the path (dimensionless).
    pub s: f64,
    /// The path parameter (kappa in 1/mm for a stimulus path).
    pub lambda: f64,
    /// lambda R.
    pub lambda_r: f64,
    pub observables: CapObservables,
    /// Membrane and bending energy (N mm).
    pub membrane_energy: f64,
    pub bending_energy: f64,
    pub negative_pivots: usize,
    pub fold: bool,
    /// The lowest eigenvalue of K_n for n = 2..=modes (unit-free; its sign matters).
    pub lowest_eigenvalues: Vec<f64>,
}

/// One point of a deformed meridian (`models::shell::ShellProblem::profile_rows`).
#[derive(Clone, Debug)]
pub struct ProfileRow {
    /// "start" or "fold".
    pub state: &'static str,
    /// The path parameter of the state.
    pub lambda: f64,
    /// Reference arclength S (mm) and colatitude psi = S/R (rad).
    pub s: f64,
    pub psi: f64,
    /// Position (mm), tangent angle (rad), stretch.
    pub r: f64,
    pub z: f64,
    pub phi: f64,
    pub stretch: f64,
}

/// One point of a solid path (`models::solid::SolidProblem::path_rows`).
#[derive(Clone, Debug)]
pub struct SolidPathRow {
    /// Arclength of the path (dimensionless).
    pub s: f64,
    /// The path parameter (kappa in 1/mm, a laminate's eps, a load).
    pub lambda: f64,
    /// The stimulus kappa (1/mm) of the point, where the parameter is one (else NaN).
    pub kappa: f64,
    pub observables: CapObservables,
    /// Elastic energy of the section's revolution (N mm).
    pub energy: f64,
    pub negative_pivots: usize,
    pub fold: bool,
    /// Per harmonic n = 2..=modes the signed eigenvalue of K_n nearest zero (negative:
    /// lost), at the points up to the first fold (the symmetry check's range); empty
    /// beyond it or without the check.
    pub lowest_eigenvalues: Vec<f64>,
}
