//! Tests of the GPU BRDF evaluator: the program validates with naga, its
//! WGSL layouts and bindings match the Rust side, and on a real adapter it
//! equals the f64 reference (run with `WGPU_BACKEND=vulkan` and `=gl`).

use super::*;
use crate::brdf_params::BrdfParams;
use crate::gpu::GpuContext;
use crate::material_models::Param;
use crate::material_models::wgsl::gpu_word_offset;
use crate::reference::test_support::SplitMix64;
use crate::scene::{MaterialModel, WardVariant};
use crate::shaders::layout_tests::wgsl_layout;

type TestResult = std::result::Result<(), Box<dyn std::error::Error>>;

fn parse_and_validate(source: &str) -> std::result::Result<naga::Module, String> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string(source))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .map_err(|e| e.emit_to_string(source))?;
    Ok(module)
}

#[test]
fn evaluator_program_parses_and_validates() {
    if let Err(message) = parse_and_validate(&program_source()) {
        panic!("brdf_eval program is invalid:\n{message}");
    }
    // brdf.wgsl + lighting.wgsl alone (no entry point), as the ubershader uses them.
    let lighting = crate::shaders::compose(ModelSet::ALL, &["lighting"]);
    if let Err(message) = parse_and_validate(&lighting) {
        panic!("brdf.wgsl + lighting.wgsl are invalid:\n{message}");
    }
}

#[test]
fn wgsl_struct_layouts_match_rust() -> TestResult {
    let (members, span) =
        wgsl_layout(&program_source(), "BrdfParams").ok_or("no struct BrdfParams")?;
    let mut rust: Vec<(String, u32)> = vec![("model".to_owned(), 0), ("variant".to_owned(), 4)];
    rust.extend(
        Param::ALL
            .iter()
            .map(|p| (p.name().to_owned(), gpu_word_offset(*p) as u32 * 4)),
    );
    let mut members: Vec<(String, u32)> = members
        .into_iter()
        .map(|(name, offset, _)| (name, offset))
        .filter(|(name, _)| !name.ends_with("_pad") && !name.starts_with("header_pad"))
        .collect();
    members.sort_by_key(|(_, offset)| *offset);
    rust.sort_by_key(|(_, offset)| *offset);
    assert_eq!(
        members, rust,
        "BrdfParams members differ between WGSL and Rust"
    );
    assert_eq!(span as usize, size_of::<GpuBrdfParams>());

    // EvalUniforms, PointLight and every other struct shared with WGSL:
    // `tests/shader_layouts.rs`.
    Ok(())
}

#[test]
fn wgsl_bindings_match_rust_constants() -> TestResult {
    let module = parse_and_validate(&program_source())?;
    for (name, binding) in [
        ("uniforms", BINDING_UNIFORMS),
        ("directions", BINDING_DIRECTIONS),
        ("results", BINDING_RESULTS),
    ] {
        let global = module
            .global_variables
            .iter()
            .find(|(_, g)| g.name.as_deref() == Some(name))
            .ok_or_else(|| format!("no global `{name}` in brdf_eval.wgsl"))?
            .1;
        let rb = global
            .binding
            .as_ref()
            .ok_or_else(|| format!("`{name}` has no binding"))?;
        assert_eq!((rb.group, rb.binding), (0, binding), "binding of `{name}`");
    }
    Ok(())
}

