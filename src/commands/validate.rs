//! `wgsph validate`: the dam break against Martin & Moyce's measurements.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;

use crate::gpu::GpuContext;
use crate::scene::Scene;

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

pub fn execute(args: ValidateArgs) -> anyhow::Result<()> {
    use crate::bundled::{Source, VALIDATION_DATA, VALIDATION_SCENE};
    use std::path::Path;
    let scene = match &args.scene {
        Some(path) => Scene::load(path)?,
        None => Scene::load_from(Source::Bundled, Path::new(VALIDATION_SCENE))?,
    };
    let data = match &args.data {
        Some(path) => crate::measure::validation::load_front_data(path)?,
        None => crate::measure::validation::load_front_data_from(
            Source::Bundled,
            Path::new(VALIDATION_DATA),
        )?,
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("output folder {}", args.out.display()))?;
    let ctx = GpuContext::new()?;
    eprintln!("{} on {}", scene.source.display(), ctx.adapter_summary());
    let result = crate::measure::validation::surge_front(&ctx, &scene, &data)?;
    let csv = args.out.join("martin_moyce.csv");
    crate::export::write_text(&csv, &result.samples_csv())?;
    let png = args.out.join("martin_moyce.png");
    result.write_plot(&png)?;
    let table = result.markdown();
    let md = args.out.join("martin_moyce.md");
    crate::export::write_text(&md, &table)?;
    println!("{table}");
    println!(
        "column a = {} m; wrote {}, {} and {}",
        result.a,
        csv.display(),
        png.display(),
        md.display()
    );
    Ok(())
}
