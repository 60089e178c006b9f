//! The environment's sampling tables as [`super::EnvironmentBuffers`]
//! lays them out, searched on the GPU.

use crate::environment::cdf_guide::tests::{awkward_tables, probes_of};
use crate::environment::cdf_guide::{cdf_guides, full_bin};
use crate::reference::test_support::SplitMix64;

/// A probe's inversion on the GPU: `bins[i]` = `environment_cdf_bin`
/// of probe i (first entry, entries, x).
const PROBE_WGSL: &str = "
struct Probe { first: u32, count: u32, x: f32, pad: u32 }
@group(FULLSCREEN_GROUP) @binding(0) var<storage, read> probes: array<Probe>;
@group(FULLSCREEN_GROUP) @binding(1) var<storage, read_write> bins: array<u32>;
@compute @workgroup_size(64)
fn probe_main(@builtin(global_invocation_id) id: vec3<u32>) {
if id.x < arrayLength(&probes) {
    let p = probes[id.x];
    bins[id.x] = environment_cdf_bin(p.first, p.count, p.x);
}
}
";

/// The GPU's search, over the tables and guides laid out as the
/// reference pass uploads them, finds the bin of the full search on
/// every backend.
#[test]
fn the_gpu_search_finds_the_bin_of_the_full_search() -> Result<(), String> {
    use crate::passes::environment_buffers::EnvironmentUniform;
    use crate::shaders::slots;
    use wgpu::util::DeviceExt;
    let tables = awkward_tables();
    let lengths: Vec<usize> = tables.iter().map(Vec::len).collect();
    let mut joined: Vec<f32> = tables.concat();
    let offset = joined.len();
    joined.extend(cdf_guides(&joined.clone(), lengths));
    let mut random = SplitMix64(7);
    let (mut probes, mut expected) = (Vec::<[u32; 4]>::new(), Vec::<u32>::new());
    let mut first = 0;
    for table in &tables {
        for x in probes_of(table, &mut random) {
            probes.push([first as u32, table.len() as u32, x.to_bits(), 0]);
            expected.push(full_bin(table, x) as u32);
        }
        first += table.len();
    }
    let mut uniform: EnvironmentUniform = bytemuck::Zeroable::zeroed();
    uniform.cdf_guide_offset = offset as u32;
    let source =
        crate::shaders::compose(crate::gbuffer::ModelSet::ALL, &["environment"]) + PROBE_WGSL;
    for (backend, context) in crate::gpu::test_contexts("CDF guide GPU test")? {
        let device = &context.device;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("cdf guide probe"),
            source: wgpu::ShaderSource::Wgsl(source.clone().into()),
        });
        let factory = crate::pipelines::PipelineFactory::new(device);
        let pipeline = factory.compute(&wgpu::ComputePipelineDescriptor {
            label: Some("cdf guide probe"),
            layout: None,
            module: &module,
            entry_point: Some("probe_main"),
            compilation_options: Default::default(),
            cache: None,
        });
        let buffer = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage: wgpu::BufferUsages::STORAGE | usage,
            })
        };
        let none = wgpu::BufferUsages::empty();
        let probes_buffer = buffer("probes", bytemuck::cast_slice(&probes), none);
        let uniform_buffer = buffer("environment", bytemuck::bytes_of(&uniform), none);
        let tables_buffer = buffer("tables", bytemuck::cast_slice(&joined), none);
        let zeros = vec![u32::MAX; expected.len()];
        let bins_buffer = buffer(
            "bins",
            bytemuck::cast_slice(&zeros),
            wgpu::BufferUsages::COPY_SRC,
        );
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("cdf guide probe"),
            layout: &pipeline.get_bind_group_layout(slots::FULLSCREEN_GROUP),
            entries: &[
                (0, &probes_buffer),
                (1, &bins_buffer),
                (slots::IBL_BINDING_ENVIRONMENT, &uniform_buffer),
                (slots::IBL_BINDING_CDF, &tables_buffer),
            ]
            .map(|(binding, buffer)| wgpu::BindGroupEntry {
                binding,
                resource: buffer.as_entire_binding(),
            }),
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(slots::FULLSCREEN_GROUP, &bind_group, &[]);
            pass.dispatch_workgroups((probes.len() as u32).div_ceil(64), 1, 1);
        }
        context.queue.submit([encoder.finish()]);
        let bytes = crate::readback::read_buffer(
            device,
            &context.queue,
            &bins_buffer,
            (expected.len() * 4) as u64,
        )
        .map_err(|e| e.to_string())?;
        let bins: &[u32] = bytemuck::cast_slice(&bytes);
        for (i, (gpu, cpu)) in bins.iter().zip(&expected).enumerate() {
            let [first, count, x, _] = probes[i];
            assert_eq!(
                gpu,
                cpu,
                "{backend}: environment_cdf_bin of x = {:e} in the table of {count} entries at {first}",
                f32::from_bits(x)
            );
        }
    }
    Ok(())
}
