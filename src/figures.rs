//! `snapcap report`: the source paper's figures (PNG and SVG) and the tables (CSV and
//! Markdown) from a results file of sweep records.

use std::collections::BTreeMap;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use serde_json::json;

use crate::case::ActiveConfig;
use crate::record::{CaseRecord, Model};

/// One data series of a figure.
#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    /// Draw a line through the points (else markers only).
    pub line: bool,
    /// Extra highlighted points (e.g. a minimum, a fold).
    pub marks: Vec<(f64, f64)>,
    /// Text written beside each mark (none, or one per mark).
    pub mark_labels: Vec<String>,
    /// Dashed line (an unstable branch).
    pub dashed: bool,
    /// Listed in the legend.
    pub legend: bool,
    /// Colour index (series of one model share it).
    pub color: Option<usize>,
    /// Vertical error bars: a half-width per point (empty: none).
    pub y_errors: Vec<f64>,
}

impl Series {
    /// A plain line through `points`, in the legend.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            name: name.into(),
            points,
            line: true,
            marks: vec![],
            mark_labels: vec![],
            dashed: false,
            legend: true,
            color: None,
            y_errors: vec![],
        }
    }
}

/// The series colours: Okabe and Ito's colour-blind-safe set without its yellow (too
/// pale on white), then black.
const COLORS: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

fn color(i: usize) -> RGBColor {
    COLORS[i % COLORS.len()]
}

/// Font sizes (px) of a figure's caption, axis descriptions, tick labels, legend and mark
/// labels: readable at the default size (900 x 630, panels 560 x 440).
const CAPTION: u32 = 24;
const AXIS_DESC: u32 = 19;
const TICKS: u32 = 17;
const LEGEND: u32 = 17;
const MARK_TEXT: u32 = 16;

/// The legend's corner: the one whose box (60 % by 32 % of the plot, about a legend's
/// size, in data coordinates) covers the fewest data points, a marked point (a fold, a
/// minimum) counting as many, so that the legend hides as little as it can.
fn legend_corner(
    points: &[(f64, f64)],
    marks: &[(f64, f64)],
    x: (f64, f64),
    y: (f64, f64),
) -> SeriesLabelPosition {
    let (wx, wy) = (0.6 * (x.1 - x.0), 0.32 * (y.1 - y.0));
    let corners = [
        (SeriesLabelPosition::UpperLeft, x.0, x.0 + wx, y.1 - wy, y.1),
        (
            SeriesLabelPosition::UpperRight,
            x.1 - wx,
            x.1,
            y.1 - wy,
            y.1,
        ),
        (
            SeriesLabelPosition::LowerRight,
            x.1 - wx,
            x.1,
            y.0,
            y.0 + wy,
        ),
        (SeriesLabelPosition::LowerLeft, x.0, x.0 + wx, y.0, y.0 + wy),
    ];
    let inside = |(_, a, b, c, d): &(SeriesLabelPosition, f64, f64, f64, f64), p: &&(f64, f64)| {
        p.0 >= *a && p.0 <= *b && p.1 >= *c && p.1 <= *d
    };
    corners
        .into_iter()
        .min_by_key(|c| {
            points.iter().filter(|p| inside(c, p)).count()
                + 1000 * marks.iter().filter(|p| inside(c, p)).count()
        })
        .map_or(SeriesLabelPosition::UpperRight, |c| c.0)
}

/// A figure: title, axis labels with units, series.
pub struct Figure {
    pub file: &'static str,
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Radius (px) of the markers at the data points of lines (0: none).
    pub markers: i32,
}

