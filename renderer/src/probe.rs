//! The pixel probe: reads the g-buffer back at one pixel and decodes it the
//! way the ubershader reads it (`shaders/gbuffer.wgsl`, mirrored by
//! [`crate::reference::deferred`]): material id and model, diffuse colour,
//! eye-space position, normal, tangent and bitangent sign, the BRDF
//! parameters the ubershader shades with, and the final linear radiance.
//!
//! The editor shows a [`PixelProbe`] on Ctrl+click. Each probe reads the
//! whole of five g-buffer textures (and depth, in the compact layout) back (one click, not a frame loop), so it
//! also sees exactly the bytes a read-back test sees.

use glam::DVec3;

use crate::brdf_params::BrdfParams;
use crate::error::{RendererError, Result};
use crate::reference::deferred::{Surface, surface_brdf_params};
use crate::renderer::Renderer;
use crate::scene::{BACKGROUND_ID, MaterialModel};

/// One decoded g-buffer pixel and its final radiance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelProbe {
    /// Pixel column, 0 at the left.
    pub x: u32,
    /// Pixel row, 0 at the top.
    pub y: u32,
    /// The signed material id of material 1 (0: background; ±6: anisotropic
    /// Ward with its bitangent sign).
    pub material_id: i32,
    /// The model of `|material_id|`; `None` for the background.
    pub model: Option<MaterialModel>,
    /// Diffuse colour after textures (linear RGB).
    pub diffuse: [f32; 3],
    /// Eye-space position.
    pub position: [f32; 3],
    /// Decoded eye-space normal (unit length).
    pub normal: [f32; 3],
    /// Decoded eye-space tangent, where the pixel stores one (anisotropic Ward).
    pub tangent: Option<[f32; 3]>,
    /// The bitangent sign s of b = s · cross(n, t) (±1) where `tangent` is
    /// set; 0 elsewhere.
    pub bitangent_sign: f32,
    /// The BRDF parameters the ubershader shades this pixel with (textures
    /// applied); `None` for the background.
    pub params: Option<BrdfParams>,
    /// The ubershader's output at this pixel: linear radiance.
    pub final_radiance: [f32; 3],
    /// The decoded surface itself, for reshading with
    /// [`crate::reference::deferred::shade`].
    pub surface: Surface,
}

impl PixelProbe {
    /// The rebuilt bitangent s · cross(n, t), where the pixel has a tangent.
    pub fn bitangent(&self) -> Option<[f32; 3]> {
        self.tangent.map(|t| {
            let n = glam::Vec3::from_array(self.normal);
            (self.bitangent_sign * n.cross(glam::Vec3::from_array(t))).to_array()
        })
    }

    /// Whether nothing was drawn at this pixel.
    pub fn is_background(&self) -> bool {
        self.material_id == BACKGROUND_ID
    }
}

/// Probes pixel (`x`, `y`) of the last frame `renderer` rendered.
///
/// # Errors
/// [`RendererError::InvalidParameter`] when the pixel lies outside the
/// render targets; [`RendererError::Gpu`] when a read-back fails.
pub fn probe_pixel(renderer: &Renderer, x: u32, y: u32) -> Result<PixelProbe> {
    let (width, height) = renderer.size();
    if x >= width || y >= height {
        return Err(RendererError::InvalidParameter(format!(
            "pixel probe at ({x}, {y}) lies outside the {width}x{height} viewport"
        )));
    }
    let gbuffer = renderer.readback().gbuffer_all()?;
    let i = y as usize * gbuffer.width as usize + x as usize;
    if i >= gbuffer.len() {
        return Err(RendererError::Gpu(format!(
            "the g-buffer read-back holds {} pixels, too few for pixel ({x}, {y})",
            gbuffer.len()
        )));
    }
    Ok(decode(x, y, gbuffer.surface(i), gbuffer.final_radiance[i]))
}

/// Builds the probe of a decoded surface, as the ubershader interprets it.
fn decode(x: u32, y: u32, surface: Surface, final_texel: [f32; 4]) -> PixelProbe {
    let f32x3 = |v: DVec3| v.as_vec3().to_array();
    let model = if surface.material_id == BACKGROUND_ID {
        None
    } else {
        MaterialModel::from_id(surface.material_id)
    };
    let (tangent, bitangent_sign) = match model {
        Some(m) if m.needs_tangent() => {
            let t = surface.tangent();
            let sign = if surface.material_id < 0 { -1.0 } else { 1.0 };
            (Some(f32x3(t)), sign)
        }
        _ => (None, 0.0),
    };
    PixelProbe {
        x,
        y,
        material_id: surface.material_id,
        model,
        diffuse: f32x3(surface.diffuse),
        position: f32x3(surface.position),
        normal: f32x3(surface.normal),
        tangent,
        bitangent_sign,
        params: model.map(|_| surface_brdf_params(&surface)),
        final_radiance: [final_texel[0], final_texel[1], final_texel[2]],
        surface,
    }
}

#[cfg(test)]
#[path = "tests/probe.rs"]
mod tests;
