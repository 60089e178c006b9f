//! Test-only fault injection: makes [`super::create_shader`] build a broken
//! variant of one program, so tests can check that a rejected shader or
//! pipeline is reported and the last good passes stay in use. The fault is
//! per thread (each test runs on its own) and lasts while its guard lives.

use std::cell::Cell;

use crate::shaders::Program;

/// How the injected variant is broken.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShaderFault {
    /// WGSL that does not parse: a Validation error when the shader module
    /// is created, on every backend.
    Syntax,
    /// A fullscreen program (`vs_fullscreen`, `fs_main` writing one float
    /// colour) whose varying is `@interpolate(flat, first)`. It is valid
    /// WGSL and builds on Vulkan, but naga's GLSL writer cannot express
    /// `first` sampling, so on wgpu's GL backend the *pipeline* creation
    /// fails with an Internal error — the kind a Validation scope misses.
    GlUntranslatable,
}

/// The replacement source of [`ShaderFault::GlUntranslatable`].
const FLAT_FIRST_WGSL: &str = "
// The view pass's pipeline constant (unused here).
override VIEW_MODE: u32 = 0u;

struct Varyings {
    @builtin(position) position: vec4<f32>,
    @location(0) @interpolate(flat, first) tint: vec4<f32>,
}

@vertex
fn vs_fullscreen(@builtin(vertex_index) index: u32) -> Varyings {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return Varyings(vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0), vec4<f32>(1.0, 0.0, 1.0, 1.0));
}

@fragment
fn fs_main(varyings: Varyings) -> @location(0) vec4<f32> {
    return varyings.tint;
}
";

thread_local! {
    static FAULT: Cell<Option<(Program, ShaderFault)>> = const { Cell::new(None) };
}

/// Clears the injected fault when dropped.
pub struct FaultGuard;

impl Drop for FaultGuard {
    fn drop(&mut self) {
        FAULT.with(|fault| fault.set(None));
    }
}

/// Makes this thread's next builds of `program` use a variant broken as
/// `fault`, until the guard is dropped.
#[must_use = "the fault is cleared when the guard is dropped"]
pub fn inject(program: Program, fault: ShaderFault) -> FaultGuard {
    FAULT.with(|slot| slot.set(Some((program, fault))));
    FaultGuard
}

/// `source` of `program`, broken if a fault is injected for it.
pub(super) fn apply(program: Program, source: String) -> String {
    match FAULT.with(Cell::get) {
        Some((target, ShaderFault::Syntax)) if target == program => {
            source + "\nfn injected_fault( {\n"
        }
        Some((target, ShaderFault::GlUntranslatable)) if target == program => {
            FLAT_FIRST_WGSL.to_owned()
        }
        _ => source,
    }
}
