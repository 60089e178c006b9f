//! The steps of one viewport frame that [`super::Viewport::ui`] runs in
//! order, each on the parts of the viewport it needs: the adaptive size,
//! refinement between frames, a failed frame, the first frame after a
//! load, the A side while comparing, an error in place of the image.

use std::time::Instant;

use eframe::egui;
use ubershade_renderer::Renderer;
use ubershade_renderer::renderer::refine_budget;

use crate::editor::compare::{Compare, CompareView};
use crate::editor::document::state::EditorState;
use crate::editor::viewport::adaptive::{AdaptiveResolution, FrameCost};

/// Refines the reference path between frames for about the UI's own cost
/// since the last refinement (`refined_at`, set to now); `Err` says why it
/// failed, unless the device was lost (the next frame rebuilds it).
pub(super) fn refine_between_frames(
    renderer: &mut Renderer,
    view: &ubershade_renderer::scene::ViewSettings,
    refined_at: &mut Option<Instant>,
) -> Result<(), String> {
    let ui_frame_s = refined_at.map_or(0.0, |at| at.elapsed().as_secs_f64());
    let result = renderer.refine_environment(view, refine_budget(ui_frame_s));
    *refined_at = Some(Instant::now());
    match result {
        Err(e) if renderer.gpu().device_lost().is_none() => Err(e.to_string()),
        _ => Ok(()),
    }
}

/// The first frame after a load: its time since the load started, logged,
/// kept (`load_to_first_frame`) and said in a toast.
pub(super) fn note_first_frame(
    load_to_first_frame: &mut Option<f64>,
    state: &mut EditorState,
    ctx: &egui::Context,
) {
    if let Some(clock) = state.first_frame_clock.take() {
        let seconds = clock.elapsed().as_secs_f64();
        *load_to_first_frame = Some(seconds);
        log::info!("first frame {seconds:.2} s after the load started");
        state.toast(
            ctx.input(|i| i.time),
            format!("First frame {seconds:.2} s after the load started"),
            false,
        );
    }
}

/// While comparing, renders A beside `renderer`'s B at `size` and, in the
/// difference view, keeps the difference current (`edits` counts the
/// edits applied, part of its key).
pub(super) fn draw_a_side(
    compare: &mut Compare,
    (ctx, renderer): (&egui::Context, &Renderer),
    size: (u32, u32),
    state: &EditorState,
    edits: u64,
) {
    if compare.held().is_none() {
        return;
    }
    let (camera, view) = (&state.scene.camera, &state.scene.view);
    compare.render_a(ctx, renderer, size, camera, view);
    if compare.view == CompareView::Difference {
        let key = compare.key(camera, view, edits);
        compare.update_difference(ctx, renderer, key);
    }
}

/// `error` across the viewport, in place of its image.
pub(super) fn paint_error(ui: &egui::Ui, rect: egui::Rect, error: &str) {
    ui.painter().text(
        rect.center(),
        egui::Align2::CENTER_CENTER,
        error,
        egui::FontId::proportional(15.0),
        egui::Color32::LIGHT_RED,
    );
}

/// What a failed frame does; whether the viewport stops this frame: a
/// failed layout switch is a toast (the previous layout renders from the
/// next frame), a lost device waits for the next frame's rebuild, any
/// other failure becomes the viewport's `error`.
pub(super) fn stop_after_failed_frame(
    renderer: &Renderer,
    e: ubershade_renderer::RendererError,
    state: &mut EditorState,
    ctx: &egui::Context,
    error: &mut Option<String>,
) -> bool {
    if renderer.layout_fault().is_some() {
        state.toast(ctx.input(|i| i.time), e.to_string(), true);
        ctx.request_repaint();
        false
    } else if renderer.gpu().device_lost().is_some() {
        ctx.request_repaint();
        true
    } else {
        *error = Some(e.to_string());
        true
    }
}

/// Resizes `renderer` to the size `adaptive` gives the panel's `size`
/// (smaller during a slow drag: `interacting`, and the last frame's
/// `cpu_ms` and GPU time) and returns it; asks for a repaint while a step
/// is pending.
pub(super) fn resize_adaptively(
    (adaptive, renderer): (&mut AdaptiveResolution, &mut Renderer),
    size: (u32, u32),
    (interacting, cpu_ms): (bool, f32),
    ctx: &egui::Context,
) -> (u32, u32) {
    let last = FrameCost {
        cpu_ms,
        gpu_ms: renderer.timing().gpu_frame_ms(),
    };
    let (width, height) = adaptive.render_size(size, interacting, last);
    if adaptive.needs_repaint() {
        ctx.request_repaint();
    }
    renderer.resize(width, height);
    (width, height)
}
