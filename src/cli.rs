//! The command line: a thin shell over the library.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, Parser, Subcommand};

use crate::commands;
use crate::golden::Tolerance;

#[derive(Debug, Parser)]
#[command(
    name = "wgsph",
    version,
    about = "Headless SPH fluid simulation and rendering on the GPU"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate a scene and write PNG frames, a GIF, VTK (.vtu + .pvd) and PLY files.
    Run(RunArgs),
    /// Render a scene's frames and compare them with golden images (exit 1 on a mismatch).
    Check(CheckArgs),
    /// Validate against Martin & Moyce (1952): surge front and residual column of a dam break.
    Validate(ValidateArgs),
    /// Print the GPU adapter, backend and limits.
    Info,
    /// Sweep settings against error measures: what accuracy costs in wall time (CSV, table, plots).
    Study(StudyArgs),
    /// Summarise a written .vtu state: density, speed, energy and (with --scene) wall contact.
    Inspect(InspectArgs),
    /// Measure simulation throughput (particle-steps/s), grid search against all-pairs.
    Bench(BenchArgs),
    /// Write (and with --submit, submit) a Slurm job array that runs a study's runs as tasks,
    /// and a job after it that collects them.
    Slurm(SlurmArgs),
}

#[derive(Debug, Args)]
pub struct SlurmArgs {
    /// The study definition (TOML) [default: the bundled scenes/studies/default.toml].
    pub study: Option<PathBuf>,
    /// Each task's quick sweep (as `wgsph study --quick`).
    #[arg(long)]
    pub quick: bool,
    /// The study's output folder, on storage every node sees: runs/, the CSV, table and plots,
    /// and slurm/ with the scripts and logs.
    #[arg(long)]
    pub out: PathBuf,
    /// The partition to run in [default: the cluster's].
    #[arg(long)]
    pub partition: Option<String>,
    /// GPUs each task asks for (0: no GPU request, e.g. for a CPU-only Vulkan driver).
    #[arg(long, default_value_t = 1)]
    pub gpus_per_task: u32,
    /// Each task's time limit, in Slurm's format (e.g. 30:00 or 2:00:00).
    #[arg(long)]
    pub time: Option<String>,
    /// At most this many tasks at once (the array's `%N`).
    #[arg(long)]
    pub max_parallel: Option<u32>,
    /// Submit the array and the collect job with sbatch, and print their job ids.
    #[arg(long)]
    pub submit: bool,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scene file (TOML); without one the bundled default dam break runs.
    pub scene: Option<PathBuf>,
    /// Output folder [default: out/<scene name>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write exactly N output frames (frame 0 is the initial state); sets the duration.
    #[arg(long, value_name = "N")]
    pub frames: Option<u32>,
    /// Image size, e.g. 800x600.
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// Outputs to write, overriding the scene's [output] table: any of png,gif,vtk,ply,surface or none.
    #[arg(long, value_delimiter = ',', value_name = "LIST")]
    pub outputs: Option<Vec<String>>,
    /// Do not write PNG frames.
    #[arg(long)]
    pub no_png: bool,
    /// Do not write the GIF.
    #[arg(long)]
    pub no_gif: bool,
    /// Do not write VTK files.
    #[arg(long)]
    pub no_vtk: bool,
    /// Do not write PLY files.
    #[arg(long)]
    pub no_ply: bool,
    /// Hide the progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Print the step's plan (its passes, the effects each applies, its buffers) and exit
    /// without simulating.
    #[arg(long)]
    pub plan: bool,
    /// Go on from the restart file in the output folder (restart.bin) of an interrupted run,
    /// with the same scene, options and build.
    #[arg(long, conflicts_with = "overwrite")]
    pub resume: bool,
    /// Start afresh in an output folder that holds an unfinished run, deleting its restart
    /// file (a fresh run refuses to).
    #[arg(long)]
    pub overwrite: bool,
    /// Allow a run longer than the sane bounds (10,000,000 frames or 1,000,000,000 steps).
    #[arg(long)]
    pub allow_long_run: bool,
    /// Write the restart file after every N frames, overriding [output] restart_interval
    /// (0: never).
    #[arg(long, value_name = "N")]
    pub restart_interval: Option<u32>,
}

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Folder of golden images frame_00000.png, frame_00001.png, ...
    #[arg(long, value_name = "DIR")]
    pub golden: PathBuf,
    /// Check exactly N frames (frame 0 is the initial state); sets the duration.
    #[arg(long, value_name = "N")]
    pub frames: Option<u32>,
    /// Image size, e.g. 160x90.
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// (Re)write the golden images from this run instead of comparing.
    #[arg(long)]
    pub bless: bool,
    /// A pixel differs when a channel is off by more than this (0-255).
    #[arg(long, default_value_t = Tolerance::default().pixel_threshold)]
    pub pixel_threshold: u8,
    /// A frame fails when more than this percentage of its pixels differ.
    #[arg(long, default_value_t = 100.0 * Tolerance::default().max_differing_fraction)]
    pub max_differing_percent: f64,
    /// Hide the progress bar.
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// The dam-break scene; its first fluid block is the column [default: the bundled
    /// scenes/martin_moyce.toml].
    pub scene: Option<PathBuf>,
    /// Measured front positions, T,Z [default: the bundled Martin & Moyce (1952) fronts,
    /// validation/martin_moyce_1952_front_n2_2.csv].
    #[arg(long)]
    pub data: Option<PathBuf>,
    /// Where the CSV, table and plot go.
    #[arg(long, default_value = "out/validation")]
    pub out: PathBuf,
}

