//! `wgsph validate`: the dam break against Martin & Moyce's measurements, or piston
//! wavemaker flumes against Biesel's linear transfer function.

use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, ValueEnum};

use crate::gpu::GpuContext;
use crate::scene::Scene;

/// What a validation compares against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ValidationCase {
    /// A dam break's surge front against Martin & Moyce (1952).
    MartinMoyce,
    /// Piston wavemaker flumes' wave heights against Biesel's transfer function.
    Wavemaker,
}

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// martin-moyce: the dam-break scene, its first fluid block the column [default: the
    /// bundled scenes/martin_moyce.toml]. wavemaker: one or more flume scenes, each with a
    /// piston solid and height gauges (e.g. scenes/wavemaker_t09.toml scenes/wavemaker_t12.toml).
    pub scenes: Vec<PathBuf>,
    #[arg(long, value_enum, default_value_t = ValidationCase::MartinMoyce)]
    pub case: ValidationCase,
    /// Measured front positions, T,Z [default: the bundled Martin & Moyce (1952) fronts,
    /// validation/martin_moyce_1952_front_n2_2.csv].
    #[arg(long)]
    pub data: Option<PathBuf>,
    /// wavemaker: a probes.csv that `wgsph run` wrote for each scene, in order, measured instead
    /// of running the scenes again.
    #[arg(long)]
    pub probes: Vec<PathBuf>,
    /// Where the CSV, table and plot go.
    #[arg(long, default_value = "out/validation")]
    pub out: PathBuf,
}

pub fn execute(args: ValidateArgs) -> anyhow::Result<()> {
    match args.case {
        ValidationCase::MartinMoyce => martin_moyce(args),
        ValidationCase::Wavemaker => wavemaker(args),
    }
}

fn wavemaker(args: ValidateArgs) -> anyhow::Result<()> {
    use crate::measure::validation::{wavemaker, wavemaker_report};
    if args.scenes.is_empty() {
        anyhow::bail!(
            "--case wavemaker needs the flume scenes, e.g. `wgsph validate --case wavemaker scenes/wavemaker_t09.toml scenes/wavemaker_t12.toml`"
        );
    }
    if !args.probes.is_empty() && args.probes.len() != args.scenes.len() {
        anyhow::bail!(
            "--probes names {} files for {} scenes: give one probes.csv for each scene, in order, or none",
            args.probes.len(),
            args.scenes.len()
        );
    }
    // Every scene is read and checked before anything runs or is written.
    let scenes: Vec<Scene> = args
        .scenes
        .iter()
        .map(|p| Scene::load(p))
        .collect::<Result<_, _>>()?;
    let flumes: Vec<wavemaker::Flume> = scenes
        .iter()
        .map(wavemaker::Flume::of)
        .collect::<Result<_, _>>()?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("output folder {}", args.out.display()))?;
    let ctx = match args.probes.is_empty() {
        true => Some(GpuContext::new()?),
        false => None,
    };
    let mut cases = Vec::new();
    for (i, (scene, flume)) in scenes.iter().zip(flumes).enumerate() {
        let case = match (&ctx, args.probes.get(i)) {
            (_, Some(csv)) => {
                let rows = wavemaker::read_probe_rows(csv)?;
                let particles = scene.fluid_particle_count() as u32;
                wavemaker::WavemakerComparison::measure(scene, flume, particles, &rows)?
            }
            (Some(ctx), None) => {
                eprintln!("{} on {}", scene.source.display(), ctx.adapter_summary());
                let progress = crate::run::frame_progress(
                    std::io::IsTerminal::is_terminal(&std::io::stderr()),
                    scene.frame_count(),
                );
                let (case, _steps) = wavemaker::run_flume(ctx, scene, flume, &progress)?;
                progress.finish_and_clear();
                case
            }
            (None, None) => unreachable!("a GPU context is made when no probes file is given"),
        };
        let plot = args.out.join(format!("{}_gauges.png", scene.name));
        wavemaker_report::write_gauge_plot(&case, &plot)?;
        eprintln!(
            "{}: H = {:.4} m against Biesel's {:.4} m ({:+.1}%); wrote {}",
            scene.name,
            case.compared_height(),
            case.flume.theory_height(),
            100.0 * case.relative_error(),
            plot.display()
        );
        cases.push(case);
    }
    let csv = args.out.join("wavemaker.csv");
    crate::export::write_text(&csv, &wavemaker_report::series_csv(&cases))?;
    let png = args.out.join("wavemaker.png");
    wavemaker_report::write_transfer_plot(&cases, &png)?;
    let table = wavemaker_report::markdown(&cases);
    let md = args.out.join("wavemaker.md");
    crate::export::write_text(&md, &table)?;
    println!("{table}");
    println!(
        "wrote {}, {} and {}",
        csv.display(),
        png.display(),
        md.display()
    );
    Ok(())
}

fn martin_moyce(args: ValidateArgs) -> anyhow::Result<()> {
    use crate::bundled::{Source, VALIDATION_DATA, VALIDATION_SCENE};
    use std::path::Path;
    if args.scenes.len() > 1 {
        anyhow::bail!(
            "--case martin-moyce takes one dam-break scene, got {}",
            args.scenes.len()
        );
    }
    let scene = match args.scenes.first() {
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
