//! `ubershade bench` (DESIGN.md §6): the sweep and its measurements
//! ([`crate::bench::measure`], shared with the editor), the report it writes
//! (`bench.json`, [`crate::bench::record`]), the charts drawn from it
//! ([`charts`]) and `summary.md`, the table and the targets as ratios
//! ([`summary`]).

pub mod charts;
pub mod passes_table;
pub mod summary;

use std::str::FromStr;

use anyhow::{Context, Result, bail};
use ubershade_renderer::gpu::GpuContext;
use ubershade_renderer::scene::{Culling, NormalEncoding, Precision};

use super::parse_size;
use crate::bench::{measure, record};
use crate::cli::BenchArgs;
use measure::Sweep;
use record::{BenchRecord, BenchReport};

/// Parses a comma-separated list with `parse`, naming the option on error.
fn parse_list<T>(option: &str, text: &str, parse: impl Fn(&str) -> Option<T>) -> Result<Vec<T>> {
    let items: Vec<T> = text
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|item| parse(item).with_context(|| format!("{option}: unknown value {item:?}")))
        .collect::<Result<_>>()?;
    if items.is_empty() {
        bail!("{option}: empty list");
    }
    Ok(items)
}

fn by_name<T: Copy>(all: &[T], name: impl Fn(T) -> &'static str) -> impl Fn(&str) -> Option<T> {
    move |item| all.iter().copied().find(|v| name(*v) == item)
}

/// The sweep `args` asks for.
pub fn sweep(args: &BenchArgs) -> Result<Sweep> {
    let (width, height) = parse_size(&args.size)?;
    let mut sweep = if args.quick {
        Sweep::quick(width, height)
    } else {
        Sweep::full(width, height)
    };
    if let Some(text) = &args.lights {
        sweep.lights = parse_list("--lights", text, |s| u32::from_str(s).ok())?;
        if let Some(too_many) = sweep
            .lights
            .iter()
            .find(|n| **n > ubershade_renderer::scene::MAX_LIGHTS)
        {
            bail!(
                "--lights {too_many}: at most {} lights",
                ubershade_renderer::scene::MAX_LIGHTS
            );
        }
    }
    if let Some(text) = &args.culling {
        // "forward" times the forward reference; the rest are deferred cullings.
        let names: Vec<&str> = text.split(',').map(str::trim).collect();
        sweep.configurations.time_forward = names.contains(&measure::FORWARD_CULLING);
        let deferred: Vec<&str> = names
            .into_iter()
            .filter(|n| *n != measure::FORWARD_CULLING && !n.is_empty())
            .collect();
        sweep.configurations.cullings = if deferred.is_empty() {
            Vec::new()
        } else {
            parse_list(
                "--culling",
                &deferred.join(","),
                by_name(&Culling::ALL, Culling::cli_name),
            )?
        };
        if sweep.configurations.cullings.is_empty() && !sweep.configurations.time_forward {
            bail!("--culling: empty list");
        }
    }
    if let Some(text) = &args.precision {
        sweep.configurations.precisions = parse_list(
            "--precision",
            text,
            by_name(&Precision::ALL, Precision::cli_name),
        )?;
    }
    if let Some(text) = &args.encoding {
        sweep.configurations.encodings = parse_list(
            "--encoding",
            text,
            by_name(&NormalEncoding::ALL, NormalEncoding::cli_name),
        )?;
    }
    if let Some(text) = &args.scenes {
        sweep.scenes = parse_list("--scenes", text, |s| {
            measure::BENCH_SCENES.contains(&s).then(|| s.to_string())
        })?;
    }
    sweep.floor = args.floor;
    if let Some(frames) = args.frames {
        if frames == 0 {
            bail!("--frames must be at least 1");
        }
        sweep.configurations.frames = frames;
    }
    Ok(sweep)
}

