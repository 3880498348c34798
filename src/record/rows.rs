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

/// A path as every model's path table has it: the path parameter's name and unit, and
/// one row per point (`models::*::sampling`).
#[derive(Clone, Debug)]
pub struct PathTable {
    /// The parameter's symbol and unit: ("kappa", "1/mm"), ("eps", "-"), ("p", "MPa"), ...
    pub parameter: (&'static str, &'static str),
    pub rows: Vec<PathRow>,
}

/// One point of a path (every located fold among them), the same in both models.
#[derive(Clone, Debug)]
pub struct PathRow {
    /// Arclength of the path (dimensionless).
    pub s: f64,
    /// The path parameter, in the unit of [`PathTable::parameter`].
    pub parameter: f64,
    /// The curvature stimulus kappa (1/mm) of the point; `None` on a load path.
    pub kappa: Option<f64>,
    pub observables: CapObservables,
    /// Elastic energy (N mm).
    pub energy: f64,
    /// Its membrane and bending parts (N mm), where the model separates them (the shell).
    pub energy_parts: Option<(f64, f64)>,
    /// Negative pivots of the tangent's LDL^T.
    pub negative_pivots: usize,
    /// No more negative pivots than at the path's start (the stress-free cap is stable;
    /// the solid's mixed pressure unknowns add a fixed count of their own).
    pub stable: bool,
    pub fold: bool,
    /// Per harmonic n = 2..=modes the signed eigenvalue of K_n the symmetry check reads
    /// (negative: lost); NaN where the check did not look (the solid's past its first
    /// fold); empty without the check.
    pub lowest_eigenvalues: Vec<f64>,
}

/// One point of a deformed meridian (`models::shell::ShellProblem::profile_rows`).
#[derive(Clone, Debug)]
pub struct ProfileRow {
    /// "start" or "fold".
    pub state: &'static str,
    /// The path parameter of the state, and its stimulus kappa (1/mm; 0 on a load path).
    pub parameter: f64,
    pub kappa: f64,
    /// Reference arclength S (mm) and colatitude psi = S/R (rad).
    pub s: f64,
    pub psi: f64,
    /// Position (mm), tangent angle (rad), stretch.
    pub r: f64,
    pub z: f64,
    pub phi: f64,
    pub stretch: f64,
}
