//! The editor: an eframe shell around the deferred viewport. Menu bar on
//! top, the scene outline on the left, the inspector on the right, a status
//! bar at the bottom, and the viewport in the middle.

pub mod compare;
pub mod document;
pub mod files;
pub mod inspector;
pub mod shell;
pub mod viewport;
pub mod windows;

#[cfg(test)]
mod tests;

use std::sync::Arc;

use anyhow::{Result, anyhow};
use eframe::egui;
use eframe::egui_wgpu::{self, wgpu};
use ubershade_renderer::gpu::{instance_flags, required_limits};
use ubershade_renderer::scene::{Scene, ViewMode};
use ubershade_renderer::tangents::TangentMethod;

use document::state::{EditorState, Selection};
use shell::commands::Command;
use viewport::Viewport;

/// eframe storage key of the recent-files list.
const RECENT_KEY: &str = "ubershade.recent";

/// How long a toast stays, seconds.
const TOAST_SECONDS: f64 = 4.0;

/// Opens the editor window on `scene`.
pub fn run(scene: Scene) -> Result<()> {
    let mut wgpu_options = egui_wgpu::WgpuConfiguration::default();
    if let egui_wgpu::WgpuSetup::CreateNew(create) = &mut wgpu_options.wgpu_setup {
        create.instance_descriptor.flags = instance_flags(create.instance_descriptor.flags);
        create.device_descriptor = Arc::new(|adapter: &wgpu::Adapter| wgpu::DeviceDescriptor {
            label: Some("ubershade editor"),
            required_features: ubershade_renderer::gpu::optional_features(adapter),
            // If the adapter misses something, ask for what it has; the
            // viewport then shows which capability is missing.
            required_limits: required_limits(adapter).unwrap_or_else(|_| adapter.limits()),
            ..Default::default()
        });
    }
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("ubershade")
            .with_inner_size([1400.0, 860.0])
            .with_drag_and_drop(true),
        renderer: eframe::Renderer::Wgpu,
        wgpu_options,
        ..Default::default()
    };
    eframe::run_native(
        "ubershade",
        options,
        Box::new(move |cc| Ok(Box::new(EditorApp::new(cc, scene)))),
    )
    .map_err(|e| anyhow!("cannot open the window: {e}"))
}

/// The editor application.
pub struct EditorApp {
    pub state: EditorState,
    pub viewport: Viewport,
    thumbnails: inspector::Thumbnails,
    files: files::actions::Files,
    lobe: inspector::lobe_plot::LobePlotState,
    albedo: inspector::albedo_plot::AlbedoPlotState,
    probe: Option<ubershade_renderer::probe::PixelProbe>,
    /// The Performance panel (View → Performance…).
    pub performance: windows::performance::PerformancePanel,
    /// The Environment window (View → Environment…).
    pub environment: windows::environment::EnvironmentPanel,
    /// The History window (Edit → History…).
    pub history: windows::history::HistoryPanel,
    /// The Library window (View → Library…) and the material clipboard.
    pub library: windows::library::LibraryPanel,
    /// The Timings window (View → Timings…).
    pub timings: windows::timings::TimingsWindow,
    /// The outline's object filter.
    outline_filter: windows::outline::ObjectFilter,
    show_help: bool,
    show_about: bool,
    /// The viewport rectangle and view label for the window test (off
    /// unless `UBERSHADE_UI_REPORT` is set).
    ui_report: shell::ui_report::UiReport,
}

impl EditorApp {
    fn new(cc: &eframe::CreationContext<'_>, scene: Scene) -> Self {
        // The prefiltered path's albedo tables take about a second of CPU:
        // compute them now, off the UI thread, so the first switch to that
        // path does not stall a frame.
        std::thread::spawn(|| {
            ubershade_renderer::environment::albedo_table::AlbedoTable::shared();
        });
        let mut state = EditorState::new(scene);
        if let Some(recent) = cc
            .storage
            .and_then(|s| eframe::get_value::<Vec<std::path::PathBuf>>(s, RECENT_KEY))
        {
            state.recent = recent;
        }
        let mut viewport = Viewport::new(cc.wgpu_render_state.as_ref(), &state);
        if let Some(enabled) = cc
            .storage
            .and_then(|s| eframe::get_value::<bool>(s, viewport::adaptive::ADAPTIVE_KEY))
        {
            viewport.adaptive.enabled = enabled;
        }
        let mut app = EditorApp::with_viewport(state, viewport);
        app.files.recovery = document::recovery::Recovery::from_environment();
        app.ui_report = shell::ui_report::UiReport::from_environment();
        app
    }

