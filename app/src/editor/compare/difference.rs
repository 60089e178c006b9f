//! The A/B difference (issue 14, part 2): two read-back final images
//! (linear radiance, alpha 1 where covered) become RMSE, max abs and mean
//! FLIP ([`crate::bench::measure::image_difference`], the bench's own
//! metric) and a heat map, on a thread of its own so the UI never waits.
//!
//! The heat map is either FLIP's (magma, 0 → 1) or |A − B| (the largest
//! channel's absolute difference on view.wgsl's heat ramp, black → red →
//! yellow → white, from 0 to the pair's max abs).

use std::sync::mpsc;

use anyhow::Result;
use ubershade_renderer::readback::RadianceImage;

use crate::bench::measure::{ImageError, image_difference};

/// Which heat map the difference view shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DifferenceMetric {
    /// NVIDIA FLIP of the sRGB images (perceptual, 0 → 1).
    #[default]
    Flip,
    /// |A − B| of the linear radiance, scaled to the pair's max abs.
    Absolute,
}

impl DifferenceMetric {
    pub const ALL: [DifferenceMetric; 2] = [DifferenceMetric::Flip, DifferenceMetric::Absolute];

    pub fn display_name(self) -> &'static str {
        match self {
            DifferenceMetric::Flip => "FLIP",
            DifferenceMetric::Absolute => "|A − B|",
        }
    }
}

/// A finished difference.
pub struct Difference {
    /// What it was computed for ([`super::compare::Compare`]'s key).
    pub key: u64,
    pub metric: DifferenceMetric,
    /// The |A − B| ramp's top (radiance).
    pub abs_top: f32,
    pub error: ImageError,
    pub width: u32,
    pub height: u32,
    /// RGB8, row-major, top row first.
    pub heat_rgb: Vec<u8>,
}

/// The heat ramp of view.wgsl at t ∈ [0, 1] (black → red → yellow → white).
pub fn heat_ramp(t: f32) -> [f32; 3] {
    let x = 3.0 * t.clamp(0.0, 1.0);
    [x, x - 1.0, x - 2.0].map(|c| c.clamp(0.0, 1.0))
}

/// Computes the difference of `a` and `b` (the same size). The |A − B|
/// ramp tops out at `abs_top`, or at the pair's max abs when it is 0.
pub fn compute(
    key: u64,
    metric: DifferenceMetric,
    abs_top: f32,
    a: &RadianceImage,
    b: &RadianceImage,
) -> Result<Difference> {
    let (width, height) = (a.width, a.height);
    let (error, flip) = image_difference(&a.rgba, &b.rgba, width, height)?;
    let heat_rgb = match metric {
        DifferenceMetric::Flip => flip.apply_color_lut(&nv_flip::magma_lut()).to_vec(),
        DifferenceMetric::Absolute => {
            let top = if abs_top > 0.0 {
                abs_top
            } else {
                error.max_abs as f32
            };
            let scale = if top > 0.0 { 1.0 / top } else { 0.0 };
            a.rgba
                .iter()
                .zip(&b.rgba)
                .flat_map(|(p, q)| {
                    let d = (0..3).map(|c| (p[c] - q[c]).abs()).fold(0.0, f32::max);
                    heat_ramp(d * scale).map(|c| (c * 255.0).round() as u8)
                })
                .collect()
        }
    };
    let abs_top = if abs_top > 0.0 {
        abs_top
    } else {
        error.max_abs as f32
    };
    Ok(Difference {
        key,
        metric,
        abs_top,
        error,
        width,
        height,
        heat_rgb,
    })
}

/// One difference being computed on its thread.
pub struct DifferenceJob {
    pub key: u64,
    receiver: mpsc::Receiver<Result<Difference>>,
}

impl DifferenceJob {
    /// Starts computing on a thread.
    pub fn start(
        key: u64,
        metric: DifferenceMetric,
        abs_top: f32,
        a: RadianceImage,
        b: RadianceImage,
    ) -> Self {
        let (sender, receiver) = mpsc::channel();
        std::thread::spawn(move || {
            // The receiver may be gone (A released): nothing to report then.
            let _ = sender.send(compute(key, metric, abs_top, &a, &b));
        });
        DifferenceJob { key, receiver }
    }

    /// The result once the thread is done (`None` while it runs; an error
    /// if it failed or died).
    pub fn poll(&self) -> Option<Result<Difference>> {
        match self.receiver.try_recv() {
            Ok(result) => Some(result),
            Err(mpsc::TryRecvError::Empty) => None,
            Err(mpsc::TryRecvError::Disconnected) => Some(Err(anyhow::anyhow!(
                "the difference thread stopped without a result"
            ))),
        }
    }
}