#[test]
fn cpu_evaluation_normalizes_directions() {
    let p = BrdfParams::defaults(MaterialModel::BlinnPhong);
    let pairs = [
        ([0.3, 0.1, 0.9], [-0.2, 0.4, 0.7]),
        ([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([f64::NAN, 0.0, 1.0], [0.0, 0.0, 1.0]),
    ];
    let scaled: Vec<_> = pairs
        .iter()
        .map(|&(l, v)| (l.map(|x| 5.0 * x), v.map(|x| 0.1 * x)))
        .collect();
    let a = evaluate_cpu(&p, &pairs);
    let b = evaluate_cpu(&p, &scaled);
    assert!((0..3).all(|c| (a[0][c] - b[0][c]).abs() <= 1e-12 * a[0][c]) && a[0][0] > 0.0);
    assert_eq!(a[1], [0.0; 3], "a zero l lights nothing");
    assert_eq!(a[2], [0.0; 3], "a NaN l lights nothing");
}

/// Fails, showing the first `shown` of them, when there are `failures`.
fn assert_no_mismatches(failures: &[String], shown: usize) {
    let first: Vec<_> = failures.iter().take(shown).cloned().collect();
    assert!(
        failures.is_empty(),
        "{} mismatches, first ones:\n{}",
        failures.len(),
        first.join("\n")
    );
}

/// Runs `test` on each device of [`test_devices`], stopping at the first failure.
fn on_each_device(test: impl Fn(&GpuContext) -> TestResult) -> TestResult {
    for context in test_devices()? {
        test(&context)?;
    }
    Ok(())
}

/// A device per backend under test ([`crate::gpu::test_contexts`]).
fn test_devices() -> Result<Vec<GpuContext>, String> {
    Ok(crate::gpu::test_contexts("BRDF GPU test")?
        .into_iter()
        .map(|(_, context)| context)
        .collect())
}

/// 10,000 (l, v) pairs: 80% with n·l, n·v > 0 (uniform over the upper
/// hemisphere), 20% anywhere on the sphere (the guards must agree too).
fn random_pairs(seed: u64, count: usize) -> Vec<([f64; 3], [f64; 3])> {
    let mut rng = SplitMix64(seed);
    (0..count)
        .map(|i| {
            let (l, v) = if i % 5 == 4 {
                (rng.sphere(), rng.sphere())
            } else {
                (
                    rng.sphere_above(glam::DVec3::Z, 0.0),
                    rng.sphere_above(glam::DVec3::Z, 0.0),
                )
            };
            (l.to_array(), v.to_array())
        })
        .collect()
}

/// Parameter sets: every model of the material-model table at its
/// defaults, in each of its variants (so a new row is compared without a
/// line here), then more of each model in its typical range: Blinn-Phong
/// e ≤ 200 (pow multiplies the f32 error of n·h by e), Beckmann m ≥ 0.1 and
/// Ward α ≥ 0.1 (the exponent tan²θh/α² grows as 1/α², and with it its f32
/// error). kd has a zero blue channel, so blue checks the specular lobe
/// alone.
fn test_param_sets() -> Vec<BrdfParams> {
    let base = |model| BrdfParams {
        diffuse: [0.5, 0.2, 0.0],
        specular: [0.3, 0.6, 1.0],
        ..BrdfParams::defaults(model)
    };
    let mut sets = Vec::new();
    for spec in crate::material_models::MODELS {
        sets.push(base(spec.model));
        if spec.ward_variant {
            sets.push(BrdfParams {
                variant: WardVariant::Bounded,
                ..base(spec.model)
            });
        }
        if spec.multiscatter {
            sets.push(BrdfParams {
                multiscatter: true,
                ..base(spec.model)
            });
        }
    }
    for exponent in [1.0, 16.0, 64.0, 200.0] {
        sets.push(BrdfParams {
            exponent,
            ..base(MaterialModel::BlinnPhong)
        });
    }
    for (m, n) in [(0.1, 1.5), (0.3, 1.5), (0.6, 2.5), (1.0, 1.1)] {
        sets.push(BrdfParams {
            m,
            n,
            ..base(MaterialModel::CookTorrance)
        });
    }
    for variant in [WardVariant::Ward1992, WardVariant::Bounded] {
        for alpha in [0.1, 0.25, 0.6] {
            sets.push(BrdfParams {
                alpha,
                variant,
                ..base(MaterialModel::Ward)
            });
        }
        for (alpha_x, alpha_y) in [(0.1, 0.4), (0.3, 0.15), (0.5, 0.5)] {
            sets.push(BrdfParams {
                alpha_x,
                alpha_y,
                variant,
                ..base(MaterialModel::WardAniso)
            });
        }
    }
    for (alpha_x, alpha_y) in [
        (0.02, 0.02),
        (0.1, 0.4),
        (0.3, 0.15),
        (1.0, 1.0),
        (0.005, 1.0),
    ] {
        for multiscatter in [false, true] {
            sets.push(BrdfParams {
                alpha_x,
                alpha_y,
                multiscatter,
                ..base(MaterialModel::Ggx)
            });
        }
    }
    sets
}

/// Relative tolerance of f32 against f64 over these parameter ranges.
const RELATIVE_TOLERANCE: f64 = 1e-4;
/// Absolute floor of the comparison: f32 underflow. The GPU forms exp(−x)
/// before multiplying by the normalization (up to ~1e4 here), so once
/// exp(−x) drops below f32's normal range (1.2e-38; software rasterizers flush
/// denormals to 0) the GPU returns 0 or a few-bit value where f64 keeps
/// N·exp(−x) ≲ 1e-34. Above the floor the measured worst error is ~4e-5,
/// reached in the far tails (f ~ 1e-30, x ~ 65) where exp amplifies the f32
/// rounding of its argument by x. 1e-30 is 27 orders below kd/π ≈ 0.1.
const ABSOLUTE_FLOOR: f64 = 1e-30;

#[test]
fn gpu_matches_cpu_reference() -> TestResult {
    on_each_device(gpu_matches_cpu_reference_on)
}

fn gpu_matches_cpu_reference_on(context: &GpuContext) -> TestResult {
    let evaluator = GpuBrdfEvaluator::new(&context.device)?;
    let pairs = random_pairs(0xB4DF_00D5, 10_000);
    let mut failures = Vec::new();
    for (set, params) in test_param_sets().iter().enumerate() {
        let gpu = evaluator.evaluate(&context.device, &context.queue, params, &pairs)?;
        let cpu = evaluate_cpu(params, &pairs);
        assert_eq!(gpu.len(), pairs.len());
        let mut worst = (0.0_f64, 0usize);
        let mut lit = 0usize;
        for (i, (g, c)) in gpu.iter().zip(&cpu).enumerate() {
            for k in 0..3 {
                let (g, c) = (g[k], c[k]);
                let error = (g - c).abs();
                if !g.is_finite() || error > RELATIVE_TOLERANCE * c.abs() + ABSOLUTE_FLOOR {
                    failures.push(format!(
                        "set {set} {:?}/{:?}: pair {i} {:?} channel {k}: gpu {g:e} cpu {c:e} (rel {:e})",
                        params.model,
                        params.variant,
                        pairs[i],
                        error / c.abs()
                    ));
                }
                if c > ABSOLUTE_FLOOR && error / c > worst.0 {
                    worst = (error / c, i);
                }
            }
            lit += usize::from(c[2] > 1e-6);
        }
        eprintln!(
            "set {set} {:?}/{:?}: worst relative error {:.2e} (pair {}), {lit} pairs with a visible lobe",
            params.model, params.variant, worst.0, worst.1
        );
        if params.model.spec().lobe == crate::material_models::BrdfLobe::DiffuseAndSpecular {
            assert!(
                lit > 500,
                "set {set}: only {lit} pairs exercise the specular lobe"
            );
        }
    }
    assert_no_mismatches(&failures, 20);
    Ok(())
}

#[test]
fn gpu_handles_empty_and_chunked_batches() -> TestResult {
    on_each_device(gpu_handles_empty_and_chunked_batches_on)
}

fn gpu_handles_empty_and_chunked_batches_on(context: &GpuContext) -> TestResult {
    let (device, queue) = (&context.device, &context.queue);
    let params = BrdfParams::defaults(MaterialModel::CookTorrance);
    assert!(evaluate_gpu(device, queue, &params, &[])?.is_empty());

    let evaluator = GpuBrdfEvaluator::new(device)?;
    assert!(evaluator.max_chunk() >= 1);
    let pairs = random_pairs(3, 5_003);
    let whole = evaluator.evaluate(device, queue, &params, &pairs)?;
    // Chunks of 777 (the last one partial), of 1, and of a whole workgroup:
    // the same numbers as one dispatch, in the same order.
    for chunk in [777, 64, 1] {
        let part = if chunk == 1 { &pairs[..50] } else { &pairs[..] };
        let chunked = evaluator.evaluate_in_chunks(device, queue, &params, part, chunk)?;
        assert_eq!(
            chunked,
            whole[..part.len()],
            "chunks of {chunk} differ from one dispatch"
        );
    }
    // More pairs than one dispatch of the real chunk size holds.
    let many = random_pairs(5, MAX_CHUNK_PAIRS + 1_001);
    let chunked = evaluator.evaluate(device, queue, &params, &many)?;
    let halves = evaluator.evaluate_in_chunks(device, queue, &params, &many, many.len() / 2 + 1)?;
    assert_eq!(chunked.len(), many.len());
    assert!(chunked == halves, "automatic chunks differ from two halves");
    // A single pair through the one-shot API.
    let one = evaluate_gpu(device, queue, &params, &pairs[..1])?;
    assert_eq!(one, whole[..1]);
    Ok(())
}

/// The NaN/∞ sweep's entry point, after the prelude and brdf.wgsl: unlike
/// `brdf_eval.wgsl` (whose host normalizes l and v, mapping NaN to 0, and
/// fixes the frame) it passes raw n, t, b, l, v and one parameter set per
/// case straight to `brdf_eval`, so the shader's own guards are exercised.
const SWEEP_WGSL: &str = "
struct SweepCase { n: vec4<f32>, t: vec4<f32>, b: vec4<f32>, l: vec4<f32>, v: vec4<f32> }
@group(0) @binding(0) var<storage, read> sweep_params: array<BrdfParams>;
@group(0) @binding(1) var<storage, read> sweep_cases: array<SweepCase>;
@group(0) @binding(2) var<storage, read_write> sweep_out: array<vec4<f32>>;
@compute @workgroup_size(64)
fn sweep_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&sweep_out) {
        return;
    }
    let c = sweep_cases[i];
    sweep_out[i] = vec4<f32>(brdf_eval(sweep_params[i], c.n.xyz, c.t.xyz, c.b.xyz, c.l.xyz, c.v.xyz), 0.0);
}
";

