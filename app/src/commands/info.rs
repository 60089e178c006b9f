//! `ubershade info`: adapter, backend, limits, features and the g-buffer
//! layout (bytes per pixel).

use anyhow::Result;
use ubershade_renderer::builtin::{builtin_names, builtin_scene};
use ubershade_renderer::gbuffer::{GbufferLayout, ModelSet};
use ubershade_renderer::gpu::{GpuContext, required_limits};
use ubershade_renderer::scene::Precision;

pub fn run() -> Result<()> {
    let gpu = GpuContext::headless_from_env()?;
    let info = gpu.adapter.get_info();
    let limits = gpu.adapter.limits();
    println!("adapter: {}", info.name);
    println!("backend: {:?}", info.backend);
    println!("device type: {:?}", info.device_type);
    println!("driver: {} {}", info.driver, info.driver_info);
    println!("features: {:?}", gpu.adapter.features());
    println!(
        "downlevel: {:?}",
        gpu.adapter.get_downlevel_capabilities().flags
    );
    println!("limits:");
    println!("  max_color_attachments: {}", limits.max_color_attachments);
    println!(
        "  max_color_attachment_bytes_per_sample: {}",
        limits.max_color_attachment_bytes_per_sample
    );
    println!(
        "  max_sampled_textures_per_shader_stage: {}",
        limits.max_sampled_textures_per_shader_stage
    );
    println!(
        "  max_storage_buffers_per_shader_stage: {}",
        limits.max_storage_buffers_per_shader_stage
    );
    println!(
        "  max_storage_buffer_binding_size: {}",
        limits.max_storage_buffer_binding_size
    );
    println!(
        "  max_texture_dimension_2d: {}",
        limits.max_texture_dimension_2d
    );
    match required_limits(&gpu.adapter) {
        Ok(_) => println!("requirements: met"),
        Err(e) => println!("requirements: NOT met: {e}"),
    }
    for precision in Precision::ALL {
        let layout = GbufferLayout::classic(precision);
        println!("g-buffer (every model): {}", layout.describe());
    }
    // The layout is scene-adaptive: what each built-in scene allocates.
    for name in builtin_names() {
        let scene = builtin_scene(name)?;
        let layout = GbufferLayout::new(
            scene.view.precision,
            scene.view.encoding,
            ModelSet::of_materials(&scene.materials),
        );
        println!("g-buffer for scene {name}: {}", layout.describe());
    }
    Ok(())
}
