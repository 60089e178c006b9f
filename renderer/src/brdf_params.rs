//! The parameters of one BRDF evaluation, shared by the CPU reference
//! ([`crate::reference::brdf`]), the GPU evaluator ([`crate::brdf_gpu`]) and
//! the `ubershade brdf` command (DESIGN.md §4): [`BrdfParams`] in f64, its
//! command-line parser, and [`GpuBrdfParams`], the byte image of the WGSL
//! `struct BrdfParams` of `shaders/brdf.wgsl`.
//!
//! Values are stored as given; the documented clamps (DESIGN.md §3.4) are
//! applied where the BRDF is evaluated, identically on the CPU and the GPU.

use crate::error::{RendererError, Result};
use crate::scene::{Material, MaterialModel, WardVariant};

/// Everything a BRDF evaluation reads, in f64.
///
/// Only the fields of [`BrdfParams::model`] matter to the result; the others
/// are kept so that switching the model keeps what was set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BrdfParams {
    /// The reflectance model.
    pub model: MaterialModel,
    /// Unshaded colour (linear RGB). Not a BRDF input: the ubershader emits it.
    pub color: [f64; 3],
    /// Diffuse reflectance kd (linear RGB).
    pub diffuse: [f64; 3],
    /// Specular reflectance ks (linear RGB).
    pub specular: [f64; 3],
    /// Blinn-Phong exponent e, clamped into [0, 1e4] at evaluation.
    pub exponent: f64,
    /// Cook-Torrance Beckmann roughness m, clamped into [0.01, 1].
    pub m: f64,
    /// Cook-Torrance index of refraction n, clamped into [1, 255].
    pub n: f64,
    /// Isotropic Ward α, clamped into [0.005, 1].
    pub alpha: f64,
    /// Anisotropic Ward αx (along the tangent), clamped into [0.005, 1].
    pub alpha_x: f64,
    /// Anisotropic Ward αy (along the bitangent), clamped into [0.005, 1].
    pub alpha_y: f64,
    /// Ward normalization (both Ward models).
    pub variant: WardVariant,
}

/// The parameter names [`BrdfParams::set_cli_param`] accepts (DESIGN.md §4).
pub const CLI_PARAM_NAMES: [&str; 10] = [
    "diffuse", "specular", "color", "exponent", "m", "n", "alpha", "alpha_x", "alpha_y", "variant",
];

impl BrdfParams {
    /// The uniform values of `material` (textures are not sampled here).
    pub fn from_material(material: &Material) -> Self {
        let rgb = |c: [f32; 3]| c.map(f64::from);
        BrdfParams {
            model: material.model,
            color: rgb(material.color),
            diffuse: rgb(material.diffuse),
            specular: rgb(material.specular),
            exponent: f64::from(material.exponent),
            m: f64::from(material.m),
            n: f64::from(material.n),
            alpha: f64::from(material.alpha),
            alpha_x: f64::from(material.alpha_x),
            alpha_y: f64::from(material.alpha_y),
            variant: material.variant,
        }
    }

    /// The defaults of [`Material::new`] for `model`.
    pub fn defaults(model: MaterialModel) -> Self {
        BrdfParams::from_material(&Material::new(model.cli_name(), model))
    }

    /// Sets one parameter from its command-line form `NAME=VALUE`, already
    /// split: colours are `r,g,b` (three finite numbers ≥ 0), scalars one
    /// finite number (out-of-range values are accepted and clamped at
    /// evaluation, as DESIGN.md §3.4 says), `variant` is `ward1992|bounded`.
    ///
    /// # Errors
    /// [`RendererError::InvalidParameter`] naming the parameter and the cause:
    /// an unknown name, a value that is not a number, not finite, negative
    /// (colours), or a colour without exactly three components.
    pub fn set_cli_param(&mut self, name: &str, value: &str) -> Result<()> {
        match name {
            "diffuse" => self.diffuse = parse_rgb(name, value)?,
            "specular" => self.specular = parse_rgb(name, value)?,
            "color" => self.color = parse_rgb(name, value)?,
            "exponent" => self.exponent = parse_scalar(name, value)?,
            "m" => self.m = parse_scalar(name, value)?,
            "n" => self.n = parse_scalar(name, value)?,
            "alpha" => self.alpha = parse_scalar(name, value)?,
            "alpha_x" => self.alpha_x = parse_scalar(name, value)?,
            "alpha_y" => self.alpha_y = parse_scalar(name, value)?,
            "variant" => {
                self.variant = WardVariant::from_cli_name(value.trim())
                    .ok_or_else(|| invalid(name, value, "expected `ward1992` or `bounded`"))?;
            }
            _ => {
                return Err(RendererError::InvalidParameter(format!(
                    "unknown parameter `{name}` (known: {})",
                    CLI_PARAM_NAMES.join(", ")
                )));
            }
        }
        Ok(())
    }

    /// The GPU image of these parameters (f32; not clamped: the shader clamps).
    pub fn to_gpu(&self) -> GpuBrdfParams {
        let rgb = |c: [f64; 3]| c.map(|x| x as f32);
        GpuBrdfParams {
            diffuse: rgb(self.diffuse),
            model: self.model.id(),
            specular: rgb(self.specular),
            variant: ward_variant_id(self.variant),
            color: rgb(self.color),
            exponent: self.exponent as f32,
            m: self.m as f32,
            n: self.n as f32,
            alpha: self.alpha as f32,
            alpha_x: self.alpha_x as f32,
            alpha_y: self.alpha_y as f32,
            padding: [0; 3],
        }
    }
}

