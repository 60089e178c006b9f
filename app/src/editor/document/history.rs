//! Undo and redo (DESIGN.md §3.9): the history of the document.
//!
//! The document is what a scene file keeps of the user's work, less the
//! camera and the view ([`Document`]): materials, objects, lights, the
//! light cloud, ambient, the environment and each mesh's tangent method.
//! Each step of the history holds the whole document as it was after the
//! step, sharing everything it did not change with the step before it
//! (`Arc`s: a slider step costs one material, a light step one light list,
//! an object edit one chunk of the object list: [`ObjectChunks`]).
//! Texture images are never part of a step: a texture is appended to the
//! scene when it is loaded and stays there, and a step holds only the ids
//! its materials point at.
//!
//! Steps are not written by the panels: once per frame the editor compares
//! the document with the history's current step ([`History::record`]) and,
//! when it differs and no interaction is in progress (no pointer button
//! held, no text field focused), records one step labelled from the
//! difference. So a drag is one step, committed on release, and every way
//! the document can change is covered. Undo, redo and jumps go back through
//! the renderer's `Edit` queue ([`super::state::EditorState::restore`]):
//! only what differs between the two documents is re-sent.

use std::collections::HashSet;
use std::sync::Arc;

use ubershade_renderer::environment::Environment;
use ubershade_renderer::scene::{Light, LightCloud, Material, Param, Scene, SceneObject};
use ubershade_renderer::tangents::TangentMethod;

use crate::editor::document::object_chunks::ObjectChunks;

/// The most steps the history keeps (the oldest are dropped first). The
/// memory a step takes is measured in `docs/undo.md`.
pub const HISTORY_LIMIT: usize = 500;

/// The undoable part of the scene (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Document {
    pub materials: Vec<Arc<Material>>,
    pub objects: ObjectChunks,
    pub lights: Arc<Vec<Light>>,
    pub light_cloud: Option<LightCloud>,
    pub ambient: [f32; 3],
    pub environment: Option<Arc<Environment>>,
    /// One per mesh.
    pub tangent_methods: Vec<TangentMethod>,
}

impl Document {
    /// The document of `scene`, sharing with `previous` whatever is equal.
    pub fn of(scene: &Scene, methods: &[TangentMethod], previous: Option<&Document>) -> Self {
        let materials = scene
            .materials
            .iter()
            .enumerate()
            .map(
                |(i, material)| match previous.and_then(|p| p.materials.get(i)) {
                    Some(shared) if **shared == *material => shared.clone(),
                    _ => Arc::new(material.clone()),
                },
            )
            .collect();
        fn share<T: Clone + PartialEq>(value: &T, previous: Option<&Arc<T>>) -> Arc<T> {
            match previous {
                Some(shared) if **shared == *value => shared.clone(),
                _ => Arc::new(value.clone()),
            }
        }
        Document {
            materials,
            objects: ObjectChunks::of(&scene.objects, previous.map(|p| &p.objects)),
            lights: share(&scene.lights, previous.map(|p| &p.lights)),
            light_cloud: scene.light_cloud,
            ambient: scene.ambient,
            environment: scene.environment.as_ref().map(|environment| {
                share(environment, previous.and_then(|p| p.environment.as_ref()))
            }),
            tangent_methods: tangent_methods(scene, methods),
        }
    }

    /// Whether `scene` (with the meshes' tangent `methods`) is this
    /// document, compared field by field without copying anything.
    pub fn matches(&self, scene: &Scene, methods: &[TangentMethod]) -> bool {
        self.materials.len() == scene.materials.len()
            && self
                .materials
                .iter()
                .zip(&scene.materials)
                .all(|(a, b)| **a == *b)
            && self.objects.matches(&scene.objects)
            && *self.lights == scene.lights
            && self.light_cloud == scene.light_cloud
            && self.ambient == scene.ambient
            && self.environment.as_deref() == scene.environment.as_ref()
            && self.tangent_methods.len() == scene.meshes.len()
            && (0..scene.meshes.len())
                .all(|i| self.tangent_methods[i] == methods.get(i).copied().unwrap_or_default())
    }
}

