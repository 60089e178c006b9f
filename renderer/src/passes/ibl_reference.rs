//! The reference path of environment light (DESIGN.md §3.8, issue 13
//! item 2): a compute pass (`shaders/ibl_reference.wgsl`) that adds
//! `samples` Monte Carlo samples per pixel of the environment's reflected
//! radiance, MIS between environment sampling and BRDF sampling, to
//! per-pixel sums kept across frames; the environment ubershader
//! (`shaders/ubershader_environment.wgsl`) adds their mean to the point
//! lights. [`EnvironmentBuffers`] holds the scene's map on the GPU (texels,
//! sampling tables, constants) and the sums; only a scene with an
//! environment creates either.

use crate::passes::brdf_tables::BrdfTables;
use bytemuck::{Pod, Zeroable};

use crate::environment::{Environment, EnvironmentDistribution, EnvironmentMap};
use crate::error::Result;
use crate::gbuffer::GbufferLayout;
use crate::passes::frame_resources::FrameResources;
use crate::passes::gbuffer_read::GbufferRead;
use crate::passes::ibl_filtered::FilteredEnvironment;
use crate::passes::ibl_prefilter::{IblPrefilterPass, PrefilteredEnvironment};
use crate::passes::{CONTROL_FLOW_CONSTANTS_USAGE, checked, create_shader, storage_entry};
use crate::pipelines::PipelineFactory;
use crate::shaders::{Program, slots};
use crate::targets::RenderTargets;

/// Invocations per workgroup side (8 × 8 pixels per workgroup).
pub const IBL_WORKGROUP_SIZE: u32 = 8;
/// Roberts' R4 sequence: α_i = φ₄^−(i+1) (φ₄ = 1.16730397826, the
/// positive root of x⁵ = x + 1) as 32-bit fixed-point fractions.
pub const IBL_R4_ALPHA: [u32; 4] = [3_679_390_609, 3_152_041_523, 2_700_274_806, 2_313_257_605];
/// Bytes of accumulated sums per pixel: Σ estimate and Σ estimate², each
/// an RGBA f32 vector.
pub const ACCUMULATION_BYTES_PER_PIXEL: u64 = 32;

/// The least probability either lobe of the BRDF-sampling mixture gets
/// when both exist (`shaders/brdf_sampling.wgsl`): a faint diffuse or
/// specular term is still sampled now and then.
pub const BRDF_SAMPLING_MIN_LOBE_PROBABILITY: f32 = 0.1;

/// `(WGSL name, value)` of the f32 constants.
pub fn wgsl_f32_constants() -> [(&'static str, f32); 1] {
    [(
        "BRDF_SAMPLING_MIN_LOBE_PROBABILITY",
        BRDF_SAMPLING_MIN_LOBE_PROBABILITY,
    )]
}

/// `(WGSL name, value)` of the u32 constants above.
pub fn wgsl_u32_constants() -> [(&'static str, u32); 5] {
    [
        ("IBL_WORKGROUP_SIZE", IBL_WORKGROUP_SIZE),
        ("IBL_R4_ALPHA_0", IBL_R4_ALPHA[0]),
        ("IBL_R4_ALPHA_1", IBL_R4_ALPHA[1]),
        ("IBL_R4_ALPHA_2", IBL_R4_ALPHA[2]),
        ("IBL_R4_ALPHA_3", IBL_R4_ALPHA[3]),
    ]
}

/// `EnvironmentUniform` of environment.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct EnvironmentUniform {
    pub eye_to_world: [[f32; 4]; 3],
    pub width: u32,
    pub height: u32,
    pub sample_start: u32,
    pub samples: u32,
    pub intensity: f32,
    pub rotation_cos: f32,
    pub rotation_sin: f32,
    pub pdf_floor: f32,
    pub pdf_total: f32,
    pub _pad: [u32; 3],
}

/// How the passes turn the normalized radiance they compute back into
/// radiance (`environment_denormalize` in ubershader.wgsl): × `scale`,
/// after saturating at `limit` = f32's largest / `scale`, so the product
/// never overflows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadianceScale {
    pub scale: f32,
    pub limit: f32,
}

impl RadianceScale {
    pub const ONE: RadianceScale = RadianceScale {
        scale: 1.0,
        limit: f32::MAX,
    };

    pub fn new(scale: f32) -> Self {
        RadianceScale {
            scale,
            limit: (f64::from(f32::MAX) / f64::from(scale)) as f32,
        }
    }
}

