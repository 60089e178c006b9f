//! The CPU reference of the deferred path: decodes g-buffer texels exactly
//! as `shaders/gbuffer.wgsl` does and shades them as `shaders/ubershader.wgsl`
//! does, in f64. A test reads the g-buffer back, shades it here and compares
//! with the ubershader's final buffer.

use glam::{DVec2, DVec3};

use super::lighting::{PointLight, light_contribution};
use crate::brdf_params::BrdfParams;
use crate::scene::{BACKGROUND_ID, MaterialModel, WardVariant};
use crate::uniforms::GpuLight;

/// One g-buffer pixel, decoded (mirror of WGSL `GbufferSurface`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    pub material_id: i32,
    pub diffuse: DVec3,
    pub position: DVec3,
    pub normal: DVec3,
    pub specular: DVec3,
    pub data: [f64; 4],
}

fn sign_not_zero(v: f64) -> f64 {
    if v >= 0.0 { 1.0 } else { -1.0 }
}

/// Mirror of `octahedral_decode`.
pub fn octahedral_decode(e: DVec2) -> DVec3 {
    let mut v = DVec3::new(e.x, e.y, 1.0 - e.x.abs() - e.y.abs());
    if v.z < 0.0 {
        let x = (1.0 - v.y.abs()) * sign_not_zero(v.x);
        let y = (1.0 - v.x.abs()) * sign_not_zero(v.y);
        v = DVec3::new(x, y, v.z);
    }
    v.normalize()
}

/// Mirror of `octahedral_encode` (for tests of the round trip).
pub fn octahedral_encode(n: DVec3) -> DVec2 {
    let p = DVec2::new(n.x, n.y)
        / (n.x.abs() + n.y.abs() + n.z.abs()).max(crate::gbuffer::OCTAHEDRAL_MIN_L1_NORM);
    if n.z < 0.0 {
        DVec2::new(
            (1.0 - p.y.abs()) * sign_not_zero(p.x),
            (1.0 - p.x.abs()) * sign_not_zero(p.y),
        )
    } else {
        p
    }
}

/// Mirror of `gbuffer_unpack` (octahedral encoding).
pub fn unpack(
    diffuse: [f32; 4],
    position: [f32; 4],
    material1: [f32; 4],
    material2: [f32; 4],
) -> Surface {
    let d = |a: [f32; 4], i: usize| f64::from(a[i]);
    Surface {
        material_id: d(material1, 0).round() as i32,
        diffuse: DVec3::new(d(diffuse, 0), d(diffuse, 1), d(diffuse, 2)),
        position: DVec3::new(d(position, 0), d(position, 1), d(position, 2)),
        normal: octahedral_decode(DVec2::new(d(diffuse, 3), d(position, 3))),
        specular: DVec3::new(d(material1, 1), d(material1, 2), d(material1, 3)),
        data: material2.map(f64::from),
    }
}

/// Mirror of `material2_unpack` and `surface_brdf_params`.
pub fn surface_brdf_params(s: &Surface) -> BrdfParams {
    let model = MaterialModel::from_id(s.material_id).unwrap_or(MaterialModel::Lambertian);
    let mut p = BrdfParams {
        model,
        color: s.diffuse.to_array(),
        diffuse: s.diffuse.to_array(),
        specular: s.specular.to_array(),
        exponent: 0.0,
        m: 0.0,
        n: 0.0,
        alpha: 0.0,
        alpha_x: 0.0,
        alpha_y: 0.0,
        variant: WardVariant::Ward1992,
    };
    let variant = |x: f64| {
        if x < 0.0 {
            WardVariant::Bounded
        } else {
            WardVariant::Ward1992
        }
    };
    match model {
        MaterialModel::BlinnPhong => p.exponent = s.data[0],
        MaterialModel::CookTorrance => {
            p.m = s.data[0];
            p.n = s.data[1];
        }
        MaterialModel::Ward => {
            p.alpha = s.data[0].abs();
            p.variant = variant(s.data[0]);
        }
        MaterialModel::WardAniso => {
            p.alpha_x = s.data[2];
            p.alpha_y = s.data[3].abs();
            p.variant = variant(s.data[3]);
        }
        MaterialModel::Unshaded | MaterialModel::Lambertian => {}
    }
    p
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
    let (t, b) = if model == Some(MaterialModel::WardAniso) {
        let t = octahedral_decode(DVec2::new(s.data[0], s.data[1]));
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