/// One sweep case: parameters and (n, t, b, l, v), each already an f32 value.
type SweepCase = (BrdfParams, [[f32; 3]; 5]);

/// Runs `brdf_eval` on the GPU for every case, raw (see [`SWEEP_WGSL`]).
fn run_sweep(context: &GpuContext, cases: &[SweepCase]) -> Result<Vec<[f64; 3]>, String> {
    use wgpu::util::DeviceExt;
    let device = &context.device;
    let source = crate::shaders::compose(ModelSet::ALL, &["brdf"]) + SWEEP_WGSL;
    parse_and_validate(&source)?;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("brdf nan sweep"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline =
        crate::pipelines::PipelineFactory::new(device).compute(&wgpu::ComputePipelineDescriptor {
            label: Some("brdf nan sweep"),
            layout: None,
            module: &module,
            entry_point: Some("sweep_main"),
            compilation_options: Default::default(),
            cache: None,
        });
    let params: Vec<GpuBrdfParams> = cases.iter().map(|(p, _)| p.to_gpu()).collect();
    let dirs: Vec<f32> = cases
        .iter()
        .flat_map(|(_, d)| d.iter().flat_map(|v| [v[0], v[1], v[2], 0.0]))
        .collect();
    let storage = |label, contents: &[u8]| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            usage: wgpu::BufferUsages::STORAGE,
        })
    };
    let params_buffer = storage("sweep params", bytemuck::cast_slice(&params));
    let dirs_buffer = storage("sweep directions", bytemuck::cast_slice(&dirs));
    let size = (cases.len() * 16) as u64;
    let out = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("sweep out"),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let staging = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("sweep staging"),
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    // GGX's compensation reads the BRDF's tables (group 0 of the sweep too).
    let tables = crate::passes::brdf_tables::BrdfTables::new(device);
    tables.write_ggx_energy(&context.queue);
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("sweep"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: params_buffer.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: dirs_buffer.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: out.as_entire_binding(),
            },
            tables.bind_entry(),
        ],
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.dispatch_workgroups((cases.len() as u32).div_ceil(64), 1, 1);
    }
    encoder.copy_buffer_to_buffer(&out, 0, &staging, 0, size);
    context.queue.submit([encoder.finish()]);
    let slice = staging.slice(..);
    slice.map_async(wgpu::MapMode::Read, |_| {});
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| e.to_string())?;
    let mapped = slice.get_mapped_range().map_err(|e| e.to_string())?;
    let floats: &[f32] = bytemuck::cast_slice(&mapped);
    Ok(floats
        .chunks_exact(4)
        .map(|f| [f64::from(f[0]), f64::from(f[1]), f64::from(f[2])])
        .collect())
}

