//! Koiter's post-buckling coefficient b at the shell's first bifurcation (docs/MODEL.md
//! §5b): the second-order field in harmonics 0 and 2n from the energy's third variation,
//! then b from the fourth, and Koiter's imperfection law where b < 0.
//!
//! About the fundamental path q0(lambda), v = xi phi + xi^2 v2 + ..., lambda - lambda_b =
//! lambda_2 xi^2 + ...: equilibrium at order xi^2 gives K v2 = -D3Pi[phi, phi]/2 (K the
//! harmonic operators K_0 and K_2n), and its projection on phi at order xi^3
//!
//! ```text
//! lambda_2 = -(D4Pi[phi^4]/6 + D3Pi[phi, phi, v2]) / (phi^T K_n' phi),
//! ```
//!
//! K_n' = dK_n/dlambda along the path. With phi scaled so that its largest normal
//! displacement is h, xi is the mode's amplitude over h and b = lambda_2 / lambda_b in
//! lambda / lambda_b = 1 + b xi^2 (Koiter; Hutchinson 1967).

use shell1d::koiter::PathRate;

use super::ShellProblem;
use super::symmetry::bifurcation_mode;
use crate::continuation::Equilibrium;
use crate::continuation::scan::ModeLoss;
use crate::linalg::SkylineLdlt;
use crate::record::{Knockdown, Postbuckling};

/// Below this distance of the bifurcation from the fold, (lambda_f - lambda_b)/lambda_b,
/// b is not given: the one-mode expansion is about a simple critical point, and the fold
/// (where K_0 is singular) is a second one; its harmonic-0 share of b grows as 1/distance,
/// and the knockdowns an imperfection of a few per cent of h brings are of the order of
/// the distance itself.
pub const NEAR_FOLD: f64 = 0.01;

/// The imperfection amplitudes (xi_bar, over h) Koiter's law is evaluated at for b < 0.
pub const IMPERFECTIONS: [f64; 3] = [0.01, 0.05, 0.1];

/// Koiter's law for a symmetric bifurcation with b < 0 and an imperfection xi_bar in the
/// mode's own shape, from (1 - lambda/lambda_b) xi + b xi^3 = xi_bar (the imperfection
/// normalised by its first-order forcing): the maximum of lambda over xi gives
/// (1 - lambda_s/lambda_b)^(3/2) = (3 sqrt(3)/2) sqrt(-b) |xi_bar|. Returns lambda_s/lambda_b.
pub fn koiter_knockdown(b: f64, xi_bar: f64) -> f64 {
    1.0 - (1.5 * 3f64.sqrt() * (-b).sqrt() * xi_bar.abs()).powf(2.0 / 3.0)
}

/// The post-buckling analysis at the first bifurcation `loss` of `problem`'s path (`fold`:
/// the path parameter at its first fold, if any). Never fails: where b is not defined the
/// record says why in its note.
pub fn postbuckling(problem: &ShellProblem, loss: &ModeLoss, fold: Option<f64>) -> Postbuckling {
    let lambda_b = loss.value;
    let fold_distance = fold.map(|f| (f - lambda_b) / lambda_b);
    let mut out = Postbuckling {
        b: None,
        stable: None,
        mode_n: loss.n,
        value: lambda_b,
        fold_distance,
        parts: None,
        knockdown: Vec::new(),
        note: None,
    };
    match koiter_b(problem, loss) {
        Err(why) => out.note = Some(why),
        Ok(parts) => {
            let b = parts.iter().sum::<f64>();
            out.parts = Some(parts);
            if let Some(d) = fold_distance.filter(|&d| d < NEAR_FOLD) {
                out.note = Some(format!(
                    "the bifurcation lies {:.2} % below the fold: the one-mode expansion does \
                     not hold there (the fold's mode interacts), so b is not given",
                    100.0 * d
                ));
            } else {
                out.b = Some(b);
                out.stable = Some(b > 0.0);
                if b < 0.0 {
                    out.knockdown = IMPERFECTIONS
                        .iter()
                        .map(|&xi_bar| Knockdown {
                            xi_bar,
                            value: lambda_b * koiter_knockdown(b, xi_bar),
                        })
                        .collect();
                }
            }
        }
    }
    out
}

