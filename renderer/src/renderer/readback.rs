//! Reading the renderer's targets back to the CPU: the output, single
//! g-buffer slots, the whole g-buffer decoded per pixel
//! ([`GbufferReadback`]), depth (through the depth-copy pass) and the
//! tiled culling's per-tile light counts, through [`Readback`]
//! ([`Renderer::readback`]; the forward reference's radiance and the
//! environment's sums are read in their own files). For tests, the pixel
//! probe and the bench; never in the frame loop.

use super::Renderer;
use crate::error::{RendererError, Result};
use crate::gbuffer::GbufferSlot;
use crate::gpu_faults::error_scoped;
use crate::readback::{GbufferReadback, RadianceImage, ReadbackImage, read_buffer, read_texture};

/// The renderer's read-backs ([`Renderer::readback`]): each waits for the
/// GPU and copies a target or buffer of the last frame to the CPU.
pub struct Readback<'a> {
    renderer: &'a Renderer,
}

impl Renderer {
    /// Reads the last frame's targets back.
    pub fn readback(&self) -> Readback<'_> {
        Readback { renderer: self }
    }

    /// Runs a read-back, refusing it on a lost device and reporting a loss
    /// during it (whatever the read-back saw then, e.g. a dropped mapping,
    /// the loss is the cause worth naming).
    pub(super) fn checked_read<T>(
        &self,
        doing: &str,
        read: impl FnOnce() -> Result<T>,
    ) -> Result<T> {
        self.gpu.watch.check_lost(doing)?;
        let result = read();
        self.gpu.watch.check_lost(doing)?;
        result.map_err(|e| match e {
            RendererError::Gpu(message) => RendererError::Gpu(format!("{doing}: {message}")),
            other => other,
        })
    }
}

impl<'a> Readback<'a> {
    /// The renderer read from (for the read-backs of other files).
    pub(super) fn renderer(&self) -> &'a Renderer {
        self.renderer
    }

    /// Reads back the sRGB output.
    pub fn output(&self) -> Result<ReadbackImage> {
        let r = self.renderer;
        r.checked_read("reading back the output", || {
            read_texture(&r.gpu.device, &r.gpu.queue, &r.targets.output.0)
        })
    }

    /// Reads back one g-buffer texture.
    pub fn gbuffer(&self, slot: GbufferSlot) -> Result<ReadbackImage> {
        let r = self.renderer;
        r.checked_read(&format!("reading back g-buffer {}", slot.name()), || {
            read_texture(&r.gpu.device, &r.gpu.queue, &r.targets.slot(slot).0)
        })
    }

    /// Reads back the last frame's linear radiance (the final buffer, in
    /// the layout's precision: f32, or halves for f16 and compact) as f32
    /// RGBA: what an EXR export writes.
    pub fn final_radiance(&self) -> Result<RadianceImage> {
        RadianceImage::from_final(
            &self.renderer.passes.layout,
            &self.gbuffer(GbufferSlot::Final)?,
        )
    }

    /// Reads back the light count of every tile of the last tiled frame
    /// (row by row; [`crate::passes::light_culling::TILE_LIGHTS_OVERFLOW`]
    /// where a list overflowed). Meaningful only when the last frame was
    /// culled in tiles ([`super::RendererStats::tile_culling`]).
    pub fn tile_light_counts(&self) -> Result<Vec<u32>> {
        let r = self.renderer;
        let (x, y) = r.frame.tiles();
        let bytes = r.checked_read("reading back the tile light counts", || {
            read_buffer(
                &r.gpu.device,
                &r.gpu.queue,
                r.frame.tile_lights(),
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
    pub fn depth(&self) -> Result<Vec<f32>> {
        let r = self.renderer;
        let Some(copy) = &r.passes.depth_copy else {
            return Err(RendererError::InvalidParameter(format!(
                "the {} layout keeps positions and reads no depth back",
                r.passes.layout.precision.cli_name()
            )));
        };
        let image = r.checked_read("reading back depth", || {
            let texture = error_scoped(&r.gpu.device, "copying depth", || {
                copy.copy(&r.gpu.device, &r.gpu.queue, &r.targets)
            })?;
            read_texture(&r.gpu.device, &r.gpu.queue, &texture)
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
    pub fn gbuffer_all(&self) -> Result<GbufferReadback> {
        let r = self.renderer;
        let layout = r.passes.layout;
        let read = |slot| GbufferReadback::texels(&layout, slot, &self.gbuffer(slot)?);
        let depth = if layout.position_from_depth() {
            self.depth()?
        } else {
            Vec::new()
        };
        Ok(GbufferReadback {
            layout,
            width: r.targets.width,
            height: r.targets.height,
            diffuse: read(GbufferSlot::Diffuse)?,
            position: read(GbufferSlot::Position)?,
            material1: read(GbufferSlot::Material1)?,
            // A layout without material 2 (a 1×1 placeholder) reads zeros,
            // as gbuffer_read.wgsl does.
            material2: if layout.allocates(GbufferSlot::Material2) {
                read(GbufferSlot::Material2)?
            } else {
                vec![[0.0; 4]; (r.targets.width * r.targets.height) as usize]
            },
            final_radiance: read(GbufferSlot::Final)?,
            depth,
            reconstruct: r.frame.reconstruct(),
        })
    }
}
