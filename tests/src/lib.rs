//! Shared helpers of ubershade's integration tests: the backends under test,
//! the built binary, rendering a scene offscreen, and FLIP statistics.
//!
//! GPU tests run on every backend named by `UBERSHADE_TEST_BACKENDS`
//! (default `vulkan,gl`: Mesa lavapipe and llvmpipe on a machine without a
//! GPU). A backend with no adapter is skipped with a note, unless
//! `UBERSHADE_REQUIRE_BACKENDS=1` (set by `.ci/run`), which makes it fail.
//! The backend list and the rule are the renderer's
//! ([`ubershade_renderer::gpu::test_contexts`]), shared with the editor's
//! and the renderer's own tests.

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

/// Runs `test` once per backend under test
/// ([`ubershade_renderer::gpu::test_contexts`]: `UBERSHADE_TEST_BACKENDS`,
/// required with `UBERSHADE_REQUIRE_BACKENDS=1`), each with a fresh device.
pub fn for_each_backend(mut test: impl FnMut(&str, &GpuContext) -> Result<()>) -> Result<()> {
    let _guard = GPU_LOCK
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let mut ran = 0;
    for name in ubershade_renderer::gpu::backend_names_under_test() {
        // One device at a time: a context per backend, dropped before the next.
        let context = match GpuContext::headless(wgpu::Backends::from_comma_list(&name)) {
            Ok(context) => context,
            Err(error) if !ubershade_renderer::gpu::backends_required() => {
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
    let mut renderer = context.uploaded_renderer(scene, view, width, height)?;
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
    let out = renderer.readback().output()?;
    image::RgbaImage::from_raw(out.width, out.height, out.bytes).context("output size mismatch")
}

/// The project root (parent of `tests/`).
pub fn project_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from(".."), Path::to_path_buf)
}

/// The test corpus for the test `test`
/// ([`ubershade_renderer::testdata::corpus_dir_for`]): `None` is a skip,
/// already noted; an error when the corpus is named but absent, or required
/// (`UBERSHADE_REQUIRE_CORPUS=1`) and missing.
pub fn corpus_dir_for(test: &str) -> Result<Option<PathBuf>> {
    ubershade_renderer::testdata::corpus_dir_for(test).map_err(anyhow::Error::msg)
}

/// [`for_each_backend`] on the built-in scene `name`, built once.
pub fn for_each_backend_on(
    name: &str,
    mut test: impl FnMut(&str, &GpuContext, &Scene) -> Result<()>,
) -> Result<()> {
    let scene = ubershade_renderer::builtin::builtin_scene(name)?;
    for_each_backend(|backend, context| test(backend, context, &scene))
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

/// Runs the built `ubershade` with `args` (stdin closed) and fails unless
/// it exits 0, naming the arguments and its stderr; gives its output.
pub fn run_ubershade<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> Result<std::process::Output> {
    let output = std::process::Command::new(ubershade_bin()?)
        .args(args)
        .stdin(std::process::Stdio::null())
        .output()?;
    if !output.status.success() {
        let shown: Vec<_> = args.iter().map(|a| a.as_ref().to_string_lossy()).collect();
        bail!(
            "ubershade {} failed: {}",
            shown.join(" "),
            String::from_utf8_lossy(&output.stderr)
        );
    }
    Ok(output)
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

/// The absolute floor of [`ChannelComparison`]'s relative error: where
/// both values are below it, a difference counts relative to the floor,
/// not to the (tiny) values, so f32 rounding on a nearly black pixel is not
/// magnified without bound. With the tests' bound of 1e-3 this allows an
/// absolute 1e-6 on a black pixel, while light the GPU wrongly adds to it
/// (0.01, or even 1e-4: well under one 8-bit step) fails by orders of
/// magnitude.
pub const RELATIVE_ERROR_FLOOR: f64 = 1e-3;

/// The symmetric relative error `|a − b| / max(|a|, |b|, floor)`: a pixel
/// where only one side is dark is compared as strictly as a bright one.
pub fn relative_error(a: f64, b: f64, floor: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(floor)
}

/// Every channel of every pixel of a GPU image against a reference, with
/// the symmetric relative error of [`relative_error`]: nothing is skipped,
/// dark pixels included. Non-finite values fail at once.
#[derive(Clone, Debug)]
pub struct ChannelComparison {
    /// Image width, to name a pixel by (x, y).
    width: usize,
    floor: f64,
    /// Values compared.
    pub compared: usize,
    /// The largest relative error, and where: (pixel, channel, got, want).
    pub worst: f64,
    worst_at: Option<(usize, usize, f64, f64)>,
    /// The largest absolute difference.
    pub max_abs: f64,
    sum: f64,
}

impl ChannelComparison {
    /// A comparison of an image `width` pixels wide, with error floor `floor`.
    pub fn new(width: usize, floor: f64) -> Self {
        ChannelComparison {
            width: width.max(1),
            floor,
            compared: 0,
            worst: 0.0,
            worst_at: None,
            max_abs: 0.0,
            sum: 0.0,
        }
    }

    /// Adds channel `channel` of pixel `pixel`: `got` (the image under test)
    /// against `want` (the reference).
    pub fn add(&mut self, pixel: usize, channel: usize, got: f64, want: f64) -> Result<()> {
        if !(got.is_finite() && want.is_finite()) {
            bail!(
                "pixel {} channel {channel}: non-finite value: got {got}, reference {want}",
                self.pixel_name(pixel)
            );
        }
        let error = relative_error(got, want, self.floor);
        self.compared += 1;
        self.sum += error;
        self.max_abs = self.max_abs.max((got - want).abs());
        if error > self.worst || self.worst_at.is_none() {
            self.worst = error;
            self.worst_at = Some((pixel, channel, got, want));
        }
        Ok(())
    }

    /// Mean relative error over every value compared.
    pub fn mean(&self) -> f64 {
        self.sum / self.compared.max(1) as f64
    }

    fn pixel_name(&self, pixel: usize) -> String {
        format!("{pixel} ({}, {})", pixel % self.width, pixel / self.width)
    }

    /// Where the worst error is, for a message.
    pub fn worst_place(&self) -> String {
        match self.worst_at {
            Some((pixel, channel, got, want)) => format!(
                "pixel {} channel {channel}: {got} vs reference {want}",
                self.pixel_name(pixel)
            ),
            None => "nothing compared".into(),
        }
    }

    /// Fails unless the worst relative error is at most `bound`, naming the
    /// worst pixel, the values and the count compared.
    pub fn check(&self, what: &str, bound: f64) -> Result<()> {
        if self.compared == 0 {
            bail!("{what}: no value compared");
        }
        if self.worst > bound {
            bail!(
                "{what}: relative error {:e} > {bound:e} (floor {:e}) at {}; {} values compared, max abs {:e}",
                self.worst,
                self.floor,
                self.worst_place(),
                self.compared,
                self.max_abs
            );
        }
        Ok(())
    }

    /// One line for the log: the count compared and the errors.
    pub fn summary(&self) -> String {
        format!(
            "{} values compared (floor {:e}): max relative {:e}, mean {:e}, max abs {:e}",
            self.compared,
            self.floor,
            self.worst,
            self.mean(),
            self.max_abs
        )
    }
}

/// Compares every pixel of `renderer`'s last frame, seen from `camera`,
/// with the CPU reference shading of its own g-buffer (f64,
/// [`ubershade_renderer::reference::deferred`]); prints the comparison and
/// fails, naming `what`, beyond `bound` relative, unless every channel of
/// every pixel was compared, or unless the frame shows the background and
/// every material model.
pub fn check_against_cpu_shading(
    renderer: &Renderer,
    camera: &ubershade_renderer::scene::OrbitCamera,
    (what, bound): (&str, f64),
) -> Result<()> {
    let gbuffer = renderer.readback().gbuffer_all()?;
    let lighting = renderer
        .scene()
        .map(|s| s.lighting(camera))
        .unwrap_or_default();
    let mut comparison = ChannelComparison::new(gbuffer.width as usize, RELATIVE_ERROR_FLOOR);
    let mut models = std::collections::BTreeSet::new();
    for (i, texel) in gbuffer.final_radiance.iter().enumerate() {
        let surface = gbuffer.surface(i);
        models.insert(surface.material_id.abs());
        let expected = lighting.shade(&surface);
        for c in 0..3 {
            comparison.add(i, c, f64::from(texel[c]), expected[c])?;
        }
    }
    eprintln!("{what}: {}, material ids {models:?}", comparison.summary());
    comparison.check(what, bound)?;
    let all_models = ubershade_renderer::scene::MaterialModel::ALL.len();
    if models.len() != all_models + 1 {
        bail!("{what}: the frame must show the background and every model, saw {models:?}");
    }
    let pixels = gbuffer.final_radiance.len();
    if comparison.compared != pixels * 3 {
        bail!(
            "{what}: {} values compared, expected every channel of {pixels} pixels",
            comparison.compared
        );
    }
    Ok(())
}

/// Fails, naming `what` and the count, unless `renderer`'s environment
/// holds `expected` samples per pixel.
pub fn ensure_samples(renderer: &Renderer, expected: u32, what: &str) -> Result<()> {
    let samples = renderer.environment().samples();
    if samples != expected {
        bail!("{what}: {samples} samples per pixel, expected {expected}");
    }
    Ok(())
}
