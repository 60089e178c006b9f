//! Preview spheres of library materials: a [`PREVIEW_SIZE`]² offscreen
//! [`Renderer`] on the viewport renderer's device renders one sphere under
//! three studio lights, reads the sRGB output back and keeps it as an egui
//! texture, cached by the material's value (its fields and its textures'
//! sources), so a changed material is drawn again. At most
//! [`PREVIEWS_PER_FRAME`] are rendered per frame so the UI stays
//! responsive; the rest show "…" until their turn. A renderer that fails
//! to build, or a render that fails, shows its reason as text, never a
//! panic.

use std::collections::HashMap;

use eframe::egui;
use glam::{Mat4, Vec3};
use ubershade_renderer::scene::{
    Light, Material, MeshSource, OrbitCamera, Scene, SceneObject, TextureImage, ViewSettings,
};
use ubershade_renderer::scene_file::primitive_mesh;
use ubershade_renderer::{Renderer, RendererOptions};

/// The side of a preview image, pixels.
pub const PREVIEW_SIZE: u32 = 96;

/// Most previews rendered in one frame.
pub const PREVIEWS_PER_FRAME: usize = 2;

/// A rendered preview, or why there is none.
pub enum Preview {
    /// The egui texture and its pixels (sRGB, as shown).
    Ready(egui::TextureHandle, Vec<egui::Color32>),
    Failed(String),
}

/// The preview renderer and the cache of rendered previews.
#[derive(Default)]
pub struct Previews {
    renderer: Option<Renderer>,
    cache: HashMap<String, Preview>,
    /// Previews rendered so far (tests watch it).
    pub rendered: u64,
    /// Renders left this frame (see [`Previews::begin_frame`]).
    budget: usize,
    /// A preview shown this frame waits for a later frame's render.
    pub pending: bool,
}

/// The cache key of `material`: its value, with each texture id replaced by
/// the source and size of the texture it names in `textures`.
pub fn key(material: &Material, textures: &[TextureImage]) -> String {
    let mut key = format!("{material:?}");
    for id in material.textures.iter().flatten() {
        match textures.get(*id) {
            Some(t) => key.push_str(&format!("|{}:{}x{}", t.source, t.width, t.height)),
            None => key.push_str("|missing"),
        }
    }
    key
}

/// The one-sphere scene a preview renders.
fn preview_scene(material: &Material, textures: &[TextureImage]) -> Result<Scene, String> {
    let source = MeshSource::Sphere {
        radius: 1.0,
        segments: 48,
        rings: 24,
    };
    let mesh = primitive_mesh(&source).ok_or("no sphere mesh")?;
    let light = |position: Vec3, intensity: f32| Light {
        position,
        color: [1.0, 0.97, 0.92],
        intensity,
        range: 40.0,
    };
    Ok(Scene {
        name: "preview".to_owned(),
        meshes: vec![mesh],
        mesh_sources: vec![source],
        materials: vec![material.clone()],
        textures: textures.to_vec(),
        objects: vec![SceneObject {
            name: "sphere".to_owned(),
            mesh: 0,
            material: 0,
            transform: Mat4::IDENTITY,
        }],
        lights: vec![
            light(Vec3::new(2.5, 3.0, 3.5), 14.0),
            light(Vec3::new(-3.5, 1.0, 2.0), 4.0),
            light(Vec3::new(0.5, 2.5, -4.0), 8.0),
        ],
        camera: preview_camera(),
        ambient: [0.03, 0.03, 0.035],
        background: [0.09, 0.09, 0.1],
        ..Scene::default()
    })
}

fn preview_camera() -> OrbitCamera {
    OrbitCamera {
        distance: 3.1,
        yaw: 0.0,
        pitch: 0.25,
        fov_y_degrees: 45.0,
        ..OrbitCamera::default()
    }
}

impl Previews {
    /// Starts a frame: up to [`PREVIEWS_PER_FRAME`] renders allowed.
    pub fn begin_frame(&mut self) {
        self.budget = PREVIEWS_PER_FRAME;
        self.pending = false;
    }

