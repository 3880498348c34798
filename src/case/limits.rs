//! The limits of the case keys that are physics or numerics, each with its reason (the
//! errors quote them), and the short form of numbers in messages.

/// Lengths in mm: R up to 1 km; beyond, energies ~ E R^3 approach overflow.
pub const R_MAX: f64 = 1e6;
/// h/R: thinner caps are beyond double precision, the membrane stiffness exceeding the
/// bending stiffness by 12 (R/h)^2.
pub const H_OVER_R_MIN: f64 = 1e-6;
/// Moduli in MPa: 1 Pa to 1 TPa.
pub const E_MIN: f64 = 1e-6;
pub const E_MAX: f64 = 1e6;
/// E_active / E_passive (the source paper studies 0.005 to 200): beyond 1e4 the
/// tangent's conditioning loses the fold's digits.
pub const E_RATIO_MAX: f64 = 1e4;
/// Layers of a laminate section (the gmsh template takes LAYERS_MAX - 1 interfaces).
pub const LAYERS_MAX: usize = 9;
/// Shell elements: at least 8 (the error estimate halves the mesh, and each segment
/// of the meridian needs two); at most one per h/50 of meridian (shorter elements add
/// round-off and nothing a shell theory resolves), and 20000.
pub const ELEMENTS_MIN: usize = 8;
pub const ELEMENTS_PER_THICKNESS: f64 = 50.0;
pub const ELEMENTS_MAX: usize = 20_000;
/// Gauss points of the shell: fewer than 3 under-integrate the cubic Hermite element
/// (zero-energy modes: kappa_c 4 to 100 times too small).
pub const GAUSS_MIN: usize = 3;
pub const GAUSS_MAX: usize = 5;
/// Solid elements along the meridian: at least 8 (the error estimate halves them).
pub const N_MERID_MIN: usize = 8;
pub const N_MERID_MAX: usize = 10_000;
/// The narrowest active or passive region, as a fraction of theta.
pub const REGION_MIN: f64 = 1e-3;
/// Path steps and range.
pub const MAX_STEPS_MAX: usize = 1_000_000;
pub const KAPPA_MAX_R_MAX: f64 = 1e4;

/// The highest harmonic of the symmetry check by default (both models): the caps of the
/// source paper's range lose axisymmetry, where they do, at n = 2 to 11 (docs/VALIDATION.md).
pub const DEFAULT_MODES: usize = 16;

/// A number in short form for messages: plain between 1e-4 and 1e6, scientific outside
/// (never hundreds of digits).
pub fn short(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-4..1e6).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}
