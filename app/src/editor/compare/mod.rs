//! A/B compare (issue 14, part 2). "Hold A" keeps a copy of the scene as
//! it is, its render settings included (precision, encoding, culling, the
//! environment's path, tone mapping, exposure), and a second renderer on
//! the viewport's device for it. B is the live editor. Both render every
//! frame from the live camera, with the live view mode and wireframe (what
//! is looked at, not what is compared), at the viewport's size.
//!
//! The viewport then shows A | B with a draggable split (swipe), A and B
//! side by side, or their difference ([`super::difference`]): a heat map
//! computed off the UI thread from read-backs, with RMSE, max abs and mean
//! FLIP in the Compare window. A difference is recomputed when what either
//! side shows changes (the key: camera, view, size, the document's edits,
//! A's settings).

pub mod difference;
pub mod window;

use std::hash::{DefaultHasher, Hash, Hasher};

use eframe::egui;
use eframe::egui_wgpu;
use ubershade_renderer::Renderer;
use ubershade_renderer::RendererOptions;
use ubershade_renderer::scene::{OrbitCamera, Scene, ViewSettings};

use ubershade_renderer::color::linear_to_srgb;
use ubershade_renderer::readback::RadianceImage;
use ubershade_renderer::tonemap::exposure_scale;

use crate::editor::compare::difference::{Difference, DifferenceJob, DifferenceMetric};
use crate::editor::document::history::Document;

/// `radiance` as the view pass shows a final image: exposed, tone mapped,
/// sRGB-encoded (the forward path has no view pass).
fn displayed(radiance: &RadianceImage, view: &ViewSettings) -> egui::ColorImage {
    let scale = f64::from(exposure_scale(view.exposure));
    let pixels: Vec<u8> = radiance
        .rgba
        .iter()
        .flat_map(|p| {
            let [r, g, b] = [p[0], p[1], p[2]].map(|c| {
                let mapped = view.tonemap.apply(f64::from(c) * scale) as f32;
                (linear_to_srgb(mapped) * 255.0).round() as u8
            });
            [r, g, b, 255]
        })
        .collect();
    egui::ColorImage::from_rgba_unmultiplied(
        [radiance.width as usize, radiance.height as usize],
        &pixels,
    )
}

/// Width of the swipe's split handle, points.
const SPLIT_HANDLE_WIDTH: f32 = 12.0;

/// How the viewport shows A and B.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CompareView {
    /// A left of the split, B right of it.
    #[default]
    Swipe,
    /// A on the left half, B on the right, each scaled to fit.
    SideBySide,
    /// The heat map of the difference.
    Difference,
}

impl CompareView {
    pub const ALL: [CompareView; 3] = [
        CompareView::Swipe,
        CompareView::SideBySide,
        CompareView::Difference,
    ];

    pub fn display_name(self) -> &'static str {
        match self {
            CompareView::Swipe => "Swipe",
            CompareView::SideBySide => "Side by side",
            CompareView::Difference => "Difference",
        }
    }
}

/// How A renders.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum APath {
    /// The deferred path with A's g-buffer settings.
    #[default]
    Deferred,
    /// The forward f32 reference path (the accuracy reference; final
    /// image only).
    Forward,
}

impl APath {
    pub const ALL: [APath; 2] = [APath::Deferred, APath::Forward];

    pub fn display_name(self) -> &'static str {
        match self {
            APath::Deferred => "deferred",
            APath::Forward => "forward f32 reference",
        }
    }
}

/// The held A side.
pub struct HeldA {
    /// The scene when A was held (document and render settings).
    pub scene: Scene,
    /// Its document, to tell whether B's has been edited since.
    pub document: Document,
    renderer: Option<Renderer>,
    /// A's output registered with egui (id, the renderer's generation).
    texture: Option<(egui::TextureId, u64)>,
    /// The forward path's last image (linear radiance) and its CPU copy
    /// for egui (exposed, tone mapped, sRGB).
    forward_image: Option<RadianceImage>,
    forward_texture: Option<egui::TextureHandle>,
    /// Why A cannot render.
    pub error: Option<String>,
}

