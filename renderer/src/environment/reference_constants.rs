//! The reference path's constants that Rust and WGSL share: its workgroup,
//! its sample sequence, its adaptive stop and error sums, and the BRDF
//! sampler's lobe floor. [`crate::shaders`] injects them into every program
//! ([`wgsl_u32_constants`], [`wgsl_f32_constants`]); the pass
//! (`passes/ibl_reference.rs`) and the refinement
//! (`renderer/environment_refine.rs`) plan with them. A module of data, as
//! `light_tiles.rs` is for culling, so the shader prelude imports no pass.

/// Invocations per workgroup side (8 × 8 pixels per workgroup).
pub const IBL_WORKGROUP_SIZE: u32 = 8;
/// Roberts' R4 sequence: α_i = φ₄^−(i+1) (φ₄ = 1.16730397826, the
/// positive root of x⁵ = x + 1) as 32-bit fixed-point fractions.
pub const IBL_R4_ALPHA: [u32; 4] = [3_679_390_609, 3_152_041_523, 2_700_274_806, 2_313_257_605];
/// Samples a pixel takes before its own variance may stop it (fewer give
/// an estimate of the error too rough to trust: a sun not yet drawn).
pub const IBL_ADAPTIVE_MIN_SAMPLES: u32 = 16;
/// Fixed-point scale of the per-pixel errors a workgroup sums with
/// integer atomics (64 pixels × an error of at most 1 × 2²⁰ fits in u32).
pub const IBL_ERROR_FIXED_POINT: f32 = 1_048_576.0;

/// The least probability either lobe of the BRDF-sampling mixture gets
/// when both exist (`shaders/brdf_sampling.wgsl`): a faint diffuse or
/// specular term is still sampled now and then.
pub const BRDF_SAMPLING_MIN_LOBE_PROBABILITY: f32 = 0.1;

/// `(WGSL name, value)` of the f32 constants.
pub fn wgsl_f32_constants() -> [(&'static str, f32); 2] {
    [
        (
            "BRDF_SAMPLING_MIN_LOBE_PROBABILITY",
            BRDF_SAMPLING_MIN_LOBE_PROBABILITY,
        ),
        ("IBL_ERROR_FIXED_POINT", IBL_ERROR_FIXED_POINT),
    ]
}

/// `(WGSL name, value)` of the u32 constants above.
pub fn wgsl_u32_constants() -> [(&'static str, u32); 6] {
    [
        ("IBL_WORKGROUP_SIZE", IBL_WORKGROUP_SIZE),
        ("IBL_ADAPTIVE_MIN_SAMPLES", IBL_ADAPTIVE_MIN_SAMPLES),
        ("IBL_R4_ALPHA_0", IBL_R4_ALPHA[0]),
        ("IBL_R4_ALPHA_1", IBL_R4_ALPHA[1]),
        ("IBL_R4_ALPHA_2", IBL_R4_ALPHA[2]),
        ("IBL_R4_ALPHA_3", IBL_R4_ALPHA[3]),
    ]
}
