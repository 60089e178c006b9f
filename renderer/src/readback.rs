//! Copying a texture back to the CPU: padded rows (256-byte aligned) are
//! copied into a mappable buffer, then unpadded; and [`GbufferReadback`],
//! a whole g-buffer read back and decoded per pixel by the CPU mirror.
//!
//! Every failure is a [`RendererError`]: a copy the device rejects (caught
//! by error scopes), a failed or lost wait, a map request that fails, is
//! dropped (a lost device) or never completes. Nothing here panics or
//! waits forever.

use std::sync::mpsc::RecvTimeoutError;
use std::time::Duration;

use glam::DVec3;

use crate::error::{RendererError, Result};
use crate::gbuffer::{GbufferLayout, GbufferSlot, decode_texel, texel_bytes};
use crate::gpu_faults::{error_scoped, poll};
use crate::reference::deferred::{Surface, reconstruct_position, unpack_layout};
use crate::uniforms::ReconstructUniform;

/// How long a read-back waits for its map callback after the GPU went
/// idle: another thread's poll may be running it.
const MAP_CALLBACK_TIMEOUT: Duration = Duration::from_secs(10);

/// The final buffer's linear radiance (g-buffer 6: before exposure, tone
/// mapping and the sRGB encode), decoded to f32 RGBA, top row first; alpha
/// is what the ubershader stores (1 on every pixel).
#[derive(Clone, Debug, PartialEq)]
pub struct RadianceImage {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<[f32; 4]>,
}

impl RadianceImage {
    /// The final slot of `layout` read back as `image`, decoded to f32 RGBA.
    pub fn from_final(layout: &GbufferLayout, image: &ReadbackImage) -> Result<Self> {
        Ok(RadianceImage {
            width: image.width,
            height: image.height,
            rgba: GbufferReadback::texels(layout, GbufferSlot::Final, image)?,
        })
    }
}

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
    let buffer = error_scoped(device, "read-back of a texture", || {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(padded_row) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        copy_texture(device, queue, texture, &buffer, padded_row);
        buffer
    })?;
    let padded = map_and_copy(device, &buffer, (padded_row * height) as usize)?;
    let mut bytes = Vec::with_capacity((unpadded_row * height) as usize);
    for row in padded.chunks(padded_row as usize).take(height as usize) {
        bytes.extend_from_slice(&row[..unpadded_row as usize]);
    }
    Ok(ReadbackImage {
        width,
        height,
        format,
        bytes,
    })
}

/// Records and submits the copy of mip 0 of `texture` into `buffer`, rows
/// `padded_row` bytes apart.
fn copy_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    buffer: &wgpu::Buffer,
    padded_row: u32,
) {
    let (width, height) = (texture.width(), texture.height());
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
            buffer,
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
}

/// Reads the first `size` bytes of a buffer (which must have `COPY_SRC`).
pub fn read_buffer(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    source: &wgpu::Buffer,
    size: u64,
) -> Result<Vec<u8>> {
    let size = size.min(source.size()) & !(wgpu::COPY_BUFFER_ALIGNMENT - 1);
    let buffer = error_scoped(device, "read-back of a buffer", || {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("buffer read-back"),
            size: size.max(wgpu::COPY_BUFFER_ALIGNMENT),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("buffer read-back"),
        });
        encoder.copy_buffer_to_buffer(source, 0, &buffer, 0, size);
        queue.submit([encoder.finish()]);
        buffer
    })?;
    map_and_copy(device, &buffer, size as usize)
}

