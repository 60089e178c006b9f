//! `ubershade bench --lighting ibl` (DESIGN.md §6, issue 13 item 5): the
//! environment paths on `material-test` under the procedural sky, lit by
//! the environment alone, against a converged reference path
//! ([`IBL_CONVERGED_SPP`] samples per pixel):
//! - the reference path at each of [`IBL_REFERENCE_SPP`]: its time is that
//!   of reaching that many samples from a restart (1 spp: one frame), its
//!   error that image's;
//! - the prefiltered path: the time of one frame (the prefilter itself runs
//!   once, in the warm-up, and is reported on its own line);
//! - the filtered path at each of [`IBL_FILTERED_SAMPLES`] specular samples
//!   per pixel: the time of one frame (its resources are built with the
//!   prefiltered path's, in the warm-up);
//! - the baseline the targets divide by: the same scene with one point
//!   light and no environment, timed on its own first and then again
//!   alternately with every other record's timed frames (or repeats): each
//!   record's [`BenchRecord::baseline_ms`] comes from the same seconds as
//!   its own time. Timed apart, minutes away, the baseline moved 36–57 ms
//!   between runs on this machine and took the filtered ratio from 1.76 to
//!   2.41 with the filtered frame unchanged (docs/environment.md).
//!
//! Shared by the command and the editor's Performance window.

use anyhow::{Context, Result, bail};
use ubershade_renderer::Renderer;
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::environment::{Environment, IblPath};
use ubershade_renderer::gpu_faults::RenderDevice;
use ubershade_renderer::renderer::MAX_SAMPLES_PER_FRAME;
use ubershade_renderer::scene::{Precision, Scene, ViewSettings};

use super::image_error::image_error;
use super::record::{
    BenchRecord, LIGHTING_FILTERED, LIGHTING_POINT, LIGHTING_PREFILTERED, LIGHTING_REFERENCE,
};
use super::timing::{Timing, final_texels, renderer_for, summarize, time_frames, timed};

/// The scene of the IBL sweep.
pub const IBL_SCENE: &str = "material-test";
/// Samples per pixel of the reference path's records.
pub const IBL_REFERENCE_SPP: [u32; 5] = [1, 4, 16, 64, 256];
/// Specular samples per pixel of the filtered path's records.
pub const IBL_FILTERED_SAMPLES: [u32; 4] = [8, 16, 32, 64];
/// Samples per pixel of the converged reference every record is compared with.
pub const IBL_CONVERGED_SPP: u32 = 4096;
/// Timed repeats of a reference record that takes many frames (≥ 16 spp):
/// each repeat is already a sum of frames.
const LONG_REPEATS: usize = 3;

/// What one IBL measurement needs.
#[derive(Clone, Debug)]
pub struct IblSweep {
    pub width: u32,
    pub height: u32,
    /// Timed frames per record (repeats of a long reference record: at
    /// most [`LONG_REPEATS`]).
    pub frames: usize,
    pub warmup: usize,
    /// Samples per pixel of the converged reference ([`IBL_CONVERGED_SPP`]
    /// on the command line).
    pub converged_spp: u32,
}

/// `material-test` under the sky, lit by it alone, on `path`.
pub fn ibl_scene(path: IblPath) -> Result<(Scene, ViewSettings)> {
    let mut scene = builtin_scene(IBL_SCENE)?;
    scene.environment = Some(Environment {
        path,
        ..Environment::default()
    });
    let view = ViewSettings {
        environment_only: true,
        ..scene.view
    };
    Ok((scene, view))
}

/// `material-test` with its first point light only and no environment.
pub fn baseline_scene() -> Result<Scene> {
    let mut scene = builtin_scene(IBL_SCENE)?;
    scene.lights.truncate(1);
    scene.light_cloud = None;
    scene.environment = None;
    Ok(scene)
}

