//! What naming an effect adds to a step: the passes and buffers a scene's plan gains when one
//! table (or one method of it) is added to the default dam break with no optional effect. The
//! scene reference (docs/scene-reference.md) prints it under each table, so a reader sees what
//! an effect costs and that an effect a scene does not name costs nothing.

use std::path::Path;

use crate::scene::Scene;
use crate::sim::{SimOptions, Simulation};

/// The default dam break without its optional effects (viscosity, gravity).
fn base_table() -> toml::Table {
    let text = crate::bundled::file(Path::new(crate::bundled::DEFAULT_SCENE))
        .expect("the scene is bundled");
    let mut table: toml::Table = text.parse().expect("the bundled scene parses");
    table.remove("viscosity");
    table.remove("gravity");
    table
}

/// One table of each effect (or method) with the least it needs beside the base scene; a
/// table named here replaces the base's, but `time` is merged into it.
const EXAMPLES: &[(&str, Option<&str>, &str)] = &[
    ("pressure", Some("ideal_gas"), "[pressure]\nmethod = \"ideal_gas\"\nstiffness = 100.0\n"),
    ("pressure", Some("tait"), "[pressure]\nmethod = \"tait\"\nspeed_of_sound = 20.0\n"),
    (
        "pressure",
        Some("dfsph"),
        "[pressure]\nmethod = \"dfsph\"\n[particles]\nspacing = 0.0125\nkernel = \"wendland\"\n\
         kernel_radius_factor = 2.0\n[boundary]\nmethod = \"particles\"\nsampling = \"lattice\"\n",
    ),
    ("viscosity", Some("muller"), "[viscosity]\nmethod = \"muller\"\nmu = 0.5\n"),
    ("viscosity", Some("xsph"), "[viscosity]\nmethod = \"xsph\"\nepsilon = 0.05\n"),
    ("viscosity", Some("artificial"), "[viscosity]\nmethod = \"artificial\"\nalpha = 0.1\n"),
    ("surface_tension", Some("akinci"), "[surface_tension]\nmethod = \"akinci\"\ngamma = 2.0\n"),
    ("gravity", None, "[gravity]\nacceleration = [0.0, -9.81, 0.0]\n"),
    ("damping", None, "[damping]\nrate = 20.0\nuntil = 0.4\n"),
    (
        "gradient_correction",
        Some("particle"),
        "[gradient_correction]\nmethod = \"particle\"\n",
    ),
    (
        "gradient_correction",
        Some("symmetric"),
        "[gradient_correction]\nmethod = \"symmetric\"\n",
    ),
    ("boundary", Some("particles"), "[boundary]\nmethod = \"particles\"\n"),
    ("boundary", Some("dummy_particles"), "[boundary]\nmethod = \"dummy_particles\"\n"),
    ("time.adaptive", None, "[time.adaptive]\n"),
    (
        "probes",
        None,
        "[probes]\n[[probes.probe]]\nname = \"P\"\nkind = \"pressure\"\nposition = [0.05, 0.05, 0.075]\n",
    ),
];

fn scene_with(snippet: Option<&str>) -> crate::error::Result<Scene> {
    let mut table = base_table();
    if let Some(snippet) = snippet {
        let extra: toml::Table = snippet.parse().expect("an example table parses");
        for (key, value) in extra {
            match (table.get_mut(&key), value) {
                (Some(toml::Value::Table(time)), toml::Value::Table(more)) if key == "time" => {
                    time.extend(more)
                }
                (_, value) => {
                    table.insert(key, value);
                }
            }
        }
    }
    let text = toml::to_string(&table).expect("a table serialises");
    Scene::from_toml(&text, Path::new("dam_break.toml"))
}

/// A pass's name and what it applies.
type PlannedWork = (&'static str, Vec<String>);

/// What the plan of `scene` holds: its passes and its buffers (name, bytes).
fn plan_of(scene: &Scene) -> (Vec<PlannedWork>, Vec<(&'static str, u64)>) {
    let particles = scene.fluid_particle_count();
    let plan = Simulation::plan(scene, particles, SimOptions::default());
    let passes = plan
        .passes
        .iter()
        .map(|p| (p.kind.name(), p.applies.clone()))
        .collect();
    let buffers = plan
        .buffers
        .buffers()
        .into_iter()
        .map(|b| (b.name, b.bytes))
        .collect();
    (passes, buffers)
}

/// The note docs/scene-reference.md prints under `table` (and `method`): what the step gains
/// and loses against the base scene; None for a table with no example.
pub fn note(table: &str, method: Option<&str>) -> Option<String> {
    let (_, _, snippet) = EXAMPLES
        .iter()
        .find(|(t, m, _)| *t == table && *m == method)?;
    let base = scene_with(None).expect("the base scene validates");
    let scene = scene_with(Some(snippet)).unwrap_or_else(|e| panic!("{table} example: {e}"));
    let (base_passes, base_buffers) = plan_of(&base);
    let (passes, buffers) = plan_of(&scene);
    let named =
        |passes: &[PlannedWork], name: &str| passes.iter().find(|(n, _)| *n == name).cloned();
    // The names of the passes of `of` that `keep` holds to, as the note quotes them.
    let names = |of: &[PlannedWork], keep: &dyn Fn(&PlannedWork) -> bool| -> Vec<String> {
        of.iter()
            .filter(|work| keep(work))
            .map(|(p, _)| format!("`{p}`"))
            .collect()
    };
    let added = names(&passes, &|(p, _)| named(&base_passes, p).is_none());
    let changed = names(&passes, &|(p, applies)| {
        named(&base_passes, p).is_some_and(|(_, a)| a != *applies)
    });
    let removed = names(&base_passes, &|(p, _)| named(&passes, p).is_none());
    let new_buffers: Vec<String> = buffers
        .iter()
        .filter(|(name, _)| !base_buffers.iter().any(|(n, _)| n == name))
        .map(|(name, bytes)| format!("{name} ({})", byte_text(*bytes)))
        .collect();
    let list = |items: &[String]| {
        if items.is_empty() {
            "none".to_string()
        } else {
            items.join(", ")
        }
    };
    let mut text = format!(
        "What it adds to the default dam break without it ({} particles; `wgsph run --plan` \
         shows any scene's): passes {}; passes compiled with it {}; buffers {}",
        scene.fluid_particle_count(),
        list(&added),
        list(&changed),
        list(&new_buffers)
    );
    if !removed.is_empty() {
        text.push_str(&format!("; passes it replaces: {}", removed.join(", ")));
    }
    text.push('.');
    Some(text)
}

fn byte_text(bytes: u64) -> String {
    match bytes {
        b if b >= 1 << 20 => format!("{:.1} MiB", b as f64 / (1 << 20) as f64),
        b if b >= 1 << 10 => format!("{:.1} KiB", b as f64 / 1024.0),
        b => format!("{b} B"),
    }
}
