//! Small edits to an uploaded scene ([`Edit`]) and how the renderer applies
//! them: each rewrites a buffer entry or a bind group, never a pipeline or
//! a mesh upload.

use glam::Mat4;

use super::{Renderer, check_light_count};
use crate::environment::{Environment, EnvironmentMap};
use crate::error::{RendererError, Result};
use crate::gbuffer::ModelSet;
use crate::gpu_scene::tangent_stream;
use crate::passes::environment_buffers::EnvironmentBuffers;
use crate::scene::{Light, LightCloud, Material, TextureId, TextureImage};
use crate::uniforms::ObjectTransform;

/// A small change to an uploaded scene.
#[derive(Clone, Debug)]
pub enum Edit {
    /// Replace material `index`'s values (writes its table entry).
    Material {
        index: usize,
        material: Box<Material>,
    },
    /// Add or replace a texture image (then point a material at it).
    Texture { id: TextureId, image: TextureImage },
    /// Replace the explicit lights.
    Lights(Vec<Light>),
    /// Replace the light cloud.
    LightCloud(Option<LightCloud>),
    /// Ambient radiance.
    Ambient([f32; 3]),
    /// Move an object.
    Transform { object: usize, transform: Mat4 },
    /// Replace a mesh's tangent stream (one xyz + w per vertex, and whether
    /// each vertex's frame is a fallback), e.g. after switching its tangent
    /// method. Rewrites the buffer; no re-upload.
    MeshTangents {
        mesh: usize,
        tangents: Vec<glam::Vec4>,
        flags: Vec<bool>,
    },
    /// Replace the environment (its source changed): the map, loaded by the
    /// caller (so a bad file fails before the document changes), is
    /// uploaded; `None` removes the environment. The layout follows at the
    /// next frame (environment passes built or dropped).
    Environment(Option<Box<(Environment, EnvironmentMap)>>),
    /// The same environment with other settings (intensity, rotation,
    /// background; the source must be the uploaded one): no upload.
    EnvironmentSettings(Box<Environment>),
}

impl Renderer {
    /// Applies a small edit. Never creates a pipeline or re-uploads a mesh;
    /// the bytes it writes to the GPU add to
    /// [`super::RendererStats::edit_upload_bytes`].
    pub fn apply(&mut self, edit: Edit) -> Result<()> {
        let Some(scene) = self.scene.as_ref() else {
            return Err(RendererError::InvalidParameter("no scene uploaded".into()));
        };
        let before = scene.materials.uploaded_bytes;
        // Any edit restarts the environment's accumulation.
        self.environment_progress.epoch += 1;
        let written = self.apply_edit(edit);
        if let Some(scene) = self.scene.as_ref() {
            self.stats.edit_upload_bytes += scene.materials.uploaded_bytes.saturating_sub(before);
        }
        self.stats.edit_upload_bytes += written?;
        Ok(())
    }

    /// [`Renderer::apply`]; returns the bytes written outside the material
    /// table (an object's transform, the tangent stream).
    fn apply_edit(&mut self, edit: Edit) -> Result<u64> {
        match edit {
            Edit::Environment(replacement) => self.replace_environment(replacement),
            Edit::EnvironmentSettings(settings) => self.change_environment_settings(*settings),
            Edit::Material { index, material } => self.replace_material(index, *material),
            Edit::Texture { id, image } => self.replace_texture(id, image),
            Edit::Lights(lights) => {
                let scene = self.uploaded_mut()?;
                check_light_count(
                    lights.len() + scene.light_cloud.map_or(0, |c| c.count as usize),
                )?;
                scene.lights = lights;
                scene.all_lights = Self::combined_lights(&scene.lights, &scene.light_cloud);
                Ok(0)
            }
            Edit::LightCloud(cloud) => {
                let scene = self.uploaded_mut()?;
                check_light_count(scene.lights.len() + cloud.map_or(0, |c| c.count as usize))?;
                scene.light_cloud = cloud;
                scene.all_lights = Self::combined_lights(&scene.lights, &scene.light_cloud);
                Ok(0)
            }
            Edit::Ambient(ambient) => {
                self.uploaded_mut()?.ambient = ambient;
                Ok(0)
            }
            Edit::Transform { object, transform } => self.move_object(object, transform),
            Edit::MeshTangents {
                mesh,
                tangents,
                flags,
            } => self.replace_mesh_tangents(mesh, &tangents, &flags),
        }
    }

    /// The uploaded scene, or the error of an edit without one.
    fn uploaded_mut(&mut self) -> Result<&mut super::UploadedScene> {
        self.scene.as_mut().ok_or_else(no_scene)
    }

    /// [`Edit::EnvironmentSettings`]: the same source, other settings.
    fn change_environment_settings(&mut self, settings: Environment) -> Result<u64> {
        settings.validate()?;
        let Some(environment) = self.frame.environment.as_mut() else {
            return Err(RendererError::InvalidParameter(
                "no environment to change the settings of".into(),
            ));
        };
        if environment.settings.source != settings.source {
            return Err(RendererError::InvalidParameter(format!(
                "the environment's source is {}, not {}: replace it with Edit::Environment",
                environment.settings.source.describe(),
                settings.source.describe()
            )));
        }
        environment.settings = settings;
        Ok(0)
    }

