//! The white furnace on spheres (issue 13, item 4): under uniform radiance
//! 1 with no point light and ambient 0, a pixel of the reference path is
//! the directional albedo of its material at its n·v. For every model of
//! the material-model table (`MODELS`, and each Ward variant) at four
//! widths of its lobe's kind (kd = 0, ks = 1: the specular lobe alone; a
//! model without a lobe with kd = 1), pixels at n·v from 0.95 down to 0.1 are compared with the
//! CPU quadrature of `reference/energy.rs` (at the pixel's own view
//! direction in its tangent frame, so anisotropic lobes are measured at
//! their azimuth). The reference must agree within 1 % (+ 1e-3 absolute)
//! at `FURNACE_SPP` samples per pixel. The prefiltered path's value at the
//! same pixels is printed beside them: its error is a figure, bounded here
//! only loosely so a broken fast path still fails.
//!
//! The table also asserts GGX's single-scattering loss at α = 1; 1992
//! Ward's gain past 1 lies beyond θ = 89.5° (docs/accuracy-brdf.md), finer
//! than a sphere's pixels, so a plane seen at grazing shows it
//! (`ward_1992_gains_energy_at_grazing_and_bounded_ward_does_not`).

use std::path::Path;

use anyhow::{Context, Result, ensure};
use glam::DVec3;
use ubershade_renderer::environment::{Environment, IblPath};
use ubershade_renderer::material_models::{BrdfLobe, LobeWidth, MODELS};
use ubershade_renderer::reference::deferred::surface_brdf_params;
use ubershade_renderer::reference::energy::{directional_albedo_towards, furnace_albedo_towards};
use ubershade_renderer::scene::{BACKGROUND_ID, MaterialModel, Scene, ViewSettings};
use ubershade_renderer::scene_file::SceneFile;
use ubershade_tests::for_each_backend;

const WIDTH: u32 = 288;
const HEIGHT: u32 = 96;
/// Samples per pixel of the reference path.
const FURNACE_SPP: u32 = 1024;
/// Sphere radius and centres (x) in world space; the camera looks down −z.
const RADIUS: f64 = 0.75;
const CENTRES_X: [f64; 4] = [-3.3, -1.1, 1.1, 3.3];
/// The n·v each compared pixel is nearest to.
const TARGET_COSINES: [f64; 5] = [0.95, 0.7, 0.45, 0.2, 0.1];
/// The prefiltered path's largest furnace error (isotropic models, n·v ≥
/// 0.2) a working fast path stays under: not a target, a tripwire.
const PREFILTERED_SANITY_BOUND: f64 = 0.05;
/// The filtered path's tripwire under the furnace (every model,
/// anisotropic ones included, n·v ≥ 0.2). Its 32 fixed points integrate
/// the broadest lobes least well: measured worst 16.8 % (Cook-Torrance at
/// m = 1, n·v 0.45); at most 6 % for widths up to 0.5 but at grazing
/// (docs/environment.md). A pdf off by a constant factor exceeds it.
const FILTERED_SANITY_BOUND: f64 = 0.2;
/// Polar nodes of the CPU quadrature.
const QUADRATURE_NODES: usize = 256;

/// The four widths each sphere row takes, by the kind of the model's lobe
/// width (its row of the material-model table): RON fields of the width
/// parameters.
fn sweep_widths(width: LobeWidth) -> [String; 4] {
    match width {
        LobeWidth::None => std::array::from_fn(|_| String::new()),
        LobeWidth::BlinnPhongExponent(e) => {
            [1000.0, 100.0, 10.0, 1.0].map(|v| format!("{}: {v:?}", e.name()))
        }
        LobeWidth::Isotropic(a) => [0.05, 0.2, 0.5, 1.0].map(|v| format!("{}: {v:?}", a.name())),
        LobeWidth::Anisotropic(x, y) => [(0.05, 0.5), (0.5, 0.05), (0.2, 0.2), (1.0, 1.0)]
            .map(|(vx, vy)| format!("{}: {vx:?}, {}: {vy:?}", x.name(), y.name())),
    }
}

