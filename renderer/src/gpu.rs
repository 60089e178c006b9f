//! Adapter and device creation, and the hardware requirement check of the
//! seed: four colour attachments, enough sampled textures, storage buffers in
//! fragment shaders, compute, and the attachment-bytes limit the chosen
//! g-buffer precision needs. A missing capability is one clear error, never a
//! wgpu validation panic.

use std::sync::Arc;

use crate::error::{RendererError, Result};
use crate::gbuffer::GbufferLayout;
use crate::gpu_faults::{DeviceWatch, RenderDevice};
use crate::scene::Precision;

/// Colour attachments the geometry pass writes at once (g-buffer 1–4).
pub const REQUIRED_COLOR_ATTACHMENTS: u32 = 4;
/// Sampled textures one shader stage reads at most (the view pass reads the
/// whole g-buffer: six textures).
pub const REQUIRED_SAMPLED_TEXTURES: u32 = 6;
/// Storage buffers one stage reads at most: the ubershader's light list,
/// tile lists and shading constants; the forward pass's lights, shading
/// constants and material; light culling's three.
pub const REQUIRED_FRAGMENT_STORAGE_BUFFERS: u32 = 3;

/// A device the renderer can use, with what it was created from.
pub struct GpuContext {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    /// The device's fault watch, shared by every renderer built on it.
    pub watch: Arc<DeviceWatch>,
}

impl GpuContext {
    /// Creates a headless device on the first adapter of `backends` that
    /// meets the renderer's requirements for every precision it supports.
    /// `WGPU_ADAPTER_NAME` and the other wgpu environment variables apply.
    pub fn headless(backends: wgpu::Backends) -> Result<GpuContext> {
        let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        descriptor.backends = backends;
        descriptor.flags = instance_flags(descriptor.flags);
        let instance = wgpu::Instance::new(descriptor);
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        }))
        .map_err(|e| RendererError::Gpu(format!("no adapter for backends {backends:?}: {e}")))?;
        let limits = required_limits(&adapter)?;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("ubershade"),
            required_features: optional_features(&adapter),
            required_limits: limits,
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| RendererError::Gpu(format!("cannot create a device: {e}")))?;
        let watch = DeviceWatch::install(&device);
        Ok(GpuContext {
            instance,
            adapter,
            device,
            queue,
            watch,
        })
    }

    /// Another device on the same adapter, without the optional features
    /// ([`optional_features`]): what an adapter without timestamps gives
    /// (tests of the paths that must do without them).
    pub fn without_optional_features(&self) -> Result<GpuContext> {
        let (device, queue) =
            pollster::block_on(self.adapter.request_device(&wgpu::DeviceDescriptor {
                label: Some("ubershade (no optional features)"),
                required_features: wgpu::Features::empty(),
                required_limits: required_limits(&self.adapter)?,
                ..Default::default()
            }))
            .map_err(|e| RendererError::Gpu(format!("cannot create a device: {e}")))?;
        let watch = DeviceWatch::install(&device);
        Ok(GpuContext {
            instance: self.instance.clone(),
            adapter: self.adapter.clone(),
            device,
            queue,
            watch,
        })
    }

    /// Backends from `WGPU_BACKEND` (e.g. `vulkan`, `gl`), or all of them.
    pub fn headless_from_env() -> Result<GpuContext> {
        GpuContext::headless(wgpu::Backends::from_env().unwrap_or(wgpu::Backends::all()))
    }

    /// The device, queue and watch, for [`crate::Renderer::new`].
    pub fn render_device(&self) -> RenderDevice {
        RenderDevice {
            device: self.device.clone(),
            queue: self.queue.clone(),
            watch: self.watch.clone(),
        }
    }

    /// A `width × height` renderer for `view` on this device with `scene`
    /// uploaded ([`crate::Renderer::new`] with
    /// [`crate::RendererOptions::for_scene`], then
    /// [`crate::Renderer::upload`]): the usual start of a headless render.
    pub fn uploaded_renderer(
        &self,
        scene: &crate::scene::Scene,
        view: crate::scene::ViewSettings,
        width: u32,
        height: u32,
    ) -> Result<crate::Renderer> {
        let options = crate::RendererOptions::for_scene(scene, view, width, height);
        let mut renderer = crate::Renderer::new(&self.render_device(), options)?;
        renderer.upload(scene)?;
        Ok(renderer)
    }

    /// `"<adapter name> (<backend>)"`.
    pub fn describe(&self) -> String {
        let info = self.adapter.get_info();
        format!("{} ({:?})", info.name, info.backend)
    }
}

/// Features the renderer uses when the adapter has them: timestamps for
/// the GPU frame time, and between passes for the per-pass times
/// (`pass_timing`).
pub fn optional_features(adapter: &wgpu::Adapter) -> wgpu::Features {
    adapter.features()
        & (wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS)
}

/// Instance flags with Vulkan debug labels off unless `WGPU_DEBUG` asks for
/// them: Mesa 22.3's lavapipe (Debian 12) segfaults in
/// `vkCmdBeginDebugUtilsLabelEXT`, which wgpu calls for every debug group
/// and labelled pass when `InstanceFlags::DEBUG` is set (the default in
/// debug builds). The renderer still pushes its debug groups; they reach
/// capture tools whenever the flag is on.
pub fn instance_flags(flags: wgpu::InstanceFlags) -> wgpu::InstanceFlags {
    if std::env::var_os("WGPU_DEBUG").is_some() {
        flags
    } else {
        flags - wgpu::InstanceFlags::DEBUG
    }
}