/// The scene's environment on the GPU, and the reference path's sums.
pub struct EnvironmentBuffers {
    pub settings: Environment,
    /// The map divided by `radiance_scale` (what every buffer holds), kept
    /// to build the prefiltered path's resources when a layout first asks
    /// for them.
    map: EnvironmentMap,
    /// What the passes multiply their result by
    /// ([`EnvironmentMap::radiance_scale`]).
    radiance_scale: RadianceScale,
    /// The prefiltered path's resources, once a layout needed them.
    prefiltered: Option<PrefilteredEnvironment>,
    /// The filtered path's, built with them.
    filtered: Option<FilteredEnvironment>,
    map_size: (u32, u32),
    floor: f32,
    total: f32,
    texels: wgpu::Buffer,
    cdf: wgpu::Buffer,
    uniform: wgpu::Buffer,
    accumulation: wgpu::Buffer,
    accumulation_pixels: (u32, u32),
    /// Changes when a buffer is replaced (the sums after a resize).
    generation: u64,
}

fn storage_buffer(device: &wgpu::Device, label: &str, bytes: &[u8]) -> wgpu::Buffer {
    use wgpu::util::DeviceExt as _;
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytes,
        usage: wgpu::BufferUsages::STORAGE,
    })
}

fn accumulation_buffer(device: &wgpu::Device, (width, height): (u32, u32)) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("environment sums"),
        size: (u64::from(width) * u64::from(height) * ACCUMULATION_BYTES_PER_PIXEL).max(32),
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    })
}

impl EnvironmentBuffers {
    pub fn new(
        device: &wgpu::Device,
        settings: &Environment,
        map: &EnvironmentMap,
        size: (u32, u32),
    ) -> Self {
        let scale = map.radiance_scale();
        let map = &map.normalized(scale);
        let distribution = EnvironmentDistribution::new(map);
        let texels: Vec<[f32; 4]> = map.texels.iter().map(|t| [t[0], t[1], t[2], 0.0]).collect();
        let cdf: Vec<f32> = distribution
            .row_cdf
            .iter()
            .chain(&distribution.column_cdf)
            .map(|c| *c as f32)
            .collect();
        EnvironmentBuffers {
            settings: settings.clone(),
            map: map.clone(),
            radiance_scale: RadianceScale::new(scale),
            prefiltered: None,
            filtered: None,
            map_size: (map.width, map.height),
            floor: distribution.floor as f32,
            total: distribution.total as f32,
            texels: storage_buffer(device, "environment texels", bytemuck::cast_slice(&texels)),
            cdf: storage_buffer(device, "environment tables", bytemuck::cast_slice(&cdf)),
            uniform: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("environment constants"),
                size: std::mem::size_of::<EnvironmentUniform>() as u64,
                usage: CONTROL_FLOW_CONSTANTS_USAGE,
                mapped_at_creation: false,
            }),
            accumulation: accumulation_buffer(device, size),
            accumulation_pixels: size,
            generation: 0,
        }
    }

    /// Sizes the sums for a `size` viewport (replacing them on a change).
    pub fn ensure_size(&mut self, device: &wgpu::Device, size: (u32, u32)) {
        if self.accumulation_pixels != size {
            self.accumulation = accumulation_buffer(device, size);
            self.accumulation_pixels = size;
            self.generation += 1;
        }
    }

    /// What the passes multiply their normalized result by.
    pub fn radiance_scale(&self) -> RadianceScale {
        self.radiance_scale
    }

    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The prefiltered path's resources, if built.
    pub fn prefiltered(&self) -> Option<&PrefilteredEnvironment> {
        self.prefiltered.as_ref()
    }

    /// The filtered path's resources, if built.
    pub fn filtered(&self) -> Option<&FilteredEnvironment> {
        self.filtered.as_ref()
    }

    /// Builds the prefiltered path's resources unless they exist (the
    /// prefilter pipeline counts in `pipelines`), and the filtered path's
    /// only for a layout that shades with it (a prefiltered scene separates
    /// no sun); a new build bumps the generation, so the passes bind them.
    pub fn ensure_prefiltered(
        &mut self,
        pipelines: &PipelineFactory<'_>,
        queue: &wgpu::Queue,
        profiler: &crate::pass_timing::PassProfiler,
        layout: &GbufferLayout,
    ) -> Result<()> {
        let device = pipelines.device();
        if self.prefiltered.is_none() {
            let pass = IblPrefilterPass::new(pipelines, layout)?;
            let built =
                crate::gpu_faults::error_scoped(device, "prefiltering the environment", || {
                    pass.build(device, queue, profiler, &self.map)
                })??;
            self.prefiltered = Some(built);
            self.generation += 1;
        }
        if layout.environment.filtered() && self.filtered.is_none() {
            self.filtered = Some(FilteredEnvironment::new(device, queue, &self.map));
            self.generation += 1;
        }
        Ok(())
    }

    /// Bytes of the map's texels and tables (what a new environment uploads).
    pub fn uploaded_bytes(&self) -> u64 {
        self.texels.size() + self.cdf.size()
    }

    /// The map's constants, texels and sampling tables (bound by the
    /// prefiltered ubershader for the background and the rotation).
    pub fn map_buffers(&self) -> (&wgpu::Buffer, &wgpu::Buffer, &wgpu::Buffer) {
        (&self.uniform, &self.texels, &self.cdf)
    }

    /// The per-pixel sums (Σ, Σ² per pixel).
    pub fn accumulation(&self) -> &wgpu::Buffer {
        &self.accumulation
    }

    /// Writes this frame's constants: `samples` more per pixel starting at
    /// sample `sample_start`, with the eye → world rotation `eye_to_world`
    /// (columns).
    pub fn write(
        &self,
        queue: &wgpu::Queue,
        eye_to_world: [[f32; 3]; 3],
        sample_start: u32,
        samples: u32,
    ) {
        let (sin, cos) = self.settings.rotation_deg.to_radians().sin_cos();
        let column = |c: [f32; 3]| [c[0], c[1], c[2], 0.0];
        let uniform = EnvironmentUniform {
            eye_to_world: eye_to_world.map(column),
            width: self.map_size.0,
            height: self.map_size.1,
            sample_start,
            samples,
            intensity: self.settings.intensity,
            rotation_cos: cos,
            rotation_sin: sin,
            pdf_floor: self.floor,
            pdf_total: self.total,
            _pad: [0; 3],
        };
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&uniform));
        if let Some(filtered) = &self.filtered {
            filtered.write_samples(queue, self.settings.filtered_samples);
        }
    }
}

