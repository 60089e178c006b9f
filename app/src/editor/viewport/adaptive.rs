//! Adaptive resolution: while the user drags (a slider, a colour picker,
//! the viewport's orbit or pan: any egui drag, or the pointer held on the
//! viewport) and the last frame took longer than
//! [`AdaptiveResolution::threshold_ms`] ([`SLOW_FRAME_MS`] by default), the
//! viewport renders at 1/2 of its size, then at 1/4 if frames are still
//! slow, and egui stretches the image over the panel (the output texture is
//! registered with a linear filter). When the drag ends the viewport renders
//! at full size again. The scale changes only when this state changes, so
//! the renderer's targets are reallocated on a step, never every frame.
//!
//! This module owns the state machine and the size it asks for;
//! `Viewport::ui` calls [`AdaptiveResolution::render_size`] once a frame.
//! It is on by default and the View menu turns it off; the choice is an
//! editor preference (eframe storage, [`ADAPTIVE_KEY`]), not part of the
//! scene: it is about this machine's GPU, and a scene file opened on a fast
//! GPU should not carry it.

use std::time::Instant;

/// A frame slower than this, in milliseconds, during a drag lowers the
/// resolution (the one place the default is written).
pub const SLOW_FRAME_MS: f32 = 50.0;

/// Frames rendered at a reduced scale before the next step down: the GPU
/// time the decision reads is one or two frames late, so the frames at the
/// new scale are measured before the scale drops again.
const FRAMES_PER_STEP: u32 = 3;

/// eframe storage key of [`AdaptiveResolution::enabled`].
pub const ADAPTIVE_KEY: &str = "ubershade.adaptive_resolution";

/// The fraction of the viewport's size the renderer renders at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    Full,
    Half,
    Quarter,
}

impl Scale {
    /// Each side is divided by this.
    pub fn divisor(self) -> u32 {
        match self {
            Scale::Full => 1,
            Scale::Half => 2,
            Scale::Quarter => 4,
        }
    }

    /// The next scale down (the lowest stays).
    fn lower(self) -> Scale {
        match self {
            Scale::Full => Scale::Half,
            Scale::Half | Scale::Quarter => Scale::Quarter,
        }
    }
}

/// What one viewport frame cost, for the decision.
#[derive(Clone, Copy, Debug, Default)]
pub struct FrameCost {
    /// CPU time of the renderer's last render call (submit included), ms.
    pub cpu_ms: f32,
    /// GPU time of a recent frame from timestamps, where measured, ms.
    pub gpu_ms: Option<f32>,
}

/// The viewport's adaptive resolution (see the module docs).
#[derive(Clone, Debug)]
pub struct AdaptiveResolution {
    /// On by default; View → Adaptive resolution.
    pub enabled: bool,
    /// A frame slower than this (ms) during a drag lowers the scale (tests
    /// set 0: every frame is slow).
    pub threshold_ms: f32,
    scale: Scale,
    /// Frames rendered at `scale` in this drag.
    frames_at_scale: u32,
    /// When the previous frame started, if it was in a drag (the time
    /// between two frames of a drag is what the user waits for; the time
    /// since an idle frame is not).
    previous_drag_frame: Option<Instant>,
    /// The last [`AdaptiveResolution::render_size`] changed the scale.
    changed: bool,
}

impl Default for AdaptiveResolution {
    fn default() -> Self {
        AdaptiveResolution {
            enabled: true,
            threshold_ms: SLOW_FRAME_MS,
            scale: Scale::Full,
            frames_at_scale: 0,
            previous_drag_frame: None,
            changed: false,
        }
    }
}

impl AdaptiveResolution {
    /// The size to render this frame for a viewport of `full` physical
    /// pixels, while the user drags (`interacting`) or not, after a frame
    /// that cost `last`. Steps down one scale when that frame was slow
    /// (at once from full size, after [`FRAMES_PER_STEP`] frames at a
    /// reduced one); full size when the drag ends or the feature is off.
    pub fn render_size(
        &mut self,
        full: (u32, u32),
        interacting: bool,
        last: FrameCost,
    ) -> (u32, u32) {
        let now = Instant::now();
        let before = self.scale;
        if !self.enabled || !interacting {
            self.scale = Scale::Full;
            self.frames_at_scale = 0;
            self.previous_drag_frame = None;
        } else {
            let interval_ms = self
                .previous_drag_frame
                .map_or(0.0, |t| now.duration_since(t).as_secs_f32() * 1e3);
            let frame_ms = last.cpu_ms.max(last.gpu_ms.unwrap_or(0.0)).max(interval_ms);
            let settled = self.scale == Scale::Full || self.frames_at_scale >= FRAMES_PER_STEP;
            if frame_ms > self.threshold_ms && settled && self.scale != Scale::Quarter {
                self.scale = self.scale.lower();
                self.frames_at_scale = 0;
            }
            self.frames_at_scale += 1;
            self.previous_drag_frame = Some(now);
        }
        self.changed = self.scale != before;
        let divisor = self.scale.divisor();
        ((full.0 / divisor).max(1), (full.1 / divisor).max(1))
    }

    /// The scale of the last [`AdaptiveResolution::render_size`].
    pub fn scale(&self) -> Scale {
        self.scale
    }

    /// Whether egui must draw another frame without waiting for input:
    /// while the scale is reduced (so that the release renders full size)
    /// and after a change (the status bar, laid out before the viewport,
    /// shows the scale one frame late).
    pub fn needs_repaint(&self) -> bool {
        self.changed || self.scale != Scale::Full
    }

    /// The status bar's note while the resolution is reduced
    /// (`"adaptive 1/2"`), else `None`.
    pub fn status_label(&self) -> Option<String> {
        (self.scale != Scale::Full).then(|| format!("adaptive 1/{}", self.scale.divisor()))
    }
}

#[cfg(test)]
#[path = "tests/adaptive.rs"]
mod tests;
