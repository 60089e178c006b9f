//! Tests of `loading`.

use std::path::{Path, PathBuf};

use super::*;
use crate::scene::{MaterialModel, Param};
use tempfile::TempDir;

type TestResult = Result<(), Box<dyn std::error::Error>>;

/// Writes `text` to `name` inside `dir` (making its folders); its path.
fn write_in(dir: &TempDir, name: &str, text: &str) -> std::io::Result<PathBuf> {
    let path = dir.path().join(name);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent)?;
    }
    std::fs::write(&path, text)?;
    Ok(path)
}

const QUAD: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

#[test]
fn obj_without_normals_or_uvs_gets_smooth_normals() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = write_in(&dir, "quad.obj", &format!("{QUAD}f 1 2 3 4\n"))?;
    let model = load_obj(&path)?;
    assert_eq!(model.meshes.len(), 1);
    let mesh = &model.meshes[0];
    assert_eq!(mesh.triangle_count(), 2);
    assert!(!mesh.has_uvs);
    assert_eq!(mesh.uvs.len(), 4);
    assert!(mesh.tangents.is_empty());
    for n in &mesh.normals {
        assert!((*n - glam::Vec3::Z).length() < 1e-6, "{n}");
    }
    assert_eq!(model.materials.len(), 1);
    assert_eq!(model.materials[0].model, MaterialModel::Lambertian);
    assert_eq!(model.mesh_materials, vec![0]);
    assert!(model.warnings.is_empty(), "{:?}", model.warnings);
    Ok(())
}

#[test]
fn obj_with_normals_and_uvs_flips_v() -> TestResult {
    let dir = tempfile::tempdir()?;
    let text = format!("{QUAD}vt 0 0\nvt 1 0\nvt 1 0.25\nvn 0 0 2\nf 1/1/1 2/2/1 3/3/1\n");
    let model = load_obj(&write_in(&dir, "tri.obj", &text)?)?;
    let mesh = &model.meshes[0];
    assert!(mesh.has_uvs);
    assert_eq!(mesh.vertex_count(), 3);
    let third = mesh
        .positions
        .iter()
        .position(|p| *p == glam::Vec3::new(1.0, 1.0, 0.0))
        .ok_or("vertex")?;
    assert_eq!(mesh.uvs[third], glam::Vec2::new(1.0, 0.75));
    // The given normal is used (normalized), not regenerated.
    assert!(mesh.normals.iter().all(|n| *n == glam::Vec3::Z));
    Ok(())
}

#[test]
fn mixed_attributes_and_degenerates_warn() -> TestResult {
    let dir = tempfile::tempdir()?;
    let text = format!("{QUAD}vt 0 0\nvn 0 0 1\nf 1/1/1 2//1 3\nf 1 1 2\nf 1 2 3 4\n");
    let model = load_obj(&write_in(&dir, "mixed.obj", &text)?)?;
    let mesh = &model.meshes[0];
    assert_eq!(mesh.normals.len(), mesh.vertex_count());
    assert_eq!(mesh.uvs.len(), mesh.vertex_count());
    assert!(
        mesh.indices
            .iter()
            .all(|&i| (i as usize) < mesh.vertex_count())
    );
    assert!(mesh.normals.iter().all(|n| n.is_finite()));
    assert!(
        model
            .warnings
            .iter()
            .any(|w| w.contains("mixed.obj") && w.contains("degenerate")),
        "{:?}",
        model.warnings
    );
    Ok(())
}

#[test]
fn bad_files_are_errors_naming_the_file() -> TestResult {
    let dir = tempfile::tempdir()?;
    let cases = [
        ("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"),
        ("oob.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"),
        ("lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n"),
        ("empty.obj", "# nothing\n"),
    ];
    for (name, text) in cases {
        match load_obj(&write_in(&dir, name, text)?) {
            Ok(m) => panic!("{name} loaded: {:?}", m.warnings),
            Err(e) => assert!(e.to_string().contains(name), "{name}: {e}"),
        }
    }
    match load_obj(dir.path()) {
        Ok(_) => panic!("a folder loaded"),
        Err(e) => assert!(e.to_string().contains("not a regular file"), "{e}"),
    }
    Ok(())
}