    /// Shows the preview of `material` (texture ids into `textures`),
    /// rendering it on `device`'s device first if it is not cached and
    /// this frame's budget allows.
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        device: Option<&Renderer>,
        material: &Material,
        textures: &[TextureImage],
    ) {
        let key = key(material, textures);
        if !self.cache.contains_key(&key) {
            if self.budget == 0 {
                self.pending = true;
                ui.ctx().request_repaint();
                placeholder(ui, "…");
                return;
            }
            self.budget -= 1;
            let preview = match self.render(device, material, textures) {
                Ok(image) => {
                    let pixels = image.pixels.clone();
                    let name = format!("library preview {}", self.rendered);
                    let texture = ui
                        .ctx()
                        .load_texture(name, image, egui::TextureOptions::LINEAR);
                    Preview::Ready(texture, pixels)
                }
                Err(reason) => Preview::Failed(reason),
            };
            self.rendered += 1;
            self.cache.insert(key.clone(), preview);
        }
        match self.cache.get(&key) {
            Some(Preview::Ready(texture, _)) => {
                let size = egui::vec2(PREVIEW_SIZE as f32, PREVIEW_SIZE as f32);
                ui.add(egui::Image::new((texture.id(), size)));
            }
            Some(Preview::Failed(reason)) => {
                placeholder(ui, &format!("no preview: {reason}"));
            }
            None => {
                placeholder(ui, "…");
            }
        }
    }

    /// The cached preview of `material`, if rendered (tests read it).
    pub fn cached(&self, material: &Material, textures: &[TextureImage]) -> Option<&Preview> {
        self.cache.get(&key(material, textures))
    }

    /// Renders one preview to an egui image. A failure drops the preview
    /// renderer (a lost or broken device): the next preview builds a fresh
    /// one.
    fn render(
        &mut self,
        device: Option<&Renderer>,
        material: &Material,
        textures: &[TextureImage],
    ) -> Result<egui::ColorImage, String> {
        let result = self
            .preview_renderer(device)
            .and_then(|renderer| render_preview(renderer, material, textures));
        if result.is_err() {
            self.renderer = None;
        }
        result
    }

    /// The preview renderer, built on `device`'s GPU the first time.
    fn preview_renderer(&mut self, device: Option<&Renderer>) -> Result<&mut Renderer, String> {
        let renderer = match self.renderer.take() {
            Some(renderer) => renderer,
            None => {
                let device = device.ok_or("no GPU renderer in this editor")?;
                let config =
                    RendererOptions::new(PREVIEW_SIZE, PREVIEW_SIZE, ViewSettings::default());
                Renderer::new(device.gpu(), config)
                    .map_err(|e| format!("the preview renderer did not build: {e}"))?
            }
        };
        Ok(self.renderer.insert(renderer))
    }
}

/// `material` (with its `textures`) on the preview sphere, rendered by
/// `renderer` and read back.
fn render_preview(
    renderer: &mut Renderer,
    material: &Material,
    textures: &[TextureImage],
) -> Result<egui::ColorImage, String> {
    let scene = preview_scene(material, textures)?;
    renderer
        .upload(&scene)
        .map_err(|e| format!("preview upload: {e}"))?;
    renderer
        .render(&scene.camera, &ViewSettings::default())
        .map_err(|e| format!("preview render: {e}"))?;
    let image = renderer
        .readback()
        .output()
        .map_err(|e| format!("preview read-back: {e}"))?;
    let size = [image.width as usize, image.height as usize];
    if image.bytes.len() != size[0] * size[1] * 4 {
        return Err(format!(
            "preview read-back of {} bytes for {}x{}",
            image.bytes.len(),
            size[0],
            size[1]
        ));
    }
    Ok(egui::ColorImage::from_rgba_unmultiplied(size, &image.bytes))
}

/// A preview-sized box with `text` in it.
fn placeholder(ui: &mut egui::Ui, text: &str) -> egui::Response {
    let size = egui::vec2(PREVIEW_SIZE as f32, PREVIEW_SIZE as f32);
    ui.add_sized(
        size,
        egui::Label::new(egui::RichText::new(text).small()).wrap(),
    )
}
