//! Every view of every built-in scene against golden images made on
//! lavapipe, compared perceptually with FLIP (nv-flip). A missing golden
//! fails; `UBERSHADE_BLESS=1` writes the goldens from the first backend.
//!
//! Bounds are per view family, each with its reason:
//! - g-buffer data views (diffuse, position, material 1/2, silhouette,
//!   vectors) are exact functions of rasterized attributes: lavapipe and
//!   llvmpipe share one rasterizer, so only edge pixels may differ. Mean
//!   ≤ 0.002, 99th percentile ≤ 0.05.
//! - final images add texture filtering and specular highlights, where a
//!   one-ulp difference in n·h is visible in a sharp lobe: mean ≤ 0.005,
//!   99th percentile ≤ 0.1.
//! - the wireframe overlay is one-pixel aliased lines over dense meshes. GL
//!   and Vulkan rasterize lines by different rules (Bresenham-like versus
//!   diamond-exit), so llvmpipe's lines land a pixel away from lavapipe's
//!   (measured: mean 0.032 on default). Mean ≤ 0.06 still fails when the
//!   overlay is missing or misplaced (≈ 0.2); no percentile bound.

use std::path::PathBuf;

use anyhow::{Context, Result, bail, ensure};
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::scene::ViewMode;
use ubershade_tests::{flip, for_each_backend, output_image, project_root, render};

const WIDTH: u32 = 400;
const HEIGHT: u32 = 225;

/// Whether `view` has goldens: every view except the error views
/// (stability, quantization error, IBL error), which their own tests check
/// by value.
fn has_goldens(view: ViewMode) -> bool {
    !matches!(
        view,
        ViewMode::Stability | ViewMode::QuantizationError | ViewMode::IblError
    )
}

/// (mean, p99) FLIP bounds for a view (see the module doc).
fn bounds(view: ViewMode, wireframe: bool) -> (f32, f32) {
    match (view, wireframe) {
        (_, true) => (0.06, 1.0),
        (ViewMode::Final, false) => (0.005, 0.1),
        _ => (0.002, 0.05),
    }
}

fn golden_path(scene: &str, view: ViewMode, wireframe: bool) -> PathBuf {
    let suffix = if wireframe { "-wireframe" } else { "" };
    project_root()
        .join("tests/goldens")
        .join(format!("{scene}-{}{suffix}.png", view.cli_name()))
}

fn check_scene(name: &str) -> Result<()> {
    let scene = builtin_scene(name)?;
    let bless = std::env::var("UBERSHADE_BLESS").is_ok_and(|v| v == "1");
    let mut blessed = false;
    let mut cases: Vec<(ViewMode, bool)> = ViewMode::ALL
        .into_iter()
        .filter(|v| has_goldens(*v))
        .map(|v| (v, false))
        .collect();
    cases.push((ViewMode::Final, true));
    for_each_backend(|backend, context| {
        let mut failures = Vec::new();
        for (view_mode, wireframe) in &cases {
            let mut view = scene.view;
            view.mode = *view_mode;
            view.wireframe = *wireframe;
            let image = output_image(&render(context, &scene, view, WIDTH, HEIGHT)?)?;
            let path = golden_path(name, *view_mode, *wireframe);
            if bless && !blessed {
                image
                    .save(&path)
                    .with_context(|| format!("writing {}", path.display()))?;
                continue;
            }
            if !path.is_file() {
                failures.push(format!(
                    "{}: golden is missing (run with UBERSHADE_BLESS=1 on lavapipe)",
                    path.display()
                ));
                continue;
            }
            let golden = image::open(&path)
                .with_context(|| format!("reading {}", path.display()))?
                .to_rgba8();
            let stats = flip(&golden, &image)?;
            let (mean_bound, p99_bound) = bounds(*view_mode, *wireframe);
            eprintln!(
                "{backend} {}: FLIP mean {:.5} p99 {:.4} max {:.4}",
                path.display(),
                stats.mean,
                stats.p99,
                stats.max
            );
            if stats.mean > mean_bound || stats.p99 > p99_bound {
                let failed = std::env::temp_dir().join(format!(
                    "ubershade-failed-{backend}-{}",
                    path.file_name()
                        .map(|f| f.to_string_lossy().into_owned())
                        .unwrap_or_default()
                ));
                let _ = image.save(&failed);
                failures.push(format!(
                    "{}: FLIP mean {:.5} (≤ {mean_bound}), p99 {:.4} (≤ {p99_bound}); this render is at {}",
                    path.display(), stats.mean, stats.p99, failed.display()
                ));
            }
        }
        blessed = blessed || bless;
        if !failures.is_empty() {
            bail!("{}", failures.join("\n"));
        }
        Ok(())
    })?;
    ensure!(
        !bless || blessed,
        "UBERSHADE_BLESS=1 but no backend could render"
    );
    Ok(())
}

#[test]
fn golden_default() -> Result<()> {
    check_scene("default")
}

#[test]
fn golden_many_lights() -> Result<()> {
    check_scene("many-lights")
}

#[test]
fn golden_material_test() -> Result<()> {
    check_scene("material-test")
}
