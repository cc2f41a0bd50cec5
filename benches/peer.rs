//! A peer side by side: the bundled dam break (scenes/dam_break.toml: 3,456 particles, h = 2
//! spacings, the same tank) for the same simulated time in wgsph on this machine's adapter, in
//! the CPU f64 reference (the floor), and in salva3d (a Rust SPH crate, CPU, DFSPH), all in one
//! process. Prints a markdown table (and writes out/bench/peer.md): wall time per simulated
//! second and its ratio to wgsph, with each code's settings.
//!
//! `cargo bench --bench peer` (optional argument: simulated seconds, default 0.2).

use std::time::Instant;

use salva3d::math::{Point, Vector};
use salva3d::object::{Boundary, Fluid};
use salva3d::solver::{DFSPHSolver, XSPHViscosity};
use salva3d::LiquidWorld;
use wgsph::reference::ReferenceSolver;
use wgsph::scene::{BoundaryMethod, ParticleBoundary};
use wgsph::sim::params::Grid;
use wgsph::{GpuContext, Scene, SimOptions, Simulation};

struct Row {
    code: String,
    settings: String,
    particles: usize,
    steps: usize,
    simulated: f64,
    wall: f64,
    /// The farthest particle from the back wall at the end: the runs simulated the same flow.
    front: f32,
    /// Particles outside the tank at the end (leaked through its walls).
    outside: usize,
}

fn outside(scene: &Scene, points: impl Iterator<Item = [f32; 3]>) -> usize {
    points
        .filter(|p| {
            (0..3).any(|a| p[a] < scene.domain.min[a] - 1e-4 || p[a] > scene.domain.max[a] + 1e-4)
        })
        .count()
}