    /// An editor around a given viewport (tests build one headless), with
    /// no autosave: tests give it a recovery folder of their own.
    pub fn with_viewport(state: EditorState, viewport: Viewport) -> Self {
        let mut files = files::actions::Files::default();
        if let Some(renderer) = viewport.renderer() {
            // Textures are decoded (and downscaled) to what this GPU takes.
            files.loader.limits = ubershade_renderer::loading::TextureLimits::for_device(
                &renderer.gpu().device.limits(),
            );
        }
        EditorApp {
            state,
            viewport,
            thumbnails: inspector::Thumbnails::new(),
            files,
            lobe: inspector::lobe_plot::LobePlotState::default(),
            albedo: inspector::albedo_plot::AlbedoPlotState::default(),
            probe: None,
            performance: windows::performance::PerformancePanel::default(),
            environment: windows::environment::EnvironmentPanel::default(),
            history: windows::history::HistoryPanel::default(),
            library: windows::library::LibraryPanel::new(windows::library::library_dir()),
            timings: windows::timings::TimingsWindow::default(),
            outline_filter: windows::outline::ObjectFilter::default(),
            show_help: false,
            show_about: false,
            ui_report: shell::ui_report::UiReport::default(),
        }
    }

    /// The legend of the stability, quantization-error and IBL-error views.
    fn legend(&self, ctx: &egui::Context) {
        let mode = self.state.scene.view.mode;
        if !matches!(
            mode,
            ViewMode::Stability | ViewMode::QuantizationError | ViewMode::IblError
        ) {
            return;
        }
        windows::window(ctx, "Legend")
            .anchor(egui::Align2::LEFT_BOTTOM, egui::vec2(240.0, -40.0))
            .collapsible(true)
            .resizable(false)
            .show(ctx, |ui| match mode {
                ViewMode::Stability => viewport::legends::stability_legend(ui),
                ViewMode::IblError => viewport::legends::ibl_error_legend(
                    ui,
                    self.viewport
                        .renderer()
                        .map_or(0, |r| r.environment().samples()),
                    self.state.scene.environment.is_some(),
                ),
                _ => viewport::legends::quantization_error_legend(ui),
            });
    }

    /// Answers a Ctrl+click with the decoded g-buffer at that pixel.
    fn probe_pixel(&mut self, now: f64) {
        let Some((x, y)) = self.viewport.probe_request.take() else {
            return;
        };
        let Some(renderer) = self.viewport.renderer() else {
            return;
        };
        let (width, height) = renderer.size();
        match ubershade_renderer::probe::probe_pixel(renderer, x.min(width - 1), y.min(height - 1))
        {
            Ok(probe) => self.probe = Some(probe),
            Err(e) => self.state.toast(now, e.to_string(), true),
        }
    }

    /// Whether `command` can run now (Undo and Redo need a step).
    pub fn enabled(&self, command: Command) -> bool {
        match command {
            Command::Undo => self.state.history.undo_label().is_some(),
            Command::Redo => self.state.history.redo_label().is_some(),
            _ => true,
        }
    }

    /// Does what `command` asks, from a menu or its keys
    /// (`shell/commands.rs`). Copy and paste come as the platform's
    /// clipboard events, with the clipboard's text, and are answered by
    /// the library's clipboard instead.
    pub fn run_command(&mut self, ctx: &egui::Context, command: Command) {
        use files::actions::PathPurpose;
        let now = ctx.input(|i| i.time);
        let (state, viewport) = (&mut self.state, &mut self.viewport);
        match command {
            Command::OpenModel => self.files.ask(PathPurpose::OpenModel, state, viewport, now),
            Command::OpenScene => self.files.ask(PathPurpose::OpenScene, state, viewport, now),
            Command::SaveScene => self.files.save_or_ask(state, viewport, now),
            Command::SaveSceneAs => self.files.ask(PathPurpose::SaveScene, state, viewport, now),
            Command::ExportScreenshot => {
                self.files
                    .ask(PathPurpose::Screenshot, state, viewport, now)
            }
            Command::Quit => ctx.send_viewport_cmd(egui::ViewportCommand::Close),
            Command::Undo => state.undo(now),
            Command::Redo => state.redo(now),
            Command::ShowHistory => self.history.open = true,
            Command::ShowView(mode) => state.scene.view.mode = mode,
            Command::ToggleWireframe => state.scene.view.wireframe = !state.scene.view.wireframe,
            Command::CopyMaterial | Command::PasteMaterial => {}
            Command::ShowKeys => self.show_help = true,
            Command::ShowAbout => self.show_about = true,
        }
    }

