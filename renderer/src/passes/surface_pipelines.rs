//! The mesh passes' pipelines, one per material texture set: the geometry
//! and forward passes draw each material with the pipeline whose
//! `MATERIAL_TEXTURE_FLAGS` override (`shaders/surface.wgsl`) is that
//! material's `texture_flags`, so a slot without a texture costs no sample.
//!
//! Why per pipeline: on llvmpipe a branch on a value the compiler cannot
//! see runs both of its sides (docs/performance-floor.md), so a flag read
//! from the material table sampled all four slots for every fragment. An
//! override is fixed when the pipeline is built, so the compiler folds the
//! branch, and nothing is inlined per bind (lavapipe's variant leak,
//! docs/reliability-gpu.md, needs a uniform). A value edit or a model switch
//! keeps the texture set, so it builds nothing; a texture set is built on
//! its first use and kept, at most [`TEXTURE_FLAG_SETS`] per pass and layout.

use crate::error::Result;
use crate::gbuffer::{DEPTH_COMPARE, DEPTH_FORMAT, GbufferLayout};
use crate::gpu_scene::GpuMaterials;
use crate::passes::PassBuild;
use crate::passes::checked;
use crate::pipelines::PipelineFactory;
use crate::scene::Material;
use crate::shaders::TEXTURE_FLAG_SETS;
use crate::uniforms::MaterialUniform;
use crate::vertex_streams::vertex_layouts;

/// How many pipelines each mesh pass builds for `materials`: the
/// untextured set's (built with the pass) and one per other texture set
/// they use.
pub fn pipelines_per_pass(materials: &[Material]) -> u32 {
    let mut sets = [false; TEXTURE_FLAG_SETS];
    sets[0] = true;
    for material in materials {
        if let Some(set) = sets.get_mut(MaterialUniform::new(material).texture_flags as usize) {
            *set = true;
        }
    }
    sets.iter().filter(|&&built| built).count() as u32
}

/// The WGSL name of the texture-set override (`shaders/surface.wgsl`).
const TEXTURE_FLAGS_OVERRIDE: &str = "MATERIAL_TEXTURE_FLAGS";

/// What every pipeline of one mesh pass shares, and its pipelines by
/// texture set. They rasterize meshes as the geometry pass does: the
/// `surface.wgsl` vertex stage over [`vertex_layouts`], two-sided, depth
/// `DEPTH_COMPARE` and written; each pass has its own fragment entry point
/// and targets. The forward pass uses the same, so both passes cover
/// exactly the same fragments.
pub(crate) struct SurfacePipelines {
    label: &'static str,
    layout: GbufferLayout,
    shader: wgpu::ShaderModule,
    pipeline_layout: wgpu::PipelineLayout,
    fragment_entry: &'static str,
    targets: Vec<Option<wgpu::ColorTargetState>>,
    /// Indexed by texture flags.
    by_texture_set: [Option<wgpu::RenderPipeline>; TEXTURE_FLAG_SETS],
}

impl SurfacePipelines {
    /// The pipelines of `shader`'s `fragment_entry` over `groups`, writing
    /// `targets`. Builds the untextured set's pipeline now, so a shader the
    /// adapter rejects fails here, with its layout.
    pub(crate) fn new(
        (build, label): (PassBuild<'_>, &'static str),
        shader: wgpu::ShaderModule,
        groups: &[Option<&wgpu::BindGroupLayout>],
        (fragment_entry, targets): (&'static str, Vec<Option<wgpu::ColorTargetState>>),
    ) -> Result<Self> {
        let device = build.device();
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(label),
            bind_group_layouts: groups,
            immediate_size: 0,
        });
        let mut surface = SurfacePipelines {
            label,
            layout: *build.layout,
            shader,
            pipeline_layout,
            fragment_entry,
            targets,
            by_texture_set: Default::default(),
        };
        surface.ensure(build.pipelines, 0)?;
        Ok(surface)
    }

    /// Builds the pipeline of every texture set in `materials` not built yet.
    pub(crate) fn prepare(
        &mut self,
        pipelines: &PipelineFactory<'_>,
        materials: &GpuMaterials,
    ) -> Result<()> {
        for material in &materials.uniforms {
            self.ensure(pipelines, material.texture_flags)?;
        }
        Ok(())
    }

    /// The pipeline of texture set `flags`, if [`SurfacePipelines::prepare`]
    /// built it.
    pub(crate) fn get(&self, flags: u32) -> Option<&wgpu::RenderPipeline> {
        self.by_texture_set.get(flags as usize)?.as_ref()
    }

    fn ensure(&mut self, pipelines: &PipelineFactory<'_>, flags: u32) -> Result<()> {
        let Some(entry) = self.by_texture_set.get(flags as usize) else {
            return Err(crate::error::RendererError::InvalidParameter(format!(
                "texture flags {flags:#x} name a slot no material has"
            )));
        };
        if entry.is_none() {
            let pipeline = self.build(pipelines, flags)?;
            self.by_texture_set[flags as usize] = Some(pipeline);
        }
        Ok(())
    }

    fn build(&self, pipelines: &PipelineFactory<'_>, flags: u32) -> Result<wgpu::RenderPipeline> {
        let device = pipelines.device();
        let constants = [(TEXTURE_FLAGS_OVERRIDE, f64::from(flags))];
        let compilation_options = wgpu::PipelineCompilationOptions {
            constants: &constants,
            ..Default::default()
        };
        checked(device, &format!("{} pipeline", self.label), || {
            pipelines.render(&wgpu::RenderPipelineDescriptor {
                label: Some(self.label),
                layout: Some(&self.pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &self.shader,
                    entry_point: Some("vs_main"),
                    compilation_options: compilation_options.clone(),
                    buffers: &vertex_layouts(&self.layout, true),
                },
                // Two-sided: back faces are shaded with the flipped normal.
                primitive: wgpu::PrimitiveState {
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(DEPTH_COMPARE),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &self.shader,
                    entry_point: Some(self.fragment_entry),
                    compilation_options,
                    targets: &self.targets,
                }),
                multiview_mask: None,
                cache: None,
            })
        })
    }
}
