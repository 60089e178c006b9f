//! The GPU-side structs the renderer writes into uniform and storage
//! buffers, each `#[repr(C)]` to the byte layout of its WGSL twin (named in
//! its doc), plus the conversions from scene types.

use bytemuck::{Pod, Zeroable};
use glam::{Mat3, Mat4};

use crate::material_models::{MODEL_VARIANT_OFF, MODEL_VARIANT_ON, Place};
use crate::scene::{Light, Material};
use crate::shaders::{
    TEXTURE_FLAG_DIFFUSE, TEXTURE_FLAG_SCALAR0, TEXTURE_FLAG_SCALAR1, TEXTURE_FLAG_SPECULAR,
};

/// `FrameUniform` of transforms.wgsl: the camera of the mesh passes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct FrameUniform {
    pub projection: [[f32; 4]; 4],
    pub view: [[f32; 4]; 4],
    /// Inverse transpose of the view's upper 3×3, columns padded.
    pub view_normal: [[f32; 4]; 4],
    /// x: sign of det(view) (−1 for a mirroring view).
    pub view_winding: [f32; 4],
}

impl FrameUniform {
    /// From world → eye and eye → clip.
    pub fn new(view: Mat4, projection: Mat4) -> Self {
        let rotation = Mat3::from_mat4(view);
        let normal = rotation.inverse().transpose();
        let normal = if normal.is_finite() {
            normal
        } else {
            Mat3::IDENTITY
        };
        let winding = if rotation.determinant() < 0.0 {
            -1.0
        } else {
            1.0
        };
        FrameUniform {
            projection: projection.to_cols_array_2d(),
            view: view.to_cols_array_2d(),
            view_normal: Mat4::from_mat3(normal).to_cols_array_2d(),
            view_winding: [winding, 0.0, 0.0, 0.0],
        }
    }
}

/// `ObjectTransform` of transforms.wgsl: one entry of the object table.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct ObjectTransform {
    /// Object → world.
    pub model: [[f32; 4]; 4],
}

impl ObjectTransform {
    pub fn new(model: Mat4) -> Self {
        ObjectTransform {
            model: model.to_cols_array_2d(),
        }
    }
}

/// `MaterialUniform` of geometry.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct MaterialUniform {
    pub diffuse: [f32; 4],
    pub specular: [f32; 4],
    /// x, y: the model's scalar 0/1 uniforms; z, w: their texture scales.
    pub scalars: [f32; 4],
    pub model_id: i32,
    pub variant: u32,
    pub texture_flags: u32,
    pub _pad: u32,
}

impl MaterialUniform {
    /// What the geometry pass needs of a material: only its model's values,
    /// each at its place (material-model table, [`Place`]).
    pub fn new(material: &Material) -> Self {
        let model = material.model;
        let at = |place: Place| model.param_at(place);
        let colour = |place: Place| {
            at(place).map_or([0.0; 4], |p| {
                let [r, g, b] = material.get(p);
                [r, g, b, 1.0]
            })
        };
        let value = |place: Place| at(place).map_or(0.0, |p| material.scalar(p));
        let scale = |place: Place| at(place).map_or(1.0, |p| material.scale(p));
        let mut flags = 0;
        for (place, flag) in [
            (Place::Diffuse, TEXTURE_FLAG_DIFFUSE),
            (Place::Specular, TEXTURE_FLAG_SPECULAR),
            (Place::Scalar0, TEXTURE_FLAG_SCALAR0),
            (Place::Scalar1, TEXTURE_FLAG_SCALAR1),
        ] {
            if at(place).is_some_and(|p| material.texture(p).is_some()) {
                flags |= flag;
            }
        }
        MaterialUniform {
            diffuse: colour(Place::Diffuse),
            specular: colour(Place::Specular),
            scalars: [
                value(Place::Scalar0),
                value(Place::Scalar1),
                scale(Place::Scalar0),
                scale(Place::Scalar1),
            ],
            model_id: model.id(),
            variant: if crate::brdf_params::variant_bit(
                model,
                material.variant,
                material.multiscatter,
            ) {
                MODEL_VARIANT_ON
            } else {
                MODEL_VARIANT_OFF
            },
            texture_flags: flags,
            _pad: 0,
        }
    }
}

/// `ShadingUniform` of lighting.wgsl (ubershader, forward, light culling).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ShadingUniform {
    pub ambient: [f32; 4],
    pub background: [f32; 4],
    pub light_count: u32,
    /// 1 when the ubershader loops over its tile's light list.
    pub tiled: u32,
    /// Tiles per row of the viewport.
    pub tiles_x: u32,
    /// Light indices each tile's list has room for.
    pub tile_capacity: u32,
    pub _pad: u32,
    /// 1 when background pixels show the environment.
    pub environment_background: u32,
    /// The environment's radiance scale and f32's largest ÷ it
    /// (`passes::environment_buffers::RadianceScale`; 1 and f32::MAX without one).
    pub environment_scale: f32,
    pub environment_scale_limit: f32,
}

/// `ViewUniform` of view.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ViewUniform {
    pub exposure: f32,
    pub position_scale: f32,
    /// [`crate::tonemap::ToneMap::id`] of the final view.
    pub tonemap: u32,
    /// 1 where g-buffer 6 holds the ibl-error view's terms.
    pub ibl_error_valid: u32,
}

/// `PointLight` of lighting.wgsl: an eye-space light.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct GpuLight {
    pub position: [f32; 3],
    pub range: f32,
    pub color: [f32; 3],
    pub intensity: f32,
}

/// The lights in eye space, exactly as the ubershader receives them (the
/// CPU reference shades with these same values).
pub fn eye_space_lights(lights: &[Light], view: Mat4) -> Vec<GpuLight> {
    lights
        .iter()
        .map(|light| GpuLight {
            position: view.transform_point3(light.position).to_array(),
            range: light.range,
            color: light.color,
            intensity: light.intensity,
        })
        .collect()
}

/// Rounds `size` up to a multiple of `alignment` (a power of two or any > 0).
pub fn align_up(size: u64, alignment: u64) -> u64 {
    let alignment = alignment.max(1);
    size.div_ceil(alignment) * alignment
}

/// `ReconstructUniform` of gbuffer_read.wgsl: what rebuilding eye-space
/// position from reversed-Z depth needs (the compact layout).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct ReconstructUniform {
    /// Projection entries (P[0][0], P[1][1], P[2][2], P[3][2]), column-major.
    pub unproject: [f32; 4],
    /// xy: viewport size in pixels.
    pub viewport: [f32; 4],
}

impl ReconstructUniform {
    /// From an eye → clip perspective projection (w = −z) and the viewport.
    pub fn new(projection: Mat4, width: u32, height: u32) -> Self {
        ReconstructUniform {
            unproject: [
                projection.x_axis.x,
                projection.y_axis.y,
                projection.z_axis.z,
                projection.w_axis.z,
            ],
            viewport: [width as f32, height as f32, 0.0, 0.0],
        }
    }
}
