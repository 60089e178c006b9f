//! How a scene's objects are drawn: the plan of merged vertex streams and
//! batched draws that [`crate::gpu_scene::GpuGeometry`] uploads. CPU only,
//! so it is tested without a GPU.
//!
//! # The plan
//! - Every mesh is placed once in one set of vertex streams (the *arena*),
//!   meshes of one batch next to each other.
//! - A mesh that exactly one object uses is **merged**: its triangles join
//!   those of every other such mesh with the same material in one index
//!   segment, drawn with one draw call. Each of its vertices carries the
//!   object's index (the `object` stream), which picks the transform from
//!   the object table.
//! - A mesh that several objects use is **instanced**: one draw per
//!   (mesh, material) with one instance per object; the per-instance stream
//!   gives the object's index (its vertices' `object` entries are 0).
//! - The vertex shader's object index is `object + instance` (an instance
//!   entry of 0 for merged draws, the first entry of the instance table).
//! - So draw calls scale with materials (and instanced meshes), not with
//!   objects. The wireframe's edges are planned the same way, without
//!   materials: one merged draw for every single-use mesh.
//! - A segment whose vertices span at most [`MAX_U16_VERTICES`] stores u16
//!   indices (relative to its first vertex, the draw's base vertex); larger
//!   ones u32.
//!
//! Objects keep their own index, mesh and transform; only the drawing is
//! batched, so the outline, selection, probe and save are unchanged.

use std::collections::BTreeMap;

use crate::scene::{MeshData, SceneObject};

/// Most vertices a segment may span and still store u16 indices.
pub const MAX_U16_VERTICES: u32 = 1 << 16;

/// One `draw_indexed` over a segment of the plan's index bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IndexedDraw {
    /// Where the segment starts in [`DrawPlan::index_bytes`] (4-aligned).
    pub byte_offset: u64,
    pub index_count: u32,
    pub format: wgpu::IndexFormat,
    /// Arena vertex the segment's indices count from.
    pub base_vertex: u32,
    /// First entry of [`DrawPlan::instances`] (0 for merged draws: its entry is 0).
    pub first_instance: u32,
    pub instance_count: u32,
}

impl IndexedDraw {
    /// Bytes of the segment.
    pub fn byte_len(&self) -> u64 {
        u64::from(self.index_count) * index_size(self.format)
    }
}

/// A surface draw and the material its triangles are shaded with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SurfaceDraw {
    pub material: usize,
    pub draw: IndexedDraw,
}

/// Where a mesh sits in the arena.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MeshPlacement {
    pub base_vertex: u32,
    pub vertex_count: u32,
}

/// The merged streams' layout and every draw of a scene.
#[derive(Clone, Debug, Default)]
pub struct DrawPlan {
    /// Per scene mesh, its place in the arena.
    pub placements: Vec<MeshPlacement>,
    /// Scene meshes in arena order.
    pub arena_order: Vec<usize>,
    pub vertex_count: u32,
    /// Per arena vertex: the object of a merged mesh, else 0.
    pub object_of_vertex: Vec<u32>,
    /// Per instance: an object index; entry 0 is 0 (merged draws).
    pub instances: Vec<u32>,
    /// Every segment (surfaces, then edges), each 4-aligned.
    pub index_bytes: Vec<u8>,
    /// Surface draws, sorted by material.
    pub surfaces: Vec<SurfaceDraw>,
    /// Wireframe draws (edge lines).
    pub edges: Vec<IndexedDraw>,
    /// Triangles one frame draws (instances included).
    pub drawn_triangles: u64,
}

fn index_size(format: wgpu::IndexFormat) -> u64 {
    match format {
        wgpu::IndexFormat::Uint16 => 2,
        wgpu::IndexFormat::Uint32 => 4,
    }
}

/// Unique undirected edges of a triangle list, as a line list (sorted).
pub fn triangle_edges(indices: &[u32]) -> Vec<u32> {
    let mut edges: Vec<u64> = indices
        .chunks_exact(3)
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .map(|(a, b)| (u64::from(a.min(b)) << 32) | u64::from(a.max(b)))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    edges
        .into_iter()
        .flat_map(|e| [(e >> 32) as u32, e as u32])
        .collect()
}