    /// [`Edit::Material`]: its table entry (and bind group when its
    /// textures changed).
    fn replace_material(&mut self, index: usize, material: Material) -> Result<u64> {
        let scene = self.scene.as_mut().ok_or_else(no_scene)?;
        if index >= scene.material_values.len() {
            return Err(RendererError::InvalidParameter(format!(
                "no material {index}"
            )));
        }
        scene.materials.update(
            &self.gpu.device,
            &self.gpu.queue,
            &self.frame.material_layout,
            index,
            &material,
            &scene.textures,
        );
        self.frame
            .brdf_tables_mut()
            .ensure_ggx_energy(&self.gpu.queue, material.uses_multiscatter());
        scene.material_values[index] = material;
        // A model the layout does not serve yet re-specializes it once, at
        // the next frame (Renderer::ensure_layout). The set only grows while
        // editing, so switching a model back and forth rebuilds nothing; the
        // next upload specializes anew.
        scene.models = scene
            .models
            .union(ModelSet::of_materials(&scene.material_values));
        Ok(0)
    }

    /// [`Edit::Texture`]: a new texture id, or an existing one replaced
    /// (its materials' bind groups rebuilt).
    fn replace_texture(&mut self, id: TextureId, image: TextureImage) -> Result<u64> {
        let scene = self.scene.as_mut().ok_or_else(no_scene)?;
        let max = self.gpu.device.limits().max_texture_dimension_2d;
        if image.width > max || image.height > max {
            return Err(RendererError::Texture {
                path: image.source.to_string(),
                reason: format!(
                    "{}×{} exceeds the GPU's maximum texture size {max}",
                    image.width, image.height
                ),
            });
        }
        if id < scene.textures.len() {
            scene.textures[id] = image;
            scene.materials.replace_texture(
                &self.gpu.device,
                &self.gpu.queue,
                &self.frame.material_layout,
                id,
                &scene.textures,
            );
        } else if id == scene.textures.len() {
            scene.textures.push(image);
        } else {
            return Err(RendererError::InvalidParameter(format!(
                "texture id {id} skips ids"
            )));
        }
        Ok(0)
    }

    /// [`Edit::Transform`]: the object's transform entry.
    fn move_object(&mut self, object: usize, transform: Mat4) -> Result<u64> {
        let scene = self.scene.as_mut().ok_or_else(no_scene)?;
        let Some(o) = scene.objects.get_mut(object) else {
            return Ok(0);
        };
        o.transform = transform;
        Ok(self.frame.transforms.write_object(
            &self.gpu.queue,
            object,
            &ObjectTransform::new(transform),
        ))
    }

    /// [`Edit::MeshTangents`]: the mesh's range of the tangent stream.
    fn replace_mesh_tangents(
        &mut self,
        mesh: usize,
        tangents: &[glam::Vec4],
        flags: &[bool],
    ) -> Result<u64> {
        let scene = self.scene.as_mut().ok_or_else(no_scene)?;
        let geometry = &mut scene.geometry;
        let Some(placement) = geometry.plan.placements.get(mesh).copied() else {
            return Err(RendererError::InvalidParameter(format!("no mesh {mesh}")));
        };
        let stream = tangent_stream(tangents, flags);
        if stream.len() != placement.vertex_count as usize {
            return Err(RendererError::InvalidParameter(format!(
                "mesh {mesh}: {} tangents for a mesh of {} vertices",
                tangents.len(),
                placement.vertex_count
            )));
        }
        let range = placement.base_vertex as usize
            ..(placement.base_vertex + placement.vertex_count) as usize;
        let mut written = 0;
        // The GPU stream exists only while the layout has tangents.
        if let Some(buffer) = &geometry.tangents {
            let bytes: &[u8] = bytemuck::cast_slice(&stream);
            let offset = (range.start * size_of::<[f32; 4]>()) as u64;
            self.gpu.queue.write_buffer(buffer, offset, bytes);
            written += bytes.len() as u64;
        }
        geometry.tangent_data[range].copy_from_slice(&stream);
        Ok(written)
    }

    /// [`Edit::Environment`]: new buffers (or none) and the passes rebound.
    fn replace_environment(
        &mut self,
        replacement: Option<Box<(Environment, EnvironmentMap)>>,
    ) -> Result<u64> {
        let buffers = match replacement.as_deref() {
            Some((settings, map)) => {
                settings.validate()?;
                Some(EnvironmentBuffers::new(
                    &self.gpu.device,
                    settings,
                    map,
                    self.size(),
                ))
            }
            None => None,
        };
        let written = buffers
            .as_ref()
            .map_or(0, EnvironmentBuffers::uploaded_bytes);
        self.frame.environment = buffers;
        Ok(written)
    }

    fn combined_lights(lights: &[Light], cloud: &Option<LightCloud>) -> Vec<Light> {
        let mut all = lights.to_vec();
        if let Some(cloud) = cloud {
            all.extend(cloud.lights());
        }
        all
    }
}

/// The error of an edit to a renderer without an uploaded scene.
fn no_scene() -> RendererError {
    RendererError::InvalidParameter("no scene uploaded".into())
}
