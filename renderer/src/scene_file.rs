//! The RON scene format: meshes (primitives or OBJ meshes), materials with
//! texture paths, objects, lights, camera and view settings. The built-in
//! scenes are files of this format too (`assets/scenes/*.ron`).
//!
//! Texture references are `"builtin:NAME"` (see [`crate::procedural`]) or a
//! path relative to the scene file's folder.
//!
//! Loading is here; saving ([`SceneFile::from_scene`], [`save_scene`]) is in
//! `scene_file/save.rs`.

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use glam::{EulerRot, Mat4, Quat, Vec3};
use serde::{Deserialize, Serialize};

use crate::error::{RendererError, Result};
use crate::impl_param_access;
use crate::loading::{self, TextureLimits};
use crate::material_models::Param;
use crate::primitives;
use crate::scene::MAX_LIGHTS;
use crate::scene::{
    Light, LightCloud, Material, MaterialModel, MeshData, OrbitCamera, Scene, SceneObject,
    ViewSettings, WardVariant,
};
use crate::tangents;

pub use crate::scene::MeshSource;

mod references;
mod save;
use references::{TextureTable, resolve_environment, texture_in_scene};
pub use save::{relative_path, save_scene, write_atomic};

/// Texture paths of a material's slots, keyed by the parameter that owns
/// each slot ([`Param::texture_slots`]); in RON a struct of options,
/// `textures: (diffuse: Some("builtin:checker"), alpha_x: Some("a.png"))`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TextureFiles {
    slots: BTreeMap<Param, String>,
}

impl TextureFiles {
    /// The path of `param`'s slot.
    pub fn get(&self, param: Param) -> Option<&String> {
        self.slots.get(&param.spec().texture)
    }

    /// Sets (or clears) the path of `param`'s slot.
    pub fn set(&mut self, param: Param, path: Option<String>) {
        let slot = param.spec().texture;
        match path {
            Some(path) => self.slots.insert(slot, path),
            None => self.slots.remove(&slot),
        };
    }
}

/// The slot names of [`TextureFiles`] (the texture-owning parameters).
fn texture_slot_names() -> &'static [&'static str] {
    static NAMES: OnceLock<Vec<&'static str>> = OnceLock::new();
    NAMES.get_or_init(|| Param::texture_slots().map(Param::name).collect())
}

impl Serialize for TextureFiles {
    fn serialize<S: serde::Serializer>(
        &self,
        serializer: S,
    ) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let names = texture_slot_names();
        let mut out = serializer.serialize_struct("TextureFiles", names.len())?;
        for slot in Param::texture_slots() {
            out.serialize_field(slot.name(), &self.slots.get(&slot))?;
        }
        out.end()
    }
}

impl<'de> Deserialize<'de> for TextureFiles {
    fn deserialize<D: serde::Deserializer<'de>>(
        deserializer: D,
    ) -> std::result::Result<Self, D::Error> {
        struct SlotsVisitor;
        impl<'de> serde::de::Visitor<'de> for SlotsVisitor {
            type Value = TextureFiles;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                write!(f, "texture slots ({})", texture_slot_names().join(", "))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> std::result::Result<TextureFiles, A::Error> {
                let mut files = TextureFiles::default();
                while let Some(key) = map.next_key::<String>()? {
                    let slot = Param::from_name(&key)
                        .filter(|p| p.spec().texture == *p)
                        .ok_or_else(|| {
                            serde::de::Error::unknown_field(&key, texture_slot_names())
                        })?;
                    let path: Option<String> = map.next_value()?;
                    files.set(slot, path);
                }
                Ok(files)
            }
        }
        deserializer.deserialize_struct("TextureFiles", texture_slot_names(), SlotsVisitor)
    }
}

/// `skip_serializing_if` of the flags a scene file writes only when set.
fn is_false(value: &bool) -> bool {
    !*value
}

macro_rules! define_material_file {
    ([] $( { $variant:ident, $field:ident, $kind:ident, $spec:expr } ),* $(,)?) => {
        /// A material as written in a scene file: one field per row of the
        /// material-model table. Missing fields take the defaults of
        /// [`Material::default`]; scales default per slot (exponent, n: 255).
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        #[serde(default)]
        pub struct MaterialFile {
            pub name: String,
            pub model: MaterialModel,
            $( pub $field: $crate::param_field_type!($kind, f32), )*
            pub variant: WardVariant,
            /// GGX's multiple-scattering compensation (off unless written).
            #[serde(skip_serializing_if = "is_false")]
            pub multiscatter: bool,
            pub textures: TextureFiles,
            /// Scale per texture slot name (`exponent`, `m`, `n`, `alpha`, …).
            pub scales: HashMap<String, f32>,
        }

        impl Default for MaterialFile {
            fn default() -> Self {
                let m = Material::default();
                MaterialFile {
                    name: m.name,
                    model: m.model,
                    $( $field: m.$field, )*
                    variant: m.variant,
                    multiscatter: m.multiscatter,
                    textures: TextureFiles::default(),
                    scales: HashMap::new(),
                }
            }
        }
    };
}

