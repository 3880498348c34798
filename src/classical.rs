//! The classical clamped shallow caps under uniform follower pressure, with the published
//! values they are checked against.
//!
//! A cap of radius R, thickness h and rise H = R (1 - cos theta) is described by the rise
//! parameter lambda, lambda^2 = 4 sqrt(3 (1 - nu^2)) H/h, and its pressures by
//! p_cl = 2 E (h/R)^2 / sqrt(3 (1 - nu^2)), the classical buckling pressure of the
//! complete sphere. The tables are those of Teng and Rotter (1989a, Table 1: axisymmetric
//! snap-through, nu = 0.3, with Budiansky 1959 and Dumir and Nath 1984) and Teng and
//! Rotter (1989b, Table 3: non-axisymmetric bifurcation, nu = 1/3, with Huang 1964), as
//! tabulated in the example inputs of AQUINAS-FE (github.com/AchilleasF/AQUINAS-FE,
//! src/Examples/input_Example_GNA05.csv and input_Example_GNA06.csv, BSD 3-Clause).

use serde::Serialize;
use shell1d::{LoadParameter, PressureKind, ShellParams, Support};

use crate::models::shell::symmetry::{first_bifurcation, first_bifurcation_among};
use crate::models::shell::{classical_pressure, default_settings};
use crate::run::run_shell;

/// Published axisymmetric snap-through pressures p_cr/p_cl of clamped caps (nu = 0.3).
#[derive(Clone, Copy, Debug)]
pub struct PublishedSnap {
    pub lambda: f64,
    pub budiansky_1959: f64,
    pub dumir_nath_1984: f64,
    pub teng_rotter_1989a: f64,
}

/// Teng and Rotter (1989a), Table 1.
pub const AXISYMMETRIC_SNAP: [PublishedSnap; 6] = [
    snap(4.0, 0.578, 0.58, 0.563),
    snap(5.0, 0.629, 0.63, 0.615),
    snap(5.5, 0.789, 0.785, 0.746),
    snap(6.0, 0.995, 0.986, 0.972),
    snap(7.0, 1.068, 1.042, 1.046),
    snap(8.0, 1.13, 1.115, 1.109),
];

const fn snap(lambda: f64, b: f64, dn: f64, tr: f64) -> PublishedSnap {
    PublishedSnap {
        lambda,
        budiansky_1959: b,
        dumir_nath_1984: dn,
        teng_rotter_1989a: tr,
    }
}

/// Published non-axisymmetric bifurcation pressures p_b/p_cl and wave numbers of clamped
/// caps (nu = 1/3).
#[derive(Clone, Copy, Debug)]
pub struct PublishedBifurcation {
    pub lambda: f64,
    pub huang_1964: (f64, usize),
    pub teng_rotter_1989b: (f64, usize),
}

/// Teng and Rotter (1989b), Table 3.
pub const BIFURCATION: [PublishedBifurcation; 8] = [
    bif(6.0, 0.775, 2, 0.777, 2),
    bif(7.0, 0.76, 3, 0.763, 3),
    bif(8.0, 0.766, 4, 0.769, 4),
    bif(9.0, 0.777, 4, 0.778, 4),
    bif(10.0, 0.776, 5, 0.778, 5),
    bif(12.0, 0.78, 7, 0.782, 7),
    bif(14.0, 0.782, 9, 0.787, 9),
    bif(16.0, 0.79, 11, 0.792, 11),
];

const fn bif(lambda: f64, ph: f64, nh: usize, pt: f64, nt: usize) -> PublishedBifurcation {
    PublishedBifurcation {
        lambda,
        huang_1964: (ph, nh),
        teng_rotter_1989b: (pt, nt),
    }
}

/// R/h of the caps computed here (the published values are for thin shallow caps).
pub const RADIUS_OVER_THICKNESS: f64 = 1.0e4;

/// The clamped cap of rise parameter `lambda` (R = 1e4 mm, h = 1 mm, E = 1 MPa) with the
/// path following the follower pressure, on `elements` elements (None: the default mesh,
/// and at least 48).
pub fn clamped_cap(lambda: f64, nu: f64, elements: Option<usize>) -> ShellParams {
    let (radius, h) = (RADIUS_OVER_THICKNESS, 1.0);
    let rise = lambda * lambda * h / (4.0 * (3.0 * (1.0 - nu * nu)).sqrt());
    let theta = (1.0 - rise / radius).acos();
    let mut p = ShellParams::full_cap(radius, h, theta, nu);
    (p.e_active, p.e_passive) = (1.0, 1.0);
    p.support = Support::Clamped;
    p.parameter = LoadParameter::Pressure;
    p.pressure_kind = PressureKind::Follower;
    p.elements = elements.unwrap_or(48.max(p.elements));
    p
}

/// What the shell finds for one clamped cap.
#[derive(Clone, Debug, Serialize)]
pub struct ClampedResult {
    pub lambda: f64,
    pub nu: f64,
    pub elements: usize,
    /// Axisymmetric snap-through pressure p_cr/p_cl (None: no fold).
    pub snap: Option<f64>,
    /// First non-axisymmetric bifurcation p_b/p_cl and its wave number, n = 2..=`modes`.
    pub bifurcation: Option<(f64, usize)>,
    /// Whether the bifurcation comes before the axisymmetric snap.
    pub before_fold: bool,
    /// The next harmonics' own crossings p/p_cl (n - 1 and n + 1 of the first, None where
    /// that harmonic stays stable up to the fold): how close the competition for n is.
    pub neighbours: (Option<f64>, Option<f64>),
}

/// Follows the clamped cap's path to its first fold and checks harmonics 2..=`modes`.
pub fn solve_clamped(lambda: f64, nu: f64, elements: Option<usize>, modes: usize) -> ClampedResult {
    let p = clamped_cap(lambda, nu, elements);
    let elements = p.elements;
    let mut s = default_settings(&p);
    s.stop_at_first_fold = true;
    let pcl = classical_pressure(&p);
    let run = run_shell(p, &s, &mut |_| {}).expect("a valid clamped cap");
    let snap = run.snap.as_ref().map(|sn| sn.value / pcl);
    let b = (modes >= 2)
        .then(|| first_bifurcation(&run.model, &run.path, modes, &s))
        .flatten();
    let one = |n: usize| {
        first_bifurcation_among(&run.model, &run.path, vec![n], &s).map(|b| b.value / pcl)
    };
    let neighbours = match &b {
        Some(b) if b.n > 2 => (one(b.n - 1), one(b.n + 1)),
        Some(b) => (None, one(b.n + 1)),
        None => (None, None),
    };
    ClampedResult {
        lambda,
        nu,
        elements,
        snap,
        before_fold: b.as_ref().is_some_and(|b| b.before_fold),
        bifurcation: b.map(|b| (b.value / pcl, b.n)),
        neighbours,
    }
}