#[test]
fn missing_mtl_is_a_warning() -> TestResult {
    let dir = tempfile::tempdir()?;
    std::fs::create_dir_all(dir.path().join("folder.mtl"))?;
    let text = format!("mtllib missing.mtl\nmtllib folder.mtl\nusemtl red\n{QUAD}f 1 2 3\n");
    let model = load_obj(&write_in(&dir, "m.obj", &text)?)?;
    assert_eq!(model.materials.len(), 1);
    assert_eq!(model.materials[0].model, MaterialModel::Lambertian);
    assert_eq!(model.warnings.len(), 2, "{:?}", model.warnings);
    assert!(model.warnings.iter().all(|w| w.contains("m.obj")));
    Ok(())
}

fn load_with_mtl(dir: &TempDir, mtl: &str) -> Result<LoadedModel, Box<dyn std::error::Error>> {
    write_in(dir, "m.mtl", mtl)?;
    let text = format!("mtllib m.mtl\n{QUAD}usemtl a\nf 1 2 3\nusemtl b\nf 1 3 4\n");
    Ok(load_obj(&write_in(dir, "m.obj", &text)?)?)
}

fn material<'a>(model: &'a LoadedModel, name: &str) -> Result<&'a Material, String> {
    model
        .materials
        .iter()
        .find(|m| m.name == name)
        .ok_or(format!("no material {name}"))
}

#[test]
fn mtl_illum_maps_to_lambertian_and_blinn_phong() -> TestResult {
    let dir = tempfile::tempdir()?;
    let model = load_with_mtl(
        &dir,
        "newmtl a\nillum 1\nKd 0.2 0.4 0.6\nKs 1 1 1\nNs 30\n\nnewmtl b\nillum 2\nKd 0.5 0.5 0.5\nKs 0.3 0.2 0.1\nNs 120\n",
    )?;
    let a = material(&model, "a")?;
    assert_eq!(a.model, MaterialModel::Lambertian);
    assert_eq!(a.diffuse, [0.2, 0.4, 0.6]);
    let b = material(&model, "b")?;
    assert_eq!(b.model, MaterialModel::BlinnPhong);
    assert_eq!(b.specular, [0.3, 0.2, 0.1]);
    assert_eq!(b.exponent, 120.0);
    assert_eq!(model.meshes.len(), 2);
    let names: Vec<&str> = model
        .mesh_materials
        .iter()
        .map(|&i| model.materials[i].name.as_str())
        .collect();
    assert_eq!(names, vec!["a", "b"]);
    Ok(())
}

#[test]
fn mtl_without_illum_uses_ks_and_ns() -> TestResult {
    let dir = tempfile::tempdir()?;
    let model = load_with_mtl(
        &dir,
        "newmtl a\nKs 0.5 0.5 0.5\nNs 10\nnewmtl b\nKs 0 0 0\nNs 10\n",
    )?;
    assert_eq!(material(&model, "a")?.model, MaterialModel::BlinnPhong);
    assert_eq!(material(&model, "b")?.model, MaterialModel::Lambertian);
    Ok(())
}

#[test]
fn mtl_pbr_extension_maps_to_cook_torrance_and_ward() -> TestResult {
    let dir = tempfile::tempdir()?;
    let model = load_with_mtl(
        &dir,
        "newmtl a\nillum 2\nPr 0.0001\nNi 1.8\nnewmtl b\nPr 0.3\naniso 0.8\n",
    )?;
    let a = material(&model, "a")?;
    assert_eq!(a.model, MaterialModel::CookTorrance);
    assert_eq!(
        a.m,
        crate::brdf_guards::M_RANGE.0 as f32,
        "m is clamped into its range"
    );
    assert_eq!(a.n, 1.8);
    let b = material(&model, "b")?;
    assert_eq!(b.model, MaterialModel::WardAniso);
    let aspect = (1.0f32 - 0.9 * 0.8).sqrt();
    assert!(
        (b.alpha_x - 0.3 / aspect).abs() < 1e-6 && (b.alpha_y - 0.3 * aspect).abs() < 1e-6,
        "{b:?}"
    );
    Ok(())
}

