//! The measuring loop of `ubershade bench` (DESIGN.md §6): for each scene
//! and light count, one forward f32 reference frame (the accuracy reference
//! and the speed baseline), then every culling × precision × encoding of
//! the deferred renderer, each timed over `frames` frames after warm-up and
//! compared with the reference.
//!
//! Timing: [`super::timing`] (GPU timestamps where the adapter has them,
//! otherwise CPU time around submit and poll). Error:
//! [`super::image_error`] (RMSE and max abs over the linear RGB of pixels
//! both paths cover, and the mean FLIP of the sRGB images).

use std::collections::BTreeMap;

use anyhow::{Context, Result, bail};
use ubershade_renderer::Renderer;
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::gpu::GpuContext;
use ubershade_renderer::gpu_faults::RenderDevice;
use ubershade_renderer::scene::{Culling, NormalEncoding, Precision, Scene, ViewSettings};

pub use super::image_error::{ImageError, image_difference, image_error};
use super::record::{BenchRecord, BenchReport};
pub use super::timing::{TIMING_CPU, TIMING_GPU, Timing};
use super::timing::{final_texels, renderer_for, summarize, time_frames};

/// The forward reference's row in bench.json: culling "forward".
pub const FORWARD_CULLING: &str = "forward";
/// The forward reference's encoding (it stores no normals).
pub const FORWARD_ENCODING: &str = "none";
/// What one `ubershade bench` run measures.
#[derive(Clone, Debug)]
pub struct Sweep {
    pub scenes: Vec<String>,
    pub lights: Vec<u32>,
    /// What is measured on each (scene, light count).
    pub configurations: Configurations,
    pub width: u32,
    pub height: u32,
    /// Measure the floor of each precision too (`--floor`, [`super::floor`]).
    pub floor: bool,
}

/// The bench's own scenes: many-lights (DESIGN.md §6) and stacked-panels,
/// whose depth complexity of 6 is where deferred shading beats forward.
pub const BENCH_SCENES: [&str; 2] = ["many-lights", "stacked-panels"];

impl Sweep {
    /// The full sweep of DESIGN.md §6, plus auto culling and the
    /// stacked-panels scene.
    pub fn full(width: u32, height: u32) -> Self {
        Sweep {
            scenes: BENCH_SCENES.iter().map(|s| s.to_string()).collect(),
            lights: vec![1, 16, 64, 256, 1024, 4096],
            configurations: Configurations {
                cullings: Culling::ALL.to_vec(),
                precisions: Precision::ALL.to_vec(),
                encodings: NormalEncoding::ALL.to_vec(),
                time_forward: true,
                frames: 20,
                warmup: 3,
            },
            width,
            height,
            floor: false,
        }
    }

    /// `--quick` (issue 5): lights {1, 256, 1024} × {naive, tiled} ×
    /// {f32, compact}, octahedral, 5 frames, many-lights only.
    pub fn quick(width: u32, height: u32) -> Self {
        Sweep {
            scenes: vec!["many-lights".into()],
            lights: vec![1, 256, 1024],
            configurations: Configurations {
                cullings: vec![Culling::Naive, Culling::Tiled],
                precisions: vec![Precision::F32, Precision::Compact],
                encodings: vec![NormalEncoding::Octahedral],
                time_forward: true,
                frames: 5,
                warmup: 2,
            },
            width,
            height,
            floor: false,
        }
    }
}

/// Pass-timed frames after a configuration's `frames` frame-timed ones: a
/// quarter as many, at least 3 (their medians are a breakdown of the frame,
/// not its time, so fewer serve).
pub fn pass_timed_frames(frames: usize) -> usize {
    (frames / 4).max(3)
}

/// The median GPU time of each pass over `frames` frames rendered by
/// `frame` with every pass timed (`FrameTiming::set_pass_timing_every_frame`),
/// by the pass's bench.json key; `None` where the device has no
/// timestamps between passes. The per-pass timestamps are off again after
/// (they would cost the frame-timed frames about 2 %).
pub fn pass_medians(
    renderer: &mut Renderer,
    frames: usize,
    mut frame: impl FnMut(&mut Renderer) -> Result<()>,
) -> Result<Option<BTreeMap<String, f64>>> {
    renderer.timing_mut().set_pass_timing(true)?;
    renderer.timing_mut().set_pass_timing_every_frame(true);
    let samples = pass_samples(renderer, frames, &mut frame);
    let timed = renderer.timing().pass_timings().is_some();
    renderer.timing_mut().set_pass_timing_every_frame(false);
    renderer.timing_mut().set_pass_timing(false)?;
    let samples = samples?;
    Ok(timed.then(|| {
        samples
            .into_iter()
            .map(|(key, times)| (key, summarize(times).0))
            .collect()
    }))
}

