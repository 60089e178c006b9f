//! The parameters of one BRDF evaluation, shared by the CPU reference
//! ([`crate::reference::brdf`]), the GPU evaluator ([`crate::brdf_gpu`]) and
//! the `ubershade brdf` command (DESIGN.md §4): [`BrdfParams`] in f64, its
//! command-line parser, and [`GpuBrdfParams`], the byte image of the WGSL
//! `struct BrdfParams` of `shaders/brdf.wgsl`.
//!
//! Values are stored as given; the documented clamps (DESIGN.md §3.4) are
//! applied where the BRDF is evaluated, identically on the CPU and the GPU.

use crate::error::{RendererError, Result};
use crate::impl_param_access;
use crate::material_models::wgsl::{GPU_BRDF_PARAMS_WORDS, gpu_word_offset};
use crate::material_models::{MODEL_VARIANT_OFF, MODEL_VARIANT_ON, Param, ParamKind};
use crate::scene::{Material, MaterialModel, WardVariant};

macro_rules! define_brdf_params {
    ([] $( { $variant:ident, $field:ident, $kind:ident, $spec:expr } ),* $(,)?) => {
        /// Everything a BRDF evaluation reads, in f64: one field per row of
        /// the material-model table, as given (clamped at evaluation).
        ///
        /// Only the fields of [`BrdfParams::model`] matter to the result; the
        /// others are kept so that switching the model keeps what was set.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct BrdfParams {
            /// The reflectance model.
            pub model: MaterialModel,
            $(
                /// A parameter (see its [`Param`] row).
                pub $field: $crate::param_field_type!($kind, f64),
            )*
            /// Ward normalization (both Ward models).
            pub variant: WardVariant,
            /// GGX's multiple-scattering compensation (`brdf_multiscatter.rs`).
            pub multiscatter: bool,
        }

        impl BrdfParams {
            /// All parameters 0 (what a g-buffer surface leaves unset).
            pub fn zero(model: MaterialModel) -> Self {
                BrdfParams {
                    model,
                    $( $field: Default::default(), )*
                    variant: WardVariant::Ward1992,
                    multiscatter: false,
                }
            }
        }
    };
}

crate::for_each_param!(define_brdf_params);
crate::for_each_param!(impl_param_access(BrdfParams, f64));

/// What `--param` accepts besides the table's parameters.
pub const VARIANT_PARAM: &str = "variant";
/// `multiscatter=on|off`: GGX's multiple-scattering compensation.
pub const MULTISCATTER_PARAM: &str = "multiscatter";

/// The parameter names [`BrdfParams::set_cli_param`] accepts (DESIGN.md §4):
/// every parameter of the table, then `variant` and `multiscatter`.
pub fn cli_param_names() -> Vec<&'static str> {
    Param::ALL
        .iter()
        .map(|p| p.name())
        .chain([VARIANT_PARAM, MULTISCATTER_PARAM])
        .collect()
}

impl BrdfParams {
    /// The uniform values of `material` (textures are not sampled here).
    pub fn from_material(material: &Material) -> Self {
        let mut p = BrdfParams::zero(material.model);
        for param in Param::ALL {
            p.set(param, material.get(param).map(f64::from));
        }
        p.variant = material.variant;
        p.multiscatter = material.multiscatter;
        p
    }

    /// Whether it shades with GGX's multiple-scattering compensation (the
    /// flag set on a model that has it; [`Material::uses_multiscatter`]).
    pub fn uses_multiscatter(&self) -> bool {
        self.multiscatter && self.model.spec().multiscatter
    }

    /// The model's variant bit ([`crate::material_models::MODEL_VARIANT_ON`]):
    /// the bounded normalization of a Ward model, the compensation of GGX.
    pub fn variant_bit(&self) -> bool {
        variant_bit(self.model, self.variant, self.multiscatter)
    }

    /// The defaults of [`Material::new`] for `model`.
    pub fn defaults(model: MaterialModel) -> Self {
        BrdfParams::from_material(&Material::new(model.cli_name(), model))
    }

    /// A copy with `param` set to `value` (a scalar from element 0).
    pub fn with(mut self, param: Param, value: [f64; 3]) -> Self {
        self.set(param, value);
        self
    }

