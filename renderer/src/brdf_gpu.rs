//! BRDF evaluation for batches of (l, v) pairs in the shading frame
//! (n = +z, t = +x, b = +y), on the GPU through `shaders/brdf_eval.wgsl`
//! (which calls `brdf_eval` of `shaders/brdf.wgsl`) and on the CPU through the
//! f64 reference ([`crate::reference::brdf`]). This is what
//! `ubershade brdf --backend gpu|cpu` runs (DESIGN.md §4), and how the tests
//! prove the WGSL BRDFs equal the reference.
//!
//! Directions are normalized in f64 before use on both paths; a zero or
//! non-finite direction becomes the zero vector (and so gives f = 0 when it
//! is l). The GPU path reads f32 and returns f32 results widened to f64.

use crate::passes::brdf_tables::BrdfTables;
use crate::pipelines::PipelineFactory;
use glam::DVec3;

use crate::brdf_params::{BrdfParams, GpuBrdfParams};
use crate::error::{RendererError, Result};
use crate::gbuffer::ModelSet;
use crate::gpu_faults::error_scoped;
use crate::passes::buffer_binding;
use crate::reference::brdf::brdf_eval;
use crate::shaders::Program;

/// Invocations per workgroup of the evaluator (the WGSL override
/// `BRDF_EVAL_WORKGROUP_SIZE` is set from it at pipeline creation).
pub const WORKGROUP_SIZE: u32 = 64;
/// Most pairs one dispatch evaluates (8 MiB of directions), before the
/// adapter's own limits; larger batches are split into chunks of this size.
pub const MAX_CHUNK_PAIRS: usize = 1 << 18;
/// `@binding` of the uniforms, the directions and the results in
/// `brdf_eval.wgsl` (a test checks the shader against these).
pub const BINDING_UNIFORMS: u32 = 0;
pub const BINDING_DIRECTIONS: u32 = 1;
pub const BINDING_RESULTS: u32 = 2;

/// Bytes of one pair's directions: two `vec4<f32>`.
const DIRECTION_BYTES: u64 = 32;
/// Bytes of one result: one `vec4<f32>`.
const RESULT_BYTES: u64 = 16;

/// The WGSL `EvalUniforms` of `brdf_eval.wgsl`: params at 0, count at 80,
/// tail padding to 96 (the struct's alignment is 16).
#[repr(C, align(16))]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct EvalUniforms {
    pub(crate) params: GpuBrdfParams,
    pub(crate) count: u32,
    pub(crate) padding: [u32; 3],
}

/// The full WGSL program of the evaluator: prelude, BRDFs, entry point.
pub fn program_source() -> String {
    crate::shaders::compose(ModelSet::ALL, &[Program::BrdfEval.entry_module()])
}

/// The unit direction of `d`, or zero when `d` has no direction.
pub fn normalize_direction(d: [f64; 3]) -> DVec3 {
    DVec3::from_array(d).normalize_or_zero()
}

/// f(l, v) for every pair, by the f64 CPU reference, in the shading frame.
pub fn evaluate_cpu(params: &BrdfParams, pairs: &[([f64; 3], [f64; 3])]) -> Vec<[f64; 3]> {
    pairs
        .iter()
        .map(|&(l, v)| {
            let (l, v) = (normalize_direction(l), normalize_direction(v));
            brdf_eval(params, DVec3::Z, DVec3::X, DVec3::Y, l, v).to_array()
        })
        .collect()
}

/// f(l, v) for every pair, on the GPU, in the shading frame. Any batch size
/// works (0 included): large batches run as several dispatches.
///
/// # Errors
/// [`RendererError::Gpu`] when the pipeline cannot be built or a dispatch or
/// read-back fails.
pub fn evaluate_gpu(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    params: &BrdfParams,
    pairs: &[([f64; 3], [f64; 3])],
) -> Result<Vec<[f64; 3]>> {
    if pairs.is_empty() {
        return Ok(Vec::new());
    }
    GpuBrdfEvaluator::new(device)?.evaluate(device, queue, params, pairs)
}

/// The compiled evaluator pipeline; build it once to evaluate many batches.
pub struct GpuBrdfEvaluator {
    pipeline: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
    /// The BRDF's tables (GGX's compensation reads one).
    tables: BrdfTables,
    max_chunk: usize,
}

