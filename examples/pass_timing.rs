use std::time::Instant;
use wgsph::*;
fn main() {
    let ctx = GpuContext::new().unwrap();
    let scene = Scene::default_scene();
    let mut sim = Simulation::new(&ctx, &scene, NeighbourSearch::Grid).unwrap();
    sim.step(&ctx, 5);
    ctx.wait_idle();
    let n = 20;
    let time = |name: &str, f: &dyn Fn(&mut wgpu::CommandEncoder)| {
        let t = Instant::now();
        sim.run_recorded(&ctx, |e| for _ in 0..n { f(e) });
        println!("{name}: {:.2} ms", t.elapsed().as_secs_f64() * 1000.0 / n as f64);
    };
    time("sort", &|e| sim.record_sort(e));
    time("density", &|e| sim.record_density(e));
    time("forces", &|e| sim.record_forces(e));
    time("integrate", &|e| sim.record_integrate(e));
    let _ = &mut sim;
}