#[derive(Debug, Args)]
pub struct StudyArgs {
    /// The study definition (TOML) [default: the bundled scenes/studies/default.toml, with the
    /// scenes and data it names].
    pub study: Option<PathBuf>,
    /// Run each case's `quick` sweep and duration: a few minutes on a software GPU.
    #[arg(long)]
    pub quick: bool,
    /// Where the CSV, table and plots go (and, with --only or --shard, each run's folder).
    #[arg(long, default_value = "out/study")]
    pub out: PathBuf,
    /// Print the study's runs, one a line: index and key, then exit.
    #[arg(long)]
    pub list: bool,
    /// Run only these runs (indices from --list), each into OUT/runs/KEY/; a run already
    /// there is skipped.
    #[arg(long, value_delimiter = ',', value_name = "I,J,...")]
    pub only: Option<Vec<usize>>,
    /// Run the runs whose index modulo N is K (K from 0), as --only does.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Merge the runs' results in DIR (written by --only / --shard) into the CSV, table and
    /// plots, in DIR; names any run still missing.
    #[arg(long, value_name = "DIR")]
    pub collect: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct InspectArgs {
    /// A .vtu file written by `wgsph run`.
    pub file: PathBuf,
    /// The scene it came from: adds density over rho0 and the fraction of particles at walls.
    #[arg(long)]
    pub scene: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Scene files to measure [default: the bundled dam break].
    pub scenes: Vec<PathBuf>,
    /// Timed steps per measurement.
    #[arg(long, default_value_t = 100)]
    pub steps: u32,
    /// Untimed warm-up steps before each measurement.
    #[arg(long, default_value_t = 5)]
    pub warmup: u32,
    /// Also measure the all-pairs neighbour search (the paper's ablation).
    #[arg(long)]
    pub all_pairs: bool,
    /// Steps for the all-pairs measurement [default: --steps].
    #[arg(long)]
    pub all_pairs_steps: Option<u32>,
    /// Also measure the grid search without the per-cell id order (the cost of determinism).
    #[arg(long)]
    pub arbitrary_order: bool,
    /// Also measure a grid of half-kernel-radius cells (125 searched, ~42% less volume).
    #[arg(long)]
    pub half_cells: bool,
    /// Also measure density's other walk over the cells: the per-particle walk on a CPU
    /// adapter, the shared walk on a GPU (the same results, another time).
    #[arg(long)]
    pub other_walk: bool,
    /// Instead of throughput, time each pass of the plan for the scene and for variants of its
    /// effects (viscosity methods, no viscosity, no gravity): the cost of each effect.
    #[arg(long)]
    pub per_pass: bool,
    /// Instead, step each scene frame by frame as `wgsph run` does (no outputs) and time every
    /// compute pass with GPU timestamps: where a real run's time goes, DFSPH's iterations
    /// included.
    #[arg(long)]
    pub profile: bool,
    /// With --profile: only the first N output frames (frame 0 is the initial state).
    #[arg(long, value_name = "N", requires = "profile")]
    pub frames: Option<u32>,
    /// Instead, the dam break (or the one scene given) scaled to each particle count in the same
    /// tank, e.g. 10000,40000: whole-step and per-pass throughput, bytes per particle, a plot.
    #[arg(long, value_delimiter = ',', value_name = "N,N,...")]
    pub sizes: Option<Vec<u64>>,
    /// Instead, time one rendered frame of each scene's initial state in each style (particles,
    /// surface), read-back included.
    #[arg(long)]
    pub render: bool,
    /// Instead, time the surface mesh ([output] surface) of each scene's initial state, or with
    /// --sizes of the dam break scaled to each count (CPU only).
    #[arg(long)]
    pub surface: bool,
    /// Instead, the per-frame cost of each output (read-back, render, PNG, GIF, VTK, PLY) of
    /// each scene's initial state.
    #[arg(long)]
    pub outputs: bool,
    /// With --outputs: also run each scene for N frames of one step each with every output,
    /// with none, and the outputs alone (do the outputs overlap the steps?).
    #[arg(long, value_name = "N")]
    pub overlap: Option<u32>,
    /// Where --sizes writes its CSV, table and plot.
    #[arg(long, default_value = "out/bench")]
    pub out: PathBuf,
}

pub fn main() -> ExitCode {
    // Rust ignores SIGPIPE, so a print to a closed pipe (`wgsph info | head -1`) would panic;
    // the default ends the process quietly (status 141), as other command-line tools do.
    // SAFETY: restoring a signal's default disposition, before any thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // Mesa's Vulkan loader prints an alarming "error:" line when this is unset; any writable
    // folder silences it. Set before any thread exists.
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    let cli = Cli::parse();
    match execute(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            match e.downcast_ref::<crate::error::Error>() {
                Some(
                    crate::error::Error::Interrupted { signal, .. }
                    | crate::error::Error::InterruptedDuringFrame { signal, .. },
                ) => ExitCode::from(crate::run::interrupt::exit_status(signal)),
                _ => ExitCode::FAILURE,
            }
        }
    }
}

pub fn execute(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Run(args) => commands::run::execute(args),
        Command::Check(args) => commands::check::execute(args),
        Command::Validate(args) => commands::validate::execute(args),
        Command::Info => commands::info::execute(),
        Command::Inspect(args) => commands::inspect::execute(args),
        Command::Study(args) => commands::study::execute(args),
        Command::Bench(args) => commands::bench::execute(args),
        Command::Slurm(args) => commands::slurm::execute(args),
    }
}

/// Parses `WxH`.
pub fn parse_size(text: &str) -> anyhow::Result<(u32, u32)> {
    let parse = || -> Option<(u32, u32)> {
        let (w, h) = text.split_once(['x', 'X'])?;
        Some((w.trim().parse().ok()?, h.trim().parse().ok()?))
    };
    parse().with_context(|| format!("--size must look like 800x600, got {text:?}"))
}