/// The compare state (in the viewport) and the Compare window's settings.
#[derive(Default)]
pub struct Compare {
    held: Option<HeldA>,
    pub view: CompareView,
    pub metric: DifferenceMetric,
    /// The |A − B| ramp's top in radiance (0: the pair's max abs).
    pub abs_top: f32,
    /// How A renders (its g-buffer settings or the forward reference).
    pub a_path: APath,
    /// Where the swipe splits the viewport, 0 (all B) to 1 (all A).
    pub split: f32,
    /// Whether the Compare window is open.
    pub open: bool,
    job: Option<DifferenceJob>,
    difference: Option<Difference>,
    difference_texture: Option<egui::TextureHandle>,
    /// Why the last difference failed.
    pub difference_error: Option<String>,
    /// Bumped on every hold, so a new A never reuses an old difference.
    holds: u64,
    /// egui textures of released A sides, freed at the next frame.
    free_later: Vec<egui::TextureId>,
}

impl Compare {
    /// Holds the scene as A (replacing any A held before).
    pub fn hold(&mut self, scene: &Scene) {
        self.release();
        self.holds += 1;
        self.held = Some(HeldA {
            document: Document::of(scene, &[], None),
            scene: scene.clone(),
            renderer: None,
            texture: None,
            forward_image: None,
            forward_texture: None,
            error: None,
        });
        if self.split <= 0.0 || self.split >= 1.0 {
            self.split = 0.5;
        }
    }

    /// Drops A (its egui texture is freed at the next frame).
    pub fn release(&mut self) {
        if let Some((id, _)) = self.held.as_ref().and_then(|held| held.texture) {
            self.free_later.push(id);
        }
        self.held = None;
        self.job = None;
        self.difference = None;
        self.difference_error = None;
    }

    /// Frees the egui textures of released A sides.
    pub fn free_textures(&mut self, render_state: Option<&egui_wgpu::RenderState>) {
        if let Some(render_state) = render_state {
            let mut renderer = render_state.renderer.write();
            for id in self.free_later.drain(..) {
                renderer.free_texture(&id);
            }
        }
    }

    pub fn held(&self) -> Option<&HeldA> {
        self.held.as_ref()
    }

    /// A's renderer, once it rendered.
    pub fn renderer_a(&self) -> Option<&Renderer> {
        self.held.as_ref()?.renderer.as_ref()
    }

    /// A's view settings for a frame whose live view is `live`.
    fn view_a(held: &HeldA, live: &ViewSettings) -> ViewSettings {
        ViewSettings {
            mode: live.mode,
            wireframe: live.wireframe,
            ..held.scene.view
        }
    }

    /// The newest finished difference, if it is for what is shown now.
    pub fn difference(&self) -> Option<&Difference> {
        self.difference.as_ref()
    }

    /// Whether the shown difference is older than what the sides show.
    pub fn difference_stale(&self, key: u64) -> bool {
        self.difference.as_ref().is_none_or(|d| d.key != key)
    }

    /// The key of what the two sides show: a difference computed for
    /// another key is stale.
    pub fn key(&self, camera: &OrbitCamera, live: &ViewSettings, b_edits: u64) -> u64 {
        let mut hasher = DefaultHasher::new();
        format!("{camera:?}{live:?}").hash(&mut hasher);
        (self.holds, b_edits, self.metric as u8, self.a_path as u8).hash(&mut hasher);
        self.abs_top.to_bits().hash(&mut hasher);
        if let Some(size) = self.renderer_a().map(Renderer::size) {
            size.hash(&mut hasher);
        }
        hasher.finish()
    }

