//! The error of an image against a reference: RMSE and max abs over the
//! linear RGB of the pixels the reference covers, and the mean FLIP of both
//! images sRGB-encoded ([`image_error`], [`image_difference`] with the FLIP
//! map). The bench's, the editor's compare window's and the tests'.

use anyhow::{Result, bail};
use ubershade_renderer::color::linear_to_srgb;

/// Error of a deferred final buffer against the forward reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageError {
    pub rmse: f64,
    pub max_abs: f64,
    pub flip_mean: f64,
}

/// RMSE and max abs over the linear RGB of pixels the reference covers
/// (alpha 1), and the mean FLIP of both images sRGB-encoded.
pub fn image_error(
    reference: &[[f32; 4]],
    test: &[[f32; 4]],
    width: u32,
    height: u32,
) -> Result<ImageError> {
    image_difference(reference, test, width, height).map(|(error, _)| error)
}

/// [`image_error`] and the per-pixel FLIP map it averaged.
pub fn image_difference(
    reference: &[[f32; 4]],
    test: &[[f32; 4]],
    width: u32,
    height: u32,
) -> Result<(ImageError, nv_flip::FlipImageFloat)> {
    if reference.len() != test.len() || reference.len() != (width * height) as usize {
        bail!(
            "image sizes differ: reference {} pixels, test {}, expected {width}x{height}",
            reference.len(),
            test.len()
        );
    }
    let (mut sum, mut max_abs, mut count) = (0.0f64, 0.0f64, 0usize);
    for (r, t) in reference.iter().zip(test) {
        if r[3] < 0.5 {
            continue;
        }
        for c in 0..3 {
            let d = f64::from(t[c]) - f64::from(r[c]);
            sum += d * d;
            max_abs = max_abs.max(d.abs());
            count += 1;
        }
    }
    let rmse = if count == 0 {
        0.0
    } else {
        (sum / count as f64).sqrt()
    };
    let srgb = |image: &[[f32; 4]]| -> Vec<u8> {
        image
            .iter()
            .flat_map(|p| [p[0], p[1], p[2]])
            .map(|c| (linear_to_srgb(c.clamp(0.0, 1.0)) * 255.0).round() as u8)
            .collect()
    };
    let flip = nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(width, height, &srgb(reference)),
        nv_flip::FlipImageRgb8::with_data(width, height, &srgb(test)),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    let values = flip.to_vec();
    let flip_mean = values.iter().map(|v| f64::from(*v)).sum::<f64>() / values.len().max(1) as f64;
    Ok((
        ImageError {
            rmse,
            max_abs,
            flip_mean,
        },
        flip,
    ))
}