    /// Dropped files and the close request.
    fn global_input(&mut self, ctx: &egui::Context) {
        let now = ctx.input(|i| i.time);
        let dropped: Vec<std::path::PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .filter(|p| !p.as_os_str().is_empty())
                .collect()
        });
        for path in dropped {
            // An equirectangular .hdr / .exr is an environment (a texture
            // takes an .hdr through the inspector's file dialog).
            if ubershade_renderer::environment::has_environment_extension(&path) {
                windows::environment::drop_environment(&mut self.state, path, now);
                self.environment.open = true;
            } else {
                self.files.open_path(path, &mut self.state, now);
            }
        }
        if ctx.input(|i| i.viewport().close_requested())
            && !self.files.may_close(&mut self.state, now)
        {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
        }
    }

    /// The right panel: the inspector of the selection.
    fn inspector(&mut self, ui: &mut egui::Ui) {
        ui.heading("Inspector");
        let state = &mut self.state;
        match state.selection {
            Selection::None => {
                ui.label("Select an object, material, light or the camera in the outline.");
            }
            Selection::Object(_) | Selection::Material(_) => {
                let Some(index) = state.selected_material() else {
                    return;
                };
                if let Selection::Object(object) = state.selection {
                    object_tangents_row(ui, state, object);
                }
                self.material_sections(ui, index);
            }
            Selection::Light(index) => {
                if let Some(light) = state.scene.lights.get_mut(index)
                    && inspector::light_inspector(ui, light)
                {
                    state.lights_changed();
                }
            }
            Selection::LightCloud => {
                if let Some(cloud) = state.scene.light_cloud.as_mut()
                    && inspector::light_cloud_inspector(ui, cloud)
                {
                    state.lights_changed();
                }
            }
            Selection::Camera => {
                if inspector::camera_inspector(ui, &mut state.scene.camera) {
                    state.dirty = true;
                }
                if ui.button("Reset camera").clicked() {
                    state.scene.camera = state.home_camera;
                }
                if ui.button("Frame selection").clicked() {
                    viewport::frame_selection(state);
                }
            }
        }
    }

    /// The selected material's inspector, its BRDF lobe and directional
    /// albedo plots; a texture slot's Load asks for a file.
    fn material_sections(&mut self, ui: &mut egui::Ui, index: usize) {
        let state = &mut self.state;
        let mut material = state.scene.materials[index].clone();
        let response = ui
            .push_id(("material", index), |ui| {
                inspector::material_inspector(
                    ui,
                    &mut material,
                    &state.scene.textures,
                    &mut self.thumbnails,
                )
            })
            .inner;
        egui::CollapsingHeader::new("BRDF lobe")
            .default_open(true)
            .show(ui, |ui| {
                inspector::lobe_plot::lobe_plot(ui, &material, &mut self.lobe);
            });
        egui::CollapsingHeader::new("Directional albedo")
            .default_open(false)
            .show(ui, |ui| {
                inspector::albedo_plot::albedo_plot(ui, &material, &mut self.albedo)
            });
        if response.changed {
            state.set_material(index, material);
        }
        if let Some(slot) = response.load_texture {
            let now = ui.input(|i| i.time);
            let purpose = files::actions::PathPurpose::Texture {
                material: index,
                slot,
            };
            self.files
                .ask(purpose, &mut self.state, &mut self.viewport, now);
        }
    }

    /// The Environment window, with what the renderer's reference path
    /// and prefilter report, and its Reset and error target.
    fn environment_window(&mut self, ctx: &egui::Context, now: f64) {
        let status = windows::environment::EnvironmentStatus {
            samples: self
                .viewport
                .renderer()
                .map_or(0, |r| r.environment().samples()),
            estimate: self
                .viewport
                .renderer()
                .and_then(|r| r.environment().estimate()),
            refining: self
                .viewport
                .renderer()
                .is_some_and(|r| r.environment().refining(&self.state.scene.view)),
            prefilter: self
                .viewport
                .renderer()
                .and_then(|r| r.environment().prefilter_times()),
        };
        let mut controls = windows::environment::ReferenceControls {
            restart: false,
            error_target: self.viewport.error_target,
        };
        self.environment
            .window(ctx, &mut self.state, status, &mut controls, now);
        self.viewport.error_target = controls.error_target;
        if controls.restart
            && let Some(renderer) = self.viewport.renderer_mut()
        {
            renderer.environment_mut().restart();
        }
    }

    fn windows(&mut self, ctx: &egui::Context) {
        windows::window(ctx, "Keys")
            .open(&mut self.show_help)
            .show(ctx, |ui| {
                shell::commands::key_help_grid(ui);
            });
        windows::window(ctx, "About ubershade").open(&mut self.show_about).show(ctx, |ui| {
            ui.label("A material editor on a deferred renderer, after Cornell CS5625's Shading Models.");
        });
        let now = ctx.input(|i| i.time);
        self.state
            .toasts
            .retain(|t| now - t.shown_at < TOAST_SECONDS);
        if !self.state.toasts.is_empty() {
            egui::Area::new(egui::Id::unique("toasts"))
                .anchor(egui::Align2::RIGHT_BOTTOM, egui::vec2(-12.0, -36.0))
                .show(ctx, |ui| {
                    for toast in &self.state.toasts {
                        let colour = if toast.is_error {
                            egui::Color32::LIGHT_RED
                        } else {
                            egui::Color32::LIGHT_GREEN
                        };
                        egui::Frame::popup(ui.style()).show(ui, |ui| {
                            ui.colored_label(colour, &toast.text);
                        });
                    }
                });
        }
    }
}

