//! `wgsph validate`: the dam break against Martin & Moyce's measurements.

use anyhow::Context;

use crate::cli::ValidateArgs;
use crate::gpu::GpuContext;
use crate::scene::Scene;

pub fn execute(args: ValidateArgs) -> anyhow::Result<()> {
    use crate::bundled::{Source, VALIDATION_DATA, VALIDATION_SCENE};
    use std::path::Path;
    let scene = match &args.scene {
        Some(path) => Scene::load(path)?,
        None => Scene::load_from(Source::Bundled, Path::new(VALIDATION_SCENE))?,
    };
    let data = match &args.data {
        Some(path) => crate::validation::load_front_data(path)?,
        None => {
            crate::validation::load_front_data_from(Source::Bundled, Path::new(VALIDATION_DATA))?
        }
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("output folder {}", args.out.display()))?;
    let ctx = GpuContext::new()?;
    eprintln!("{} on {}", scene.source.display(), ctx.adapter_summary());
    let result = crate::validation::surge_front(&ctx, &scene, &data)?;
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
