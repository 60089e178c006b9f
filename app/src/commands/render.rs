//! `ubershade render`: one frame of a scene, headless, to a PNG (what the
//! screen shows) or an EXR (the final buffer's linear radiance as 32-bit
//! float RGBA, before exposure and tone mapping), written atomically
//! (encoded in memory, then temporary file and rename).

use anyhow::{Result, bail};
use ubershade_renderer::builtin::place_obj_progress;
use ubershade_renderer::environment::{
    Environment, EnvironmentSource, IblPath, MAX_ENVIRONMENT_INTENSITY, MAX_FILTERED_SAMPLES,
};
use ubershade_renderer::gpu::GpuContext;
use ubershade_renderer::loading::{LoadStage, TextureLimits};
use ubershade_renderer::renderer::MAX_SAMPLES_PER_FRAME;
use ubershade_renderer::scene::{Culling, NormalEncoding, Precision, ToneMap, ViewMode};
use ubershade_renderer::scene::{Scene, ViewSettings};
use ubershade_renderer::tonemap::{MAX_EXPOSURE_EV, exposure_scale};

use super::load_bar::LoadBar;
use super::{parse_size, print_warnings, resolve_scene_progress};
use crate::cli::RenderArgs;
use crate::editor::files::screenshot::{ImageFormat, write_exr, write_png};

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
    // The bar (on a terminal only) runs until the scene is uploaded.
    let mut bar = LoadBar::start();
    let (mut scene, mut warnings) = resolve_scene_progress(args.scene.as_deref(), bar.progress())?;
    // The device comes first, so the OBJ's textures are decoded to its limits.
    let gpu = GpuContext::headless_from_env()?;
    if let Some(obj) = &args.obj {
        let limits = TextureLimits::for_device(&gpu.device.limits());
        warnings.extend(place_obj_progress(
            &mut scene,
            obj,
            &limits,
            bar.progress(),
        )?);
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
    let mut view = view_from_args(args, scene.view)?;
    apply_environment_args(args, &mut scene, &mut view)?;

    bar.progress().report(LoadStage::UPLOAD, 0, 1);
    let mut renderer = gpu.uploaded_renderer(&scene, view, width, height)?;
    bar.progress().report(LoadStage::UPLOAD, 1, 1);
    bar.finish();
    print_warnings(&warnings);
    renderer
        .environment_mut()
        .set_samples_per_frame(MAX_SAMPLES_PER_FRAME);
    renderer.render(&scene.camera, &view)?;
    if args.stats {
        println!(
            "objects: {}; triangles drawn per frame: {}; geometry-pass draw calls: {}",
            scene.objects.len(),
            scene.drawn_triangles(),
            renderer.stats().geometry_draw_calls
        );
    }
    // The reference path accumulates over frames up to --spp.
    while renderer.environment().needs_samples(&view) {
        renderer.render(&scene.camera, &view)?;
    }
    match format {
        ImageFormat::Png => write_png(&renderer.readback().output()?, &args.out),
        ImageFormat::Exr => write_exr(&renderer.readback().final_radiance()?, &args.out),
    }
}

/// The scene's `view` with what the arguments set: the view mode and
/// wireframe, the g-buffer encoding and precision, the culling, the tone
/// map and the exposure.
fn view_from_args(args: &RenderArgs, mut view: ViewSettings) -> Result<ViewSettings> {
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
    Ok(view)
}

/// Samples per pixel of `render` with an environment when `--spp` is not
/// given.
pub const DEFAULT_RENDER_SPP: u32 = 256;
/// Most samples per pixel `--spp` takes.
pub const MAX_RENDER_SPP: u32 = 65_536;

/// `--environment`, `--env-intensity`, `--env-rotation`, `--ibl` and `--spp`
/// into the scene and view; each bad value is named.
fn apply_environment_args(
    args: &RenderArgs,
    scene: &mut Scene,
    view: &mut ViewSettings,
) -> Result<()> {
    if let Some(text) = &args.environment {
        let source = EnvironmentSource::parse(text)?;
        scene.environment = Some(Environment {
            source,
            ..scene.environment.clone().unwrap_or_default()
        });
    }
    if let Some(intensity) = args.env_intensity {
        let environment = environment_for(scene, "--env-intensity")?;
        if !(0.0..=MAX_ENVIRONMENT_INTENSITY).contains(&intensity) {
            bail!("--env-intensity {intensity}: expected 0 to {MAX_ENVIRONMENT_INTENSITY}");
        }
        environment.intensity = intensity;
    }
    if let Some(rotation) = args.env_rotation {
        let environment = environment_for(scene, "--env-rotation")?;
        if !rotation.is_finite() {
            bail!("--env-rotation {rotation}: expected an angle in degrees");
        }
        environment.rotation_deg = rotation;
    }
    if let Some(name) = args.ibl.as_deref() {
        let path = IblPath::from_cli_name(name).ok_or_else(|| {
            let names: Vec<&str> = IblPath::ALL.iter().map(|p| p.cli_name()).collect();
            anyhow::anyhow!("--ibl {name:?}: expected {}", names.join(", "))
        })?;
        environment_for(scene, "--ibl")?.path = path;
    }
    if let Some(samples) = args.ibl_samples {
        let environment = environment_for(scene, "--ibl-samples")?;
        if !(1..=MAX_FILTERED_SAMPLES).contains(&samples) {
            bail!(
                "--ibl-samples {samples}: expected 1 to {MAX_FILTERED_SAMPLES} samples per pixel"
            );
        }
        environment.filtered_samples = samples;
    }
    match args.spp {
        Some(spp) if !(1..=MAX_RENDER_SPP).contains(&spp) => {
            bail!("--spp {spp}: expected 1 to {MAX_RENDER_SPP} samples per pixel")
        }
        Some(spp) => view.spp = spp,
        None => view.spp = DEFAULT_RENDER_SPP,
    }
    Ok(())
}

/// The scene's environment, which `flag` needs (an error saying so when
/// it has none).
fn environment_for<'s>(
    scene: &'s mut Scene,
    flag: &str,
) -> Result<&'s mut ubershade_renderer::environment::Environment> {
    scene.environment.as_mut().ok_or_else(|| {
        anyhow::anyhow!("{flag} needs an environment (--environment, or a scene file with one)")
    })
}