impl eframe::App for EditorApp {
    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, RECENT_KEY, &self.state.recent);
        eframe::set_value(
            storage,
            viewport::adaptive::ADAPTIVE_KEY,
            &self.viewport.adaptive.enabled,
        );
    }

    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.show(ui, frame.wgpu_render_state());
    }
}

impl EditorApp {
    /// One frame of the whole editor. `render_state` is eframe's; without it
    /// (UI tests) the viewport still renders but shows nothing in egui.
    pub fn show(&mut self, ui: &mut egui::Ui, render_state: Option<&egui_wgpu::RenderState>) {
        let ctx = ui.ctx().clone();
        let now = ctx.input(|i| i.time);
        self.files.poll(&mut self.state, now);
        // egui sleeps without input: wake up for the next autosave.
        if let Some(seconds) = self.files.recovery.as_ref().and_then(|r| r.due_in(now)) {
            ctx.request_repaint_after_secs(seconds as f32);
        }
        self.global_input(&ctx);
        for command in shell::commands::pressed(&ctx) {
            self.run_command(&ctx, command);
        }
        let limits = self.files.loader.limits;
        windows::library::clipboard::handle_events(
            &ctx,
            &mut self.state,
            &mut self.library.clipboard,
            &limits,
        );
        let menu_bar = egui::Panel::top("menu").show(ui, |ui| self.menu_bar(ui));
        windows::set_area_below_menu(&ctx, menu_bar.response.rect);
        egui::Panel::bottom("status").show(ui, |ui| self.status_bar(ui));
        egui::Panel::left("outline")
            .default_size(220.0)
            .show(ui, |ui| {
                windows::outline::outline(ui, &mut self.state, &mut self.outline_filter)
            });
        egui::Panel::right("inspector")
            .default_size(330.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.inspector(ui));
            });
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                self.viewport.ui(ui, &mut self.state, render_state);
            });
        self.ui_report.record(
            self.viewport.shown_rect,
            ctx.pixels_per_point(),
            &shell::ui_report::view_label(&self.state.scene.view),
        );
        self.windows(&ctx);
        self.legend(&ctx);
        self.files
            .windows(&ctx, &mut self.state, &mut self.viewport);
        self.probe_pixel(now);
        viewport::probe::probe_window(&ctx, &mut self.probe);
        if self.performance.open || self.performance.running() {
            self.performance
                .window(&ctx, self.viewport.renderer(), &self.state.scene);
        }
        if self.library.open {
            self.library
                .window(&ctx, &mut self.state, self.viewport.renderer(), &limits);
        }
        self.timings
            .window(&ctx, self.viewport.renderer(), self.viewport.frame_ms);
        if self.environment.open {
            self.environment_window(&ctx, now);
        }
        if self.viewport.compare.open {
            compare::window::compare_window(&ctx, &mut self.viewport.compare, &self.state.scene);
        }
        if self.history.open {
            self.history.window(&ctx, &mut self.state);
        }
        // One undo step per change, once the interaction that makes it
        // (a drag, a text field) is over.
        let interacting = ctx.input(|i| i.pointer.any_down()) || ctx.egui_wants_keyboard_input();
        self.state.record_step(interacting);
    }
}

/// The selected object's name and its mesh's tangent method (with the
/// count of flagged tangents); a failed switch is a toast.
fn object_tangents_row(ui: &mut egui::Ui, state: &mut EditorState, object: usize) {
    let Some(object) = state.scene.objects.get(object) else {
        return;
    };
    ui.label(format!("Object: {}", object.name));
    let mesh = object.mesh;
    let flagged = state
        .scene
        .meshes
        .get(mesh)
        .map_or(0, |m| m.flagged_tangent_count());
    let mut method = state.tangent_method(mesh);
    ui.horizontal(|ui| {
        ui.label("Tangents");
        for choice in TangentMethod::ALL {
            ui.radio_value(&mut method, choice, choice.name());
        }
        ui.label(format!("({flagged} flagged)"));
    });
    if method != state.tangent_method(mesh)
        && let Err(e) = state.set_tangent_method(mesh, method)
    {
        let now = ui.input(|i| i.time);
        state.toast(now, e, true);
    }
}
