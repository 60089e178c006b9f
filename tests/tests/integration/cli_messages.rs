//! Every error and warning names its file once, in one format (issue 25):
//! the CLI's scene errors, the loader's warnings and the renderer's logged
//! warnings, all as `ubershade: error|warning: <file>: <cause>` lines.

use anyhow::{Context, Result, ensure};

use super::cli::{assert_clean_failure, run, stderr, temp_path};
use ubershade_tests::run_ubershade;

/// How often `name` occurs in `line`.
fn occurrences(line: &str, name: &str) -> usize {
    line.matches(name).count()
}

/// Every error and warning names its file once, in one format: a scene
/// error says the scene's name once (it said it twice behind "loading
/// scene"), and the warnings of every path (the loader's, the renderer's
/// log) are `ubershade: warning: <file>: <cause>` lines, never
/// env_logger's timestamped records.
#[test]
fn errors_and_warnings_name_their_file_once_in_one_format() -> Result<()> {
    let out = temp_path("once.png");
    let out = out.to_str().context("path")?;
    let bad_scene = temp_path("bad-parameter.ron");
    std::fs::write(
        &bad_scene,
        "(name: \"bad\", meshes: [Sphere(radius: 1.0, segments: 8, rings: 4)], \
         materials: [(name: \"m\", model: Ward, alpha: 0.2)], \
         objects: [(name: \"o\", mesh: 0, material: 0)], \
         environment: Some((source: Sky, intensity: -2.0)))",
    )?;
    let scene = bad_scene.to_str().context("path")?;
    let output = run(&["render", "--scene", scene, "--size", "32x24", "--out", out])?;
    assert_clean_failure(&output, "bad-parameter.ron")?;
    let text = stderr(&output);
    let line = text
        .lines()
        .find(|l| l.starts_with("ubershade: error"))
        .unwrap_or_default();
    ensure!(
        occurrences(line, "bad-parameter.ron") == 1,
        "the scene error names the file {} times: {line}",
        occurrences(line, "bad-parameter.ron")
    );
    let missing = "/nonexistent/model.obj";
    let output = run(&["render", "--obj", missing, "--out", out])?;
    let text = stderr(&output);
    ensure!(
        text.lines()
            .filter(|l| l.starts_with("ubershade: error"))
            .all(|l| occurrences(l, missing) == 1),
        "the OBJ error does not name the file once: {text}"
    );

    // Warnings: a model whose material library is missing (the loader's
    // warning) and an environment wider than the renderer keeps (the
    // renderer logs its downscale).
    let dir = temp_path("warnings");
    std::fs::create_dir_all(&dir)?;
    let obj = dir.join("lonely.obj");
    std::fs::write(
        &obj,
        "mtllib absent.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )?;
    let wide = dir.join("wide.hdr");
    let image = image::Rgb32FImage::from_pixel(4096, 4, image::Rgb([0.5, 0.5, 0.5]));
    image::DynamicImage::ImageRgb32F(image).save(&wide)?;
    let text = stderr(&run_ubershade(&[
        "render",
        "--obj",
        obj.to_str().context("path")?,
        "--environment",
        wide.to_str().context("path")?,
        "--ibl",
        "prefiltered",
        "--size",
        "32x24",
        "--out",
        out,
    ])?);
    for (file, what) in [
        ("absent.mtl", "the missing library"),
        ("wide.hdr", "the downscaled environment"),
    ] {
        let lines: Vec<&str> = text.lines().filter(|l| l.contains(file)).collect();
        ensure!(
            lines.len() == 1,
            "{what}: expected one warning naming {file}, got {lines:?} in: {text}"
        );
        ensure!(
            lines[0].starts_with("ubershade: warning: ") && occurrences(lines[0], file) == 1,
            "{what}: the warning is not `ubershade: warning: …` naming {file} once: {:?}",
            lines[0]
        );
    }
    // A scene file's environment is decoded once, by the scene's load; the
    // renderer's upload reuses the map, so its warning prints once (issue
    // 26: it printed twice, once per decode).
    let lit = dir.join("lit.ron");
    std::fs::write(
        &lit,
        "(name: \"lit\", meshes: [Sphere(radius: 1.0, segments: 8, rings: 4)], \
         materials: [(name: \"m\", model: Lambertian)], \
         objects: [(name: \"o\", mesh: 0, material: 0)], \
         environment: Some((source: File(\"wide.hdr\"))))",
    )?;
    let text = stderr(&run_ubershade(&[
        "render",
        "--scene",
        lit.to_str().context("path")?,
        "--spp",
        "1",
        "--size",
        "32x24",
        "--out",
        out,
    ])?);
    let lines: Vec<&str> = text.lines().filter(|l| l.contains("wide.hdr")).collect();
    ensure!(
        lines.len() == 1,
        "a scene's environment file: expected one warning naming wide.hdr, got {lines:?}: \
         was it decoded twice? {text}"
    );
    // (Mesa's own lines, such as lavapipe's conformance notice, are not
    // ours to format: the check is that no log record keeps env_logger's
    // `[time LEVEL module]` form.)
    ensure!(
        !text
            .lines()
            .any(|l| l.starts_with('[') && l.contains(" WARN ")),
        "a warning on stderr is not in the one format: {text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
    Ok(())
}
