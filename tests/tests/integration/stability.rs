//! The stability and quantization-error views (issue 4, item 6).
//!
//! Both render material-test with every vertex normal replaced by one
//! eye-space direction, n = normalize(0.8, 0, −0.2) (flipped on back faces by
//! the two-sided resolve): with p = c·(q, ·, −1), n·v ∝ −0.8 q − 0.2, so a
//! front face shows n·v > 0 only where q < −0.25 (the left of the frame)
//! and n·v < 0 elsewhere, and every front-face normal points away from the
//! eye (n.z < 0), which `reconstruct-z` cannot store.
//!
//! - The stability view shows its n·v category exactly where the decoded
//!   g-buffer (octahedral f32, decoded on the CPU in f64) has
//!   n·v < `BRDF_MIN_COSINE`, and nowhere else.
//! - The quantization-error view is ≈ 0 for octahedral f32 (max < 0.01°)
//!   and saturates (≥ `QUANTIZATION_ERROR_MAX_DEG`) on the back-facing
//!   visible normals of `reconstruct-z`; the forward pass it needs is
//!   built once and counted in `pipeline_creations`.

use anyhow::{Context, Result, ensure};
use glam::{Mat3, Vec3};
use ubershade_renderer::brdf_guards::MIN_COSINE;
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::gbuffer::GbufferLayout;
use ubershade_renderer::passes::surface_pipelines::pipelines_per_pass;
use ubershade_renderer::scene::{
    BACKGROUND_ID, MaterialModel, NormalEncoding, Precision, Scene, ViewMode, ViewSettings,
};
use ubershade_renderer::shaders::{
    QUANTIZATION_ERROR_MAX_DEG, STABILITY_CATEGORIES, VIEW_LEGEND_HEIGHT_PX, VIEW_LEGEND_WIDTH_PX,
};
use ubershade_renderer::tangents::{self, TangentMethod};
use ubershade_tests::{for_each_backend, for_each_backend_on, output_image, render};

/// Small frames: software rasterizers.
const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

/// material-test with every normal set to one eye-space direction (each
/// object gets its own copy of its mesh, normals in its object space).
fn constant_normal_scene() -> Result<Scene> {
    let mut scene = builtin_scene("material-test")?;
    let n_eye = Vec3::new(0.8, 0.0, -0.2);
    let view = scene.camera.view_matrix();
    let mut meshes = Vec::new();
    for object in &mut scene.objects {
        let mut mesh = scene
            .meshes
            .get(object.mesh)
            .context("object without mesh")?
            .clone();
        // n_eye ∝ (M⁻¹)ᵀ n_object, so n_object ∝ Mᵀ n_eye.
        let m = Mat3::from_mat4(view * object.transform);
        let n_object = (m.transpose() * n_eye).normalize();
        mesh.normals = vec![n_object; mesh.normals.len()];
        object.mesh = meshes.len();
        meshes.push(mesh);
    }
    scene.meshes = meshes;
    Ok(scene)
}

fn in_legend(x: u32, y: u32) -> bool {
    x < VIEW_LEGEND_WIDTH_PX && y < VIEW_LEGEND_HEIGHT_PX
}

/// The byte the view writes for a colour channel (written as is, unorm8).
/// Fails unless every channel of every pixel of `renderer`'s final buffer
/// (the linear radiance read back) is finite: no NaN, no Inf.
fn assert_final_is_finite(renderer: &ubershade_renderer::Renderer, what: &str) -> Result<()> {
    let radiance = renderer.readback().final_radiance()?;
    ensure!(
        radiance.rgba.len() == (radiance.width * radiance.height) as usize,
        "{what}: read back {} pixels",
        radiance.rgba.len()
    );
    let bad = radiance
        .rgba
        .iter()
        .enumerate()
        .flat_map(|(i, texel)| texel.iter().enumerate().map(move |(c, v)| (i, c, *v)))
        .filter(|(_, _, v)| !v.is_finite())
        .collect::<Vec<_>>();
    if let Some((i, c, v)) = bad.first() {
        anyhow::bail!(
            "{what}: {} non-finite values in the final image; first at pixel ({}, {}) channel {c}: {v}",
            bad.len(),
            *i as u32 % radiance.width,
            *i as u32 / radiance.width
        );
    }
    Ok(())
}

