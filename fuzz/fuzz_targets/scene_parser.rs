//! Any bytes as a scene file: parsing, validation, the run-length check and the plan must
//! answer with a scene or an error, never a panic, an abort or a hang.
#![no_main]

use libfuzzer_sys::fuzz_target;
use wgsph::sim::{SimOptions, Simulation};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(scene) = wgsph::Scene::from_toml(text, std::path::Path::new("fuzz.toml")) else {
        return;
    };
    let _ = scene.check_run_length();
    let particles = scene.fluid_particle_count();
    assert!(particles > 0, "validation let through a scene without fluid");
    let _ = Simulation::plan(&scene, particles, SimOptions::default()).to_string();
});
