//! The renderer: owns the passes and targets, takes a [`Scene`] once with
//! [`Renderer::upload`], small [`Edit`]s with [`Renderer::apply`], and
//! renders a frame with a plain ordered list of passes inside debug groups:
//! geometry → silhouette clear → ubershader → view → wireframe (in
//! `frame.rs`, each pass timed on its own: [`FrameTiming::pass_timings`]).
//! [`Renderer::render_forward`] renders the same scene through the forward
//! f32 reference pass instead (no g-buffer), the accuracy reference. The
//! quantization-error view runs the forward pass in the same frame, after
//! the ubershader, and the view pass compares its normals.

use crate::pipelines::PipelineFactory;
use crate::reference::deferred::SceneLighting;

use crate::error::{RendererError, Result};
use crate::gbuffer::{GbufferLayout, ModelSet};
use crate::gpu_faults::{RenderDevice, error_scoped};
use crate::gpu_scene::{GpuGeometry, GpuMaterials};
use crate::passes::frame_resources::{FrameResources, ShadingConstants, TileSettings};
use crate::passes::light_culling::{TileCulling, tile_capacity, tile_culling, tile_grid};
use crate::scene::{
    Culling, Light, LightCloud, MAX_LIGHTS, Material, OrbitCamera, Scene, SceneObject,
    TextureImage, ViewSettings,
};
use crate::targets::RenderTargets;

mod edit;
mod environment_frame;
mod environment_refine;
#[cfg(test)]
#[path = "tests/faults.rs"]
mod fault_tests;
mod floor_frame;
mod forward_frame;
mod frame;
mod frame_timing;
pub use frame_timing::FrameTiming;
mod layout;
mod pass_set;
use pass_set::Passes;
mod readback;
use crate::uniforms::{FrameUniform, GpuLight, ReconstructUniform, eye_space_lights};
pub use edit::Edit;
pub use environment_frame::{DEFAULT_SAMPLES_PER_FRAME, EnvironmentSums};
pub use environment_frame::{EnvironmentProgress, EnvironmentStatus};
pub use environment_refine::MAX_SAMPLES_PER_FRAME;
pub use environment_refine::{
    DEFAULT_ERROR_TARGET, DisplaySchedule, REFINE_BUDGET_PER_UI_FRAME_S, ReferenceEstimate,
    refine_budget,
};
pub use readback::Readback;

/// How the renderer starts: [`Renderer::new`]'s options.
#[derive(Clone, Copy, Debug)]
pub struct RendererOptions {
    pub width: u32,
    pub height: u32,
    pub view: ViewSettings,
    /// The models the passes are specialized to from the start (a scene
    /// uploaded later with other models re-specializes them at its first
    /// frame).
    pub models: ModelSet,
}

impl RendererOptions {
    /// `width × height` for `view`, specialized to every model.
    pub fn new(width: u32, height: u32, view: ViewSettings) -> Self {
        RendererOptions {
            width,
            height,
            view,
            models: ModelSet::ALL,
        }
    }

    /// `width × height` for `view`, specialized to `scene`'s models: the
    /// usual start of a headless render (then [`Renderer::upload`] it).
    pub fn for_scene(scene: &Scene, view: ViewSettings, width: u32, height: u32) -> Self {
        RendererOptions {
            models: ModelSet::of_materials(&scene.materials),
            ..RendererOptions::new(width, height, view)
        }
    }
}

/// What the renderer keeps of the uploaded scene ([`Renderer::scene`]).
pub struct UploadedScene {
    objects: Vec<SceneObject>,
    /// Every mesh, merged, with the batched draws of the objects.
    geometry: GpuGeometry,
    materials: GpuMaterials,
    material_values: Vec<Material>,
    textures: Vec<TextureImage>,
    lights: Vec<Light>,
    light_cloud: Option<LightCloud>,
    /// Explicit lights followed by the cloud's (cached; rebuilt on edits).
    all_lights: Vec<Light>,
    ambient: [f32; 3],
    background: [f32; 3],
    /// Scene radius, for the position view.
    radius: f32,
    /// The models of `material_values`: what the layout is specialized to.
    models: ModelSet,
}

