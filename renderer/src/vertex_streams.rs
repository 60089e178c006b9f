//! The vertex streams: the buffer slot of each stream
//! ([`GpuGeometry`](crate::gpu_scene::GpuGeometry) binds its buffers there)
//! and the layouts every surface program reads them with (the geometry,
//! forward and wireframe pipelines). One buffer per attribute.

use crate::gbuffer::GbufferLayout;
use crate::shaders::slots;

/// Vertex buffer slots, in the order of [`vertex_layouts`].
pub(crate) const STREAM_POSITION: u32 = 0;
pub(crate) const STREAM_NORMAL: u32 = 1;
pub(crate) const STREAM_UV: u32 = 2;
/// Per vertex: the object of a merged mesh (`crate::draw_batches`).
pub(crate) const STREAM_OBJECT: u32 = 3;
/// Per instance: the object of an instanced mesh's instance.
pub(crate) const STREAM_INSTANCE: u32 = 4;
pub(crate) const STREAM_TANGENT: u32 = 5;

/// The vertex stream layouts, one buffer per attribute, in stream-slot
/// order: position and the object streams always; normal, UV and (where
/// `layout` has tangents) tangent only `with_attributes` (the wireframe
/// reads positions alone).
pub(crate) fn vertex_layouts(
    layout: &GbufferLayout,
    with_attributes: bool,
) -> Vec<Option<wgpu::VertexBufferLayout<'static>>> {
    const fn attribute(
        format: wgpu::VertexFormat,
        shader_location: u32,
    ) -> [wgpu::VertexAttribute; 1] {
        [wgpu::VertexAttribute {
            format,
            offset: 0,
            shader_location,
        }]
    }
    const POSITION: [wgpu::VertexAttribute; 1] = attribute(
        wgpu::VertexFormat::Float32x3,
        slots::VERTEX_LOCATION_POSITION,
    );
    const NORMAL: [wgpu::VertexAttribute; 1] =
        attribute(wgpu::VertexFormat::Float32x3, slots::VERTEX_LOCATION_NORMAL);
    const UV: [wgpu::VertexAttribute; 1] =
        attribute(wgpu::VertexFormat::Float32x2, slots::VERTEX_LOCATION_UV);
    const OBJECT: [wgpu::VertexAttribute; 1] =
        attribute(wgpu::VertexFormat::Uint32, slots::VERTEX_LOCATION_OBJECT);
    const INSTANCE: [wgpu::VertexAttribute; 1] =
        attribute(wgpu::VertexFormat::Uint32, slots::VERTEX_LOCATION_INSTANCE);
    const TANGENT: [wgpu::VertexAttribute; 1] = attribute(
        wgpu::VertexFormat::Float32x4,
        slots::VERTEX_LOCATION_TANGENT,
    );
    let stream = |stride: usize, step_mode, attributes: &'static [wgpu::VertexAttribute]| {
        Some(wgpu::VertexBufferLayout {
            array_stride: stride as u64,
            step_mode,
            attributes,
        })
    };
    let vertex = wgpu::VertexStepMode::Vertex;
    let attributes = |stream| if with_attributes { stream } else { None };
    let mut streams = vec![
        stream(size_of::<[f32; 3]>(), vertex, &POSITION),
        attributes(stream(size_of::<[f32; 3]>(), vertex, &NORMAL)),
        attributes(stream(size_of::<[f32; 2]>(), vertex, &UV)),
        stream(size_of::<u32>(), vertex, &OBJECT),
        stream(size_of::<u32>(), wgpu::VertexStepMode::Instance, &INSTANCE),
    ];
    if with_attributes && layout.has_tangents() {
        streams.push(stream(size_of::<[f32; 4]>(), vertex, &TANGENT));
    }
    streams
}
