//! Wavefront OBJ loading through tobj (`triangulate`, `single_index`), with the
//! checks tobj leaves to its caller. See the [module docs](super) for the rules.

use std::cell::RefCell;
use std::collections::HashMap;
use std::collections::hash_map::Entry;
use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3};

use crate::error::{RendererError, Result};
use crate::scene::{Material, MaterialModel, MeshData};

use super::mtl::{TextureCache, drop_malformed_statements, map_material};
use super::normals::smooth_normals;
use super::paths::{Resolved, resolve_inside, texture_candidates};
use super::prescan::prescan;
pub use super::prescan::{MAX_OBJ_OBJECTS, MAX_OBJ_TRIANGLES, MAX_OBJ_VERTICES};
use super::progress::{LoadProgress, LoadStage, ProgressReader};
use super::text::decode_text;
use super::texture::TextureLimits;
use super::{LoadedModel, read_limited};

/// Largest MTL file read, in bytes; larger ones are skipped with a warning.
const MAX_MTL_BYTES: u64 = 64 * 1024 * 1024;

/// Largest OBJ file read, in bytes; larger ones are refused before reading.
pub const MAX_OBJ_BYTES: u64 = 512 * 1024 * 1024;

/// The tobj options [`load_obj`] parses with: faces triangulated, one index
/// per vertex; points and lines are kept so their degenerate triangles are
/// counted in the warnings.
pub const OBJ_LOAD_OPTIONS: tobj::LoadOptions = tobj::LoadOptions {
    triangulate: true,
    single_index: true,
    ignore_points: false,
    ignore_lines: false,
};

/// Loads an OBJ, its material libraries and their textures with the default
/// [`TextureLimits`]; see [`load_obj_with`].
pub fn load_obj(path: &Path) -> Result<LoadedModel> {
    load_obj_with(path, &TextureLimits::default())
}

/// Loads an OBJ, its material libraries and their textures; textures are
/// decoded within `limits` (the GPU's, where known).
///
/// Errors (naming the file): unreadable file, a file or mesh over the size
/// limits ([`MAX_OBJ_BYTES`], [`MAX_OBJ_VERTICES`], [`MAX_OBJ_TRIANGLES`]),
/// UTF-16 text, tobj parse failure, a face index out of range, a NaN/Inf
/// vertex position, or no triangle left at all. Everything else that is
/// wrong becomes an entry of [`LoadedModel::warnings`].
pub fn load_obj_with(path: &Path, limits: &TextureLimits) -> Result<LoadedModel> {
    load_obj_progress(path, limits, &LoadProgress::new())
}

