//! The inspector panels for the selection: materials ([`material_inspector`]),
//! lights ([`light_inspector`]), the light cloud ([`light_cloud_inspector`])
//! and the camera ([`camera_inspector`]).
//!
//! These are pure egui functions: they edit the value they are given and
//! report what changed, and never touch the renderer. The caller turns a
//! change into one renderer edit and a Load… request into a file dialog.

pub mod albedo_plot;
pub mod lobe_plot;

mod material;
mod scene_items;
mod thumbnails;

#[cfg(test)]
pub(crate) mod tests;

use eframe::egui;
use ubershade_renderer::scene::Param;

pub use material::{MULTISCATTER_LABEL, clear_slot, material_inspector, slots_of};
pub use scene_items::{camera_inspector, light_cloud_inspector, light_inspector};
pub use thumbnails::{THUMBNAIL_SIDE, Thumbnails, downscale_rgba8};

/// A texture slot of a material: the parameter that owns it (material-model
/// table, `ParamSpec::texture`; the unshaded colour reads the diffuse slot).
pub type TextureSlotRef = Param;

/// What a material inspector frame asks of the editor.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MaterialResponse {
    /// The material differs from before the frame (the caller sends one renderer edit).
    pub changed: bool,
    /// The user pressed Load… on this slot (the caller opens the file dialog / loader).
    pub load_texture: Option<TextureSlotRef>,
}

/// A colour button over linear RGB values (egui's `Rgba` is linear), with
/// `name` beside it as its visible and accessible label.
///
/// The picker round-trips the colour through HSVA, which is not exact
/// (0.2 comes back as 0.19999996), so the value is written back only when
/// the user edited it: showing a colour never changes it.
fn linear_colour(ui: &mut egui::Ui, name: &str, rgb: &mut [f32; 3]) -> egui::Response {
    ui.horizontal(|ui| {
        let mut edited = *rgb;
        let button = egui::color_picker::color_edit_button_rgb(ui, &mut edited);
        if button.changed() {
            *rgb = edited;
        }
        let label = ui.label(name);
        button.labelled_by(label.id).on_hover_text(format!(
            "{name}: linear RGB (what the renderer uses; not sRGB)"
        ))
    })
    .inner
}

/// A widget followed by its label, which names it for screen readers and
/// for `get_by_label` in tests.
fn labelled(ui: &mut egui::Ui, label: &str, widget: impl egui::Widget) -> egui::Response {
    ui.horizontal(|ui| {
        let response = ui.add(widget);
        let label = ui.label(label);
        response.labelled_by(label.id)
    })
    .inner
}

/// Whether `a` differs from `b`. `PartialEq` alone calls a NaN field a change
/// on every frame, so an unequal pair must also print differently.
fn differs<T: PartialEq + std::fmt::Debug>(a: &T, b: &T) -> bool {
    a != b && format!("{a:?}") != format!("{b:?}")
}
