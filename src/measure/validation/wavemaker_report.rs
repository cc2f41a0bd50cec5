//! The wavemaker validation's outputs: a table, the gauges' series as CSV, H / S against kh over
//! Biesel's curve, and each flume's gauges against time with the fitted windows.

use std::path::{Path, PathBuf};

use super::wavemaker::{piston_height_ratio, WavemakerComparison, GAUGE_WAVELENGTHS};
use crate::error::Result;

/// The Markdown table: one row a measured gauge (the compared ones' error in bold), then each
/// flume's mean over the compared gauges.
pub fn markdown(cases: &[WavemakerComparison]) -> String {
    let mut out = String::from(
        "| scene | particles | T (s) | kh | L (m) | gauge | x / L | window (s) | H fitted (m) | H crest to trough (m) | Biesel H (m) | error |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for case in cases {
        let flume = &case.flume;
        let (kh, wavelength, theory) = (
            flume.wave_number() * flume.depth,
            flume.wavelength(),
            flume.theory_height(),
        );
        for gauge in &case.gauges {
            let error = 100.0 * (gauge.height / theory - 1.0);
            out.push_str(&format!(
                "| {} | {} | {:.2} | {:.3} | {:.3} | {} | {:.2} | {:.2} .. {:.2} ({} periods) | {:.4} | {:.4} | {:.4} | {} |\n",
                case.scene,
                case.particles,
                flume.period,
                kh,
                wavelength,
                gauge.name,
                gauge.distance / wavelength,
                gauge.window.0,
                gauge.window.1,
                gauge.periods,
                gauge.height,
                gauge.crest_to_trough,
                theory,
                match gauge.compared {
                    true => format!("**{error:+.1}%**"),
                    false => format!("{error:+.1}%"),
                },
            ));
        }
        out.push_str(&format!(
            "| {} | | | | | **mean, {}-{} L** | | | **{:.4}** | | | **{:+.1}%** |\n",
            case.scene,
            GAUGE_WAVELENGTHS.0,
            GAUGE_WAVELENGTHS.1,
            case.compared_height(),
            100.0 * case.relative_error()
        ));
    }
    out
}

/// Every compared gauge's elevation over the still level: scene, gauge, t, elevation.
pub fn series_csv(cases: &[WavemakerComparison]) -> String {
    let mut out = String::from("scene,gauge,t,elevation\n");
    for case in cases {
        for gauge in &case.gauges {
            for (t, v) in &gauge.series {
                out.push_str(&format!("{},{},{t},{v}\n", case.scene, gauge.name));
            }
        }
    }
    out
}

/// H / S against kh: Biesel's curve and each compared gauge.
pub fn write_transfer_plot(cases: &[WavemakerComparison], path: &Path) -> Result<PathBuf> {
    use plotters::prelude::*;
    let kh_max = cases
        .iter()
        .map(|c| c.flume.wave_number() * c.flume.depth)
        .fold(1.0, f64::max)
        * 1.5;
    let curve: Vec<(f64, f64)> = (1..=200)
        .map(|i| {
            let kh = kh_max * i as f64 / 200.0;
            (kh, piston_height_ratio(kh))
        })
        .collect();
    let ratio_max = curve.last().map(|p| p.1).unwrap_or(2.0) * 1.15;
    crate::plot::write_canvas(path, 800, 560, |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(
                "Piston wavemaker: wave height over stroke against Biesel's transfer function",
                ("sans-serif", 18),
            )
            .margin(16)
            .x_label_area_size(44)
            .y_label_area_size(56)
            .build_cartesian_2d(0.0..kh_max, 0.0..ratio_max)?;
        chart
            .configure_mesh()
            .x_desc("relative depth kh (dimensionless)")
            .y_desc("wave height over stroke H / S (dimensionless)")
            .label_style(("sans-serif", 14))
            .draw()?;
        chart
            .draw_series(LineSeries::new(curve, BLACK.stroke_width(2)))?
            .label("Biesel (linear theory): 2 (cosh 2kh - 1) / (sinh 2kh + 2kh)")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK));
        let blue = RGBColor(30, 90, 200);
        let points: Vec<(f64, f64)> = cases
            .iter()
            .flat_map(|c| {
                let kh = c.flume.wave_number() * c.flume.depth;
                c.gauges
                    .iter()
                    .map(move |g| (kh, g.height / c.flume.stroke))
            })
            .collect();
        chart
            .draw_series(points.iter().map(|&p| Circle::new(p, 5, blue.filled())))?
            .label(format!(
                "simulated, each gauge {}-{} wavelengths from the paddle (first harmonic)",
                GAUGE_WAVELENGTHS.0, GAUGE_WAVELENGTHS.1
            ))
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, blue.filled()));
        crate::plot::draw_legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        Ok(())
    })
}

/// One flume's compared gauges against time, the fitted windows shaded and Biesel's +-H/2.
pub fn write_gauge_plot(case: &WavemakerComparison, path: &Path) -> Result<PathBuf> {
    use plotters::prelude::*;
    let t_max = case
        .gauges
        .iter()
        .filter_map(|g| g.series.last().map(|p| p.0))
        .fold(1.0, f64::max);
    let half = 0.5 * case.flume.theory_height();
    let extent = case
        .compared()
        .flat_map(|g| g.series.iter())
        .map(|p| p.1.abs())
        .fold(half, f64::max)
        * 1.3;
    let palette = [
        RGBColor(30, 90, 200),
        RGBColor(230, 130, 30),
        RGBColor(40, 160, 80),
        RGBColor(180, 40, 160),
    ];
    crate::plot::write_canvas(path, 960, 480, |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(
                format!(
                    "{}: surface elevation at the gauges (T = {:.2} s, stroke {:.3} m)",
                    case.scene, case.flume.period, case.flume.stroke
                ),
                ("sans-serif", 18),
            )
            .margin(16)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(0.0..t_max, -extent..extent)?;
        chart
            .configure_mesh()
            .x_desc("time t (s)")
            .y_desc("elevation over the still level (m)")
            .label_style(("sans-serif", 14))
            .draw()?;
        for (i, gauge) in case.compared().enumerate() {
            let colour = palette[i % palette.len()];
            chart.draw_series(std::iter::once(Rectangle::new(
                [(gauge.window.0, -extent), (gauge.window.1, extent)],
                colour.mix(0.08).filled(),
            )))?;
            chart
                .draw_series(LineSeries::new(
                    gauge.series.iter().copied(),
                    colour.stroke_width(2),
                ))?
                .label(format!(
                    "{}, {:.2} m from the paddle: H = {:.4} m over the shaded window",
                    gauge.name, gauge.distance, gauge.height
                ))
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour));
        }
        for level in [half, -half] {
            let line = chart.draw_series(LineSeries::new(
                [(0.0, level), (t_max, level)],
                BLACK.stroke_width(1),
            ))?;
            if level > 0.0 {
                line.label(format!("Biesel: +-H/2, H = {:.4} m", 2.0 * half))
                    .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK));
            }
        }
        crate::plot::draw_legend(&mut chart, SeriesLabelPosition::LowerLeft)?;
        Ok(())
    })
}