impl UploadedScene {
    /// The values the material table holds for material `index`.
    pub fn material(&self, index: usize) -> Option<&Material> {
        self.material_values.get(index)
    }

    /// Every light the renderer shines (explicit, then the cloud's).
    pub fn all_lights(&self) -> &[Light] {
        &self.all_lights
    }

    /// Ambient and background radiance.
    pub fn ambient_and_background(&self) -> ([f32; 3], [f32; 3]) {
        (self.ambient, self.background)
    }

    /// What the CPU reference shades a frame from `camera` with.
    pub fn lighting(&self, camera: &OrbitCamera) -> SceneLighting {
        SceneLighting {
            lights: eye_space_lights(&self.all_lights, camera.view_matrix()),
            ambient: self.ambient,
            background: self.background,
        }
    }
}

/// Counters a UI or test can watch.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RendererStats {
    /// Render/compute pipelines created since start (edits must not add any).
    pub pipeline_creations: u32,
    /// Frames rendered.
    pub frames: u64,
    /// Bytes written to the GPU by [`Renderer::apply`] (edits), in total:
    /// a material value edit writes one table entry.
    pub edit_upload_bytes: u64,
    /// Times the size-dependent targets were (re)allocated.
    pub target_allocations: u32,
    /// Draw calls of the last frame's geometry pass (one per material
    /// batch and instanced mesh, not per object: `crate::draw_batches`); 0
    /// for a refining frame that kept the last g-buffer.
    pub geometry_draw_calls: u32,
    /// How the last frame culled its tiles' lights, if it was culled in
    /// tiles (`--culling tiled` or `tiled-2.5d`, or `auto` with enough
    /// lights).
    pub tile_culling: Option<TileCulling>,
    /// Changes whenever the output texture is reallocated (a resize or a
    /// g-buffer layout switch): whoever registered
    /// [`Renderer::display_view`] elsewhere (the editor's egui texture)
    /// must register it again.
    pub output_generation: u64,
}

/// The deferred renderer.
pub struct Renderer {
    /// The device, its queue and its watch (the lost flag and uncaptured
    /// errors, shared with every renderer on the device).
    gpu: RenderDevice,
    targets: RenderTargets,
    /// The buffers the passes share (kept across layout switches).
    frame: FrameResources,
    passes: Passes,
    scene: Option<UploadedScene>,
    stats: RendererStats,
    /// The last layout switch that failed, while the previous passes stay
    /// in use (see [`Renderer::layout_fault`]).
    layout_fault: Option<layout::LayoutFault>,
    /// GPU frame and pass timing (`frame_timing.rs`).
    timing: FrameTiming,
    environment_progress: environment_frame::EnvironmentProgress,
    /// The floor microbenchmark's passes, once used (`floor_frame.rs`).
    floor: Option<floor_frame::FloorPasses>,
}

/// What a frame's uniforms depend on besides the camera.
#[derive(Clone, Copy, Debug)]
struct FrameOptions {
    culling: Culling,
    /// The reference path's target samples per pixel.
    spp: u32,
    /// Shade with the environment alone (no point lights, no ambient).
    environment_only: bool,
}

/// Refuses more than [`MAX_LIGHTS`] lights.
fn check_light_count(count: usize) -> Result<()> {
    if count > MAX_LIGHTS as usize {
        return Err(RendererError::InvalidParameter(format!(
            "{count} lights exceed the maximum of {MAX_LIGHTS}"
        )));
    }
    Ok(())
}

