//! Every editor window is made here ([`window`]), so that no window ever
//! covers the menu bar: each is kept inside the area below it (egui's
//! constraint rect; automatic placement starts there too). The editor
//! records that area once a frame, right after it lays out the menu bar
//! ([`set_area_below_menu`]).

pub mod environment;
pub mod history;
pub mod library;
pub mod outline;
pub mod performance;
pub mod text_field;
pub mod timings;

use eframe::egui;

/// Where the area below the menu bar is kept in egui's memory.
fn area_id() -> egui::Id {
    egui::Id::unique("ubershade-windows-area-below-menu")
}

/// Records `menu_bar` (this frame's menu bar rect): windows stay below it.
pub fn set_area_below_menu(ctx: &egui::Context, menu_bar: egui::Rect) {
    let content = ctx.content_rect();
    let area = egui::Rect::from_min_max(
        egui::pos2(content.min.x, menu_bar.max.y.max(content.min.y)),
        content.max,
    );
    ctx.data_mut(|d| d.insert_temp(area_id(), area));
}

/// The area windows are kept in: below the menu bar (the whole content
/// rect before the first frame recorded it).
pub fn area_below_menu(ctx: &egui::Context) -> egui::Rect {
    ctx.data(|d| d.get_temp(area_id()))
        .unwrap_or_else(|| ctx.content_rect())
}

/// A window titled `title`, kept below the menu bar.
pub fn window<'open>(
    ctx: &egui::Context,
    title: impl Into<egui::WidgetText>,
) -> egui::Window<'open> {
    egui::Window::new(title).constrain_to(area_below_menu(ctx))
}
