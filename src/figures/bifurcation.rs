//! Figure (h): the symmetry check's thin-shell map, kappa_b(solid) / kappa_b(shell)
//! against h/R per depth for records whose solid was checked and where both models lose
//! axisymmetry with the same n; the summary lists every such record with both n.

use std::collections::BTreeMap;

use serde_json::json;

use super::draw::Figure;
use super::{depth_key, geometry, sorted_lines};
use crate::record::{CaseRecord, Model};

/// Figure (h) and the summary's `bifurcation_map`.
pub(super) fn bifurcation_figure(records: &[CaseRecord]) -> (Figure, serde_json::Value) {
    // (h) the symmetry check's thin-shell map: kappa_b(solid) / kappa_b(shell) against h/R
    // per depth, for records whose solid was checked (solid.modes) and where both models
    // lose axisymmetry with the same n; summary.json lists every such record with both n.
    let mut bmap: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
    let mut brows = Vec::new();
    for r in records {
        let (radius, h, theta, _, config) = geometry(r);
        let (Some(sh), Some(so)) = (r.result(Model::Shell), r.result(Model::Solid)) else {
            continue;
        };
        let Some(x) = so.solid().filter(|x| x.modes_checked >= 2) else {
            continue;
        };
        let bs = sh.shell().and_then(|x| x.bifurcation.as_ref());
        let bo = x.bifurcation.as_ref();
        let depth = depth_key(radius, h, theta);
        brows.push(json!({
            "depth": depth, "config": config.to_string(), "h_over_R": h / radius,
            "n_shell": bs.map(|b| b.n), "n_solid": bo.map(|b| b.n),
            "ratio": match (bs, bo) {
                (Some(a), Some(b)) if a.n == b.n => Some(b.value / a.value),
                _ => None,
            },
        }));
        if let (Some(a), Some(b)) = (bs, bo)
            && a.n == b.n
        {
            bmap.entry(format!("{config}, depth {depth}"))
                .or_default()
                .push((h / radius, b.value / a.value));
        }
    }
    let fig_h = Figure {
        file: "h_bifurcation_map",
        title: "(h) symmetry breaking: solid / shell at the first loss of axisymmetry".into(),
        x_label: "h / R".into(),
        y_label: "kappa_b(solid) / kappa_b(shell)".into(),
        series: sorted_lines(bmap),
        markers: 3,
    };
    (fig_h, json!(brows))
}