/// The sphere rows, from the material-model table: (label, RON material
/// fields) per model and Ward variant. A model with a specular lobe gets
/// four spheres of the lobe alone (kd = 0, ks = 1) at the widths of its
/// kind; one without gets one sphere of kd = 1; the unshaded model, which
/// reflects nothing, none.
fn sweeps() -> Vec<(String, Vec<String>)> {
    let mut rows = Vec::new();
    for spec in MODELS {
        let model = format!("{:?}", spec.model);
        match spec.lobe {
            BrdfLobe::Unlit => {}
            BrdfLobe::DiffuseOnly => rows.push((
                spec.cli_name.to_owned(),
                vec![format!("model: {model}, diffuse: (1.0, 1.0, 1.0)")],
            )),
            BrdfLobe::DiffuseAndSpecular => {
                let variants: &[(&str, &str)] = if spec.ward_variant {
                    &[("", ""), (" bounded", ", variant: Bounded")]
                } else {
                    &[("", "")]
                };
                for (suffix, variant) in variants {
                    let spheres = sweep_widths(spec.lobe_width).map(|width| {
                        format!(
                            "model: {model}, diffuse: (0.0, 0.0, 0.0), specular: (1.0, 1.0, 1.0), {width}{variant}"
                        )
                    });
                    rows.push((format!("{}{suffix}", spec.cli_name), spheres.to_vec()));
                }
            }
        }
    }
    rows
}

/// Whether a sphere's material is anisotropic (its two widths differ).
fn is_anisotropic(material: &str) -> bool {
    let value = |name: &str| {
        material
            .split(&format!("{name}: "))
            .nth(1)
            .and_then(|rest| rest.split([',', ' ']).next())
            .map(str::to_owned)
    };
    let (x, y) = (value("alpha_x"), value("alpha_y"));
    x.is_some() && x != y
}

/// The spheres of `materials` in a row under the white furnace.
fn furnace_scene(materials: &[String], path: IblPath) -> Result<Scene> {
    let materials_ron: String = materials
        .iter()
        .enumerate()
        .map(|(i, m)| format!("(name: \"m{i}\", {m}),\n"))
        .collect();
    let objects: String = (0..materials.len())
        .map(|i| {
            format!(
                "(name: \"s{i}\", mesh: 0, material: {i}, translation: ({}, 0.0, 0.0)),\n",
                CENTRES_X[i]
            )
        })
        .collect();
    let text = format!(
        "(name: \"furnace\", meshes: [Sphere(radius: {RADIUS}, segments: 128, rings: 64)],
          materials: [{materials_ron}], objects: [{objects}], lights: [],
          camera: (target: (0.0, 0.0, 0.0), distance: 11.0, yaw: 0.0, pitch: 0.0, fov_y_degrees: 26.0, near: 0.1, far: 100.0),
          ambient: (0.0, 0.0, 0.0), background: (0.0, 0.0, 0.0))"
    );
    let origin = Path::new("furnace");
    let mut scene = SceneFile::parse(&text, origin)?.build(Path::new("."), origin)?;
    scene.environment = Some(Environment {
        path,
        ..Environment::white_furnace()
    });
    Ok(scene)
}

/// Renders `scene` lit by its environment alone until the reference path
/// holds `spp` samples per pixel; returns the view, the g-buffer and the sums.
fn converge(
    context: &ubershade_renderer::gpu::GpuContext,
    scene: &Scene,
    spp: u32,
    (width, height): (u32, u32),
) -> Result<(
    ViewSettings,
    ubershade_renderer::readback::GbufferReadback,
    ubershade_renderer::renderer::EnvironmentSums,
)> {
    let view = ViewSettings {
        spp,
        environment_only: true,
        ..scene.view
    };
    let mut renderer = context.uploaded_renderer(scene, view, width, height)?;
    renderer.environment_mut().set_samples_per_frame(64);
    while renderer.environment().needs_samples(&view) {
        renderer.render(&scene.camera, &view)?;
    }
    let gbuffer = renderer.readback().gbuffer_all()?;
    let sums = renderer
        .readback()
        .environment_sums()?
        .context("the furnace has an environment")?;
    Ok((view, gbuffer, sums))
}

/// Per sphere, the pixel nearest each target n·v: (sphere, target, pixel index).
fn furnace_pixels(
    gbuffer: &ubershade_renderer::readback::GbufferReadback,
    scene: &Scene,
    spheres: usize,
) -> Vec<(usize, f64, usize)> {
    let view = scene.camera.view_matrix().as_dmat4();
    let mut out = Vec::new();
    for (k, x) in CENTRES_X.iter().take(spheres).enumerate() {
        let centre = view.transform_point3(DVec3::new(*x, 0.0, 0.0));
        for target in TARGET_COSINES {
            let best = (0..gbuffer.final_radiance.len())
                .filter_map(|i| {
                    let s = gbuffer.surface(i);
                    if s.material_id == BACKGROUND_ID
                        || (s.position - centre).length() > RADIUS + 0.05
                    {
                        return None;
                    }
                    let nv = s.normal.dot((-s.position).normalize());
                    Some(((nv - target).abs(), i))
                })
                .min_by(|a, b| a.0.total_cmp(&b.0));
            if let Some((_, i)) = best {
                out.push((k, target, i));
            }
        }
    }
    out
}

