//! Environment light, the fast paths (issue 26): the filtered path against
//! the CPU f64 quadrature under the sky (per model, and over the sun's
//! glints), and the silhouette pixels facing away on both fast paths. The
//! quadrature and the pixel picking are the reference path's
//! (`environment.rs`).

use anyhow::{Result, ensure};
use ubershade_renderer::environment::{Environment, EnvironmentMap, IblPath};
use ubershade_renderer::loading::TextureLimits;
use ubershade_renderer::scene::{BACKGROUND_ID, MaterialModel};
use ubershade_tests::for_each_backend;

use crate::environment::{
    HEIGHT, WIDTH, all_model_pixels, environment_only, errors_against_quadrature, model_pixels,
    shown_luminance,
};

/// Pixels per model the filtered path is checked at.
const FILTERED_PIXELS_PER_MODEL: usize = 8;
/// The filtered path's tripwire: the mean relative error (luminance) of a
/// model's pixels against the CPU quadrature. Looser than issue 26's 3 %
/// target (measured on spheres against a converged reference, in
/// `docs/environment.md`); the measured worst here is printed.
const FILTERED_TRIPWIRE: f64 = 0.06;

/// The filtered path (issue 26) against the CPU f64 quadrature under the
/// sky, rotated so its sun lights the front: per model the mean relative
/// error of luminance at 8 pixels is within the tripwire, and the image is
/// deterministic (two renders are bit-equal: a fixed point set, no noise).
#[test]
fn the_filtered_path_agrees_with_the_cpu_quadrature_under_the_sky() -> Result<()> {
    let environment = Environment {
        background: false,
        rotation_deg: 150.0,
        path: IblPath::Filtered,
        ..Environment::default()
    };
    let scene = environment_only(environment.clone())?;
    let map = EnvironmentMap::from_source(
        &environment.source,
        &TextureLimits::default(),
        &mut Vec::new(),
    )?;
    for_each_backend(|_, context| {
        let mut renderer = context.uploaded_renderer(&scene, scene.view, WIDTH, HEIGHT)?;
        renderer.render(&scene.camera, &scene.view)?;
        let gbuffer = renderer.readback().gbuffer_all()?;
        renderer.render(&scene.camera, &scene.view)?;
        ensure!(
            renderer.readback().gbuffer_all()?.final_radiance == gbuffer.final_radiance,
            "the filtered path is not deterministic: two frames differ"
        );
        let mut rows = Vec::new();
        for model in MaterialModel::ALL {
            if model == MaterialModel::Unshaded {
                continue;
            }
            let pixels = model_pixels(&gbuffer, model, FILTERED_PIXELS_PER_MODEL)?;
            let errors = errors_against_quadrature(&gbuffer, &pixels, &scene, &environment, &map);
            let (mean, worst) = mean_and_worst(&errors);
            rows.push(format!(
                "| {} | {:.2} % | {:.2} % |",
                model.spec().cli_name,
                100.0 * mean,
                100.0 * worst
            ));
            ensure!(
                mean <= FILTERED_TRIPWIRE,
                "{model:?}: the filtered path's mean relative error against the quadrature is {:.2} % (> {:.0} %); per pixel: {errors:.3?}",
                100.0 * mean,
                100.0 * FILTERED_TRIPWIRE
            );
        }
        println!(
            "filtered path ({} samples) against the CPU quadrature, sky rotated 150°:\n| model | mean | worst pixel |\n|---|---:|---:|\n{}",
            environment.filtered_samples,
            rows.join("\n")
        );
        Ok(())
    })
}