/// Maps a `MAP_READ` buffer after the submitted copy into it and returns
/// its first `len` bytes.
fn map_and_copy(device: &wgpu::Device, buffer: &wgpu::Buffer, len: usize) -> Result<Vec<u8>> {
    let (sender, receiver) = std::sync::mpsc::channel();
    buffer
        .slice(..)
        .map_async(wgpu::MapMode::Read, move |result| {
            let _ = sender.send(result);
        });
    poll(
        device,
        wgpu::PollType::wait_indefinitely(),
        "waiting for the read-back failed",
    )?;
    // After the wait the callback has run, or runs now on a thread whose
    // poll picked it up, or was dropped with the request (a lost device).
    // Wait for it, but never forever.
    receiver
        .recv_timeout(MAP_CALLBACK_TIMEOUT)
        .map_err(|e| match e {
            RecvTimeoutError::Timeout => RendererError::Gpu(format!(
                "the read-back's map request did not complete within {} s",
                MAP_CALLBACK_TIMEOUT.as_secs()
            )),
            RecvTimeoutError::Disconnected => {
                RendererError::Gpu("the read-back's map request was dropped".into())
            }
        })?
        .map_err(|e| RendererError::Gpu(format!("mapping the read-back failed: {e}")))?;
    let mapped = buffer
        .slice(..)
        .get_mapped_range()
        .map_err(|e| RendererError::Gpu(format!("read-back range: {e}")))?;
    let bytes = mapped[..len.min(mapped.len())].to_vec();
    drop(mapped);
    buffer.unmap();
    Ok(bytes)
}

/// A whole g-buffer read back: slots 1–4 and final as f32 texels (each
/// decoded by [`decode_texel`]), depth where the layout rebuilds position
/// from it, and the frame's reconstruction constants. Pixel `i` is row
/// `i / width`, column `i % width`.
#[derive(Clone, Debug)]
pub struct GbufferReadback {
    pub layout: GbufferLayout,
    pub width: u32,
    pub height: u32,
    pub diffuse: Vec<[f32; 4]>,
    /// Slot 2: position and normal .y (classic) or the encoded normal in .xy
    /// (compact).
    pub position: Vec<[f32; 4]>,
    pub material1: Vec<[f32; 4]>,
    pub material2: Vec<[f32; 4]>,
    pub final_radiance: Vec<[f32; 4]>,
    /// Reversed-Z depth per pixel; empty unless `layout.position_from_depth()`.
    pub depth: Vec<f32>,
    pub reconstruct: ReconstructUniform,
}

impl GbufferReadback {
    /// Every texel of a read-back slot, decoded.
    pub fn texels(
        layout: &GbufferLayout,
        slot: GbufferSlot,
        image: &ReadbackImage,
    ) -> Result<Vec<[f32; 4]>> {
        let bytes = texel_bytes(image.format) as usize;
        let expected = image.width as usize * image.height as usize * bytes;
        if image.bytes.len() != expected {
            return Err(RendererError::Gpu(format!(
                "read-back of g-buffer {} holds {} bytes, expected {expected}",
                slot.name(),
                image.bytes.len()
            )));
        }
        Ok(image
            .bytes
            .chunks_exact(bytes)
            .map(|t| decode_texel(layout, slot, t))
            .collect())
    }

    /// Number of pixels.
    pub fn len(&self) -> usize {
        self.final_radiance.len()
    }

    /// Whether the read-back holds no pixel.
    pub fn is_empty(&self) -> bool {
        self.final_radiance.is_empty()
    }

    /// The eye-space position the GPU rebuilt at pixel `i` (compact), or
    /// the stored one (classic), in f64 as the CPU mirror computes it.
    pub fn position_at(&self, i: usize) -> DVec3 {
        self.surface(i).position
    }

    /// Pixel `i` decoded as the fullscreen passes decode it
    /// (`gbuffer_load`).
    pub fn surface(&self, i: usize) -> Surface {
        let depth_position = match self.depth.get(i) {
            Some(&d) => {
                let (x, y) = (i as u32 % self.width, i as u32 / self.width);
                reconstruct_position(x, y, d, &self.reconstruct)
            }
            None => DVec3::ZERO,
        };
        unpack_layout(
            &self.layout,
            self.diffuse[i],
            self.position[i],
            self.material1[i],
            self.material2[i],
            depth_position,
        )
    }
}
