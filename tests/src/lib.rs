//! Shared helpers of ubershade's integration tests: the backends under test,
//! the built binary, rendering a scene offscreen, and FLIP statistics.
//!
//! GPU tests run on every backend named by `UBERSHADE_TEST_BACKENDS`
//! (default `vulkan,gl`: Mesa lavapipe and llvmpipe on a machine without a
//! GPU). A backend with no adapter is skipped with a note, unless
//! `UBERSHADE_REQUIRE_BACKENDS=1` (set by `.ci/run`), which makes it fail.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{Context, Result, bail};
use ubershade_renderer::Renderer;
use ubershade_renderer::gpu::GpuContext;
use ubershade_renderer::readback::ReadbackImage;
use ubershade_renderer::scene::{Scene, ViewSettings};

/// One GPU test at a time: software rasterizers already use every core,
/// and GL contexts are happier not created concurrently.
static GPU_LOCK: Mutex<()> = Mutex::new(());

/// `(name, backends)` of every backend under test.
pub fn backends_under_test() -> Vec<(String, wgpu::Backends)> {
    let names = std::env::var("UBERSHADE_TEST_BACKENDS").unwrap_or_else(|_| "vulkan,gl".into());
    names
        .split(',')
        .map(str::trim)
        .filter(|n| !n.is_empty())
        .map(|n| (n.to_owned(), wgpu::Backends::from_comma_list(n)))
        .collect()
}

fn require_backends() -> bool {
    std::env::var("UBERSHADE_REQUIRE_BACKENDS").is_ok_and(|v| v == "1")
}

/// Runs `test` once per backend under test, each with a fresh device.
pub fn for_each_backend(mut test: impl FnMut(&str, &GpuContext) -> Result<()>) -> Result<()> {
    let _guard = GPU_LOCK
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let mut ran = 0;
    for (name, backends) in backends_under_test() {
        let context = match GpuContext::headless(backends) {
            Ok(context) => context,
            Err(error) if !require_backends() => {
                eprintln!("note: skipping backend {name}: {error}");
                continue;
            }
            Err(error) => bail!("backend {name} is required but unavailable: {error}"),
        };
        eprintln!("backend {name}: {}", context.describe());
        test(&name, &context)
            .with_context(|| format!("on backend {name} ({})", context.describe()))?;
        ran += 1;
    }
    if ran == 0 {
        eprintln!("note: no GPU backend available; GPU test skipped");
    }
    Ok(())
}

/// A renderer with `scene` uploaded and one frame rendered.
pub fn render(
    context: &GpuContext,
    scene: &Scene,
    view: ViewSettings,
    width: u32,
    height: u32,
) -> Result<Renderer> {
    let mut renderer = Renderer::for_scene(context, scene, view, width, height)?;
    renderer.render(&scene.camera, &view)?;
    Ok(renderer)
}

/// A read-back g-buffer slot (or the forward target, read as `Final`) as
/// f32 RGBA texels (f32 bits or halves).
pub fn texels(
    layout: &ubershade_renderer::gbuffer::GbufferLayout,
    slot: ubershade_renderer::gbuffer::GbufferSlot,
    image: &ReadbackImage,
) -> Result<Vec<[f32; 4]>> {
    Ok(ubershade_renderer::readback::GbufferReadback::texels(
        layout, slot, image,
    )?)
}

/// The read-back sRGB output as an image.
pub fn output_image(renderer: &Renderer) -> Result<image::RgbaImage> {
    let out = renderer.read_output()?;
    image::RgbaImage::from_raw(out.width, out.height, out.bytes).context("output size mismatch")
}

/// The project root (parent of `tests/`).
pub fn project_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from(".."), Path::to_path_buf)
}

/// The test corpus: `UBERSHADE_CORPUS`, else `../shared/testdata`.
pub fn corpus_dir() -> PathBuf {
    std::env::var_os("UBERSHADE_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| project_root().join("../shared/testdata"))
}

/// The built `ubershade` binary, next to the test executable's folder.
pub fn ubershade_bin() -> Result<PathBuf> {
    let exe = std::env::current_exe()?;
    let profile_dir = exe
        .parent()
        .and_then(Path::parent)
        .context("test executable has no profile folder")?;
    let bin = profile_dir.join(format!("ubershade{}", std::env::consts::EXE_SUFFIX));
    if !bin.is_file() {
        bail!(
            "{} is missing: build it first (cargo test --workspace builds it)",
            bin.display()
        );
    }
    Ok(bin)
}

/// FLIP statistics of a test image against a reference.
#[derive(Clone, Copy, Debug)]
pub struct FlipStats {
    pub mean: f32,
    pub p99: f32,
    pub max: f32,
}

/// Mean, 99th percentile and max of the FLIP error map.
pub fn flip(reference: &image::RgbaImage, test: &image::RgbaImage) -> Result<FlipStats> {
    if reference.dimensions() != test.dimensions() {
        bail!(
            "size {:?} differs from the golden's {:?}",
            test.dimensions(),
            reference.dimensions()
        );
    }
    let rgb = |img: &image::RgbaImage| {
        image::DynamicImage::ImageRgba8(img.clone())
            .to_rgb8()
            .into_raw()
    };
    let (w, h) = reference.dimensions();
    let error = nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(w, h, &rgb(reference)),
        nv_flip::FlipImageRgb8::with_data(w, h, &rgb(test)),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    let mut values = error.to_vec();
    values.sort_by(f32::total_cmp);
    let mean = values.iter().sum::<f32>() / values.len().max(1) as f32;
    let p99 = values.get(values.len() * 99 / 100).copied().unwrap_or(0.0);
    let max = values.last().copied().unwrap_or(0.0);
    Ok(FlipStats { mean, p99, max })
}