fn byte(c: f32) -> i32 {
    (c * 255.0).round() as i32
}

#[test]
fn stability_view_flags_n_dot_v_exactly_where_it_is_below_the_clamp() -> Result<()> {
    let scene = constant_normal_scene()?;
    let view = ViewSettings {
        mode: ViewMode::Stability,
        ..ViewSettings::default()
    };
    let layout = GbufferLayout::new(
        view.precision,
        view.encoding,
        ubershade_renderer::gbuffer::ModelSet::of_materials(&scene.materials),
    );
    let ndotv = STABILITY_CATEGORIES[0].colour.map(byte);
    ensure!(
        STABILITY_CATEGORIES[0].wgsl_name == "NDOTV",
        "first category is n·v"
    );
    for_each_backend(|backend, context| {
        let renderer = render(context, &scene, view, WIDTH, HEIGHT)?;
        let image = output_image(&renderer)?;
        let gbuffer = renderer.readback().gbuffer_all()?;
        ensure!(
            gbuffer.layout == layout,
            "renderer built {:?}",
            gbuffer.layout
        );
        let (mut flagged, mut clear) = (0, 0);
        for (x, y, pixel) in image.enumerate_pixels() {
            if in_legend(x, y) {
                continue;
            }
            let i = (y * WIDTH + x) as usize;
            let s = gbuffer.surface(i);
            let id = s.material_id.abs();
            if s.material_id == BACKGROUND_ID || id == MaterialModel::Unshaded.id() {
                continue;
            }
            let nv = s.normal.dot(-s.position.normalize());
            let shown = (0..3).all(|c| (i32::from(pixel[c]) - ndotv[c]).abs() <= 1);
            // 1e-6: the GPU computes n·v in f32 from the same stored bits;
            // pixels that close to the clamp could go either way.
            if (nv - MIN_COSINE).abs() < 1e-6 {
                continue;
            }
            if nv < MIN_COSINE {
                ensure!(
                    shown,
                    "{backend} ({x}, {y}): n·v = {nv} but shows {pixel:?}"
                );
                flagged += 1;
            } else {
                ensure!(
                    !shown,
                    "{backend} ({x}, {y}): n·v = {nv} but shows the n·v colour"
                );
                clear += 1;
            }
        }
        eprintln!("{backend}: {flagged} pixels with n·v < {MIN_COSINE}, {clear} above");
        // The scene is built so that both occur widely.
        ensure!(
            flagged > 1000 && clear > 1000,
            "flagged {flagged}, clear {clear}"
        );
        Ok(())
    })
}

/// Per covered, non-legend pixel of a quantization-error frame: the red
/// byte, or None on the neutral background checker.
fn heat_reds(image: &image::RgbaImage) -> Vec<(u8, bool)> {
    image
        .enumerate_pixels()
        .filter(|(x, y, _)| !in_legend(*x, *y))
        // The checker is grey ≥ 0.42; the ramp has r ≥ g ≥ b, never a grey
        // but black and white.
        .filter(|(_, _, p)| !(p[0] == p[1] && p[1] == p[2] && p[0] > 64 && p[0] < 192))
        .map(|(_, _, p)| (p[0], p[0] == 255 && p[1] == 255 && p[2] == 255))
        .collect()
}

