//! The study's figures as PNG: metric trends over generations (thesis figures 5.1, 5.3)
//! and flattened solution archives (figures 5.2, 5.4).

use super::results::{BatchResults, ExperimentResults, Metric};
use crate::analysis::measure::robustness::baselines::Yardstick;
use crate::analysis::stats;
use crate::evo::axis_names::AxisNames;
use crate::evo::{Archive, Variant};
use anyhow::{Result, anyhow};
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;
use std::path::Path;
use std::sync::OnceLock;

const FONT: &str = "sans-serif";

/// Plotters draws text with a font it is given: DejaVu Sans, shipped in assets/.
fn fonts() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        let bytes: &'static [u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
        plotters::style::register_font(FONT, FontStyle::Normal, bytes).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(anyhow!("the bundled font could not be loaded"))
    }
}

fn draw_err<E: std::fmt::Debug>(path: &Path) -> impl Fn(E) -> anyhow::Error + '_ {
    move |e| anyhow!("cannot draw {}: {e:?}", path.display())
}

/// The thesis' colours: easy green, medium blue, difficult red.
fn difficulty_colour(d: &str) -> RGBColor {
    match d {
        "easy" => RGBColor(46, 160, 67),
        "medium" => RGBColor(31, 119, 180),
        "difficult" => RGBColor(214, 39, 40),
        _ => RGBColor(120, 120, 120),
    }
}

/// (generation, mean, first quartile, third quartile) over the runs that reached it.
type TrendPoint = (f64, f64, f64, f64);

/// A difficulty's curve in a panel.
type Curve = (String, Vec<TrendPoint>);

/// Mean, first and third quartile over the runs that reached each generation.
fn trend(e: &ExperimentResults, metric: Metric) -> Vec<TrendPoint> {
    let longest = e.runs.iter().map(|r| r.metrics.len()).max().unwrap_or(0);
    (0..longest)
        .filter_map(|g| {
            let values: Vec<f64> = e
                .runs
                .iter()
                .filter_map(|r| r.metrics.get(g))
                .filter_map(|m| metric.of(m))
                .collect();
            let generation = e.runs.iter().find_map(|r| r.metrics.get(g))?.generation as f64;
            Some((
                generation,
                stats::mean(&values)?,
                stats::quantile(&values, 0.25)?,
                stats::quantile(&values, 0.75)?,
            ))
        })
        .collect()
}

