//! The one list of [`Scene`]'s fields ([`SCENE_FIELDS`]): for each, whether
//! the scene file saves it, the editor's history undoes it and the renderer
//! uploads it, and, where one of them does not, why. The list is checked
//! against the struct by construction: `every_field_is_listed` builds a
//! `Scene` without `..` from the same rows, so a field added to `Scene` and
//! not here fails to compile, naming it. Each "yes" is
//! checked by a test that changes the field ([`SceneField::change`]) and
//! looks for the change on the other side, naming the field when it is
//! lost: the scene file's round trip (`tests/save.rs`), undo and
//! redo (the editor's `history` tests) and the rendered image
//! (`tests/integration/scene_fields.rs`).

use super::{Light, Scene};

/// Whether the scene file keeps a field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Saved {
    /// Written and read back as it is.
    Yes,
    /// Rebuilt on load from what another field keeps (the reason says which).
    Through(&'static str),
    /// Not written (the reason says why).
    No(&'static str),
}

/// Whether a step of the editor's history holds a field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Undoable {
    Yes,
    No(&'static str),
}

/// Whether the renderer takes a field when a scene is uploaded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Uploaded {
    Yes,
    No(&'static str),
}

/// One field of [`Scene`] and how each side treats it.
#[derive(Clone, Copy, Debug)]
pub struct SceneField {
    pub name: &'static str,
    pub saved: Saved,
    pub undoable: Undoable,
    pub uploaded: Uploaded,
    /// Changes the field of a scene the way a user could, so that each side
    /// that claims it must see the change (the scene needs at least one
    /// material, object and light; material-test has them).
    pub change: fn(&mut Scene),
    /// The field's value as text, for comparing two scenes field by field.
    pub text: fn(&Scene) -> String,
}

macro_rules! scene_fields {
    ($( $field:ident: $saved:expr, $undoable:expr, $uploaded:expr, $change:expr; )*) => {
        /// Every field of [`Scene`], in declaration order (see the module docs).
        pub const SCENE_FIELDS: &[SceneField] = &[$(
            SceneField {
                name: stringify!($field),
                saved: $saved,
                undoable: $undoable,
                uploaded: $uploaded,
                change: $change,
                text: |scene| format!("{:?}", scene.$field),
            },
        )*];

        /// Compiles only while [`SCENE_FIELDS`] names every field of
        /// [`Scene`]: the literal has no `..`, so a field added to `Scene`
        /// and not listed is "missing field `…` in initializer of `Scene`".
        #[allow(dead_code)]
        fn every_field_is_listed() -> Scene {
            Scene { $( $field: Default::default(), )* }
        }
    };
}

const NOT_EDITED: &str = "the editor has no control for it; a file or the command line sets it";
const PER_FRAME: &str = "passed to every frame (render's camera and view), not uploaded";
const NOT_DOCUMENT: &str =
    "the camera and the view are not part of the document (undo.md: navigation is not undone)";

scene_fields! {
    name: Saved::Yes, Undoable::No(NOT_EDITED), Uploaded::No("a label: nothing draws it"),
        |s| s.name.push_str(" (changed)");
    meshes: Saved::Through("each mesh is rebuilt from its mesh_sources entry"),
        Undoable::No("opening a model starts a new history; a step holds each mesh's tangent method"),
        Uploaded::Yes,
        |s| if let Some(mesh) = s.meshes.first_mut() {
            for p in &mut mesh.positions {
                p.y += 0.25;
            }
        };
    mesh_sources: Saved::Yes, Undoable::No("changes only with meshes"),
        Uploaded::No("where the meshes came from; the meshes are uploaded"),
        |s| if let Some(source) = s.mesh_sources.first_mut() {
            *source = crate::scene::MeshSource::Sphere { radius: 0.5, segments: 12, rings: 6 };
        };
    materials: Saved::Yes, Undoable::Yes, Uploaded::Yes,
        |s| if let Some(m) = s.materials.first_mut() {
            m.diffuse = [0.9, 0.1, 0.1];
            m.model = crate::scene::MaterialModel::Lambertian;
        };
    textures: Saved::Through("each texture is loaded again from its material's path"),
        Undoable::No("a loaded texture stays; a step holds the ids its materials point at"),
        Uploaded::Yes,
        |s| if let Some(t) = s.textures.first_mut() {
            for byte in &mut t.rgba8 {
                *byte = 255 - *byte;
            }
        };
    objects: Saved::Yes, Undoable::Yes, Uploaded::Yes,
        |s| if let Some(o) = s.objects.first_mut() {
            o.transform = glam::Mat4::from_translation(glam::Vec3::new(0.0, 0.4, 0.0)) * o.transform;
        };
    lights: Saved::Yes, Undoable::Yes, Uploaded::Yes,
        |s| s.lights.push(Light {
            position: glam::Vec3::new(0.0, 0.5, 3.0),
            intensity: 4.0 * s.lights.first().map_or(1.0, |l| l.intensity),
            ..s.lights.first().copied().unwrap_or_default()
        });
    light_cloud: Saved::Yes, Undoable::Yes, Uploaded::Yes,
        |s| s.light_cloud = Some(crate::scene::LightCloud { count: 5, ..Default::default() });
    camera: Saved::Yes, Undoable::No(NOT_DOCUMENT), Uploaded::No(PER_FRAME),
        |s| s.camera.distance *= 1.5;
    ambient: Saved::Yes, Undoable::Yes, Uploaded::Yes,
        |s| s.ambient = [0.4, 0.3, 0.2];
    background: Saved::Yes, Undoable::No(NOT_EDITED), Uploaded::Yes,
        |s| s.background = [0.7, 0.1, 0.4];
    environment: Saved::Yes, Undoable::Yes, Uploaded::Yes,
        |s| s.environment = Some(crate::environment::Environment::white_furnace());
    view: Saved::Yes, Undoable::No(NOT_DOCUMENT), Uploaded::No(PER_FRAME),
        |s| s.view.exposure *= 2.0;
}

/// The field of `SCENE_FIELDS` named `name`.
pub fn scene_field(name: &str) -> Option<&'static SceneField> {
    SCENE_FIELDS.iter().find(|f| f.name == name)
}