fn write_png(path: &Path, rgb: [u8; 3]) -> TestResult {
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent)?;
    }
    image::RgbImage::from_pixel(2, 2, image::Rgb(rgb)).save(path)?;
    Ok(())
}

#[test]
fn mtl_texture_with_options_and_backslashes_resolves() -> TestResult {
    let dir = tempfile::tempdir()?;
    write_png(&dir.path().join("tex/diffuse map.png"), [255, 0, 0])?;
    write_png(&dir.path().join("gloss.png"), [9, 9, 9])?;
    let mtl = "newmtl a\nillum 2\nmap_Kd -bm 0.5 -s 1 1 1 tex\\diffuse map.png\nmap_Ks C:\\art\\gloss.png\n\
               map_Ns -clamp on gloss.png\nnewmtl b\nmap_Kd tex\\diffuse map.png\nmap_Ks missing.png\n";
    let model = load_with_mtl(&dir, mtl)?;
    let a = material(&model, "a")?;
    let b = material(&model, "b")?;
    let kd = a.texture(Param::Diffuse).ok_or("map_Kd not bound")?;
    assert_eq!(model.textures[kd].rgba8[..4], [255, 0, 0, 255]);
    assert_eq!(
        b.texture(Param::Diffuse),
        Some(kd),
        "shared texture decoded once"
    );
    let ks = a.texture(Param::Specular).ok_or("map_Ks not bound")?;
    assert_eq!(a.texture(Param::Exponent), Some(ks));
    assert_eq!(a.scale(Param::Exponent), 255.0);
    assert_eq!(model.textures.len(), 2);
    assert_eq!(b.texture(Param::Specular), None);
    assert_eq!(model.warnings.len(), 1, "{:?}", model.warnings);
    assert!(model.warnings[0].contains("m.mtl") && model.warnings[0].contains("missing.png"));
    Ok(())
}

#[test]
fn lossy_utf8_bom_and_nul_load_with_warnings() -> TestResult {
    let dir = tempfile::tempdir()?;
    let mut bytes = b"\xEF\xBB\xBFo caf\xE9\n".to_vec();
    bytes.extend_from_slice(QUAD.as_bytes());
    bytes.extend_from_slice(b"f 1 2 3\0\n");
    let path = dir.path().join("latin1.obj");
    std::fs::write(&path, &bytes)?;
    let model = load_obj(&path)?;
    assert_eq!(model.meshes[0].triangle_count(), 1);
    assert_eq!(model.warnings.len(), 2, "{:?}", model.warnings);
    assert!(model.warnings[0].contains("latin1.obj") && model.warnings[0].contains("UTF-8"));
    assert!(model.warnings[1].contains("NUL"));
    let utf16: Vec<u8> = format!("{QUAD}f 1 2 3\n")
        .encode_utf16()
        .flat_map(u16::to_le_bytes)
        .collect();
    let path = dir.path().join("wide.obj");
    std::fs::write(&path, utf16)?;
    match load_obj(&path) {
        Ok(_) => panic!("UTF-16 loaded"),
        Err(e) => {
            assert!(e.to_string().contains("wide.obj") && e.to_string().contains("UTF-16"))
        }
    }
    Ok(())
}

/// An OBJ of `line` repeated one past `limit` is refused before tobj
/// parses it, with an error naming the file and the limit.
fn assert_over_limit_refused(line: &str, limit: usize, what: &str) -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = write_in(&dir, "over.obj", &line.repeat(limit + 1))?;
    let Err(e) = load_obj(&path) else {
        panic!("a model over the {what} limit loaded");
    };
    let e = e.to_string();
    assert!(
        e.contains("over.obj") && e.contains(&limit.to_string()),
        "the {what} refusal names neither the file nor the limit: {e}"
    );
    Ok(())
}

#[test]
fn too_many_vertices_are_refused_before_parsing() -> TestResult {
    assert_over_limit_refused("v 0 0 0\n", MAX_OBJ_VERTICES, "vertex")
}