#[test]
fn quantization_error_is_zero_for_octahedral_f32_and_large_for_reconstruct_z() -> Result<()> {
    let scene = constant_normal_scene()?;
    for_each_backend(|backend, context| {
        for encoding in [NormalEncoding::Octahedral, NormalEncoding::ReconstructZ] {
            let view = ViewSettings {
                mode: ViewMode::QuantizationError,
                encoding,
                ..ViewSettings::default()
            };
            let mut renderer = render(context, &scene, view, WIDTH, HEIGHT)?;
            let after_first = renderer.stats().pipeline_creations;
            // Four deferred pipelines (light culling included) plus a
            // geometry and a forward pipeline per texture set, and on GL
            // the compute fence (passes/compute_fence.rs).
            let fence = u32::from(backend == "gl");
            let expected = 4 + fence + 2 * pipelines_per_pass(&scene.materials);
            ensure!(
                after_first == expected,
                "{after_first} pipelines after the first frame, not {expected}"
            );
            renderer.render(&scene.camera, &view)?;
            ensure!(
                renderer.stats().pipeline_creations == after_first,
                "a second frame created pipelines"
            );
            let reds = heat_reds(&output_image(&renderer)?);
            ensure!(
                reds.len() > 10_000,
                "{backend}: {} covered pixels",
                reds.len()
            );
            let max_red = reds.iter().map(|r| r.0).max().unwrap_or(0);
            let saturated = reds.iter().filter(|r| r.1).count();
            // Below a third of the ramp, red byte r means an angle under
            // (r + 0.5) / 765 of the threshold.
            let bound_deg =
                (f64::from(max_red) + 0.5) / (3.0 * 255.0) * f64::from(QUANTIZATION_ERROR_MAX_DEG);
            eprintln!(
                "{backend} {}: max red byte {max_red} (< {bound_deg:.4}° if below a third of the ramp), \
                 {saturated} of {} pixels ≥ {QUANTIZATION_ERROR_MAX_DEG}°",
                encoding.cli_name(),
                reds.len()
            );
            match encoding {
                // Red byte ≤ 7 ⇔ angle < 7.5 / 765 of the 1° ramp < 0.01°.
                NormalEncoding::Octahedral => {
                    ensure!(max_red <= 7, "{backend}: octahedral f32 red byte {max_red}")
                }
                // Front-face normals (n.z < 0) decode 2·asin(0.243) ≈ 28°
                // away: a large share of the frame saturates.
                _ => ensure!(
                    saturated * 5 > reds.len(),
                    "{backend}: only {saturated} of {} pixels saturated",
                    reds.len()
                ),
            }
        }
        Ok(())
    })
}

/// Both views render on material-test as it is (no NaN, no device error),
/// in every supported g-buffer layout, on every backend.
#[test]
fn both_views_render_material_test_in_every_layout() -> Result<()> {
    for_each_backend_on("material-test", |_, context, scene| {
        for encoding in NormalEncoding::ALL {
            for precision in ubershade_renderer::scene::Precision::ALL {
                for mode in [ViewMode::Stability, ViewMode::QuantizationError] {
                    let view = ViewSettings {
                        mode,
                        encoding,
                        precision,
                        ..ViewSettings::default()
                    };
                    let renderer = render(context, scene, view, WIDTH, HEIGHT)?;
                    output_image(&renderer)?;
                    assert_final_is_finite(
                        &renderer,
                        &format!("{mode:?} {} {}", precision.cli_name(), encoding.cli_name()),
                    )?;
                }
            }
        }
        Ok(())
    })
}

/// material-test with the anisotropic Ward objects' UVs collapsed to one
/// point: tangent generation flags every vertex of their meshes (a
/// fallback frame, no NaN), and nothing else changes.
fn flagged_tangent_scene() -> Result<(Scene, Vec<usize>)> {
    let mut scene = builtin_scene("material-test")?;
    let mut flagged_meshes = Vec::new();
    for object in &mut scene.objects {
        let material = scene
            .materials
            .get(object.material)
            .context("object without material")?;
        if material.model != MaterialModel::WardAniso {
            continue;
        }
        let mut mesh = scene
            .meshes
            .get(object.mesh)
            .context("object without mesh")?
            .clone();
        mesh.uvs = vec![glam::Vec2::splat(0.5); mesh.uvs.len()];
        tangents::compute(&mut mesh, TangentMethod::Seed)?;
        ensure!(
            mesh.flagged_tangent_count() == mesh.vertex_count(),
            "collapsed UVs flag every vertex"
        );
        object.mesh = scene.meshes.len();
        flagged_meshes.push(object.mesh);
        scene.meshes.push(mesh);
    }
    ensure!(
        !flagged_meshes.is_empty(),
        "material-test has anisotropic Ward"
    );
    Ok((scene, flagged_meshes))
}

