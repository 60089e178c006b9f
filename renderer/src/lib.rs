//! ubershade's renderer: scenes, loading, tangent frames, the deferred GPU
//! passes and the CPU f64 reference. It knows nothing of egui or winit: the
//! app hands it a `wgpu::Device` and reads back or displays its output texture.

pub mod brdf_gpu;
pub mod brdf_guards;
pub mod brdf_multiscatter;
pub mod brdf_params;
pub mod builtin;
pub mod color;
pub mod draw_batches;
pub mod environment;
pub mod error;
pub mod light_tiles;
pub mod loading;
pub mod material_models;
pub mod primitives;
pub mod probe;
pub mod procedural;
pub mod random;
pub mod reference;
pub mod scene;
pub mod scene_file;
pub mod tangents;
pub mod testdata;
pub mod tonemap;

pub use error::{RendererError, Result};
pub mod gbuffer;
pub mod generation;
pub mod gpu;
pub mod gpu_faults;
pub mod gpu_scene;
pub mod pass_timing;
pub mod passes;
pub mod pipelines;
pub mod readback;
pub mod renderer;
pub mod shaders;
pub mod targets;
pub(crate) mod textures;
pub mod timing;
pub mod uniforms;
pub mod vertex_streams;

pub use renderer::{
    Edit, EnvironmentProgress, EnvironmentStatus, FrameTiming, Readback, Renderer, RendererOptions,
    RendererStats, UploadedScene,
};
