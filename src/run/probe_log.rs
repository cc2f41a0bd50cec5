//! The probes' samples of a run: `probes.csv` (a header naming each probe, its kind, place and
//! unit), a plot per kind against time, and each probe's summary for the run's report.

use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::scene::{ProbeKind, Probes};
use crate::sim::probes::ProbeRow;

/// Every accepted sample of a run's probes.
#[derive(Debug, Clone)]
pub struct ProbeLog {
    pub probes: Probes,
    pub rows: Vec<ProbeRow>,
}

/// One probe column over the run: its name, unit, samples with a value, and the range.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ProbeColumnSummary {
    pub column: String,
    pub kind: &'static str,
    pub unit: &'static str,
    /// Samples with a value (not NaN: fluid within reach).
    pub samples: usize,
    pub min: Option<f32>,
    pub max: Option<f32>,
    /// When the largest value was first sampled, s.
    pub max_time: Option<f32>,
    /// When the column first read other than zero (a probe's first contact with the fluid), s.
    pub first_nonzero_time: Option<f32>,
    pub last: Option<f32>,
}

impl ProbeLog {
    pub fn new(probes: Probes) -> Self {
        Self {
            probes,
            rows: Vec::new(),
        }
    }

    /// (column name, kind, unit, column index in a row's values), for every column.
    fn columns(&self) -> Vec<(String, &ProbeKind, usize)> {
        let mut columns = Vec::new();
        let mut index = 0;
        for probe in &self.probes.probes {
            for name in probe.column_names() {
                columns.push((name, &probe.kind, index));
                index += 1;
            }
        }
        columns
    }

    /// The CSV: `#` lines naming each probe, then `t` and one column a value, a row a sample.
    pub fn csv(&self, scene_name: &str) -> String {
        let mut out = format!(
            "# probes of scene {scene_name}, sampled {}\n",
            match self.probes.interval {
                Some(t) => format!("every {t} s"),
                None => "every step".into(),
            }
        );
        for probe in &self.probes.probes {
            out.push_str(&format!(
                "# {}: {} at {}, in {}{}\n",
                probe.name,
                probe.kind.name(),
                probe.kind.place(),
                probe.kind.unit(),
                if probe.kind.columns() == 3 {
                    " (x, y, z components)"
                } else {
                    ""
                }
            ));
        }
        out.push_str("# NaN: no fluid within a kernel radius of the point\n");
        out.push('t');
        for (name, _, _) in self.columns() {
            out.push(',');
            out.push_str(&name);
        }
        out.push('\n');
        for row in &self.rows {
            out.push_str(&format!("{}", row.time));
            for value in &row.values {
                out.push_str(&format!(",{value}"));
            }
            out.push('\n');
        }
        out
    }

    pub fn summaries(&self) -> Vec<ProbeColumnSummary> {
        self.columns()
            .into_iter()
            .map(|(column, kind, index)| {
                // (time, value) of every sample with a value.
                let samples: Vec<(f32, f32)> = self
                    .rows
                    .iter()
                    .map(|r| (r.time, r.values[index]))
                    .filter(|(_, v)| !v.is_nan())
                    .collect();
                // The first sample of the largest value.
                let largest = samples
                    .iter()
                    .copied()
                    .reduce(|best, s| if s.1 > best.1 { s } else { best });
                ProbeColumnSummary {
                    column,
                    kind: kind.name(),
                    unit: kind.unit(),
                    samples: samples.len(),
                    min: samples.iter().map(|s| s.1).reduce(f32::min),
                    max: largest.map(|s| s.1),
                    max_time: largest.map(|s| s.0),
                    first_nonzero_time: samples.iter().find(|s| s.1 != 0.0).map(|s| s.0),
                    last: self
                        .rows
                        .last()
                        .map(|r| r.values[index])
                        .filter(|v| !v.is_nan()),
                }
            })
            .collect()
    }

    /// Writes `probes.csv` and `probes_<kind>.png` for each kind into `out`.
    pub fn write(&self, out: &Path, scene_name: &str) -> Result<Vec<PathBuf>> {
        let mut files = vec![crate::export::write_text(
            &out.join("probes.csv"),
            &self.csv(scene_name),
        )?];
        for kind in self.probes.kinds() {
            files.push(self.write_plot(&out.join(format!("probes_{kind}.png")), kind)?);
        }
        Ok(files)
    }

    /// Every column of probes of `kind` against time: a title, labelled axes, a legend.
    fn write_plot(&self, path: &Path, kind: &str) -> Result<PathBuf> {
        use plotters::prelude::*;
        let columns: Vec<(String, &ProbeKind, usize)> = self
            .columns()
            .into_iter()
            .filter(|(_, k, _)| k.name() == kind)
            .collect();
        let unit = columns.first().map_or("", |c| c.1.unit());
        let t_max = self.rows.last().map_or(1.0, |r| r.time.max(1e-6)) as f64;
        let values = || {
            columns.iter().flat_map(|&(_, _, i)| {
                self.rows
                    .iter()
                    .map(move |r| r.values[i] as f64)
                    .filter(|v| v.is_finite())
            })
        };
        let lo = values().fold(f64::INFINITY, f64::min);
        let hi = values().fold(f64::NEG_INFINITY, f64::max);
        let (lo, hi) = if lo.is_finite() && hi > lo {
            let pad = 0.05 * (hi - lo);
            (lo - pad, hi + pad)
        } else if lo.is_finite() {
            (lo - 1.0, lo + 1.0)
        } else {
            (0.0, 1.0)
        };
        let palette = [
            RGBColor(30, 90, 200),
            RGBColor(230, 130, 30),
            RGBColor(40, 160, 70),
            RGBColor(200, 40, 40),
            RGBColor(140, 80, 190),
            RGBColor(120, 80, 50),
            RGBColor(220, 90, 180),
            RGBColor(90, 90, 90),
        ];
        crate::plot::write_canvas(path, 960, 560, |root| {
            let mut chart = ChartBuilder::on(root)
                .caption(format!("Probes: {kind} against time"), ("sans-serif", 18))
                .margin(16)
                .x_label_area_size(44)
                .y_label_area_size(70)
                .build_cartesian_2d(0.0..t_max, lo..hi)?;
            chart
                .configure_mesh()
                .x_desc("t (s)")
                .y_desc(format!("{kind} ({unit})"))
                .label_style(("sans-serif", 14))
                .draw()?;
            for (n, (name, _, index)) in columns.iter().enumerate() {
                let colour = palette[n % palette.len()];
                // NaN (no fluid) breaks the line rather than drawing a value.
                let mut segments: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
                for row in &self.rows {
                    let v = row.values[*index];
                    if v.is_finite() {
                        segments
                            .last_mut()
                            .unwrap()
                            .push((row.time as f64, v as f64));
                    } else if !segments.last().unwrap().is_empty() {
                        segments.push(Vec::new());
                    }
                }
                for (k, segment) in segments.into_iter().enumerate() {
                    let series =
                        chart.draw_series(LineSeries::new(segment, colour.stroke_width(1)))?;
                    if k == 0 {
                        series.label(name.clone()).legend(move |(x, y)| {
                            PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2))
                        });
                    }
                }
            }
            crate::plot::draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
            Ok(())
        })
    }
}
