//! Triangle meshes as the renderer consumes them: flat vertex streams plus a
//! triangle index list, and the per-vertex tangent frame derived from them.

use glam::{Vec2, Vec3, Vec4};

/// One indexed triangle mesh in object space.
///
/// Every vertex stream has exactly `positions.len()` entries. `indices` holds
/// three entries per triangle, each `< positions.len()`.
#[derive(Clone, Debug, Default)]
pub struct MeshData {
    /// Human-readable name (OBJ object/group name or primitive name).
    pub name: String,
    pub positions: Vec<Vec3>,
    /// Unit vertex normals (generated smooth normals when the source has none).
    pub normals: Vec<Vec3>,
    /// Texture coordinates; all zero when [`MeshData::has_uvs`] is false.
    pub uvs: Vec<Vec2>,
    /// Whether the source provided texture coordinates.
    pub has_uvs: bool,
    /// Unit tangent in xyz, handedness `w = sign(dot(cross(N, T), B))` (±1).
    pub tangents: Vec<Vec4>,
    /// `true` where the vertex had no usable tangent and got a fallback frame.
    pub tangent_flags: Vec<bool>,
    /// Triangle list, counter-clockwise front faces.
    pub indices: Vec<u32>,
}

impl MeshData {
    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Number of vertices whose tangent is a fallback (see [`crate::tangents`]).
    pub fn flagged_tangent_count(&self) -> usize {
        self.tangent_flags.iter().filter(|f| **f).count()
    }

    /// Axis-aligned bounds `(min, max)`; `None` for an empty mesh.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let first = *self.positions.first()?;
        Some(
            self.positions
                .iter()
                .fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p))),
        )
    }
}
