//! `wgsph inspect`: a written state in numbers (`validation::StateSummary`).

use std::path::PathBuf;

use crate::measure::validation::StateSummary;
use crate::scene::Scene;
use clap::Args;

#[derive(Debug, Args)]
pub struct InspectArgs {
    /// A .vtu file written by `wgsph run`.
    pub file: PathBuf,
    /// The scene it came from: adds density over rho0 and the fraction of particles at walls.
    #[arg(long)]
    pub scene: Option<PathBuf>,
}

pub fn execute(args: InspectArgs) -> anyhow::Result<()> {
    let particles = crate::export::vtk::read_vtu(&args.file)?;
    let scene = args.scene.as_deref().map(Scene::load).transpose()?;
    println!("file             {}", args.file.display());
    println!("{}", StateSummary::measure(&particles, scene.as_ref()));
    Ok(())
}