    /// Sets one parameter from its command-line form `NAME=VALUE`, already
    /// split: colours are `r,g,b` (three finite numbers ≥ 0), scalars one
    /// finite number (out-of-range values are accepted and clamped at
    /// evaluation, as DESIGN.md §3.4 says), `variant` is `ward1992|bounded`,
    /// `multiscatter` is `on|off`.
    ///
    /// # Errors
    /// [`RendererError::InvalidParameter`] naming the parameter and the cause:
    /// an unknown name, a value that is not a number, not finite, negative
    /// (colours), or a colour without exactly three components.
    pub fn set_cli_param(&mut self, name: &str, value: &str) -> Result<()> {
        if name == VARIANT_PARAM {
            self.variant = WardVariant::from_cli_name(value.trim())
                .ok_or_else(|| invalid(name, value, "expected `ward1992` or `bounded`"))?;
            return Ok(());
        }
        if name == MULTISCATTER_PARAM {
            self.multiscatter = match value.trim() {
                "on" => true,
                "off" => false,
                _ => return Err(invalid(name, value, "expected `on` or `off`")),
            };
            return Ok(());
        }
        let Some(param) = Param::from_name(name) else {
            return Err(RendererError::InvalidParameter(format!(
                "unknown parameter `{name}` (known: {})",
                cli_param_names().join(", ")
            )));
        };
        let parsed = match param.spec().kind {
            ParamKind::Colour => parse_rgb(name, value)?,
            ParamKind::Scalar => [parse_scalar(name, value)?, 0.0, 0.0],
        };
        self.set(param, parsed);
        Ok(())
    }

    /// The GPU image of these parameters (f32; not clamped: the shader clamps).
    pub fn to_gpu(&self) -> GpuBrdfParams {
        let mut words = [0u32; GPU_BRDF_PARAMS_WORDS];
        words[0] = self.model.id() as u32;
        words[1] = if self.variant_bit() {
            MODEL_VARIANT_ON
        } else {
            MODEL_VARIANT_OFF
        };
        for param in Param::ALL {
            let at = gpu_word_offset(param);
            let value = self.get(param);
            let channels = if param.is_colour() { 3 } else { 1 };
            for (c, x) in value.iter().take(channels).enumerate() {
                words[at + c] = (*x as f32).to_bits();
            }
        }
        GpuBrdfParams { words }
    }
}

/// The variant bit of a `model` with Ward normalization `variant` and
/// compensation `multiscatter`: each applies only to the models whose table
/// row says so ([`crate::material_models::MaterialModelSpec`]).
pub fn variant_bit(model: MaterialModel, variant: WardVariant, multiscatter: bool) -> bool {
    let spec = model.spec();
    (spec.ward_variant && variant == WardVariant::Bounded) || (spec.multiscatter && multiscatter)
}

/// The WGSL `struct BrdfParams` (generated from the material-model table,
/// see [`crate::material_models::wgsl`]), word for word: model (i32),
/// variant, two padding words, one 16-byte row per colour, one word per
/// scalar, padded to a multiple of 16 bytes. Valid in uniform and storage
/// buffers; a test checks the offsets against naga's layout of the WGSL.
#[repr(C, align(16))]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GpuBrdfParams {
    pub words: [u32; GPU_BRDF_PARAMS_WORDS],
}

impl Default for GpuBrdfParams {
    fn default() -> Self {
        GpuBrdfParams {
            words: [0; GPU_BRDF_PARAMS_WORDS],
        }
    }
}

fn invalid(name: &str, value: &str, cause: impl std::fmt::Display) -> RendererError {
    RendererError::InvalidParameter(format!("`{name}={value}`: {cause}"))
}

fn parse_number(name: &str, value: &str, text: &str) -> Result<f64> {
    let x: f64 = text
        .trim()
        .parse()
        .map_err(|_| invalid(name, value, format!("`{}` is not a number", text.trim())))?;
    if !x.is_finite() {
        return Err(invalid(
            name,
            value,
            format!("`{}` is not finite", text.trim()),
        ));
    }
    Ok(x)
}

fn parse_scalar(name: &str, value: &str) -> Result<f64> {
    parse_number(name, value, value)
}

fn parse_rgb(name: &str, value: &str) -> Result<[f64; 3]> {
    let parts: Vec<&str> = value.split(',').collect();
    if parts.len() != 3 {
        return Err(invalid(
            name,
            value,
            format!(
                "expected 3 comma-separated components r,g,b, got {}",
                parts.len()
            ),
        ));
    }
    let mut rgb = [0.0; 3];
    for (slot, part) in rgb.iter_mut().zip(&parts) {
        let x = parse_number(name, value, part)?;
        if x < 0.0 {
            return Err(invalid(name, value, format!("component {x} is negative")));
        }
        *slot = x;
    }
    Ok(rgb)
}

#[cfg(test)]
#[path = "tests/brdf_params.rs"]
mod tests;
