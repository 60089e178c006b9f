//! The undo history's copy of the scene's object list, stored in shared
//! chunks ([`ObjectChunks`]): a step that moves one object of 200,000
//! holds one new chunk of [`OBJECT_CHUNK`] objects and shares every other
//! chunk with the step before it (measured in docs/undo.md).

use std::collections::HashSet;
use std::sync::Arc;

use ubershade_renderer::scene::SceneObject;

/// Objects per chunk: a one-object step copies this many objects (about
/// 100 KiB at 104 bytes an object plus names), and the chunk list of
/// 200,000 objects is 196 pointers.
pub const OBJECT_CHUNK: usize = 1024;

/// An object list as consecutive chunks of [`OBJECT_CHUNK`] objects (the
/// last may be shorter), each shared between the steps that did not
/// change it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ObjectChunks {
    chunks: Vec<Arc<[SceneObject]>>,
    len: usize,
}

impl ObjectChunks {
    /// `objects` in chunks, sharing each chunk of `previous` whose objects
    /// are equal (a chunk is copied only where something in it changed).
    pub fn of(objects: &[SceneObject], previous: Option<&ObjectChunks>) -> Self {
        let chunks = objects
            .chunks(OBJECT_CHUNK)
            .enumerate()
            .map(
                |(i, objects)| match previous.and_then(|p| p.chunks.get(i)) {
                    Some(shared) if **shared == *objects => shared.clone(),
                    _ => Arc::from(objects),
                },
            )
            .collect();
        ObjectChunks {
            chunks,
            len: objects.len(),
        }
    }

    /// How many objects.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are no objects.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Every object, in order.
    pub fn iter(&self) -> impl Iterator<Item = &SceneObject> {
        self.chunks.iter().flat_map(|chunk| chunk.iter())
    }

    /// Whether `objects` is this list, compared without copying.
    pub fn matches(&self, objects: &[SceneObject]) -> bool {
        self.len == objects.len()
            && self
                .chunks
                .iter()
                .zip(objects.chunks(OBJECT_CHUNK))
                .all(|(chunk, objects)| **chunk == *objects)
    }

    /// Makes `objects` this list, copying only the chunks that differ
    /// (all of it when the length differs).
    pub fn restore_into(&self, objects: &mut Vec<SceneObject>) {
        if objects.len() != self.len {
            *objects = self.iter().cloned().collect();
            return;
        }
        for (chunk, target) in self.chunks.iter().zip(objects.chunks_mut(OBJECT_CHUNK)) {
            if **chunk != *target {
                target.clone_from_slice(chunk);
            }
        }
    }

    /// Heap bytes of the chunks not in `seen` yet (each chunk is counted
    /// once over every step that shares it), and of the chunk list itself.
    pub fn heap_bytes(&self, seen: &mut HashSet<usize>) -> usize {
        let mut bytes = self.chunks.capacity() * size_of::<Arc<[SceneObject]>>();
        for chunk in &self.chunks {
            if seen.insert(chunk.as_ptr() as usize) {
                // The Arc's two counts, then the objects and their names.
                bytes += 2 * size_of::<usize>()
                    + std::mem::size_of_val::<[SceneObject]>(chunk)
                    + chunk.iter().map(|o| o.name.capacity()).sum::<usize>();
            }
        }
        bytes
    }
}

#[cfg(test)]
#[path = "tests/object_chunks.rs"]
mod tests;
