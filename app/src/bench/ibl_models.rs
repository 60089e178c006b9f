//! The per-model error table of `bench --lighting ibl` (issue 26): one
//! sphere per model at three widths each (anisotropic and bounded Ward
//! included), lit by an environment alone, each fast path against a
//! converged reference: the mean per-pixel relative error of luminance
//! over the lit pixels, and the error of the total energy. Two
//! environments: the procedural sky (its sun at 150° of yaw, so it lights
//! the front) and [`write_outdoor_exr`], a generated outdoor map with a
//! sun of 1° (radiance 6·10⁴, 90 % of the map's power), clouds, two bright
//! windows and a chequered ground.

use std::path::Path;

use anyhow::{Context, Result, bail};
use ubershade_renderer::environment::{Environment, EnvironmentSource, IblPath};
use ubershade_renderer::gpu_faults::RenderDevice;
use ubershade_renderer::renderer::MAX_SAMPLES_PER_FRAME;
use ubershade_renderer::scene::{Scene, ViewSettings};
use ubershade_renderer::scene_file::SceneFile;

use super::timing::renderer_for;

/// Side of each sphere's image.
pub const MODEL_IMAGE_SIDE: u32 = 128;
/// A sphere's material per case: (label, RON fields).
pub const MODEL_CASES: [(&str, &str); 22] = [
    ("lambertian", "model: Lambertian, diffuse: (0.8, 0.8, 0.8)"),
    ("blinn-phong e 10", "model: BlinnPhong, exponent: 10.0"),
    ("blinn-phong e 60", "model: BlinnPhong, exponent: 60.0"),
    ("blinn-phong e 400", "model: BlinnPhong, exponent: 400.0"),
    ("cook-torrance m 0.1", "model: CookTorrance, m: 0.1"),
    ("cook-torrance m 0.3", "model: CookTorrance, m: 0.3"),
    ("cook-torrance m 0.6", "model: CookTorrance, m: 0.6"),
    ("ward α 0.05", "model: Ward, alpha: 0.05"),
    ("ward α 0.2", "model: Ward, alpha: 0.2"),
    ("ward α 0.5", "model: Ward, alpha: 0.5"),
    (
        "ward-aniso 0.05 / 0.4",
        "model: WardAniso, alpha_x: 0.05, alpha_y: 0.4",
    ),
    (
        "ward-aniso 0.1 / 0.2",
        "model: WardAniso, alpha_x: 0.1, alpha_y: 0.2",
    ),
    (
        "ward-aniso 0.3 / 0.6",
        "model: WardAniso, alpha_x: 0.3, alpha_y: 0.6",
    ),
    (
        "bounded ward-aniso 0.4 / 0.06",
        "model: WardAniso, variant: Bounded, alpha_x: 0.4, alpha_y: 0.06",
    ),
    (
        "bounded ward-aniso 0.2 / 0.05",
        "model: WardAniso, variant: Bounded, alpha_x: 0.2, alpha_y: 0.05",
    ),
    (
        "bounded ward-aniso 0.5 / 0.3",
        "model: WardAniso, variant: Bounded, alpha_x: 0.5, alpha_y: 0.3",
    ),
    ("ggx α 0.05", "model: Ggx, alpha_x: 0.05, alpha_y: 0.05"),
    ("ggx α 0.2", "model: Ggx, alpha_x: 0.2, alpha_y: 0.2"),
    ("ggx α 0.5", "model: Ggx, alpha_x: 0.5, alpha_y: 0.5"),
    (
        "ggx-aniso 0.05 / 0.4",
        "model: Ggx, alpha_x: 0.05, alpha_y: 0.4",
    ),
    (
        "ggx-aniso 0.1 / 0.3",
        "model: Ggx, alpha_x: 0.1, alpha_y: 0.3",
    ),
    (
        "ggx-aniso 0.3 / 0.6",
        "model: Ggx, alpha_x: 0.3, alpha_y: 0.6",
    ),
];
/// The fast paths each case measures: (column label, path, filtered samples).
pub const MODEL_FAST_PATHS: [(&str, IblPath, u32); 4] = [
    ("prefiltered", IblPath::Prefiltered, 0),
    ("filtered 16", IblPath::Filtered, 16),
    ("filtered 32", IblPath::Filtered, 32),
    ("filtered 64", IblPath::Filtered, 64),
];
/// The reference path's columns, in samples per pixel.
pub const MODEL_REFERENCE_SPP: [u32; 3] = [1, 16, 256];
/// Samples per pixel of the converged reference of each case.
pub const MODEL_CONVERGED_SPP: u32 = 2048;
/// A pixel is lit when the converged reference's luminance exceeds this.
const LIT_LUMINANCE: f64 = 1e-3;

/// One environment the table measures under.
pub struct ModelEnvironment {
    pub name: String,
    pub source: EnvironmentSource,
    pub rotation_deg: f32,
}

