//! The command line: a thin shell over the library.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::commands;
use crate::commands::{
    bench::BenchArgs, check::CheckArgs, inspect::InspectArgs, run::RunArgs, slurm::SlurmArgs,
    study::StudyArgs, validate::ValidateArgs,
};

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
    /// Validate against Martin & Moyce (1952): surge front and residual column of a dam break;
    /// or (--case wavemaker) piston wavemaker flumes against Biesel's transfer function.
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
