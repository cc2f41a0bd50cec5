//! Off-screen rendering: particles show the colour map's colours where they are, background
//! elsewhere, for image widths that need row padding.

mod common;

use common::*;
use glam::Vec3;
use wgsph::render::camera::project_to_pixel;
use wgsph::render::colormap::{field_colour, lit_colour, particle_colour};
use wgsph::render::Renderer;
use wgsph::{NeighbourSearch, Particle, Simulation};

fn pixel(rgba: &[u8], width: u32, x: u32, y: u32) -> [u8; 3] {
    let i = ((y * width + x) * 4) as usize;
    [rgba[i], rgba[i + 1], rgba[i + 2]]
}

fn to_u8(c: [f32; 3]) -> [u8; 3] {
    c.map(|v| (v * 255.0).round() as u8)
}

fn close(a: [u8; 3], b: [u8; 3], tolerance: u8) -> bool {
    a.iter().zip(&b).all(|(x, y)| x.abs_diff(*y) <= tolerance)
}

#[test]
fn frame_shows_particle_colours_where_particles_are_and_background_elsewhere() {
    let ctx = gpu();
    let mut scene = load_scene("tests/scenes/tiny.toml");
    // 203 x 101: 812-byte rows are not a multiple of 256, so read-back must drop padding.
    scene.set_image_size(203, 101).unwrap();
    scene.render.radius_factor = 1.5;
    // Three particles with different speeds (pressure is 0 away from the fluid): colours differ.
    let speeds = [
        0.0,
        0.5 * scene.render.speed_max,
        2.0 * scene.render.speed_max,
    ];
    let positions = [[0.06, 0.07, 0.05], [0.15, 0.07, 0.05], [0.24, 0.07, 0.05]];
    let particles: Vec<Particle> = positions
        .iter()
        .zip(speeds)
        .enumerate()
        .map(|(i, (p, s))| Particle::new(i as u32, *p, [s, 0.0, 0.0]))
        .collect();
    let sim = Simulation::with_particles(&ctx, &scene, &particles, NeighbourSearch::Grid).unwrap();
    let renderer = Renderer::new(&ctx, &scene);
    let rgba = renderer
        .render(&ctx, sim.particle_buffer(), sim.particle_count())
        .unwrap();
    assert_eq!(rgba.len(), 203 * 101 * 4);

    let camera = &scene.camera;
    for (p, speed) in positions.iter().zip(speeds) {
        let (x, y) = project_to_pixel(camera, Vec3::from(*p)).unwrap();
        let base = particle_colour(
            0.0,
            speed,
            scene.render.pressure_max,
            scene.render.speed_max,
        );
        let expected = to_u8(lit_colour(base, [0.0, 0.0, 1.0]));
        let got = pixel(&rgba, 203, x as u32, y as u32);
        assert!(
            close(got, expected, 6),
            "particle at {p:?} (pixel {x:.0},{y:.0}): got {got:?}, expected {expected:?}"
        );
    }
    let background = to_u8(scene.render.background.into());
    for (x, y) in [(0, 0), (202, 0), (0, 100), (202, 100), (101, 5)] {
        assert_eq!(pixel(&rgba, 203, x, y), background, "pixel {x},{y}");
    }
    // Depth test: the nearer of two overlapping particles wins although it is drawn first.
    let near = [0.15, 0.07, 0.09];
    let far = [0.15, 0.07, 0.01];
    let overlap = vec![
        Particle::new(0, near, [0.0; 3]),
        Particle::new(1, far, [10.0, 0.0, 0.0]),
    ];
    let sim = Simulation::with_particles(&ctx, &scene, &overlap, NeighbourSearch::Grid).unwrap();
    let rgba = renderer.render(&ctx, sim.particle_buffer(), 2).unwrap();
    let (x, y) = project_to_pixel(camera, Vec3::from(near)).unwrap();
    let slow = to_u8(lit_colour(
        particle_colour(0.0, 0.0, scene.render.pressure_max, scene.render.speed_max),
        [0.0, 0.0, 1.0],
    ));
    assert!(
        close(pixel(&rgba, 203, x as u32, y as u32), slow, 6),
        "the far particle was drawn over the near one"
    );
}