impl GpuBrdfEvaluator {
    /// Compiles `brdf_eval.wgsl` for `device`.
    ///
    /// # Errors
    /// [`RendererError::Gpu`] with wgpu's message if the shader or the
    /// pipeline is rejected.
    pub fn new(device: &wgpu::Device) -> Result<Self> {
        let (pipeline, layout) = with_error_scopes(
            device,
            "shaders/brdf_eval.wgsl: the BRDF evaluator pipeline was rejected",
            || Ok(Self::build(device)),
        )?;
        let limits = device.limits();
        let by_dispatch =
            u64::from(limits.max_compute_workgroups_per_dimension) * u64::from(WORKGROUP_SIZE);
        let by_binding = limits.max_storage_buffer_binding_size / DIRECTION_BYTES;
        let by_buffer = limits.max_buffer_size / DIRECTION_BYTES;
        let max_chunk = (MAX_CHUNK_PAIRS as u64)
            .min(by_dispatch)
            .min(by_binding)
            .min(by_buffer)
            .max(1);
        Ok(GpuBrdfEvaluator {
            pipeline,
            layout,
            tables: BrdfTables::new(device),
            max_chunk: usize::try_from(max_chunk).unwrap_or(MAX_CHUNK_PAIRS),
        })
    }

    /// Creates the shader module, bind group layout and pipeline.
    fn build(device: &wgpu::Device) -> (wgpu::ComputePipeline, wgpu::BindGroupLayout) {
        let source = program_source();
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("brdf_eval.wgsl"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let storage = |binding, read_only| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("brdf_eval"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: BINDING_UNIFORMS,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: wgpu::BufferSize::new(size_of::<EvalUniforms>() as u64),
                    },
                    count: None,
                },
                storage(BINDING_DIRECTIONS, true),
                storage(BINDING_RESULTS, false),
                BrdfTables::layout_entry(wgpu::ShaderStages::COMPUTE),
            ],
        });
        let pipeline = PipelineFactory::new(device).compute_entry(
            "brdf_eval",
            &layout,
            (&module, "eval_main"),
            &[("BRDF_EVAL_WORKGROUP_SIZE", f64::from(WORKGROUP_SIZE))],
        );
        (pipeline, layout)
    }

    /// Most pairs one dispatch evaluates on this device.
    pub fn max_chunk(&self) -> usize {
        self.max_chunk
    }

    /// f(l, v) for every pair (see [`evaluate_gpu`]).
    ///
    /// # Errors
    /// [`RendererError::Gpu`] when a dispatch or read-back fails.
    pub fn evaluate(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        params: &BrdfParams,
        pairs: &[([f64; 3], [f64; 3])],
    ) -> Result<Vec<[f64; 3]>> {
        self.evaluate_in_chunks(device, queue, params, pairs, self.max_chunk)
    }

    /// [`GpuBrdfEvaluator::evaluate`] with chunks of at most `chunk` pairs
    /// (clamped into 1..=max_chunk); exposed to the tests of the chunking.
    pub(crate) fn evaluate_in_chunks(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        params: &BrdfParams,
        pairs: &[([f64; 3], [f64; 3])],
        chunk: usize,
    ) -> Result<Vec<[f64; 3]>> {
        if pairs.is_empty() {
            return Ok(Vec::new());
        }
        let chunk = chunk.clamp(1, self.max_chunk).min(pairs.len());
        if params.uses_multiscatter() {
            self.tables.write_ggx_energy(queue);
        }
        with_error_scopes(device, "BRDF evaluator dispatch failed", || {
            let buffers = ChunkBuffers::new(device, &self.layout, &self.tables, chunk as u64);
            let mut out = Vec::with_capacity(pairs.len());
            for part in pairs.chunks(chunk) {
                out.extend(self.dispatch(device, queue, &buffers, params, part)?);
            }
            Ok(out)
        })
    }

    /// Evaluates one chunk (≤ the buffers' capacity) and reads it back.
    fn dispatch(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        buffers: &ChunkBuffers,
        params: &BrdfParams,
        part: &[([f64; 3], [f64; 3])],
    ) -> Result<Vec<[f64; 3]>> {
        let count = u32::try_from(part.len()).map_err(|_| {
            RendererError::Gpu(format!("chunk of {} pairs is too large", part.len()))
        })?;
        let uniforms = EvalUniforms {
            params: params.to_gpu(),
            count,
            padding: [0; 3],
        };
        let mut directions = Vec::with_capacity(part.len() * 8);
        for &(l, v) in part {
            for d in [l, v] {
                let d = normalize_direction(d).as_vec3();
                directions.extend_from_slice(&[d.x, d.y, d.z, 0.0]);
            }
        }
        queue.write_buffer(&buffers.uniforms, 0, bytemuck::bytes_of(&uniforms));
        queue.write_buffer(&buffers.directions, 0, bytemuck::cast_slice(&directions));
        let result_bytes = u64::from(count) * RESULT_BYTES;
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("brdf_eval"),
        });
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("brdf_eval"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &buffers.bind_group, &[]);
            pass.dispatch_workgroups(count.div_ceil(WORKGROUP_SIZE), 1, 1);
        }
        encoder.copy_buffer_to_buffer(&buffers.results, 0, &buffers.staging, 0, result_bytes);
        queue.submit([encoder.finish()]);

        let slice = buffers.staging.slice(..result_bytes);
        let (sender, receiver) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |result| {
            let _ = sender.send(result);
        });
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| {
                RendererError::Gpu(format!("waiting for the BRDF evaluator failed: {e}"))
            })?;
        receiver
            .recv()
            .map_err(|e| RendererError::Gpu(format!("BRDF read-back never completed: {e}")))?
            .map_err(|e| RendererError::Gpu(format!("mapping the BRDF results failed: {e}")))?;
        let values = {
            let mapped = slice
                .get_mapped_range()
                .map_err(|e| RendererError::Gpu(format!("BRDF read-back range: {e}")))?;
            let floats: &[f32] = bytemuck::cast_slice(&mapped);
            floats
                .chunks_exact(4)
                .map(|f| [f64::from(f[0]), f64::from(f[1]), f64::from(f[2])])
                .collect::<Vec<_>>()
        };
        buffers.staging.unmap();
        Ok(values)
    }
}