/// Each mesh's tangent method (`methods` may be shorter: the rest are the
/// loaders' default).
fn tangent_methods(scene: &Scene, methods: &[TangentMethod]) -> Vec<TangentMethod> {
    (0..scene.meshes.len())
        .map(|i| methods.get(i).copied().unwrap_or_default())
        .collect()
}

/// One step: what it did, and the document after it.
#[derive(Clone, Debug)]
pub struct Step {
    pub label: String,
    pub document: Document,
}

/// The list of steps and where the document is in it.
#[derive(Clone, Debug)]
pub struct History {
    /// Step 0 is the document as opened.
    steps: Vec<Step>,
    /// The step the document is at.
    position: usize,
    /// The step that was last saved (or opened from its file), if it is
    /// still in the list.
    saved: Option<usize>,
}

impl History {
    /// A history whose only step is `scene` as opened (and saved, when
    /// `saved`: a scene from a file, not a recovered one).
    pub fn new(scene: &Scene, methods: &[TangentMethod], saved: bool) -> Self {
        History {
            steps: vec![Step {
                label: format!("Open {}", scene.name),
                document: Document::of(scene, methods, None),
            }],
            position: 0,
            saved: saved.then_some(0),
        }
    }

    pub fn steps(&self) -> &[Step] {
        &self.steps
    }

    /// The step the document is at.
    pub fn position(&self) -> usize {
        self.position
    }

    /// The document of the current step.
    pub fn current(&self) -> &Document {
        &self.steps[self.position].document
    }

    /// Records the document as a new step if it differs from the current
    /// one (dropping the steps that were undone). Returns the new step's
    /// label.
    pub fn record(&mut self, scene: &Scene, methods: &[TangentMethod]) -> Option<&str> {
        if self.current().matches(scene, methods) {
            return None;
        }
        let document = Document::of(scene, methods, Some(self.current()));
        let label = describe_change(self.current(), &document, scene);
        self.steps.truncate(self.position + 1);
        if self.saved.is_some_and(|saved| saved > self.position) {
            self.saved = None;
        }
        self.steps.push(Step { label, document });
        if self.steps.len() > HISTORY_LIMIT {
            self.steps.remove(0);
            self.saved = self.saved.and_then(|s| s.checked_sub(1));
        }
        self.position = self.steps.len() - 1;
        Some(&self.steps[self.position].label)
    }

    /// What undo would undo.
    pub fn undo_label(&self) -> Option<&str> {
        (self.position > 0).then(|| self.steps[self.position].label.as_str())
    }

    /// What redo would redo.
    pub fn redo_label(&self) -> Option<&str> {
        self.steps.get(self.position + 1).map(|s| s.label.as_str())
    }

    /// Moves to step `position` and returns its document (`None` when out
    /// of the list).
    pub fn jump(&mut self, position: usize) -> Option<Document> {
        let step = self.steps.get(position)?;
        self.position = position;
        Some(step.document.clone())
    }

    /// Whether the document is at the saved step.
    pub fn at_saved(&self) -> bool {
        self.saved == Some(self.position)
    }

    /// The current step was just saved (`saved`), or is known to differ
    /// from every file (a recovered scene).
    pub fn mark_saved(&mut self, saved: bool) {
        self.saved = saved.then_some(self.position);
    }

    /// Heap bytes the steps hold, each shared part counted once.
    pub fn memory_bytes(&self) -> usize {
        let mut seen = HashSet::new();
        let mut bytes = 0;
        for step in &self.steps {
            let document = &step.document;
            bytes += step.label.capacity()
                + document.materials.capacity() * size_of::<Arc<Material>>()
                + document.tangent_methods.capacity() * size_of::<TangentMethod>();
            for material in &document.materials {
                if seen.insert(Arc::as_ptr(material) as usize) {
                    bytes += size_of::<Material>() + material.name.capacity();
                }
            }
            bytes += document.objects.heap_bytes(&mut seen);
            if seen.insert(Arc::as_ptr(&document.lights) as usize) {
                bytes += document.lights.capacity() * size_of::<Light>();
            }
            if let Some(environment) = &document.environment
                && seen.insert(Arc::as_ptr(environment) as usize)
            {
                bytes += size_of::<Environment>();
            }
        }
        bytes
    }
}

