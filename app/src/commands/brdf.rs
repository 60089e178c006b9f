//! `ubershade brdf`: evaluates a BRDF for JSON lines `{"l":[x,y,z],"v":[x,y,z]}`
//! read from stdin (shading frame n=+z, t=+x, b=+y) and prints `{"f":[r,g,b]}`
//! per line, on the CPU f64 reference or the GPU compute evaluator.

use std::io::{BufRead, Write};

use anyhow::{Context, Result, anyhow, bail};
use ubershade_renderer::brdf_gpu::{evaluate_cpu, evaluate_gpu};
use ubershade_renderer::brdf_params::BrdfParams;
use ubershade_renderer::gpu::GpuContext;
use ubershade_renderer::scene::MaterialModel;

use crate::cli::{BrdfArgs, BrdfBackend};

/// One stdin line: the light and view directions.
#[derive(serde::Deserialize)]
struct Directions {
    l: [f64; 3],
    v: [f64; 3],
}

pub fn run(args: &BrdfArgs) -> Result<()> {
    let model = MaterialModel::from_cli_name(&args.material).ok_or_else(|| {
        let names: Vec<&str> = MaterialModel::ALL.iter().map(|m| m.cli_name()).collect();
        anyhow!(
            "--material {:?}: expected one of {}",
            args.material,
            names.join(", ")
        )
    })?;
    let mut params = BrdfParams::defaults(model);
    for param in &args.params {
        let Some((name, value)) = param.split_once('=') else {
            bail!("--param {param:?}: expected NAME=VALUE");
        };
        params.set_cli_param(name.trim(), value.trim())?;
    }

    let mut pairs = Vec::new();
    for (number, line) in std::io::stdin().lock().lines().enumerate() {
        let line = line.with_context(|| format!("stdin line {}", number + 1))?;
        if line.trim().is_empty() {
            continue;
        }
        let d: Directions = serde_json::from_str(&line).with_context(|| {
            format!(
                "stdin line {}: expected {{\"l\":[x,y,z],\"v\":[x,y,z]}}",
                number + 1
            )
        })?;
        if d.l.iter().chain(&d.v).any(|c| !c.is_finite()) {
            bail!("stdin line {}: directions must be finite", number + 1);
        }
        pairs.push((d.l, d.v));
    }

    let values = match args.backend {
        BrdfBackend::Cpu => evaluate_cpu(&params, &pairs),
        BrdfBackend::Gpu => {
            let gpu = GpuContext::headless_from_env()?;
            evaluate_gpu(&gpu.device, &gpu.queue, &params, &pairs)?
        }
    };
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    for f in values {
        writeln!(out, "{}", serde_json::json!({ "f": f })).context("writing stdout")?;
    }
    out.flush().context("writing stdout")?;
    Ok(())
}
