//! The one place the renderer creates render and compute pipelines.
//!
//! Every pass builds its pipelines through a [`PipelineFactory`], which
//! counts them, so [`crate::RendererStats::pipeline_creations`] is what
//! was created (or attempted, when a build fails part-way), never a
//! hand-kept constant. A source test (`tests` below) fails if any other
//! file of the renderer or the app calls wgpu's `create_render_pipeline`
//! or `create_compute_pipeline` itself.

use std::cell::Cell;

/// Creates pipelines on one device and counts them.
pub struct PipelineFactory<'a> {
    device: &'a wgpu::Device,
    created: Cell<u32>,
}

impl<'a> PipelineFactory<'a> {
    /// A factory on `device` that has created nothing yet.
    pub fn new(device: &'a wgpu::Device) -> Self {
        PipelineFactory {
            device,
            created: Cell::new(0),
        }
    }

    /// The device, for everything that is not a pipeline.
    pub fn device(&self) -> &'a wgpu::Device {
        self.device
    }

    /// Creates a render pipeline and counts it.
    pub fn render(&self, descriptor: &wgpu::RenderPipelineDescriptor<'_>) -> wgpu::RenderPipeline {
        self.created.set(self.created.get() + 1);
        self.device.create_render_pipeline(descriptor)
    }

    /// Creates a compute pipeline and counts it.
    pub fn compute(
        &self,
        descriptor: &wgpu::ComputePipelineDescriptor<'_>,
    ) -> wgpu::ComputePipeline {
        self.created.set(self.created.get() + 1);
        self.device.create_compute_pipeline(descriptor)
    }

    /// Pipelines created through this factory so far.
    pub fn created(&self) -> u32 {
        self.created.get()
    }
}

#[cfg(test)]
mod tests {
    use std::path::{Path, PathBuf};

    /// Every `.rs` file under `dir`.
    fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
        for entry in std::fs::read_dir(dir)? {
            let path = entry?.path();
            if path.is_dir() {
                rust_files(&path, out)?;
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
        Ok(())
    }

    #[test]
    fn every_pipeline_is_created_through_the_factory() -> std::io::Result<()> {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let this = root.join("src/pipelines.rs");
        let mut files = Vec::new();
        rust_files(&root.join("src"), &mut files)?;
        rust_files(&root.join("../app/src"), &mut files)?;
        assert!(files.len() > 50, "found only {} source files", files.len());
        let mut offenders = Vec::new();
        for file in files.iter().filter(|f| **f != this) {
            let text = std::fs::read_to_string(file)?;
            for (number, line) in text.lines().enumerate() {
                if line.contains(".create_render_pipeline(")
                    || line.contains(".create_compute_pipeline(")
                {
                    offenders.push(format!(
                        "{}:{}: {}",
                        file.display(),
                        number + 1,
                        line.trim()
                    ));
                }
            }
        }
        assert!(
            offenders.is_empty(),
            "pipelines created outside PipelineFactory (not counted):\n{}",
            offenders.join("\n")
        );
        Ok(())
    }
}