crate::for_each_param!(define_material_file);
crate::for_each_param!(impl_param_access(MaterialFile, f32));

/// An object: mesh and material indices plus a transform.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ObjectFile {
    pub name: String,
    pub mesh: usize,
    pub material: usize,
    pub translation: [f32; 3],
    /// Euler angles in degrees, applied Y, then X, then Z.
    pub rotation_degrees: [f32; 3],
    pub scale: [f32; 3],
}

impl Default for ObjectFile {
    fn default() -> Self {
        ObjectFile {
            name: "object".into(),
            mesh: 0,
            material: 0,
            translation: [0.0; 3],
            rotation_degrees: [0.0; 3],
            scale: [1.0; 3],
        }
    }
}

impl ObjectFile {
    fn transform(&self) -> Mat4 {
        let [x, y, z] = self.rotation_degrees.map(f32::to_radians);
        Mat4::from_scale_rotation_translation(
            Vec3::from(self.scale),
            Quat::from_euler(EulerRot::YXZ, y, x, z),
            Vec3::from(self.translation),
        )
    }
}

/// A whole scene file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SceneFile {
    pub name: String,
    pub meshes: Vec<MeshSource>,
    pub materials: Vec<MaterialFile>,
    pub objects: Vec<ObjectFile>,
    pub lights: Vec<Light>,
    pub light_cloud: Option<LightCloud>,
    pub camera: OrbitCamera,
    pub ambient: [f32; 3],
    pub background: [f32; 3],
    pub environment: Option<crate::environment::Environment>,
    pub view: ViewSettings,
}

impl Default for SceneFile {
    fn default() -> Self {
        SceneFile {
            name: "scene".into(),
            meshes: Vec::new(),
            materials: Vec::new(),
            objects: Vec::new(),
            lights: Vec::new(),
            light_cloud: None,
            camera: OrbitCamera::default(),
            ambient: [0.03, 0.03, 0.035],
            background: [0.02, 0.022, 0.03],
            environment: None,
            view: ViewSettings::default(),
        }
    }
}

/// Builds a primitive mesh (tangents included).
pub fn primitive_mesh(source: &MeshSource) -> Option<MeshData> {
    let mesh = match *source {
        MeshSource::Sphere {
            radius,
            segments,
            rings,
        } => primitives::uv_sphere(radius, segments, rings),
        MeshSource::Torus {
            major,
            minor,
            segments,
            sides,
        } => primitives::torus(major, minor, segments, sides),
        MeshSource::Plane {
            size_x,
            size_z,
            subdivisions,
        } => primitives::plane(size_x, size_z, subdivisions),
        MeshSource::Cylinder {
            radius,
            height,
            segments,
        } => primitives::cylinder(radius, height, segments),
        MeshSource::Disc {
            radius,
            segments,
            rings,
        } => primitives::disc(radius, segments, rings),
        MeshSource::Cube { size } => primitives::cube(size),
        MeshSource::MirroredUvPlane { size } => primitives::mirrored_uv_quad_pair(size),
        MeshSource::Obj { .. } => return None,
    };
    Some(mesh)
}

/// Largest scene file read, in bytes.
pub const MAX_SCENE_FILE_BYTES: u64 = 64 * 1024 * 1024;
/// Most vertices all meshes of a scene file may have together (the budget of
/// one OBJ, [`loading::MAX_OBJ_VERTICES`]); building stops past it.
pub const MAX_SCENE_VERTICES: usize = loading::MAX_OBJ_VERTICES;
/// Most meshes, materials or objects a scene file may list.
pub const MAX_SCENE_MESHES: usize = 65_536;

impl SceneFile {
    /// Parses RON text; `origin` names the file in errors.
    pub fn parse(text: &str, origin: &Path) -> Result<SceneFile> {
        ron::from_str(text)
            .map_err(|e| RendererError::load(origin, format!("invalid scene file: {e}")))
    }