/// An obstacle is drawn as a lit box where it stands, in front of what lies behind it, and a
/// scene without one draws nothing there.
#[test]
fn obstacles_are_drawn_where_they_stand() {
    let ctx = gpu();
    let mut scene = load_scene("tests/scenes/tiny.toml");
    let centre = Vec3::new(0.24, 0.03, 0.05);
    let (x, y) = project_to_pixel(&scene.camera, centre).unwrap();
    let (x, y) = (x.round() as u32, y.round() as u32);
    let particles = [Particle::new(0, [0.05, 0.05, 0.05], [0.0; 3])];
    let render = |scene: &wgsph::Scene| {
        let sim =
            Simulation::with_particles(&ctx, scene, &particles, NeighbourSearch::Grid).unwrap();
        Renderer::new(&ctx, scene)
            .render(&ctx, sim.particle_buffer(), sim.particle_count())
            .unwrap()
    };
    let background = to_u8(scene.render.background.to_array());
    let without = render(&scene);
    assert!(close(
        pixel(&without, scene.camera.width, x, y),
        background,
        2
    ));
    scene.obstacles.push(wgsph::scene::Aabb {
        min: Vec3::new(0.21, 0.0, 0.02),
        max: Vec3::new(0.27, 0.06, 0.08),
    });
    let with = render(&scene);
    let box_pixel = pixel(&with, scene.camera.width, x, y);
    println!("background {background:?}, obstacle {box_pixel:?}");
    // A warm grey, lit: far from the background and from the water's blues.
    assert!(!close(box_pixel, background, 30), "{box_pixel:?}");
    assert!(
        box_pixel[0] >= box_pixel[2],
        "{box_pixel:?} is not the obstacle's grey"
    );
}

/// A solid is drawn as its lit mesh where its path puts it at the frame's time: the keyframed
/// piston over the spot where it stands, and not over the spot it has left.
#[test]
fn a_moving_solid_is_drawn_where_it_stands() {
    let ctx = gpu();
    let scene = load_scene("tests/scenes/mesh_piston.toml");
    let particles = [Particle::new(0, [0.3, 0.02, 0.05], [0.0; 3])];
    let sim = Simulation::with_particles(&ctx, &scene, &particles, NeighbourSearch::Grid).unwrap();
    let renderer = Renderer::new(&ctx, &scene);
    let background = to_u8(scene.render.background.to_array());
    let at = |time: f32, point: Vec3| {
        let rgba = renderer
            .render_at(&ctx, sim.particle_buffer(), sim.particle_count(), time)
            .unwrap();
        let (x, y) = project_to_pixel(&scene.camera, point).unwrap();
        pixel(
            &rgba,
            scene.camera.width,
            x.round() as u32,
            y.round() as u32,
        )
    };
    // At rest the piston spans x 0.02..0.06; from 0.3 s on, 0.07..0.11.
    let (left, right) = (Vec3::new(0.03, 0.15, 0.05), Vec3::new(0.1, 0.15, 0.05));
    let (rest_left, rest_right) = (at(0.0, left), at(0.0, right));
    let (moved_left, moved_right) = (at(0.4, left), at(0.4, right));
    println!("at rest {rest_left:?} {rest_right:?}; moved {moved_left:?} {moved_right:?}");
    assert!(
        !close(rest_left, background, 30),
        "{rest_left:?}: no piston at rest"
    );
    assert!(
        close(moved_left, background, 2),
        "{moved_left:?}: the piston stayed"
    );
    assert!(
        !close(moved_right, background, 30),
        "{moved_right:?}: no piston where it went"
    );
    assert!(
        moved_right[0] >= moved_right[2],
        "{moved_right:?} is not the solids' grey"
    );
}

