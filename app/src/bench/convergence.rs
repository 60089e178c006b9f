//! `ubershade bench --lighting convergence` (issue 26 part 3): how long the
//! editor's reference path takes until the image it shows is within mean
//! FLIP [`CONVERGED_FLIP`] of a converged reference, on `material-test`
//! under the sky with its point lights (what Environment → Sky shows), at
//! the editor's viewport size.
//!
//! Two policies, run one after the other on one renderer, timed by the
//! wall clock (the user's wait; the frames are waited for):
//! - **one sample per frame**: the editor before the scheduler, every frame
//!   a whole frame with one more sample, drawn back to back (as if the
//!   editor repainted continuously; it repainted only on input);
//! - **scheduled**: the editor's scheduler: refinement slices of
//!   [`REFINE_BUDGET_PER_UI_FRAME_S`] between frames, frames drawn at the
//!   [`DisplaySchedule`]'s times, pixels and the image stopping at
//!   [`DEFAULT_ERROR_TARGET`].
//!
//! Each shown image is read back and compared with the clock stopped; the
//! one-sample policy is compared at sample counts 5 % apart (so its time is
//! an upper bound within 5 %), the scheduled one at every display. Neither
//! includes egui's own drawing of the window.

use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use serde::Serialize;
use ubershade_renderer::Renderer;
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::environment::Environment;
use ubershade_renderer::gpu_faults::RenderDevice;
use ubershade_renderer::renderer::{
    DEFAULT_ERROR_TARGET, DisplaySchedule, MAX_SAMPLES_PER_FRAME, REFINE_BUDGET_PER_UI_FRAME_S,
};
use ubershade_renderer::scene::{Scene, ViewSettings};

use super::image_error::image_error;
use super::timing::final_texels;
use super::timing::renderer_for;

/// The mean FLIP under which the shown image counts as converged.
pub const CONVERGED_FLIP: f64 = 0.01;
/// Samples per pixel of the converged reference.
pub const CONVERGENCE_REFERENCE_SPP: u32 = 1024;
/// The editor's viewport on a 1280 × 800 screen (the window's default
/// panels): the size the measurement renders at unless told another.
pub const EDITOR_VIEWPORT: (u32, u32) = (743, 750);
/// A policy gives up after this long, seconds.
const GIVE_UP_S: f64 = 600.0;
/// The one-sample policy is compared when its count has grown by this.
const CHECK_GROWTH: f64 = 1.05;

/// One shown image of a policy.
#[derive(Clone, Debug, Serialize)]
pub struct ConvergencePoint {
    pub seconds: f64,
    pub spp: u32,
    pub flip_mean: f64,
    /// The reference path's own estimate, where it made one.
    pub estimated_error: Option<f64>,
}

/// A policy's trace and its time to [`CONVERGED_FLIP`].
#[derive(Clone, Debug, Serialize)]
pub struct ConvergencePolicy {
    pub name: String,
    pub seconds_to_converge: Option<f64>,
    pub points: Vec<ConvergencePoint>,
}

/// What `bench --lighting convergence` writes (convergence.json).
#[derive(Clone, Debug, Serialize)]
pub struct ConvergenceReport {
    pub adapter: String,
    pub size: [u32; 2],
    pub reference_spp: u32,
    pub flip_target: f64,
    pub error_target: f32,
    pub policies: Vec<ConvergencePolicy>,
}

impl ConvergenceReport {
    /// The scheduled policy's time over the one-sample policy's.
    pub fn ratio(&self) -> Option<f64> {
        let time = |name: &str| {
            self.policies
                .iter()
                .find(|p| p.name == name)
                .and_then(|p| p.seconds_to_converge)
        };
        Some(time(SCHEDULED)? / time(ONE_PER_FRAME)?)
    }