/// The flagged-tangent category: the flag travels vertex stream → material
/// id → decode, so the read-back g-buffer marks exactly the anisotropic
/// Ward pixels of the collapsed-UV meshes, and the stability view shows the
/// category on them (where no earlier category wins) and nowhere else. The
/// untouched material-test, whose UV-mapped meshes have no flagged vertex,
/// shows it nowhere.
#[test]
fn stability_view_shows_flagged_tangents_where_the_frame_is_a_fallback() -> Result<()> {
    let (scene, _) = flagged_tangent_scene()?;
    let plain = builtin_scene("material-test")?;
    ensure!(
        plain.flagged_tangent_count() == 0,
        "material-test has no flagged vertex"
    );
    let tangent = STABILITY_CATEGORIES
        .iter()
        .position(|c| c.wgsl_name == "TANGENT")
        .context("a TANGENT category")?;
    let colour = STABILITY_CATEGORIES[tangent].colour.map(byte);
    let shows = |p: &image::Rgba<u8>| (0..3).all(|c| (i32::from(p[c]) - colour[c]).abs() <= 1);
    for_each_backend(|backend, context| {
        for precision in Precision::ALL {
            let view = ViewSettings {
                mode: ViewMode::Stability,
                precision,
                ..ViewSettings::default()
            };
            let renderer = render(context, &scene, view, WIDTH, HEIGHT)?;
            assert_final_is_finite(
                &renderer,
                &format!("{backend} {} flagged tangents", precision.cli_name()),
            )?;
            let image = output_image(&renderer)?;
            let gbuffer = renderer.readback().gbuffer_all()?;
            let (mut flagged, mut shown) = (0usize, 0usize);
            for (x, y, pixel) in image.enumerate_pixels() {
                if in_legend(x, y) {
                    continue;
                }
                let s = gbuffer.surface((y * WIDTH + x) as usize);
                let aniso = s.material_id.abs() == MaterialModel::WardAniso.id();
                ensure!(
                    s.tangent_flagged == aniso,
                    "{backend} {precision:?} ({x}, {y}): id {} flagged {}",
                    s.material_id,
                    s.tangent_flagged
                );
                flagged += usize::from(s.tangent_flagged);
                if shows(pixel) {
                    ensure!(
                        s.tangent_flagged,
                        "{backend} ({x}, {y}): shown but not flagged"
                    );
                    shown += 1;
                }
            }
            eprintln!(
                "{backend} {}: {flagged} flagged pixels, {shown} show the flagged-tangent colour",
                precision.cli_name()
            );
            ensure!(flagged > 500, "{backend}: only {flagged} flagged pixels");
            ensure!(
                shown * 2 > flagged,
                "{backend}: the category shows on {shown} of {flagged} flagged pixels"
            );
        }
        let renderer = render(
            context,
            &plain,
            ViewSettings {
                mode: ViewMode::Stability,
                ..ViewSettings::default()
            },
            WIDTH,
            HEIGHT,
        )?;
        let image = output_image(&renderer)?;
        let stray = image
            .enumerate_pixels()
            .filter(|(x, y, p)| !in_legend(*x, *y) && shows(p))
            .count();
        ensure!(
            stray == 0,
            "{backend}: {stray} flagged-tangent pixels on material-test"
        );
        Ok(())
    })
}