/// A short label of what changed from `before` to `after` ("blue satin:
/// alpha_x", "Add light", "Environment settings").
pub fn describe_change(before: &Document, after: &Document, scene: &Scene) -> String {
    let mut parts = Vec::new();
    let changed: Vec<usize> = (0..after.materials.len())
        .filter(|&i| before.materials.get(i) != after.materials.get(i))
        .collect();
    match changed.as_slice() {
        [] => {}
        [index] => match before.materials.get(*index) {
            Some(old) => parts.push(describe_material_change(old, &after.materials[*index])),
            None => parts.push(format!("Add material {}", after.materials[*index].name)),
        },
        many => parts.push(format!("Edit {} materials", many.len())),
    }
    if before.objects != after.objects {
        let moved: Vec<&SceneObject> = after
            .objects
            .iter()
            .zip(before.objects.iter())
            .filter(|(a, b)| a != b)
            .map(|(a, _)| a)
            .collect();
        parts.push(match moved.as_slice() {
            [object] => format!("Move {}", object.name),
            _ => "Edit objects".to_owned(),
        });
    }
    if before.lights != after.lights {
        let (old, new) = (before.lights.len(), after.lights.len());
        parts.push(if new > old {
            "Add light".to_owned()
        } else if new < old {
            "Remove light".to_owned()
        } else {
            let index = (0..new)
                .find(|&i| before.lights[i] != after.lights[i])
                .unwrap_or(0);
            format!("Edit light {}", index + 1)
        });
    }
    if before.light_cloud != after.light_cloud {
        parts.push(match (before.light_cloud, after.light_cloud) {
            (Some(a), Some(b)) if LightCloud { spin: a.spin, ..b } == a => {
                "Spin the light cloud".to_owned()
            }
            _ => "Edit the light cloud".to_owned(),
        });
    }
    if before.ambient != after.ambient {
        parts.push("Ambient".to_owned());
    }
    if before.environment != after.environment {
        parts.push(
            match (before.environment.as_deref(), after.environment.as_deref()) {
                (None, Some(_)) => "Add the environment",
                (Some(_), None) => "Remove the environment",
                (Some(a), Some(b)) if a.source != b.source => "Environment source",
                _ => "Environment settings",
            }
            .to_owned(),
        );
    }
    for (mesh, (a, b)) in before
        .tangent_methods
        .iter()
        .zip(&after.tangent_methods)
        .enumerate()
    {
        if a != b {
            let name = scene.meshes.get(mesh).map_or("mesh", |m| m.name.as_str());
            parts.push(format!("Tangents of {name}: {}", b.name()));
        }
    }
    if parts.is_empty() {
        "Edit".to_owned()
    } else {
        parts.join(", ")
    }
}

/// "name: alpha_x, alpha_y", "name: model Anisotropic Ward", "Rename a → b".
fn describe_material_change(before: &Material, after: &Material) -> String {
    if before.name != after.name {
        let renamed = Material {
            name: after.name.clone(),
            ..before.clone()
        };
        return if renamed == *after {
            format!("Rename {} → {}", before.name, after.name)
        } else {
            // A paste or a library material applied.
            format!("Replace {} with {}", before.name, after.name)
        };
    }
    let name = &after.name;
    if before.model != after.model {
        return format!("{name}: model {}", after.model.display_name());
    }
    let mut what: Vec<&str> = Param::ALL
        .into_iter()
        .filter(|&p| before.get(p) != after.get(p))
        .map(|p| p.spec().name)
        .collect();
    if before.variant != after.variant {
        what.push("Ward variant");
    }
    if before.multiscatter != after.multiscatter {
        what.push("multiple-scattering compensation");
    }
    if before.textures != after.textures {
        what.push("texture");
    }
    if before.scales != after.scales {
        what.push("texture scale");
    }
    format!("{name}: {}", what.join(", "))
}
