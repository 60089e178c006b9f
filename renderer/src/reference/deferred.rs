//! The CPU reference of the deferred path: decodes g-buffer texels exactly
//! as `shaders/gbuffer.wgsl` does (and rebuilds compact positions from depth
//! as `shaders/gbuffer_read.wgsl` does) and shades them as
//! `shaders/ubershader.wgsl` does, in f64. A test reads the g-buffer back,
//! shades it here and compares with the ubershader's final buffer.

use glam::{DVec2, DVec3};

use super::encoding::decode;
use super::lighting::{PointLight, light_contribution};
use crate::brdf_params::BrdfParams;
use crate::gbuffer::{GbufferLayout, MATERIAL_ID_TANGENT_FLAGGED};
use crate::material_models::{Material2Channel, Place};
use crate::scene::{BACKGROUND_ID, MaterialModel, NormalEncoding, WardVariant};
use crate::uniforms::GpuLight;
use crate::uniforms::ReconstructUniform;

/// One g-buffer pixel, decoded (mirror of WGSL `GbufferSurface`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    pub material_id: i32,
    /// The tangent frame is a fallback (tangent models only).
    pub tangent_flagged: bool,
    pub diffuse: DVec3,
    pub position: DVec3,
    pub normal: DVec3,
    pub specular: DVec3,
    pub data: [f64; 4],
    /// The encoding the normal and tangent were stored with.
    pub encoding: NormalEncoding,
}

pub use super::encoding::{octahedral_decode, octahedral_encode};

/// Mirror of `gbuffer_unpack` with the default (octahedral) encoding.
pub fn unpack(
    diffuse: [f32; 4],
    position: [f32; 4],
    material1: [f32; 4],
    material2: [f32; 4],
) -> Surface {
    unpack_with(
        NormalEncoding::Octahedral,
        diffuse,
        position,
        material1,
        material2,
    )
}

/// Mirror of `gbuffer_unpack` for a classic g-buffer written with
/// `encoding`: the normal is decoded with the matching mirror of
/// [`super::encoding::decode`].
pub fn unpack_with(
    encoding: NormalEncoding,
    diffuse: [f32; 4],
    position: [f32; 4],
    material1: [f32; 4],
    material2: [f32; 4],
) -> Surface {
    let classic = GbufferLayout::new(
        crate::scene::Precision::F32,
        encoding,
        crate::gbuffer::ModelSet::ALL,
    );
    unpack_layout(
        &classic,
        diffuse,
        position,
        material1,
        material2,
        DVec3::ZERO,
    )
}

/// Mirror of `gbuffer_unpack` for `layout`. `position_slot` is slot 2 as
/// [`crate::gbuffer::decode_texel`] reads it; `depth_position` is the
/// position rebuilt from depth ([`reconstruct_position`]), used only by the
/// compact layout.
pub fn unpack_layout(
    layout: &GbufferLayout,
    diffuse: [f32; 4],
    position_slot: [f32; 4],
    material1: [f32; 4],
    material2: [f32; 4],
    depth_position: DVec3,
) -> Surface {
    let d = |a: [f32; 4], i: usize| f64::from(a[i]);
    let raw_id = d(material1, 0).round() as i32;
    let tangent_flagged = raw_id.abs() >= MATERIAL_ID_TANGENT_FLAGGED;
    let unflagged = raw_id.abs()
        - if tangent_flagged {
            MATERIAL_ID_TANGENT_FLAGGED
        } else {
            0
        };
    let (position, encoded_normal) = if layout.position_from_depth() {
        (
            depth_position,
            DVec2::new(d(position_slot, 0), d(position_slot, 1)),
        )
    } else {
        (
            DVec3::new(
                d(position_slot, 0),
                d(position_slot, 1),
                d(position_slot, 2),
            ),
            DVec2::new(d(diffuse, 3), d(position_slot, 3)),
        )
    };
    Surface {
        material_id: if raw_id < 0 { -unflagged } else { unflagged },
        tangent_flagged,
        diffuse: DVec3::new(d(diffuse, 0), d(diffuse, 1), d(diffuse, 2)),
        position,
        normal: decode(layout.encoding, encoded_normal),
        specular: DVec3::new(d(material1, 1), d(material1, 2), d(material1, 3)),
        data: material2.map(f64::from),
        encoding: layout.encoding,
    }
}

/// Mirror of `reconstruct_position` (in f64): the eye-space point seen at
/// the centre of pixel (`x`, `y`) at reversed-Z depth `depth`.
pub fn reconstruct_position(x: u32, y: u32, depth: f32, r: &ReconstructUniform) -> DVec3 {
    let [p00, p11, p22, p32] = r.unproject.map(f64::from);
    let (width, height) = (f64::from(r.viewport[0]), f64::from(r.viewport[1]));
    let ndc_x = (f64::from(x) + 0.5) / width * 2.0 - 1.0;
    let ndc_y = 1.0 - (f64::from(y) + 0.5) / height * 2.0;
    let z = -p32 / (f64::from(depth) + p22);
    DVec3::new(ndc_x * -z / p00, ndc_y * -z / p11, z)
}