impl Figure {
    pub fn new(
        file: &'static str,
        title: impl Into<String>,
        x: &str,
        y: &str,
        series: Vec<Series>,
    ) -> Self {
        Figure {
            file,
            title: title.into(),
            x_label: x.into(),
            y_label: y.into(),
            series,
            markers: 3,
        }
    }
}

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            include_bytes!("../assets/DejaVuSans.ttf"),
        );
    });
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, fig: &Figure) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("{e:?}");
    root.fill(&WHITE).map_err(err)?;
    let bars = fig.series.iter().flat_map(|s| {
        s.points
            .iter()
            .zip(&s.y_errors)
            .flat_map(|(p, e)| [(p.0, p.1 - e), (p.0, p.1 + e)])
    });
    let all: Vec<(f64, f64)> = fig
        .series
        .iter()
        .flat_map(|s| s.points.iter().chain(&s.marks).copied())
        .chain(bars)
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = all
        .iter()
        .fold((f64::MAX, f64::MIN, f64::MAX, f64::MIN), |a, p| {
            (a.0.min(p.0), a.1.max(p.0), a.2.min(p.1), a.3.max(p.1))
        });
    let pad = |a: &mut f64, b: &mut f64| {
        let w = (*b - *a).abs().max(1e-9 * a.abs().max(1.0));
        *a -= 0.05 * w;
        *b += 0.05 * w;
    };
    pad(&mut x0, &mut x1);
    pad(&mut y0, &mut y1);
    let mut chart = ChartBuilder::on(&root)
        .caption(&fig.title, ("sans-serif", CAPTION))
        .margin(15)
        .x_label_area_size(55)
        .y_label_area_size(85)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(&fig.x_label)
        .y_desc(&fig.y_label)
        .axis_desc_style(("sans-serif", AXIS_DESC))
        .label_style(("sans-serif", TICKS))
        .light_line_style(BLACK.mix(0.06))
        .bold_line_style(BLACK.mix(0.2))
        .draw()
        .map_err(err)?;
    for (i, s) in fig.series.iter().enumerate() {
        let color = color(s.color.unwrap_or(i)).to_rgba();
        if !s.y_errors.is_empty() {
            chart
                .draw_series(s.points.iter().zip(&s.y_errors).map(|(&(x, y), &e)| {
                    ErrorBar::new_vertical(x, y - e, y, y + e, color.stroke_width(2), 10)
                }))
                .map_err(err)?;
        }
        if s.line && s.points.len() > 1 && s.dashed {
            let drawn = chart
                .draw_series(DashedLineSeries::new(
                    s.points.iter().copied(),
                    6,
                    4,
                    color.stroke_width(2),
                ))
                .map_err(err)?;
            if s.legend {
                drawn.label(&s.name).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            }
        } else if s.line && s.points.len() > 1 {
            let drawn = chart
                .draw_series(LineSeries::new(
                    s.points.iter().copied(),
                    color.stroke_width(2),
                ))
                .map_err(err)?;
            if s.legend {
                drawn.label(&s.name).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            }
            if fig.markers > 0 {
                chart
                    .draw_series(
                        s.points
                            .iter()
                            .map(|&p| Circle::new(p, fig.markers, color.filled())),
                    )
                    .map_err(err)?;
            }
        } else {
            chart
                .draw_series(s.points.iter().map(|&p| Circle::new(p, 4, color.filled())))
                .map_err(err)?
                .label(&s.name)
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
        }
        chart
            .draw_series(
                s.marks
                    .iter()
                    .map(|&p| Cross::new(p, 9, BLACK.stroke_width(3))),
            )
            .map_err(err)?;
        chart
            .draw_series(s.marks.iter().zip(&s.mark_labels).map(|(&p, t)| {
                // Beside the cross, not under it (pixel offsets from the mark).
                EmptyElement::at(p)
                    + Text::new(
                        t.trim().to_string(),
                        (12, -22),
                        ("sans-serif", MARK_TEXT).into_font().color(&BLACK),
                    )
            }))
            .map_err(err)?;
    }
    chart
        .configure_series_labels()
        .position(legend_corner(
            &all,
            &fig.series
                .iter()
                .flat_map(|s| s.marks.clone())
                .collect::<Vec<_>>(),
            (x0, x1),
            (y0, y1),
        ))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", LEGEND))
        .draw()
        .map_err(err)?;
    root.present().map_err(err)
}