impl Renderer {
    /// Builds every pass for the configured layout on `gpu`, whose
    /// device must have been created with [`crate::gpu::required_limits`]
    /// and whose watch is shared by every renderer on the device
    /// ([`RenderDevice::new`] installs it once; then clone it, or take
    /// [`Renderer::gpu`]).
    pub fn new(gpu: &RenderDevice, config: RendererOptions) -> Result<Self> {
        let device = &gpu.device;
        let max = device.limits().max_texture_dimension_2d;
        if config.width == 0 || config.height == 0 || config.width > max || config.height > max {
            return Err(RendererError::InvalidParameter(format!(
                "size {}x{}: each side must be in 1..={max} on this GPU",
                config.width, config.height
            )));
        }
        gpu.watch.check_lost("creating the renderer")?;
        let layout = GbufferLayout::new(config.view.precision, config.view.encoding, config.models);
        let targets = error_scoped(device, "allocating the g-buffer", || {
            RenderTargets::new(device, layout, config.width, config.height)
        })?;
        let pipelines = PipelineFactory::new(device);
        let frame = FrameResources::new(&pipelines, &layout)?;
        let passes = Passes::new(&pipelines, (layout, config.view.mode), &targets, &frame)?;
        let pipeline_creations = pipelines.created();
        let timing = FrameTiming::new(gpu)?;
        Ok(Renderer {
            gpu: gpu.clone(),
            targets,
            frame,
            passes,
            scene: None,
            stats: RendererStats {
                pipeline_creations,
                frames: 0,
                edit_upload_bytes: 0,
                target_allocations: 1,
                geometry_draw_calls: 0,
                tile_culling: None,
                output_generation: 0,
            },
            layout_fault: None,
            timing,
            environment_progress: environment_frame::EnvironmentProgress {
                samples_per_frame: DEFAULT_SAMPLES_PER_FRAME,
                ..Default::default()
            },
            floor: None,
        })
    }

    /// What the renderer keeps of the uploaded scene (none before the
    /// first upload).
    pub fn scene(&self) -> Option<&UploadedScene> {
        self.scene.as_ref()
    }

    /// The device, queue and watch: to build another renderer on the
    /// same device, wait for it or ask whether it was lost.
    pub fn gpu(&self) -> &RenderDevice {
        &self.gpu
    }

    pub fn stats(&self) -> RendererStats {
        self.stats
    }

    /// The g-buffer layout in use.
    pub fn layout(&self) -> GbufferLayout {
        self.passes.layout
    }

    /// Current target size.
    pub fn size(&self) -> (u32, u32) {
        (self.targets.width, self.targets.height)
    }

    /// Uploads a whole scene: meshes, textures, the material table, lights.
    pub fn upload(&mut self, scene: &Scene) -> Result<()> {
        for object in &scene.objects {
            if object.mesh >= scene.meshes.len() || object.material >= scene.materials.len() {
                return Err(RendererError::InvalidParameter(format!(
                    "object {:?} refers to mesh {} / material {}, which the scene does not have",
                    object.name, object.mesh, object.material
                )));
            }
        }
        check_light_count(scene.all_lights().len())?;
        crate::scene::check_drawn_triangles(scene.drawn_triangles())
            .map_err(RendererError::InvalidParameter)?;
        let models = ModelSet::of_materials(&scene.materials);
        let geometry = GpuGeometry::new(
            &self.gpu.device,
            &scene.meshes,
            &scene.objects,
            models.needs_tangents(),
        )?;
        self.frame
            .transforms
            .write_objects(&self.gpu.device, &self.gpu.queue, &scene.objects);
        let materials = GpuMaterials::new(
            &self.gpu.device,
            &self.gpu.queue,
            &self.frame.material_layout,
            scene,
        )?;
        self.frame.brdf_tables_mut().ensure_ggx_energy(
            &self.gpu.queue,
            scene.materials.iter().any(Material::uses_multiscatter),
        );
        let radius = scene
            .bounds()
            .map_or(1.0, |(lo, hi)| ((hi - lo).length() * 0.5).max(1e-3));
        let environment = scene
            .environment
            .as_ref()
            .map(|e| self.environment_buffers(e))
            .transpose()?;
        self.frame.environment = environment;
        self.environment_progress.epoch += 1;
        // A new scene may retry a layout that failed before.
        self.layout_fault = None;
        self.scene = Some(UploadedScene {
            objects: scene.objects.clone(),
            geometry,
            materials,
            material_values: scene.materials.clone(),
            textures: scene.textures.clone(),
            lights: scene.lights.clone(),
            light_cloud: scene.light_cloud,
            all_lights: scene.all_lights(),
            ambient: scene.ambient,
            background: scene.background,
            radius,
            models,
        });
        Ok(())
    }