impl Surface {
    /// Mirror of `surface_tangent`: the tangent stored in material 2 (only
    /// meaningful for the tangent models).
    pub fn tangent(&self) -> DVec3 {
        let model = MaterialModel::from_id(self.material_id).unwrap_or(MaterialModel::Lambertian);
        let channels = &model.spec().material2;
        let at = |wanted| {
            channels
                .iter()
                .position(|c| *c == wanted)
                .map_or(0.0, |c| self.data[c])
        };
        decode(
            self.encoding,
            DVec2::new(
                at(Material2Channel::TangentX),
                at(Material2Channel::TangentY),
            ),
        )
    }
}

/// Mirror of the generated `material2_unpack` (material-model table): the
/// model's two scalars and its variant bit (bounded Ward, compensated GGX).
pub fn material2_unpack(model: MaterialModel, data: [f64; 4]) -> ([f64; 2], bool) {
    let mut scalars = [0.0; 2];
    let mut variant_bit = false;
    for (channel, x) in model.spec().material2.iter().zip(data) {
        match *channel {
            Material2Channel::Scalar(k) | Material2Channel::Clamped(k) => scalars[k] = x,
            Material2Channel::VariantSigned(k) => {
                scalars[k] = x.abs();
                variant_bit = x < 0.0;
            }
            Material2Channel::Zero | Material2Channel::TangentX | Material2Channel::TangentY => {}
        }
    }
    (scalars, variant_bit)
}

/// Mirror of the generated `brdf_params_at`: each parameter of `model` from
/// its place; the others are 0.
pub fn brdf_params_at(
    model: MaterialModel,
    diffuse: DVec3,
    specular: DVec3,
    scalars: [f64; 2],
    variant_bit: bool,
) -> BrdfParams {
    let mut p = BrdfParams::zero(model);
    p.multiscatter = variant_bit && model.spec().multiscatter;
    p.variant = if variant_bit && model.spec().ward_variant {
        WardVariant::Bounded
    } else {
        WardVariant::Ward1992
    };
    for (param, place) in model.spec().params {
        let value = match place {
            Place::Diffuse => diffuse.to_array(),
            Place::Specular => specular.to_array(),
            Place::Scalar0 | Place::Scalar1 => {
                [scalars[place.scalar_index().unwrap_or(0)], 0.0, 0.0]
            }
        };
        p.set(*param, value);
    }
    p
}

/// Mirror of the ubershader's `surface_brdf_params`.
pub fn surface_brdf_params(s: &Surface) -> BrdfParams {
    let model = MaterialModel::from_id(s.material_id).unwrap_or(MaterialModel::Lambertian);
    let (scalars, variant_bit) = material2_unpack(model, s.data);
    brdf_params_at(model, s.diffuse, s.specular, scalars, variant_bit)
}

/// What [`shade`] reads of a scene besides the surface: the eye-space
/// lights of one camera, the ambient and the background radiance (none
/// and black by default: a renderer without a scene).
#[derive(Clone, Debug, Default)]
pub struct SceneLighting {
    pub lights: Vec<GpuLight>,
    pub ambient: [f32; 3],
    pub background: [f32; 3],
}

impl SceneLighting {
    /// [`shade`] of `s` under this lighting.
    pub fn shade(&self, s: &Surface) -> DVec3 {
        shade(s, &self.lights, self.ambient, self.background)
    }
}

/// Mirror of `fs_main` of the ubershader: the final linear radiance.
pub fn shade(s: &Surface, lights: &[GpuLight], ambient: [f32; 3], background: [f32; 3]) -> DVec3 {
    let rgb = |c: [f32; 3]| DVec3::new(c[0].into(), c[1].into(), c[2].into());
    if s.material_id == BACKGROUND_ID {
        return rgb(background);
    }
    let model = MaterialModel::from_id(s.material_id);
    if model == Some(MaterialModel::Unshaded) {
        return s.diffuse;
    }
    let n = s.normal;
    let v = (-s.position).normalize();
    let (t, b) = if model.is_some_and(MaterialModel::needs_tangent) {
        let t = s.tangent();
        let sign = if s.material_id < 0 { -1.0 } else { 1.0 };
        (t, sign * n.cross(t))
    } else {
        (DVec3::ZERO, DVec3::ZERO)
    };
    let p = surface_brdf_params(s);
    let mut radiance = rgb(ambient) * s.diffuse;
    for light in lights {
        let light = PointLight {
            position: DVec3::new(
                light.position[0].into(),
                light.position[1].into(),
                light.position[2].into(),
            ),
            range: light.range.into(),
            color: rgb(light.color),
            intensity: light.intensity.into(),
        };
        radiance += light_contribution(&p, &light, s.position, n, t, b, v);
    }
    radiance
}
