//! Each model's specular-lobe width α, a row fact of the material-model
//! table ([`super::MaterialModelSpec::lobe_width`]): the GGX width the
//! reference path's BRDF sampler draws with, the prefiltered path's lookup
//! reads at (r = √α) and the filtered path's sample lobe uses. The WGSL
//! `brdf_sampling_alpha` is generated from it (one case per model, the last
//! also the switch's default: no model falls through to 0), and the albedo
//! tables turn a width back into a model's parameters with
//! [`LobeWidth::with_alpha`].

use super::Param;
use crate::brdf_params::BrdfParams;

/// How a model's parameters give its lobe width (αx, αy).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LobeWidth {
    /// No specular lobe (α = 0: the samplers draw the cosine lobe alone).
    None,
    /// Blinn-Phong: α = √(2 / (e + 2)) from the exponent, both ways.
    BlinnPhongExponent(Param),
    /// One width parameter, both ways (Cook-Torrance's m, Ward's α).
    Isotropic(Param),
    /// The tangent and bitangent widths (αx, αy).
    Anisotropic(Param, Param),
}

impl LobeWidth {
    /// (αx, αy) of parameters `p` (clamped by the caller, as the WGSL's
    /// `brdf_clamp_params` does).
    pub fn alpha(self, p: &BrdfParams) -> [f64; 2] {
        match self {
            LobeWidth::None => [0.0, 0.0],
            LobeWidth::BlinnPhongExponent(exponent) => {
                let a = (2.0 / (p.scalar(exponent) + 2.0)).sqrt();
                [a, a]
            }
            LobeWidth::Isotropic(width) => [p.scalar(width); 2],
            LobeWidth::Anisotropic(x, y) => [p.scalar(x), p.scalar(y)],
        }
    }

    /// The WGSL expression of (αx, αy) of clamped parameters `p`.
    pub fn wgsl(self) -> String {
        match self {
            LobeWidth::None => "vec2<f32>(0.0)".into(),
            LobeWidth::BlinnPhongExponent(exponent) => {
                format!("vec2<f32>(sqrt(2.0 / (p.{} + 2.0)))", exponent.name())
            }
            LobeWidth::Isotropic(width) => format!("vec2<f32>(p.{})", width.name()),
            LobeWidth::Anisotropic(x, y) => {
                format!("vec2<f32>(p.{}, p.{})", x.name(), y.name())
            }
        }
    }

    /// `p` with its width set to `alpha` both ways (the inverse of
    /// [`LobeWidth::alpha`] on an isotropic lobe).
    pub fn with_alpha(self, p: BrdfParams, alpha: f64) -> BrdfParams {
        match self {
            LobeWidth::None => p,
            LobeWidth::BlinnPhongExponent(exponent) => {
                p.with(exponent, [2.0 / (alpha * alpha) - 2.0; 3])
            }
            LobeWidth::Isotropic(width) => p.with(width, [alpha; 3]),
            LobeWidth::Anisotropic(x, y) => p.with(x, [alpha; 3]).with(y, [alpha; 3]),
        }
    }
}
