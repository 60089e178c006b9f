//! Radiance of any finite size stays finite (issue 26, part 5): an
//! environment whose radiance reaches f32's largest value renders no
//! +inf, NaN or negative pixel on either environment path, at either
//! precision of the radiance slot, and a bright map lights exactly as the
//! same map scaled down would, times the scale (the passes work in the
//! map's normalized units, `EnvironmentMap::radiance_scale`).

use anyhow::{Result, ensure};
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::environment::{Environment, EnvironmentSource, IblPath};
use ubershade_renderer::scene::{Precision, Scene, ViewSettings};
use ubershade_tests::for_each_backend;

const WIDTH: u32 = 48;
const HEIGHT: u32 = 27;
const SPP: u32 = 8;

/// Writes an equirectangular 32-bit float EXR of 16 × 8 texels of radiance
/// `base`, with the texel at (5, 2) (above the horizon) set to `brightest`.
fn write_exr(path: &std::path::Path, base: f32, brightest: f32) -> Result<()> {
    let mut image = image::Rgb32FImage::from_pixel(16, 8, image::Rgb([base; 3]));
    image.put_pixel(5, 2, image::Rgb([brightest; 3]));
    image::DynamicImage::ImageRgb32F(image).save(path)?;
    Ok(())
}

/// material-test under `source` at `path`, rendered to `SPP` samples with
/// its point lights; the final radiance.
fn render_final(
    context: &ubershade_renderer::gpu::GpuContext,
    source: EnvironmentSource,
    path: IblPath,
    precision: Precision,
    lights: bool,
) -> Result<Vec<[f32; 4]>> {
    let mut scene: Scene = builtin_scene("material-test")?;
    if !lights {
        scene.lights.clear();
        scene.ambient = [0.0; 3];
    }
    scene.environment = Some(Environment {
        source,
        path,
        ..Environment::default()
    });
    let view = ViewSettings {
        spp: SPP,
        precision,
        ..scene.view
    };
    let mut renderer = context.uploaded_renderer(&scene, view, WIDTH, HEIGHT)?;
    renderer.environment_mut().set_samples_per_frame(SPP);
    renderer.render(&scene.camera, &view)?;
    Ok(renderer.readback().final_radiance()?.rgba)
}

#[test]
fn radiance_up_to_f32_max_stays_finite_on_every_environment_path() -> Result<()> {
    let dir = std::env::temp_dir().join(format!("ubershade-bright-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let bright_file = dir.join("bright-texel.exr");
    write_exr(&bright_file, 1.0, f32::MAX)?;
    let sources = [
        (
            "uniform f32::MAX",
            EnvironmentSource::Uniform([f32::MAX; 3]),
        ),
        (
            "uniform 3e38",
            EnvironmentSource::Uniform([3.0e38, 1.0e38, 0.0]),
        ),
        ("a texel at f32::MAX", EnvironmentSource::File(bright_file)),
    ];
    let result = for_each_backend(|_, context| {
        for (name, source) in &sources {
            for path in IblPath::ALL {
                for precision in [Precision::F32, Precision::F16] {
                    let rgba = render_final(context, source.clone(), path, precision, true)?;
                    let bad = rgba
                        .iter()
                        .flat_map(|p| &p[..3])
                        .filter(|c| !(c.is_finite() && **c >= 0.0))
                        .count();
                    let first = rgba
                        .iter()
                        .position(|p| p[..3].iter().any(|c| !(c.is_finite() && *c >= 0.0)));
                    ensure!(
                        bad == 0,
                        "{name}, {} path, {precision:?}: {bad} of {} channels are not finite \
                         and ≥ 0 (first at pixel {:?}: {:?})",
                        path.cli_name(),
                        rgba.len() * 3,
                        first.map(|i| (i as u32 % WIDTH, i as u32 / WIDTH)),
                        first.map(|i| rgba[i]),
                    );
                }
            }
        }
        Ok(())
    });
    std::fs::remove_dir_all(&dir).ok();
    result
}

/// A uniform map 2²⁰ and 2¹²⁵ times brighter than (2, 1, 0.5) (so it is
/// normalized by a scale of 2⁷ or 2¹¹²; 2¹²⁵ × 2 is 8.5·10³⁷, a quarter of
/// f32's largest) adds that many times as much light to every pixel as the
/// dim map, on both paths: the scale is undone exactly where it was
/// applied, and no sum overflows on the way (saturating at the end would
/// keep the image finite but wrong).
#[test]
fn a_bright_environment_lights_as_its_dim_copy_times_the_scale() -> Result<()> {
    for_each_backend(|_, context| {
        for (path, factor) in IblPath::ALL
            .into_iter()
            .flat_map(|path| [(path, 2.0f32.powi(20)), (path, 2.0f32.powi(125))])
        {
            let dim = render_final(
                context,
                EnvironmentSource::Uniform([2.0, 1.0, 0.5]),
                path,
                Precision::F32,
                false,
            )?;
            let bright = render_final(
                context,
                EnvironmentSource::Uniform([2.0 * factor, factor, 0.5 * factor]),
                path,
                Precision::F32,
                false,
            )?;
            // Unshaded pixels show their colour whatever the light: the
            // environment's share is the image less the one under no light.
            let dark = render_final(
                context,
                EnvironmentSource::Uniform([0.0; 3]),
                path,
                Precision::F32,
                false,
            )?;
            let mut worst = (0.0f64, 0usize);
            for (i, ((d, b), z)) in dim.iter().zip(&bright).zip(&dark).enumerate() {
                for c in 0..3 {
                    let (d, b, z) = (f64::from(d[c]), f64::from(b[c]), f64::from(z[c]));
                    if d - z > 1e-3 {
                        let ratio = (b - z) / (d - z) / f64::from(factor);
                        if (ratio - 1.0).abs() > worst.0 {
                            worst = ((ratio - 1.0).abs(), i);
                        }
                    }
                }
            }
            // f16 textures of the prefiltered path round both alike.
            ensure!(
                worst.0 < 2e-3,
                "{} path: bright / dim / {factor:e} is off by {:.3e} at pixel ({}, {}): \
                 dim {:?}, bright {:?}",
                path.cli_name(),
                worst.0,
                worst.1 as u32 % WIDTH,
                worst.1 as u32 / WIDTH,
                dim[worst.1],
                bright[worst.1],
            );
        }
        Ok(())
    })
}
