//! The editor's document state: the scene being edited, where it lives on
//! disk, what is selected, and the queue of renderer edits the panels
//! produce. Panels mutate the scene through [`EditorState`] so the
//! renderer sees exactly one [`Edit`] per change.

use std::path::PathBuf;

use ubershade_renderer::Edit;
use ubershade_renderer::environment::{Environment, EnvironmentMap};
use ubershade_renderer::loading::TextureLimits;
use ubershade_renderer::scene::{Material, OrbitCamera, Scene, TextureId, TextureImage};
use ubershade_renderer::tangents::{self, TangentMethod};

use crate::editor::document::history::{Document, History};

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
    /// Undo / redo of the document ([`EditorState::record_step`]).
    pub history: History,
    /// When the load of the scene now shown started, until its first frame
    /// (the viewport then reports the time between).
    pub first_frame_clock: Option<std::time::Instant>,
}

/// How many recent files are kept.
pub const RECENT_LIMIT: usize = 8;

impl EditorState {
    pub fn new(scene: Scene) -> Self {
        EditorState {
            home_camera: scene.camera,
            history: History::new(&scene, &[], true),
            scene,
            scene_path: None,
            dirty: false,
            selection: Selection::None,
            pending_edits: Vec::new(),
            needs_upload: true,
            toasts: Vec::new(),
            recent: Vec::new(),
            tangent_methods: Vec::new(),
            first_frame_clock: None,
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
        self.history = History::new(&self.scene, &[], true);
    }

    /// Records the document as one undo step if it changed since the
    /// current step, unless an interaction is still in progress (a drag
    /// commits on release). Called once per frame, after the panels.
    pub fn record_step(&mut self, interacting: bool) {
        if !interacting {
            self.history.record(&self.scene, &self.tangent_methods);
        }
    }

    /// The document was saved (or recovered, `saved = false`): the unsaved
    /// flag follows the history from here.
    pub fn mark_saved(&mut self, saved: bool) {
        self.record_step(false);
        self.history.mark_saved(saved);
        self.dirty = !saved;
    }

    /// Undoes the last step (a change not recorded yet is recorded first).
    pub fn undo(&mut self, now: f64) {
        self.record_step(false);
        if let Some(position) = self.history.position().checked_sub(1) {
            self.jump_to(position, now);
        }
    }

    /// Redoes the next step.
    pub fn redo(&mut self, now: f64) {
        self.record_step(false);
        self.jump_to(self.history.position() + 1, now);
    }

    /// Moves the document to history step `position` (History window).
    pub fn jump_to(&mut self, position: usize, now: f64) {
        self.record_step(false);
        if let Some(document) = self.history.jump(position) {
            self.restore(&document, now);
            self.dirty = !self.history.at_saved();
        }
    }

    /// Makes the scene `document`, queueing an edit for each part that
    /// differs (so an undo of a value edit rewrites one table entry).
    fn restore(&mut self, document: &Document, now: f64) {
        let current = Document::of(&self.scene, &self.tangent_methods, Some(document));
        let scene = &mut self.scene;
        for (index, material) in document.materials.iter().enumerate() {
            if current.materials.get(index) != Some(material)
                && let Some(slot) = scene.materials.get_mut(index)
            {
                *slot = (**material).clone();
                self.pending_edits.push(Edit::Material {
                    index,
                    material: Box::new(slot.clone()),
                });
            }
        }
        if current.objects != document.objects {
            let same_shape = scene.objects.len() == document.objects.len()
                && scene
                    .objects
                    .iter()
                    .zip(document.objects.iter())
                    .all(|(a, b)| a.mesh == b.mesh && a.material == b.material);
            for (object, (now_at, then)) in scene
                .objects
                .iter()
                .zip(document.objects.iter())
                .enumerate()
            {
                if now_at.transform != then.transform {
                    self.pending_edits.push(Edit::Transform {
                        object,
                        transform: then.transform,
                    });
                }
            }
            document.objects.restore_into(&mut scene.objects);
            // Only transforms have an edit; anything else is a re-upload.
            self.needs_upload |= !same_shape;
        }
        if current.lights != document.lights || current.light_cloud != document.light_cloud {
            scene.lights = (*document.lights).clone();
            scene.light_cloud = document.light_cloud;
            self.pending_edits.push(Edit::Lights(scene.lights.clone()));
            self.pending_edits.push(Edit::LightCloud(scene.light_cloud));
        }
        if current.ambient != document.ambient {
            scene.ambient = document.ambient;
            self.pending_edits.push(Edit::Ambient(scene.ambient));
        }
        if current.environment != document.environment {
            self.restore_environment(document, now);
        }
        for (mesh, &method) in document.tangent_methods.iter().enumerate() {
            if current.tangent_methods.get(mesh) != Some(&method)
                && let Err(e) = self.set_tangent_method(mesh, method)
            {
                self.toast(now, e, true);
            }
        }
    }

    /// Loads `environment`'s radiance map; warnings are toasts, and so is a
    /// failure (the error names the file and the cause; then `None`).
    pub fn load_environment_map(
        &mut self,
        environment: &Environment,
        now: f64,
    ) -> Option<EnvironmentMap> {
        let mut warnings = Vec::new();
        match EnvironmentMap::from_source(
            &environment.source,
            &TextureLimits::default(),
            &mut warnings,
        ) {
            Ok(map) => {
                for warning in warnings {
                    self.toast(now, warning, false);
                }
                Some(map)
            }
            Err(error) => {
                self.toast(now, error.to_string(), true);
                None
            }
        }
    }

    /// The environment part of [`EditorState::restore`]: settings alone are
    /// an edit without upload; another source is loaded again from its
    /// source (steps keep no radiance maps), and a source that no longer
    /// loads is a toast.
    fn restore_environment(&mut self, document: &Document, now: f64) {
        let target = document.environment.as_deref().cloned();
        let same_source = match (&self.scene.environment, &target) {
            (Some(a), Some(b)) => a.source == b.source,
            _ => false,
        };
        let edit = match target.clone() {
            None => Edit::Environment(None),
            Some(environment) if same_source => Edit::EnvironmentSettings(Box::new(environment)),
            Some(environment) => match self.load_environment_map(&environment, now) {
                Some(map) => Edit::Environment(Some(Box::new((environment, map)))),
                None => return,
            },
        };
        self.scene.environment = target;
        self.pending_edits.push(edit);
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
