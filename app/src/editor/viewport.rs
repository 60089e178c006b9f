//! The viewport: the renderer's output texture registered with egui and
//! re-rendered every frame at the panel's size in physical pixels, and the
//! viewport's input — keys 0–9 and w (only while no text field has focus),
//! left drag orbit, middle drag pan, wheel zoom, right drag spins the light
//! cloud, double click frames the selection.

use std::time::Instant;

use eframe::egui;
use eframe::egui_wgpu::{self, wgpu};
use ubershade_renderer::gpu::required_limits;
use ubershade_renderer::scene::ViewMode;
use ubershade_renderer::{Renderer, RendererConfig};

use super::state::{EditorState, Selection};

/// Radians of orbit per point of drag.
const ORBIT_SPEED: f32 = 0.01;
/// Zoom factor exponent per point of scroll.
const ZOOM_SPEED: f32 = 0.002;

/// The editor's viewport.
pub struct Viewport {
    renderer: Option<Renderer>,
    /// The egui texture showing the output, and the renderer's
    /// `output_generation` it was registered for.
    texture: Option<(egui::TextureId, u64)>,
    /// Why the viewport cannot render (shown in its place).
    pub error: Option<String>,
    /// CPU time of the last frame's render call (submit included), ms.
    pub frame_ms: f32,
    /// `"<adapter> (<backend>)"`.
    pub adapter: String,
    /// A Ctrl+click at this physical pixel, for the pixel probe.
    pub probe_request: Option<(u32, u32)>,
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
        let renderer = required_limits(&render_state.adapter).and_then(|_| {
            Renderer::new(
                render_state.device.clone(),
                render_state.queue.clone(),
                RendererConfig {
                    width: 640,
                    height: 480,
                    view: state.scene.view,
                },
            )
        });
        match renderer {
            Ok(renderer) => viewport.renderer = Some(renderer),
            Err(e) => viewport.error = Some(e.to_string()),
        }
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
            texture: None,
            error: None,
            frame_ms: 0.0,
            adapter: String::new(),
            probe_request: None,
        }
    }

    pub fn renderer(&self) -> Option<&Renderer> {
        self.renderer.as_ref()
    }

    pub fn renderer_mut(&mut self) -> Option<&mut Renderer> {
        self.renderer.as_mut()
    }

    /// Sends the document's pending changes to the renderer.
    pub fn sync(&mut self, state: &mut EditorState) {
        let Some(renderer) = self.renderer.as_mut() else {
            return;
        };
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

    /// The viewport's keys: 0–9 pick the view, w toggles the wireframe.
    /// Ignored while a text field has focus.
    pub fn handle_keys(ctx: &egui::Context, state: &mut EditorState) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let typed: Vec<char> = ctx.input(|input| {
            input
                .events
                .iter()
                .filter_map(|e| match e {
                    egui::Event::Text(text) => Some(text.chars().collect::<Vec<_>>()),
                    _ => None,
                })
                .flatten()
                .collect()
        });
        for c in typed {
            if let Some(mode) = ViewMode::from_key(c) {
                state.scene.view.mode = mode;
            } else if c == 'w' || c == 'W' {
                state.scene.view.wireframe = !state.scene.view.wireframe;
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
        let response = ui.allocate_rect(ui.max_rect(), egui::Sense::click_and_drag());
        if let Some(error) = &self.error {
            ui.painter().text(
                response.rect.center(),
                egui::Align2::CENTER_CENTER,
                error,
                egui::FontId::proportional(15.0),
                egui::Color32::LIGHT_RED,
            );
            return;
        }
        let ctx = ui.ctx().clone();
        self.handle_pointer(&ctx, &response, state);
        self.sync(state);
        let pixels_per_point = ctx.pixels_per_point();
        let width = ((response.rect.width() * pixels_per_point) as u32).max(1);
        let height = ((response.rect.height() * pixels_per_point) as u32).max(1);
        let Some(renderer) = self.renderer.as_mut() else {
            return;
        };
        renderer.resize(width, height);
        let start = Instant::now();
        if let Err(e) = renderer.render(&state.scene.camera, &state.scene.view) {
            self.error = Some(e.to_string());
            return;
        }
        self.frame_ms = start.elapsed().as_secs_f32() * 1e3;
        let Some(render_state) = render_state else {
            return;
        };
        // The output texture is reallocated on a resize and on a g-buffer
        // layout switch: re-register it then.
        let generation = renderer.output_generation();
        let mut egui_renderer = render_state.renderer.write();
        let id = match self.texture {
            Some((id, registered)) if registered == generation => id,
            Some((id, _)) => {
                egui_renderer.update_egui_texture_from_wgpu_texture(
                    &render_state.device,
                    renderer.display_view(),
                    wgpu::FilterMode::Linear,
                    id,
                );
                id
            }
            None => egui_renderer.register_native_texture(
                &render_state.device,
                renderer.display_view(),
                wgpu::FilterMode::Linear,
            ),
        };
        self.texture = Some((id, generation));
        ui.painter().image(
            id,
            response.rect,
            egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
            egui::Color32::WHITE,
        );
    }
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
