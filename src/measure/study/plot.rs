//! Error against wall time, log-log, one plot per case and error measure (plotters into an RGB
//! buffer, written as PNG by `export::png`). Every run is a labelled point; the Pareto front
//! (no faster run is more accurate) is joined by a line; unstable runs are red crosses along the
//! top edge.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::error::Result;

use super::{pareto_front, Point};
use crate::plot::{write_canvas, DrawResult};

const WIDTH: u32 = 960;
const HEIGHT: u32 = 640;

/// A log axis's range around positive `values`, widened by `pad` on each side ((1e-3, 1) when
/// there are none).
fn log_range(values: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if lo.is_finite() && hi > 0.0 {
        (lo / pad, hi * pad)
    } else {
        (1e-3, 1.0)
    }
}

/// A log axis's tick label: the value at the log10 coordinate, to three significant digits.
fn round_label(at: f64) -> String {
    let value: f64 = format!("{:.2e}", 10f64.powf(at))
        .parse()
        .unwrap_or(f64::NAN);
    format!("{value}")
}

/// A study chart: both axes in log10 coordinates (plotters' own log axis, spanning less than a
/// decade, carries no labels at all), evenly spaced ticks labelled with their values.
type LogChart<'a, 'b> = ChartContext<
    'a,
    BitMapBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Draws the chart's mesh: `x_desc` along x, the error's name up y.
fn draw_log_mesh(chart: &mut LogChart<'_, '_>, x_desc: &str, error_name: &str) -> DrawResult {
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(format!("{error_name} (dimensionless, log scale)"))
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&|v| round_label(*v))
        .y_label_formatter(&|v| round_label(*v))
        .label_style(("sans-serif", 14))
        .draw()?;
    Ok(())
}

/// Draws error `index` of `case`'s runs against their wall time and writes it to `path`.
pub fn write_plot(
    path: &Path,
    title: &str,
    points: &[Point],
    case: &str,
    index: usize,
) -> Result<PathBuf> {
    let runs: Vec<&Point> = points.iter().filter(|p| p.case == case).collect();
    let value = |p: &Point| p.errors.get(index).map(|(_, e)| *e).unwrap_or(f64::NAN);
    let stable: Vec<&Point> = runs
        .iter()
        .copied()
        .filter(|p| p.unstable.is_none() && value(p).is_finite() && value(p) > 0.0)
        .collect();
    let error_name = runs
        .first()
        .and_then(|p| p.errors.get(index))
        .map(|(n, _)| *n)
        .unwrap_or("error");
    let (t_lo, t_hi) = log_range(runs.iter().map(|p| p.wall_seconds.max(1e-3)), 2.0);
    let (e_lo, e_hi) = log_range(stable.iter().map(|p| value(p)), 2.0);
    // Log10 coordinates (LogChart).
    let at = |v: f64| v.log10();
    let time = |p: &Point| at(p.wall_seconds.max(1e-3));

    write_canvas(path, WIDTH, HEIGHT, |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 18))
            .margin(16)
            .x_label_area_size(44)
            .y_label_area_size(76)
            .build_cartesian_2d(at(t_lo)..at(t_hi), at(e_lo)..at(e_hi))?;
        draw_log_mesh(&mut chart, "wall time (s, log scale)", error_name)?;
        let front = pareto_front(points, case, index);
        chart
            .draw_series(LineSeries::new(
                front.iter().map(|p| (time(p), at(value(p)))),
                ShapeStyle::from(&RGBColor(230, 130, 30)).stroke_width(3),
            ))?
            .label("Pareto front")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RGBColor(230, 130, 30)));
        chart.draw_series(stable.iter().map(|p| {
            let on_front = front.iter().any(|q| std::ptr::eq(*q, *p));
            let colour = if on_front {
                RGBColor(200, 90, 0)
            } else {
                RGBColor(30, 90, 200)
            };
            EmptyElement::at((time(p), at(value(p))))
                + Circle::new((0, 0), 5, colour.filled())
                + Text::new(p.setting.label(), (8, -6), ("sans-serif", 13))
        }))?;
        let unstable: Vec<&Point> = runs
            .iter()
            .copied()
            .filter(|p| p.unstable.is_some())
            .collect();
        chart.draw_series(unstable.iter().map(|p| {
            EmptyElement::at((time(p), at(e_hi / 1.2)))
                + Cross::new((0, 0), 6, RGBColor(210, 30, 30).stroke_width(2))
                + Text::new(
                    format!("{} (unstable)", p.setting.label()),
                    (8, -6),
                    ("sans-serif", 13),
                )
        }))?;
        crate::plot::draw_legend(&mut chart, SeriesLabelPosition::MiddleRight)?;
        Ok(())
    })
}

/// Draws error `index` of `runs` (one case's spacing sweep) against the particle spacing,
/// log-log, each point labelled with its particle count, and writes it to `path`.
pub fn write_convergence_plot(
    path: &Path,
    title: &str,
    runs: &[&Point],
    index: usize,
) -> Result<PathBuf> {
    let value = |p: &Point| p.errors.get(index).map(|(_, e)| *e).unwrap_or(f64::NAN);
    let stable: Vec<&Point> = runs
        .iter()
        .copied()
        .filter(|p| p.unstable.is_none() && value(p).is_finite() && value(p) > 0.0)
        .collect();
    let error_name = runs
        .first()
        .and_then(|p| p.errors.get(index))
        .map(|(n, _)| *n)
        .unwrap_or("error");
    let (s_lo, s_hi) = log_range(runs.iter().map(|p| p.spacing as f64), 1.6);
    let (e_lo, e_hi) = log_range(stable.iter().map(|p| value(p)), 1.6);
    // Log10 coordinates (LogChart).
    let at = |v: f64| v.log10();
    write_canvas(path, WIDTH, HEIGHT, |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 18))
            .margin(16)
            .x_label_area_size(44)
            .y_label_area_size(76)
            .build_cartesian_2d(at(s_lo)..at(s_hi), at(e_lo)..at(e_hi))?;
        draw_log_mesh(&mut chart, "particle spacing (m, log scale)", error_name)?;
        let colour = RGBColor(30, 90, 200);
        chart
            .draw_series(LineSeries::new(
                stable.iter().map(|p| (at(p.spacing as f64), at(value(p)))),
                ShapeStyle::from(&colour).stroke_width(2),
            ))?
            .label("measured error")
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour));
        chart.draw_series(stable.iter().map(|p| {
            EmptyElement::at((at(p.spacing as f64), at(value(p))))
                + Circle::new((0, 0), 5, colour.filled())
                + Text::new(
                    format!("{} particles, {:.1} s", p.particles, p.wall_seconds),
                    (8, -6),
                    ("sans-serif", 13),
                )
        }))?;
        crate::plot::draw_legend(&mut chart, SeriesLabelPosition::MiddleRight)?;
        Ok(())
    })
}