/// Builds index segments into one byte vector.
struct SegmentWriter {
    bytes: Vec<u8>,
}

impl SegmentWriter {
    /// Appends a segment of `lists` (each `(indices, offset)`: the indices
    /// plus `offset` are relative to the segment's first vertex) spanning
    /// `span` vertices from arena vertex `base_vertex`.
    fn segment<'a>(
        &mut self,
        lists: impl Iterator<Item = (&'a [u32], u32)> + Clone,
        span: u32,
        base_vertex: u32,
        instances: (u32, u32),
    ) -> IndexedDraw {
        let format = if span <= MAX_U16_VERTICES {
            wgpu::IndexFormat::Uint16
        } else {
            wgpu::IndexFormat::Uint32
        };
        while !self.bytes.len().is_multiple_of(4) {
            self.bytes.push(0);
        }
        let byte_offset = self.bytes.len() as u64;
        let mut count = 0u32;
        for (indices, offset) in lists {
            count += indices.len() as u32;
            match format {
                wgpu::IndexFormat::Uint16 => {
                    for &i in indices {
                        self.bytes
                            .extend_from_slice(&((i + offset) as u16).to_le_bytes());
                    }
                }
                wgpu::IndexFormat::Uint32 => {
                    for &i in indices {
                        self.bytes.extend_from_slice(&(i + offset).to_le_bytes());
                    }
                }
            }
        }
        IndexedDraw {
            byte_offset,
            index_count: count,
            format,
            base_vertex,
            first_instance: instances.0,
            instance_count: instances.1,
        }
    }
}

/// Which objects draw merged and which instanced.
struct ObjectGroups {
    /// By material: (mesh, object) of each object whose mesh no other
    /// object uses; their meshes are merged into one draw per material.
    merged: BTreeMap<usize, Vec<(usize, u32)>>,
    /// By (mesh, material): the objects sharing a mesh, one instanced draw.
    instanced: BTreeMap<(usize, usize), Vec<u32>>,
}

impl ObjectGroups {
    /// Groups the `objects` that draw something (their mesh exists and
    /// has triangles).
    fn of(meshes: &[MeshData], objects: &[SceneObject]) -> Self {
        let mut users = vec![0u32; meshes.len()];
        for object in objects {
            if let Some(count) = users.get_mut(object.mesh) {
                *count += 1;
            }
        }
        let drawable = |mesh: usize| meshes.get(mesh).is_some_and(|m| !m.indices.is_empty());
        let mut groups = ObjectGroups {
            merged: BTreeMap::new(),
            instanced: BTreeMap::new(),
        };
        for (index, object) in objects.iter().enumerate() {
            if !drawable(object.mesh) {
                continue;
            }
            if users[object.mesh] == 1 {
                groups
                    .merged
                    .entry(object.material)
                    .or_default()
                    .push((object.mesh, index as u32));
            } else {
                groups
                    .instanced
                    .entry((object.mesh, object.material))
                    .or_default()
                    .push(index as u32);
            }
        }
        groups
    }
}

impl DrawPlan {
    /// Plans `objects` over `meshes`. Objects whose mesh does not exist, or
    /// whose mesh is empty, draw nothing. `edges` is each mesh's
    /// [`triangle_edges`] (an empty list for none).
    pub fn new(meshes: &[MeshData], edges: &[Vec<u32>], objects: &[SceneObject]) -> Self {
        let groups = ObjectGroups::of(meshes, objects);
        let mut plan = DrawPlan::arena(meshes, &groups);
        let mut writer = SegmentWriter { bytes: Vec::new() };
        plan.plan_surfaces(&mut writer, meshes, &groups);
        plan.plan_edges(&mut writer, edges, &groups);
        plan.index_bytes = writer.bytes;
        plan
    }

