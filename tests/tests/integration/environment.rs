//! Environment light, the reference path (issue 13, items 2 and 4): the
//! GPU's progressive Monte Carlo estimate of L_o = ∫ f L_env cos against the
//! CPU f64 quadrature over the map's texels (`reference/environment.rs`),
//! for pixels of every model of the material-test scene, with its point
//! lights off and ambient 0, under the procedural sky and under the white
//! furnace (uniform radiance 1, where L_o is the directional albedo).
//!
//! The estimate's standard error σ comes from the per-pixel sums the GPU
//! keeps (Σ x and Σ x²); each channel must agree within 3σ + 1e-3.

use anyhow::{Context, Result, ensure};
use glam::{DMat3, DVec3};
use ubershade_renderer::Renderer;
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::environment::{Environment, EnvironmentMap, luminance};
use ubershade_renderer::loading::TextureLimits;
use ubershade_renderer::readback::GbufferReadback;
use ubershade_renderer::reference::deferred::surface_brdf_params;
use ubershade_renderer::reference::environment::{ShadingFrame, reflected_radiance};
use ubershade_renderer::renderer::EnvironmentSums;
use ubershade_renderer::scene::{BACKGROUND_ID, MaterialModel, Scene, ViewSettings};
use ubershade_tests::{ensure_samples, for_each_backend};

pub(crate) const WIDTH: u32 = 96;
pub(crate) const HEIGHT: u32 = 54;
/// Samples per pixel of the GPU estimate.
const SPP: u32 = 256;
/// Pixels compared per model (spread over its pixels).
const PIXELS_PER_MODEL: usize = 3;
/// Quadrature cells per texel side (sky) and per side of the one-texel
/// uniform map (the furnace).
const SKY_SUBDIVISIONS: u32 = 3;
const FURNACE_SUBDIVISIONS: u32 = 400;

/// material-test lit by `environment` alone.
pub(crate) fn environment_only(environment: Environment) -> Result<Scene> {
    let mut scene = builtin_scene("material-test")?;
    scene.lights.clear();
    scene.light_cloud = None;
    scene.ambient = [0.0; 3];
    scene.environment = Some(environment);
    Ok(scene)
}

/// Renders until the reference path holds `SPP` samples per pixel.
fn converge(renderer: &mut Renderer, scene: &Scene, view: &ViewSettings) -> Result<()> {
    renderer.environment_mut().set_samples_per_frame(64);
    while renderer.environment().samples() < view.spp {
        renderer.render(&scene.camera, view)?;
    }
    Ok(())
}

/// `count` pixels of `model` spread over its pixels in the frame.
pub(crate) fn model_pixels(
    gbuffer: &GbufferReadback,
    model: MaterialModel,
    count: usize,
) -> Result<Vec<usize>> {
    let pixels = all_model_pixels(gbuffer, model)?;
    Ok((0..count)
        .map(|k| pixels[(2 * k + 1) * pixels.len() / (2 * count)])
        .collect())
}

/// Every pixel of `model` in the frame (at least one).
pub(crate) fn all_model_pixels(
    gbuffer: &GbufferReadback,
    model: MaterialModel,
) -> Result<Vec<usize>> {
    let pixels: Vec<usize> = (0..gbuffer.final_radiance.len())
        .filter(|&i| {
            let s = gbuffer.surface(i);
            s.material_id != BACKGROUND_ID && MaterialModel::from_id(s.material_id) == Some(model)
        })
        .collect();
    ensure!(!pixels.is_empty(), "no pixel of {model:?} in the frame");
    Ok(pixels)
}

/// The CPU f64 quadrature of the environment light reflected at pixel `i`
/// of `scene`'s frame (its g-buffer surface, in world space).
fn quadrature_at(
    gbuffer: &GbufferReadback,
    i: usize,
    scene: &Scene,
    environment: &Environment,
    map: &EnvironmentMap,
    subdivisions: u32,
) -> [f64; 3] {
    let eye_to_world = DMat3::from_mat4(scene.camera.view_matrix().as_dmat4()).transpose();
    let s = gbuffer.surface(i);
    let n = s.normal;
    let model = MaterialModel::from_id(s.material_id);
    let (t, b) = if model.is_some_and(|m| m.needs_tangent()) {
        let t = s.tangent();
        let sign = if s.material_id < 0 { -1.0 } else { 1.0 };
        (t, sign * n.cross(t))
    } else {
        (DVec3::ZERO, DVec3::ZERO)
    };
    let frame = ShadingFrame {
        n: eye_to_world * n,
        t: eye_to_world * t,
        b: eye_to_world * b,
        v: eye_to_world * (-s.position).normalize(),
    };
    reflected_radiance(
        &surface_brdf_params(&s),
        frame,
        environment,
        map,
        subdivisions,
    )
}

/// Luminance of a pixel's final radiance.
pub(crate) fn shown_luminance(gbuffer: &GbufferReadback, i: usize) -> f64 {
    let c = gbuffer.final_radiance[i].map(f64::from);
    luminance([c[0], c[1], c[2]])
}