pub struct IblReferencePass {
    gbuffer: GbufferRead,
    pipeline: wgpu::ComputePipeline,
    bind_group_layout: wgpu::BindGroupLayout,
    bind_group: Option<wgpu::BindGroup>,
}

impl IblReferencePass {
    pub fn new(pipelines: &PipelineFactory<'_>, layout: &GbufferLayout) -> Result<Self> {
        let device = pipelines.device();
        let shader = create_shader(device, Program::IblReference, layout)?;
        let compute = wgpu::ShaderStages::COMPUTE;
        let gbuffer = GbufferRead::new(layout);
        let mut entries = gbuffer.layout_entries();
        for entry in &mut entries {
            entry.visibility = compute;
        }
        entries.push(storage_entry(
            slots::IBL_BINDING_ACCUMULATION,
            compute,
            false,
        ));
        entries.push(storage_entry(slots::IBL_BINDING_ENVIRONMENT, compute, true));
        entries.push(storage_entry(slots::IBL_BINDING_TEXELS, compute, true));
        entries.push(storage_entry(slots::IBL_BINDING_CDF, compute, true));
        entries.push(BrdfTables::layout_entry(compute));
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("environment reference"),
            entries: &entries,
        });
        let pipeline = checked(device, "environment reference", || {
            let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("environment reference"),
                bind_group_layouts: &[Some(&bind_group_layout)],
                immediate_size: 0,
            });
            pipelines.compute(&wgpu::ComputePipelineDescriptor {
                label: Some("environment reference"),
                layout: Some(&pipeline_layout),
                module: &shader,
                entry_point: Some("ibl_main"),
                compilation_options: Default::default(),
                cache: None,
            })
        })?;
        Ok(IblReferencePass {
            gbuffer,
            pipeline,
            bind_group_layout,
            bind_group: None,
        })
    }

    /// Rebuilds the bind group (new targets, frame buffers or sums).
    pub fn bind(
        &mut self,
        device: &wgpu::Device,
        targets: &RenderTargets,
        frame: &FrameResources,
        environment: &EnvironmentBuffers,
    ) {
        let mut entries = self.gbuffer.bind_entries(targets, frame);
        for (binding, buffer) in [
            (slots::IBL_BINDING_ACCUMULATION, &environment.accumulation),
            (slots::IBL_BINDING_ENVIRONMENT, &environment.uniform),
            (slots::IBL_BINDING_TEXELS, &environment.texels),
            (slots::IBL_BINDING_CDF, &environment.cdf),
        ] {
            entries.push(wgpu::BindGroupEntry {
                binding,
                resource: buffer.as_entire_binding(),
            });
        }
        entries.push(frame.brdf_tables().bind_entry());
        self.bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("environment reference"),
            layout: &self.bind_group_layout,
            entries: &entries,
        }));
    }

    /// Adds this frame's samples to the sums (after the geometry pass,
    /// before the ubershader).
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, targets: &RenderTargets) {
        let Some(bind_group) = &self.bind_group else {
            return;
        };
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("environment reference"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(slots::FULLSCREEN_GROUP, bind_group, &[]);
        pass.dispatch_workgroups(
            targets.width.div_ceil(IBL_WORKGROUP_SIZE),
            targets.height.div_ceil(IBL_WORKGROUP_SIZE),
            1,
        );
    }
}
