//! A study's results as text: the CSV, the markdown tables, the observed order of convergence
//! and the Pareto front.

use super::measures::{self, Measure};
use super::{Point, Setting, Study};

/// `case,measure,setting,particles,steps,wall_s,<two errors>,notes,unstable`, one row per run;
/// notes are `name=value` pairs joined by `;`.
pub fn csv(points: &[Point]) -> String {
    let mut out = String::from(
        "case,measure,setting,particles,steps,wall_s,error_name,error,error2_name,error2,notes,unstable\n",
    );
    for p in points {
        let error = |i: usize| {
            p.errors
                .get(i)
                .map(|(n, v)| format!("{n},{v:.6e}"))
                .unwrap_or_else(|| ",".into())
        };
        let note = p
            .notes
            .iter()
            .map(|(n, v)| format!("{n}={v:.6e}"))
            .collect::<Vec<_>>()
            .join(";");
        out.push_str(&format!(
            "{},{},{},{},{},{:.4},{},{},{},{}\n",
            p.case,
            p.measure.name(),
            p.setting.label(),
            p.particles,
            p.steps,
            p.wall_seconds,
            error(0),
            error(1),
            note,
            p.unstable.is_some()
        ));
    }
    out
}

/// A markdown table of every run, and which runs lie on each case's Pareto front.
pub fn markdown(adapter: &str, points: &[Point]) -> String {
    let mut out = format!("Adapter: {adapter}\n\n");
    out.push_str("| case | setting | particles | steps | wall time (s) | error | value | on the front |\n|---|---|---:|---:|---:|---|---:|---|\n");
    for p in points {
        for (k, (name, value)) in p.errors.iter().enumerate() {
            let on_front = pareto_front(points, &p.case, k)
                .iter()
                .any(|q| std::ptr::eq(*q, p));
            out.push_str(&format!(
                "| {} | {} | {} | {} | {:.2} | {} | {} | {} |\n",
                p.case,
                p.setting.label(),
                p.particles,
                p.steps,
                p.wall_seconds,
                name,
                match (&p.unstable, value.is_finite()) {
                    (Some(_), _) => "unstable".to_string(),
                    // e.g. a tank too small at this spacing to have an interior to fit.
                    (None, false) => "n/a".to_string(),
                    (None, true) => format!("{value:.4e}"),
                },
                if on_front { "yes" } else { "" }
            ));
        }
    }
    out
}

/// The runs of `case` that differ from its base in the spacing only (the base included), for
/// the convergence plot, coarsest first; empty when the case sweeps no spacing.
pub fn spacing_runs<'a>(points: &'a [Point], case: &str) -> Vec<&'a Point> {
    let mut runs: Vec<&Point> = points
        .iter()
        .filter(|p| p.case == case)
        .filter(|p| matches!(p.setting, Setting::Base | Setting::Spacing(_)))
        .collect();
    if !runs
        .iter()
        .any(|p| matches!(p.setting, Setting::Spacing(_)))
    {
        return vec![];
    }
    runs.sort_by(|a, b| b.spacing.total_cmp(&a.spacing));
    runs
}

/// The observed order of convergence of error `index` over `runs`: the least-squares slope of
/// log(error) against log(spacing) over the stable runs with a positive error (None with fewer
/// than two). Positive when the error falls as the spacing does.
pub fn observed_order(runs: &[&Point], index: usize) -> Option<f64> {
    let points: Vec<(f64, f64)> = runs
        .iter()
        .filter(|p| p.unstable.is_none())
        .filter_map(|p| {
            let e = p.errors.get(index)?.1;
            (e.is_finite() && e > 0.0).then(|| ((p.spacing as f64).ln(), e.ln()))
        })
        .collect();
    if points.len() < 2 {
        return None;
    }
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (x, y) in &points {
        sxy += (x - mx) * (y - my);
        sxx += (x - mx) * (x - mx);
    }
    (sxx > 0.0).then(|| sxy / sxx)
}