/// b's three shares (the quartic term, the second-order field in harmonic 0 and in
/// harmonic 2n), or why it cannot be formed.
pub fn koiter_b(problem: &ShellProblem, loss: &ModeLoss) -> Result<[f64; 3], String> {
    let m = &problem.model;
    if let Some(why) = m.expansion_refusal() {
        return Err(format!("b is not computed at {why}"));
    }
    if loss.value == 0.0 || problem.ramp {
        return Err("b is not defined for a bifurcation at the path's start".into());
    }
    let (n, u, lambda_b) = (loss.n, &loss.state, loss.value);
    let mut mode = bifurcation_mode(problem, loss)
        .ok_or("the bifurcation mode's inverse iteration did not converge")?;
    let amplitude = m.mode_normal_amplitude(u, &mode);
    let scale = m.params.h / amplitude;
    mode.iter_mut().flatten().for_each(|x| *x *= scale);

    // The path's rate: K du/dlambda = -R_lambda; the stimulus and loads are affine in
    // lambda, so their rates are differences.
    let dim = problem.dim();
    let mut tangent = vec![0.0; problem.tangent_pattern().len()];
    let mut du = vec![0.0; dim];
    problem.evaluate(u, lambda_b, None, Some(&mut tangent), Some(&mut du));
    let mut k = SkylineLdlt::from_pattern(dim, problem.tangent_pattern());
    k.load(&tangent);
    k.factor()
        .map_err(|e| format!("the axisymmetric tangent at the bifurcation: {e}"))?;
    du.iter_mut().for_each(|x| *x = -*x);
    k.solve_in_place(&mut du);
    let (kappa, loads) = problem.loads_at(lambda_b);
    let (kappa1, loads1) = problem.loads_at(lambda_b + 1.0);
    let rate = PathRate {
        du: &du,
        dkappa: kappa1 - kappa,
        dloads: shell1d::Loads {
            pressure: loads1.pressure - loads.pressure,
            edge_moment: loads1.edge_moment - loads.edge_moment,
            apex_force: loads1.apex_force - loads.apex_force,
            ..loads
        },
    };
    let exp = m.mode_expansion(u, kappa, &loads, n, &mode, &rate)?;
    if exp.stiffness_rate == 0.0 {
        return Err("phi^T K_n phi does not change along the path at the bifurcation".into());
    }

    // The second-order field: K_k v_k = -r_k / 2, and D3Pi[phi, phi, v2] = sum r_k . v_k.
    let hs = [m.harmonic(0), m.harmonic(2 * n)];
    let streams = m.harmonic_tangents_with(&hs, u, kappa, &loads);
    let factors = m.interface_factors(u);
    let mut shares = [0.0; 2];
    for (i, (h, vals)) in hs.iter().zip(&streams).enumerate() {
        let r = h.assemble_local(&exp.cubic[i], &factors);
        let mut f = SkylineLdlt::from_pattern(h.ndof, &h.pattern);
        f.load(vals);
        f.factor()
            .map_err(|e| format!("K_{} at the bifurcation: {e}", h.n))?;
        if f.negative_pivots() > 0 {
            return Err(format!(
                "harmonic {} is itself unstable at the bifurcation: the second-order field \
                 is not defined",
                h.n
            ));
        }
        let mut v = r.clone();
        f.solve_in_place(&mut v);
        // r . v2 with v2 = -K^-1 r / 2.
        shares[i] = -0.5 * r.iter().zip(&v).map(|(a, b)| a * b).sum::<f64>();
    }
    let denom = exp.stiffness_rate * lambda_b;
    Ok([
        -(exp.quartic / 6.0) / denom,
        -shares[0] / denom,
        -shares[1] / denom,
    ])
}
