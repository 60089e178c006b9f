//! Copying a texture back to the CPU: padded rows (256-byte aligned) are
//! copied into a mappable buffer, then unpadded.

use crate::error::{RendererError, Result};
use crate::gbuffer::texel_bytes;

/// A read-back texture: tightly packed rows, top row first.
pub struct ReadbackImage {
    pub width: u32,
    pub height: u32,
    pub format: wgpu::TextureFormat,
    pub bytes: Vec<u8>,
}

/// Reads mip 0 of a 2-D texture (which must have `COPY_SRC`).
pub fn read_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<ReadbackImage> {
    let (width, height, format) = (texture.width(), texture.height(), texture.format());
    let bytes_per_pixel = texel_bytes(format);
    let unpadded_row = width * bytes_per_pixel;
    let padded_row = unpadded_row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
        * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: u64::from(padded_row) * u64::from(height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("readback"),
    });
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded_row),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
    queue.submit([encoder.finish()]);
    let (sender, receiver) = std::sync::mpsc::channel();
    buffer
        .slice(..)
        .map_async(wgpu::MapMode::Read, move |result| {
            let _ = sender.send(result);
        });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RendererError::Gpu(format!("waiting for the read-back failed: {e}")))?;
    receiver
        .recv()
        .map_err(|e| RendererError::Gpu(format!("read-back never completed: {e}")))?
        .map_err(|e| RendererError::Gpu(format!("mapping the read-back failed: {e}")))?;
    let mapped = buffer
        .slice(..)
        .get_mapped_range()
        .map_err(|e| RendererError::Gpu(format!("read-back range: {e}")))?;
    let mut bytes = Vec::with_capacity((unpadded_row * height) as usize);
    for row in mapped.chunks(padded_row as usize).take(height as usize) {
        bytes.extend_from_slice(&row[..unpadded_row as usize]);
    }
    drop(mapped);
    buffer.unmap();
    Ok(ReadbackImage {
        width,
        height,
        format,
        bytes,
    })
}