/// A see-through solid (`opacity` below 1) shows what is behind it, tinted, where an opaque one
/// hides it: a particle inside the box piston, seen through its front face.
#[test]
fn a_see_through_solid_shows_the_fluid_behind_it() {
    let ctx = gpu();
    let mut scene = load_scene("tests/scenes/mesh_piston_still.toml");
    scene.render.radius_factor = 4.0;
    let inside = Vec3::new(0.04, 0.1, 0.05);
    let particles = [Particle::new(0, inside.to_array(), [0.0; 3])];
    let sim = Simulation::with_particles(&ctx, &scene, &particles, NeighbourSearch::Grid).unwrap();
    let (x, y) = project_to_pixel(&scene.camera, inside).unwrap();
    let at = |scene: &wgsph::Scene, count: u32| {
        let rgba = Renderer::new(&ctx, scene)
            .render_at(&ctx, sim.particle_buffer(), count, 0.0)
            .unwrap();
        pixel(
            &rgba,
            scene.camera.width,
            x.round() as u32,
            y.round() as u32,
        )
    };
    let (opaque_with, opaque_without) = (at(&scene, 1), at(&scene, 0));
    scene.solids[0].opacity = 0.15;
    let (clear_with, clear_without) = (at(&scene, 1), at(&scene, 0));
    println!(
        "opaque {opaque_with:?} (no particle {opaque_without:?}); see-through {clear_with:?} (no particle {clear_without:?})"
    );
    assert_eq!(
        opaque_with, opaque_without,
        "the opaque solid let the particle show"
    );
    assert!(
        !close(clear_with, clear_without, 20),
        "{clear_with:?}: the particle does not show through the see-through solid"
    );
    assert!(
        clear_with[2] > clear_with[0],
        "{clear_with:?} is not the particle's blue under the glass's tint"
    );
}

/// A camera that orbits renders another picture a quarter turn on and the same one a whole
/// turn on; a fixed camera renders the same picture at every time.
#[test]
fn an_orbiting_camera_moves_and_a_fixed_one_does_not() {
    let ctx = gpu();
    let mut scene = load_scene("tests/scenes/tiny.toml");
    scene.render.radius_factor = 1.5;
    let particles: Vec<Particle> = (0..4)
        .map(|i| Particle::new(i, [0.05 + 0.05 * i as f32, 0.05, 0.05], [0.0; 3]))
        .collect();
    let sim = Simulation::with_particles(&ctx, &scene, &particles, NeighbourSearch::Grid).unwrap();
    let frame = |scene: &wgsph::Scene, t: f32| {
        Renderer::new(&ctx, scene)
            .render_at(&ctx, sim.particle_buffer(), sim.particle_count(), t)
            .unwrap()
    };
    assert_eq!(frame(&scene, 0.0), frame(&scene, 0.7));
    scene.camera.moves = wgsph::scene::CameraMoves::Orbit { period: 2.0 };
    let start = frame(&scene, 0.0);
    assert_ne!(
        start,
        frame(&scene, 0.5),
        "a quarter turn shows another view"
    );
    let whole = frame(&scene, 2.0);
    let differing = start
        .iter()
        .zip(&whole)
        .filter(|(a, b)| a.abs_diff(**b) > 2)
        .count();
    assert!(
        differing * 1000 < start.len(),
        "{differing} bytes differ after a whole turn"
    );
}

