//! The viewport: the renderer's output texture registered with egui and
//! re-rendered every frame at the panel's size in physical pixels, and the
//! viewport's pointer input (its keys are commands, `shell/commands.rs`):
//! left drag orbit, middle drag pan, wheel zoom, right drag spins the light
//! cloud, double click frames the selection. During a slow drag it renders
//! at a fraction of that size ([`AdaptiveResolution`]).
//!
//! GPU faults (docs/reliability-gpu.md):
//! - A panel less than a pixel wide or high (a window minimized to 0×0, a
//!   panel squeezed out) renders nothing; the renderer keeps its size.
//! - A g-buffer layout switch that fails to build is a toast and a status
//!   bar note; the previous layout keeps rendering.
//! - A lost device is noticed every frame ([`RenderDevice::device_lost`]), said
//!   in a toast, the status bar (and the window title when eframe's own
//!   device is gone), and the renderer is rebuilt from the scene the
//!   editor keeps in memory, every edit included: on eframe's device if it
//!   still works, else on a fresh device from [`GpuContext::headless`],
//!   whose image reaches egui as a CPU-uploaded texture.

pub mod adaptive;
mod frame_steps;
pub mod legends;
pub mod probe;
pub mod texture;

use std::time::{Duration, Instant};

use eframe::egui;
use eframe::egui_wgpu::{self, wgpu};
use ubershade_renderer::gpu::{GpuContext, required_limits};
use ubershade_renderer::gpu_faults::RenderDevice;
use ubershade_renderer::renderer::{DEFAULT_ERROR_TARGET, DisplaySchedule};
use ubershade_renderer::{Renderer, RendererOptions};

use crate::editor::compare::Compare;
use crate::editor::document::state::{EditorState, Selection};
use crate::editor::viewport::adaptive::AdaptiveResolution;
use crate::editor::viewport::texture::{cpu_texture, native_texture};
use frame_steps::{
    draw_a_side, note_first_frame, paint_error, refine_between_frames, resize_adaptively,
    stop_after_failed_frame,
};

/// Radians of orbit per point of drag.
const ORBIT_SPEED: f32 = 0.01;
/// Zoom factor exponent per point of scroll.
const ZOOM_SPEED: f32 = 0.002;
/// Device losses the viewport recovers from before it gives up (a GPU
/// that keeps failing would otherwise be retried every frame).
pub const MAX_DEVICE_RECOVERIES: u32 = 3;
/// The renderer's size before the panel has one.
const INITIAL_SIZE: (u32, u32) = (640, 480);

/// How the renderer's output reaches egui.
enum Display {
    /// The renderer runs on eframe's device: its output texture is
    /// registered with egui (the id, and the renderer's
    /// `output_generation` it was registered for).
    Native(Option<(egui::TextureId, u64)>),
    /// The renderer runs on a device egui does not own (rebuilt after a
    /// device loss): the output is read back and uploaded every frame.
    Cpu(Option<egui::TextureHandle>),
}

/// The editor's viewport.
pub struct Viewport {
    renderer: Option<Renderer>,
    /// eframe's device and its fault watch (none in headless tests).
    eframe_gpu: Option<RenderDevice>,
    display: Display,
    /// Why the viewport cannot render (shown in its place).
    pub error: Option<String>,
    /// The last device loss and what the viewport did about it (status bar).
    pub device_notice: Option<String>,
    /// Device losses recovered from so far.
    device_recoveries: u32,
    /// CPU time of the last frame's render call (submit included), ms.
    pub frame_ms: f32,
    /// `"<adapter> (<backend>)"`.
    pub adapter: String,
    /// A Ctrl+click at this physical pixel, for the pixel probe.
    pub probe_request: Option<(u32, u32)>,
    /// Where the viewport was laid out in the last frame, in points.
    pub shown_rect: Option<egui::Rect>,
    /// A/B compare: the held A side and how the two are shown.
    pub compare: Compare,
    /// Syncs that changed the renderer's scene (part of the compare key).
    edits_applied: u64,
    /// Seconds from the start of the last load to its first frame.
    pub load_to_first_frame: Option<f64>,
    /// Lower resolution during slow drags (`adaptive.rs`).
    pub adaptive: AdaptiveResolution,
    /// When the reference path's refined sums are drawn next.
    display_schedule: DisplaySchedule,
    /// When the last refinement ended (the UI's own frame is the time
    /// from there to the next).
    refined_at: Option<Instant>,
    /// The relative error at which the reference path stops (the
    /// Environment window sets it; 0: at the sample target).
    pub error_target: f32,
}

