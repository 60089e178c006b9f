//! Tests of `document/object_chunks.rs`.

use super::*;

fn objects(n: usize) -> Vec<SceneObject> {
    (0..n)
        .map(|i| SceneObject {
            name: format!("o{i}"),
            mesh: i % 3,
            material: i % 5,
            transform: glam::Mat4::from_translation(glam::Vec3::splat(i as f32)),
        })
        .collect()
}

/// A one-object change makes one new chunk and shares the rest; the
/// list restores to exactly the objects it was made of.
#[test]
fn a_change_copies_one_chunk_and_restores_exactly() {
    let mut list = objects(3 * OBJECT_CHUNK + 7);
    let first = ObjectChunks::of(&list, None);
    assert!(first.matches(&list));
    assert_eq!(first.len(), list.len());
    list[OBJECT_CHUNK + 5].transform = glam::Mat4::IDENTITY;
    assert!(!first.matches(&list), "a moved object went unnoticed");
    let second = ObjectChunks::of(&list, Some(&first));
    let shared: Vec<bool> = first
        .chunks
        .iter()
        .zip(&second.chunks)
        .map(|(a, b)| Arc::ptr_eq(a, b))
        .collect();
    assert_eq!(shared, [true, false, true, true], "which chunks are shared");
    let mut seen = HashSet::new();
    let whole = first.heap_bytes(&mut seen);
    let step = second.heap_bytes(&mut seen);
    // Three full chunks and one of 7 objects: one chunk is about a
    // third of the whole.
    assert!(
        step < whole / 2 && step > whole / 4,
        "the step counts {step} B against the whole list's {whole} B: not one chunk of four"
    );

    let mut scene_objects = list.clone();
    first.restore_into(&mut scene_objects);
    assert!(first.matches(&scene_objects));
    assert_eq!(scene_objects, objects(3 * OBJECT_CHUNK + 7));
    second.restore_into(&mut scene_objects);
    assert_eq!(scene_objects, list);
    let mut shorter = objects(3);
    first.restore_into(&mut shorter);
    assert_eq!(shorter, objects(3 * OBJECT_CHUNK + 7), "a length change");
    assert_eq!(second.iter().cloned().collect::<Vec<_>>(), list);
}
