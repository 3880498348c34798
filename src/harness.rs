//! The harness: one case solved by the models it asks for, recorded as one JSON object
//! (DESIGN.md's contract), with discretisation-error estimates and the solid/shell ratios.

use serde::Serialize;
use serde_json::{Value, json};

use crate::case::Case;
use crate::report::ShellResult;

/// Which model runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Model {
    Shell,
    Solid,
}

impl Model {
    pub fn parse(s: &str) -> Option<Model> {
        match s {
            "shell" => Some(Model::Shell),
            "solid" => Some(Model::Solid),
            _ => None,
        }
    }
}

/// Options of a run.
#[derive(Clone, Copy, Debug)]
pub struct RunOptions {
    /// Estimate each kappa_c's discretisation error from refinement pairs (costs 2-3 runs).
    pub error_estimates: bool,
    /// Keep a decimated path (kappa, dbeta_out) in the record, for figure (f).
    pub keep_path: bool,
}

/// The bending-equivalent modulus of a bilayer (MPa): E_eq = (12/h^3) Int E (zeta - zeta_n)^2
/// dzeta with zeta_n = Int E zeta / Int E, for layers outer (zeta > zeta_s, E_o) and inner.
pub fn bilayer_equivalent_modulus(h: f64, outer_fraction: f64, e_outer: f64, e_inner: f64) -> f64 {
    let zs = 0.5 * h - outer_fraction * h;
    let (a, b) = (-0.5 * h, 0.5 * h);
    let m0 = e_inner * (zs - a) + e_outer * (b - zs);
    let m1 = 0.5 * (e_inner * (zs * zs - a * a) + e_outer * (b * b - zs * zs));
    let zn = m1 / m0;
    let cube = |x: f64| (x - zn).powi(3) / 3.0;
    12.0 / h.powi(3) * (e_inner * (cube(zs) - cube(a)) + e_outer * (cube(b) - cube(zs)))
}

/// Decimates a path to at most `n` points.
fn decimate(kappa: &[f64], dbeta: &[f64], n: usize) -> Value {
    let step = kappa.len().div_ceil(n).max(1);
    let idx: Vec<usize> = (0..kappa.len())
        .step_by(step)
        .chain(std::iter::once(kappa.len() - 1))
        .collect();
    json!({ "kappa": idx.iter().map(|&i| kappa[i]).collect::<Vec<_>>(), "dbeta_out": idx.iter().map(|&i| dbeta[i]).collect::<Vec<_>>() })
}

/// The shell result of a case (for a bilayer case, with the bending-equivalent active
/// modulus, as MODEL.md section 4 says the shell must stand in for a bilayer).
pub fn run_shell_case(case: &Case, opt: RunOptions) -> Result<Value, String> {
    let mut params = case.shell_params();
    let mut note = None;
    if case.stimulus.kind == "bilayer" {
        let sp = case.solid_params();
        if let solid2d::cap::Stimulus::Bilayer {
            outer_fraction,
            e_outer,
            e_inner,
        } = sp.stimulus
        {
            let e_eq = bilayer_equivalent_modulus(params.h, outer_fraction, e_outer, e_inner);
            params.e_active = e_eq;
            note = Some(format!(
                "active modulus E_eq = {e_eq:.6} MPa: the bilayer's bending stiffness about its neutral axis"
            ));
        }
    }
    let mut settings = crate::shell::default_settings(&params);
    if params.parameter == shell1d::LoadParameter::Kappa {
        settings.lambda_max = case.path.kappa_max_r / params.radius;
        settings.lambda_min = -settings.lambda_max;
    }
    let run = crate::shell::run_shell(params.clone(), &settings, &mut |_| {})
        .map_err(|e| e.to_string())?;
    if let Some(why) = run.failed() {
        return Err(format!("shell solve failed: {why}"));
    }
    let full = if params.config == shell1d::Config::Full {
        run.snap.as_ref().map(|s| s.kappa_c)
    } else {
        crate::shell::kappa_c(crate::shell::fully_active(&params))
            .ok()
            .flatten()
    };
    let mut r = ShellResult::new(&run, full);
    if !opt.error_estimates {
        r.kappa_c_error = None;
    }
    r.bifurcation = crate::stability::first_bifurcation(
        &run.problem,
        &run.path,
        crate::stability::DEFAULT_MODES,
        &settings,
    );
    r.modes_checked = crate::stability::DEFAULT_MODES;
    let mut v = serde_json::to_value(&r).map_err(|e| e.to_string())?;
    if let Some(n) = note {
        v["shell_modulus"] = json!(n);
    }
    if opt.keep_path {
        let obs = run.observables();
        let k: Vec<f64> = run.path.points.iter().map(|p| p.lambda).collect();
        let d: Vec<f64> = obs.iter().map(|o| o.dbeta_out).collect();
        v["path"] = decimate(&k, &d, 200);
    }
    Ok(v)
}