    /// Renders A at `size` from `camera` on `b`'s device (building A's
    /// renderer on first use). Errors land in [`HeldA::error`].
    pub fn render_a(
        &mut self,
        ctx: &egui::Context,
        b: &Renderer,
        size: (u32, u32),
        camera: &OrbitCamera,
        live: &ViewSettings,
    ) {
        let Some(held) = self.held.as_mut() else {
            return;
        };
        if held.renderer.is_none() && held.error.is_none() {
            let config =
                RendererOptions::for_scene(&held.scene, Self::view_a(held, live), size.0, size.1);
            let built = Renderer::new(b.gpu(), config)
                .and_then(|mut renderer| renderer.upload(&held.scene).map(|()| renderer));
            match built {
                Ok(renderer) => held.renderer = Some(renderer),
                Err(e) => held.error = Some(format!("A cannot render: {e}")),
            }
        }
        let view = Self::view_a(held, live);
        let Some(renderer) = held.renderer.as_mut() else {
            return;
        };
        renderer.resize(size.0, size.1);
        let rendered = match self.a_path {
            APath::Deferred => renderer.render(camera, &view).map(|_| ()),
            APath::Forward => renderer.render_forward(camera).and_then(|()| {
                let radiance = renderer.readback().forward()?;
                let shown = displayed(&radiance, &view);
                set_texture(&mut held.forward_texture, ctx, "A (forward)", shown);
                held.forward_image = Some(radiance);
                Ok(())
            }),
        };
        if let Err(e) = rendered {
            held.error = Some(format!("A cannot render: {e}"));
            held.renderer = None;
        }
    }

    /// A's final image as linear radiance: the forward image, or the
    /// deferred final buffer read back.
    fn radiance_a(&self) -> Option<ubershade_renderer::Result<RadianceImage>> {
        let held = self.held.as_ref()?;
        match self.a_path {
            APath::Forward => held.forward_image.clone().map(Ok),
            APath::Deferred => held
                .renderer
                .as_ref()
                .map(|r| r.readback().final_radiance()),
        }
    }

    /// Starts a difference of A and `b` for `key` unless one is running or
    /// the shown one is current; collects a finished one.
    pub fn update_difference(&mut self, ctx: &egui::Context, b: &Renderer, key: u64) {
        if let Some(job) = &self.job
            && let Some(result) = job.poll()
        {
            self.job = None;
            match result {
                Ok(difference) => {
                    let image = egui::ColorImage::from_rgb(
                        [difference.width as usize, difference.height as usize],
                        &difference.heat_rgb,
                    );
                    set_texture(&mut self.difference_texture, ctx, "A/B difference", image);
                    self.difference = Some(difference);
                    self.difference_error = None;
                }
                Err(e) => self.difference_error = Some(e.to_string()),
            }
        }
        if self.job.is_some() {
            // Poll again soon.
            ctx.request_repaint_after(std::time::Duration::from_millis(30));
            return;
        }
        if !self.difference_stale(key) {
            return;
        }
        let Some(a) = self.radiance_a() else {
            return;
        };
        match (a, b.readback().final_radiance()) {
            (Ok(a), Ok(b)) if (a.width, a.height) == (b.width, b.height) => {
                self.job = Some(DifferenceJob::start(key, self.metric, self.abs_top, a, b));
                ctx.request_repaint();
            }
            (Ok(_), Ok(_)) => {}
            (Err(e), _) | (_, Err(e)) => self.difference_error = Some(e.to_string()),
        }
    }

    /// The swipe's split handle in `rect`: dragging it moves the split.
    pub fn split_handle(&mut self, ui: &mut egui::Ui, rect: egui::Rect) {
        if self.held.is_none() || self.view != CompareView::Swipe {
            return;
        }
        let x = rect.left() + rect.width() * self.split;
        let handle = egui::Rect::from_center_size(
            egui::pos2(x, rect.center().y),
            egui::vec2(SPLIT_HANDLE_WIDTH, rect.height()),
        );
        let response = ui
            .interact(
                handle,
                egui::Id::unique("compare split"),
                egui::Sense::drag(),
            )
            .on_hover_cursor(egui::CursorIcon::ResizeHorizontal);
        if response.dragged() {
            self.split =
                (self.split + response.drag_delta().x / rect.width().max(1.0)).clamp(0.0, 1.0);
        }
    }