#[test]
fn the_white_furnace_on_spheres_is_the_directional_albedo_of_every_model() -> Result<()> {
    for_each_backend(|backend, context| {
        let mut table = vec![
            "| model | sphere | n·v | quadrature | reference ± σ | prefiltered | prefiltered error | filtered error |"
                .to_owned(),
            "|---|---|---|---|---|---|---|---|".to_owned(),
        ];
        let mut ggx_rough_normal = f64::NAN;
        let mut worst_reference = 0.0f64;
        let mut worst_prefiltered = 0.0f64;
        let mut worst_filtered = 0.0f64;
        for (label, materials) in sweeps() {
            let scene = furnace_scene(&materials, IblPath::Reference)?;
            let (view, gbuffer, sums) = converge(context, &scene, FURNACE_SPP, (WIDTH, HEIGHT))?;
            ensure!(sums.samples == FURNACE_SPP, "{} samples", sums.samples);

            let fast_scene = furnace_scene(&materials, IblPath::Prefiltered)?;
            let mut fast = context.uploaded_renderer(&fast_scene, view, WIDTH, HEIGHT)?;
            fast.render(&fast_scene.camera, &view)?;
            let fast_gbuffer = fast.readback().gbuffer_all()?;
            let filtered_scene = furnace_scene(&materials, IblPath::Filtered)?;
            let mut filtered = context.uploaded_renderer(&filtered_scene, view, WIDTH, HEIGHT)?;
            filtered.render(&filtered_scene.camera, &view)?;
            let filtered_gbuffer = filtered.readback().gbuffer_all()?;

            let pixels = furnace_pixels(&gbuffer, &scene, materials.len());
            ensure!(
                pixels.len() == materials.len() * TARGET_COSINES.len(),
                "{label}: found {} of the furnace pixels",
                pixels.len()
            );
            for (sphere, _target, i) in pixels {
                let s = gbuffer.surface(i);
                let (x, y) = (i as u32 % WIDTH, i as u32 / WIDTH);
                let n = s.normal;
                let v = (-s.position).normalize();
                let nv = n.dot(v);
                let params = surface_brdf_params(&s);
                let model = MaterialModel::from_id(s.material_id).context("a model id")?;
                let local = if model.needs_tangent() {
                    let t = s.tangent();
                    let sign = if s.material_id < 0 { -1.0 } else { 1.0 };
                    let b = sign * n.cross(t);
                    DVec3::new(v.dot(t), v.dot(b), nv)
                } else {
                    DVec3::new((1.0 - nv * nv).max(0.0).sqrt(), 0.0, nv)
                };
                let want = furnace_albedo_towards(&params, local, QUADRATURE_NODES)[1];
                let (mean, error) = sums.mean_and_error(x, y);
                let got = mean[1];
                let off = (got - want).abs();
                let bound = 0.01 * want.abs() + 1e-3;
                worst_reference = worst_reference.max(off / bound);
                ensure!(
                    off <= bound,
                    "{backend} {label} sphere {sphere} pixel ({x}, {y}) n·v {nv:.3}: reference {got:.5} ± {:.5} vs quadrature {want:.5} (off {:.2} %, more than 1 %)",
                    error[1],
                    100.0 * off / want.abs().max(1e-9)
                );
                let prefiltered = f64::from(fast_gbuffer.final_radiance[i][1]);
                let fast_error = (prefiltered - want) / want.abs().max(1e-9);
                if nv >= 0.2 && !is_anisotropic(&materials[sphere]) {
                    worst_prefiltered = worst_prefiltered.max(fast_error.abs());
                }
                let filtered_error = (f64::from(filtered_gbuffer.final_radiance[i][1]) - want)
                    / want.abs().max(1e-9);
                if nv >= 0.2 {
                    worst_filtered = worst_filtered.max(filtered_error.abs());
                }
                if label == MaterialModel::Ggx.cli_name() && sphere == 3 && nv > 0.9 {
                    ggx_rough_normal = got;
                }
                table.push(format!(
                    "| {label} | {} | {nv:.3} | {want:.4} | {got:.4} ± {:.4} | {prefiltered:.4} | {:+.1} % | {:+.1} % |",
                    materials[sphere]
                        .split_once("specular: (1.0, 1.0, 1.0), ")
                        .map_or("kd = 1", |(_, roughness)| roughness),
                    error[1],
                    100.0 * fast_error,
                    100.0 * filtered_error
                ));
            }
        }
        println!(
            "{backend}: white furnace at {FURNACE_SPP} spp, green channel (worst reference |Δ| / (1 % + 1e-3) = {worst_reference:.2}; worst prefiltered error at n·v ≥ 0.2: {:.1} %; worst filtered: {:.1} %)\n{}",
            100.0 * worst_prefiltered,
            100.0 * worst_filtered,
            table.join("\n")
        );
        ensure!(
            ggx_rough_normal < 0.9,
            "GGX at α = 1 kept {ggx_rough_normal:.4} of the energy at normal incidence: the single-scattering loss is missing"
        );
        // The fast path's error is a figure; only a broken path exceeds this
        // (isotropic models; the anisotropic ones are approximations).
        ensure!(
            worst_prefiltered < PREFILTERED_SANITY_BOUND,
            "the prefiltered path is off by {:.1} % under the furnace at n·v ≥ 0.2",
            100.0 * worst_prefiltered
        );
        ensure!(
            worst_filtered < FILTERED_SANITY_BOUND,
            "the filtered path is off by {:.1} % under the furnace at n·v ≥ 0.2",
            100.0 * worst_filtered
        );
        Ok(())
    })
}