#[test]
fn references_outside_the_model_folder_are_refused() -> TestResult {
    let dir = tempfile::tempdir()?;
    write_png(&dir.path().join("outside.png"), [1, 2, 3])?;
    write_in(&dir, "outside.mtl", "newmtl a\nKd 1 0 0\n")?;
    let model_dir = dir.path().join("model");
    write_png(&model_dir.join("ok.png"), [9, 9, 9])?;
    std::fs::write(
        model_dir.join("m.mtl"),
        "newmtl a\nmap_Kd ../outside.png\nmap_Ks /etc/shadow\nmap_Ns ..\\model\\ok.png\n",
    )?;
    let obj = model_dir.join("m.obj");
    std::fs::write(
        &obj,
        format!("mtllib ../outside.mtl\nmtllib m.mtl\nusemtl a\n{QUAD}f 1 2 3\n"),
    )?;
    let model = load_obj(&obj)?;
    let a = material(&model, "a")?;
    assert_eq!(
        a.texture(Param::Diffuse),
        None,
        "../outside.png must not be read"
    );
    assert_eq!(a.texture(Param::Specular), None);
    let ns = a
        .texture(Param::Exponent)
        .ok_or("map_Ns inside the folder")?;
    assert_eq!(model.textures[ns].rgba8[..3], [9, 9, 9]);
    assert_eq!(model.textures.len(), 1);
    let joined = model.warnings.join("\n");
    assert!(
        joined.contains("outside.mtl") && joined.contains("outside the model"),
        "{joined}"
    );
    assert!(
        joined.contains("outside.png") && joined.contains("refused"),
        "{joined}"
    );
    assert!(
        joined.contains("shadow") && joined.contains("not found"),
        "{joined}"
    );
    Ok(())
}

#[test]
fn undecodable_texture_is_a_warning() -> TestResult {
    let dir = tempfile::tempdir()?;
    write_in(&dir, "junk.png", "this is not a png")?;
    let model = load_with_mtl(&dir, "newmtl a\nmap_Kd junk.png\nnewmtl b\n")?;
    assert_eq!(material(&model, "a")?.texture(Param::Diffuse), None);
    assert!(
        model.warnings.iter().any(|w| w.contains("junk.png")),
        "{:?}",
        model.warnings
    );
    Ok(())
}

#[test]
fn too_many_objects_are_refused_before_parsing() -> TestResult {
    assert_over_limit_refused("o part\n", MAX_OBJ_OBJECTS, "object")
}

#[test]
fn a_load_cancelled_while_parsing_stops_in_the_parse() -> TestResult {
    use std::sync::Arc;
    use std::time::{Duration, Instant};
    let dir = tempfile::tempdir()?;
    // ~20 MB of small objects (within MAX_OBJ_OBJECTS), each with a
    // comment line: tobj takes a while over it.
    let mut text = String::new();
    let comment = format!("# {}\n", "x".repeat(80));
    for i in 0..MAX_OBJ_OBJECTS / 2 {
        text += &format!("o p{i}\n{comment}v 0 0 {i}\nv 1 0 {i}\nv 0 1 {i}\nf -3 -2 -1\n");
    }
    let path = write_in(&dir, "big.obj", &text)?;
    let progress = Arc::new(LoadProgress::new());
    let (thread_progress, thread_path) = (progress.clone(), path.clone());
    let load = std::thread::spawn(move || {
        load_obj_progress(&thread_path, &TextureLimits::default(), &thread_progress)
    });
    let start = Instant::now();
    while progress.stage() != LoadStage::PARSE.name {
        assert!(
            !load.is_finished() && start.elapsed() < Duration::from_secs(60),
            "the load ended, or never reached the parse"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    progress.cancel();
    let result = load.join().map_err(|_| "the load panicked")?;
    assert!(
        matches!(result, Err(crate::RendererError::Cancelled)),
        "the load went on: {:?}",
        result.map(|m| m.meshes.len())
    );
    // Cancelled at the parse's first report, it reads on to the next
    // check only (every MiB); allow three.
    let parse = LoadStage::PARSE;
    let within = (3 << 20) as f32 / text.len() as f32;
    assert!(
        progress.fraction() <= parse.start + (parse.end - parse.start) * within,
        "it parsed on after the cancel: {} of the bar, {} would be 3 MiB into the parse",
        progress.fraction(),
        parse.start + (parse.end - parse.start) * within
    );
    Ok(())
}