    /// Paints A and B (B's texture `b_texture`) into `rect` as the compare
    /// view says; returns false when nothing of A can be shown yet (the
    /// caller then paints B alone).
    pub fn paint(
        &mut self,
        ui: &mut egui::Ui,
        rect: egui::Rect,
        render_state: Option<&egui_wgpu::RenderState>,
        b_texture: egui::TextureId,
    ) -> bool {
        let Some(held) = self.held.as_mut() else {
            return false;
        };
        let (Some(render_state), Some(renderer)) = (render_state, held.renderer.as_ref()) else {
            return false;
        };
        let a_texture = match (self.a_path, &held.forward_texture) {
            (APath::Forward, Some(texture)) => texture.id(),
            (APath::Forward, None) => return false,
            (APath::Deferred, _) => crate::editor::viewport::texture::native_texture(
                render_state,
                renderer,
                &mut held.texture,
            ),
        };
        let full = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        let painter = ui.painter_at(rect);
        let label = |pos: egui::Pos2, align, text: &str| {
            painter.text(
                pos,
                align,
                text,
                egui::FontId::proportional(15.0),
                egui::Color32::WHITE,
            );
        };
        match self.view {
            CompareView::Swipe => {
                painter.image(b_texture, rect, full, egui::Color32::WHITE);
                let x = rect.left() + rect.width() * self.split;
                let left = egui::Rect::from_min_max(rect.min, egui::pos2(x, rect.bottom()));
                let uv = egui::Rect::from_min_max(full.min, egui::pos2(self.split, 1.0));
                painter.image(a_texture, left, uv, egui::Color32::WHITE);
                painter.line_segment(
                    [egui::pos2(x, rect.top()), egui::pos2(x, rect.bottom())],
                    egui::Stroke::new(2.0, egui::Color32::WHITE),
                );
                let top = rect.top() + 8.0;
                label(egui::pos2(x - 8.0, top), egui::Align2::RIGHT_TOP, "A");
                label(egui::pos2(x + 8.0, top), egui::Align2::LEFT_TOP, "B");
            }
            CompareView::SideBySide => {
                let half = egui::vec2(rect.width() / 2.0, rect.height() / 2.0);
                let a = egui::Rect::from_center_size(
                    egui::pos2(rect.left() + half.x / 2.0, rect.center().y),
                    half,
                );
                let b = a.translate(egui::vec2(half.x, 0.0));
                painter.image(a_texture, a, full, egui::Color32::WHITE);
                painter.image(b_texture, b, full, egui::Color32::WHITE);
                let above = egui::vec2(8.0, -20.0);
                label(a.left_top() + above, egui::Align2::LEFT_TOP, "A");
                label(b.left_top() + above, egui::Align2::LEFT_TOP, "B");
            }
            CompareView::Difference => match &self.difference_texture {
                Some(texture) => {
                    painter.image(texture.id(), rect, full, egui::Color32::WHITE);
                    let text = format!("{} of A and B", self.metric.display_name());
                    label(
                        rect.right_top() + egui::vec2(-8.0, 8.0),
                        egui::Align2::RIGHT_TOP,
                        &text,
                    );
                }
                None => label(
                    rect.center(),
                    egui::Align2::CENTER_CENTER,
                    "computing the difference…",
                ),
            },
        }
        true
    }
}

/// Shows `image` in the texture `slot` (loaded as `name` the first time).
fn set_texture(
    slot: &mut Option<egui::TextureHandle>,
    ctx: &egui::Context,
    name: &str,
    image: egui::ColorImage,
) {
    match slot {
        Some(handle) => handle.set(image, egui::TextureOptions::LINEAR),
        None => *slot = Some(ctx.load_texture(name, image, egui::TextureOptions::LINEAR)),
    }
}