    /// The report as markdown (convergence.md).
    pub fn markdown(&self) -> String {
        let mut out = format!(
            "# Reference convergence\n\n`material-test` under the sky with its point lights at {}×{} on {}: \
             wall-clock seconds until the shown image is within mean FLIP {} of a {}-spp reference.\n\n\
             | policy | seconds to FLIP ≤ {} | samples per pixel then | images compared |\n|---|---:|---:|---:|\n",
            self.size[0],
            self.size[1],
            self.adapter,
            self.flip_target,
            self.reference_spp,
            self.flip_target
        );
        for policy in &self.policies {
            let reached = policy
                .points
                .iter()
                .find(|p| p.flip_mean <= self.flip_target);
            out += &format!(
                "| {} | {} | {} | {} |\n",
                policy.name,
                policy
                    .seconds_to_converge
                    .map_or("not within the limit".into(), |s| format!("{s:.1}")),
                reached.map_or("–".into(), |p| p.spp.to_string()),
                policy.points.len()
            );
        }
        if let Some(ratio) = self.ratio() {
            out += &format!("\nScheduled ÷ one sample per frame: **{ratio:.3}**.\n");
        }
        for policy in &self.policies {
            out += &format!(
                "\n## {}\n\n| seconds | spp | mean FLIP | estimated error |\n|---:|---:|---:|---:|\n",
                policy.name
            );
            for p in &policy.points {
                out += &format!(
                    "| {:.2} | {} | {:.4} | {} |\n",
                    p.seconds,
                    p.spp,
                    p.flip_mean,
                    p.estimated_error
                        .map_or("–".into(), |e| format!("±{:.2} %", e * 100.0))
                );
            }
        }
        out
    }
}

pub const ONE_PER_FRAME: &str = "one sample per frame (before)";
pub const SCHEDULED: &str = "scheduled, adaptive stop (after)";

/// `material-test` under the sky, point lights kept (the editor's Sky).
pub fn convergence_scene() -> Result<(Scene, ViewSettings)> {
    let mut scene = builtin_scene("material-test")?;
    scene.environment = Some(Environment::default());
    let view = ViewSettings {
        spp: CONVERGENCE_REFERENCE_SPP,
        ..scene.view
    };
    Ok((scene, view))
}

/// Measures both policies at `size` on `gpu`; `progress` gets a line per
/// stage.
pub fn measure_convergence(
    gpu: &RenderDevice,
    size: (u32, u32),
    progress: &mut dyn FnMut(&str),
) -> Result<ConvergenceReport> {
    let (scene, view) = convergence_scene()?;
    let mut renderer = renderer_for(gpu, &scene, view, size)?;
    // The converged reference: whole passes of many samples, none stopping.
    renderer.environment_mut().set_refinement(false);
    renderer
        .environment_mut()
        .set_samples_per_frame(MAX_SAMPLES_PER_FRAME);
    let start = Instant::now();
    while renderer.environment().needs_samples(&view) {
        renderer.render(&scene.camera, &view)?;
    }
    renderer.gpu().wait_idle()?;
    let converged = final_texels(&renderer)?;
    progress(&format!(
        "converged reference: {} spp in {:.1} s",
        renderer.environment().samples(),
        start.elapsed().as_secs_f64()
    ));
    let compare = |renderer: &Renderer| -> Result<f64> {
        Ok(image_error(&converged, &final_texels(renderer)?, size.0, size.1)?.flip_mean)
    };

    let before = one_sample_per_frame(&mut renderer, (&scene, &view), &compare)?;
    progress(&summary(&before));
    let after = scheduled(&mut renderer, (&scene, &view), &compare)?;
    progress(&summary(&after));
    let info = gpu.device.adapter_info();
    Ok(ConvergenceReport {
        adapter: format!("{} ({:?})", info.name, info.backend),
        size: [size.0, size.1],
        reference_spp: CONVERGENCE_REFERENCE_SPP,
        flip_target: CONVERGED_FLIP,
        error_target: DEFAULT_ERROR_TARGET,
        policies: vec![before, after],
    })
}

fn summary(policy: &ConvergencePolicy) -> String {
    format!(
        "{}: {}",
        policy.name,
        policy.seconds_to_converge.map_or(
            format!("not within mean FLIP {CONVERGED_FLIP} in {GIVE_UP_S} s"),
            |s| format!("mean FLIP ≤ {CONVERGED_FLIP} after {s:.1} s")
        )
    )
}

/// A stopwatch that runs only while the policy works.
struct Clock {
    elapsed: Duration,
    running: Option<Instant>,
}

impl Clock {
    fn new() -> Self {
        Clock {
            elapsed: Duration::ZERO,
            running: Some(Instant::now()),
        }
    }
    fn pause(&mut self) {
        if let Some(start) = self.running.take() {
            self.elapsed += start.elapsed();
        }
    }
    fn resume(&mut self) {
        self.running = Some(Instant::now());
    }
    fn seconds(&self) -> f64 {
        (self.elapsed + self.running.map_or(Duration::ZERO, |s| s.elapsed())).as_secs_f64()
    }
}

