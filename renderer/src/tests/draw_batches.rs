//! Tests of `draw_batches.rs`.

use glam::{Mat4, Vec3};

use super::*;

/// A strip of `triangles` triangles (`triangles + 2` vertices) at height `y`.
fn strip(name: &str, triangles: usize, y: f32) -> MeshData {
    let positions: Vec<Vec3> = (0..triangles + 2)
        .map(|i| Vec3::new(i as f32, y + (i % 2) as f32, 0.0))
        .collect();
    let indices = (0..triangles as u32)
        .flat_map(|i| [i, i + 1, i + 2])
        .collect();
    MeshData {
        name: name.into(),
        normals: vec![Vec3::Z; positions.len()],
        uvs: vec![glam::Vec2::ZERO; positions.len()],
        positions,
        indices,
        ..MeshData::default()
    }
}

fn object(mesh: usize, material: usize) -> SceneObject {
    SceneObject {
        name: format!("m{mesh}"),
        mesh,
        material,
        transform: Mat4::IDENTITY,
    }
}

/// The plan's arena positions (scene meshes in arena order).
fn arena(plan: &DrawPlan, meshes: &[MeshData]) -> Vec<Vec3> {
    plan.arena_order
        .iter()
        .flat_map(|&m| meshes[m].positions.iter().copied())
        .collect()
}