/// The α of the compensated GGX spheres.
const COMPENSATED_ALPHAS: [f64; 4] = [0.1, 0.4, 0.7, 1.0];
/// The compensated lobe's furnace tolerance (issue 26 part 4: 1.00 ± 1 %).
const COMPENSATED_TOLERANCE: f64 = 0.01;

/// GGX with F0 = 1 and the multiple-scattering compensation reflects all
/// the furnace's light at every α, on the reference and the prefiltered
/// path (1.00 ± 1 % at every compared n·v); the filtered path's value is
/// printed and held to its tripwire. Without the compensation the same
/// spheres keep the single-scattering loss (1 − ln 2 at α = 1 is asserted
/// by the sweep above).
#[test]
fn compensated_ggx_reflects_all_the_furnace_light_at_every_roughness() -> Result<()> {
    for_each_backend(|backend, context| {
        let materials: Vec<String> = COMPENSATED_ALPHAS
            .iter()
            .map(|a| {
                format!(
                    "model: Ggx, diffuse: (0.0, 0.0, 0.0), specular: (1.0, 1.0, 1.0), alpha_x: {a}, alpha_y: {a}, multiscatter: true"
                )
            })
            .collect();
        let scene = furnace_scene(&materials, IblPath::Reference)?;
        let (view, gbuffer, sums) = converge(context, &scene, FURNACE_SPP, (WIDTH, HEIGHT))?;
        let mut fast = Vec::new();
        for path in [IblPath::Prefiltered, IblPath::Filtered] {
            let fast_scene = furnace_scene(&materials, path)?;
            let mut renderer = context.uploaded_renderer(&fast_scene, view, WIDTH, HEIGHT)?;
            renderer.render(&fast_scene.camera, &view)?;
            fast.push(renderer.readback().gbuffer_all()?);
        }
        // The compensation turned on by an edit (the inspector's checkbox)
        // lights exactly as uploaded with it: the renderer fills its table
        // when a material first needs it.
        let single: Vec<String> = materials
            .iter()
            .map(|m| m.replace(", multiscatter: true", ""))
            .collect();
        let edited_scene = furnace_scene(&single, IblPath::Filtered)?;
        let mut edited = context.uploaded_renderer(&edited_scene, view, WIDTH, HEIGHT)?;
        edited.render(&edited_scene.camera, &view)?;
        let compensated = furnace_scene(&materials, IblPath::Filtered)?;
        for (index, material) in compensated.materials.iter().enumerate() {
            edited.apply(ubershade_renderer::renderer::Edit::Material {
                index,
                material: Box::new(material.clone()),
            })?;
        }
        edited.render(&edited_scene.camera, &view)?;
        ensure!(
            edited.readback().gbuffer_all()?.final_radiance == fast[1].final_radiance,
            "{backend}: compensated GGX turned on by an edit does not light as uploaded with it"
        );
        let mut rows = vec!["| α | n·v | reference ± σ | prefiltered | filtered |".to_owned()];
        let (mut worst_reference, mut worst_prefiltered, mut worst_filtered) =
            (0.0f64, 0.0f64, 0.0f64);
        for (sphere, _target, i) in furnace_pixels(&gbuffer, &scene, materials.len()) {
            let s = gbuffer.surface(i);
            let nv = s.normal.dot((-s.position).normalize());
            let (x, y) = (i as u32 % WIDTH, i as u32 / WIDTH);
            let (mean, error) = sums.mean_and_error(x, y);
            let prefiltered = f64::from(fast[0].final_radiance[i][1]);
            let filtered = f64::from(fast[1].final_radiance[i][1]);
            let alpha = COMPENSATED_ALPHAS[sphere];
            rows.push(format!(
                "| {alpha} | {nv:.3} | {:.4} ± {:.4} | {prefiltered:.4} | {filtered:.4} |",
                mean[1], error[1]
            ));
            worst_reference = worst_reference.max((mean[1] - 1.0).abs());
            worst_prefiltered = worst_prefiltered.max((prefiltered - 1.0).abs());
            if nv >= 0.2 {
                worst_filtered = worst_filtered.max((filtered - 1.0).abs());
            }
            ensure!(
                (mean[1] - 1.0).abs() <= COMPENSATED_TOLERANCE,
                "{backend}: compensated GGX α {alpha} at n·v {nv:.3}: the reference reflects {:.4} ± {:.4} of the furnace, not 1 ± 1 %",
                mean[1],
                error[1]
            );
            ensure!(
                (prefiltered - 1.0).abs() <= COMPENSATED_TOLERANCE,
                "{backend}: compensated GGX α {alpha} at n·v {nv:.3}: the prefiltered path reflects {prefiltered:.4} of the furnace, not 1 ± 1 %"
            );
        }
        println!(
            "{backend}: compensated GGX (F0 = 1) under the furnace, green channel: worst |1 − x| reference {:.2} %, prefiltered {:.2} %, filtered {:.2} % (n·v ≥ 0.2)\n{}",
            100.0 * worst_reference,
            100.0 * worst_prefiltered,
            100.0 * worst_filtered,
            rows.join("\n")
        );
        ensure!(
            worst_filtered < FILTERED_SANITY_BOUND,
            "{backend}: the filtered path's compensated GGX is off by {:.1} % under the furnace",
            100.0 * worst_filtered
        );
        Ok(())
    })
}