/// Writes panels (one figure each, `file` unused) under a common title as DIR/file.png and
/// DIR/file.svg, in a grid of at most three columns.
pub fn write_panels(dir: &Path, file: &str, title: &str, panels: &[Figure]) -> Result<(), String> {
    register_font();
    let cols = panels.len().clamp(1, 3);
    let rows = panels.len().div_ceil(cols);
    let size = (560 * cols as u32, 440 * rows as u32 + 50);
    fn grid<DB: DrawingBackend>(
        root: DrawingArea<DB, Shift>,
        title: &str,
        rows: usize,
        cols: usize,
        panels: &[Figure],
    ) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("{e:?}");
        root.fill(&WHITE).map_err(err)?;
        let body = root.titled(title, ("sans-serif", CAPTION)).map_err(err)?;
        for (area, fig) in body.split_evenly((rows, cols)).into_iter().zip(panels) {
            draw(area, fig)?;
        }
        root.present().map_err(err)
    }
    let png = dir.join(format!("{file}.png"));
    let svg = dir.join(format!("{file}.svg"));
    grid(
        BitMapBackend::new(&png, size).into_drawing_area(),
        title,
        rows,
        cols,
        panels,
    )?;
    grid(
        SVGBackend::new(&svg, size).into_drawing_area(),
        title,
        rows,
        cols,
        panels,
    )
}

/// Writes `fig` as DIR/file.png and DIR/file.svg.
pub fn write_figure(dir: &Path, fig: &Figure) -> Result<(), String> {
    register_font();
    let png = dir.join(format!("{}.png", fig.file));
    let svg = dir.join(format!("{}.svg", fig.file));
    draw(
        BitMapBackend::new(&png, (900, 640)).into_drawing_area(),
        fig,
    )?;
    draw(SVGBackend::new(&svg, (900, 640)).into_drawing_area(), fig)?;
    Ok(())
}

/// (theta_a/theta, theta_a/sqrt(h/R), kappa_c/kappa_c^full, dbeta_out at the fold).
type CurvePoint = (f64, f64, f64, f64);

/// (R, h, theta, theta_a, config) of a record's cap.
fn geometry(r: &CaseRecord) -> (f64, f64, f64, f64, ActiveConfig) {
    let c = &r.case.cap;
    (
        c.radius,
        c.h,
        c.theta,
        r.case.theta_a_eff(),
        r.case.active.config,
    )
}

/// The depth label of a cap, rounded for grouping.
fn depth_key(radius: f64, h: f64, theta: f64) -> String {
    format!("{:.1}", theta / (h / radius).sqrt())
}