    /// Builds the runtime scene; relative paths resolve against `base`.
    /// Textures and OBJs load with the default [`TextureLimits`]; their
    /// warnings are dropped (see [`SceneFile::build_with`]).
    pub fn build(&self, base: &Path, origin: &Path) -> Result<Scene> {
        self.build_with(base, origin, &TextureLimits::default())
            .map(|(scene, _)| scene)
    }

    /// [`SceneFile::build`] within `limits`, with the warnings of the OBJ
    /// and texture loads (each naming its file).
    pub fn build_with(
        &self,
        base: &Path,
        origin: &Path,
        limits: &TextureLimits,
    ) -> Result<(Scene, Vec<String>)> {
        self.build_progress(base, origin, limits, &loading::LoadProgress::new())
    }

    /// [`SceneFile::build_with`], reporting the meshes built (and the OBJs'
    /// loads) to `progress`, and stopping when it is cancelled.
    pub fn build_progress(
        &self,
        base: &Path,
        origin: &Path,
        limits: &TextureLimits,
        progress: &loading::LoadProgress,
    ) -> Result<(Scene, Vec<String>)> {
        self.check_limits(origin)?;
        let mut warnings = Vec::new();
        let meshes = self.build_meshes((base, origin), limits, progress, &mut warnings)?;
        // Instances × triangles, before anything is built per object.
        let drawn = crate::scene::drawn_triangles(&meshes, self.objects.iter().map(|o| o.mesh));
        crate::scene::check_drawn_triangles(drawn).map_err(|e| RendererError::load(origin, e))?;
        let mut textures = TextureTable {
            base,
            images: Vec::new(),
            by_reference: HashMap::new(),
            limits: *limits,
            warnings: Vec::new(),
        };
        let materials = self.build_materials(&mut textures, origin)?;
        let objects = self.build_objects((meshes.len(), materials.len()), origin)?;
        warnings.append(&mut textures.warnings);
        let environment = self
            .environment
            .clone()
            .map(|e| resolve_environment(e, base, origin, limits, &mut warnings))
            .transpose()?;
        let scene = Scene {
            name: self.name.clone(),
            meshes,
            mesh_sources: self.meshes.clone(),
            materials,
            textures: textures.images,
            objects,
            lights: self.lights.clone(),
            light_cloud: self.light_cloud,
            camera: self.camera,
            ambient: self.ambient,
            background: self.background,
            environment,
            view: self.view,
        };
        Ok((scene, warnings))
    }

    /// The file's camera, and its counts against the scene limits.
    fn check_limits(&self, origin: &Path) -> Result<()> {
        self.camera
            .validate()
            .map_err(|e| RendererError::load(origin, e))?;
        if let Some(cloud) = self.light_cloud.filter(|c| c.count > MAX_LIGHTS) {
            return Err(RendererError::load(
                origin,
                format!(
                    "light_cloud.count {} exceeds the maximum of {MAX_LIGHTS}",
                    cloud.count
                ),
            ));
        }
        for (what, count) in [
            ("objects", self.objects.len()),
            ("materials", self.materials.len()),
            ("meshes", self.meshes.len()),
        ] {
            if count > MAX_SCENE_MESHES {
                return Err(RendererError::load(
                    origin,
                    format!("{count} {what}, more than the limit of {MAX_SCENE_MESHES}"),
                ));
            }
        }
        if self.lights.len() > MAX_LIGHTS as usize {
            return Err(RendererError::load(
                origin,
                format!(
                    "{} lights, more than the maximum of {MAX_LIGHTS}",
                    self.lights.len()
                ),
            ));
        }
        Ok(())
    }

