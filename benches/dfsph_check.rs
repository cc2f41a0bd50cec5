//! How the host learns that a DFSPH solve has converged, measured: `DfsphCheck::OnGpu` (every
//! iteration up to max_iterations recorded as indirect dispatches, switched off on the GPU once
//! converged; no read-back) against `DfsphCheck::Readback { every }` (submit `every` iterations,
//! read the 32-byte solve state, record more), on the DFSPH tank (~35 iterations per step) and
//! the DFSPH dam break (a few). Same scene, same steps, one process; the states agree bit for
//! bit (tests/dfsph.rs), so only the time differs. Prints markdown tables and writes
//! out/bench/dfsph_check.md.
//!
//! Then WCSPH and DFSPH side by side on the hydrostatic tank (each its own bundled scene, adaptive
//! steps) for the same simulated time: time step, iterations, interior density error, largest
//! speed, wall time per simulated second.
//!
//! And both on the dam break of Martin & Moyce (scenes/martin_moyce.toml and
//! scenes/martin_moyce_dfsph.toml, full 0.3 s each, as `wgsph validate` runs them): time step,
//! iterations, density error, the front's error against the experiment, wall time per simulated
//! second.
//!
//! And the on-GPU check recording every iteration against `DfsphCheck::Trimmed` (as many as the
//! last frame needed, twice over; a frame that runs out is redone), frame by frame over the
//! scene's own adaptive steps: the wall time, the frames redone, and that the states agree.
//!
//! `cargo bench --bench dfsph_check` (optional arguments: steps, default 20; simulated seconds
//! of the tank side-by-side, default 0.2). `cargo bench --bench dfsph_check -- trimmed` runs the
//! last table only.

use std::time::Instant;

use wgsph::scene::PressureModel;
use wgsph::sim::dfsph::DfsphCheck;
use wgsph::{GpuContext, Scene, SimOptions, Simulation};

fn main() {
    let numbers: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let steps = numbers.first().copied().unwrap_or(20.0) as u32;
    let span = numbers.get(1).copied().unwrap_or(0.2);
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    let ctx = GpuContext::new()
        .expect("a GPU adapter (apt-get install -y mesa-vulkan-drivers libvulkan1)");
    // `-- tank`: only the tank side by side; `-- trimmed`: only the trimmed-recording table.
    if std::env::args().any(|a| a == "tank") {
        println!("{}", side_by_side(&ctx, span));
        return;
    }
    let trimmed = trimmed_table(&ctx, span);
    if std::env::args().any(|a| a == "trimmed") {
        println!("{trimmed}");
        return;
    }
    let mut table = check_table(&ctx, "scenes/hydrostatic_tank_dfsph.toml", steps, None);
    // The dam break converges in a few iterations: what the on-GPU check's recorded but empty
    // iterations cost shows against a smaller max_iterations.
    table.push_str(&check_table(
        &ctx,
        "scenes/martin_moyce_dfsph.toml",
        steps,
        Some(10),
    ));
    table.push_str(&side_by_side(&ctx, span));
    table.push_str(&dam_break_side_by_side(&ctx));
    table.push_str(&trimmed);
    println!("{table}");
    let out = std::path::Path::new("out/bench");
    std::fs::create_dir_all(out).ok();
    std::fs::write(out.join("dfsph_check.md"), &table).ok();
}

/// The convergence-check variants on `name` for `steps` fixed steps of the scene's largest dt;
/// with `small_cap`, also the on-GPU check with max_iterations lowered to it.
fn check_table(ctx: &GpuContext, name: &str, steps: u32, small_cap: Option<u32>) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(name);
    let mut scene = Scene::load(&path).expect("a bundled DFSPH scene");
    // Fixed steps, so every variant takes the same ones.
    scene.adaptive = None;
    let max_iterations = match scene.effects.pressure {
        PressureModel::Dfsph(d) => d.max_iterations,
        _ => unreachable!("a DFSPH scene"),
    };
    let mut variants = vec![
        (
            "on the GPU (indirect dispatches, no read-back)".to_string(),
            DfsphCheck::OnGpu,
            max_iterations,
        ),
        (
            "read back every iteration".into(),
            DfsphCheck::Readback { every: 1 },
            max_iterations,
        ),
        (
            "read back every 4 iterations".into(),
            DfsphCheck::Readback { every: 4 },
            max_iterations,
        ),
        (
            "read back every 16 iterations".into(),
            DfsphCheck::Readback { every: 16 },
            max_iterations,
        ),
    ];
    if let Some(cap) = small_cap {
        variants.push((
            format!("on the GPU, max_iterations {cap}"),
            DfsphCheck::OnGpu,
            cap,
        ));
    }
    let mut table = format!(
        "\nDFSPH convergence check, {} ({} particles), {steps} steps of {} s, max_iterations {max_iterations}, on {}\n\n| check | wall time (s) | ms per step | mean iterations (divergence + density) | vs on the GPU |\n|---|---|---|---|---|\n",
        scene.name,
        scene.fluid_particle_count(),
        scene.dt,
        ctx.adapter_summary()
    );
    let mut baseline = None;
    for (label, check, cap) in variants {
        let mut scene = scene.clone();
        if let PressureModel::Dfsph(d) = &mut scene.effects.pressure {
            d.max_iterations = cap;
        }
        let mut sim = primed(ctx, &scene, check);
        // One warm-up step compiles and caches everything.
        sim.step(ctx, 1);
        ctx.wait_idle();
        sim.read_dfsph_log(ctx).unwrap();
        let start = Instant::now();
        sim.step(ctx, steps);
        ctx.wait_idle();
        let wall = start.elapsed().as_secs_f64();
        let summary = sim.read_dfsph_log(ctx).unwrap().expect("a DFSPH log");
        let base = *baseline.get_or_insert(wall);
        table.push_str(&format!(
            "| {label} | {wall:.2} | {:.1} | {:.1} + {:.1}{} | {:.2}x |\n",
            1e3 * wall / steps as f64,
            summary.divergence_iterations_mean,
            summary.density_iterations_mean,
            match summary.not_converged {
                0 => String::new(),
                n => format!(" ({n} solves stopped at max_iterations)"),
            },
            wall / base
        ));
    }
    table
}

