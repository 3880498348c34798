//! Figure (f): the paths of records that kept them, one panel per cap, both models,
//! unstable branches dashed, the first fold and the first bifurcation marked.

use super::draw::{Figure, Series};
use super::geometry;
use crate::record::{CaseRecord, Model};

/// The panels of figure (f), one per record with a kept path.
pub(super) fn path_panels(records: &[CaseRecord]) -> Vec<Figure> {
    // (f) paths of records that kept them: one panel per cap, both models, unstable
    // branches dashed, the first fold and the first bifurcation marked with their values.
    let mut panels = Vec::new();
    for r in records {
        let (radius, h, theta, ta, config) = geometry(r);
        let mut series = Vec::new();
        for (ci, m) in [Model::Shell, Model::Solid].into_iter().enumerate() {
            let Some(res) = r.result(m) else {
                continue;
            };
            let Some(p) = &res.path else {
                continue;
            };
            series.extend(path_series(m.name(), ci, res, p, radius));
        }
        if series.is_empty() {
            continue;
        }
        let mut fig = Figure::new(
            "f_paths",
            format!(
                "R {radius}, h {h}, theta {theta}, {config} {:.2}",
                ta / theta
            ),
            "dbeta_out (rad)",
            "kappa R",
            series,
        );
        fig.markers = 1;
        panels.push(fig);
    }
    panels
}

/// A kept path as series: its stable and unstable stretches (dashed), one legend entry,
/// the first fold marked with kappa_c R and the first bifurcation with its n.
fn path_series(
    model: &str,
    color: usize,
    res: &crate::record::CapResult,
    p: &crate::record::PathSummary,
    radius: f64,
) -> Vec<Series> {
    let pts: Vec<(f64, f64)> = p
        .dbeta_out
        .iter()
        .zip(&p.kappa)
        .map(|(d, k)| (*d, k * radius))
        .collect();
    let stable = |i: usize| p.stable.get(i).copied().unwrap_or(true);
    let mut out: Vec<Series> = Vec::new();
    let mut start = 0;
    for i in 1..=pts.len() {
        if i == pts.len() || stable(i) != stable(start) {
            // Stretches share their end points so the line is unbroken.
            let end = i.min(pts.len() - 1);
            let mut s = Series::line(model, pts[start..=end].to_vec());
            s.dashed = !stable(start);
            s.legend = out.is_empty();
            s.color = Some(color);
            out.push(s);
            start = i;
        }
    }
    if let (Some(d), Some(k), Some(first)) = (res.dbeta_out, res.kappa_c, out.first_mut()) {
        first.marks.push((d, k * radius));
        first.mark_labels.push(String::new());
        first.name = format!("{model}: kappa_c R = {:.4}", k * radius);
    }
    let bifurcation = res.shell().and_then(|s| s.bifurcation.as_ref());
    if let (Some(b), Some(first)) = (bifurcation, out.first_mut()) {
        // Where the path first reaches the bifurcation's kappa.
        let kb = b.value * radius;
        if let Some(w) = pts
            .windows(2)
            .find(|w| (w[0].1 - kb) * (w[1].1 - kb) <= 0.0)
        {
            let t = if w[1].1 != w[0].1 {
                (kb - w[0].1) / (w[1].1 - w[0].1)
            } else {
                0.0
            };
            let x = w[0].0 + t * (w[1].0 - w[0].0);
            first.marks.push((x, kb));
            first.mark_labels.push(format!(" n = {} ({kb:.3})", b.n));
        }
    }
    out
}