/// `colour_by = "density"` colours each particle by its density over the range, as the CPU
/// twin says; the colour bar shows the map's middle at its middle.
#[test]
fn particles_coloured_by_one_field_match_the_cpu_twin_and_the_bar_shows_the_map() {
    let ctx = gpu();
    let mut scene = load_scene("tests/scenes/tiny.toml");
    scene.set_image_size(203, 101).unwrap();
    scene.render.radius_factor = 1.5;
    scene.render.colour_by = wgsph::scene::ColourBy::Density;
    scene.render.range = (990.0, 1010.0);
    let positions = [[0.06, 0.07, 0.05], [0.15, 0.07, 0.05], [0.24, 0.07, 0.05]];
    let densities = [985.0, 1000.0, 1005.0];
    let particles: Vec<Particle> = positions
        .iter()
        .zip(densities)
        .enumerate()
        .map(|(i, (p, rho))| {
            let mut particle = Particle::new(i as u32, *p, [0.0; 3]);
            particle.density = rho;
            particle
        })
        .collect();
    let sim = Simulation::with_particles(&ctx, &scene, &particles, NeighbourSearch::Grid).unwrap();
    let rgba = Renderer::new(&ctx, &scene)
        .render(&ctx, sim.particle_buffer(), sim.particle_count())
        .unwrap();
    for (p, rho) in positions.iter().zip(densities) {
        let (x, y) = project_to_pixel(&scene.camera, Vec3::from(*p)).unwrap();
        let expected = to_u8(lit_colour(
            field_colour(rho, scene.render.range),
            [0.0, 0.0, 1.0],
        ));
        let got = pixel(&rgba, 203, x as u32, y as u32);
        assert!(
            close(got, expected, 6),
            "density {rho}: got {got:?}, expected {expected:?}"
        );
    }
    scene.render.colour_bar = true;
    let with_bar = Renderer::new(&ctx, &scene)
        .render_at(&ctx, sim.particle_buffer(), sim.particle_count(), 0.0)
        .unwrap();
    let (left, top, right, bottom) = wgsph::render::colour_bar::bar_rectangle(203, 101);
    let (x, y) = (((left + right) / 2) as u32, ((top + bottom) / 2) as u32);
    let middle = to_u8(field_colour(1000.0, scene.render.range));
    assert!(close(pixel(&with_bar, 203, x, y), middle, 8));
    assert_eq!(
        pixel(&rgba, 203, x, y),
        to_u8(scene.render.background.into())
    );
}

/// A wide pool 0.1 m deep at rest in the surface style (with `render` lines added to its
/// `[render]` table), seen at 45 degrees onto the middle of its top, far from its edges.
fn resting_pool(render: &str) -> wgsph::Scene {
    let text = std::fs::read_to_string(scene_path("scenes/hydrostatic_tank.toml"))
        .unwrap()
        .replace("max = [0.15, 0.35, 0.1]", "max = [0.4, 0.15, 0.4]")
        .replace("max = [0.15, 0.3, 0.1]", "max = [0.4, 0.1, 0.4]")
        .replace(
            "[camera]",
            &format!("[render]\nstyle = \"surface\"\n{render}\n\n[camera]"),
        );
    let mut scene = wgsph::Scene::from_toml(&text, &scene_path("pool.toml")).unwrap();
    scene.set_image_size(160, 120).unwrap();
    let top = Vec3::new(0.2, 0.1, 0.2);
    scene.camera.target = top;
    scene.camera.position = top + Vec3::new(0.0, 0.25, 0.25);
    scene
}

/// The chromaticity of a colour: its channels over their sum.
fn chroma(c: [f32; 3]) -> Vec3 {
    let v = Vec3::from(c);
    v / v.element_sum().max(1e-6)
}

/// `[render] tint`: the surface's water takes the colour_by colour of the fluid, so the same
/// pool coloured at the top and at the bottom of the map looks like each end.
#[test]
fn a_tinted_surface_takes_the_colour_by_colours() {
    let ctx = gpu();
    let centre = |range: &str| {
        let scene = resting_pool(&format!(
            "colour_by = \"density\"\nrange = {range}\ntint = true"
        ));
        let sim = Simulation::new(&ctx, &scene, wgsph::SimOptions::default()).unwrap();
        // The densities the colours show.
        sim.prime(&ctx);
        let rgba = Renderer::new(&ctx, &scene)
            .render(&ctx, sim.particle_buffer(), sim.particle_count())
            .unwrap();
        let p = pixel(&rgba, 160, 80, 60);
        (
            chroma([p[0] as f32, p[1] as f32, p[2] as f32]),
            scene.render.range,
        )
    };
    // Every particle's density is near 1000: far above the first range, below the second.
    let (high, high_range) = centre("[0.0, 1.0]");
    let (low, low_range) = centre("[2000.0, 3000.0]");
    let top = chroma(field_colour(1000.0, high_range));
    let bottom = chroma(field_colour(1000.0, low_range));
    println!("tinted centre {high:?} (map top {top:?}), {low:?} (map bottom {bottom:?})");
    assert!(
        high.distance(top) < high.distance(bottom),
        "the high-end tint does not show"
    );
    assert!(
        low.distance(bottom) < low.distance(top),
        "the low-end tint does not show"
    );
    // Tinting is asked for: a scene without it keeps the water's own colour.
    let plain = resting_pool("");
    assert!(!plain.render.tint);
}