/// WCSPH (scenes/hydrostatic_tank.toml), DFSPH (scenes/hydrostatic_tank_dfsph.toml) and
/// compliant DFSPH (scenes/hydrostatic_tank_dfsph_compliant.toml as in session 6: without its
/// gradient correction, density tolerance 0.05%; as in session 8: with it, 0.01%; and as
/// shipped) for `span` simulated seconds each, in this process.
fn side_by_side(ctx: &GpuContext, span: f64) -> String {
    let mut out = format!(
        "\nWCSPH and DFSPH, the hydrostatic tank, {span} s simulated each (frames of 0.05 s), on {}\n\n| solver | steps | mean dt (s) | mean iterations per step (divergence + density) | interior max abs(rho/rho0 - 1) | largest speed (m/s) | wall s per simulated s |\n|---|---|---|---|---|---|---|\n",
        ctx.adapter_summary()
    );
    // (scene, None as shipped or Some((keep the gradient correction, density tolerance))).
    for (name, earlier) in [
        ("scenes/hydrostatic_tank.toml", None),
        ("scenes/hydrostatic_tank_dfsph.toml", None),
        (
            "scenes/hydrostatic_tank_dfsph_compliant.toml",
            Some((false, 0.0005)),
        ),
        (
            "scenes/hydrostatic_tank_dfsph_compliant.toml",
            Some((true, 0.0001)),
        ),
        ("scenes/hydrostatic_tank_dfsph_compliant.toml", None),
    ] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(name);
        let mut scene = Scene::load(&path).expect("a bundled scene");
        if let Some((keep_correction, tolerance)) = earlier {
            if !keep_correction {
                scene.effects.gradient_correction = None;
            }
            if let wgsph::scene::PressureModel::Dfsph(d) = &mut scene.effects.pressure {
                d.density_tolerance = tolerance;
            }
        }
        let mut sim = Simulation::new(ctx, &scene, SimOptions::default()).unwrap();
        sim.prime(ctx);
        ctx.wait_idle();
        let start = Instant::now();
        let (mut iterations, mut solved_steps) = (0.0, 0.0);
        let frames = (span / 0.05).round() as u32;
        let mut finite = true;
        for frame in 1..=frames {
            let stats = sim.advance_to(ctx, frame as f64 * 0.05).unwrap();
            if let Some(d) = stats.dfsph {
                iterations +=
                    (d.divergence_iterations_mean + d.density_iterations_mean) * d.steps as f64;
                solved_steps += d.steps as f64;
            }
            if sim.health(ctx, stats.dt_max).unwrap().problem().is_some() {
                finite = false;
                break;
            }
        }
        ctx.wait_idle();
        let wall = start.elapsed().as_secs_f64();
        let particles = sim.read_particles(ctx).unwrap();
        let state = wgsph::measure::validation::HydrostaticState::measure(&scene, &particles);
        let steps = sim.steps_done();
        let mut solver = match scene
            .effects
            .pressure
            .dfsph()
            .and_then(|d| d.speed_of_sound)
        {
            Some(c) => format!("dfsph, compliant (c = {c} m/s)"),
            None => scene.effects.pressure.method().to_string(),
        };
        if let Some(c) = scene.effects.gradient_correction {
            solver.push_str(&format!(", {} gradient correction", c.method()));
        }
        if let Some(d) = scene.effects.pressure.dfsph() {
            solver.push_str(&format!(", density tolerance {}", d.density_tolerance));
        }
        out.push_str(&format!(
            "| {solver} | {steps} | {:.2e} | {} | {:.4} | {:.3} | {:.1}{} |\n",
            sim.simulated_time() / steps.max(1) as f64,
            if solved_steps > 0.0 {
                format!("{:.1}", iterations / solved_steps)
            } else {
                "-".into()
            },
            state.interior_density_deviation,
            state.max_speed,
            wall / sim.simulated_time().max(1e-9),
            if finite {
                ""
            } else {
                " (stopped: the watchdog found a problem)"
            }
        ));
    }
    out
}

