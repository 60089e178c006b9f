//! Reading the renderer's targets back to the CPU: the output, single
//! g-buffer slots, the whole g-buffer decoded per pixel
//! ([`GbufferReadback`]), depth (through the depth-copy pass) and the
//! tiled culling's per-tile light counts. For tests, the pixel probe and
//! the bench; never in the frame loop.

use super::Renderer;
use crate::error::{RendererError, Result};
use crate::gbuffer::GbufferSlot;
use crate::gpu_faults::error_scoped;
use crate::readback::{GbufferReadback, RadianceImage, ReadbackImage, read_buffer, read_texture};

impl Renderer {
    /// Reads back the sRGB output.
    pub fn read_output(&self) -> Result<ReadbackImage> {
        self.checked_read("reading back the output", || {
            read_texture(&self.device, &self.queue, &self.targets.output.0)
        })
    }

    /// Reads back one g-buffer texture.
    pub fn read_gbuffer(&self, slot: GbufferSlot) -> Result<ReadbackImage> {
        self.checked_read(&format!("reading back g-buffer {}", slot.name()), || {
            read_texture(&self.device, &self.queue, &self.targets.slot(slot).0)
        })
    }

    /// Reads back the last frame's linear radiance (the final buffer, in
    /// the layout's precision: f32, or halves for f16 and compact) as f32
    /// RGBA: what an EXR export writes.
    pub fn read_final_radiance(&self) -> Result<RadianceImage> {
        let image = self.read_gbuffer(GbufferSlot::Final)?;
        let rgba = GbufferReadback::texels(&self.passes.layout, GbufferSlot::Final, &image)?;
        Ok(RadianceImage {
            width: image.width,
            height: image.height,
            rgba,
        })
    }

    /// Runs a read-back, refusing it on a lost device and reporting a loss
    /// during it (whatever the read-back saw then, e.g. a dropped mapping,
    /// the loss is the cause worth naming).
    pub(super) fn checked_read<T>(
        &self,
        doing: &str,
        read: impl FnOnce() -> Result<T>,
    ) -> Result<T> {
        self.watch.check_lost(doing)?;
        let result = read();
        self.watch.check_lost(doing)?;
        result.map_err(|e| match e {
            RendererError::Gpu(message) => RendererError::Gpu(format!("{doing}: {message}")),
            other => other,
        })
    }

    /// Reads back the light count of every tile of the last tiled frame
    /// (row by row; [`crate::passes::light_culling::TILE_LIGHTS_OVERFLOW`]
    /// where a list overflowed). Meaningful only when
    /// [`Renderer::frame_tiled`] is true.
    pub fn read_tile_light_counts(&self) -> Result<Vec<u32>> {
        let (x, y) = self.frame.tiles();
        let bytes = self.checked_read("reading back the tile light counts", || {
            read_buffer(
                &self.device,
                &self.queue,
                self.frame.tile_lights(),
                u64::from(x) * u64::from(y) * 4,
            )
        })?;
        Ok(bytes
            .chunks_exact(4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect())
    }

    /// Reads back the depth buffer's values (through the depth-copy pass;
    /// only layouts that rebuild position from depth have one).
    pub fn read_depth(&self) -> Result<Vec<f32>> {
        let Some(copy) = &self.passes.depth_copy else {
            return Err(RendererError::InvalidParameter(format!(
                "the {} layout keeps positions and reads no depth back",
                self.passes.layout.precision.cli_name()
            )));
        };
        let image = self.checked_read("reading back depth", || {
            let texture = error_scoped(&self.device, "copying depth", || {
                copy.copy(&self.device, &self.queue, &self.targets)
            })?;
            read_texture(&self.device, &self.queue, &texture)
        })?;
        Ok(image
            .bytes
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect())
    }

    /// Reads back the whole g-buffer of the last frame (slots 1–4, final,
    /// and depth where the layout rebuilds position from it), ready to be
    /// decoded pixel by pixel on the CPU.
    pub fn read_gbuffer_all(&self) -> Result<GbufferReadback> {
        let layout = self.passes.layout;
        let read = |slot| GbufferReadback::texels(&layout, slot, &self.read_gbuffer(slot)?);
        let depth = if layout.position_from_depth() {
            self.read_depth()?
        } else {
            Vec::new()
        };
        Ok(GbufferReadback {
            layout,
            width: self.targets.width,
            height: self.targets.height,
            diffuse: read(GbufferSlot::Diffuse)?,
            position: read(GbufferSlot::Position)?,
            material1: read(GbufferSlot::Material1)?,
            // A layout without material 2 (a 1×1 placeholder) reads zeros,
            // as gbuffer_read.wgsl does.
            material2: if layout.allocates(GbufferSlot::Material2) {
                read(GbufferSlot::Material2)?
            } else {
                vec![[0.0; 4]; (self.targets.width * self.targets.height) as usize]
            },
            final_radiance: read(GbufferSlot::Final)?,
            depth,
            reconstruct: self.frame.reconstruct(),
        })
    }
}