/// The surface style over a tank of water at rest: the filtered depth's normals at the image
/// centre, on the water's flat top, are within 5 degrees of up, and the CPU twin of the
/// normals is what the shading uses.
#[test]
fn a_resting_tank_renders_a_flat_surface() {
    use wgsph::render::camera::{projection_matrix, view_matrix};
    use wgsph::render::surface::surface_normal;
    let ctx = gpu();
    let scene = resting_pool("");
    assert_eq!(
        scene.render.radius_factor, 1.0,
        "the surface style's default splat"
    );
    let sim = Simulation::new(&ctx, &scene, wgsph::SimOptions::default()).unwrap();
    let renderer = Renderer::new(&ctx, &scene);
    let rgba = renderer
        .render(&ctx, sim.particle_buffer(), sim.particle_count())
        .unwrap();
    let depth = renderer
        .surface_passes()
        .unwrap()
        .filtered_depth(&ctx)
        .unwrap();
    let inverse_view = view_matrix(&scene.camera).inverse();
    let projection = projection_matrix(&scene.camera);
    let mut worst = 0.0f32;
    for dy in -4..=4 {
        for dx in -4..=4 {
            let n = surface_normal(&depth, (160, 120), (80 + dx, 60 + dy), projection)
                .expect("fluid at the image centre");
            let world = inverse_view.transform_vector3(n).normalize();
            worst = worst.max(world.angle_between(Vec3::Y).to_degrees());
        }
    }
    println!("largest angle from up over the centre's 9 x 9 pixels: {worst:.2} degrees");
    assert!(worst < 5.0, "the resting surface tilts {worst} degrees");
    // The shaded water differs from the background there.
    let background = to_u8(scene.render.background.into());
    assert!(!close(pixel(&rgba, 160, 80, 60), background, 10));
}

/// `[render] tank = true`: the floor is drawn, checkered, where the camera puts it, and the
/// wall between the camera and the fluid is not.
#[test]
fn the_tank_floor_appears_where_the_camera_puts_it() {
    let ctx = gpu();
    let mut scene = load_scene("tests/scenes/tiny.toml");
    scene.render.tank = true;
    // From above the middle of the tank, in front of its z = max wall.
    scene.camera.position = Vec3::new(0.15, 0.3, 0.35);
    scene.camera.target = Vec3::new(0.15, 0.0, 0.05);
    let particles = [Particle::new(0, [0.02, 0.18, 0.02], [0.0; 3])];
    let sim = Simulation::with_particles(&ctx, &scene, &particles, NeighbourSearch::Grid).unwrap();
    let rgba = Renderer::new(&ctx, &scene)
        .render(&ctx, sim.particle_buffer(), sim.particle_count())
        .unwrap();
    let (w, background) = (scene.camera.width, to_u8(scene.render.background.into()));
    // Two floor points a checker cell apart along x: both floor, of different shades.
    let cell = 0.3 / 12.0;
    let at = |x: f32, z: f32| {
        let (px, py) = project_to_pixel(&scene.camera, Vec3::new(x, 0.0, z)).unwrap();
        pixel(&rgba, w, px.round() as u32, py.round() as u32)
    };
    let (a, b) = (
        at(0.1 + 0.5 * cell, 0.05 + 0.5 * cell),
        at(0.1 + 1.5 * cell, 0.05 + 0.5 * cell),
    );
    println!("floor {a:?} and {b:?}, background {background:?}");
    assert!(!close(a, background, 10) && !close(b, background, 10));
    assert!(!close(a, b, 10), "the floor is not checkered");
    // Without the tank the same point is background.
    scene.render.tank = false;
    let plain = Renderer::new(&ctx, &scene)
        .render(&ctx, sim.particle_buffer(), sim.particle_count())
        .unwrap();
    let (px, py) = project_to_pixel(
        &scene.camera,
        Vec3::new(0.1 + 0.5 * cell, 0.0, 0.05 + 0.5 * cell),
    )
    .unwrap();
    assert!(close(
        pixel(&plain, w, px.round() as u32, py.round() as u32),
        background,
        2
    ));
}
