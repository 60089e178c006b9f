//! `ubershade tangents`: per-vertex tangents of an OBJ as CSV, by the
//! seed's method or MikkTSpace, one row per vertex of the loaded mesh(es)
//! in load order. The CSV is built in memory (about 60 bytes a vertex) and
//! written atomically, so `--out` never holds half a table.

use anyhow::{Context, Result, bail};
use ubershade_renderer::loading::load_obj;
use ubershade_renderer::scene::MeshData;
use ubershade_renderer::scene_file::write_atomic;
use ubershade_renderer::tangents::{self, TangentMethod};

use crate::cli::TangentArgs;

pub fn run(args: &TangentArgs) -> Result<()> {
    let method = match args.method.as_str() {
        "seed" => TangentMethod::Seed,
        "mikktspace" => TangentMethod::Mikktspace,
        other => bail!("--method {other:?}: expected seed or mikktspace"),
    };
    let model = load_obj(&args.file)?;
    // All meshes of the file, concatenated in load order, form "the loaded mesh".
    let mut merged = MeshData::default();
    for mesh in &model.meshes {
        let too_many = || anyhow::anyhow!("{}: more than 2^32 vertices", args.file.display());
        let base = u32::try_from(merged.positions.len()).map_err(|_| too_many())?;
        u32::try_from(merged.positions.len() + mesh.positions.len()).map_err(|_| too_many())?;
        merged.positions.extend(&mesh.positions);
        merged.normals.extend(&mesh.normals);
        merged.uvs.extend(&mesh.uvs);
        merged.has_uvs |= mesh.has_uvs;
        merged.indices.extend(mesh.indices.iter().map(|i| i + base));
    }
    tangents::compute(&mut merged, method)
        .with_context(|| format!("{}: tangent computation", args.file.display()))?;
    let mut csv = Vec::new();
    tangents::write_csv(&merged, &mut csv)
        .with_context(|| format!("{}: cannot format the CSV", args.out.display()))?;
    write_atomic(&args.out, &csv)?;
    Ok(())
}
