//! The geometry pass: rasterizes every object into g-buffer textures 1–4
//! and depth (DESIGN.md §3.2), resolving each material's textures on the
//! way (`shaders/geometry.wgsl`). Reads: vertex streams, the material
//! table, the frame and object uniforms. Writes: diffuse, position,
//! material 1, material 2, depth.

use crate::error::Result;
use crate::gbuffer::{DEPTH_CLEAR, GbufferLayout, GbufferSlot};
use crate::gpu_scene::{GpuGeometry, GpuMaterials};
use crate::passes::PassBuild;
use crate::passes::frame_resources::{FrameResources, TransformBindings};
use crate::passes::surface_pipelines::SurfacePipelines;
use crate::passes::{begin_render_pass, cleared_colour, create_shader, depth_attachment};
use crate::shaders::{Program, slots};
use crate::targets::RenderTargets;

/// The colour targets of the g-buffer slots the geometry pass writes (at
/// their `geometry_location`s; a slot the layout does not allocate gets no
/// target, and the shader's output there is discarded). The floor's write
/// pass (`passes/floor.rs`) writes the same ones.
pub(crate) fn gbuffer_colour_targets(
    layout: &GbufferLayout,
) -> Vec<Option<wgpu::ColorTargetState>> {
    GbufferSlot::ALL
        .into_iter()
        .filter(|s| s.geometry_location().is_some())
        .map(|s| {
            layout.allocates(s).then_some(wgpu::ColorTargetState {
                format: layout.format(s),
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })
        })
        .collect()
}

/// The attachments of [`gbuffer_colour_targets`] in `targets`, cleared to
/// zero (material id 0: the background).
pub(crate) fn gbuffer_colour_attachments(
    targets: &RenderTargets,
) -> Vec<Option<wgpu::RenderPassColorAttachment<'_>>> {
    GbufferSlot::ALL
        .into_iter()
        .filter(|s| s.geometry_location().is_some())
        .map(|s| {
            if targets.layout.allocates(s) {
                cleared_colour(targets.view(s), wgpu::Color::TRANSPARENT)
            } else {
                None
            }
        })
        .collect()
}

/// The frame, object and material layouts at their `GEOMETRY_GROUP_*`
/// indices: the first bind groups of every [`SurfacePipelines`].
pub(crate) fn surface_groups(frame: &FrameResources) -> [Option<&wgpu::BindGroupLayout>; 3] {
    let mut groups = [None; 3];
    groups[slots::GEOMETRY_GROUP_FRAME as usize] = Some(&frame.transforms.frame_layout);
    groups[slots::GEOMETRY_GROUP_OBJECT as usize] = Some(&frame.transforms.object_layout);
    groups[slots::GEOMETRY_GROUP_MATERIAL as usize] = Some(&frame.material_layout);
    groups
}

/// Binds the frame uniforms and the object table and encodes every surface
/// draw of `geometry`'s plan (one per material batch and per instanced
/// mesh), each with the pipeline of its material's texture set: the mesh
/// draw of the geometry pass and the forward pass (the same streams, bind
/// groups and order, so both cover the same fragments). Draws whose
/// material is missing are skipped; so are those whose texture set has no
/// pipeline (none, after [`SurfacePipelines::prepare`] on `materials`).
/// Returns the draw calls encoded.
pub(crate) fn draw_surfaces(
    pass: &mut wgpu::RenderPass<'_>,
    pipelines: &SurfacePipelines,
    (transforms, geometry, materials): (&TransformBindings, &GpuGeometry, &GpuMaterials),
) -> u32 {
    transforms.bind_to(pass);
    geometry.bind_streams(pass, true);
    let mut bound_texture_set = None;
    let mut bound_material = None;
    let mut draws = 0;
    for surface in &geometry.plan.surfaces {
        let (Some(material), Some(uniform)) = (
            materials.bind_groups.get(surface.material),
            materials.uniforms.get(surface.material),
        ) else {
            continue;
        };
        let texture_set = uniform.texture_flags;
        if bound_texture_set != Some(texture_set) {
            let Some(pipeline) = pipelines.get(texture_set) else {
                continue;
            };
            pass.set_pipeline(pipeline);
            bound_texture_set = Some(texture_set);
        }
        if bound_material != Some(surface.material) {
            pass.set_bind_group(slots::GEOMETRY_GROUP_MATERIAL, material, &[]);
            bound_material = Some(surface.material);
        }
        geometry.draw(pass, &surface.draw);
        draws += 1;
    }
    draws
}

/// The geometry pass.
pub struct GeometryPass {
    /// One pipeline per texture set; the renderer prepares the scene\'s
    /// sets ([`SurfacePipelines::prepare`]).
    pub(crate) surfaces: SurfacePipelines,
}

impl GeometryPass {
    /// Builds the pipeline on `frame`'s transform and material layouts.
    pub fn new(build: PassBuild<'_>, frame: &FrameResources) -> Result<Self> {
        let shader = create_shader(build.device(), Program::Geometry, build.layout)?;
        let targets = gbuffer_colour_targets(build.layout);
        let surfaces = SurfacePipelines::new(
            (build, "geometry"),
            shader,
            &surface_groups(frame),
            ("fs_main", targets),
        )?;
        Ok(GeometryPass { surfaces })
    }

    /// Clears the g-buffer (material id 0 = background) and draws every
    /// object; returns the draw calls.
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &RenderTargets,
        frame: &FrameResources,
        geometry: &GpuGeometry,
        materials: &GpuMaterials,
    ) -> u32 {
        // Clearing to zero writes material id 0: the background.
        const _: () = assert!(crate::scene::BACKGROUND_ID == 0);
        let mut pass = begin_render_pass(
            encoder,
            "geometry",
            &gbuffer_colour_attachments(targets),
            depth_attachment(&targets.depth.1, wgpu::LoadOp::Clear(DEPTH_CLEAR)),
        );
        draw_surfaces(
            &mut pass,
            &self.surfaces,
            (&frame.transforms, geometry, materials),
        )
    }

    /// Clears the silhouette texture (unused in the classic layout) to black.
    pub fn clear_silhouette(&self, encoder: &mut wgpu::CommandEncoder, targets: &RenderTargets) {
        let _pass = begin_render_pass(
            encoder,
            "silhouette clear",
            &[cleared_colour(
                targets.view(GbufferSlot::Silhouette),
                wgpu::Color::BLACK,
            )],
            None,
        );
    }
}