/// Every parameter set of [`test_param_sets`], and each of them with one
/// field (each reflectance channel, e, m, n, α, αx, αy) set to NaN, +∞, −∞.
fn sweep_param_sets() -> Vec<BrdfParams> {
    let mut sets = Vec::new();
    for base in test_param_sets() {
        sets.push(base);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for field in 0..12 {
                let mut p = base;
                match field {
                    0..3 => p.diffuse[field] = bad,
                    3..6 => p.specular[field - 3] = bad,
                    6 => p.exponent = bad,
                    7 => p.m = bad,
                    8 => p.n = bad,
                    9 => p.alpha = bad,
                    10 => p.alpha_x = bad,
                    _ => p.alpha_y = bad,
                }
                sets.push(p);
            }
        }
    }
    sets
}

/// Direction tuples (n, t, b, l, v): a lit finite one, then each of the five
/// directions in turn replaced by all-NaN, one NaN component, (+∞, 0, 1) and
/// (−∞, 0, 1).
fn sweep_directions() -> Vec<[[f32; 3]; 5]> {
    let good = [
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.6, 0.0, 0.8],
        [-0.3, 0.2, 0.932_738],
    ];
    let bads = [
        [f32::NAN; 3],
        [0.0, f32::NAN, 1.0],
        [f32::INFINITY, 0.0, 1.0],
        [f32::NEG_INFINITY, 0.0, 1.0],
    ];
    let mut out = vec![good];
    for which in 0..5 {
        for bad in bads {
            let mut d = good;
            d[which] = bad;
            out.push(d);
        }
    }
    out
}

