//! The renderer's 2D textures: one descriptor for every texture it
//! allocates (render targets, the scene's images, the environment's
//! chains, placeholders) and the upload of a mip chain.

/// What a texture holds and is used for: its `format`, size (each side at
/// least 1), mip levels and usage.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TextureSpec {
    pub(crate) format: wgpu::TextureFormat,
    pub(crate) size: (u32, u32),
    pub(crate) mips: u32,
    pub(crate) usage: wgpu::TextureUsages,
}

/// Allocates the texture `spec` describes, labelled `label`.
pub(crate) fn texture_2d(device: &wgpu::Device, label: &str, spec: TextureSpec) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: spec.size.0.max(1),
            height: spec.size.1.max(1),
            depth_or_array_layers: 1,
        },
        mip_level_count: spec.mips.max(1),
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: spec.format,
        usage: spec.usage,
        view_formats: &[],
    })
}

/// Writes each of `levels` (width, height, tightly packed texels of
/// `bytes_per_texel` bytes) into the mip of its index of `texture`.
pub(crate) fn write_mips<'a>(
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    bytes_per_texel: u32,
    levels: impl IntoIterator<Item = (u32, u32, &'a [u8])>,
) {
    for (level, (width, height, bytes)) in levels.into_iter().enumerate() {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: level as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            bytes,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(bytes_per_texel * width),
                rows_per_image: Some(height),
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
    }
}