fn main() {
    let span: f64 = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(0.2);
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    let scene = Scene::default_scene();
    let ctx = GpuContext::new()
        .expect("a GPU adapter (apt-get install -y mesa-vulkan-drivers libvulkan1)");
    let lattice = wgsph::sim::init::lattice_particles(&scene);
    let n = lattice.len();
    let g = scene.effects.gravity_vector();
    let mut rows = Vec::new();

    // wgsph, the scene as written.
    let mut sim = Simulation::new(&ctx, &scene, SimOptions::default()).unwrap();
    sim.prime(&ctx);
    ctx.wait_idle();
    let start = Instant::now();
    sim.advance_to(&ctx, span).unwrap();
    ctx.wait_idle();
    let wgsph_wall = start.elapsed().as_secs_f64();
    let wgsph_state = sim.read_particles(&ctx).unwrap();
    let wgsph_front = wgsph_state
        .iter()
        .map(|p| p.position[0])
        .fold(0.0, f32::max);
    rows.push(Row {
        code: format!("wgsph ({})", ctx.adapter_summary()),
        settings: format!(
            "WCSPH, {} EOS (c = {:.2} m/s), {} force, Müller mu = {}, impulse boundary, fixed dt = {} s, h = {} m, f32",
            scene.effects.pressure.method(),
            scene.effects.pressure.speed_of_sound(scene.material.rest_density),
            match scene.effects.pressure.force() {
                wgsph::scene::PressureForce::Harada => "Harada",
                wgsph::scene::PressureForce::Monaghan => "Monaghan",
            },
            scene.effects.viscosity.map(|v| v.strength()).unwrap_or(0.0),
            scene.dt,
            scene.kernel_radius
        ),
        particles: n,
        steps: sim.steps_done() as usize,
        simulated: sim.simulated_time(),
        wall: wgsph_wall,
        front: wgsph_front,
        outside: outside(&scene, wgsph_state.iter().map(|p| p.position)),
    });

    // The CPU f64 reference: the same stages, one thread.
    let mut reference = ReferenceSolver::new(sim.params, sim.plan.specialisation, &lattice);
    let steps = (span / scene.dt as f64).round() as u64;
    let start = Instant::now();
    reference.prime();
    for _ in 0..steps {
        reference.step();
    }
    rows.push(Row {
        code: "wgsph CPU f64 reference".into(),
        settings: "the same scheme and step, f64, one CPU thread, same grid search".into(),
        particles: n,
        steps: steps as usize,
        simulated: steps as f64 * scene.dt as f64,
        wall: start.elapsed().as_secs_f64(),
        front: reference
            .particles
            .iter()
            .map(|p| p.position.x as f32)
            .fold(0.0, f32::max),
        outside: outside(
            &scene,
            reference
                .particles
                .iter()
                .map(|p| p.position.as_vec3().to_array()),
        ),
    });

    // salva3d: the same particles and kernel radius (h = particle_radius x smoothing_factor x 2),
    // the tank's walls sampled as its boundary particles. Twice: stepped once per output frame
    // (its own CFL substeps decide the step), and stepped at wgsph's fixed step.
    let radius = 0.5 * scene.spacing;
    let smoothing_factor = scene.kernel_radius / (2.0 * radius);
    let mut walls = scene.clone();
    walls.effects.boundary = BoundaryMethod::Particles(ParticleBoundary {
        friction: 0.0,
        volume_scale: None,
        sampling: Default::default(),
        pressure: Default::default(),
    });
    let samples = wgsph::sim::boundary::boundary_samples(&walls, Grid::for_scene(&walls))
        .expect("the walls sampled");
    let gravity = Vector::new(g.x, g.y, g.z);
    for (call_dt, label) in [
        (
            1.0 / scene.frame_rate as f64,
            format!("stepped per 1/{} s frame, CFL substeps", scene.frame_rate),
        ),
        (scene.dt as f64, format!("stepped at dt = {} s", scene.dt)),
    ] {
        let solver: DFSPHSolver = DFSPHSolver::new();
        let mut world = LiquidWorld::new(solver, radius, smoothing_factor);
        let positions: Vec<Point<f32>> = lattice
            .iter()
            .map(|p| Point::new(p.position[0], p.position[1], p.position[2]))
            .collect();
        let mut fluid = Fluid::new(positions, radius, scene.material.rest_density);
        fluid
            .nonpressure_forces
            .push(Box::new(XSPHViscosity::new(0.5, 0.0)));
        let handle = world.add_fluid(fluid);
        let wall_points: Vec<Point<f32>> = samples
            .samples
            .iter()
            .map(|s| Point::new(s[0], s[1], s[2]))
            .collect();
        let wall_count = wall_points.len();
        world.add_boundary(Boundary::new(wall_points));
        let (mut simulated, mut substeps) = (0.0, 0);
        let start = Instant::now();
        while simulated < span - 1e-9 {
            let dt = call_dt.min(span - simulated);
            world.step(dt as f32, &gravity);
            substeps += world.counters.nsubsteps;
            simulated += dt;
        }
        let wall = start.elapsed().as_secs_f64();
        let fluid = &world.fluids()[handle];
        let finite = fluid
            .positions
            .iter()
            .all(|p| p.coords.iter().all(|c| c.is_finite()));
        rows.push(Row {
            code: "salva3d 0.9 (CPU, one thread)".into(),
            settings: format!(
                "DFSPH (cubic spline), XSPH viscosity 0.5, {wall_count} boundary particles on the walls, {label}, h = {} m, f32{}",
                radius * smoothing_factor * 2.0,
                if finite { "" } else { "; the state went non-finite" }
            ),
            particles: n,
            steps: substeps,
            simulated,
            wall,
            front: fluid.positions.iter().map(|p| p.x).fold(0.0, f32::max),
            outside: outside(&scene, fluid.positions.iter().map(|p| [p.x, p.y, p.z])),
        });
    }

    let mut table = format!(
        "Dam break (scenes/dam_break.toml, {n} particles), {span} s simulated, one process:\n\n| code | settings | particles | steps | simulated (s) | farthest particle at the end (m) | outside the tank | wall (s) | wall per simulated second (s) | relative to wgsph |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n"
    );
    let base = wgsph_wall / rows[0].simulated.max(1e-9);
    for r in &rows {
        let per = r.wall / r.simulated.max(1e-9);
        table.push_str(&format!(
            "| {} | {} | {} | {} | {:.3} | {:.3} | {} | {:.2} | {:.1} | {:.2}x |\n",
            r.code,
            r.settings,
            r.particles,
            r.steps,
            r.simulated,
            r.front,
            r.outside,
            r.wall,
            per,
            per / base
        ));
    }
    print!("{table}");
    let out = std::path::Path::new("out/bench");
    std::fs::create_dir_all(out).unwrap();
    wgsph::export::write_text(&out.join("peer.md"), &table).unwrap();
}