/// All figures and tables; returns the figures written, those skipped (with why), and a
/// summary of the findings read off the data.
pub fn report(
    records: &[CaseRecord],
    dir: &Path,
) -> Result<(Vec<String>, Vec<String>, serde_json::Value), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut written = Vec::new();
    let mut skipped = Vec::new();
    // (a) and (b), (c), (d) from the shell records.
    let mut by_cfg_depth: BTreeMap<(String, String), Vec<CurvePoint>> = BTreeMap::new();
    for r in records {
        let (radius, h, theta, ta, config) = geometry(r);
        let Some(s) = r.result(Model::Shell) else {
            continue;
        };
        let Some(ratio) = s.kappa_c_over_full else {
            continue;
        };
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
                .push((round(ta / theta), round(ta / sq), ratio, db));
        }
    }
    for v in by_cfg_depth.values_mut() {
        v.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
        v.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12);
    }
    let mut summary = json!({ "depths": {} });
    let series_of = |cfg: &str, x: usize, y: usize, mark_min: bool| -> Vec<Series> {
        by_cfg_depth
            .iter()
            .filter(|((c, _), v)| c == cfg && v.len() > 1)
            .map(|((c, d), v)| {
                let pts: Vec<(f64, f64)> = v
                    .iter()
                    .map(|p| ([p.0, p.1, p.2, p.3][x], [p.0, p.1, p.2, p.3][y]))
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
    let figs = [
        Figure {
            file: "a_ratio_vs_fraction",
            title: "(a) kappa_c / kappa_c^full against theta_a / theta".into(),
            x_label: "theta_a / theta".into(),
            y_label: "kappa_c / kappa_c^full".into(),
            series: [
                series_of("edge", 0, 2, false),
                series_of("bulk", 0, 2, false),
            ]
            .concat(),
            markers: 3,
        },
        Figure {
            file: "b_edge_ratio_vs_theta_a_over_sqrt",
            title:
                "(b) active edge: kappa_c / kappa_c^full against theta_a / sqrt(h/R) (x: theta_a*)"
                    .into(),
            x_label: "theta_a / sqrt(h/R)".into(),
            y_label: "kappa_c / kappa_c^full".into(),
            series: series_of("edge", 1, 2, true),
            markers: 3,
        },
        Figure {
            file: "c_bulk_ratio_vs_theta_over_theta_a",
            title: "(c) active bulk: kappa_c / kappa_c^full against theta / theta_a".into(),
            x_label: "theta / theta_a".into(),
            y_label: "kappa_c^bulk / kappa_c^full".into(),
            series: {
                let mut s: Vec<Series> = series_of("bulk", 0, 2, false)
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
            let (f, sq, m, _) = v
                .iter()
                .copied()
                .fold((0.0, 0.0, f64::INFINITY, 0.0), |a, p| {
                    if p.2 < a.2 { p } else { a }
                });
            let below: Vec<f64> = v.iter().filter(|p| p.2 <= 1.0).map(|p| p.0).collect();
            summary["depths"][d]["edge"] = json!({
                "min_ratio": m, "fraction_at_min": f, "theta_a_star_over_sqrt_h_R": sq,
                "smallest_fraction_below_full": below.iter().cloned().fold(f64::INFINITY, f64::min),
            });
        }
        if cfg == "bulk" && v.len() > 1 {
            summary["depths"][d]["bulk"] = json!(
                v.iter()
                    .filter(|p| p.0 < 1.0)
                    .map(|p| json!({"fraction": p.0, "ratio": p.2}))
                    .collect::<Vec<_>>()
            );
        }
    }
    for fig in &figs {
        if fig.series.iter().all(|s| s.points.is_empty()) {
            skipped.push(format!(
                "{}: no shell records with kappa_c/kappa_c^full for it",
                fig.file
            ));
            continue;
        }
        write_figure(dir, fig)?;
        written.push(fig.file.to_string());
    }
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
    summary["dbeta_eq_over_theta"] = serde_json::Value::Object(eq_summary);
    let fig_g = Figure {
        file: "g_dbeta_eq_at_fold",
        title: "(g) dbeta_eq / theta at the fold (the paper: dbeta_eq ~ theta at snap)".into(),
        x_label: "theta_a / sqrt(h/R)".into(),
        y_label: "dbeta_eq / theta at the fold".into(),
        series: sorted_lines(eq),
        markers: 3,
    };
    write_or_skip(
        dir,
        &fig_g,
        "no partially active records with a fold",
        &mut written,
        &mut skipped,
    )?;
    // (e) the thin-shell map.
    // (h/R, ratio, its uncertainty) per stimulus and depth.
    // A bilayer gives two reductions: the layered shell (the record's shell) and the
    // one-modulus shell (its shell_bilayer_equivalent).
    let mut map: BTreeMap<String, Vec<(f64, f64, f64)>> = BTreeMap::new();
    for r in records {
        let (radius, h, theta, _, config) = geometry(r);
        if config != ActiveConfig::Full {
            continue;
        }
        let depth = depth_key(radius, h, theta);
        let kind = r.case.stimulus.kind;
        let label = match (kind, r.case.stimulus.outer_fraction) {
            (crate::case::StimulusKind::Bilayer, Some(f)) if f != 0.5 => {
                format!("bilayer (outer fraction {f})")
            }
            (crate::case::StimulusKind::Layers, _) => format!(
                "laminate ({} layers)",
                r.case.stimulus.layers.as_ref().map_or(0, |l| l.len())
            ),
            _ => "bilayer".to_string(),
        };
        let mut add = |name: String, ratio: Option<f64>, uncertainty: Option<f64>| {
            if let Some(ratio) = ratio {
                map.entry(name)
                    .or_default()
                    .push((h / radius, ratio, uncertainty.unwrap_or(0.0)));
            }
        };
        match kind {
            crate::case::StimulusKind::Gradient => add(
                format!("gradient, depth {depth}"),
                r.ratio_solid_shell(),
                r.ratio.and_then(|q| q.ratio_uncertainty),
            ),
            crate::case::StimulusKind::Bilayer | crate::case::StimulusKind::Layers => {
                add(
                    format!("{label} / layered shell, depth {depth}"),
                    r.ratio_solid_shell(),
                    r.ratio.and_then(|q| q.ratio_uncertainty),
                );
                add(
                    format!("{label} / one-modulus shell, depth {depth}"),
                    r.ratio_bilayer_shell.and_then(|q| q.value),
                    r.ratio_bilayer_shell.and_then(|q| q.uncertainty),
                );
            }
        }
    }
    let mut thin_rows = Vec::new();
    let mut limits = serde_json::Map::new();
    let mut series: Vec<Series> = map
        .into_iter()
        .map(|(name, mut pts)| {
            pts.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
            if let Some((limit, order)) = thin_limit(&pts) {
                let (du, dp) = thin_limit_uncertainty(&pts).unwrap_or((f64::NAN, f64::NAN));
                limits.insert(
                    name.clone(),
                    json!({
                        "limit": limit, "limit_uncertainty": finite(du),
                        "order": order, "order_uncertainty": finite(dp),
                    }),
                );
            }
            for p in &pts {
                thin_rows.push(vec![
                    name.clone(),
                    format!("{:.4}", p.0),
                    format!("{:.5}", p.1),
                    format!("{:.1e}", p.2),
                ]);
            }
            Series {
                y_errors: pts.iter().map(|p| p.2).collect(),
                ..Series::line(name, pts.iter().map(|p| (p.0, p.1)).collect())
            }
        })
        .collect();
    let h_max = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .fold(0.0, f64::max);
    if h_max > 0.0 {
        // The thin-shell limit the ratio should approach as h/R -> 0.
        series.push(Series {
            dashed: true,
            color: Some(COLORS.len() - 1),
            ..Series::line("thin-shell limit: 1", vec![(0.0, 1.0), (h_max, 1.0)])
        });
    }
    summary["thin_shell_map"] = json!(thin_rows);
    summary["thin_limit"] = serde_json::Value::Object(limits);
    let fig_e = Figure {
        file: "e_thin_shell_map",
        title: "(e) thin-shell map: solid / shell at the fold, fully active".into(),
        x_label: "h / R".into(),
        y_label: "kappa_c(solid) / kappa_c(shell)".into(),
        series,
        markers: 3,
    };
    write_or_skip(
        dir,
        &fig_e,
        "no fully active records with both models",
        &mut written,
        &mut skipped,
    )?;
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
    summary["bifurcation_map"] = json!(brows);
    let fig_h = Figure {
        file: "h_bifurcation_map",
        title: "(h) symmetry breaking: solid / shell at the first loss of axisymmetry".into(),
        x_label: "h / R".into(),
        y_label: "kappa_b(solid) / kappa_b(shell)".into(),
        series: sorted_lines(bmap),
        markers: 3,
    };
    write_or_skip(
        dir,
        &fig_h,
        "no records with both models' bifurcations (solid.modes)",
        &mut written,
        &mut skipped,
    )?;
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
    if panels.is_empty() {
        skipped.push("f_paths: no record kept its path (sweep keep_path = true)".into());
    } else {
        write_panels(
            dir,
            "f_paths",
            "(f) equilibrium paths: solid lines stable, dashed unstable; x: the first fold and the first bifurcation",
            &panels,
        )?;
        written.push("f_paths".into());
    }
    write_tables(records, dir)?;
    std::fs::write(
        dir.join("summary.json"),
        serde_json::to_string_pretty(&summary).unwrap(),
    )
    .map_err(|e| e.to_string())?;
    Ok((written, skipped, summary))
}

/// One line series per map entry, its points sorted by x.
fn sorted_lines(map: BTreeMap<String, Vec<(f64, f64)>>) -> Vec<Series> {
    map.into_iter()
        .map(|(name, mut pts)| {
            pts.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
            Series::line(name, pts)
        })
        .collect()
}

/// Writes `fig` (listed in `written`) or, with no series, records why not in `skipped`.
fn write_or_skip(
    dir: &Path,
    fig: &Figure,
    why: &str,
    written: &mut Vec<String>,
    skipped: &mut Vec<String>,
) -> Result<(), String> {
    if fig.series.is_empty() {
        skipped.push(format!("{}: {why}", fig.file));
    } else {
        write_figure(dir, fig)?;
        written.push(fig.file.to_string());
    }
    Ok(())
}

/// The thin-limit behaviour of a ratio r(x), x = h/R, from its three thinnest points
/// (sorted by x): the order p of r - r0 ~ c x^p, from (r1 - r2)/(r2 - r3) =
/// (x1^p - x2^p)/(x2^p - x3^p) by bisection on p in [0.1, 6], and the limit r0 by
/// Richardson extrapolation of the two thinnest with that order. None with fewer than
/// three points or no order in the range (a ratio that does not settle).
pub fn thin_limit(points: &[(f64, f64, f64)]) -> Option<(f64, f64)> {
    if points.len() < 3 {
        return None;
    }
    let [(x1, r1, _), (x2, r2, _), (x3, r3, _)] = [points[2], points[1], points[0]];
    if r2 == r3 {
        return Some((r3, f64::INFINITY));
    }
    let target = (r1 - r2) / (r2 - r3);
    let f = |p: f64| (x1.powf(p) - x2.powf(p)) / (x2.powf(p) - x3.powf(p)) - target;
    let (mut lo, mut hi) = (0.1, 6.0);
    if f(lo) * f(hi) > 0.0 {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(lo) * f(mid) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let p = 0.5 * (lo + hi);
    let limit = r3 - (r2 - r3) * x3.powf(p) / (x2.powf(p) - x3.powf(p));
    Some((limit, p))
}

/// A finite number as JSON, NaN or infinity as null.
fn finite(x: f64) -> serde_json::Value {
    if x.is_finite() {
        json!(x)
    } else {
        serde_json::Value::Null
    }
}

/// How far the thin limit and its order move within the three thinnest points'
/// uncertainties: the largest change of (limit, order) over the 8 corners r_i +/- u_i
/// (None where a corner has no order in the range: the points do not fix the limit).
pub fn thin_limit_uncertainty(points: &[(f64, f64, f64)]) -> Option<(f64, f64)> {
    let (limit, order) = thin_limit(points)?;
    if points.len() < 3 {
        return None;
    }
    let (mut dl, mut dp) = (0.0f64, 0.0f64);
    for corner in 0..8 {
        let mut pts = points[..3].to_vec();
        for (i, p) in pts.iter_mut().enumerate() {
            let sign = if corner >> i & 1 == 1 { 1.0 } else { -1.0 };
            p.1 += sign * p.2;
        }
        let (l, o) = thin_limit(&pts)?;
        dl = dl.max((l - limit).abs());
        dp = dp.max((o - order).abs());
    }
    Some((dl, dp))
}

/// The per-case table as CSV and Markdown.
fn write_tables(records: &[CaseRecord], dir: &Path) -> Result<(), String> {
    let header = [
        "case_id",
        "values",
        "R",
        "h",
        "theta",
        "config",
        "theta_a",
        "stimulus",
        "kappa_c_shell",
        "kappa_c_solid",
        "ratio_solid_shell",
        "ratio_uncertainty",
        "kappa_c_over_full_shell",
        "prefactor_shell",
        "depth",
        "dbeta_out_shell",
        "dbeta_out_solid",
        "dbeta_eq_shell",
        "dbeta_eq_solid",
        "eps_c_shell",
        "eps_c_solid",
        "stimulus_quantity",
        "stimulus_c_shell",
        "stimulus_c_solid",
        "error",
    ];
    // The physical stimulus at the fold, "(extrapolated)" when outside the table.
    let stimulus_c = |x: Option<&crate::record::CapResult>| {
        x.and_then(|x| x.stimulus_c.as_ref())
            .map(|v| {
                format!(
                    "{:.6}{}",
                    v.value,
                    if v.extrapolated {
                        " (extrapolated)"
                    } else {
                        ""
                    }
                )
            })
            .unwrap_or_default()
    };
    let mut rows = Vec::new();
    for r in records {
        let (radius, h, theta, ta, config) = geometry(r);
        let f = |v: Option<f64>| v.map(|x| format!("{x:.8}")).unwrap_or_default();
        let err: Vec<String> = [Model::Shell, Model::Solid]
            .iter()
            .filter_map(|&m| {
                r.outcome(m)
                    .and_then(|o| o.error())
                    .map(|e| format!("{}: {e}", m.name()))
            })
            .collect();
        let sh = r.result(Model::Shell);
        let so = r.result(Model::Solid);
        rows.push(vec![
            r.case_id.clone(),
            r.values.clone().unwrap_or_default(),
            radius.to_string(),
            h.to_string(),
            theta.to_string(),
            config.to_string(),
            format!("{ta:.6}"),
            r.case.stimulus.kind.to_string(),
            f(sh.and_then(|x| x.kappa_c)),
            f(so.and_then(|x| x.kappa_c)),
            f(r.ratio_solid_shell()),
            f(r.ratio.and_then(|x| x.ratio_uncertainty)),
            f(sh.and_then(|x| x.kappa_c_over_full)),
            f(sh.and_then(|x| x.prefactor)),
            f(sh.map(|x| x.depth)),
            f(sh.and_then(|x| x.dbeta_out)),
            f(so.and_then(|x| x.dbeta_out)),
            f(sh.and_then(|x| x.dbeta_eq)),
            f(so.and_then(|x| x.dbeta_eq)),
            f(sh.and_then(|x| x.eps_c())),
            f(so.and_then(|x| x.eps_c())),
            r.case
                .stimulus
                .calibration
                .as_ref()
                .map(|c| format!("{} ({})", c.quantity, c.unit))
                .unwrap_or_default(),
            stimulus_c(sh),
            stimulus_c(so),
            err.join("; "),
        ]);
    }
    let mut w = csv::Writer::from_path(dir.join("cases.csv")).map_err(|e| e.to_string())?;
    w.write_record(header).map_err(|e| e.to_string())?;
    for row in &rows {
        w.write_record(row).map_err(|e| e.to_string())?;
    }
    w.flush().map_err(|e| e.to_string())?;
    let mut md = format!(
        "| {} |\n|{}\n",
        header.join(" | "),
        "---|".repeat(header.len())
    );
    for row in &rows {
        md.push_str(&format!("| {} |\n", row.join(" | ")));
    }
    std::fs::write(dir.join("cases.md"), md).map_err(|e| e.to_string())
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

#[cfg(test)]
mod tests {
    /// The limit and order of r = 1.02 + 3 x^1.5 are recovered from three points.
    #[test]
    fn thin_limit_recovers_limit_and_order() {
        let pts: Vec<(f64, f64, f64)> = [0.005, 0.015, 0.04]
            .iter()
            .map(|&x: &f64| (x, 1.02 + 3.0 * x.powf(1.5), 0.0))
            .collect();
        let (limit, order) = super::thin_limit(&pts).unwrap();
        assert!((limit - 1.02).abs() < 1e-10 && (order - 1.5).abs() < 1e-10);
        // Exact points: no uncertainty.
        let (du, dp) = super::thin_limit_uncertainty(&pts).unwrap();
        assert!(du < 1e-10 && dp < 1e-9, "{du} {dp}");
    }

    /// The thin limit's uncertainty covers the limits of points moved within their
    /// uncertainties, and grows with them.
    #[test]
    fn thin_limit_uncertainty_covers_perturbed_points() {
        let exact = |u: f64| -> Vec<(f64, f64, f64)> {
            [0.005, 0.015, 0.04]
                .iter()
                .map(|&x: &f64| (x, 1.02 + 3.0 * x.powf(1.5), u))
                .collect()
        };
        let (du, _) = super::thin_limit_uncertainty(&exact(1e-4)).unwrap();
        let (du2, _) = super::thin_limit_uncertainty(&exact(2e-4)).unwrap();
        assert!(du > 1e-4 && du2 > 1.5 * du, "{du} {du2}");
        for corner in [[0.5, -0.5, 0.3], [-0.9, 0.9, -0.9], [0.2, 0.7, -0.4]] {
            let mut pts = exact(1e-4);
            for (p, c) in pts.iter_mut().zip(corner) {
                p.1 += c * 1e-4;
            }
            let (l, _) = super::thin_limit(&pts).unwrap();
            assert!((l - 1.02).abs() <= du, "{l} {du}");
        }
    }
}