fn record(lighting: &str, spp: Option<u32>, frames: usize, times: Vec<f64>) -> BenchRecord {
    let (median, min, max) = summarize(times);
    BenchRecord {
        scene: IBL_SCENE.into(),
        lights: u32::from(lighting == LIGHTING_POINT),
        culling: "naive".into(),
        precision: Precision::F32.cli_name().into(),
        encoding: "octahedral".into(),
        frames: frames as u32,
        ms_median: median,
        ms_min: min,
        ms_max: max,
        rmse: f64::NAN,
        max_abs: f64::NAN,
        flip_mean: f64::NAN,
        lighting: lighting.into(),
        spp,
        passes: None,
        baseline_ms: None,
    }
}

/// `frames` timed frames of `scene` after `warmup` untimed ones, in ms.
fn timed_frames(
    renderer: &mut Renderer,
    scene: &Scene,
    view: &ViewSettings,
    (warmup, frames): (usize, usize),
    timing: &mut Timing,
) -> Result<Vec<f64>> {
    time_frames(renderer, &mut timing.gpu, (warmup, frames), |r| {
        r.render(&scene.camera, view)?;
        Ok(())
    })
}

/// ", 1.52× one point light (41.0 ms beside it)" for a record with an
/// interleaved baseline.
fn beside_baseline(r: &BenchRecord) -> String {
    r.baseline_ms.map_or(String::new(), |ms| {
        format!(
            ", {:.2}× one point light ({ms:.1} ms beside it)",
            r.ms_median / ms
        )
    })
}

/// The baseline (one point light) kept ready, timed one frame at a time
/// alternately with another record's timed frames.
struct Baseline {
    renderer: Renderer,
    scene: Scene,
    /// The frames timed since the last [`Baseline::take`].
    times: Vec<f64>,
}

impl Baseline {
    /// Times one baseline frame (kept until [`Baseline::take`]).
    fn frame(&mut self, timing: &mut Timing) -> Result<()> {
        let (scene, view) = (&self.scene, self.scene.view);
        let ms = timed(&mut self.renderer, &mut timing.gpu, |r| {
            r.render(&scene.camera, &view)?;
            Ok(())
        })?;
        self.times.push(ms);
        Ok(())
    }

    /// The median of the frames timed since the last call.
    fn take(&mut self) -> f64 {
        summarize(std::mem::take(&mut self.times)).0
    }
}

/// Renders from a restart until `spp` samples per pixel; returns the time
/// (sum of its frames).
fn accumulate(
    renderer: &mut Renderer,
    scene: &Scene,
    view: &ViewSettings,
    spp: u32,
    timing: &mut Timing,
) -> Result<f64> {
    let view = ViewSettings { spp, ..*view };
    renderer
        .environment_mut()
        .set_samples_per_frame(spp.min(MAX_SAMPLES_PER_FRAME));
    renderer.environment_mut().restart();
    let mut total = 0.0;
    loop {
        total += timed(renderer, &mut timing.gpu, |r| {
            r.render(&scene.camera, &view)?;
            Ok(())
        })?;
        if renderer.environment().samples() >= spp {
            return Ok(total);
        }
    }
}

/// The record of a fast path (one frame per image): its frames timed after
/// at least one untimed one (which builds its resources), each after a
/// baseline frame, its last image against `converged`.
fn fast_path_record(
    (renderer, scene, view): (&mut Renderer, &Scene, &ViewSettings),
    (lighting, spp): (&str, Option<u32>),
    (sweep, baseline): (&IblSweep, &mut Baseline),
    converged: &[[f32; 4]],
    timing: &mut Timing,
) -> Result<BenchRecord> {
    let frames = sweep.frames.max(1);
    timed_frames(renderer, scene, view, (sweep.warmup.max(1), 0), timing)?;
    let mut times = Vec::with_capacity(frames);
    for _ in 0..frames {
        baseline.frame(timing)?;
        times.extend(timed_frames(renderer, scene, view, (0, 1), timing)?);
    }
    let record = record(lighting, spp, frames, times);
    scored(record, renderer, (converged, sweep), baseline)
}

