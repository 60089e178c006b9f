//! `ubershade bench` (DESIGN.md §6): the sweep and its measurements
//! ([`measure`]), the report it writes (`bench.json`, [`record`]) and the
//! charts drawn from it ([`charts`]).

pub mod charts;
pub mod measure;
pub mod record;

use std::str::FromStr;

use anyhow::{Context, Result, bail};
use ubershade_renderer::gpu::GpuContext;
use ubershade_renderer::scene::{Culling, NormalEncoding, Precision};

use super::parse_size;
use crate::cli::BenchArgs;
use measure::Sweep;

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
        sweep.cullings = parse_list("--culling", text, by_name(&Culling::ALL, Culling::cli_name))?;
    }
    if let Some(text) = &args.precision {
        sweep.precisions = parse_list(
            "--precision",
            text,
            by_name(&Precision::ALL, Precision::cli_name),
        )?;
    }
    if let Some(text) = &args.encoding {
        sweep.encodings = parse_list(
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
    if let Some(frames) = args.frames {
        if frames == 0 {
            bail!("--frames must be at least 1");
        }
        sweep.frames = frames;
    }
    Ok(sweep)
}

pub fn run(args: &BenchArgs) -> Result<()> {
    let sweep = sweep(args)?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("{}: cannot create the output folder", args.out.display()))?;
    let gpu = GpuContext::headless_from_env()?;
    let total = sweep.scenes.len() * sweep.lights.len() * sweep.configurations();
    eprintln!(
        "ubershade bench: {} at {}x{}, {total} configurations × {} frames",
        gpu.describe(),
        sweep.width,
        sweep.height,
        sweep.frames
    );
    let mut done = 0;
    let report = measure::run(&gpu, &sweep, |line| {
        done += 1;
        eprintln!("[{done}/{total}] {line}");
    })?;
    let json = args.out.join("bench.json");
    report.write(&json)?;
    charts::write_speed_vs_accuracy(&report, &args.out.join("speed-vs-accuracy.png"))?;
    charts::write_lights_scaling(&report, &args.out.join("lights-scaling.png"))?;
    println!("{}", json.display());
    Ok(())
}
