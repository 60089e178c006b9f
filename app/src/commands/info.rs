//! `ubershade info`: adapter, backend, limits, features and the g-buffer
//! layout (bytes per pixel).

use anyhow::Result;
use ubershade_renderer::gbuffer::GbufferLayout;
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
        let status = if precision.is_supported() {
            ""
        } else {
            " (not yet supported)"
        };
        println!("g-buffer: {}{status}", layout.describe());
    }
    Ok(())
}