impl Viewport {
    /// A viewport on eframe's device (or an error if it lacks something).
    pub fn new(render_state: Option<&egui_wgpu::RenderState>, state: &EditorState) -> Self {
        let mut viewport = Viewport::empty();
        let Some(render_state) = render_state else {
            viewport.error = Some("eframe started without wgpu".into());
            return viewport;
        };
        let info = render_state.adapter.get_info();
        viewport.adapter = format!("{} ({:?})", info.name, info.backend);
        let gpu = RenderDevice::new(render_state.device.clone(), render_state.queue.clone());
        let renderer = required_limits(&render_state.adapter)
            .and_then(|_| Renderer::new(&gpu, renderer_options(INITIAL_SIZE, state)));
        match renderer {
            Ok(renderer) => viewport.renderer = Some(renderer),
            Err(e) => viewport.error = Some(e.to_string()),
        }
        viewport.eframe_gpu = Some(gpu);
        viewport
    }

    /// A viewport around an existing renderer (tests: no egui texture).
    pub fn with_renderer(renderer: Renderer, adapter: String) -> Self {
        Viewport {
            renderer: Some(renderer),
            adapter,
            ..Viewport::empty()
        }
    }

    fn empty() -> Self {
        Viewport {
            renderer: None,
            eframe_gpu: None,
            display: Display::Native(None),
            error: None,
            device_notice: None,
            device_recoveries: 0,
            frame_ms: 0.0,
            adapter: String::new(),
            probe_request: None,
            shown_rect: None,
            compare: Compare::default(),
            edits_applied: 0,
            load_to_first_frame: None,
            adaptive: AdaptiveResolution::default(),
            display_schedule: DisplaySchedule::default(),
            refined_at: None,
            error_target: DEFAULT_ERROR_TARGET,
        }
    }

    pub fn renderer(&self) -> Option<&Renderer> {
        self.renderer.as_ref()
    }

    pub fn renderer_mut(&mut self) -> Option<&mut Renderer> {
        self.renderer.as_mut()
    }

    /// Device losses the viewport has recovered from.
    pub fn device_recoveries(&self) -> u32 {
        self.device_recoveries
    }

