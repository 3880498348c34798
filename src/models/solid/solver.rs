//! The solid's factorisation: which one `[solid] solver = "auto"` takes (the skyline or
//! faer's sparse LDL^T, by size and profile), and from which size its correctors keep a
//! factorisation over their iterations.

use crate::case;
use crate::linalg::{LinalgError, SkylineLdlt, SparseLdlt, SymmetricSolver};

/// `auto` takes faer's sparse LDL^T from this many unknowns on: measured on a thick cap
/// (R = 10, h = 1.35, theta = 1), structured and gmsh Tri6, the two tie at 20 000 unknowns
/// and the sparse factorisation is 1.3 to 1.6 times faster at 30 000 to 45 000 and 2.4 to 5
/// times at 77 000 to 124 000 (docs/VALIDATION.md, "Linear solvers";
/// `cargo run --release --example solver_scaling`).
pub const AUTO_SPARSE_DIM: usize = 30_000;

/// From this many unknowns on a solid path's correctors keep a factorisation over their
/// iterations (modified Newton, [`crate::continuation::Equilibrium::reuses_factorisation`]):
/// the sparse factorisation grows like n^1.44 on gmsh meshes and the assembly like n, so
/// on large meshes iterations that only assemble and solve pay even at a linear rate.
/// Measured on the Tri6 thick cap to its fold (whole processes, docs/VALIDATION.md): at
/// 32k unknowns it does not pay (165 -> 130 factorisations of 0.04 s each, but more
/// steps and solves: 15.8 -> 18.0 s); at 124k it does (81 -> 52 factorisations, 54.0 ->
/// 39.4 s), and at 277k (58 -> 47, 128.7 -> 95.1 s). Below it, full Newton as before.
pub const REUSE_FACTORISATION_DIM: usize = 100_000;

/// Below [`AUTO_SPARSE_DIM`], `auto` still takes the sparse factorisation when the
/// skyline's profile (its factor's size in the mesh's numbering) exceeds this many times
/// the sparse factor's: a numbering that is poor for a profile (a body that is not a
/// strip along the meridian).
pub const AUTO_PROFILE_RATIO: f64 = 2.0;

/// The factorisation `choice` means for the solid `model`: `auto` resolved by the
/// size and profile rules ([`AUTO_SPARSE_DIM`], [`AUTO_PROFILE_RATIO`]; below the size it
/// builds the sparse symbolic factorisation to measure the profile rule), the others as
/// given.
pub fn resolve_solver(
    model: &solid2d::model::SolidModel,
    choice: case::SolverChoice,
) -> Result<case::SolverChoice, LinalgError> {
    if choice != case::SolverChoice::Auto {
        return Ok(choice);
    }
    let (n, pattern) = (model.ndof(), model.tangent_pattern());
    if n >= AUTO_SPARSE_DIM {
        return Ok(case::SolverChoice::Sparse);
    }
    let sparse = SparseLdlt::new(n, pattern, &model.pressure_flags())?;
    let profile = SkylineLdlt::profile_len(n, pattern);
    Ok(
        if profile as f64 > AUTO_PROFILE_RATIO * sparse.factor_len() as f64 {
            case::SolverChoice::Sparse
        } else {
            case::SolverChoice::Skyline
        },
    )
}

/// The factorisation of the solid `model`'s tangent (`auto` resolved first).
pub fn solid_solver(
    model: &solid2d::model::SolidModel,
    choice: case::SolverChoice,
) -> Result<Box<dyn SymmetricSolver>, LinalgError> {
    let (n, pattern) = (model.ndof(), model.tangent_pattern());
    Ok(match resolve_solver(model, choice)? {
        case::SolverChoice::Sparse => {
            Box::new(SparseLdlt::new(n, pattern, &model.pressure_flags())?)
        }
        _ => Box::new(SkylineLdlt::from_pattern(n, pattern)),
    })
}
