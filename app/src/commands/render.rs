//! `ubershade render`: one frame of a scene, headless, to a PNG (what the
//! screen shows) or an EXR (the final buffer's linear radiance as 32-bit
//! float RGBA, before exposure and tone mapping), written atomically
//! (encoded in memory, then temporary file and rename).

use anyhow::{Result, bail};
use ubershade_renderer::Renderer;
use ubershade_renderer::builtin::place_obj_with;
use ubershade_renderer::gpu::GpuContext;
use ubershade_renderer::loading::TextureLimits;
use ubershade_renderer::scene::{Culling, NormalEncoding, Precision, ToneMap, ViewMode};
use ubershade_renderer::tonemap::{MAX_EXPOSURE_EV, exposure_scale};

use super::{parse_size, resolve_scene};
use crate::cli::RenderArgs;
use crate::editor::screenshot::{ImageFormat, write_exr, write_png};

/// Parses a setting by its command-line name, listing the choices on error.
fn parse_choice<T: Copy>(
    flag: &str,
    value: &str,
    all: &[T],
    name: impl Fn(T) -> &'static str,
) -> Result<T> {
    all.iter()
        .copied()
        .find(|v| name(*v) == value)
        .ok_or_else(|| {
            let names: Vec<&str> = all.iter().map(|v| name(*v)).collect();
            anyhow::anyhow!("{flag} {value:?}: expected one of {}", names.join(", "))
        })
}

pub fn run(args: &RenderArgs) -> Result<()> {
    if args.out.extension().is_none() {
        bail!(
            "{}: the output must be a .png or .exr file",
            args.out.display()
        );
    }
    let format = ImageFormat::of_path(&args.out)?;
    let (width, height) = parse_size(&args.size)?;
    let mut scene = resolve_scene(args.scene.as_deref())?;
    // The device comes first, so the OBJ's textures are decoded to its limits.
    let gpu = GpuContext::headless_from_env()?;
    if let Some(obj) = &args.obj {
        let limits = TextureLimits::for_device(&gpu.device.limits());
        for warning in place_obj_with(&mut scene, obj, &limits)? {
            eprintln!("ubershade: warning: {warning}");
        }
    }
    if let Some(count) = args.lights {
        if count > ubershade_renderer::scene::MAX_LIGHTS {
            bail!(
                "--lights {count}: at most {} lights",
                ubershade_renderer::scene::MAX_LIGHTS
            );
        }
        scene.set_light_cloud_count(count);
    }
    let mut view = scene.view;
    view.mode = parse_choice("--view", &args.view, &ViewMode::ALL, ViewMode::cli_name)?;
    view.wireframe |= args.wireframe;
    if let Some(e) = &args.encoding {
        view.encoding = parse_choice(
            "--encoding",
            e,
            &NormalEncoding::ALL,
            NormalEncoding::cli_name,
        )?;
    }
    if let Some(p) = &args.precision {
        view.precision = parse_choice("--precision", p, &Precision::ALL, Precision::cli_name)?;
    }
    if let Some(c) = &args.culling {
        view.culling = parse_choice("--culling", c, &Culling::ALL, Culling::cli_name)?;
    }
    if let Some(t) = &args.tonemap {
        view.tonemap = parse_choice("--tonemap", t, &ToneMap::ALL, ToneMap::cli_name)?;
    }
    if let Some(ev) = args.exposure {
        if !(ev.abs() <= MAX_EXPOSURE_EV) {
            bail!("--exposure {ev}: an exposure in stops within ±{MAX_EXPOSURE_EV} EV");
        }
        view.exposure = exposure_scale(ev);
    }

    let mut renderer = Renderer::for_scene(&gpu, &scene, view, width, height)?;
    renderer.render(&scene.camera, &view)?;
    match format {
        ImageFormat::Png => write_png(&renderer.read_output()?, &args.out),
        ImageFormat::Exr => write_exr(&renderer.read_final_radiance()?, &args.out),
    }
}
