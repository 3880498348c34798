//! Figure (g): the source paper's energy argument, dbeta_eq / theta at the fold against
//! theta_a / sqrt(h/R) for partially active caps, per model, configuration and depth; the
//! summary says how constant it is (the paper postulates dbeta_eq ~ theta at snap).

use std::collections::BTreeMap;

use serde_json::json;

use super::draw::Figure;
use super::{depth_key, finite, geometry, sorted_lines};
use crate::case::ActiveConfig;
use crate::record::{CaseRecord, Model};

/// Figure (g) and the summary's `dbeta_eq_over_theta`.
pub(super) fn dbeta_eq_figure(records: &[CaseRecord]) -> (Figure, serde_json::Value) {
    // (g) the source paper's energy argument: dbeta_eq / theta at the fold against
    // theta_a / sqrt(h/R), partially active caps, per model, configuration and depth; the
    // summary says how constant it is (the paper postulates dbeta_eq ~ theta at snap).
    let mut eq: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
    let mut eq_stats: BTreeMap<String, Vec<(String, f64)>> = BTreeMap::new();
    for r in records {
        let (radius, h, theta, ta, config) = geometry(r);
        if config == ActiveConfig::Full {
            continue;
        }
        for m in [Model::Shell, Model::Solid] {
            let Some(d) = r.result(m).and_then(|x| x.dbeta_eq) else {
                continue;
            };
            let depth = depth_key(radius, h, theta);
            eq.entry(format!("{}, {config}, depth {depth}", m.name()))
                .or_default()
                .push((ta / (h / radius).sqrt(), d / theta));
            eq_stats
                .entry(format!("{}, {config}", m.name()))
                .or_default()
                .push((depth, d / theta));
        }
    }
    let mut eq_summary = serde_json::Map::new();
    for (name, v) in &eq_stats {
        let y: Vec<f64> = v.iter().map(|p| p.1).collect();
        let n = y.len() as f64;
        let mean = y.iter().sum::<f64>() / n;
        let sd = (y.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
        let (lo, hi) = y
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        let mut per_depth: BTreeMap<&str, (f64, usize)> = BTreeMap::new();
        for (d, x) in v {
            let e = per_depth.entry(d.as_str()).or_default();
            e.0 += x;
            e.1 += 1;
        }
        eq_summary.insert(
            name.clone(),
            json!({
                "cases": y.len(),
                "mean": mean,
                "relative_spread": finite(sd / mean.abs()),
                "min": lo,
                "max": hi,
                "mean_per_depth": per_depth
                    .iter()
                    .map(|(d, (s, k))| (d.to_string(), json!(s / *k as f64)))
                    .collect::<serde_json::Map<_, _>>(),
            }),
        );
    }
    let fig_g = Figure {
        file: "g_dbeta_eq_at_fold",
        title: "(g) dbeta_eq / theta at the fold (the paper: dbeta_eq ~ theta at snap)".into(),
        x_label: "theta_a / sqrt(h/R)".into(),
        y_label: "dbeta_eq / theta at the fold".into(),
        series: sorted_lines(eq),
        markers: 3,
    };
    (fig_g, serde_json::Value::Object(eq_summary))
}