#[test]
fn gpu_nan_and_infinity_sweep_matches_cpu_guards() -> TestResult {
    let mut cases: Vec<SweepCase> = Vec::new();
    for p in sweep_param_sets() {
        for d in sweep_directions() {
            cases.push((p, d));
        }
    }
    for context in test_devices()? {
        let gpu = run_sweep(&context, &cases)?;
        let mut failures = Vec::new();
        let mut zeros = 0usize;
        for ((p, d), g) in cases.iter().zip(&gpu) {
            let [n, t, b, l, v] = d.map(|x| glam::Vec3::from_array(x).as_dvec3());
            let c = crate::reference::brdf::brdf_eval(p, n, t, b, l, v).to_array();
            zeros += usize::from(c == [0.0; 3]);
            for k in 0..3 {
                // Same bound as gpu_matches_cpu_reference (f32 against f64);
                // the guarded zeros must match exactly (the bound is 0 there
                // but for ABSOLUTE_FLOOR, and the GPU returns exactly 0).
                let ok = g[k].is_finite()
                    && c[k].is_finite()
                    && (g[k] - c[k]).abs() <= RELATIVE_TOLERANCE * c[k].abs() + ABSOLUTE_FLOOR
                    && (c[k] != 0.0 || g[k] == 0.0);
                if !ok {
                    failures.push(format!(
                        "{:?}/{:?} {p:?} dirs {d:?}: channel {k} gpu {:e} cpu {:e}",
                        p.model, p.variant, g[k], c[k]
                    ));
                }
            }
        }
        eprintln!(
            "{}: {} NaN/inf sweep cases, {zeros} guarded to 0, {} mismatches",
            context.describe(),
            cases.len(),
            failures.len()
        );
        assert_no_mismatches(&failures, 10);
    }
    Ok(())
}