/// One row: a case under an environment, and per column (the fast paths,
/// then the reference's spp) the mean relative error and the energy error.
#[derive(Clone, Debug)]
pub struct ModelErrorRow {
    pub environment: String,
    pub case: String,
    pub errors: Vec<(f64, f64)>,
}

/// The columns' labels, in the rows' order.
pub fn column_labels() -> Vec<String> {
    MODEL_FAST_PATHS
        .iter()
        .map(|(label, _, _)| (*label).to_string())
        .chain(
            MODEL_REFERENCE_SPP
                .iter()
                .map(|spp| format!("reference {spp} spp")),
        )
        .collect()
}

/// The sphere of `case` under `environment` on `path`.
fn model_scene(fields: &str, environment: &ModelEnvironment, path: IblPath) -> Result<Scene> {
    // kd 0.1 and ks 0.5 unless the case sets the diffuse colour.
    let base = if fields.contains("diffuse") {
        ""
    } else {
        "diffuse: (0.1, 0.1, 0.1), specular: (0.5, 0.5, 0.5), "
    };
    let text = format!(
        "(name: \"ibl model\", meshes: [Sphere(radius: 1.0, segments: 96, rings: 48)], \
         materials: [(name: \"m\", {base}{fields})], \
         objects: [(name: \"o\", mesh: 0, material: 0)], lights: [], ambient: (0.0, 0.0, 0.0), \
         background: (0.0, 0.0, 0.0), \
         camera: (target: (0.0, 0.0, 0.0), distance: 3.0, yaw: 0.0, pitch: 0.35, \
         fov_y_degrees: 45.0, near: 0.05, far: 200.0))"
    );
    let origin = Path::new("bench sphere");
    let mut scene = SceneFile::parse(&text, origin)?.build(Path::new("."), origin)?;
    scene.environment = Some(Environment {
        source: environment.source.clone(),
        rotation_deg: environment.rotation_deg,
        background: false,
        path,
        ..Environment::default()
    });
    Ok(scene)
}

/// The final image's luminance per pixel after `spp` samples (reference)
/// or one frame (the fast paths).
fn luminance_image(gpu: &RenderDevice, scene: &Scene, spp: u32) -> Result<Vec<f64>> {
    let view = ViewSettings {
        spp: spp.max(1),
        ..scene.view
    };
    let side = MODEL_IMAGE_SIDE;
    let mut renderer = renderer_for(gpu, scene, view, (side, side))?;
    renderer
        .environment_mut()
        .set_samples_per_frame(spp.clamp(1, MAX_SAMPLES_PER_FRAME));
    renderer.render(&scene.camera, &view)?;
    while renderer.environment().needs_samples(&view) {
        renderer.render(&scene.camera, &view)?;
    }
    Ok(super::timing::final_texels(&renderer)?
        .iter()
        .map(|t| 0.2126 * f64::from(t[0]) + 0.7152 * f64::from(t[1]) + 0.0722 * f64::from(t[2]))
        .collect())
}

/// Mean relative error over the lit pixels of `reference`, and the energy
/// error Σ test / Σ reference − 1 over them.
pub fn relative_errors(reference: &[f64], test: &[f64]) -> (f64, f64) {
    let (mut sum, mut count, mut energy_test, mut energy_reference) = (0.0, 0usize, 0.0, 0.0);
    for (r, t) in reference.iter().zip(test) {
        if *r > LIT_LUMINANCE {
            sum += (t - r).abs() / r;
            count += 1;
            energy_test += t;
            energy_reference += r;
        }
    }
    (
        sum / count.max(1) as f64,
        energy_test / energy_reference - 1.0,
    )
}

/// Measures every case under every environment, against a reference of
/// `converged_spp`; `progress` gets a line per row.
pub fn measure_model_errors(
    gpu: &RenderDevice,
    environments: &[ModelEnvironment],
    converged_spp: u32,
    progress: &mut dyn FnMut(&str),
    cancelled: &dyn Fn() -> bool,
) -> Result<Vec<ModelErrorRow>> {
    let mut rows = Vec::new();
    for environment in environments {
        for (case, fields) in MODEL_CASES {
            if cancelled() {
                bail!("the measurement was cancelled");
            }
            let reference_scene = model_scene(fields, environment, IblPath::Reference)?;
            let converged = luminance_image(gpu, &reference_scene, converged_spp)?;
            let mut errors = Vec::new();
            for (_, path, samples) in MODEL_FAST_PATHS {
                let mut scene = model_scene(fields, environment, path)?;
                if samples > 0 {
                    scene
                        .environment
                        .as_mut()
                        .context("a model scene has an environment")?
                        .filtered_samples = samples;
                }
                errors.push(relative_errors(
                    &converged,
                    &luminance_image(gpu, &scene, 1)?,
                ));
            }
            for spp in MODEL_REFERENCE_SPP {
                let image = luminance_image(gpu, &reference_scene, spp)?;
                errors.push(relative_errors(&converged, &image));
            }
            let row = ModelErrorRow {
                environment: environment.name.clone(),
                case: case.into(),
                errors,
            };
            progress(&format!(
                "{}, {}: {}",
                row.environment,
                row.case,
                format_errors(&row)
            ));
            rows.push(row);
        }
    }
    Ok(rows)
}