/// One panel per algorithm, one line per difficulty with its interquartile band; each
/// yardstick (a baseline's fitness on a difficulty) a dashed level line in the
/// difficulty's colour, named above it.
pub fn trend_figure(
    path: &Path,
    results: &BatchResults,
    metric: Metric,
    algorithms: &[Variant],
    yardsticks: &[Yardstick],
) -> Result<()> {
    fonts()?;
    let err = draw_err(path);
    let cols = algorithms.len().min(3);
    let rows = algorithms.len().div_ceil(cols);
    let root =
        BitMapBackend::new(path, (460 * cols as u32, 340 * rows as u32 + 50)).into_drawing_area();
    root.fill(&WHITE).map_err(&err)?;
    let (title, body) = root.split_vertically(50);
    title
        .draw_text(
            &format!(
                "{}: mean over runs, band = interquartile range",
                metric.title()
            ),
            &(FONT, 22).into_font().color(&BLACK),
            (20, 14),
        )
        .map_err(&err)?;
    let difficulties = results.difficulties();
    let curves: Vec<Vec<Curve>> = algorithms
        .iter()
        .map(|&a| {
            difficulties
                .iter()
                .filter_map(|d| results.get(a, d).map(|e| (d.clone(), trend(e, metric))))
                .filter(|(_, t)| !t.is_empty())
                .collect()
        })
        .collect();
    let all = curves.iter().flatten().flat_map(|(_, t)| t.iter());
    let (mut x_max, mut y_max) = (1.0f64, 0.0f64);
    for &(g, m, _, q3) in all {
        x_max = x_max.max(g);
        y_max = y_max.max(m).max(q3);
    }
    if metric == Metric::MaxFitness {
        y_max = 1.0;
    }
    let y_max = if y_max > 0.0 { y_max * 1.05 } else { 1.0 };
    for ((area, &algorithm), curves) in body
        .split_evenly((rows, cols))
        .iter()
        .zip(algorithms)
        .zip(&curves)
    {
        let mut chart = ChartBuilder::on(area)
            .caption(algorithm.to_string(), (FONT, 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(58)
            .build_cartesian_2d(1f64..x_max.max(2.0), 0f64..y_max)
            .map_err(&err)?;
        chart
            .configure_mesh()
            .x_desc("generation")
            // Generations are whole: a tick between two is left unlabelled.
            .x_label_formatter(&|x| {
                if x.fract() == 0.0 {
                    format!("{x:.0}")
                } else {
                    String::new()
                }
            })
            .y_desc(metric.axis())
            .label_style((FONT, 12))
            .axis_desc_style((FONT, 13))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(&err)?;
        if curves.is_empty() {
            chart
                .draw_series(std::iter::once(Text::new(
                    "no runs",
                    (x_max / 2.0, y_max / 2.0),
                    (FONT, 16),
                )))
                .map_err(&err)?;
            continue;
        }
        let names = crate::analysis::measure::robustness::baselines::names(yardsticks);
        for y in yardsticks {
            if !curves.iter().any(|(d, _)| *d == y.difficulty) {
                continue;
            }
            // Each baseline's names a quarter of the way further along, above its line.
            let k = names.iter().position(|n| *n == y.baseline).unwrap_or(0) as f64;
            let colour = difficulty_colour(&y.difficulty);
            let x_end = x_max.max(2.0);
            chart
                .draw_series(DashedLineSeries::new(
                    [(1.0, y.fitness), (x_end, y.fitness)],
                    6,
                    4,
                    colour.stroke_width(1),
                ))
                .map_err(&err)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    y.baseline.clone(),
                    (
                        1.0 + (0.02 + 0.25 * k) * (x_end - 1.0),
                        y.fitness + 0.045 * y_max,
                    ),
                    (FONT, 11).into_font().color(&colour),
                )))
                .map_err(&err)?;
        }
        for (d, t) in curves {
            let colour = difficulty_colour(d);
            let band: Vec<(f64, f64)> = t
                .iter()
                .map(|p| (p.0, p.3))
                .chain(t.iter().rev().map(|p| (p.0, p.2)))
                .collect();
            chart
                .draw_series(std::iter::once(Polygon::new(
                    band,
                    colour.mix(0.18).filled(),
                )))
                .map_err(&err)?;
            chart
                .draw_series(LineSeries::new(
                    t.iter().map(|p| (p.0, p.1)),
                    colour.stroke_width(2),
                ))
                .map_err(&err)?
                .label(d.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .label_font((FONT, 12))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .position(SeriesLabelPosition::LowerRight)
            .draw()
            .map_err(&err)?;
    }
    root.present().map_err(&err)?;
    Ok(())
}

/// A flattened plane: its name, its (x, y) axes (0 = D, 1 = S, 2 = P; under QED the
/// environment axes first) and, for each x then y bin, the best fitness along the hidden
/// axis (None where no cell is filled).
pub type Plane = (String, [usize; 2], Vec<Vec<Option<f64>>>);

/// The three flattened planes of an archive.
pub fn flatten(archive: &Archive, names: &AxisNames) -> [Plane; 3] {
    names.planes().map(|(name, axes)| {
        let grid = archive
            .plane(axes[0], axes[1])
            .into_iter()
            .map(|col| col.into_iter().map(|e| e.map(|e| e.fitness)).collect())
            .collect();
        (name, axes, grid)
    })
}

/// An experiment's merged archive as three heatmaps on one colour scale [0, 1], with a
/// legend; `names` names its axes.
pub fn archive_figure(
    path: &Path,
    title: &str,
    archive: &Archive,
    names: &AxisNames,
) -> Result<()> {
    fonts()?;
    let err = draw_err(path);
    let root = BitMapBackend::new(path, (1240, 440)).into_drawing_area();
    root.fill(&WHITE).map_err(&err)?;
    let (head, body) = root.split_vertically(44);
    head.draw_text(title, &(FONT, 20).into_font().color(&BLACK), (20, 12))
        .map_err(&err)?;
    let (maps, legend) = body.split_horizontally(1110);
    for (area, (name, axes, grid)) in maps
        .split_evenly((1, 3))
        .iter()
        .zip(flatten(archive, names))
    {
        let (bx, by) = (
            archive.axis_bins(axes[0]) as f64,
            archive.axis_bins(axes[1]) as f64,
        );
        let ticks = |axis: usize| archive.descriptor_of_axis(axis).map_or(0, |_| 4);
        let mut chart = ChartBuilder::on(area)
            .caption(&name, (FONT, 16))
            .margin(14)
            .x_label_area_size(40)
            .y_label_area_size(44)
            .build_cartesian_2d(0f64..1f64, 0f64..1f64)
            .map_err(&err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(names.long(axes[0]))
            .y_desc(names.long(axes[1]))
            // An environment axis has no scale: its description lists its levels in order.
            .x_labels(ticks(axes[0]))
            .y_labels(ticks(axes[1]))
            .label_style((FONT, 11))
            .axis_desc_style((FONT, 12))
            .draw()
            .map_err(&err)?;
        let cells = grid.iter().enumerate().flat_map(|(x, col)| {
            col.iter().enumerate().map(move |(y, f)| {
                let colour = match f {
                    Some(f) => ViridisRGB::get_color(f.clamp(0.0, 1.0)).filled(),
                    None => RGBColor(235, 235, 235).filled(),
                };
                let (x, y) = (x as f64 / bx, y as f64 / by);
                Rectangle::new([(x, y), (x + 1.0 / bx, y + 1.0 / by)], colour)
            })
        });
        chart.draw_series(cells).map_err(&err)?;
    }
    // The colour scale: fitness 0 (bottom) to 1 (top); grey is an empty cell.
    let mut scale = ChartBuilder::on(&legend)
        .margin_top(30)
        .margin_bottom(54)
        .margin_right(56)
        .y_label_area_size(0)
        .right_y_label_area_size(40)
        .build_cartesian_2d(0f64..1f64, 0f64..1f64)
        .map_err(&err)?
        .set_secondary_coord(0f64..1f64, 0f64..1f64);
    scale
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .disable_y_axis()
        .draw()
        .map_err(&err)?;
    scale
        .configure_secondary_axes()
        .y_desc("fitness")
        .y_labels(6)
        .label_style((FONT, 11))
        .axis_desc_style((FONT, 12))
        .draw()
        .map_err(&err)?;
    let steps = 100;
    scale
        .draw_series((0..steps).map(|k| {
            let (lo, hi) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
            Rectangle::new(
                [(0.0, lo), (1.0, hi)],
                ViridisRGB::get_color((lo + hi) / 2.0).filled(),
            )
        }))
        .map_err(&err)?;
    root.present().map_err(&err)?;
    Ok(())
}

/// One panel of box plots: its title, its y axis, and one (label, values) box per group.
pub struct BoxPanel {
    pub title: String,
    pub axis: String,
    pub boxes: Vec<(String, Vec<f64>)>,
    /// Boxes come in pairs (a quantity, then its counterpart): the second of each pair is
    /// drawn in another colour and labelled only with its own label's last character.
    pub paired: bool,
}

/// Panels of box plots side by side: each box from the first to the third quartile with
/// the median across, whiskers from the least to the greatest value, every value a dot.
pub fn box_figure(path: &Path, title: &str, panels: &[BoxPanel]) -> Result<()> {
    fonts()?;
    let err = draw_err(path);
    // Many boxes get a wider panel each, and the panels one above the other.
    let most = panels.iter().map(|p| p.boxes.len()).max().unwrap_or(1);
    let (rows, cols) = if most > 10 {
        (panels.len().max(1), 1)
    } else {
        (1, panels.len().max(1))
    };
    let width = 520.max(46 * most as u32);
    let root =
        BitMapBackend::new(path, (width * cols as u32, 46 + 354 * rows as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(&err)?;
    let (top, body) = root.split_vertically(46);
    top.draw_text(title, &(FONT, 20).into_font().color(&BLACK), (20, 12))
        .map_err(&err)?;
    for (area, panel) in body.split_evenly((rows, cols)).iter().zip(panels) {
        let all = panel.boxes.iter().flat_map(|(_, v)| v.iter().copied());
        let (lo, hi) = all.fold((0f64, 0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
        let pad = ((hi - lo) * 0.08).max(0.02);
        let (y0, y1) = (lo - pad, hi + pad);
        let n = panel.boxes.len().max(1);
        let names: Vec<String> = panel
            .boxes
            .iter()
            .enumerate()
            .map(|(k, (l, _))| match (panel.paired, k % 2) {
                (true, 1) => l.chars().last().map(String::from).unwrap_or_default(),
                _ => l.clone(),
            })
            .collect();
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, (FONT, 16))
            .margin(12)
            .x_label_area_size(30)
            .y_label_area_size(58)
            .build_cartesian_2d(-0.5f64..n as f64 - 0.5, y0..y1)
            .map_err(&err)?;
        chart
            .configure_mesh()
            .x_labels(n)
            .x_label_formatter(&|x| {
                let k = x.round();
                if (x - k).abs() < 1e-6 && k >= 0.0 {
                    names.get(k as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .y_desc(panel.axis.as_str())
            .label_style((FONT, 12))
            .axis_desc_style((FONT, 13))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(&err)?;
        for (k, (_, values)) in panel.boxes.iter().enumerate() {
            let x = k as f64;
            let colour = if panel.paired && k % 2 == 1 {
                RGBColor(255, 127, 14)
            } else {
                RGBColor(31, 119, 180)
            };
            let (Some(q1), Some(med), Some(q3)) = (
                stats::quantile(values, 0.25),
                stats::median(values),
                stats::quantile(values, 0.75),
            ) else {
                chart
                    .draw_series(std::iter::once(Text::new(
                        "no runs",
                        (x - 0.3, (y0 + y1) / 2.0),
                        (FONT, 12),
                    )))
                    .map_err(&err)?;
                continue;
            };
            let (min, max) = values
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                    (a.min(v), b.max(v))
                });
            chart
                .draw_series([
                    PathElement::new(vec![(x, min), (x, q1)], BLACK.stroke_width(1)),
                    PathElement::new(vec![(x, q3), (x, max)], BLACK.stroke_width(1)),
                    PathElement::new(
                        vec![(x - 0.12, min), (x + 0.12, min)],
                        BLACK.stroke_width(1),
                    ),
                    PathElement::new(
                        vec![(x - 0.12, max), (x + 0.12, max)],
                        BLACK.stroke_width(1),
                    ),
                ])
                .map_err(&err)?;
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x - 0.28, q1), (x + 0.28, q3)],
                    colour.mix(0.35).filled(),
                )))
                .map_err(&err)?;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(x - 0.28, med), (x + 0.28, med)],
                    BLACK.stroke_width(2),
                )))
                .map_err(&err)?;
            chart
                .draw_series(
                    values
                        .iter()
                        .map(|&v| Circle::new((x + 0.18, v), 2, BLACK.mix(0.6).filled())),
                )
                .map_err(&err)?;
        }
    }
    root.present().map_err(&err)?;
    Ok(())
}