    /// Every mesh source, each OBJ loaded once (with seed tangents), within
    /// the scene's vertex limit; `base` resolves relative paths, `origin`
    /// names the file in errors.
    fn build_meshes(
        &self,
        (base, origin): (&Path, &Path),
        limits: &TextureLimits,
        progress: &loading::LoadProgress,
        warnings: &mut Vec<String>,
    ) -> Result<Vec<MeshData>> {
        let mut meshes = Vec::with_capacity(self.meshes.len());
        let mut obj_cache: HashMap<PathBuf, Vec<MeshData>> = HashMap::new();
        let mut vertices = 0usize;
        for (built, source) in self.meshes.iter().enumerate() {
            progress.report(
                loading::LoadStage::MESHES,
                built as u64,
                self.meshes.len() as u64,
            );
            progress.check()?;
            let mesh = match source {
                MeshSource::Obj { path, index } => {
                    let full = base.join(path);
                    if !obj_cache.contains_key(&full) {
                        let model = loading::load_obj_progress(&full, limits, progress).map_err(
                            |e| match e {
                                RendererError::Cancelled => e,
                                e => RendererError::load(
                                    origin,
                                    format!("mesh source {path:?}: {e}"),
                                ),
                            },
                        )?;
                        warnings.extend(model.warnings);
                        let mut model_meshes = model.meshes;
                        for mesh in &mut model_meshes {
                            tangents::compute_seed(mesh);
                        }
                        obj_cache.insert(full.clone(), model_meshes);
                    }
                    obj_cache
                        .get(&full)
                        .and_then(|m| m.get(*index))
                        .cloned()
                        .ok_or_else(|| RendererError::load(&full, format!("has no mesh {index}")))?
                }
                primitive => primitive_mesh(primitive)
                    .ok_or_else(|| RendererError::load(origin, "unknown mesh source"))?,
            };
            vertices += mesh.vertex_count();
            if vertices > MAX_SCENE_VERTICES {
                return Err(RendererError::load(
                    origin,
                    format!(
                        "the scene's meshes have more than {MAX_SCENE_VERTICES} vertices, the limit"
                    ),
                ));
            }
            meshes.push(mesh);
        }
        Ok(meshes)
    }

    /// The materials, their textures resolved through `textures`.
    fn build_materials(
        &self,
        textures: &mut TextureTable<'_>,
        origin: &Path,
    ) -> Result<Vec<Material>> {
        let mut materials = Vec::with_capacity(self.materials.len());
        for file in &self.materials {
            let mut material = Material {
                name: file.name.clone(),
                model: file.model,
                variant: file.variant,
                multiscatter: file.multiscatter,
                ..Material::default()
            };
            for param in Param::ALL {
                material.set(param, file.get(param));
            }
            for slot in Param::texture_slots() {
                let reference = file.textures.get(slot).cloned();
                let texture = textures
                    .resolve(&reference)
                    .map_err(|e| texture_in_scene(origin, &reference, e))?;
                material.set_texture(slot, texture);
                if let Some(scale) = file.scales.get(slot.name()) {
                    material.set_scale(slot, *scale);
                }
            }
            materials.push(material);
        }
        Ok(materials)
    }

    /// The objects, each naming one of `meshes` meshes and `materials`
    /// materials.
    fn build_objects(
        &self,
        (meshes, materials): (usize, usize),
        origin: &Path,
    ) -> Result<Vec<SceneObject>> {
        let mut objects = Vec::with_capacity(self.objects.len());
        for object in &self.objects {
            if object.mesh >= meshes || object.material >= materials {
                return Err(RendererError::load(
                    origin,
                    format!(
                        "object {:?} names mesh {} / material {}, which do not exist",
                        object.name, object.mesh, object.material
                    ),
                ));
            }
            objects.push(SceneObject {
                name: object.name.clone(),
                mesh: object.mesh,
                material: object.material,
                transform: object.transform(),
            });
        }
        Ok(objects)
    }
}

/// Loads a `.ron` scene file with the default [`TextureLimits`]; warnings
/// are dropped (see [`load_scene_with`]).
pub fn load_scene(path: &Path) -> Result<Scene> {
    load_scene_with(path, &TextureLimits::default()).map(|(scene, _)| scene)
}

/// Loads a `.ron` scene file, its OBJs and textures within `limits`, with
/// the loads' warnings. Only a regular file of at most
/// [`MAX_SCENE_FILE_BYTES`] is read; text that is not UTF-8 is an error.
pub fn load_scene_with(path: &Path, limits: &TextureLimits) -> Result<(Scene, Vec<String>)> {
    load_scene_progress(path, limits, &loading::LoadProgress::new())
}

/// [`load_scene_with`], reporting to `progress` and stopping when it is cancelled.
pub fn load_scene_progress(
    path: &Path,
    limits: &TextureLimits,
    progress: &loading::LoadProgress,
) -> Result<(Scene, Vec<String>)> {
    let bytes = loading::read_limited(path, MAX_SCENE_FILE_BYTES)
        .map_err(|cause| RendererError::load(path, cause))?;
    let text = String::from_utf8(bytes)
        .map_err(|e| RendererError::load(path, format!("not UTF-8 text: {e}")))?;
    let base = path.parent().unwrap_or(Path::new("."));
    SceneFile::parse(&text, path)?.build_progress(base, path, limits, progress)
}