/// [`load_obj_with`], reporting to `progress` (bytes checked and parsed,
/// meshes built) and stopping with [`RendererError::Cancelled`] when it is
/// cancelled, also in the middle of the parse.
pub fn load_obj_progress(
    path: &Path,
    limits: &TextureLimits,
    progress: &LoadProgress,
) -> Result<LoadedModel> {
    let bytes =
        read_limited(path, MAX_OBJ_BYTES).map_err(|cause| RendererError::load(path, cause))?;
    let decoded = decode_text(&bytes).map_err(|cause| RendererError::load(path, cause))?;
    let mut warnings: Vec<String> = decoded
        .repairs
        .iter()
        .map(|repair| format!("{}: {repair}", path.display()))
        .collect();
    let text = decoded.text;
    match prescan(&text, progress) {
        Err(_) if progress.is_cancelled() => return Err(RendererError::Cancelled),
        Err(cause) => return Err(RendererError::load(path, cause)),
        Ok(()) => {}
    }
    // A bare file name's folder is the current one.
    let obj_dir = path
        .parent()
        .filter(|dir| !dir.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .to_path_buf();

    let mtl_log = MtlLog::default();
    let mut reader = ProgressReader::new(text.as_bytes(), progress, LoadStage::PARSE);
    let parsed = tobj::load_obj_buf(&mut reader, &OBJ_LOAD_OPTIONS, |name| {
        mtl_log.load(path, &obj_dir, name)
    });
    progress.check()?;
    drop(text);
    drop(bytes);
    let (models, tobj_materials) =
        parsed.map_err(|e| RendererError::load(path, format!("cannot parse OBJ: {e}")))?;
    let MtlLog {
        warnings: mtl_warnings,
        loaded,
    } = mtl_log;
    warnings.extend(mtl_warnings.into_inner());
    let loaded = loaded.into_inner();

    let mut cache = TextureCache::new(&obj_dir, *limits);
    let mut materials = obj_materials(
        path,
        &tobj_materials.unwrap_or_default(),
        &loaded,
        &mut cache,
        &mut warnings,
    );
    let (meshes, mesh_materials) =
        merged_meshes(path, &models, &mut materials, progress, &mut warnings)?;
    if meshes.is_empty() {
        return Err(RendererError::load(path, "no triangles"));
    }
    Ok(LoadedModel {
        meshes,
        materials,
        textures: cache.textures,
        mesh_materials,
        warnings: collapse_repeats(warnings),
    })
}

/// The file's materials, each with the MTL file it came from (tobj appends
/// every successfully loaded library in order, so `loaded`, (file,
/// materials) per library, gives the ranges).
fn obj_materials(
    path: &Path,
    tobj_materials: &[tobj::Material],
    loaded: &[(PathBuf, usize)],
    cache: &mut TextureCache,
    warnings: &mut Vec<String>,
) -> Vec<Material> {
    let mut sources = loaded
        .iter()
        .flat_map(|(file, count)| std::iter::repeat_n(file.as_path(), *count));
    tobj_materials
        .iter()
        .map(|src| {
            let mtl = sources.next().unwrap_or(path);
            map_material(src, mtl, cache, warnings)
        })
        .collect()
}

/// The meshes of tobj's `models` and each one's material (a model without
/// a valid one gets a Lambertian "default", added to `materials` once).
fn merged_meshes(
    path: &Path,
    models: &[tobj::Model],
    materials: &mut Vec<Material>,
    progress: &LoadProgress,
    warnings: &mut Vec<String>,
) -> Result<(Vec<MeshData>, Vec<usize>)> {
    let mut meshes: Vec<MeshData> = Vec::new();
    let mut mesh_materials = Vec::new();
    let mut default_material = None;
    // tobj starts a new model at every `usemtl`; the parts of one object
    // with the same material become one mesh again (a file switching
    // materials per face would otherwise make one object per face).
    let mut by_name_and_material: HashMap<(String, usize), usize> = HashMap::new();
    for (i, model) in models.iter().enumerate() {
        progress.step(LoadStage::MESHES, i as u64, models.len() as u64, 256)?;
        let Some(mesh) = convert_mesh(path, model, i, warnings)? else {
            continue;
        };
        let material = match model.mesh.material_id {
            Some(id) if id < materials.len() => id,
            _ => *default_material.get_or_insert_with(|| {
                materials.push(Material::new("default", MaterialModel::Lambertian));
                materials.len() - 1
            }),
        };
        match by_name_and_material.entry((mesh.name.clone(), material)) {
            Entry::Occupied(slot) => append_mesh(&mut meshes[*slot.get()], mesh),
            Entry::Vacant(slot) => {
                slot.insert(meshes.len());
                meshes.push(mesh);
                mesh_materials.push(material);
            }
        }
    }
    Ok((meshes, mesh_materials))
}

/// Appends `part`'s vertices and triangles to `mesh` (same object, same
/// material). The result has UVs only when both had them.
fn append_mesh(mesh: &mut MeshData, part: MeshData) {
    let offset = mesh.positions.len() as u32;
    mesh.positions.extend(part.positions);
    mesh.normals.extend(part.normals);
    mesh.uvs.extend(part.uvs);
    mesh.has_uvs &= part.has_uvs;
    mesh.indices
        .extend(part.indices.into_iter().map(|i| i + offset));
}

/// Identical warnings (the same problem in many parts of one object) are
/// reported once, with their count; control characters (from names in the
/// file) are replaced, so each warning is one printable line.
fn collapse_repeats(warnings: Vec<String>) -> Vec<String> {
    let mut counts: HashMap<String, usize> = HashMap::new();
    let mut order = Vec::new();
    for warning in warnings {
        let warning = crate::error::printable(&warning);
        let count = counts.entry(warning.clone()).or_insert(0);
        if *count == 0 {
            order.push(warning);
        }
        *count += 1;
    }
    order
        .into_iter()
        .map(|w| match counts.get(&w) {
            Some(&n) if n > 1 => format!("{w} (×{n})"),
            _ => w,
        })
        .collect()
}

/// The material-library loader handed to tobj: it records warnings and which
/// libraries loaded (with their material counts), and only opens regular files.
#[derive(Default)]
struct MtlLog {
    warnings: RefCell<Vec<String>>,
    loaded: RefCell<Vec<(PathBuf, usize)>>,
}

impl MtlLog {
    fn load(&self, obj: &Path, obj_dir: &Path, name: &Path) -> tobj::MTLLoadResult {
        let name = name.to_string_lossy();
        let parts = split_mtllib(&name);
        match self.open_one(obj, obj_dir, &unescape_spaces(&name)) {
            Some(result) => result,
            // `mtllib a.mtl b\ c.mtl` names several libraries (tobj reads it as one name).
            None if parts.len() > 1 => {
                // Accumulate into the first library's map (tobj's own map type).
                let mut merged: Option<(Vec<tobj::Material>, _)> = None;
                for part in &parts {
                    match self.open_one(obj, obj_dir, part) {
                        Some(Ok((mats, names))) => match &mut merged {
                            None => merged = Some((mats, names)),
                            Some((all, map)) => {
                                let offset = all.len();
                                map.extend(names.into_iter().map(|(k, v)| (k, v + offset)));
                                all.extend(mats);
                            }
                        },
                        Some(Err(_)) => {}
                        None => self.warn(obj, part, "material library not found"),
                    }
                }
                merged.ok_or(tobj::LoadError::OpenFileFailed)
            }
            None => {
                self.warn(obj, &name, "material library not found");
                Err(tobj::LoadError::OpenFileFailed)
            }
        }
    }

    fn warn(&self, obj: &Path, name: &str, cause: &str) {
        self.warnings.borrow_mut().push(format!(
            "{}: mtllib '{name}': {cause}; skipped",
            obj.display()
        ));
    }

    /// `None` when no candidate file exists; otherwise the load result
    /// (failures warned). Only regular files inside the OBJ's folder are
    /// read, never the OBJ itself.
    fn open_one(&self, obj: &Path, obj_dir: &Path, name: &str) -> Option<tobj::MTLLoadResult> {
        let candidates = texture_candidates(name, obj_dir, obj_dir);
        let fail = |cause: String| {
            self.warn(obj, name, &cause);
            Some(Err(tobj::LoadError::OpenFileFailed))
        };
        let file = match resolve_inside(&candidates, obj_dir) {
            Resolved::File(file) => file,
            Resolved::NotFound => return None,
            Resolved::Refused(reasons) => return fail(format!("refused ({})", reasons.join("; "))),
        };
        let fail = |cause: String| fail(format!("{}: {cause}", file.display()));
        if obj.canonicalize().is_ok_and(|obj| obj == file) {
            return fail("names the OBJ file itself".to_owned());
        }
        let bytes = match read_limited(&file, MAX_MTL_BYTES) {
            Ok(bytes) => bytes,
            Err(cause) => return fail(cause),
        };
        let decoded = match decode_text(&bytes) {
            Ok(decoded) => decoded,
            Err(cause) => return fail(cause),
        };
        let (text, dropped) = drop_malformed_statements(&decoded.text);
        for repair in decoded.repairs.iter().chain(&dropped) {
            self.warnings
                .borrow_mut()
                .push(format!("{}: {repair}", file.display()));
        }
        match tobj::load_mtl_buf(&mut text.as_bytes()) {
            Ok((mats, names)) => {
                self.loaded.borrow_mut().push((file, mats.len()));
                Some(Ok((mats, names)))
            }
            Err(e) => fail(format!("cannot parse MTL: {e}")),
        }
    }
}

/// `"\\ "` (backslash, space) is an escaped space in an `mtllib` name.
fn unescape_spaces(name: &str) -> String {
    name.replace("\\ ", " ")
}

/// The library names of an `mtllib` statement: split at unescaped whitespace.
fn split_mtllib(line: &str) -> Vec<String> {
    let mut parts = Vec::new();
    let mut current = String::new();
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek().is_some_and(|n| n.is_whitespace()) => {
                current.extend(chars.next());
            }
            c if c.is_whitespace() => {
                if !current.is_empty() {
                    parts.push(std::mem::take(&mut current));
                }
            }
            c => current.push(c),
        }
    }
    if !current.is_empty() {
        parts.push(current);
    }
    parts
}