/// WCSPH and DFSPH on the Martin & Moyce dam break, each its full duration, in this process.
fn dam_break_side_by_side(ctx: &GpuContext) -> String {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let data = wgsph::measure::validation::load_front_data(
        &root.join("validation/martin_moyce_1952_front_n2_2.csv"),
    )
    .expect("the Martin & Moyce data");
    let mut out = format!(
        "\nWCSPH and DFSPH, the Martin & Moyce dam break, full duration each (frames every 5 ms, read back and measured), on {}\n\n| solver | particles | steps | mean dt (s) | mean iterations per step (divergence + density) | largest rho/rho0 - 1 | mean compression (mean over frames) | front RMS error | wall s per simulated s |\n|---|---|---|---|---|---|---|---|---|\n",
        ctx.adapter_summary()
    );
    for name in ["scenes/martin_moyce.toml", "scenes/martin_moyce_dfsph.toml"] {
        let scene = Scene::load(&root.join(name)).expect("a bundled scene");
        let start = Instant::now();
        let result = wgsph::measure::validation::surge_front(ctx, &scene, &data).unwrap();
        ctx.wait_idle();
        let wall = start.elapsed().as_secs_f64();
        let frames = result.samples.len().max(1) as f64;
        let largest = result
            .samples
            .iter()
            .map(|s| s.density_max)
            .fold(0.0, f64::max);
        let mean = result
            .samples
            .iter()
            .map(|s| s.compression_mean)
            .sum::<f64>()
            / frames;
        out.push_str(&format!(
            "| {} | {} | {} | {:.2e} | {} | {:.2}% | {:.3}% | {:.2}% | {:.1} |\n",
            scene.effects.pressure.method(),
            result.particles,
            result.steps,
            scene.duration as f64 / result.steps.max(1) as f64,
            match result.dfsph_iterations {
                Some((div, dens)) => format!("{div:.1} + {dens:.1}"),
                None => "-".into(),
            },
            100.0 * (largest - 1.0),
            100.0 * mean,
            100.0 * result.rms_relative_error,
            wall / scene.duration as f64
        ));
    }
    out
}

/// `DfsphCheck::OnGpu` against `DfsphCheck::Trimmed` on the DFSPH dam break (its full 0.3 s)
/// and the DFSPH tank (`tank_span` s), frame by frame with the scenes' adaptive steps.
fn trimmed_table(ctx: &GpuContext, tank_span: f64) -> String {
    let mut table = format!(
        "\nDFSPH iterations recorded per solve: all max_iterations against trimmed to the last frame's need, on {}\n\n| scene | simulated s | check | wall time (s) | frames redone | recorded at the end (divergence, density) | vs all recorded |\n|---|---|---|---|---|---|---|\n",
        ctx.adapter_summary()
    );
    for (name, span) in [
        ("scenes/martin_moyce_dfsph.toml", None),
        ("scenes/hydrostatic_tank_dfsph.toml", Some(tank_span)),
    ] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(name);
        let scene = Scene::load(&path).expect("a bundled DFSPH scene");
        let duration = span.unwrap_or(scene.duration as f64);
        let frames = (duration * scene.frame_rate as f64).round() as u32;
        let mut states = Vec::new();
        let mut baseline = None;
        for (label, check) in [
            ("all recorded", DfsphCheck::OnGpu),
            ("trimmed", DfsphCheck::Trimmed { first_cap: 0 }),
        ] {
            let mut sim = primed(ctx, &scene, check);
            ctx.wait_idle();
            let start = Instant::now();
            for frame in 1..=frames {
                sim.advance_to(ctx, frame as f64 / scene.frame_rate as f64)
                    .unwrap();
            }
            ctx.wait_idle();
            let wall = start.elapsed().as_secs_f64();
            let base = *baseline.get_or_insert(wall);
            let [div, den] = sim.dfsph_recorded_iterations().unwrap();
            table.push_str(&format!(
                "| {} | {duration:.2} | {label} | {wall:.1} | {} of {frames} | {div}, {den} | {:.2}x |\n",
                scene.name,
                sim.dfsph_redone_frames(),
                wall / base
            ));
            states.push(sim.read_particles(ctx).unwrap());
        }
        assert!(
            states[0] == states[1],
            "{}: trimmed recording changed the state",
            scene.name
        );
    }
    table
}

/// A simulation of `scene` with the given convergence check, its initial state primed.
fn primed(ctx: &GpuContext, scene: &Scene, check: DfsphCheck) -> Simulation {
    let sim = Simulation::new(
        ctx,
        scene,
        SimOptions {
            dfsph_check: check,
            ..Default::default()
        },
    )
    .unwrap();
    sim.prime(ctx);
    sim
}
