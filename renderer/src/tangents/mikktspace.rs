//! MikkTSpace tangents through `bevy_mikktspace`: the reference the seed's
//! method is tested against, and the `--method mikktspace` of the CLI.
//!
//! MikkTSpace answers per face corner; [`compute_mikktspace`] turns that back
//! into one tangent per vertex in the mesh's own vertex order.

use bevy_mikktspace::{Geometry, TangentSpace};
use glam::{Vec2, Vec3, Vec4};

use super::{fallback_tangent, unit_normal};
use crate::error::{RendererError, Result};
use crate::scene::MeshData;

/// Corners of one vertex whose tangents differ by more than this (cosine of
/// about 0.1°) or in sign count as a disagreement (logged, see below).
const SAME_TANGENT_COS: f32 = 0.999_998_5;

/// MikkTSpace tangents, filling `mesh.tangents` and `mesh.tangent_flags` in
/// the mesh's vertex order.
///
/// Triangles with an index out of range are not passed to MikkTSpace, and
/// non-finite positions, normals or UVs are passed as zero, so the crate
/// never sees NaN. Normals are normalized before they are handed over.
///
/// When corners of one vertex get different tangents (possible where
/// MikkTSpace splits a vertex between tangent groups, e.g. a shared mirror
/// seam), the first corner in triangle order wins, so the value is one that
/// MikkTSpace really produced; the number of such vertices is logged at debug
/// level. A vertex for which no corner got a finite tangent (unreferenced, or
/// degenerate without neighbours) gets [`fallback_tangent`] and a flag.
pub fn compute_mikktspace(mesh: &mut MeshData) -> Result<()> {
    let n = mesh.vertex_count();
    let mut geometry = MeshGeometry {
        positions: (0..n).map(|i| finite3(mesh.positions[i])).collect(),
        normals: (0..n).map(|i| unit_normal(mesh, i)).collect(),
        uvs: (0..n)
            .map(|i| finite2(mesh.uvs.get(i).copied().unwrap_or(Vec2::ZERO)))
            .collect(),
        faces: mesh
            .indices
            .chunks_exact(3)
            .map(|t| [t[0] as usize, t[1] as usize, t[2] as usize])
            .filter(|t| t.iter().all(|&i| i < n))
            .collect(),
        result: vec![None; n],
        disagreements: vec![false; n],
    };
    bevy_mikktspace::generate_tangents(&mut geometry).map_err(|e| {
        RendererError::InvalidParameter(format!("mesh '{}': MikkTSpace failed: {e}", mesh.name))
    })?;

    let split = geometry.disagreements.iter().filter(|d| **d).count();
    if split > 0 {
        log::debug!(
            "mesh '{}': {split} vertices got different MikkTSpace tangents at different corners; \
             kept the first corner's",
            mesh.name
        );
    }
    mesh.tangents = Vec::with_capacity(n);
    mesh.tangent_flags = Vec::with_capacity(n);
    for (i, result) in geometry.result.iter().enumerate() {
        mesh.tangent_flags.push(result.is_none());
        mesh.tangents
            .push(result.unwrap_or_else(|| fallback_tangent(geometry.normals[i])));
    }
    Ok(())
}

/// `v`, with non-finite components replaced by zero.
fn finite3(v: Vec3) -> Vec3 {
    Vec3::select(v.is_finite_mask(), v, Vec3::ZERO)
}

/// `v`, with non-finite components replaced by zero.
fn finite2(v: Vec2) -> Vec2 {
    Vec2::select(v.is_finite_mask(), v, Vec2::ZERO)
}

/// The sanitized mesh as MikkTSpace reads it, and the per-vertex results.
struct MeshGeometry {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uvs: Vec<Vec2>,
    faces: Vec<[usize; 3]>,
    /// First usable tangent MikkTSpace wrote to each vertex.
    result: Vec<Option<Vec4>>,
    /// Whether a later corner disagreed with [`MeshGeometry::result`].
    disagreements: Vec<bool>,
}

impl MeshGeometry {
    fn vertex(&self, face: usize, vert: usize) -> usize {
        self.faces[face][vert]
    }
}

impl Geometry for MeshGeometry {
    fn num_faces(&self) -> usize {
        self.faces.len()
    }

    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }

    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.positions[self.vertex(face, vert)].to_array()
    }

    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.normals[self.vertex(face, vert)].to_array()
    }

    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.uvs[self.vertex(face, vert)].to_array()
    }

    fn set_tangent(&mut self, tangent: Option<TangentSpace>, face: usize, vert: usize) {
        let i = self.vertex(face, vert);
        let Some(encoded) = tangent.map(|t| Vec4::from_array(t.tangent_encoded())) else {
            return;
        };
        let Some(t) = encoded.truncate().try_normalize() else {
            return;
        };
        let t = t.extend(if encoded.w < 0.0 { -1.0 } else { 1.0 });
        match self.result[i] {
            None => self.result[i] = Some(t),
            Some(first) => {
                if first.w != t.w || first.truncate().dot(t.truncate()) < SAME_TANGENT_COS {
                    self.disagreements[i] = true;
                }
            }
        }
    }
}
