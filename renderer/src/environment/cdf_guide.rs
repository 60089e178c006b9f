//! Guide tables of the sampling CDFs as the GPU holds them (f32), so that
//! the reference path's inversion (`environment_cdf_bin` in
//! environment.wgsl) needs a step or two instead of a full binary search.
//!
//! A table of `n` entries (0 first, 1 last) has `n − 1` bins; its guide has
//! `n` entries, `guide[j]` = the bin of `j / (n − 1)` (the last `i` with
//! `cdf[i] ≤ x`, never the final entry). A number `x` falls in cell
//! `k = ⌊x (n − 1)⌋`, so its bin lies in `[guide[k − 1], guide[k + 2]]`:
//! one cell of margin on each side, for the rounding of `x (n − 1)` on the
//! GPU. The search inside that range finds the same bin as the search over
//! the whole table, so the images are unchanged; on llvmpipe, where every
//! lane runs every step of the loop and each step is a gather, the full
//! searches over the sky's tables were about a quarter of a sample's cost.
//!
//! The guides follow the tables in the same buffer, in the same layout:
//! the guide of the table at offset `o` is at `o + tables_len`.

/// The last index `i` with `cdf[i] <= x`, never the final entry (the
/// search over the whole table, as environment.wgsl did without a guide).
pub fn full_bin(cdf: &[f32], x: f32) -> usize {
    super::sampling::bin(cdf, x)
}

/// The guide of one table (`cdf.len()` ≥ 2 entries; an empty table has an
/// empty guide). Bins are below 2²⁴ (tables are at most a map's width + 1
/// long), so each is exact as an f32.
pub fn cdf_guide(cdf: &[f32]) -> Vec<f32> {
    if cdf.len() < 2 {
        return Vec::new();
    }
    let cells = (cdf.len() - 1) as f32;
    (0..cdf.len())
        .map(|j| full_bin(cdf, j as f32 / cells) as f32)
        .collect()
}

/// The guides of consecutive tables of the given lengths, in their layout.
pub fn cdf_guides(tables: &[f32], lengths: impl IntoIterator<Item = usize>) -> Vec<f32> {
    let mut guides = Vec::with_capacity(tables.len());
    let mut start = 0;
    for length in lengths {
        guides.extend(cdf_guide(&tables[start..start + length]));
        start += length;
    }
    guides
}

/// The search of environment.wgsl's `environment_cdf_bin`, in f32 as there.
pub fn guided_bin(cdf: &[f32], guide: &[f32], x: f32) -> usize {
    let cells = cdf.len() - 1;
    let cell = ((x.max(0.0) * cells as f32) as usize).min(cells - 1);
    let mut lo = guide[cell.max(1) - 1] as usize;
    let mut hi = (guide[(cell + 2).min(cells)] as usize + 1).min(cells);
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if cdf[mid] <= x {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::test_support::SplitMix64;

    /// Normalized CDFs of awkward shapes: flat runs (zero bins), one bin
    /// holding nearly everything, a ramp, two bins, and random weights.
    pub(super) fn awkward_tables() -> Vec<Vec<f32>> {
        let normalize = |weights: &[f64]| -> Vec<f32> {
            let total: f64 = weights.iter().sum();
            let mut sum = 0.0;
            let mut cdf = vec![0.0_f32];
            for w in weights {
                sum += w;
                cdf.push((sum / total) as f32);
            }
            cdf
        };
        let mut random = SplitMix64(26);
        let mut tables = vec![
            normalize(&[1.0, 1.0]),
            normalize(&[0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 1.0e-7, 0.0]),
            normalize(&[1.0e-9; 512]),
            normalize(
                &(0..512)
                    .map(|i| f64::from(i) * f64::from(i))
                    .collect::<Vec<_>>(),
            ),
        ];
        let mut spike = vec![1.0e-6; 257];
        spike[100] = 1.0e6;
        tables.push(normalize(&spike));
        tables.push(normalize(
            &(0..333)
                .map(|_| {
                    let u = random.unit();
                    if u < 0.3 { 0.0 } else { u.powi(8) }
                })
                .collect::<Vec<_>>(),
        ));
        tables
    }

    /// Numbers to invert: random ones, every cell's edges and their f32
    /// neighbours, and the entries of the table itself.
    pub(super) fn probes_of(cdf: &[f32], random: &mut SplitMix64) -> Vec<f32> {
        let cells = (cdf.len() - 1) as f32;
        let mut xs: Vec<f32> = (0..4000).map(|_| random.unit() as f32).collect();
        for j in 0..cdf.len() {
            let edge = j as f32 / cells;
            xs.extend([edge, edge.next_down(), edge.next_up()]);
        }
        for c in cdf {
            xs.extend([*c, c.next_down(), c.next_up()]);
        }
        xs.retain(|x| (0.0..1.0).contains(x));
        xs
    }

    #[test]
    fn the_guided_search_finds_the_bin_of_the_full_search() {
        let mut random = SplitMix64(5);
        for cdf in awkward_tables() {
            let guide = cdf_guide(&cdf);
            assert_eq!(guide.len(), cdf.len());
            for x in probes_of(&cdf, &mut random) {
                assert_eq!(
                    guided_bin(&cdf, &guide, x),
                    full_bin(&cdf, x),
                    "x = {x:e} in a table of {} entries",
                    cdf.len()
                );
            }
        }
    }

    #[test]
    fn guides_follow_their_tables_layout() {
        let tables = awkward_tables();
        let lengths: Vec<usize> = tables.iter().map(Vec::len).collect();
        let joined: Vec<f32> = tables.concat();
        let guides = cdf_guides(&joined, lengths.iter().copied());
        assert_eq!(guides.len(), joined.len());
        let mut start = 0;
        for table in &tables {
            assert_eq!(guides[start..start + table.len()], cdf_guide(table)[..]);
            start += table.len();
        }
        assert!(cdf_guide(&[]).is_empty() && cdf_guide(&[1.0]).is_empty());
    }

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
        use crate::passes::ibl_reference::EnvironmentUniform;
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
}
