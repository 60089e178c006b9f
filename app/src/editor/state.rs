//! The editor's document state: the scene being edited, where it lives on
//! disk, what is selected, and the queue of renderer edits the panels
//! produce. Panels mutate the scene through [`EditorState`] so the
//! renderer sees exactly one [`Edit`] per change.

use std::path::PathBuf;

use ubershade_renderer::Edit;
use ubershade_renderer::scene::{Material, OrbitCamera, Scene, TextureId, TextureImage};
use ubershade_renderer::tangents::{self, TangentMethod};

/// What the inspector shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Selection {
    #[default]
    None,
    /// An object (index into `scene.objects`); the inspector shows its material.
    Object(usize),
    /// A material (index into `scene.materials`).
    Material(usize),
    /// An explicit light (index into `scene.lights`).
    Light(usize),
    /// The light cloud settings.
    LightCloud,
    Camera,
}

/// A short message shown at the bottom right for a few seconds.
#[derive(Clone, Debug)]
pub struct Toast {
    pub text: String,
    pub is_error: bool,
    pub shown_at: f64,
}

/// The editor's document.
pub struct EditorState {
    pub scene: Scene,
    /// The `.ron` file the scene was loaded from or saved to.
    pub scene_path: Option<PathBuf>,
    /// Unsaved changes since the last load or save.
    pub dirty: bool,
    pub selection: Selection,
    /// The camera as loaded (Reset camera returns to it).
    pub home_camera: OrbitCamera,
    /// Renderer edits not yet applied.
    pub pending_edits: Vec<Edit>,
    /// The whole scene must be re-uploaded (after a load).
    pub needs_upload: bool,
    pub toasts: Vec<Toast>,
    /// Recently opened files, newest first.
    pub recent: Vec<PathBuf>,
    /// The tangent method of each mesh (loaders use the seed's).
    pub tangent_methods: Vec<TangentMethod>,
}

/// How many recent files are kept.
pub const RECENT_LIMIT: usize = 8;

impl EditorState {
    pub fn new(scene: Scene) -> Self {
        EditorState {
            home_camera: scene.camera,
            scene,
            scene_path: None,
            dirty: false,
            selection: Selection::None,
            pending_edits: Vec::new(),
            needs_upload: true,
            toasts: Vec::new(),
            recent: Vec::new(),
            tangent_methods: Vec::new(),
        }
    }

    /// Replaces the document (after a successful load).
    pub fn replace_scene(&mut self, scene: Scene, path: Option<PathBuf>) {
        self.home_camera = scene.camera;
        self.scene = scene;
        self.scene_path = path;
        self.dirty = false;
        self.selection = Selection::None;
        self.pending_edits.clear();
        self.needs_upload = true;
        self.tangent_methods.clear();
    }

    /// The tangent method of mesh `mesh`.
    pub fn tangent_method(&self, mesh: usize) -> TangentMethod {
        self.tangent_methods
            .get(mesh)
            .copied()
            .unwrap_or(TangentMethod::Seed)
    }

    /// Recomputes mesh `mesh`'s tangents with `method` and queues the
    /// stream rewrite. Errors name the mesh and the cause.
    pub fn set_tangent_method(&mut self, mesh: usize, method: TangentMethod) -> Result<(), String> {
        let Some(current) = self.scene.meshes.get(mesh) else {
            return Err(format!("no mesh {mesh}"));
        };
        let mut updated = current.clone();
        tangents::compute(&mut updated, method).map_err(|e| e.to_string())?;
        self.pending_edits.push(Edit::MeshTangents {
            mesh,
            tangents: updated.tangents.clone(),
            flags: updated.tangent_flags.clone(),
        });
        self.scene.meshes[mesh] = updated;
        if self.tangent_methods.len() <= mesh {
            self.tangent_methods.resize(mesh + 1, TangentMethod::Seed);
        }
        self.tangent_methods[mesh] = method;
        Ok(())
    }

    /// Writes material `index` and queues its renderer edit.
    pub fn set_material(&mut self, index: usize, material: Material) {
        if let Some(slot) = self.scene.materials.get_mut(index)
            && *slot != material
        {
            *slot = material.clone();
            self.pending_edits.push(Edit::Material {
                index,
                material: Box::new(material),
            });
            self.dirty = true;
        }
    }

    /// Adds a decoded texture to the scene, queues its upload
    /// (`Edit::Texture`) and returns its id (the next free one).
    pub fn add_texture(&mut self, image: TextureImage) -> TextureId {
        let id = self.scene.textures.len();
        self.scene.textures.push(image.clone());
        self.pending_edits.push(Edit::Texture { id, image });
        self.dirty = true;
        id
    }

    /// Queues the lights (explicit and cloud) after a change.
    pub fn lights_changed(&mut self) {
        self.pending_edits
            .push(Edit::Lights(self.scene.lights.clone()));
        self.pending_edits
            .push(Edit::LightCloud(self.scene.light_cloud));
        self.dirty = true;
    }

    /// The material the selection refers to, if any.
    pub fn selected_material(&self) -> Option<usize> {
        match self.selection {
            Selection::Object(o) => self.scene.objects.get(o).map(|o| o.material),
            Selection::Material(m) if m < self.scene.materials.len() => Some(m),
            _ => None,
        }
    }

    /// Remembers a file in the recent list.
    pub fn remember(&mut self, path: PathBuf) {
        self.recent.retain(|p| *p != path);
        self.recent.insert(0, path);
        self.recent.truncate(RECENT_LIMIT);
    }

    /// Shows a toast.
    pub fn toast(&mut self, now: f64, text: impl Into<String>, is_error: bool) {
        self.toasts.push(Toast {
            text: text.into(),
            is_error,
            shown_at: now,
        });
    }
}