/// Turns one tobj model into a [`MeshData`], or `None` (with a warning) when
/// no triangle is left.
fn convert_mesh(
    path: &Path,
    model: &tobj::Model,
    index: usize,
    warnings: &mut Vec<String>,
) -> Result<Option<MeshData>> {
    let name = if model.name.trim().is_empty() {
        format!("mesh{index}")
    } else {
        model.name.clone()
    };
    let label = format!("{}: mesh '{name}'", path.display());
    let src = &model.mesh;
    let positions: Vec<Vec3> = src
        .positions
        .chunks_exact(3)
        .map(Vec3::from_slice)
        .collect();
    check_faces(path, &name, &positions, &src.indices)?;
    if !src.indices.len().is_multiple_of(3) {
        warnings.push(format!(
            "{label}: index count {} is not a multiple of 3; the rest is ignored",
            src.indices.len()
        ));
    }
    let normals = given_normals(src, positions.len(), &label, warnings);
    let uvs = given_uvs(src, positions.len(), &label, warnings);
    let indices = without_degenerate_triangles(&positions, &src.indices, &label, warnings);
    if indices.is_empty() {
        warnings.push(format!("{label}: no triangles; mesh dropped"));
        return Ok(None);
    }
    let (kept, indices) = used_vertices(positions.len(), &indices);
    let positions: Vec<Vec3> = kept.iter().map(|&i| positions[i]).collect();
    let pick = |v: &Vec<Vec3>| kept.iter().map(|&i| v[i]).collect::<Vec<_>>();
    let smooth = smooth_normals(&positions, &indices);
    let normals = match normals.as_ref().map(pick) {
        None => smooth,
        Some(given) => repaired_normals(&given, &smooth, &label, warnings),
    };
    let has_uvs = uvs.is_some();
    let uvs = match uvs {
        Some(uvs) => kept.iter().map(|&i| uvs[i]).collect(),
        None => vec![Vec2::ZERO; positions.len()],
    };
    Ok(Some(MeshData {
        name,
        positions,
        normals,
        uvs,
        has_uvs,
        tangents: Vec::new(),
        tangent_flags: Vec::new(),
        indices,
    }))
}

