//! Every `#[repr(C)]` struct the renderer writes into a GPU buffer has the
//! byte layout naga gives its WGSL twin (`SHARED_STRUCTS`): each named
//! Rust field is a WGSL member of the same name at the same offset (an
//! array of rows may be spelled `name_x`, `name_y`, … in WGSL), every WGSL
//! member lies inside a Rust field, and the sizes agree (for a WGSL struct
//! that ends in a runtime array, the Rust struct is its header, up to the
//! array). Padding (names starting with `_` or `pad`) is only counted.

use std::mem::{offset_of, size_of};

use crate::brdf_gpu::EvalUniforms;
use crate::brdf_params::GpuBrdfParams;
use crate::gbuffer::{GbufferLayout, ModelSet};
use crate::passes::environment_buffers::EnvironmentUniform;
use crate::passes::ibl_filtered::{FilteredHeader, FilteredSunPoint};
use crate::passes::ibl_prefilter::PrefilterLevelUniform;
use crate::scene::{NormalEncoding, Precision};
use crate::shaders::Program;
use crate::uniforms::{
    FrameUniform, GpuLight, MaterialUniform, ObjectTransform, ReconstructUniform, ShadingUniform,
    ViewUniform,
};

/// A Rust field: name, offset, size; `named: false` for a field that holds
/// a whole WGSL struct as words (`GpuBrdfParams`).
struct RustField {
    name: &'static str,
    offset: usize,
    size: usize,
    named: bool,
}

/// A shared struct: its Rust fields and size, its WGSL name and a program
/// that declares it.
struct SharedStruct {
    rust: &'static str,
    wgsl: &'static str,
    program: Program,
    fields: Vec<RustField>,
    size: usize,
}

/// The fields of `$ty`, by name (their sizes from a zeroed value).
macro_rules! shared {
    ($ty:ty, $wgsl:literal, $program:expr, [$($field:ident),* $(,)?] $(, opaque $blob:ident)?) => {{
        let value: $ty = bytemuck::Zeroable::zeroed();
        #[allow(unused_mut)]
        let mut fields = vec![$(RustField {
            name: stringify!($field),
            offset: offset_of!($ty, $field),
            size: std::mem::size_of_val(&value.$field),
            named: true,
        }),*];
        $(fields.push(RustField {
            name: stringify!($blob),
            offset: offset_of!($ty, $blob),
            size: std::mem::size_of_val(&value.$blob),
            named: false,
        });)?
        SharedStruct {
            rust: stringify!($ty),
            wgsl: $wgsl,
            program: $program,
            fields,
            size: size_of::<$ty>(),
        }
    }};
}

/// Every `#[repr(C)]` struct of the renderer shared with WGSL.
fn shared_structs() -> Vec<SharedStruct> {
    vec![
        shared!(
            FrameUniform,
            "FrameUniform",
            Program::Geometry,
            [projection, view, view_normal, view_winding]
        ),
        shared!(
            ObjectTransform,
            "ObjectTransform",
            Program::Geometry,
            [model]
        ),
        shared!(
            MaterialUniform,
            "MaterialUniform",
            Program::Geometry,
            [
                diffuse,
                specular,
                scalars,
                model_id,
                variant,
                texture_flags,
                _pad
            ]
        ),
        shared!(
            ShadingUniform,
            "ShadingUniform",
            Program::Ubershader,
            [
                ambient,
                background,
                light_count,
                tiled,
                tiles_x,
                tile_capacity,
                _pad,
                environment_background,
                environment_scale,
                environment_scale_limit
            ]
        ),
        shared!(
            ViewUniform,
            "ViewUniform",
            Program::View,
            [exposure, position_scale, tonemap, ibl_error_valid]
        ),
        shared!(
            GpuLight,
            "PointLight",
            Program::Ubershader,
            [position, range, color, intensity]
        ),
        shared!(
            ReconstructUniform,
            "ReconstructUniform",
            Program::Ubershader,
            [unproject, viewport]
        ),
        shared!(
            PrefilterLevelUniform,
            "PrefilterLevel",
            Program::IblPrefilter,
            [
                alpha,
                mirror_lod,
                source_texel_solid_angle,
                source_max_lod,
                width,
                height,
                _pad
            ]
        ),
        shared!(
            FilteredHeader,
            "FilteredConstants",
            Program::UbershaderFiltered,
            [
                samples,
                sun_coarse_points,
                sun_points,
                texel_solid_angle,
                max_lod,
                sun_refine_alpha,
                sun_luminance,
                _padding
            ]
        ),
        shared!(
            FilteredSunPoint,
            "FilteredSunPoint",
            Program::UbershaderFiltered,
            [direction, power]
        ),
        shared!(
            EnvironmentUniform,
            "EnvironmentUniform",
            Program::IblReference,
            [
                eye_to_world,
                width,
                height,
                row_start,
                samples,
                intensity,
                rotation_cos,
                rotation_sin,
                pdf_floor,
                pdf_total,
                error_target,
                display_scale,
                tonemap,
                sun_texels,
                sun_total,
                cdf_guide_offset,
                pad
            ]
        ),
        shared!(GpuBrdfParams, "BrdfParams", Program::Ubershader, [], opaque words),
        shared!(
            EvalUniforms,
            "EvalUniforms",
            Program::BrdfEval,
            [params, count, padding]
        ),
    ]
}