/// `r` with the error of `renderer`'s last frame against the `converged`
/// image and the baseline frames timed beside it.
fn scored(
    mut r: BenchRecord,
    renderer: &Renderer,
    (converged, sweep): (&[[f32; 4]], &IblSweep),
    baseline: &mut Baseline,
) -> Result<BenchRecord> {
    let error = image_error(
        converged,
        &final_texels(renderer)?,
        sweep.width,
        sweep.height,
    )?;
    r.baseline_ms = Some(baseline.take());
    (r.rmse, r.max_abs, r.flip_mean) = (error.rmse, error.max_abs, error.flip_mean);
    Ok(r)
}

/// The reference path's record at `spp`: its accumulations from a
/// restart timed (fewer repeats from 16 spp), each beside a baseline frame,
/// and its error against the `converged` image.
fn reference_record(
    (renderer, scene, view): (&mut Renderer, &Scene, &ViewSettings),
    spp: u32,
    (sweep, baseline): (&IblSweep, &mut Baseline),
    converged: &[[f32; 4]],
    timing: &mut Timing,
) -> Result<BenchRecord> {
    let frames = sweep.frames.max(1);
    let repeats = if spp >= 16 {
        frames.min(LONG_REPEATS)
    } else {
        frames
    };
    let mut times = Vec::new();
    for i in 0..sweep.warmup.min(1) + repeats {
        let timed_repeat = i >= sweep.warmup.min(1);
        if timed_repeat {
            baseline.frame(timing)?;
        }
        let ms = accumulate(renderer, scene, view, spp, timing)?;
        if timed_repeat {
            times.push(ms);
        }
    }
    let record = record(LIGHTING_REFERENCE, Some(spp), repeats, times);
    scored(record, renderer, (converged, sweep), baseline)
}

/// The prefiltered path's record, with its prefilter's times in the
/// progress line.
fn prefiltered_record(
    gpu: &RenderDevice,
    (sweep, baseline): (&IblSweep, &mut Baseline),
    converged: &[[f32; 4]],
    timing: &mut Timing,
    progress: &mut dyn FnMut(&str),
) -> Result<BenchRecord> {
    let (scene, view) = ibl_scene(IblPath::Prefiltered)?;
    let mut renderer = renderer_for(gpu, &scene, view, (sweep.width, sweep.height))?;
    let r = fast_path_record(
        (&mut renderer, &scene, &view),
        (LIGHTING_PREFILTERED, None),
        (sweep, baseline),
        converged,
        timing,
    )?;
    let prefilter = renderer
        .environment()
        .prefilter_times()
        .context("the prefiltered path was built")?;
    progress(&format!(
        "{IBL_SCENE} under the sky, prefiltered: {:.2} ms, rmse {:.2e}, FLIP {:.4}{} (prefilter: chain {:.1} ms GPU, irradiance and mips {:.1} ms CPU, albedo tables {:.0} ms CPU)",
        r.ms_median,
        r.rmse,
        r.flip_mean,
        beside_baseline(&r),
        prefilter.gpu_ms,
        prefilter.cpu_ms,
        prefilter.table_ms
    ));
    Ok(r)
}