/// The convergence table: for every case that sweeps the spacing, each error's value at every
/// spacing and its observed order.
pub fn convergence_markdown(study: &Study, points: &[Point]) -> String {
    let mut out = String::new();
    for case in &study.cases {
        let runs = spacing_runs(points, &case.name);
        if runs.is_empty() {
            continue;
        }
        for (index, name) in case.measure.error_names().iter().enumerate() {
            out.push_str(&format!(
                "\n{} / {name}: observed order of convergence {}\n\n| spacing (m) | particles | wall time (s) | {name} |\n|---:|---:|---:|---:|\n",
                case.name,
                observed_order(&runs, index)
                    .map(|o| format!("{o:.2}"))
                    .unwrap_or_else(|| "n/a".into())
            ));
            for p in &runs {
                let value = p.errors.get(index).map(|(_, e)| *e).unwrap_or(f64::NAN);
                out.push_str(&format!(
                    "| {} | {} | {:.2} | {} |\n",
                    p.spacing,
                    p.particles,
                    p.wall_seconds,
                    if p.unstable.is_some() {
                        "unstable".to_string()
                    } else {
                        format!("{value:.4e}")
                    }
                ));
            }
        }
        if case.measure == Measure::DamBreakFront {
            out.push_str(&front_self_convergence_markdown(&case.name, &runs));
        }
    }
    out
}

/// The dam-break runs' self-convergence: for each run, the RMS relative difference of its front
/// from the next finer run's at the measured times, and the observed order between successive
/// differences (how fast the solution settles as the spacing falls, whatever the measurements
/// say). Empty when fewer than two stable runs.
pub fn front_self_convergence_markdown(case: &str, runs: &[&Point]) -> String {
    let stable: Vec<&Point> = runs
        .iter()
        .copied()
        .filter(|p| p.unstable.is_none())
        .collect();
    let differences: Vec<(f32, f32, f64)> = stable
        .windows(2)
        .filter_map(|w| {
            Some((
                w[0].spacing,
                w[1].spacing,
                measures::front_difference(w[0], w[1])?,
            ))
        })
        .collect();
    if differences.is_empty() {
        return String::new();
    }
    let mut out = format!(
        "\n{case} / front self-convergence: the RMS relative difference of each run's front from the next finer run's, at the measured times\n\n| spacing (m) | next finer (m) | difference | observed order |\n|---:|---:|---:|---:|\n"
    );
    for (k, &(coarse, fine, d)) in differences.iter().enumerate() {
        let order = k
            .checked_sub(1)
            .map(|previous| differences[previous])
            .filter(|&(_, _, before)| before > 0.0 && d > 0.0)
            .map(|(c0, f0, before)| {
                // Each difference stands at its pair's geometric-mean spacing.
                let (at_before, at) = (
                    (c0 as f64 * f0 as f64).sqrt(),
                    (coarse as f64 * fine as f64).sqrt(),
                );
                (before / d).ln() / (at_before / at).ln()
            });
        out.push_str(&format!(
            "| {coarse} | {fine} | {:.4e} | {} |\n",
            d,
            order.map_or("".to_string(), |o| format!("{o:.2}"))
        ));
    }
    out
}

/// The stable runs of `case` for which no faster run has a smaller error `index`, fastest first.
pub fn pareto_front<'a>(points: &'a [Point], case: &str, index: usize) -> Vec<&'a Point> {
    let mut runs: Vec<&Point> = points
        .iter()
        .filter(|p| p.case == case && p.unstable.is_none())
        .filter(|p| p.errors.get(index).is_some_and(|(_, e)| e.is_finite()))
        .collect();
    runs.sort_by(|a, b| a.wall_seconds.total_cmp(&b.wall_seconds));
    let mut front = Vec::new();
    let mut best = f64::INFINITY;
    for p in runs {
        let e = p.errors[index].1;
        if e < best {
            best = e;
            front.push(p);
        }
    }
    front
}
