//! CSV files of a shell run: the path and the deformed meridian. The rows are computed by
//! the model ([`crate::models::shell::path_table`], [`crate::models::shell::profile_table`]); this module
//! only formats them.

use std::path::Path;

use crate::record::{ProfileRow, ShellPathRow as PathRow, SolidPathRow};

/// Writes the path: `s,kappa,kappa_R,dbeta_out,dbeta_in,apex_deflection,membrane_energy,
/// bending_energy,stable,negative_pivots,fold` and `lambda_n2..lambda_nN` when the rows
/// carry the harmonics' lowest eigenvalues (angles in rad, lengths in mm, energies in
/// N mm; `stable` = no negative pivot; `kappa` is the path parameter).
pub fn write_path(rows: &[PathRow], path: &Path) -> anyhow::Result<()> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_path(path)?;
    let modes = rows.first().map_or(0, |r| r.lowest_eigenvalues.len());
    let mut header: Vec<String> = [
        "s",
        "kappa",
        "kappa_R",
        "dbeta_out",
        "dbeta_in",
        "apex_deflection",
        "membrane_energy",
        "bending_energy",
        "stable",
        "negative_pivots",
        "fold",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend((0..modes).map(|k| format!("lambda_n{}", k + 2)));
    w.write_record(&header)?;
    for q in rows {
        let o = &q.observables;
        let mut row = vec![
            q.s.to_string(),
            q.lambda.to_string(),
            q.lambda_r.to_string(),
            o.dbeta_out.to_string(),
            o.dbeta_in.map(|v| v.to_string()).unwrap_or_default(),
            o.apex_deflection.to_string(),
            q.membrane_energy.to_string(),
            q.bending_energy.to_string(),
            (q.negative_pivots == 0).to_string(),
            q.negative_pivots.to_string(),
            q.fold.to_string(),
        ];
        row.extend(q.lowest_eigenvalues.iter().map(|v| v.to_string()));
        w.write_record(&row)?;
    }
    w.flush()?;
    Ok(())
}

/// Writes the deformed meridian: `state,kappa,S,psi,r,z,phi,lambda` (mm, rad, stretch).
pub fn write_profile(rows: &[ProfileRow], path: &Path) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_path(path)?;
    w.write_record(["state", "kappa", "S", "psi", "r", "z", "phi", "lambda"])?;
    for p in rows {
        w.write_record([
            p.state.to_string(),
            p.lambda.to_string(),
            p.s.to_string(),
            p.psi.to_string(),
            p.r.to_string(),
            p.z.to_string(),
            p.phi.to_string(),
            p.stretch.to_string(),
        ])?;
    }
    w.flush()?;
    Ok(())
}

/// Writes a solid path: `s,lambda,kappa,dbeta_out,dbeta_in,apex_deflection,energy,
/// negative_pivots,fold` and `lambda_n2..lambda_nN` with the symmetry check (each
/// harmonic's signed eigenvalue of K_n nearest zero, negative where lost; empty past the
/// first fold). `lambda` is the path parameter, `kappa` the stimulus (1/mm) where the
/// parameter is one; angles in rad, lengths in mm, the energy in N mm.
pub fn write_solid_path(rows: &[SolidPathRow], path: &Path) -> anyhow::Result<()> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_path(path)?;
    let modes = rows
        .iter()
        .map(|r| r.lowest_eigenvalues.len())
        .max()
        .unwrap_or(0);
    let mut header: Vec<String> = [
        "s",
        "lambda",
        "kappa",
        "dbeta_out",
        "dbeta_in",
        "apex_deflection",
        "energy",
        "negative_pivots",
        "fold",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend((0..modes).map(|k| format!("lambda_n{}", k + 2)));
    w.write_record(&header)?;
    let number = |v: f64| {
        if v.is_nan() {
            String::new()
        } else {
            v.to_string()
        }
    };
    for q in rows {
        let o = &q.observables;
        let mut row = vec![
            q.s.to_string(),
            q.lambda.to_string(),
            number(q.kappa),
            o.dbeta_out.to_string(),
            o.dbeta_in.map(|v| v.to_string()).unwrap_or_default(),
            o.apex_deflection.to_string(),
            q.energy.to_string(),
            q.negative_pivots.to_string(),
            q.fold.to_string(),
        ];
        row.extend((0..modes).map(|k| {
            q.lowest_eigenvalues
                .get(k)
                .map_or(String::new(), |&v| number(v))
        }));
        w.write_record(&row)?;
    }
    w.flush()?;
    Ok(())
}