/// The index values of a draw's segment.
fn segment(plan: &DrawPlan, draw: &IndexedDraw) -> Vec<u32> {
    let bytes = &plan.index_bytes[draw.byte_offset as usize..][..draw.byte_len() as usize];
    match draw.format {
        wgpu::IndexFormat::Uint16 => bytes
            .chunks_exact(2)
            .map(|b| u32::from(u16::from_le_bytes([b[0], b[1]])))
            .collect(),
        wgpu::IndexFormat::Uint32 => bytes
            .chunks_exact(4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect(),
    }
}

/// What `draws` put on screen, as the vertex stage sees it: per
/// primitive (`corners` vertices), its object (`object + instance`),
/// its material and its arena positions, sorted.
fn drawn(
    plan: &DrawPlan,
    meshes: &[MeshData],
    draws: &[(usize, IndexedDraw)],
    corners: usize,
) -> Vec<(u32, usize, Vec<[i64; 3]>)> {
    let positions = arena(plan, meshes);
    let mut out = Vec::new();
    for (material, draw) in draws {
        let indices = segment(plan, draw);
        for instance in 0..draw.instance_count {
            let instance_object = plan.instances[(draw.first_instance + instance) as usize];
            for primitive in indices.chunks_exact(corners) {
                let vertices: Vec<usize> = primitive
                    .iter()
                    .map(|&i| (draw.base_vertex + i) as usize)
                    .collect();
                let object = plan.object_of_vertex[vertices[0]] + instance_object;
                let mut corners: Vec<[i64; 3]> = vertices
                    .iter()
                    .map(|&v| (positions[v] * 1000.0).as_i64vec3().to_array())
                    .collect();
                corners.sort_unstable();
                out.push((object, *material, corners));
            }
        }
    }
    out.sort();
    out
}

/// What the objects must put on screen: each object's mesh, once.
fn expected(
    meshes: &[MeshData],
    objects: &[SceneObject],
    lists: impl Fn(usize) -> Vec<u32>,
    corners: usize,
) -> Vec<(u32, usize, Vec<[i64; 3]>)> {
    let mut out = Vec::new();
    for (index, object) in objects.iter().enumerate() {
        for primitive in lists(object.mesh).chunks_exact(corners) {
            let mut corners: Vec<[i64; 3]> = primitive
                .iter()
                .map(|&i| {
                    (meshes[object.mesh].positions[i as usize] * 1000.0)
                        .as_i64vec3()
                        .to_array()
                })
                .collect();
            corners.sort_unstable();
            out.push((index as u32, object.material, corners));
        }
    }
    out.sort();
    out
}

/// The plan's surface draws put each object's triangles on screen
/// exactly once, with its material.
fn assert_surfaces_cover_objects(plan: &DrawPlan, meshes: &[MeshData], objects: &[SceneObject]) {
    let surfaces: Vec<(usize, IndexedDraw)> =
        plan.surfaces.iter().map(|s| (s.material, s.draw)).collect();
    assert_eq!(
        drawn(plan, meshes, &surfaces, 3),
        expected(meshes, objects, |m| meshes[m].indices.clone(), 3),
        "the batched draws do not cover each object's triangles exactly once"
    );
}

fn scene() -> (Vec<MeshData>, Vec<SceneObject>) {
    let meshes = vec![
        strip("a", 3, 0.0),
        strip("shared", 2, 10.0),
        strip("b", 1, 20.0),
        strip("c", 4, 30.0),
        strip("unused", 1, 40.0),
    ];
    // Meshes 0, 2, 3 are used once (materials 1, 0, 1); mesh 1 by three
    // objects with two materials.
    let objects = vec![
        object(0, 1),
        object(1, 0),
        object(2, 0),
        object(1, 0),
        object(3, 1),
        object(1, 1),
    ];
    (meshes, objects)
}

#[test]
fn every_object_draws_its_own_triangles_once_with_its_material() {
    let (meshes, objects) = scene();
    let edges: Vec<Vec<u32>> = meshes.iter().map(|m| triangle_edges(&m.indices)).collect();
    let plan = DrawPlan::new(&meshes, &edges, &objects);
    assert_surfaces_cover_objects(&plan, &meshes, &objects);
    // Two merged batches (materials 0 and 1) and two instanced groups
    // (the shared mesh with material 0 twice, with material 1 once).
    assert_eq!(plan.surfaces.len(), 4, "{:?}", plan.surfaces);
    let instanced: Vec<u32> = plan
        .surfaces
        .iter()
        .map(|s| s.draw.instance_count)
        .collect();
    assert_eq!(
        instanced.iter().filter(|&&n| n == 2).count(),
        1,
        "{instanced:?}"
    );
    assert_eq!(plan.drawn_triangles, 3 + 2 * 3 + 1 + 4);
    // The edges: every object's mesh edges, once per object (no material).
    let edge_draws: Vec<(usize, IndexedDraw)> = plan.edges.iter().map(|d| (0, *d)).collect();
    let mut objects_without_material = objects.clone();
    for o in &mut objects_without_material {
        o.material = 0;
    }
    assert_eq!(
        drawn(&plan, &meshes, &edge_draws, 2),
        expected(&meshes, &objects_without_material, |m| edges[m].clone(), 2),
        "the wireframe draws do not cover each object's edges exactly once"
    );
    // Every mesh has a place, the unused one too.
    assert_eq!(plan.arena_order.len(), meshes.len());
    assert_eq!(plan.vertex_count as usize, arena(&plan, &meshes).len());
}

#[test]
fn draw_calls_scale_with_materials_not_objects() {
    let meshes: Vec<MeshData> = (0..1000).map(|i| strip("part", 1, i as f32)).collect();
    let objects: Vec<SceneObject> = (0..1000).map(|i| object(i, i % 3)).collect();
    let plan = DrawPlan::new(&meshes, &vec![Vec::new(); 1000], &objects);
    assert_eq!(plan.surfaces.len(), 3, "one draw per material");
    assert!(plan.edges.is_empty(), "no edges given, no edge draw");
    assert_surfaces_cover_objects(&plan, &meshes, &objects);
}

#[test]
fn segments_use_u16_indices_where_they_fit() {
    let small = strip("small", 10, 0.0);
    let large = strip("large", MAX_U16_VERTICES as usize, 1.0);
    let meshes = vec![small, large];
    let objects = vec![object(0, 0), object(1, 1)];
    let plan = DrawPlan::new(&meshes, &[Vec::new(), Vec::new()], &objects);
    let format = |material: usize| {
        plan.surfaces
            .iter()
            .find(|s| s.material == material)
            .map(|s| s.draw.format)
    };
    assert_eq!(format(0), Some(wgpu::IndexFormat::Uint16));
    assert_eq!(format(1), Some(wgpu::IndexFormat::Uint32));
    for surface in &plan.surfaces {
        assert_eq!(surface.draw.byte_offset % 4, 0, "segments are 4-aligned");
    }
    assert_surfaces_cover_objects(&plan, &meshes, &objects);
}

#[test]
fn triangle_edges_are_unique_and_undirected() {
    // Two triangles sharing the edge 1–2.
    let edges = triangle_edges(&[0, 1, 2, 2, 1, 3]);
    assert_eq!(edges, vec![0, 1, 0, 2, 1, 2, 1, 3, 2, 3]);
}