fn is_padding(name: &str) -> bool {
    name.starts_with('_')
        || name.starts_with("pad")
        || name.ends_with("_pad")
        || name.contains("_pad")
}

/// A WGSL member: name, offset, whether it is a runtime array.
pub(crate) type WgslMember = (String, u32, bool);

/// naga's layout of the WGSL struct `name` in `source`: its members and
/// its span.
pub(crate) fn wgsl_layout(source: &str, name: &str) -> Option<(Vec<WgslMember>, u32)> {
    let module = naga::front::wgsl::parse_str(source).ok()?;
    module
        .types
        .iter()
        .find_map(|(_, ty)| match (&ty.name, &ty.inner) {
            (Some(n), naga::TypeInner::Struct { members, span }) if n == name => Some((
                members
                    .iter()
                    .map(|m| {
                        let runtime = matches!(
                            module.types[m.ty].inner,
                            naga::TypeInner::Array {
                                size: naga::ArraySize::Dynamic,
                                ..
                            }
                        );
                        (m.name.clone().unwrap_or_default(), m.offset, runtime)
                    })
                    .collect(),
                *span,
            )),
            _ => None,
        })
}

/// What differs between `shared`'s Rust and WGSL layouts (empty: none).
fn layout_differences(shared: &SharedStruct, source: &str) -> Vec<String> {
    let Some((members, span)) = wgsl_layout(source, shared.wgsl) else {
        return vec![format!(
            "{:?} declares no struct {}",
            shared.program, shared.wgsl
        )];
    };
    let mut out = Vec::new();
    let wgsl_size = members
        .iter()
        .find(|(_, _, runtime)| *runtime)
        .map_or(span, |(_, offset, _)| *offset);
    if wgsl_size as usize != shared.size {
        out.push(format!(
            "size: Rust {} bytes, WGSL {wgsl_size}",
            shared.size
        ));
    }
    for field in shared
        .fields
        .iter()
        .filter(|f| f.named && !is_padding(f.name))
    {
        let found = members
            .iter()
            .find(|(name, _, _)| name == field.name || *name == format!("{}_x", field.name));
        match found {
            Some((name, offset, _)) if *offset as usize != field.offset => out.push(format!(
                "{}: Rust offset {}, WGSL {name} at {offset}",
                field.name, field.offset
            )),
            Some(_) => {}
            None => out.push(format!("{}: no WGSL member of that name", field.name)),
        }
    }
    for (name, offset, runtime) in &members {
        let inside = shared
            .fields
            .iter()
            .any(|f| (f.offset..f.offset + f.size).contains(&(*offset as usize)));
        if !inside && !*runtime && !is_padding(name) {
            out.push(format!("WGSL {name} at {offset} lies in no Rust field"));
        }
    }
    out
}

#[test]
fn every_shared_struct_has_its_wgsl_twins_layout() {
    let layout = GbufferLayout::new(Precision::F32, NormalEncoding::Octahedral, ModelSet::ALL);
    let mut failures = Vec::new();
    for shared in shared_structs() {
        let source = shared.program.source(&layout);
        for difference in layout_differences(&shared, &source) {
            failures.push(format!(
                "{} / WGSL {}: {difference}",
                shared.rust, shared.wgsl
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The check sees a moved member: `FrameUniform` with `view` before
/// `projection` in WGSL.
#[test]
fn a_moved_member_is_a_difference() {
    let layout = GbufferLayout::new(Precision::F32, NormalEncoding::Octahedral, ModelSet::ALL);
    let shared = shared!(
        FrameUniform,
        "FrameUniform",
        Program::Geometry,
        [projection, view, view_normal, view_winding]
    );
    let source = Program::Geometry.source(&layout);
    let moved = source
        .replacen("    projection: mat4x4<f32>,", "    MOVED: mat4x4<f32>,", 1)
        .replacen("    view: mat4x4<f32>,", "    projection: mat4x4<f32>,", 1)
        .replacen("    MOVED: mat4x4<f32>,", "    view: mat4x4<f32>,", 1);
    assert!(
        moved != source,
        "FrameUniform's WGSL no longer reads as expected"
    );
    let differences = layout_differences(&shared, &moved);
    assert!(
        differences
            .iter()
            .any(|d| d.contains("projection: Rust offset 0, WGSL projection at 64")),
        "{differences:?}"
    );
}
