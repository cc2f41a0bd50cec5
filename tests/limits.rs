//! Every buffer of a plan is checked against the adapter's limits before allocation, and the
//! error names the largest buffer over the limit and what would fit (no GPU needed: the limits
//! are given).

mod common;

use wgsph::sim::boundary::boundary_samples;
use wgsph::sim::data::check_layout;
use wgsph::sim::layout::BufferLayout;
use wgsph::SimOptions;

fn limits(bytes: u64) -> wgpu::Limits {
    wgpu::Limits {
        max_storage_buffer_binding_size: bytes,
        max_buffer_size: bytes,
        ..wgpu::Limits::default()
    }
}

#[test]
fn the_largest_buffer_over_the_limit_is_named_with_what_would_fit() {
    // Dummy walls: the wall samples' state is a buffer that does not grow with the fluid.
    let scene = common::load_scene("scenes/martin_moyce.toml");
    let grid = SimOptions::default().grid(&scene);
    let samples = boundary_samples(&scene, grid).unwrap().samples.len();
    let particles = scene.fluid_particle_count();
    let size = |particles: u64, name: &str| {
        BufferLayout::new(&scene, particles, grid, samples)
            .buffers()
            .iter()
            .find(|b| b.name == name)
            .unwrap()
            .bytes
    };
    // With a few particles the wall state is the largest buffer.
    let few = 16;
    let wall_bytes = size(few, "wall state");
    assert!(wall_bytes > size(few, "step neighbours") && wall_bytes > size(few, "particles"));
    check_layout(&limits(wall_bytes), &scene, few, grid, samples).unwrap();
    let error = check_layout(&limits(wall_bytes - 1), &scene, few, grid, samples)
        .unwrap_err()
        .to_string();
    assert!(error.contains("the wall state buffer"), "{error}");
    assert!(
        error.contains("does not shrink with fewer particles"),
        "{error}"
    );

    // With the scene's fluid the step's neighbour list is the largest, and the largest over
    // the limit is named with the count that fits. Without wall samples, so only buffers that
    // grow with the fluid can be over the limit.
    let dry = &scene;
    let list_bytes = size(particles, "step neighbours");
    assert!(list_bytes > size(particles, "particles"));
    check_layout(&limits(list_bytes), dry, particles, grid, 0).unwrap();
    let limit = list_bytes / 2;
    let error = check_layout(&limits(limit), dry, particles, grid, 0)
        .unwrap_err()
        .to_string();
    assert!(error.contains("the step neighbours buffer"), "{error}");
    let fits: u64 = error
        .split(" particles fit")
        .next()
        .and_then(|before| before.rsplit(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no count in: {error}"));
    check_layout(&limits(limit), dry, fits, grid, 0).unwrap();
    assert!(check_layout(&limits(limit), dry, fits + 1, grid, 0).is_err());

    // The boundary samples are also a texture: more rows than the adapter's largest 2D texture
    // is an error that names them.
    let rows = samples.div_ceil(wgsph::sim::layout::NEIGHBOUR_TEXTURE_WIDTH as usize) as u32;
    let texture_limits = |rows| wgpu::Limits {
        max_texture_dimension_2d: rows,
        ..limits(u64::MAX / 4)
    };
    check_layout(&texture_limits(rows), &scene, few, grid, samples).unwrap();
    let error = check_layout(&texture_limits(rows - 1), &scene, few, grid, samples)
        .unwrap_err()
        .to_string();
    assert!(error.contains("boundary samples"), "{error}");
}
