//! The document the editor edits: the scene and its selection
//! (`state.rs`), the undo history (`history.rs`, with the shared chunks of
//! its object lists in `object_chunks.rs`) and crash recovery
//! (`recovery.rs`).

pub mod history;
pub mod object_chunks;
pub mod recovery;
pub mod state;

#[cfg(test)]
mod tests;