fn one_sample_per_frame(
    renderer: &mut Renderer,
    (scene, view): (&Scene, &ViewSettings),
    compare: &dyn Fn(&Renderer) -> Result<f64>,
) -> Result<ConvergencePolicy> {
    renderer.environment_mut().set_refinement(false);
    renderer.environment_mut().set_error_target(0.0);
    renderer.environment_mut().set_samples_per_frame(1);
    renderer.environment_mut().restart();
    let mut policy = ConvergencePolicy {
        name: ONE_PER_FRAME.into(),
        seconds_to_converge: None,
        points: Vec::new(),
    };
    let mut next_check = 1.0f64;
    let mut clock = Clock::new();
    while clock.seconds() < GIVE_UP_S && renderer.environment().needs_samples(view) {
        renderer.render(&scene.camera, view)?;
        renderer.gpu().wait_idle()?;
        let spp = renderer.environment().samples();
        if f64::from(spp) < next_check {
            continue;
        }
        next_check = (f64::from(spp) * CHECK_GROWTH).max(f64::from(spp) + 1.0);
        clock.pause();
        let flip_mean = compare(renderer)?;
        policy.points.push(ConvergencePoint {
            seconds: clock.seconds(),
            spp,
            flip_mean,
            estimated_error: None,
        });
        if flip_mean <= CONVERGED_FLIP {
            policy.seconds_to_converge = Some(clock.seconds());
            break;
        }
        clock.resume();
    }
    Ok(policy)
}

fn scheduled(
    renderer: &mut Renderer,
    (scene, view): (&Scene, &ViewSettings),
    compare: &dyn Fn(&Renderer) -> Result<f64>,
) -> Result<ConvergencePolicy> {
    renderer.environment_mut().set_refinement(true);
    renderer
        .environment_mut()
        .set_error_target(DEFAULT_ERROR_TARGET);
    renderer.environment_mut().set_samples_per_frame(1);
    renderer.environment_mut().restart();
    let mut policy = ConvergencePolicy {
        name: SCHEDULED.into(),
        seconds_to_converge: None,
        points: Vec::new(),
    };
    let budget = Duration::from_secs_f64(REFINE_BUDGET_PER_UI_FRAME_S);
    let mut schedule = DisplaySchedule::default();
    let mut clock = Clock::new();
    let mut first = true;
    loop {
        // A restart leaves no frame to refine: the first is always drawn.
        if renderer.environment().refining(view) && !first && !schedule.due(clock.seconds()) {
            renderer.refine_environment(view, budget)?;
            continue;
        }
        renderer.render(&scene.camera, view)?;
        renderer.gpu().wait_idle()?;
        schedule.displayed(clock.seconds(), first);
        first = false;
        clock.pause();
        let flip_mean = compare(renderer)?;
        policy.points.push(ConvergencePoint {
            seconds: clock.seconds(),
            spp: renderer.environment().samples(),
            flip_mean,
            estimated_error: renderer.environment().estimate().map(|e| e.mean_error),
        });
        if flip_mean <= CONVERGED_FLIP {
            policy.seconds_to_converge = Some(clock.seconds());
            break;
        }
        // Asked after the frame: the one after a restart makes it refine.
        if !renderer.environment().refining(view) || clock.seconds() >= GIVE_UP_S {
            break;
        }
        clock.resume();
    }
    renderer.environment_mut().set_refinement(false);
    Ok(policy)
}

/// Writes convergence.json and convergence.md into `out`.
pub fn write_report(report: &ConvergenceReport, out: &std::path::Path) -> Result<()> {
    let json = out.join("convergence.json");
    let text = serde_json::to_string_pretty(report)?;
    ubershade_renderer::scene_file::write_atomic(&json, text.as_bytes())
        .with_context(|| format!("{}: cannot write the report", json.display()))?;
    let md = out.join("convergence.md");
    ubershade_renderer::scene_file::write_atomic(&md, report.markdown().as_bytes())
        .with_context(|| format!("{}: cannot write the summary", md.display()))?;
    Ok(())
}