    /// The vertex arena: merged meshes batch by batch, then instanced and
    /// unused ones.
    fn arena(meshes: &[MeshData], groups: &ObjectGroups) -> Self {
        let mut plan = DrawPlan {
            placements: vec![MeshPlacement::default(); meshes.len()],
            instances: vec![0],
            ..DrawPlan::default()
        };
        let mut placed = vec![false; meshes.len()];
        let mut place = |plan: &mut DrawPlan, mesh: usize, object: u32| {
            if placed[mesh] {
                return;
            }
            placed[mesh] = true;
            let count = meshes[mesh].vertex_count() as u32;
            plan.placements[mesh] = MeshPlacement {
                base_vertex: plan.vertex_count,
                vertex_count: count,
            };
            plan.arena_order.push(mesh);
            plan.object_of_vertex
                .extend(std::iter::repeat_n(object, count as usize));
            plan.vertex_count += count;
        };
        for batch in groups.merged.values() {
            for &(mesh, object) in batch {
                place(&mut plan, mesh, object);
            }
        }
        for &(mesh, _) in groups.instanced.keys() {
            place(&mut plan, mesh, 0);
        }
        for mesh in 0..meshes.len() {
            place(&mut plan, mesh, 0);
        }

        plan
    }

    /// One draw per material of merged meshes, one instanced draw per
    /// (mesh, material) group, in material order.
    fn plan_surfaces(
        &mut self,
        writer: &mut SegmentWriter,
        meshes: &[MeshData],
        groups: &ObjectGroups,
    ) {
        let plan = self;
        let placements = plan.placements.clone();
        for (&material, batch) in &groups.merged {
            let base = placements[batch[0].0].base_vertex;
            let last = placements[batch[batch.len() - 1].0];
            let span = last.base_vertex + last.vertex_count - base;
            let lists = batch.iter().map(|&(mesh, _)| {
                (
                    meshes[mesh].indices.as_slice(),
                    placements[mesh].base_vertex - base,
                )
            });
            let draw = writer.segment(lists, span, base, (0, 1));
            plan.drawn_triangles += u64::from(draw.index_count / 3);
            plan.surfaces.push(SurfaceDraw { material, draw });
        }
        for (&(mesh, material), group) in &groups.instanced {
            let first_instance = plan.instances.len() as u32;
            plan.instances.extend_from_slice(group);
            let placement = placements[mesh];
            let lists = std::iter::once((meshes[mesh].indices.as_slice(), 0));
            let draw = writer.segment(
                lists,
                placement.vertex_count,
                placement.base_vertex,
                (first_instance, group.len() as u32),
            );
            plan.drawn_triangles += u64::from(draw.index_count / 3) * group.len() as u64;
            plan.surfaces.push(SurfaceDraw { material, draw });
        }
        plan.surfaces.sort_by_key(|s| s.material);
    }

    /// Edges: every merged mesh in one draw, each instanced mesh once.
    fn plan_edges(
        &mut self,
        writer: &mut SegmentWriter,
        edges: &[Vec<u32>],
        groups: &ObjectGroups,
    ) {
        let plan = self;
        let placements = plan.placements.clone();
        let edge_list = |mesh: usize| edges.get(mesh).map_or(&[][..], Vec::as_slice);
        let merged_meshes: Vec<usize> = groups
            .merged
            .values()
            .flat_map(|batch| batch.iter().map(|&(mesh, _)| mesh))
            .collect();
        if let (Some(&first), Some(&last)) = (merged_meshes.first(), merged_meshes.last()) {
            let base = placements[first].base_vertex;
            let span = placements[last].base_vertex + placements[last].vertex_count - base;
            let lists = merged_meshes
                .iter()
                .map(|&mesh| (edge_list(mesh), placements[mesh].base_vertex - base));
            let draw = writer.segment(lists, span, base, (0, 1));
            if draw.index_count > 0 {
                plan.edges.push(draw);
            }
        }
        let mut instanced_meshes: BTreeMap<usize, Vec<u32>> = BTreeMap::new();
        for (&(mesh, _), group) in &groups.instanced {
            instanced_meshes.entry(mesh).or_default().extend(group);
        }
        for (mesh, group) in instanced_meshes {
            let first_instance = plan.instances.len() as u32;
            plan.instances.extend_from_slice(&group);
            let placement = placements[mesh];
            let draw = writer.segment(
                std::iter::once((edge_list(mesh), 0)),
                placement.vertex_count,
                placement.base_vertex,
                (first_instance, group.len() as u32),
            );
            if draw.index_count > 0 {
                plan.edges.push(draw);
            }
        }
    }
}

#[cfg(test)]
#[path = "tests/draw_batches.rs"]
mod tests;