/// The relative error of luminance at each of `pixels` against the CPU
/// quadrature (`SKY_SUBDIVISIONS`).
pub(crate) fn errors_against_quadrature(
    gbuffer: &GbufferReadback,
    pixels: &[usize],
    scene: &Scene,
    environment: &Environment,
    map: &EnvironmentMap,
) -> Vec<f64> {
    pixels
        .iter()
        .map(|&i| {
            let want = luminance(quadrature_at(
                gbuffer,
                i,
                scene,
                environment,
                map,
                SKY_SUBDIVISIONS,
            ));
            (shown_luminance(gbuffer, i) - want).abs() / want.max(1e-3)
        })
        .collect()
}

/// `scene`'s g-buffer and reference sums after `spp` samples per pixel.
fn converged_sums(
    context: &ubershade_renderer::gpu::GpuContext,
    scene: &Scene,
    spp: u32,
) -> Result<(GbufferReadback, EnvironmentSums)> {
    let view = ViewSettings { spp, ..scene.view };
    let mut renderer = context.uploaded_renderer(scene, view, WIDTH, HEIGHT)?;
    converge(&mut renderer, scene, &view)?;
    let gbuffer = renderer.readback().gbuffer_all()?;
    let sums = renderer
        .readback()
        .environment_sums()?
        .context("a scene with an environment has sums")?;
    Ok((gbuffer, sums))
}

fn check_against_quadrature(
    context: &ubershade_renderer::gpu::GpuContext,
    environment: Environment,
    subdivisions: u32,
) -> Result<()> {
    let scene = environment_only(environment.clone())?;
    let (gbuffer, sums) = converged_sums(context, &scene, SPP)?;
    ensure!(
        sums.samples == SPP,
        "{} samples accumulated, not {SPP}",
        sums.samples
    );
    let map = EnvironmentMap::from_source(
        &environment.source,
        &TextureLimits::default(),
        &mut Vec::new(),
    )?;
    let mut rows = Vec::new();
    let mut worst = 0.0f64;
    for model in MaterialModel::ALL {
        if model == MaterialModel::Unshaded {
            continue;
        }
        for i in model_pixels(&gbuffer, model, PIXELS_PER_MODEL)? {
            let (x, y) = (i as u32 % WIDTH, i as u32 / WIDTH);
            let want = quadrature_at(&gbuffer, i, &scene, &environment, &map, subdivisions);
            let (got, error) = sums.mean_and_error(x, y);
            let final_texel = gbuffer.final_radiance[i];
            for c in 0..3 {
                let bound = 3.0 * error[c] + 1e-3;
                let off = (got[c] - want[c]).abs();
                worst = worst.max(off / bound);
                ensure!(
                    off <= bound,
                    "{model:?} pixel ({x}, {y}) channel {c}: GPU {:.5} ± {:.5} (σ), CPU quadrature {:.5}: off by {off:.5} > 3σ + 1e-3",
                    got[c],
                    error[c],
                    want[c]
                );
                ensure!(
                    (f64::from(final_texel[c]) - got[c]).abs() <= 1e-4 * got[c].abs().max(1.0),
                    "{model:?} pixel ({x}, {y}): the final buffer holds {} but the sums' mean is {}",
                    final_texel[c],
                    got[c]
                );
            }
            rows.push(format!(
                "| {} | ({x}, {y}) | {:.4} | {:.4} ± {:.4} |",
                model.spec().cli_name,
                want[1],
                got[1],
                error[1]
            ));
        }
    }
    println!(
        "{} at {SPP} spp, green channel (worst |GPU − CPU| / (3σ + 1e-3) = {worst:.2}):\n| model | pixel | CPU quadrature | GPU ± σ |\n|---|---|---|---|\n{}",
        environment.source.describe(),
        rows.join("\n")
    );
    Ok(())
}

#[test]
fn reference_path_agrees_with_the_cpu_quadrature_under_the_sky() -> Result<()> {
    for_each_backend(|_, context| {
        check_against_quadrature(
            context,
            Environment {
                background: false,
                rotation_deg: 40.0,
                ..Environment::default()
            },
            SKY_SUBDIVISIONS,
        )
    })
}

/// Mean relative standard error (green) of the diffuse pixels under the
/// sky at [`NOISE_SPP`] samples that the reference path must stay under.
/// The sun sampled in every sample gives 0.0128 on both backends; drawn by
/// one table over the whole map, in about half the samples, 0.0702.
const DIFFUSE_NOISE_LIMIT: f64 = 0.03;
const NOISE_SPP: u32 = 64;

