//! The viewport's image in egui: the renderer's output registered as a
//! native texture on eframe's device (again after each reallocation), or a
//! CPU copy of it for a renderer on a device egui does not own.

use eframe::egui;
use eframe::egui_wgpu::{self, wgpu};
use ubershade_renderer::Renderer;
use ubershade_renderer::readback::ReadbackImage;

/// The egui id of the renderer's output texture on eframe's device,
/// registered again whenever the output was reallocated (a resize or a
/// g-buffer layout switch).
pub(crate) fn native_texture(
    render_state: &egui_wgpu::RenderState,
    renderer: &Renderer,
    texture: &mut Option<(egui::TextureId, u64)>,
) -> egui::TextureId {
    let generation = renderer.stats().output_generation;
    let mut egui_renderer = render_state.renderer.write();
    let id = match *texture {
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
    *texture = Some((id, generation));
    id
}

/// The egui id of a CPU copy of the output (`image`, sRGB RGBA8), for a
/// renderer on a device egui does not own.
pub(crate) fn cpu_texture(
    ctx: &egui::Context,
    texture: &mut Option<egui::TextureHandle>,
    image: &ReadbackImage,
) -> egui::TextureId {
    let pixels = egui::ColorImage::from_rgba_unmultiplied(
        [image.width as usize, image.height as usize],
        &image.bytes,
    );
    match texture {
        Some(handle) => {
            handle.set(pixels, egui::TextureOptions::LINEAR);
            handle.id()
        }
        None => texture
            .insert(ctx.load_texture("viewport (CPU copy)", pixels, egui::TextureOptions::LINEAR))
            .id(),
    }
}