/// `earlier`'s records with `newer`'s added; a configuration measured in
/// both keeps the newer record.
pub fn append(earlier: BenchReport, newer: BenchReport) -> Result<BenchReport> {
    if (&earlier.adapter, &earlier.backend, earlier.size)
        != (&newer.adapter, &newer.backend, newer.size)
    {
        bail!(
            "it holds {} ({}) at {}x{}, this run is {} ({}) at {}x{}",
            earlier.adapter,
            earlier.backend,
            earlier.size[0],
            earlier.size[1],
            newer.adapter,
            newer.backend,
            newer.size[0],
            newer.size[1]
        );
    }
    let key = |r: &BenchRecord| {
        (
            r.scene.clone(),
            r.lights,
            r.culling.clone(),
            r.precision.clone(),
            r.encoding.clone(),
            r.lighting.clone(),
            r.spp,
        )
    };
    let mut records: Vec<BenchRecord> = earlier
        .records
        .into_iter()
        .filter(|old| !newer.records.iter().any(|new| key(new) == key(old)))
        .collect();
    records.extend(newer.records);
    let timing = if earlier.timing == newer.timing {
        newer.timing
    } else {
        format!("{} and {}", earlier.timing, newer.timing)
    };
    // The floor likewise: a precision measured again keeps the newer one.
    let mut floor: Vec<record::FloorRecord> = earlier
        .floor
        .into_iter()
        .filter(|old| !newer.floor.iter().any(|new| new.precision == old.precision))
        .collect();
    floor.extend(newer.floor);
    Ok(BenchReport {
        records,
        timing,
        floor,
        ..newer
    })
}

/// Writes the charts and the summary of `report` into `out` (no light
/// scaling for a report of environment light alone).
fn write_outputs(report: &BenchReport, out: &std::path::Path) -> Result<()> {
    charts::write_speed_vs_accuracy(report, &out.join("speed-vs-accuracy.png"))?;
    if report
        .records
        .iter()
        .any(|r| r.lighting == record::LIGHTING_POINT && r.scene != crate::bench::ibl::IBL_SCENE)
    {
        charts::write_lights_scaling(report, &out.join("lights-scaling.png"))?;
    }
    let summary = out.join("summary.md");
    ubershade_renderer::scene_file::write_atomic(&summary, summary::markdown(report).as_bytes())
        .with_context(|| format!("{}: cannot write the summary", summary.display()))?;
    Ok(())
}

pub fn run(args: &BenchArgs) -> Result<()> {
    if args.replot {
        let report = BenchReport::read(&args.out.join("bench.json"))?;
        return write_outputs(&report, &args.out);
    }
    let ibl = match args.lighting.as_str() {
        "point" => false,
        "ibl" => true,
        "convergence" => return run_convergence(args),
        other => bail!("--lighting {other:?}: expected point, ibl or convergence"),
    };
    let sweep = sweep(args)?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("{}: cannot create the output folder", args.out.display()))?;
    let gpu = GpuContext::headless_from_env()?;
    if ibl {
        return run_ibl(args, &sweep, &gpu);
    }
    let total = sweep.scenes.len() * sweep.lights.len() * sweep.configurations.count();
    eprintln!(
        "ubershade bench: {} at {}x{}, {total} configurations × {} frames",
        gpu.describe(),
        sweep.width,
        sweep.height,
        sweep.configurations.frames
    );
    let mut done = 0;
    let report = measure::run(&gpu, &sweep, |line| {
        done += 1;
        eprintln!("[{done}/{total}] {line}");
    })?;
    save_report(args, report)
}

/// Writes `report` (added to the one in `--out` with `--append`), its
/// charts and summary, and prints bench.json's path.
fn save_report(args: &BenchArgs, mut report: BenchReport) -> Result<()> {
    let json = args.out.join("bench.json");
    if args.append && json.exists() {
        report = append(BenchReport::read(&json)?, report)
            .with_context(|| format!("{}: cannot append to it", json.display()))?;
    }
    report.write(&json)?;
    write_outputs(&report, &args.out)?;
    println!("{}", json.display());
    Ok(())
}