/// The glint test's frame: large enough to resolve the sun's glint on the
/// sharpest lobes (material-test's brushed discs, αx 0.05).
const GLINT_WIDTH: u32 = 480;
const GLINT_HEIGHT: u32 = 270;
/// A model's glint: its pixels at least this share of its brightest.
const GLINT_SHARE: f64 = 0.1;
/// Most glint pixels checked per model (the brightest).
const GLINT_PIXELS: usize = 200;
/// Relative error of luminance over a model's glint: the mean and the worst
/// pixel. Measured 0.26 % and 0.75 % (anisotropic Ward); with the coarse
/// points alone 0.95 % and 2.55 %.
const GLINT_MEAN_TRIPWIRE: f64 = 0.006;
const GLINT_WORST_TRIPWIRE: f64 = 0.015;

/// A black map holding only a sun: a disc of `radius_deg` around the sky's
/// sun direction, of radiance `radiance`.
/// The mean and the largest of `errors`.
fn mean_and_worst(errors: &[f64]) -> (f64, f64) {
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    (mean, errors.iter().copied().fold(0.0, f64::max))
}

fn sun_only_map(radius_deg: f64, radiance: f32) -> EnvironmentMap {
    let (width, height) = (512u32, 256u32);
    let sun = ubershade_renderer::environment::SKY_SUN_DIRECTION;
    let cos_radius = radius_deg.to_radians().cos();
    let mut texels = vec![[0.0f32; 3]; (width * height) as usize];
    for row in 0..height {
        let theta = std::f64::consts::PI * (f64::from(row) + 0.5) / f64::from(height);
        for column in 0..width {
            let phi =
                2.0 * std::f64::consts::PI * ((f64::from(column) + 0.5) / f64::from(width) - 0.5);
            let d = [
                theta.sin() * phi.sin(),
                theta.cos(),
                -theta.sin() * phi.cos(),
            ];
            if d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2] >= cos_radius {
                texels[(row * width + column) as usize] = [radiance; 3];
            }
        }
    }
    EnvironmentMap {
        width,
        height,
        texels,
    }
}

/// The filtered path shades the sun with its 2 × 2 coarse points and
/// refines to the 4 × 4 fine ones where they disagree: under a map that is
/// only a sun (so the quadrature is quick), over each model's glint (its
/// pixels at least a tenth of its brightest, where a lobe sharper than the
/// coarse cells needs the fine ones) it agrees with the CPU quadrature.
#[test]
fn the_filtered_paths_sun_glints_agree_with_the_cpu_quadrature() -> Result<()> {
    use ubershade_renderer::environment::{DecodedMap, EnvironmentSource};
    let map = sun_only_map(2.5, 2000.0);
    let origin = std::path::PathBuf::from("sun-only.exr");
    let environment = Environment {
        source: EnvironmentSource::File(origin.clone()),
        decoded: DecodedMap::new(origin, map.clone()),
        background: false,
        rotation_deg: 150.0,
        path: IblPath::Filtered,
        ..Environment::default()
    };
    let scene = environment_only(environment.clone())?;
    for_each_backend(|_, context| {
        let mut renderer =
            context.uploaded_renderer(&scene, scene.view, GLINT_WIDTH, GLINT_HEIGHT)?;
        renderer.render(&scene.camera, &scene.view)?;
        let gbuffer = renderer.readback().gbuffer_all()?;
        let shown = |i: usize| shown_luminance(&gbuffer, i);
        let mut rows = Vec::new();
        for model in MaterialModel::ALL {
            if matches!(model, MaterialModel::Unshaded | MaterialModel::Lambertian) {
                continue;
            }
            let mut glint = all_model_pixels(&gbuffer, model)?;
            glint.sort_by(|a, b| shown(*b).total_cmp(&shown(*a)));
            let brightest = shown(glint[0]);
            glint.retain(|&i| shown(i) >= GLINT_SHARE * brightest);
            glint.truncate(GLINT_PIXELS);
            let errors = errors_against_quadrature(&gbuffer, &glint, &scene, &environment, &map);
            let (mean, worst) = mean_and_worst(&errors);
            rows.push(format!(
                "| {} | {} | {brightest:.1} | {:.2} % | {:.2} % |",
                model.spec().cli_name,
                glint.len(),
                100.0 * mean,
                100.0 * worst
            ));
            ensure!(
                mean <= GLINT_MEAN_TRIPWIRE && worst <= GLINT_WORST_TRIPWIRE,
                "{model:?}: over its glint ({} pixels at least {GLINT_SHARE} of its brightest) the filtered path's relative error against the quadrature is {:.2} % on average (bound {:.1} %) and {:.2} % at worst (bound {:.1} %): the sun is not refined where its coarse points disagree",
                glint.len(),
                100.0 * mean,
                100.0 * GLINT_MEAN_TRIPWIRE,
                100.0 * worst,
                100.0 * GLINT_WORST_TRIPWIRE
            );
        }
        println!(
            "filtered path under a sun alone against the CPU quadrature:\n| model | glint pixels | brightest | mean | worst |\n|---|---:|---:|---:|---:|\n{}",
            rows.join("\n")
        );
        Ok(())
    })
}

