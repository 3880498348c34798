//! Figures (a) to (d): the global snap-through's kappa_global / kappa_global^full of the
//! shell records against the active region's size, per configuration and depth (a first
//! fold that is only a local inversion drawn apart, at its own kappa_c / kappa_c^full), and
//! the edge rotation at the fold; the summary's per-depth minimum of the active edge and
//! the bulk's ratios (docs/MODEL.md §2: which fold is the snap).

use std::collections::BTreeMap;

use serde_json::json;

use super::draw::{Figure, Series};
use super::{depth_key, geometry};
use crate::case::ActiveConfig;
use crate::record::{CaseRecord, Model};

/// (theta_a/theta, theta_a/sqrt(h/R), kappa_global/kappa_global^full (NaN without a global
/// snap), dbeta_out at the fold, kappa_c/kappa_c^full where the first fold is a local
/// inversion (else NaN)).
type CurvePoint = (f64, f64, f64, f64, f64);

/// Figures (a) to (d) and the summary's `depths` from the shell records.
pub(super) fn ratio_figures(records: &[CaseRecord]) -> (Vec<Figure>, serde_json::Value) {
    // (a) and (b), (c), (d) from the shell records.
    let mut by_cfg_depth: BTreeMap<(String, String), Vec<CurvePoint>> = BTreeMap::new();
    for r in records {
        let (radius, h, theta, ta, config) = geometry(r);
        let Some(s) = r.result(Model::Shell) else {
            continue;
        };
        // A record whose path stopped at its first fold cannot tell the global snap.
        if s.fold_kinds.is_empty()
            || s.fold_kinds.first() == Some(&crate::record::FoldKind::Unresolved)
        {
            continue;
        }
        let ratio = s.global_over_full.unwrap_or(f64::NAN);
        let local = match (s.fold_kinds.first(), s.kappa_c_over_full) {
            (Some(crate::record::FoldKind::Local), Some(r)) => r,
            _ => f64::NAN,
        };
        if ratio.is_nan() && local.is_nan() {
            continue;
        }
        let sq = (h / radius).sqrt();
        let db = s.dbeta_out.unwrap_or(f64::NAN);
        let cfgs: Vec<String> = if config == ActiveConfig::Full {
            vec!["edge".into(), "bulk".into()]
        } else {
            vec![config.to_string()]
        };
        // Rounded so that fractions read back as the values the sweep set.
        let round = |x: f64| (x * 1e9).round() / 1e9;
        for c in cfgs {
            by_cfg_depth
                .entry((c, depth_key(radius, h, theta)))
                .or_default()
                .push((round(ta / theta), round(ta / sq), ratio, db, local));
        }
    }
    for v in by_cfg_depth.values_mut() {
        v.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
        v.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12);
    }
    let mut summary = json!({});
    let series_of = |cfg: &str, x: usize, y: usize, mark_min: bool| -> Vec<Series> {
        by_cfg_depth
            .iter()
            .filter(|((c, _), v)| c == cfg && v.len() > 1)
            .map(|((c, d), v)| {
                let pts: Vec<(f64, f64)> = v
                    .iter()
                    .map(|p| ([p.0, p.1, p.2, p.3, p.4][x], [p.0, p.1, p.2, p.3, p.4][y]))
                    .filter(|p| p.1.is_finite())
                    .collect();
                let marks = if mark_min {
                    pts.iter()
                        .copied()
                        .fold(None, |m: Option<(f64, f64)>, p| {
                            if m.is_none_or(|m| p.1 < m.1) {
                                Some(p)
                            } else {
                                m
                            }
                        })
                        .into_iter()
                        .collect()
                } else {
                    Vec::new()
                };
                Series {
                    marks,
                    ..Series::line(format!("{c}, depth {d}"), pts)
                }
            })
            .collect()
    };
    // First folds that are only local inversions: markers, apart from the snap curves.
    let local_of = |cfg: &str, x: usize| -> Vec<Series> {
        series_of(cfg, x, 4, false)
            .into_iter()
            .filter(|s| !s.points.is_empty())
            .map(|s| Series {
                name: format!("{}: first fold a local inversion (kappa_c)", s.name),
                line: false,
                ..s
            })
            .collect()
    };
    let figs = vec![
        Figure {
            file: "a_ratio_vs_fraction",
            title: "(a) global snap: kappa_global / kappa_global^full against theta_a / theta"
                .into(),
            x_label: "theta_a / theta".into(),
            y_label: "kappa_global / kappa_global^full".into(),
            series: [
                series_of("edge", 0, 2, false),
                series_of("bulk", 0, 2, false),
                local_of("edge", 0),
                local_of("bulk", 0),
            ]
            .concat(),
            markers: 3,
        },
        Figure {
            file: "b_edge_ratio_vs_theta_a_over_sqrt",
            title:
                "(b) active edge: kappa_global / kappa_global^full against theta_a / sqrt(h/R) (x: theta_a*)"
                    .into(),
            x_label: "theta_a / sqrt(h/R)".into(),
            y_label: "kappa_global / kappa_global^full".into(),
            series: [series_of("edge", 1, 2, true), local_of("edge", 1)].concat(),
            markers: 3,
        },
        Figure {
            file: "c_bulk_ratio_vs_theta_over_theta_a",
            title: "(c) active bulk: kappa_global / kappa_global^full against theta / theta_a"
                .into(),
            x_label: "theta / theta_a".into(),
            y_label: "kappa_global^bulk / kappa_global^full".into(),
            series: {
                let mut s: Vec<Series> = [series_of("bulk", 0, 2, false), local_of("bulk", 0)]
                    .concat()
                    .into_iter()
                    .map(|mut s| {
                        s.points = s.points.into_iter().map(|(f, r)| (1.0 / f, r)).collect();
                        s.points.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
                        s
                    })
                    .collect();
                let xmax = s
                    .iter()
                    .flat_map(|s| s.points.iter().map(|p| p.0))
                    .fold(1.0, f64::max);
                if !s.is_empty() {
                    s.push(Series::line(
                        "theta / theta_a",
                        vec![(1.0, 1.0), (xmax, xmax)],
                    ));
                }
                s
            },
            markers: 3,
        },
        Figure {
            file: "d_dbeta_out_at_fold",
            title: "(d) active edge: edge rotation at the fold".into(),
            x_label: "theta_a / sqrt(h/R)".into(),
            y_label: "dbeta_out at the fold (rad)".into(),
            series: series_of("edge", 1, 3, false),
            markers: 3,
        },
    ];
    for ((cfg, d), v) in &by_cfg_depth {
        if cfg == "edge" && v.len() > 2 {
            let (f, sq, m, _, _) = v.iter().copied().filter(|p| p.2.is_finite()).fold(
                (0.0, 0.0, f64::INFINITY, 0.0, 0.0),
                |a, p| {
                    if p.2 < a.2 { p } else { a }
                },
            );
            let below: Vec<f64> = v.iter().filter(|p| p.2 <= 1.0).map(|p| p.0).collect();
            summary[d]["edge"] = json!({
                "min_ratio": m, "fraction_at_min": f, "theta_a_star_over_sqrt_h_R": sq,
                "smallest_fraction_below_full": below.iter().cloned().fold(f64::INFINITY, f64::min),
            });
        }
        if cfg == "bulk" && v.len() > 1 {
            summary[d]["bulk"] = json!(
                v.iter()
                    .filter(|p| p.0 < 1.0)
                    .map(|p| json!({
                        "fraction": p.0,
                        "global_ratio": p.2.is_finite().then_some(p.2),
                        "first_fold_local": p.4.is_finite(),
                    }))
                    .collect::<Vec<_>>()
            );
        }
    }
    (figs, summary)
}
