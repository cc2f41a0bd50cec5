//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use wgsph::{GpuContext, Particle, Scene};

/// The GPU, or a failure that says how to get one. GPU tests never skip silently.
pub fn gpu() -> GpuContext {
    GpuContext::new().unwrap_or_else(|e| {
        panic!(
            "no GPU adapter for the GPU tests: {e}\n\
             install Mesa's software Vulkan driver: apt-get install -y mesa-vulkan-drivers libvulkan1"
        )
    })
}

pub fn scene_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(name)
}

pub fn load_scene(name: &str) -> Scene {
    Scene::load(&scene_path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The seed randomised tests use unless WGSPH_SEED says otherwise.
pub const FIXED_SEED: u64 = 0x5eed_2026;

/// A small deterministic generator (xorshift64*); tests print the seed they used.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.max(1))
    }

    /// The seed of a randomised test: `FIXED_SEED`, so that every run (CI's included) tests
    /// the same case; `WGSPH_SEED=<n>` picks another, `WGSPH_SEED=random` a fresh one from the
    /// clock, to search for failing cases locally.
    pub fn seed_from_env() -> u64 {
        match std::env::var("WGSPH_SEED").ok().as_deref() {
            None | Some("") => FIXED_SEED,
            Some("random") => std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_nanos() as u64)
                .unwrap_or(1),
            Some(text) => text
                .parse()
                .unwrap_or_else(|_| panic!("WGSPH_SEED={text}: give a number or \"random\"")),
        }
    }

    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        let unit = (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32;
        lo + (hi - lo) * unit
    }
}

/// Particles at uniformly random positions in `[lo, hi)` per axis, at rest.
pub fn random_particles(rng: &mut Rng, n: usize, lo: [f32; 3], hi: [f32; 3]) -> Vec<Particle> {
    (0..n)
        .map(|i| {
            let p = [0, 1, 2].map(|a| rng.range(lo[a], hi[a]));
            Particle::new(i as u32, p, [0.0; 3])
        })
        .collect()
}

pub fn assert_finite_and_inside(scene: &Scene, particles: &[Particle]) {
    for p in particles {
        let finite = p.position.iter().chain(&p.velocity).all(|v| v.is_finite())
            && p.density.is_finite()
            && p.pressure.is_finite();
        assert!(finite, "particle {} is not finite: {p:?}", p.id);
        for a in 0..3 {
            assert!(
                p.position[a] >= scene.domain.min[a] && p.position[a] <= scene.domain.max[a],
                "particle {} left the box on axis {a}: {p:?}",
                p.id
            );
        }
    }
}

/// Every id 0..n exactly once.
pub fn assert_ids_complete(particles: &[Particle], n: usize) {
    let mut seen = vec![false; n];
    for p in particles {
        assert!((p.id as usize) < n, "unknown id {}", p.id);
        assert!(!seen[p.id as usize], "id {} appears twice", p.id);
        seen[p.id as usize] = true;
    }
    assert!(seen.iter().all(|&s| s), "some particles were lost");
}

/// The points of a `.vtu` file, read through vtkio (x, y, z per point).
pub fn vtu_points(path: &Path) -> Vec<f32> {
    use vtkio::model::{DataSet, IOBuffer, Vtk};
    let vtk = Vtk::import(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!("{} is not an unstructured grid", path.display())
    };
    let piece = pieces[0].load_piece_data(None).unwrap();
    match piece.points {
        IOBuffer::F32(v) => v,
        other => panic!("points should be Float32, got {:?}", other.scalar_type()),
    }
}

/// Runs the `wgsph` binary with `args` and waits for it (Mesa's runtime-folder warning
/// silenced).
pub fn wgsph(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_wgsph"))
        .args(args)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("run wgsph")
}

/// `[gradient_correction]` with `method` (`particle` or `symmetric`) and its default threshold.
#[allow(dead_code)]
pub fn gradient_correction(method: &str) -> wgsph::scene::GradientCorrection {
    toml::from_str(&format!("method = \"{method}\"")).expect("a gradient correction method")
}

/// `wgsph run --quiet --frames FRAMES --outputs OUTPUTS --out OUT SCENE`, which must succeed.
pub fn run_outputs(scene: &str, frames: u32, outputs: &str, out: &Path) {
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_wgsph"))
        .args([
            "run",
            "--quiet",
            "--frames",
            &frames.to_string(),
            "--outputs",
            outputs,
        ])
        .arg("--out")
        .arg(out)
        .arg(scene_path(scene))
        .status()
        .unwrap();
    assert!(status.success(), "wgsph run {scene} failed");
}

/// Runs a Python check under `tests/` with the real readers (WGSPH_PYTHON, as README's test
/// command sets it) and fails the test with its report unless it passes.
pub fn python_check(script: &str, args: &[String]) {
    let python = std::env::var("WGSPH_PYTHON").unwrap_or_else(|_| "python3".to_string());
    let readers = std::process::Command::new(&python)
        .args(["-c", "import vtk, plyfile"])
        .output();
    if !readers.is_ok_and(|out| out.status.success()) {
        panic!(
            "{python} cannot import vtk and plyfile; run the README's test command \
             (scripts/test.sh sets up .venv), or `pip install vtk plyfile`"
        );
    }
    let check = std::process::Command::new(&python)
        .arg(scene_path(&format!("tests/{script}")))
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("{python}: {e}"));
    let report = format!(
        "{}{}",
        String::from_utf8_lossy(&check.stdout),
        String::from_utf8_lossy(&check.stderr)
    );
    println!("{report}");
    assert!(check.status.success(), "{script} failed:\n{report}");
}

/// Waits until `file` exists, failing if `child` ends first or ten minutes pass.
pub fn wait_for_file(child: &mut std::process::Child, file: &Path) {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(600);
    while !file.exists() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before {} was written",
            file.display()
        );
        assert!(
            std::time::Instant::now() < deadline,
            "{} never appeared",
            file.display()
        );
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
}

/// A scene run frame by frame to its end: the largest drift of its total energy from the
/// start (a fraction of it), the guard events, and the first and last states' energies.
pub struct EnergyRun {
    pub drift: f64,
    pub guard_events: u64,
    pub initial: f64,
    /// The last frame's kinetic energy, J/kg as `total_energy` counts it.
    pub final_kinetic: f64,
}

pub fn energy_run(scene: &Scene) -> EnergyRun {
    use wgsph::measure::validation::energy::{kinetic_and_potential, total_energy};
    let ctx = gpu();
    let mut stepper = wgsph::run::FrameStepper::new(&ctx, scene).unwrap();
    let initial = total_energy(scene, &stepper.sim.read_particles(&ctx).unwrap());
    let mut drift = 0.0f64;
    while stepper.advance(&ctx, scene).unwrap().is_some() {
        let e = total_energy(scene, &stepper.sim.read_particles(&ctx).unwrap());
        drift = drift.max((e - initial).abs() / initial);
    }
    let (final_kinetic, _) =
        kinetic_and_potential(scene, &stepper.sim.read_particles(&ctx).unwrap());
    EnergyRun {
        drift,
        guard_events: stepper.guard_events,
        initial,
        final_kinetic,
    }
}