/// Checks the adapter against the renderer's needs and returns the limits to
/// request: downlevel defaults raised to exactly what the renderer uses.
///
/// Every precision the renderer implements must fit, so a precision switch
/// at run time never needs a new device.
pub fn required_limits(adapter: &wgpu::Adapter) -> Result<wgpu::Limits> {
    let available = adapter.limits();
    let downlevel = adapter.get_downlevel_capabilities();
    let info = adapter.get_info();
    let name = format!("{} ({:?})", info.name, info.backend);
    let missing = |what: String| RendererError::MissingCapability(format!("{name}: {what}"));

    if !downlevel
        .flags
        .contains(wgpu::DownlevelFlags::COMPUTE_SHADERS)
    {
        return Err(missing("compute shaders are not supported".into()));
    }
    if available.max_color_attachments < REQUIRED_COLOR_ATTACHMENTS {
        return Err(missing(format!(
            "{REQUIRED_COLOR_ATTACHMENTS} colour attachments are needed, the adapter has {}",
            available.max_color_attachments
        )));
    }
    if available.max_sampled_textures_per_shader_stage < REQUIRED_SAMPLED_TEXTURES {
        return Err(missing(format!(
            "{REQUIRED_SAMPLED_TEXTURES} sampled textures per shader stage are needed, the adapter has {}",
            available.max_sampled_textures_per_shader_stage
        )));
    }
    if available.max_storage_buffers_per_shader_stage < REQUIRED_FRAGMENT_STORAGE_BUFFERS
        || !downlevel
            .flags
            .contains(wgpu::DownlevelFlags::FRAGMENT_STORAGE)
    {
        return Err(missing(
            "storage buffers in fragment shaders (the light list) are not supported".into(),
        ));
    }
    if !downlevel
        .flags
        .contains(wgpu::DownlevelFlags::VERTEX_STORAGE)
    {
        return Err(missing(
            "storage buffers in vertex shaders (the object table) are not supported".into(),
        ));
    }
    let needed_bytes = Precision::ALL
        .into_iter()
        .map(|p| GbufferLayout::classic(p).geometry_attachment_bytes_per_sample())
        .max()
        .unwrap_or(0);
    if available.max_color_attachment_bytes_per_sample < needed_bytes {
        return Err(missing(format!(
            "the g-buffer needs {needed_bytes} colour-attachment bytes per sample, the adapter allows {}",
            available.max_color_attachment_bytes_per_sample
        )));
    }

    let mut limits = wgpu::Limits::downlevel_defaults().using_resolution(available.clone());
    limits.max_color_attachments = REQUIRED_COLOR_ATTACHMENTS.max(limits.max_color_attachments);
    limits.max_color_attachment_bytes_per_sample =
        needed_bytes.max(limits.max_color_attachment_bytes_per_sample);
    limits.max_sampled_textures_per_shader_stage =
        REQUIRED_SAMPLED_TEXTURES.max(limits.max_sampled_textures_per_shader_stage);
    limits.max_storage_buffers_per_shader_stage =
        available.max_storage_buffers_per_shader_stage.min(8);
    limits.max_storage_buffer_binding_size = available.max_storage_buffer_binding_size;
    limits.max_buffer_size = available.max_buffer_size;
    Ok(limits)
}

/// The backends every GPU test runs on: the names in
/// `UBERSHADE_TEST_BACKENDS` (comma-separated wgpu backend names; default
/// `vulkan,gl`, Mesa lavapipe and llvmpipe on a machine without a GPU).
pub fn backend_names_under_test() -> Vec<String> {
    std::env::var("UBERSHADE_TEST_BACKENDS")
        .unwrap_or_else(|_| "vulkan,gl".into())
        .split(',')
        .map(str::trim)
        .filter(|n| !n.is_empty())
        .map(str::to_owned)
        .collect()
}

/// Whether a GPU test must fail, rather than skip with a note, when a
/// backend under test has no adapter or its renderer cannot be built:
/// `UBERSHADE_REQUIRE_BACKENDS=1` (set by `.ci/run`).
pub fn backends_required() -> bool {
    std::env::var("UBERSHADE_REQUIRE_BACKENDS").is_ok_and(|v| v == "1")
}

/// A device per backend under test ([`backend_names_under_test`]), for the
/// GPU tests of every crate of the workspace. A backend without an adapter
/// is skipped with a note naming `what`, or is an error when
/// [`backends_required`].
pub fn test_contexts(what: &str) -> std::result::Result<Vec<(String, GpuContext)>, String> {
    let mut contexts = Vec::new();
    for name in backend_names_under_test() {
        match GpuContext::headless(wgpu::Backends::from_comma_list(&name)) {
            Ok(context) => {
                eprintln!("{what} on {name}: {}", context.describe());
                contexts.push((name, context));
            }
            Err(e) if backends_required() => {
                return Err(format!("{what}: backend {name} is required: {e}"));
            }
            Err(e) => eprintln!("NOTE: {what} skipped on {name}, no usable adapter: {e}"),
        }
    }
    Ok(contexts)
}