/// A faceted sphere of compensated GGX (F0 = 1, kd = 0: albedo 1 at every
/// angle) in the white furnace: its silhouette pixels' interpolated normals
/// face slightly away from the eye.
const SILHOUETTE_SCENE: &str = r#"(
    name: "silhouette",
    meshes: [Sphere(radius: 1.0, segments: 10, rings: 5)],
    materials: [(name: "mirror", model: Ggx, diffuse: (0.0, 0.0, 0.0), specular: (1.0, 1.0, 1.0),
        alpha_x: 0.3, alpha_y: 0.3, multiscatter: true)],
    objects: [(name: "sphere", mesh: 0, material: 0)],
    lights: [],
    camera: (target: (0.0, 0.0, 0.0), distance: 3.2, yaw: 0.3, pitch: 0.2, fov_y_degrees: 42.0, near: 0.1, far: 100.0),
    ambient: (0.0, 0.0, 0.0),
)"#;

/// Pixels whose g-buffer normal faces away from the eye (n·v ≤ 0, at a
/// silhouette) still reflect the furnace on the fast paths, as the
/// reference's clamp of n·v has them do: the filtered path drew no lobe
/// there and showed them black (found on a furnace row of GGX spheres).
#[test]
fn silhouette_pixels_facing_away_still_reflect_on_the_fast_paths() -> Result<()> {
    use ubershade_renderer::scene_file::SceneFile;
    let origin = std::path::Path::new("silhouette.ron");
    let mut scene = SceneFile::parse(SILHOUETTE_SCENE, origin)?.build(origin, origin)?;
    for_each_backend(|_, context| {
        for path in [IblPath::Prefiltered, IblPath::Filtered] {
            scene.environment = Some(Environment {
                path,
                ..Environment::white_furnace()
            });
            let mut renderer = context.uploaded_renderer(&scene, scene.view, WIDTH, HEIGHT)?;
            renderer.render(&scene.camera, &scene.view)?;
            let gbuffer = renderer.readback().gbuffer_all()?;
            let mut facing_away = 0;
            for i in 0..gbuffer.len() {
                let surface = gbuffer.surface(i);
                if surface.material_id == BACKGROUND_ID
                    || surface.normal.dot(-surface.position.normalize()) > 0.0
                {
                    continue;
                }
                facing_away += 1;
                let [r, g, b, _] = gbuffer.final_radiance[i];
                ensure!(
                    r.min(g).min(b) >= 0.5,
                    "{path:?}: pixel {i} (n·v {:.4}) shows ({r}, {g}, {b}) in the furnace: a silhouette pixel whose normal faces away reflects nothing",
                    surface.normal.dot(-surface.position.normalize())
                );
            }
            ensure!(
                facing_away > 0,
                "{path:?}: no pixel's normal faces away: the scene no longer tests the silhouette"
            );
            println!("{path:?}: {facing_away} silhouette pixels facing away, all lit");
        }
        Ok(())
    })
}