    /// Rebuilds the renderer if its device was lost (see the module docs).
    fn check_device(
        &mut self,
        ctx: &egui::Context,
        state: &mut EditorState,
        render_state: Option<&egui_wgpu::RenderState>,
    ) {
        let Some(reason) = self.renderer.as_ref().and_then(|r| r.gpu().device_lost()) else {
            return;
        };
        let now = ctx.input(|i| i.time);
        let (size, backend) = self.renderer.take().map_or((INITIAL_SIZE, None), |old| {
            (old.size(), Some(old.gpu().device.adapter_info().backend))
        });
        self.release_texture(render_state);
        let eframe_lost = self
            .eframe_gpu
            .as_ref()
            .is_some_and(|gpu| gpu.watch.lost().is_some());
        if eframe_lost {
            // egui draws nothing on a lost device; the title bar is the
            // window manager's and still says it.
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(format!(
                "ubershade — GPU device lost ({reason}); save the scene and restart"
            )));
        }
        if self.device_recoveries >= MAX_DEVICE_RECOVERIES {
            self.error = Some(format!(
                "The GPU device was lost again ({reason}) after {MAX_DEVICE_RECOVERIES} recoveries. \
                 The scene is safe in memory: save it (File → Save scene) and restart."
            ));
            return;
        }
        self.device_recoveries += 1;
        match self.rebuild(state, size, backend) {
            Ok(on) => {
                let notice = format!("GPU device lost ({reason}); viewport rebuilt on {on}");
                log::warn!("{notice}");
                state.toast(now, notice.clone(), true);
                self.device_notice = Some(notice);
                ctx.request_repaint();
            }
            Err(e) => {
                self.error = Some(format!(
                    "The GPU device was lost ({reason}) and no new renderer could be built: {e}. \
                     The scene is safe in memory: save it (File → Save scene)."
                ));
            }
        }
    }

    /// A new renderer for the scene in memory: on eframe's device unless
    /// that one is lost, else on a fresh device of the lost one's backend
    /// (or any). Returns the adapter it runs on.
    fn rebuild(
        &mut self,
        state: &mut EditorState,
        size: (u32, u32),
        backend: Option<wgpu::Backend>,
    ) -> ubershade_renderer::Result<String> {
        let config = renderer_options(size, state);
        let eframe_gpu = self
            .eframe_gpu
            .as_ref()
            .filter(|gpu| gpu.watch.lost().is_none());
        let (renderer, display) = match eframe_gpu {
            Some(gpu) => (Renderer::new(gpu, config)?, Display::Native(None)),
            None => {
                let context = match backend {
                    Some(backend) => GpuContext::headless(wgpu::Backends::from(backend))
                        .or_else(|_| GpuContext::headless_from_env()),
                    None => GpuContext::headless_from_env(),
                }?;
                self.adapter = context.describe();
                (
                    Renderer::new(&context.render_device(), config)?,
                    Display::Cpu(None),
                )
            }
        };
        self.renderer = Some(renderer);
        self.display = display;
        // The document holds every edit: upload it whole.
        state.needs_upload = true;
        Ok(self.adapter.clone())
    }

    /// Forgets the egui texture of the current renderer's output.
    fn release_texture(&mut self, render_state: Option<&egui_wgpu::RenderState>) {
        if let (Display::Native(Some((id, _))), Some(render_state)) = (&self.display, render_state)
        {
            render_state.renderer.write().free_texture(id);
        }
        self.display = Display::Native(None);
    }

    /// Sends the document's pending changes to the renderer.
    pub fn sync(&mut self, state: &mut EditorState) {
        let Some(renderer) = self.renderer.as_mut() else {
            return;
        };
        if state.needs_upload || !state.pending_edits.is_empty() {
            self.edits_applied += 1;
        }
        if state.needs_upload {
            state.needs_upload = false;
            state.pending_edits.clear();
            if let Err(e) = renderer.upload(&state.scene) {
                self.error = Some(e.to_string());
            }
            return;
        }
        for edit in state.pending_edits.drain(..) {
            if let Err(e) = renderer.apply(edit) {
                self.error = Some(e.to_string());
            }
        }
    }

    fn handle_pointer(
        &mut self,
        ctx: &egui::Context,
        response: &egui::Response,
        state: &mut EditorState,
    ) {
        let camera = &mut state.scene.camera;
        if response.dragged_by(egui::PointerButton::Primary) {
            let delta = response.drag_delta();
            camera.orbit(-delta.x * ORBIT_SPEED, delta.y * ORBIT_SPEED);
        }
        if response.dragged_by(egui::PointerButton::Middle) {
            let delta = response.drag_delta();
            let scale = 1.0 / response.rect.height().max(1.0);
            camera.pan(-delta.x * scale, delta.y * scale);
        }
        if response.dragged_by(egui::PointerButton::Secondary)
            && let Some(cloud) = state.scene.light_cloud.as_mut()
        {
            cloud.spin += response.drag_delta().x * ORBIT_SPEED;
            state.lights_changed();
        }
        if response.hovered() {
            let scroll = ctx.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                state.scene.camera.zoom((-scroll * ZOOM_SPEED).exp());
            }
        }
        if response.double_clicked() {
            frame_selection(state);
        }
        if response.clicked()
            && ctx.input(|i| i.modifiers.command)
            && let Some(pos) = response.interact_pointer_pos()
        {
            let local = (pos - response.rect.min) * ctx.pixels_per_point();
            self.probe_request = Some((local.x.max(0.0) as u32, local.y.max(0.0) as u32));
        }
    }

    /// Draws the viewport into `ui` (all its space), handling its input.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        state: &mut EditorState,
        render_state: Option<&egui_wgpu::RenderState>,
    ) {
        let ctx = ui.ctx().clone();
        let Some((response, (width, height))) = self.take_input(ui, state, render_state) else {
            return;
        };
        let Some(renderer) = self.renderer.as_mut() else {
            return;
        };
        // The one hook of adaptive resolution: a smaller size during a slow
        // drag (egui stretches the image over the panel).
        let interacting = ctx.dragged_id().is_some() || response.is_pointer_button_down_on();
        let (width, height) = resize_adaptively(
            (&mut self.adaptive, renderer),
            (width, height),
            (interacting, self.frame_ms),
            &ctx,
        );
        // While comparing, both sides take a sample per frame (A's renderer
        // is drawn every frame beside B's), else B refines between frames.
        let comparing = self.compare.held().is_some();
        let controls = renderer.environment_mut();
        controls.set_refinement(!comparing);
        controls.set_error_target(self.error_target);
        let now = ctx.input(|i| i.time);
        let (camera, view) = (&state.scene.camera, &state.scene.view);
        let current = renderer.environment().frame_is_current(camera, view);
        // The reference path refines between frames; the frame is drawn
        // again only at the display schedule's times (or on any change).
        if current && renderer.environment().refining(view) && !self.display_schedule.due(now) {
            if let Err(e) = refine_between_frames(renderer, view, &mut self.refined_at) {
                self.error = Some(e);
                return;
            }
            ctx.request_repaint_after(REFINE_REPAINT_DELAY);
            self.paint(ui, response.rect, render_state);
            return;
        }
        let start = Instant::now();
        if let Err(e) = renderer.render(&state.scene.camera, &state.scene.view)
            && stop_after_failed_frame(renderer, e, state, &ctx, &mut self.error)
        {
            return;
        }
        note_first_frame(&mut self.load_to_first_frame, state, &ctx);
        self.compare.free_textures(render_state);
        self.compare.split_handle(ui, response.rect);
        if matches!(self.display, Display::Native(_)) {
            let a = &mut self.compare;
            draw_a_side(
                a,
                (&ctx, renderer),
                (width, height),
                state,
                self.edits_applied,
            );
        }
        // Both sides' cost while comparing (adaptive resolution reads it).
        self.frame_ms = start.elapsed().as_secs_f32() * 1e3;
        if renderer.environment().refining(&state.scene.view) {
            self.display_schedule.displayed(now, !current);
            // A drawn frame is not the UI's cost.
            self.refined_at = None;
            ctx.request_repaint_after(REFINE_REPAINT_DELAY);
        } else if comparing && renderer.environment().needs_samples(&state.scene.view) {
            ctx.request_repaint_after(REFINE_REPAINT_DELAY);
        }
        self.paint(ui, response.rect, render_state);
    }

    /// The panel's response to this frame's input (orbit, pan, zoom, the
    /// probe's click), after a lost device is rebuilt and the document's
    /// edits are sent, and the size to render at; `None` shows nothing
    /// (an error instead, or a panel without pixels).
    fn take_input(
        &mut self,
        ui: &mut egui::Ui,
        state: &mut EditorState,
        render_state: Option<&egui_wgpu::RenderState>,
    ) -> Option<(egui::Response, (u32, u32))> {
        let response = ui.allocate_rect(ui.max_rect(), egui::Sense::click_and_drag());
        self.shown_rect = Some(response.rect);
        if let Some(error) = &self.error {
            paint_error(ui, response.rect, error);
            return None;
        }
        let ctx = ui.ctx().clone();
        self.handle_pointer(&ctx, &response, state);
        self.check_device(&ctx, state, render_state);
        self.sync(state);
        // Nothing to render into a panel without pixels.
        let size = render_size(response.rect.size(), ctx.pixels_per_point())?;
        Some((response, size))
    }

    /// Shows the renderer's last output in `rect` (through the compare
    /// split while comparing).
    fn paint(
        &mut self,
        ui: &mut egui::Ui,
        rect: egui::Rect,
        render_state: Option<&egui_wgpu::RenderState>,
    ) {
        let (Some(render_state), Some(renderer)) = (render_state, self.renderer.as_ref()) else {
            return;
        };
        let ctx = ui.ctx().clone();
        let native = matches!(self.display, Display::Native(_));
        let id = match &mut self.display {
            Display::Native(texture) => native_texture(render_state, renderer, texture),
            Display::Cpu(texture) => match renderer.readback().output() {
                Ok(image) => cpu_texture(&ctx, texture, &image),
                Err(e) => {
                    self.error = Some(e.to_string());
                    return;
                }
            },
        };
        if !(native && self.compare.paint(ui, rect, Some(render_state), id)) {
            ui.painter().image(
                id,
                rect,
                egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                egui::Color32::WHITE,
            );
        }
    }
}