/// The filtered path's records, at each sample count of
/// `IBL_FILTERED_SAMPLES` (one renderer: a count is a setting, nothing is
/// rebuilt); `cancelled` is checked between them.
fn filtered_records(
    gpu: &RenderDevice,
    (sweep, baseline): (&IblSweep, &mut Baseline),
    converged: &[[f32; 4]],
    timing: &mut Timing,
    progress: &mut dyn FnMut(&str),
    cancelled: &dyn Fn() -> bool,
) -> Result<Vec<BenchRecord>> {
    let (mut scene, view) = ibl_scene(IblPath::Filtered)?;
    let mut renderer = renderer_for(gpu, &scene, view, (sweep.width, sweep.height))?;
    let mut records = Vec::new();
    for samples in IBL_FILTERED_SAMPLES {
        if cancelled() {
            bail!("the measurement was cancelled");
        }
        let mut environment = scene.environment.clone().context("an IBL scene")?;
        environment.filtered_samples = samples;
        scene.environment = Some(environment.clone());
        renderer.apply(ubershade_renderer::Edit::EnvironmentSettings(Box::new(
            environment,
        )))?;
        let r = fast_path_record(
            (&mut renderer, &scene, &view),
            (LIGHTING_FILTERED, Some(samples)),
            (sweep, &mut *baseline),
            converged,
            timing,
        )?;
        progress(&format!(
            "{IBL_SCENE} under the sky, filtered {samples} samples: {:.2} ms, rmse {:.2e}, FLIP {:.4}{}",
            r.ms_median,
            r.rmse,
            r.flip_mean,
            beside_baseline(&r)
        ));
        records.push(r);
    }
    Ok(records)
}

/// Measures the IBL records (baseline, reference at each spp, prefiltered, filtered)
/// on `gpu`; `progress` gets a line per record, `cancelled` is checked
/// between records.
pub fn measure_ibl(
    gpu: &RenderDevice,
    sweep: &IblSweep,
    timing: &mut Timing,
    progress: &mut dyn FnMut(&str),
    cancelled: &dyn Fn() -> bool,
) -> Result<Vec<BenchRecord>> {
    let (width, height) = (sweep.width, sweep.height);
    let frames = sweep.frames.max(1);
    let mut records = Vec::new();
    // The baseline: one point light, no environment.
    let scene = baseline_scene()?;
    let mut renderer = renderer_for(gpu, &scene, scene.view, (width, height))?;
    let times = timed_frames(
        &mut renderer,
        &scene,
        &scene.view,
        (sweep.warmup, frames),
        timing,
    )?;
    let mut baseline = Baseline {
        renderer,
        scene,
        times: Vec::new(),
    };
    let point = record(LIGHTING_POINT, None, frames, times);
    progress(&format!(
        "{IBL_SCENE} one point light: {:.2} ms",
        point.ms_median
    ));
    records.push(point);

    // The reference path: converged first, then each spp.
    let (scene, view) = ibl_scene(IblPath::Reference)?;
    let mut renderer = renderer_for(gpu, &scene, view, (width, height))?;
    let converged_spp = sweep.converged_spp.max(1);
    let converged_ms = accumulate(&mut renderer, &scene, &view, converged_spp, timing)?;
    let converged = final_texels(&renderer)?;
    progress(&format!(
        "{IBL_SCENE} under the sky: converged reference, {converged_spp} spp in {converged_ms:.0} ms"
    ));
    for spp in IBL_REFERENCE_SPP {
        if cancelled() {
            bail!("the measurement was cancelled");
        }
        let r = reference_record(
            (&mut renderer, &scene, &view),
            spp,
            (sweep, &mut baseline),
            &converged,
            timing,
        )?;
        progress(&format!(
            "{IBL_SCENE} under the sky, reference {spp} spp: {:.2} ms, rmse {:.2e}, FLIP {:.4}{}",
            r.ms_median,
            r.rmse,
            r.flip_mean,
            beside_baseline(&r)
        ));
        records.push(r);
    }

    // The prefiltered path.
    if cancelled() {
        bail!("the measurement was cancelled");
    }
    let r = prefiltered_record(gpu, (sweep, &mut baseline), &converged, timing, progress)?;
    records.push(r);

    // The filtered path, at each sample count.
    records.extend(filtered_records(
        gpu,
        (sweep, &mut baseline),
        &converged,
        timing,
        progress,
        cancelled,
    )?);
    Ok(records)
}