    /// Reallocates the targets at a new size (no pipeline is rebuilt). Each
    /// side is clamped into 1..=the GPU's maximum texture size.
    pub fn resize(&mut self, width: u32, height: u32) {
        let max = self.gpu.device.limits().max_texture_dimension_2d;
        let (width, height) = (width.clamp(1, max), height.clamp(1, max));
        if (width, height) == self.size() {
            return;
        }
        self.targets = RenderTargets::new(&self.gpu.device, self.passes.layout, width, height);
        self.stats.target_allocations += 1;
        if let Some(environment) = &mut self.frame.environment {
            environment.ensure_size(&self.gpu.device, (width, height));
        }
        // New targets and sums: nothing of the last frame is left to refine,
        // and a size that comes back (adaptive resolution) starts again.
        self.environment_progress.restart();
        self.stats.output_generation += 1;
    }

    /// Polls the device and fails, naming `doing`, if it was lost.
    fn check_device(&self, doing: &str) -> Result<()> {
        self.gpu.check_device(doing)
    }

    /// Ambient and background radiance of the uploaded scene (black
    /// without one).
    fn ambient_and_background(&self) -> ([f32; 3], [f32; 3]) {
        self.scene
            .as_ref()
            .map_or(([0.0; 3], [0.0; 3]), UploadedScene::ambient_and_background)
    }

    /// Writes the frame's camera, eye-space lights
    /// and shading constants, and decides whether `culling` culls this
    /// frame in tiles ([`RendererStats::tile_culling`]); returns the scene radius
    /// (for the position view).
    fn write_frame_uniforms(&mut self, camera: &OrbitCamera, frame: FrameOptions) -> f32 {
        let FrameOptions {
            culling,
            spp,
            environment_only,
        } = frame;
        let view_matrix = camera.view_matrix();
        let projection = camera.projection_matrix(self.targets.aspect());
        self.frame
            .transforms
            .write_frame(&self.gpu.queue, &FrameUniform::new(view_matrix, projection));
        let reconstruct =
            ReconstructUniform::new(projection, self.targets.width, self.targets.height);
        self.frame.write_reconstruct(&self.gpu.queue, &reconstruct);
        let (lights, radius): (Vec<GpuLight>, f32) = match &self.scene {
            Some(scene) => (
                eye_space_lights(&scene.all_lights, view_matrix),
                scene.radius,
            ),
            None => (Vec::new(), 1.0),
        };
        let (ambient, background) = self.ambient_and_background();
        // The environment alone (the white furnace view): no point light
        // and no ambient this frame; the document keeps its lights.
        let (lights, ambient) = if environment_only {
            (Vec::new(), [0.0; 3])
        } else {
            (lights, ambient)
        };
        let tile_mode = tile_culling(culling, lights.len());
        let tiled = tile_mode.is_some();
        let capacity = tile_capacity(tiled, lights.len());
        let tiles = tile_grid(self.targets.width, self.targets.height);
        self.frame
            .ensure_tile_lists(&self.gpu.device, tiles, capacity);
        let environment = self.step_environment(camera, projection, spp);
        self.frame.write_lights(
            &self.gpu.device,
            &self.gpu.queue,
            &lights,
            ShadingConstants {
                ambient,
                background,
                tiles: TileSettings {
                    tiled,
                    tiles_x: tiles.0,
                    capacity,
                },
                environment,
            },
        );
        self.passes
            .follow(&self.gpu.device, &self.targets, &self.frame);
        self.stats.tile_culling = tile_mode;
        radius
    }
}
