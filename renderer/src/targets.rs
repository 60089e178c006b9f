//! The render targets at viewport size: the six g-buffer textures, depth,
//! the sRGB output texture and, once the forward reference runs, its own
//! targets ([`ForwardTargets`]: the forward pass writes them, the view pass
//! and the read-back read them). Any size works, powers of two or not.

use crate::gbuffer::{DEPTH_FORMAT, F32_STORAGE_FORMAT, GbufferLayout, GbufferSlot, OUTPUT_FORMAT};
use crate::textures::{TextureSpec, texture_2d};

/// The forward reference pass's targets (`crate::passes::forward`), at the
/// g-buffer's size.
pub struct ForwardTargets {
    /// Radiance as f32 bits, alpha 1 where covered, the background with
    /// alpha 0 elsewhere.
    pub colour: (wgpu::Texture, wgpu::TextureView),
    /// The resolved eye-space normal as f32 bits, alpha 1 where covered:
    /// the quantization-error view's reference.
    pub normal: (wgpu::Texture, wgpu::TextureView),
    pub depth: (wgpu::Texture, wgpu::TextureView),
}

/// Every texture a frame renders into.
pub struct RenderTargets {
    pub width: u32,
    pub height: u32,
    pub layout: GbufferLayout,
    /// Indexed by [`GbufferSlot::index`].
    pub gbuffer: Vec<(wgpu::Texture, wgpu::TextureView)>,
    pub depth: (wgpu::Texture, wgpu::TextureView),
    pub output: (wgpu::Texture, wgpu::TextureView),
    /// The forward reference's targets, once it ran at this size
    /// ([`RenderTargets::ensure_forward`]).
    pub forward: Option<ForwardTargets>,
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
    let spec = TextureSpec {
        format,
        size: (width, height),
        mips: 1,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC,
    };
    let texture = texture_2d(device, label, spec);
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
            forward: None,
            generation: crate::generation::next_generation(),
        }
    }

    /// Allocates the forward reference's targets unless they are (a new
    /// generation then: the view pass binds the new normal target).
    pub fn ensure_forward(&mut self, device: &wgpu::Device) {
        if self.forward.is_some() {
            return;
        }
        let texture =
            |label: &str, format| render_target(device, label, format, self.width, self.height);
        self.forward = Some(ForwardTargets {
            colour: texture("forward colour", F32_STORAGE_FORMAT),
            normal: texture("forward normal", F32_STORAGE_FORMAT),
            depth: texture("forward depth", DEPTH_FORMAT),
        });
        self.generation = crate::generation::next_generation();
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
