//! `wgsph inspect`: a written state in numbers (`validation::StateSummary`).

use crate::cli::InspectArgs;
use crate::scene::Scene;
use crate::validation::StateSummary;

pub fn execute(args: InspectArgs) -> anyhow::Result<()> {
    let particles = crate::export::vtk::read_vtu(&args.file)?;
    let scene = args.scene.as_deref().map(Scene::load).transpose()?;
    println!("file             {}", args.file.display());
    println!("{}", StateSummary::measure(&particles, scene.as_ref()));
    Ok(())
}