/// Each pass's times over `frames` read-back frames (see [`pass_medians`]).
fn pass_samples(
    renderer: &mut Renderer,
    frames: usize,
    frame: &mut impl FnMut(&mut Renderer) -> Result<()>,
) -> Result<BTreeMap<String, Vec<f64>>> {
    let mut samples: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    let mut measured = 0;
    // Read-backs lag a frame or two: a few extra frames bring the last in.
    for _ in 0..frames + PASS_TIMING_LAG_FRAMES {
        let before = renderer.timing().pass_timing_frames();
        frame(renderer)?;
        renderer.timing_mut().finish_frame_gpu_ms()?;
        if renderer.timing().pass_timing_frames() == before {
            continue;
        }
        for timing in renderer.timing().pass_timings().unwrap_or_default() {
            samples
                .entry(timing.pass.key().to_owned())
                .or_default()
                .push(f64::from(timing.ms));
        }
        measured += 1;
        if measured == frames {
            break;
        }
    }
    Ok(samples)
}

/// Frames past the last pass-timed one that its read-back may take.
const PASS_TIMING_LAG_FRAMES: usize = 3;

/// A bench scene with `lights` lights: its light cloud resized, and each
/// light's range scaled by √(scene's count / lights), so that the lights'
/// combined footprint (count × range²) and the image's brightness stay
/// those of the scene as authored. This is the usual many-lights setup:
/// at the authored range, 1024 lights would each still reach a fifth of
/// the frame, and no culling could separate them. A scene without a cloud
/// gets the default one.
pub fn bench_scene(name: &str, lights: u32) -> Result<Scene> {
    let mut scene = builtin_scene(name).with_context(|| format!("bench scene {name}"))?;
    let authored = scene.light_cloud.map(|c| c.count.max(1));
    scene.set_light_cloud_count(lights);
    if let (Some(authored), Some(cloud)) = (authored, scene.light_cloud.as_mut()) {
        cloud.light_range *= (authored as f32 / lights.max(1) as f32).sqrt();
    }
    Ok(scene)
}

/// The configurations measured on each scene: every culling × precision ×
/// encoding, `frames` timed frames after `warmup`.
#[derive(Clone, Debug)]
pub struct Configurations {
    pub cullings: Vec<Culling>,
    pub precisions: Vec<Precision>,
    pub encodings: Vec<NormalEncoding>,
    /// Whether the forward reference is timed too (its image is always
    /// rendered, once, as the error reference).
    pub time_forward: bool,
    /// Timed frames per configuration.
    pub frames: usize,
    /// Untimed frames first (layout rebuild, tile lists, caches).
    pub warmup: usize,
}

impl Configurations {
    /// How many there are, the forward reference included.
    pub fn count(&self) -> usize {
        usize::from(self.time_forward)
            + self.cullings.len() * self.precisions.len() * self.encodings.len()
    }
}

/// Measures one scene (`name` in the records; its lights as they are) at
/// `width × height`: the forward f32 reference frame, then every
/// configuration. Appends one record each; `progress` gets a line per
/// record, and `cancelled` is checked between configurations.
#[allow(clippy::too_many_arguments)]
pub fn measure_scene(
    gpu: &RenderDevice,
    (name, scene): (&str, &Scene),
    (width, height): (u32, u32),
    configurations: &Configurations,
    timing: &mut Timing,
    records: &mut Vec<BenchRecord>,
    progress: &mut dyn FnMut(&str),
    cancelled: &dyn Fn() -> bool,
) -> Result<()> {
    let mut renderer = renderer_for(gpu, scene, scene.view, (width, height))?;
    let lights = scene.all_lights().len() as u32;
    let frames = configurations.frames.max(1);
    // The forward f32 reference: the image every row is compared with.
    renderer.render_forward(&scene.camera)?;
    let reference = renderer.readback().forward()?.rgba;
    if configurations.time_forward {
        let record = forward_record(&mut renderer, (name, scene), configurations, timing)?;
        progress(&format!(
            "{name} {lights} lights forward: {:.2} ms",
            record.ms_median
        ));
        records.push(record);
    }
    for &precision in &configurations.precisions {
        for &encoding in &configurations.encodings {
            for &culling in &configurations.cullings {
                if cancelled() {
                    bail!("the measurement was cancelled");
                }
                let view = ViewSettings {
                    precision,
                    encoding,
                    culling,
                    ..ViewSettings::default()
                };
                let times = time_frames(
                    &mut renderer,
                    &mut timing.gpu,
                    (configurations.warmup, frames),
                    |r| Ok(r.render(&scene.camera, &view).map(|_| ())?),
                )?;
                let passes = pass_medians(&mut renderer, pass_timed_frames(frames), |r| {
                    r.render(&scene.camera, &view)?;
                    Ok(())
                })?;
                let error = final_error(&renderer, &reference, (width, height))?;
                let (median, min, max) = summarize(times);
                progress(&format!(
                    "{name} {lights} lights {}/{}/{}: {median:.2} ms, rmse {:.2e}, FLIP {:.4}",
                    culling.cli_name(),
                    precision.cli_name(),
                    encoding.cli_name(),
                    error.rmse,
                    error.flip_mean
                ));
                records.push(point_light_record(
                    (name, lights),
                    [
                        culling.cli_name(),
                        precision.cli_name(),
                        encoding.cli_name(),
                    ],
                    (frames, (median, min, max)),
                    error,
                    passes,
                ));
            }
        }
    }
    Ok(())
}