/// Refuses a non-finite vertex or a face index past the vertices.
fn check_faces(path: &Path, name: &str, positions: &[Vec3], indices: &[u32]) -> Result<()> {
    let n = positions.len();
    if let Some(bad) = positions.iter().position(|p| !p.is_finite()) {
        return Err(RendererError::load(
            path,
            format!(
                "mesh '{name}': vertex {bad} has a NaN or infinite coordinate ({})",
                positions[bad]
            ),
        ));
    }
    if let Some(&bad) = indices.iter().find(|&&i| i as usize >= n) {
        return Err(RendererError::load(
            path,
            format!("mesh '{name}': face index {bad} is out of range ({n} vertices)"),
        ));
    }
    Ok(())
}

/// The file's normals, one per vertex of `n`, else `None` (a warning when
/// it has some, but not one each).
fn given_normals(
    src: &tobj::Mesh,
    n: usize,
    label: &str,
    warnings: &mut Vec<String>,
) -> Option<Vec<Vec3>> {
    if src.normals.len() == 3 * n {
        return Some(src.normals.chunks_exact(3).map(Vec3::from_slice).collect());
    }
    if !src.normals.is_empty() {
        warnings.push(format!(
            "{label}: {} normal values for {n} vertices; normals regenerated",
            src.normals.len()
        ));
    }
    None
}