/// The pause between two UI frames of a refinement: the event loop reads
/// input in it (and a test harness settles: it waits only for immediate
/// repaints).
const REFINE_REPAINT_DELAY: Duration = Duration::from_millis(1);

/// The renderer's options for the document at `size` (its passes
/// specialized to the document's material models).
fn renderer_options((width, height): (u32, u32), state: &EditorState) -> RendererOptions {
    RendererOptions::for_scene(&state.scene, state.scene.view, width, height)
}

/// The renderer's size for a panel of `size` points: physical pixels, or
/// `None` while the panel is less than a pixel wide or high. eframe never
/// resizes its surface to 0×0 (it skips zero-sized resizes and minimized
/// windows), but the central panel can still be squeezed to nothing; the
/// renderer is then left at its size instead of being resized to 0.
pub fn render_size(size: egui::Vec2, pixels_per_point: f32) -> Option<(u32, u32)> {
    let (width, height) = (
        (size.x * pixels_per_point).floor(),
        (size.y * pixels_per_point).floor(),
    );
    // `>=` is false for NaN too.
    (width >= 1.0 && height >= 1.0).then_some((width as u32, height as u32))
}

/// Points the camera at the selected object (or the whole scene).
pub fn frame_selection(state: &mut EditorState) {
    let bounds = match state.selection {
        Selection::Object(index) => state.scene.objects.get(index).and_then(|object| {
            let (lo, hi) = state.scene.meshes.get(object.mesh)?.bounds()?;
            let a = object.transform.transform_point3(lo);
            let b = object.transform.transform_point3(hi);
            Some((a.min(b), a.max(b)))
        }),
        _ => None,
    }
    .or_else(|| state.scene.bounds());
    if let Some((lo, hi)) = bounds {
        state.scene.camera.frame_bounds(lo, hi);
    }
}