/// `--lighting convergence`: the editor's reference path until its image
/// converges, before and after the scheduler ([`crate::bench::convergence`]),
/// at `--size`.
fn run_convergence(args: &BenchArgs) -> Result<()> {
    use crate::bench::convergence::{measure_convergence, write_report};
    let sweep = sweep(args)?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("{}: cannot create the output folder", args.out.display()))?;
    let gpu = GpuContext::headless_from_env()?;
    eprintln!(
        "ubershade bench --lighting convergence: {} at {}x{}",
        gpu.describe(),
        sweep.width,
        sweep.height
    );
    let report = measure_convergence(
        &gpu.render_device(),
        (sweep.width, sweep.height),
        &mut |line| eprintln!("{line}"),
    )?;
    write_report(&report, &args.out)?;
    if let Some(ratio) = report.ratio() {
        eprintln!("scheduled ÷ one sample per frame: {ratio:.3}");
    }
    println!("{}", args.out.join("convergence.json").display());
    Ok(())
}

/// `--lighting ibl`: the environment paths ([`crate::bench::ibl`]).
fn run_ibl(args: &BenchArgs, sweep: &Sweep, gpu: &GpuContext) -> Result<()> {
    use crate::bench::ibl::{IBL_CONVERGED_SPP, IBL_REFERENCE_SPP, IblSweep, measure_ibl};
    let ibl = IblSweep {
        width: sweep.width,
        height: sweep.height,
        frames: sweep.configurations.frames,
        warmup: sweep.configurations.warmup,
        converged_spp: IBL_CONVERGED_SPP,
    };
    eprintln!(
        "ubershade bench --lighting ibl: {} at {}x{}, {} records × {} frames",
        gpu.describe(),
        sweep.width,
        sweep.height,
        IBL_REFERENCE_SPP.len() + 2,
        sweep.configurations.frames
    );
    let mut timing = measure::Timing::default();
    let mut done = 0;
    let records = measure_ibl(
        &gpu.render_device(),
        &ibl,
        &mut timing,
        &mut |line| {
            done += 1;
            eprintln!("[{done}] {line}");
        },
        &|| false,
    )?;
    let info = gpu.adapter.get_info();
    let report = BenchReport {
        adapter: info.name,
        backend: format!("{:?}", info.backend),
        size: [sweep.width, sweep.height],
        records,
        timing: timing.name().into(),
        floor: Vec::new(),
    };
    save_report(args, report)?;
    write_model_table(args, gpu, &mut done)
}

/// The per-model error table (`ibl-models.md` in `--out`; issue 26):
/// every model's spheres under the sky and a generated outdoor map
/// (written beside it as `outdoor.exr`).
fn write_model_table(args: &BenchArgs, gpu: &GpuContext, done: &mut usize) -> Result<()> {
    use crate::bench::ibl_models::{
        MODEL_CONVERGED_SPP, ModelEnvironment, markdown, measure_model_errors, write_outdoor_exr,
    };
    use ubershade_renderer::environment::EnvironmentSource;
    let outdoor = args.out.join("outdoor.exr");
    write_outdoor_exr(&outdoor)?;
    let environments = [
        ModelEnvironment {
            name: "sky".into(),
            source: EnvironmentSource::Sky,
            rotation_deg: 150.0,
        },
        ModelEnvironment {
            name: "outdoor.exr".into(),
            source: EnvironmentSource::File(outdoor),
            rotation_deg: 0.0,
        },
    ];
    let rows = measure_model_errors(
        &gpu.render_device(),
        &environments,
        MODEL_CONVERGED_SPP,
        &mut |line| {
            *done += 1;
            eprintln!("[{done}] {line}");
        },
        &|| false,
    )?;
    let table = markdown(&rows, MODEL_CONVERGED_SPP);
    let path = args.out.join("ibl-models.md");
    std::fs::write(&path, &table).with_context(|| format!("writing {}", path.display()))?;
    println!("{}", path.display());
    Ok(())
}