/// The file's texture coordinates (v flipped), one per vertex of `n` and
/// all finite, else `None` with a warning where it has some.
fn given_uvs(
    src: &tobj::Mesh,
    n: usize,
    label: &str,
    warnings: &mut Vec<String>,
) -> Option<Vec<Vec2>> {
    if src.texcoords.len() == 2 * n {
        // OBJ's v axis points up; our textures are stored top row first.
        let flipped: Vec<Vec2> = src
            .texcoords
            .chunks_exact(2)
            .map(|t| Vec2::new(t[0], 1.0 - t[1]))
            .collect();
        if flipped.iter().all(|t| t.is_finite()) {
            return Some(flipped);
        }
        warnings.push(format!(
            "{label}: non-finite texture coordinates; UVs dropped"
        ));
    } else if !src.texcoords.is_empty() {
        warnings.push(format!(
            "{label}: {} texture coordinate values for {n} vertices; UVs dropped",
            src.texcoords.len()
        ));
    }
    None
}

/// The triangles of `indices` without the degenerate ones (a repeated
/// index or zero area), with a warning counting them.
fn without_degenerate_triangles(
    positions: &[Vec3],
    indices: &[u32],
    label: &str,
    warnings: &mut Vec<String>,
) -> Vec<u32> {
    let mut kept = Vec::with_capacity(indices.len());
    let mut degenerate = 0usize;
    for tri in indices.chunks_exact(3) {
        let (a, b, c) = (tri[0], tri[1], tri[2]);
        let area = (positions[b as usize] - positions[a as usize])
            .cross(positions[c as usize] - positions[a as usize]);
        if a == b || b == c || a == c || area.length_squared() == 0.0 {
            degenerate += 1;
        } else {
            kept.extend_from_slice(tri);
        }
    }
    if degenerate > 0 {
        warnings.push(format!(
            "{label}: skipped {degenerate} degenerate triangle(s)"
        ));
    }
    kept
}

/// The vertices of `n` that `indices` use, in their original order, and
/// `indices` renumbered to them.
fn used_vertices(n: usize, indices: &[u32]) -> (Vec<usize>, Vec<u32>) {
    let mut remap = vec![u32::MAX; n];
    let mut kept = Vec::new();
    for &i in indices {
        if remap[i as usize] == u32::MAX {
            kept.push(i as usize);
        }
        remap[i as usize] = 0;
    }
    kept.sort_unstable();
    for (new, &old) in kept.iter().enumerate() {
        remap[old] = new as u32;
    }
    let indices = indices.iter().map(|&i| remap[i as usize]).collect();
    (kept, indices)
}

/// The file's normals, each zero or non-finite one replaced by its smooth
/// normal (with a warning counting them).
fn repaired_normals(
    given: &[Vec3],
    smooth: &[Vec3],
    label: &str,
    warnings: &mut Vec<String>,
) -> Vec<Vec3> {
    let mut replaced = 0usize;
    let fixed = given
        .iter()
        .zip(smooth)
        .map(|(g, s)| {
            g.try_normalize().unwrap_or_else(|| {
                replaced += 1;
                *s
            })
        })
        .collect();
    if replaced > 0 {
        warnings.push(format!(
            "{label}: {replaced} zero or non-finite normal(s) replaced by smooth ones"
        ));
    }
    fixed
}

#[cfg(test)]
#[path = "tests/obj.rs"]
mod tests;