/// A large plane of `material` seen at grazing (camera 0.2 above it),
/// under the white furnace.
fn grazing_plane_scene(material: &str) -> Result<Scene> {
    let text = format!(
        "(name: \"grazing\", meshes: [Plane(size_x: 2000.0, size_z: 2000.0, subdivisions: 1)],
          materials: [(name: \"m\", {material})], objects: [(name: \"plane\", mesh: 0, material: 0)], lights: [],
          camera: (target: (0.0, 0.0, 0.0), distance: 10.0, yaw: 0.0, pitch: 0.02, fov_y_degrees: 20.0, near: 0.05, far: 5000.0),
          ambient: (0.0, 0.0, 0.0), background: (0.0, 0.0, 0.0))"
    );
    let origin = Path::new("grazing");
    let mut scene = SceneFile::parse(&text, origin)?.build(Path::new("."), origin)?;
    scene.environment = Some(Environment::white_furnace());
    Ok(scene)
}

/// The furnace values of the plane's pixel row nearest n·v = `target`,
/// averaged over the row: (mean n·v, quadrature, reference mean, σ of the
/// reference mean). One pixel's σ at grazing is ~3 % at `GRAZING_SPP`
/// (the integrand's 1/√(n·v)); a row's pixels share n·v within 0.1 % and
/// are independent samples, so the row's mean is √64 times tighter.
fn grazing_row(
    context: &ubershade_renderer::gpu::GpuContext,
    material: &str,
    target: f64,
) -> Result<(f64, f64, f64, f64)> {
    let scene = grazing_plane_scene(material)?;
    let (width, height) = GRAZING_SIZE;
    let (_, gbuffer, sums) = converge(context, &scene, GRAZING_SPP, GRAZING_SIZE)?;
    let plane_nv = |i: usize| -> Option<f64> {
        let s = gbuffer.surface(i);
        if s.material_id == BACKGROUND_ID {
            return None;
        }
        let nv = s.normal.dot((-s.position).normalize());
        (nv > 0.0).then_some(nv)
    };
    let (_, nearest) = (0..gbuffer.final_radiance.len())
        .filter_map(|i| plane_nv(i).map(|nv| ((nv - target).abs(), i)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .context("no plane pixel")?;
    let row = nearest as u32 / width;
    ensure!(row < height, "pixel {nearest} outside the image");
    let (mut nv_sum, mut want_sum, mut got_sum, mut variance_sum, mut count) =
        (0.0, 0.0, 0.0, 0.0, 0.0);
    for x in 0..width {
        let i = (row * width + x) as usize;
        let Some(nv) = plane_nv(i) else { continue };
        let want = directional_albedo_towards(
            &surface_brdf_params(&gbuffer.surface(i)),
            DVec3::new((1.0 - nv * nv).max(0.0).sqrt(), 0.0, nv),
            QUADRATURE_NODES,
        )[1];
        let (mean, error) = sums.mean_and_error(x, row);
        nv_sum += nv;
        want_sum += want;
        got_sum += mean[1];
        variance_sum += error[1] * error[1];
        count += 1.0;
    }
    ensure!(count >= 32.0, "row {row} has only {count} plane pixels");
    Ok((
        nv_sum / count,
        want_sum / count,
        got_sum / count,
        variance_sum.sqrt() / count,
    ))
}

/// 1992 Ward (α = 0.5, kd = 0, ks = 1) reflects more than it receives at
/// θ ≈ 89.9° (n·v ≈ 0.0015), on the GPU reference as in the quadrature;
/// the bounded variant stays below 1 there. The reference's claims are
/// statistical: "above 1" means above by more than `SIGMAS` σ, "not above
/// 1" means not above by more than `SIGMAS` σ (the bounded variant's
/// quadrature, 0.990, is too close to 1 for noise to separate the two).
#[test]
fn ward_1992_gains_energy_at_grazing_and_bounded_ward_does_not() -> Result<()> {
    for_each_backend(|backend, context| {
        let specular = "diffuse: (0.0, 0.0, 0.0), specular: (1.0, 1.0, 1.0), alpha: 0.5";
        for (variant, above_one) in [("Ward1992", true), ("Bounded", false)] {
            let material = format!("model: Ward, {specular}, variant: {variant}");
            let (nv, want, got, sigma) = grazing_row(context, &material, GRAZING_COSINE)?;
            println!(
                "{backend}: {variant} α = 0.5 at n·v = {nv:.5} (a row's mean): quadrature {want:.4}, reference {got:.4} ± {sigma:.4}"
            );
            let tolerance = GRAZING_TOLERANCE * want;
            ensure!(
                SIGMAS * sigma <= tolerance,
                "{backend} {variant}: the reference's σ {sigma:.4} is too large to test a {:.0} % tolerance",
                100.0 * GRAZING_TOLERANCE
            );
            ensure!(
                (got - want).abs() <= tolerance,
                "{backend} {variant} at n·v {nv:.5}: reference {got:.4} ± {sigma:.4} vs quadrature {want:.4}"
            );
            let significantly_above_one = got - SIGMAS * sigma > 1.0;
            let holds = if above_one {
                want > 1.0 && significantly_above_one
            } else {
                want < 1.0 && !significantly_above_one
            };
            ensure!(
                holds,
                "{backend} {variant} at n·v {nv:.5}: albedo {got:.4} ± {sigma:.4} (quadrature {want:.4}) should {} 1",
                if above_one { "exceed" } else { "stay below" }
            );
        }
        Ok(())
    })
}

/// Samples per pixel at grazing (the integrand's 1/√(n·v) makes it the
/// hardest place to converge).
const GRAZING_SPP: u32 = 4096;
/// The grazing plane's image: its rows are what `grazing_row` averages.
const GRAZING_SIZE: (u32, u32) = (64, 256);
/// The n·v of the grazing row: past cos 89.9°, where 1992 Ward passes 1.
const GRAZING_COSINE: f64 = 1.2e-3;
/// The reference's tolerance there.
const GRAZING_TOLERANCE: f64 = 0.03;
/// How many standard errors a statistical claim about the reference needs.
const SIGMAS: f64 = 4.0;