/// The solid result of a case with the given stimulus kind ("gradient" or "bilayer").
pub fn run_solid_case(case: &Case, kind: &str, opt: RunOptions) -> Result<Value, String> {
    let mut c = case.clone();
    c.stimulus.kind = kind.into();
    let params = c.solid_params();
    let cap = crate::solid::build_cap(&c, &params)?;
    let settings = crate::solid::default_settings(&params);
    let run = crate::solid::run_solid_cap(cap, &settings, &mut |_| {});
    if run.failed() {
        return Err(format!("solid solve failed: {}", run.outcome()));
    }
    let full = if params.config == solid2d::cap::ActiveRegion::Full {
        run.snap.as_ref().map(|s| s.kappa_c)
    } else {
        let fp = solid2d::cap::SolidCapParams {
            config: solid2d::cap::ActiveRegion::Full,
            theta_a: params.theta,
            ..params.clone()
        };
        crate::solid::kappa_c(fp).ok().flatten()
    };
    let err = if opt.error_estimates {
        run.snap
            .as_ref()
            .and_then(|s| crate::solid::kappa_c_error(&params, s.kappa_c))
    } else {
        None
    };
    let mut v = serde_json::to_value(run.result(full, err)).map_err(|e| e.to_string())?;
    if opt.keep_path {
        let kp = params.kappa_per_parameter();
        let k: Vec<f64> = run.path.points.iter().map(|p| p.lambda * kp).collect();
        let d: Vec<f64> = run
            .path
            .points
            .iter()
            .map(|p| run.problem.cap.observe(&p.u).dbeta_out)
            .collect();
        v["path"] = decimate(&k, &d, 200);
    }
    Ok(v)
}

/// Ratio a/b of two kappa_c with the uncertainty from their error estimates.
fn ratio(a: &Value, b: &Value) -> (Value, Value) {
    let (Some(ka), Some(kb)) = (a["kappa_c"].as_f64(), b["kappa_c"].as_f64()) else {
        return (Value::Null, Value::Null);
    };
    let r = ka / kb;
    let unc = match (a["kappa_c_error"].as_f64(), b["kappa_c_error"].as_f64()) {
        (Some(ea), Some(eb)) => json!(r * ((ea / ka).powi(2) + (eb / kb).powi(2)).sqrt()),
        _ => Value::Null,
    };
    (json!(r), unc)
}

/// The record of one case: the case, its id, one object per model (or {"error": ...}),
/// and the solid/shell ratios where both ran.
pub fn evaluate_case(case: &Case, models: &[Model], opt: RunOptions) -> Value {
    let wrap = |r: Result<Value, String>| r.unwrap_or_else(|e| json!({ "error": e }));
    let mut rec = json!({ "case_id": case_id(case, models), "case": case, "models": models });
    if models.contains(&Model::Shell) {
        rec["shell"] = wrap(run_shell_case(case, opt));
    }
    if models.contains(&Model::Solid) {
        let kind = case.stimulus.kind.as_str();
        rec["solid"] = wrap(run_solid_case(case, kind, opt));
    }
    if models.contains(&Model::Shell) && models.contains(&Model::Solid) {
        let (r, u) = ratio(&rec["solid"], &rec["shell"]);
        rec["ratio_solid_shell"] = r;
        rec["ratio_uncertainty"] = u;
    }
    rec
}

/// `snapcap compare`: the shell and the solid (gradient), and for a bilayer case also the
/// solid bilayer against the bending-equivalent shell.
pub fn compare(case: &Case, opt: RunOptions) -> Value {
    let mut gradient = case.clone();
    gradient.stimulus.kind = "gradient".into();
    let wrap = |r: Result<Value, String>| r.unwrap_or_else(|e| json!({ "error": e }));
    let shell = wrap(run_shell_case(&gradient, opt));
    let solid = wrap(run_solid_case(case, "gradient", opt));
    let (r, u) = ratio(&solid, &shell);
    let mut out = json!({
        "case_id": case_id(case, &[Model::Shell, Model::Solid]),
        "case": case,
        "shell": shell,
        "solid": solid,
        "ratio_solid_shell": r,
        "ratio_uncertainty": u,
    });
    if case.stimulus.kind == "bilayer" {
        let shell_eq = wrap(run_shell_case(case, opt));
        let bil = wrap(run_solid_case(case, "bilayer", opt));
        let (r, u) = ratio(&bil, &shell_eq);
        out["shell_bilayer_equivalent"] = shell_eq;
        out["solid_bilayer"] = bil;
        out["ratio_bilayer_shell"] = r;
        out["ratio_bilayer_uncertainty"] = u;
    }
    out
}

/// A stable content hash of a case and its models (FNV-1a, 64 bits, of the canonical JSON).
pub fn case_id(case: &Case, models: &[Model]) -> String {
    let text =
        serde_json::to_string(&json!({ "case": case, "models": models })).expect("serialisable");
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_layers_have_the_homogeneous_modulus() {
        assert!((bilayer_equivalent_modulus(1.0, 0.5, 2.0, 2.0) - 2.0).abs() < 1e-14);
        // Unequal: between the two moduli, and symmetric in swapping the layers.
        let e = bilayer_equivalent_modulus(1.0, 0.5, 0.23, 0.96);
        assert!(e > 0.23 && e < 0.96);
        assert!((e - bilayer_equivalent_modulus(1.0, 0.5, 0.96, 0.23)).abs() < 1e-14);
    }
}
