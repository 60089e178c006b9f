//! A minimal eframe window until the editor issue lands: the scene's image
//! in the central panel, re-rendered at the panel's size in physical pixels;
//! keys 0–9 pick the view, w toggles the wireframe, left drag orbits and the
//! wheel zooms. A renderer error is shown in the window, never a panic.

use std::sync::Arc;

use anyhow::{Result, anyhow};
use eframe::egui;
use eframe::egui_wgpu::{self, wgpu};
use ubershade_renderer::gpu::required_limits;
use ubershade_renderer::scene::{Scene, ViewMode};
use ubershade_renderer::{Renderer, RendererConfig};

pub fn run(scene: Scene) -> Result<()> {
    let mut wgpu_options = egui_wgpu::WgpuConfiguration::default();
    if let egui_wgpu::WgpuSetup::CreateNew(create) = &mut wgpu_options.wgpu_setup {
        create.instance_descriptor.flags =
            ubershade_renderer::gpu::instance_flags(create.instance_descriptor.flags);
        create.device_descriptor = Arc::new(|adapter: &wgpu::Adapter| wgpu::DeviceDescriptor {
            label: Some("ubershade editor"),
            required_features: wgpu::Features::empty(),
            // If the adapter misses something, ask for what it has; the
            // viewer then shows which capability is missing.
            required_limits: required_limits(adapter).unwrap_or_else(|_| adapter.limits()),
            ..Default::default()
        });
    }
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("ubershade")
            .with_inner_size([1280.0, 800.0]),
        renderer: eframe::Renderer::Wgpu,
        wgpu_options,
        ..Default::default()
    };
    eframe::run_native(
        "ubershade",
        options,
        Box::new(move |cc| Ok(Box::new(Viewer::new(cc, scene)))),
    )
    .map_err(|e| anyhow!("cannot open the window: {e}"))
}

struct Viewer {
    scene: Scene,
    renderer: Option<Renderer>,
    /// The egui texture showing the output, and the size it was made for.
    texture: Option<(egui::TextureId, (u32, u32))>,
    error: Option<String>,
}

impl Viewer {
    fn new(cc: &eframe::CreationContext<'_>, scene: Scene) -> Self {
        let mut viewer = Viewer {
            scene,
            renderer: None,
            texture: None,
            error: None,
        };
        let Some(state) = cc.wgpu_render_state.as_ref() else {
            viewer.error = Some("eframe started without wgpu".into());
            return viewer;
        };
        let setup = required_limits(&state.adapter).and_then(|_| {
            let mut renderer = Renderer::new(
                state.device.clone(),
                state.queue.clone(),
                RendererConfig {
                    width: 640,
                    height: 480,
                    view: viewer.scene.view,
                },
            )?;
            renderer.upload(&viewer.scene)?;
            Ok(renderer)
        });
        match setup {
            Ok(renderer) => viewer.renderer = Some(renderer),
            Err(e) => viewer.error = Some(e.to_string()),
        }
        viewer
    }

    fn handle_input(&mut self, ctx: &egui::Context, response: &egui::Response) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        ctx.input(|input| {
            for event in &input.events {
                if let egui::Event::Text(text) = event {
                    for c in text.chars() {
                        if let Some(mode) = ViewMode::from_key(c) {
                            self.scene.view.mode = mode;
                        } else if c == 'w' {
                            self.scene.view.wireframe = !self.scene.view.wireframe;
                        }
                    }
                }
            }
        });
        if response.dragged_by(egui::PointerButton::Primary) {
            let delta = response.drag_delta();
            self.scene.camera.orbit(-delta.x * 0.01, delta.y * 0.01);
        }
        if response.hovered() {
            let scroll = ctx.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.scene.camera.zoom((-scroll * 0.002).exp());
            }
        }
    }
}

impl eframe::App for Viewer {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        let ctx = &ctx;
        egui::Panel::bottom("status").show(ui, |ui| {
            let mode = self.scene.view.mode.display_name();
            let layout = self
                .renderer
                .as_ref()
                .map(|r| r.layout().describe())
                .unwrap_or_default();
            let lights = self.scene.lights.len() + self.scene.light_cloud.map_or(0, |c| c.count as usize);
            let flagged = self.scene.flagged_tangent_count();
            ui.label(format!(
                "{} · view: {mode} · {lights} lights · {flagged} flagged tangents · keys 0–9 views, w wireframe · {layout}",
                self.scene.name
            ));
        });
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                if let Some(error) = &self.error {
                    ui.colored_label(egui::Color32::LIGHT_RED, error);
                    return;
                }
                let size = ui.available_size();
                let pixels_per_point = ctx.pixels_per_point();
                let (width, height) = (
                    ((size.x * pixels_per_point) as u32).max(1),
                    ((size.y * pixels_per_point) as u32).max(1),
                );
                let response = ui.allocate_rect(ui.max_rect(), egui::Sense::click_and_drag());
                self.handle_input(ctx, &response);
                let (Some(renderer), Some(state)) =
                    (self.renderer.as_mut(), frame.wgpu_render_state())
                else {
                    return;
                };
                renderer.resize(width, height);
                if let Err(e) = renderer.render(&self.scene.camera, &self.scene.view) {
                    self.error = Some(e.to_string());
                    return;
                }
                // The output texture is reallocated only on resize: re-register then.
                let size = renderer.size();
                let mut egui_renderer = state.renderer.write();
                let id = match self.texture {
                    Some((id, registered)) if registered == size => id,
                    Some((id, _)) => {
                        egui_renderer.update_egui_texture_from_wgpu_texture(
                            &state.device,
                            renderer.display_view(),
                            wgpu::FilterMode::Linear,
                            id,
                        );
                        id
                    }
                    None => egui_renderer.register_native_texture(
                        &state.device,
                        renderer.display_view(),
                        wgpu::FilterMode::Linear,
                    ),
                };
                self.texture = Some((id, size));
                ui.painter().image(
                    id,
                    response.rect,
                    egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                    egui::Color32::WHITE,
                );
            });
    }
}
