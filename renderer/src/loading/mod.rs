//! Model and texture loading: OBJ (+ MTL + textures) → [`LoadedModel`], image
//! files → [`TextureImage`], and mip chains for upload.
//!
//! # OBJ rules
//! - tobj parses with `triangulate` and `single_index`. Each tobj model becomes
//!   one [`MeshData`] with positions, normals and UVs; tangents are left empty
//!   (the caller fills them with [`crate::tangents`]).
//! - **UV v is flipped**: OBJ's v axis points up, our textures are stored top row
//!   first, so `uv.y = 1 − v`.
//! - A mesh without normals, or whose normal array does not match its vertex
//!   count, gets smooth area-weighted normals ([`smooth_normals`]); single zero or
//!   non-finite normals are replaced by the smooth ones. A UV array of the wrong
//!   length, or with non-finite values, is dropped (`has_uvs = false`). Both cases
//!   produce a warning, never an out-of-bounds index.
//! - **NaN/Inf positions refuse the whole file** with an error naming it: such a
//!   vertex has no meaningful place, and silently dropping it would change the
//!   mesh's topology behind the user's back.
//! - A face index out of range is an error naming the file.
//! - Degenerate triangles (a repeated index or zero area, including tobj's
//!   triangles made from `l` lines and points) are skipped with a warning count;
//!   vertices no kept triangle uses are removed. A mesh with no triangle left is
//!   dropped with a warning; a file with none at all is the error `no triangles`.
//! - Text is decoded by `loading/text.rs`: a UTF-8 BOM is stripped, invalid
//!   UTF-8 is decoded lossily and NUL bytes removed (each with a warning),
//!   UTF-16 is an error saying so. MTL files are decoded the same way.
//! - **Size limits**, checked before anything is allocated for the mesh: the
//!   file at most [`MAX_OBJ_BYTES`], at most [`MAX_OBJ_VERTICES`] `v` records,
//!   [`MAX_OBJ_TRIANGLES`] triangles and [`MAX_OBJ_OBJECTS`] objects and
//!   groups (counted from the statements before tobj parses). Larger models
//!   are refused with an error naming the limit. At the limits a load stays
//!   well under 2 GiB of memory.
//! - **Progress and cancel** (`loading/progress.rs`): [`load_obj_progress`]
//!   reports the bytes checked and parsed and the meshes built to a
//!   [`LoadProgress`], and stops with `RendererError::Cancelled` when it is
//!   cancelled, in the parse too (tobj reads through a [`ProgressReader`]).
//!
//! # Materials and textures
//! Material libraries and textures are resolved **inside the OBJ's folder**
//! (`loading/paths.rs`: backslashes accepted, absolute and Windows paths
//! replaced by their file name in that folder, `..` and symbolic links that
//! leave it refused) and only regular files are opened, so an `mtllib`
//! naming a folder, a device, a file outside or the OBJ itself is a warning
//! and the meshes get a default Lambertian material. The MTL mapping is
//! documented in `loading/mtl.rs`; texture names lose their option flags
//! ([`texture_file_name`]). A missing, refused or undecodable texture is a
//! warning and leaves its slot empty. Textures are decoded within
//! [`TextureLimits`] (`loading/texture.rs`: the GPU's largest side, larger
//! images downscaled with a warning, absurd ones and decompression bombs
//! refused). Textures used by several materials are decoded once.

mod mtl;
mod normals;
mod obj;
mod paths;
mod prescan;
mod progress;
mod text;
pub(crate) mod texture;

#[cfg(test)]
#[path = "tests/corpus.rs"]
mod corpus_tests;

pub use mtl::texture_file_name;
pub use normals::{FALLBACK_NORMAL, smooth_normals};
pub use obj::{
    MAX_OBJ_BYTES, MAX_OBJ_OBJECTS, MAX_OBJ_TRIANGLES, MAX_OBJ_VERTICES, OBJ_LOAD_OPTIONS,
    load_obj, load_obj_progress, load_obj_with,
};
pub use paths::{Resolved, lowercase_extension, resolve_inside, texture_candidates};
pub use progress::{LoadProgress, LoadStage, ProgressReader};
pub use texture::{
    MAX_DOWNSCALE_FACTOR, MAX_TEXTURE_ALLOC, MAX_TEXTURE_TEXELS, MipLevel, TextureLimits,
    decode_texture, load_texture, mip_chain, mip_levels_below,
};

use crate::scene::{Material, MeshData, TextureImage};

/// Reads a whole file that must be a regular file of at most `max_bytes`
/// (checked before reading); `Err` is the cause, without the file name.
pub fn read_limited(path: &std::path::Path, max_bytes: u64) -> Result<Vec<u8>, String> {
    let meta = std::fs::metadata(path).map_err(|e| format!("cannot open: {e}"))?;
    if !meta.is_file() {
        return Err("not a regular file".to_owned());
    }
    if meta.len() > max_bytes {
        return Err(format!(
            "the file is {} bytes, more than the {max_bytes}-byte limit",
            meta.len()
        ));
    }
    std::fs::read(path).map_err(|e| format!("cannot read: {e}"))
}

/// A model loaded from an OBJ (+ MTL + textures), ready to become scene objects.
#[derive(Clone, Debug)]
pub struct LoadedModel {
    /// One mesh per tobj model that kept at least one triangle.
    pub meshes: Vec<MeshData>,
    /// The MTL materials, plus one default Lambertian when a mesh has none.
    pub materials: Vec<Material>,
    /// Decoded textures; the materials' texture ids index into this.
    pub textures: Vec<TextureImage>,
    /// For each mesh, its index into [`LoadedModel::materials`].
    pub mesh_materials: Vec<usize>,
    /// Non-fatal problems; each names the file and the cause.
    pub warnings: Vec<String>,
}

#[cfg(test)]
mod tests;