/// The last frame's final radiance against `reference` (`size`).
fn final_error(
    renderer: &Renderer,
    reference: &[[f32; 4]],
    (width, height): (u32, u32),
) -> Result<ImageError> {
    image_error(reference, &final_texels(renderer)?, width, height)
}

/// The forward f32 reference's record: its frames of `scene` timed.
fn forward_record(
    renderer: &mut Renderer,
    (name, scene): (&str, &Scene),
    configurations: &Configurations,
    timing: &mut Timing,
) -> Result<BenchRecord> {
    let frames = configurations.frames.max(1);
    let times = time_frames(
        renderer,
        &mut timing.gpu,
        (configurations.warmup, frames),
        |r| Ok(r.render_forward(&scene.camera)?),
    )?;
    let (median, min, max) = summarize(times);
    let lights = scene.all_lights().len() as u32;
    let exact = ImageError {
        rmse: 0.0,
        max_abs: 0.0,
        flip_mean: 0.0,
    };
    let configuration = [FORWARD_CULLING, Precision::F32.cli_name(), FORWARD_ENCODING];
    // The forward frame is one pass.
    let passes = None;
    Ok(point_light_record(
        (name, lights),
        configuration,
        (frames, (median, min, max)),
        exact,
        passes,
    ))
}

/// A point-light record of scene `name` with `lights`: the configuration
/// ([culling, precision, encoding] names), its frames' (median, min, max)
/// times, its error and its passes.
fn point_light_record(
    (name, lights): (&str, u32),
    [culling, precision, encoding]: [&str; 3],
    (frames, (median, min, max)): (usize, (f64, f64, f64)),
    error: ImageError,
    passes: Option<std::collections::BTreeMap<String, f64>>,
) -> BenchRecord {
    BenchRecord {
        scene: name.into(),
        lights,
        culling: culling.into(),
        precision: precision.into(),
        encoding: encoding.into(),
        frames: frames as u32,
        ms_median: median,
        ms_min: min,
        ms_max: max,
        rmse: error.rmse,
        max_abs: error.max_abs,
        flip_mean: error.flip_mean,
        lighting: crate::bench::record::LIGHTING_POINT.into(),
        spp: None,
        passes,
        baseline_ms: None,
    }
}

/// Runs `sweep`, reporting progress lines through `progress`.
pub fn run(gpu: &GpuContext, sweep: &Sweep, mut progress: impl FnMut(&str)) -> Result<BenchReport> {
    let configurations = &sweep.configurations;
    let mut records = Vec::new();
    let mut timing = Timing::default();
    for scene_name in &sweep.scenes {
        for &lights in &sweep.lights {
            let scene = bench_scene(scene_name, lights)?;
            measure_scene(
                &gpu.render_device(),
                (scene_name, &scene),
                (sweep.width, sweep.height),
                configurations,
                &mut timing,
                &mut records,
                &mut progress,
                &|| false,
            )?;
        }
    }
    let floor = match sweep.scenes.first() {
        Some(scene_name) if sweep.floor => super::floor::measure_floor(
            &gpu.render_device(),
            &bench_scene(scene_name, 1)?,
            (sweep.width, sweep.height),
            &configurations.precisions,
            (configurations.warmup, configurations.frames),
            &mut timing,
            &mut progress,
        )?,
        _ => Vec::new(),
    };
    let info = gpu.adapter.get_info();
    Ok(BenchReport {
        adapter: info.name,
        backend: format!("{:?}", info.backend),
        size: [sweep.width, sweep.height],
        records,
        timing: timing.name().into(),
        floor,
    })
}

#[cfg(test)]
#[path = "tests/measure.rs"]
mod tests;