/// The WGSL id of a Ward variant (`WARD_VARIANT_1992 = 0u`,
/// `WARD_VARIANT_BOUNDED = 1u`): its declaration order in [`WardVariant`].
pub const fn ward_variant_id(variant: WardVariant) -> u32 {
    variant as u32
}

/// The WGSL `struct BrdfParams` of `shaders/brdf.wgsl`, byte for byte.
///
/// 80 bytes, 16-byte aligned, valid in uniform and storage buffers: every
/// `vec3<f32>` (offsets 0, 16, 32) is followed by a 4-byte scalar that fills
/// its 16-byte row, and `padding` stands for the struct's tail padding
/// (68 → 80, a multiple of its alignment 16).
#[repr(C, align(16))]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GpuBrdfParams {
    /// kd, offset 0.
    pub diffuse: [f32; 3],
    /// Material id ([`MaterialModel::id`]), offset 12.
    pub model: i32,
    /// ks, offset 16.
    pub specular: [f32; 3],
    /// [`ward_variant_id`], offset 28.
    pub variant: u32,
    /// Unshaded colour, offset 32.
    pub color: [f32; 3],
    /// Offset 44.
    pub exponent: f32,
    /// Offset 48.
    pub m: f32,
    /// Offset 52.
    pub n: f32,
    /// Offset 56.
    pub alpha: f32,
    /// Offset 60.
    pub alpha_x: f32,
    /// Offset 64.
    pub alpha_y: f32,
    /// Tail padding, offsets 68..80; always 0.
    pub padding: [u32; 3],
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
mod tests {
    use super::*;

    #[test]
    fn gpu_layout_is_80_bytes() {
        assert_eq!(std::mem::size_of::<GpuBrdfParams>(), 80);
        assert_eq!(std::mem::align_of::<GpuBrdfParams>(), 16);
        assert_eq!(std::mem::offset_of!(GpuBrdfParams, model), 12);
        assert_eq!(std::mem::offset_of!(GpuBrdfParams, variant), 28);
        assert_eq!(std::mem::offset_of!(GpuBrdfParams, exponent), 44);
        assert_eq!(std::mem::offset_of!(GpuBrdfParams, alpha_y), 64);
    }

    #[test]
    fn defaults_follow_material_new() {
        let p = BrdfParams::defaults(MaterialModel::CookTorrance);
        let m = Material::new("x", MaterialModel::CookTorrance);
        assert_eq!(p.model, MaterialModel::CookTorrance);
        assert_eq!(p.m, f64::from(m.m));
        assert_eq!(p.n, f64::from(m.n));
        assert_eq!(p.diffuse, m.diffuse.map(f64::from));
        assert_eq!(p.variant, m.variant);
    }

    #[test]
    fn cli_params_parse() -> std::result::Result<(), Box<dyn std::error::Error>> {
        let mut p = BrdfParams::defaults(MaterialModel::WardAniso);
        p.set_cli_param("diffuse", "0.1, 0.2,0.3")?;
        p.set_cli_param("specular", "1,0,0.5")?;
        p.set_cli_param("color", "2,2,2")?;
        p.set_cli_param("exponent", "128")?;
        p.set_cli_param("m", "0.25")?;
        p.set_cli_param("n", "1.33")?;
        p.set_cli_param("alpha", "0.07")?;
        p.set_cli_param("alpha_x", "0.05")?;
        p.set_cli_param("alpha_y", "-3")?;
        p.set_cli_param("variant", "bounded")?;
        assert_eq!(p.diffuse, [0.1, 0.2, 0.3]);
        assert_eq!(p.specular, [1.0, 0.0, 0.5]);
        assert_eq!(p.color, [2.0, 2.0, 2.0]);
        assert_eq!((p.exponent, p.m, p.n), (128.0, 0.25, 1.33));
        assert_eq!((p.alpha, p.alpha_x, p.alpha_y), (0.07, 0.05, -3.0));
        assert_eq!(p.variant, WardVariant::Bounded);
        p.set_cli_param("variant", "ward1992")?;
        assert_eq!(p.variant, WardVariant::Ward1992);
        Ok(())
    }

    #[test]
    fn bad_cli_params_name_parameter_and_cause() {
        let cases = [
            ("diffuse", "1,2", "3 comma-separated"),
            ("specular", "1,2,3,4", "got 4"),
            ("color", "1,x,3", "`x` is not a number"),
            ("diffuse", "1,-1,3", "negative"),
            ("exponent", "inf", "not finite"),
            ("m", "NaN", "not finite"),
            ("alpha", "", "is not a number"),
            ("variant", "ward2010", "ward1992"),
            ("roughness", "0.3", "unknown parameter `roughness`"),
        ];
        for (name, value, cause) in cases {
            let mut p = BrdfParams::defaults(MaterialModel::Ward);
            let before = p;
            match p.set_cli_param(name, value) {
                Ok(()) => panic!("{name}={value} was accepted"),
                Err(e) => {
                    let msg = e.to_string();
                    assert!(msg.contains(name), "{msg:?} does not name {name}");
                    assert!(msg.contains(cause), "{msg:?} does not say {cause:?}");
                }
            }
            assert_eq!(p, before, "a rejected value must not change the parameters");
        }
    }
}