fn format_errors(row: &ModelErrorRow) -> String {
    row.errors
        .iter()
        .map(|(error, energy)| format!("{:.1} % ({:+.1} %)", 100.0 * error, 100.0 * energy))
        .collect::<Vec<_>>()
        .join(" | ")
}

/// The table as Markdown: one row per case, each cell "error (energy)".
pub fn markdown(rows: &[ModelErrorRow], converged_spp: u32) -> String {
    let labels = column_labels();
    let mut out = format!(
        "Mean per-pixel relative error of luminance over the lit pixels (total energy), against the reference at {converged_spp} spp, {MODEL_IMAGE_SIDE}×{MODEL_IMAGE_SIDE} (filtered N: N samples per pixel, half for a lobe narrow both ways):\n\n| environment | model | {} |\n|---|---|{}\n",
        labels.join(" | "),
        "---:|".repeat(labels.len())
    );
    for row in rows {
        out += &format!(
            "| {} | {} | {} |\n",
            row.environment,
            row.case,
            format_errors(row)
        );
    }
    out
}

/// Writes the generated outdoor environment (1024 × 512 f32 EXR) to
/// `path`: a blue gradient sky with soft clouds (a sum of 12 seeded
/// sinusoids of the direction), a glow around a sun disc of 1° radius at
/// 20° elevation with radiance (6, 5.5, 4.8)·10⁴, two discs of 6° and
/// radiance 40 (windows), and a chequered ground.
pub fn write_outdoor_exr(path: &Path) -> Result<()> {
    const WIDTH: u32 = 1024;
    const HEIGHT: u32 = 512;
    let direction = |elevation_deg: f64, azimuth: f64| {
        let e = elevation_deg.to_radians();
        [e.cos() * azimuth.sin(), e.sin(), -e.cos() * azimuth.cos()]
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let angle_deg = |a: [f64; 3], b: [f64; 3]| dot(a, b).clamp(-1.0, 1.0).acos().to_degrees();
    let sun = direction(20.0, 2.2);
    let windows = [direction(35.0, -0.8), direction(10.0, 0.9)];
    // Cloud waves: fixed pseudo-random axes, frequencies and phases.
    let mut state = 0x2545_f491_u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let waves: Vec<([f64; 3], f64, f64, f64)> = (0..12)
        .map(|k| {
            let axis = [next() - 0.5, next() - 0.5, next() - 0.5];
            let length = dot(axis, axis).sqrt().max(1e-9);
            (
                axis.map(|c| c / length),
                2.0 + 7.0 * next(),
                std::f64::consts::TAU * next(),
                1.0 / f64::from(k + 1).sqrt(),
            )
        })
        .collect();
    let mut image = image::Rgb32FImage::new(WIDTH, HEIGHT);
    for (x, y, pixel) in image.enumerate_pixels_mut() {
        let u = (f64::from(x) + 0.5) / f64::from(WIDTH);
        let v = (f64::from(y) + 0.5) / f64::from(HEIGHT);
        let d = ubershade_renderer::environment::uv_to_direction(u, v);
        let mut rgb = if d[1] > 0.0 {
            let cloud: f64 = waves
                .iter()
                .map(|(axis, frequency, phase, weight)| {
                    weight * (frequency * dot(d, *axis) + phase).sin()
                })
                .sum();
            let cloud = (0.5 + cloud / 6.0).clamp(0.0, 1.0).powi(3) * 1.5;
            let gradient = 0.3 + 0.7 * (1.0 - d[1]);
            [0.35, 0.5, 0.9].map(|c| c * gradient + cloud)
        } else {
            let chequer = ((u * 64.0).floor() + (v * 64.0).floor()) % 2.0;
            [0.12, 0.1, 0.08].map(|c| c * (0.6 + 0.8 * chequer))
        };
        let to_sun = angle_deg(d, sun);
        let glow = 4.0 * (-to_sun / 4.0).exp();
        for (c, tint) in [1.0, 0.9, 0.7].iter().enumerate() {
            rgb[c] += glow * tint;
        }
        if to_sun < 1.0 {
            rgb = [60_000.0, 55_000.0, 48_000.0];
        }
        if windows.iter().any(|w| angle_deg(d, *w) < 6.0) {
            rgb = rgb.map(|c| c + 40.0);
        }
        *pixel = image::Rgb(rgb.map(|c| c as f32));
    }
    image::DynamicImage::ImageRgb32F(image)
        .save(path)
        .with_context(|| format!("writing the outdoor environment {}", path.display()))?;
    Ok(())
}