/// Runs `f` inside error scopes ([`error_scoped`]), so a wgpu error
/// becomes a [`RendererError::Gpu`] starting with `what` instead of
/// reaching the uncaptured-error handler (which panics).
fn with_error_scopes<T>(
    device: &wgpu::Device,
    what: &str,
    f: impl FnOnce() -> Result<T>,
) -> Result<T> {
    error_scoped(device, what, f)?
}

/// The buffers of one evaluation, sized for `capacity` pairs.
struct ChunkBuffers {
    uniforms: wgpu::Buffer,
    directions: wgpu::Buffer,
    results: wgpu::Buffer,
    staging: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

impl ChunkBuffers {
    fn new(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        tables: &BrdfTables,
        capacity: u64,
    ) -> Self {
        let buffer = |label, size, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage,
                mapped_at_creation: false,
            })
        };
        use wgpu::BufferUsages as U;
        let uniforms = buffer(
            "brdf_eval uniforms",
            size_of::<EvalUniforms>() as u64,
            U::UNIFORM | U::COPY_DST,
        );
        let directions = buffer(
            "brdf_eval directions",
            capacity * DIRECTION_BYTES,
            U::STORAGE | U::COPY_DST,
        );
        let results = buffer(
            "brdf_eval results",
            capacity * RESULT_BYTES,
            U::STORAGE | U::COPY_SRC,
        );
        let staging = buffer(
            "brdf_eval staging",
            capacity * RESULT_BYTES,
            U::MAP_READ | U::COPY_DST,
        );
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("brdf_eval"),
            layout,
            entries: &[
                buffer_binding(BINDING_UNIFORMS, &uniforms),
                buffer_binding(BINDING_DIRECTIONS, &directions),
                buffer_binding(BINDING_RESULTS, &results),
                tables.bind_entry(),
            ],
        });
        ChunkBuffers {
            uniforms,
            directions,
            results,
            staging,
            bind_group,
        }
    }
}

#[cfg(test)]
#[path = "tests/brdf_gpu.rs"]
mod tests;
