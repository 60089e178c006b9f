//! The render targets at viewport size: the six g-buffer textures, depth,
//! and the sRGB output texture. Any size works, powers of two or not.

use crate::gbuffer::{DEPTH_FORMAT, GbufferLayout, GbufferSlot, OUTPUT_FORMAT};

/// Every texture a frame renders into.
pub struct RenderTargets {
    pub width: u32,
    pub height: u32,
    pub layout: GbufferLayout,
    /// Indexed by [`GbufferSlot::index`].
    pub gbuffer: Vec<(wgpu::Texture, wgpu::TextureView)>,
    pub depth: (wgpu::Texture, wgpu::TextureView),
    pub output: (wgpu::Texture, wgpu::TextureView),
    /// Taken at creation (`crate::generation`): bind groups of these
    /// textures are rebuilt when it differs.
    pub generation: u64,
}

/// A sampled, copyable render target of one mip level.
pub(crate) fn render_target(
    device: &wgpu::Device,
    label: &str,
    format: wgpu::TextureFormat,
    width: u32,
    height: u32,
) -> (wgpu::Texture, wgpu::TextureView) {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    (texture, view)
}

impl RenderTargets {
    /// Allocates every target at `width × height` (each clamped to ≥ 1).
    pub fn new(device: &wgpu::Device, layout: GbufferLayout, width: u32, height: u32) -> Self {
        let (width, height) = (width.max(1), height.max(1));
        let gbuffer = GbufferSlot::ALL
            .into_iter()
            .map(|slot| {
                // A slot the layout does not allocate is a 1×1 placeholder
                // (bind groups still need a view; nothing reads it).
                let (w, h) = if layout.allocates(slot) {
                    (width, height)
                } else {
                    (1, 1)
                };
                render_target(
                    device,
                    &format!("gbuffer {}", slot.name()),
                    layout.format(slot),
                    w,
                    h,
                )
            })
            .collect();
        let output = render_target(device, "output", OUTPUT_FORMAT, width, height);
        RenderTargets {
            width,
            height,
            layout,
            gbuffer,
            depth: render_target(device, "depth", DEPTH_FORMAT, width, height),
            output,
            generation: crate::generation::next_generation(),
        }
    }

    /// The texture and view of a g-buffer slot.
    pub fn slot(&self, slot: GbufferSlot) -> &(wgpu::Texture, wgpu::TextureView) {
        &self.gbuffer[slot.index() as usize]
    }

    /// View of a g-buffer slot.
    pub fn view(&self, slot: GbufferSlot) -> &wgpu::TextureView {
        &self.slot(slot).1
    }

    /// Width / height.
    pub fn aspect(&self) -> f32 {
        self.width as f32 / self.height as f32
    }
}