/// The reference path samples the sky's sun apart from the rest of the sky
/// (environment/sun_sampling.rs): the diffuse pixels' noise stays low.
#[test]
fn the_reference_path_samples_the_sun_apart() -> Result<()> {
    for_each_backend(|_, context| {
        let scene = environment_only(Environment {
            background: false,
            rotation_deg: 40.0,
            ..Environment::default()
        })?;
        let (gbuffer, sums) = converged_sums(context, &scene, NOISE_SPP)?;
        let mut relative = Vec::new();
        for i in 0..gbuffer.final_radiance.len() {
            let s = gbuffer.surface(i);
            if s.material_id == BACKGROUND_ID
                || MaterialModel::from_id(s.material_id) != Some(MaterialModel::Lambertian)
            {
                continue;
            }
            let (mean, error) = sums.mean_and_error(i as u32 % WIDTH, i as u32 / WIDTH);
            if mean[1] > 1e-3 {
                relative.push(error[1] / mean[1]);
            }
        }
        ensure!(
            relative.len() > 100,
            "{} lit diffuse pixels",
            relative.len()
        );
        let mean = relative.iter().sum::<f64>() / relative.len() as f64;
        println!(
            "diffuse pixels under the sky at {NOISE_SPP} spp: mean relative standard error {mean:.4} over {} pixels",
            relative.len()
        );
        ensure!(
            mean <= DIFFUSE_NOISE_LIMIT,
            "the diffuse pixels' mean relative standard error at {NOISE_SPP} spp is {mean:.4} > {DIFFUSE_NOISE_LIMIT}: is the sun still drawn by the whole map's table, or counted unweighted by the BRDF sample?"
        );
        Ok(())
    })
}

#[test]
fn reference_path_under_the_white_furnace_is_the_directional_albedo() -> Result<()> {
    for_each_backend(|_, context| {
        check_against_quadrature(context, Environment::white_furnace(), FURNACE_SUBDIVISIONS)
    })
}

/// The reference path restarts on a camera move and an edit, stops adding
/// samples at the target, and a scene without an environment allocates no
/// sums.
#[test]
fn accumulation_restarts_on_changes_and_stops_at_the_target() -> Result<()> {
    for_each_backend(|_, context| {
        let scene = environment_only(Environment::white_furnace())?;
        let view = ViewSettings {
            spp: 8,
            ..scene.view
        };
        let mut renderer = context.uploaded_renderer(&scene, view, 32, 24)?;
        renderer.environment_mut().set_samples_per_frame(3);
        renderer.render(&scene.camera, &view)?;
        ensure_samples(&renderer, 3, "first frame")?;
        renderer.render(&scene.camera, &view)?;
        renderer.render(&scene.camera, &view)?;
        renderer.render(&scene.camera, &view)?;
        ensure_samples(&renderer, 8, "stops at the target")?;
        let mut moved = scene.camera;
        moved.yaw += 0.1;
        renderer.render(&moved, &view)?;
        ensure_samples(&renderer, 3, "a camera move restarts")?;
        renderer.apply(ubershade_renderer::Edit::Material {
            index: 0,
            material: Box::new(scene.materials[0].clone()),
        })?;
        renderer.render(&moved, &view)?;
        ensure_samples(&renderer, 3, "an edit restarts")?;

        let plain = builtin_scene("material-test")?;
        let mut renderer = context.uploaded_renderer(&plain, plain.view, 32, 24)?;
        renderer.render(&plain.camera, &plain.view)?;
        ensure!(
            renderer.readback().environment_sums()?.is_none()
                && !renderer.layout().environment.any(),
            "a scene without an environment has no sums and no environment passes"
        );
        Ok(())
    })
}

/// Each path builds only what it reads: the reference path builds no
/// prefiltered resources, the prefiltered path takes no samples, and the
/// prefilter runs once per environment (switching back and forth rebuilds
/// the passes, not the chain).
#[test]
fn each_environment_path_builds_only_its_own_resources() -> Result<()> {
    use ubershade_renderer::environment::IblPath;
    use ubershade_renderer::gbuffer::EnvironmentLighting;
    for_each_backend(|_, context| {
        let scene = environment_only(Environment::default())?;
        let view = ViewSettings {
            spp: 4,
            ..scene.view
        };
        let mut renderer = context.uploaded_renderer(&scene, view, 32, 24)?;
        renderer.render(&scene.camera, &view)?;
        ensure!(
            renderer.layout().environment == EnvironmentLighting::Reference
                && renderer.environment().prefilter_times().is_none(),
            "the reference path built prefiltered resources"
        );
        let prefiltered = Environment {
            path: IblPath::Prefiltered,
            ..Environment::default()
        };
        renderer.apply(ubershade_renderer::Edit::EnvironmentSettings(Box::new(
            prefiltered.clone(),
        )))?;
        renderer.render(&scene.camera, &view)?;
        let times = renderer
            .environment()
            .prefilter_times()
            .context("the prefiltered path was not built")?;
        ensure!(
            renderer.layout().environment == EnvironmentLighting::Prefiltered
                && renderer.environment().samples() == 0
                && !renderer.environment().needs_samples(&view),
            "the prefiltered path takes reference samples ({})",
            renderer.environment().samples()
        );
        renderer.apply(ubershade_renderer::Edit::EnvironmentSettings(Box::default()))?;
        renderer.render(&scene.camera, &view)?;
        renderer.apply(ubershade_renderer::Edit::EnvironmentSettings(Box::new(
            prefiltered,
        )))?;
        renderer.render(&scene.camera, &view)?;
        ensure!(
            renderer.environment().prefilter_times() == Some(times),
            "switching paths prefiltered the same environment again"
        );
        Ok(())
    })
}
