//! The command line as tests and benchmarks call it (DESIGN.md §4): exit
//! codes, one-line errors that name the file and the cause, and the images
//! `render` writes.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use anyhow::{Context, Result, ensure};
use ubershade_tests::{
    corpus_dir_for, for_each_backend, for_each_backend_on, render, run_ubershade, ubershade_bin,
};

pub(super) fn run(args: &[&str]) -> Result<Output> {
    Ok(Command::new(ubershade_bin()?)
        .args(args)
        .stdin(Stdio::null())
        .output()?)
}

fn run_with_stdin(args: &[&str], input: &str) -> Result<Output> {
    let mut child = Command::new(ubershade_bin()?)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()?;
    child
        .stdin
        .take()
        .context("stdin")?
        .write_all(input.as_bytes())?;
    Ok(child.wait_with_output()?)
}

pub(super) fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// A failure must be a non-zero exit with an error line naming `needle`, and never a panic.
pub(super) fn assert_clean_failure(output: &Output, needle: &str) -> Result<()> {
    let text = stderr(output);
    ensure!(
        !output.status.success(),
        "expected failure, got success; stderr: {text}"
    );
    ensure!(
        !text.contains("panicked") && !text.contains("RUST_BACKTRACE"),
        "panic output: {text}"
    );
    let error_lines: Vec<&str> = text
        .lines()
        .filter(|l| l.starts_with("ubershade: error"))
        .collect();
    ensure!(
        error_lines.len() == 1,
        "expected one error line, got: {text}"
    );
    ensure!(
        error_lines[0].contains(needle),
        "error line {:?} does not name {needle:?}",
        error_lines[0]
    );
    Ok(())
}

pub(super) fn temp_path(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("ubershade-cli-{}-{name}", std::process::id()))
}

const VIEWS: [&str; 9] = [
    "final",
    "diffuse",
    "position",
    "material1",
    "material2",
    "silhouette",
    "normals",
    "tangents",
    "bitangents",
];

#[test]
fn render_writes_every_view_of_every_scene() -> Result<()> {
    for scene in ["default", "many-lights", "material-test"] {
        for view in VIEWS {
            let out = temp_path(&format!("{scene}-{view}.png"));
            run_ubershade(&[
                "render",
                "--scene",
                scene,
                "--view",
                view,
                "--size",
                "160x90",
                "--out",
                out.to_str().context("path")?,
            ])?;
            let image = image::open(&out)?.to_rgba8();
            ensure!(
                image.dimensions() == (160, 90),
                "{scene} {view}: size {:?}",
                image.dimensions()
            );
            if view == "silhouette" {
                ensure!(
                    image.pixels().all(|p| p.0[..3] == [0, 0, 0]),
                    "{scene}: silhouette is not black"
                );
            } else if !(scene == "many-lights" && view == "material2") {
                // (many-lights is all Lambertian, whose material 2 is empty.)
                ensure!(
                    image.pixels().any(|p| p.0[..3] != [0, 0, 0]),
                    "{scene} {view}: image is black"
                );
            }
            std::fs::remove_file(&out)?;
        }
    }
    Ok(())
}

#[test]
fn normals_view_at_the_centre_of_a_facing_sphere_is_plus_z() -> Result<()> {
    // The mirrored case (scale x = −1) turns outside faces clockwise; the
    // two-sided flip must still give the outward normal.
    for (name, scale) in [
        ("plain", "(1.0, 1.0, 1.0)"),
        ("mirrored", "(-1.0, 1.0, 1.0)"),
    ] {
        let scene = temp_path(&format!("sphere-{name}.ron"));
        std::fs::write(
            &scene,
            format!(
                r#"(
                    meshes: [Sphere(radius: 1.0, segments: 128, rings: 64)],
                    materials: [(name: "white", model: Lambertian)],
                    objects: [(name: "sphere", mesh: 0, material: 0, scale: {scale})],
                    lights: [(position: (0.0, 0.0, 5.0))],
                    camera: (target: (0.0, 0.0, 0.0), distance: 4.0, yaw: 0.0, pitch: 0.0),
                )"#
            ),
        )?;
        let out = temp_path(&format!("sphere-{name}-normals.png"));
        let output = run(&[
            "render",
            "--scene",
            scene.to_str().context("path")?,
            "--view",
            "normals",
            "--size",
            "101x101",
            "--out",
            out.to_str().context("path")?,
        ])?;
        ensure!(output.status.success(), "{name}: {}", stderr(&output));
        let image = image::open(&out)?.to_rgba8();
        let centre = image.get_pixel(50, 50).0;
        // 0.5 + 0.5·(0, 0, 1) = (0.5, 0.5, 1.0), i.e. about (128, 128, 255) in 8 bits.
        ensure!(
            (i32::from(centre[0]) - 128).abs() <= 2
                && (i32::from(centre[1]) - 128).abs() <= 2
                && centre[2] >= 253,
            "{name}: centre normal colour {centre:?}, expected ≈ (128, 128, 255)"
        );
    }
    Ok(())
}

fn obj_files(folder: &Path) -> Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(folder)
        .with_context(|| format!("{}", folder.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "obj"))
        .collect();
    files.sort();
    Ok(files)
}

#[test]
fn render_obj_works_for_the_corpus_real_and_tangent_stress_meshes() -> Result<()> {
    let Some(corpus) =
        corpus_dir_for("render_obj_works_for_the_corpus_real_and_tangent_stress_meshes")?
    else {
        return Ok(());
    };
    let mut files = obj_files(&corpus.join("meshes/real"))?;
    files.extend(obj_files(&corpus.join("meshes/tangent-stress"))?);
    ensure!(
        files.len() >= 8,
        "expected the real and tangent-stress meshes, found {files:?}"
    );
    for file in files {
        for view in ["final", "tangents"] {
            let out = temp_path("obj.png");
            run_ubershade(&[
                "render",
                "--obj",
                file.to_str().context("path")?,
                "--view",
                view,
                "--size",
                "128x96",
                "--out",
                out.to_str().context("path")?,
            ])?;
            let image = image::open(&out)?.to_rgba8();
            ensure!(
                image.pixels().any(|p| p.0 != image.get_pixel(0, 0).0),
                "{} {view}: the model is not visible",
                file.display()
            );
        }
    }
    Ok(())
}

#[test]
fn bad_input_fails_with_one_line_naming_the_cause() -> Result<()> {
    let out = temp_path("x.png");
    let out = out.to_str().context("path")?;
    assert_clean_failure(
        &run(&["render", "--scene", "no-such-scene", "--out", out])?,
        "no-such-scene",
    )?;
    assert_clean_failure(
        &run(&["render", "--obj", "/nonexistent/model.obj", "--out", out])?,
        "/nonexistent/model.obj",
    )?;
    assert_clean_failure(
        &run(&["render", "--out", "/tmp/ubershade-x.jpg"])?,
        "ubershade-x.jpg",
    )?;
    assert_clean_failure(
        &run(&["render", "--view", "sideways", "--out", out])?,
        "sideways",
    )?;
    assert_clean_failure(&run(&["render", "--size", "0x10", "--out", out])?, "--size")?;
    assert_clean_failure(
        &run(&["render", "--tonemap", "filmic", "--out", out])?,
        "filmic",
    )?;
    for (args, named) in [
        (&["--environment", "night"][..], "night"),
        (&["--environment", "uniform:1,2"][..], "uniform:1,2"),
        (
            &["--environment", "/nonexistent/studio.hdr"][..],
            "/nonexistent/studio.hdr",
        ),
        (&["--env-intensity", "2"][..], "--env-intensity"),
        (
            &["--environment", "sky", "--env-intensity", "-1"][..],
            "--env-intensity -1",
        ),
        (&["--environment", "sky", "--spp", "0"][..], "--spp 0"),
        (&["--ibl", "prefiltered"][..], "--ibl needs an environment"),
        (
            &["--environment", "sky", "--ibl", "raytraced"][..],
            "raytraced",
        ),
    ] {
        let mut full = vec!["render", "--size", "32x24"];
        full.extend_from_slice(args);
        full.extend_from_slice(&["--out", out]);
        assert_clean_failure(&run(&full)?, named)?;
    }
    assert_clean_failure(
        &run(&["render", "--exposure", "-99", "--out", out])?,
        "--exposure -99",
    )?;
    assert_clean_failure(
        &run(&["render", "--out", "/nonexistent-dir/x.png"])?,
        "/nonexistent-dir/x.png",
    )?;
    assert_clean_failure(
        &run(&[
            "bench",
            "--lighting",
            "candles",
            "--out",
            "/tmp/ubershade-bench-x",
        ])?,
        "candles",
    )?;
    assert_clean_failure(&run(&["brdf", "--material", "glass"])?, "glass")?;
    assert_clean_failure(
        &run_with_stdin(&["brdf", "--material", "ward", "--param", "alpha=abc"], "")?,
        "alpha",
    )?;
    assert_clean_failure(
        &run_with_stdin(&["brdf", "--material", "ward"], "{\"l\":[0,0,1]}\n")?,
        "stdin line 1",
    )?;
    let bad_scene = temp_path("bad.ron");
    std::fs::write(&bad_scene, "( meshes: [Teapot] )")?;
    assert_clean_failure(
        &run(&[
            "render",
            "--scene",
            bad_scene.to_str().context("path")?,
            "--out",
            out,
        ])?,
        "bad.ron",
    )?;
    Ok(())
}

#[test]
fn brdf_cpu_and_gpu_backends_agree_through_the_cli() -> Result<()> {
    // 10,000 deterministic direction pairs over the upper hemisphere
    // (SplitMix64), as the issue asks, through the real binary.
    const PAIRS: usize = 10_000;
    let mut state = 0x5EED_u64;
    let mut next = move || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut hemisphere = move || {
        let z: f64 = next().max(1e-3);
        let phi = std::f64::consts::TAU * next();
        let r = (1.0 - z * z).max(0.0).sqrt();
        [r * phi.cos(), r * phi.sin(), z]
    };
    let mut input = String::new();
    for _ in 0..PAIRS {
        let (l, v) = (hemisphere(), hemisphere());
        input += &serde_json::json!({ "l": l, "v": v }).to_string();
        input.push('\n');
    }
    for (material, params) in [
        ("unshaded", vec!["color=0.5,0.4,0.3"]),
        ("lambertian", vec!["diffuse=0.5,0.4,0.3"]),
        ("blinn-phong", vec!["exponent=50", "specular=0.5,0.5,0.5"]),
        ("cook-torrance", vec!["m=0.3", "n=1.8"]),
        ("ward", vec!["alpha=0.2"]),
        (
            "ward-aniso",
            vec!["alpha_x=0.1", "alpha_y=0.4", "variant=bounded"],
        ),
        (
            "ggx",
            vec!["alpha_x=0.1", "alpha_y=0.4", "specular=0.9,0.5,0.04"],
        ),
        ("ggx", vec!["alpha_x=0.02", "alpha_y=0.02"]),
    ] {
        let mut args = vec!["brdf", "--material", material];
        for p in &params {
            args.extend(["--param", p]);
        }
        let cpu = run_with_stdin(&[args.as_slice(), &["--backend", "cpu"]].concat(), &input)?;
        ensure!(cpu.status.success(), "{material} cpu: {}", stderr(&cpu));
        let gpu = run_with_stdin(&[args.as_slice(), &["--backend", "gpu"]].concat(), &input)?;
        ensure!(gpu.status.success(), "{material} gpu: {}", stderr(&gpu));
        let parse = |o: &Output| -> Result<Vec<[f64; 3]>> {
            String::from_utf8_lossy(&o.stdout)
                .lines()
                .map(|l| {
                    let value: serde_json::Value = serde_json::from_str(l)?;
                    let f = value["f"].as_array().context("no f")?;
                    let c = |i: usize| {
                        f.get(i)
                            .and_then(serde_json::Value::as_f64)
                            .context("component")
                    };
                    Ok([c(0)?, c(1)?, c(2)?])
                })
                .collect()
        };
        let (cpu, gpu) = (parse(&cpu)?, parse(&gpu)?);
        ensure!(
            cpu.len() == PAIRS && gpu.len() == PAIRS,
            "{material}: {} / {} output lines",
            cpu.len(),
            gpu.len()
        );
        for (i, (c, g)) in cpu.iter().zip(&gpu).enumerate() {
            for k in 0..3 {
                // 1e-4 relative (the issue's bound); the 1e-9 absolute term only
                // covers f32 underflow of exp() in far lobe tails.
                ensure!(
                    (c[k] - g[k]).abs() <= 1e-4 * c[k].abs() + 1e-9,
                    "{material} line {i}: cpu {c:?} gpu {g:?}"
                );
            }
        }
    }
    Ok(())
}

/// `render --out x.exr` (DESIGN.md §4): the final image's linear radiance
/// as 32-bit float RGBA, before exposure and tone mapping. The file read
/// back equals the final buffer an in-process renderer reads back from the
/// same scene and size, on every backend, within 1e-6 relative (f32 in,
/// f32 out: measured exact).
#[test]
fn render_writes_the_final_radiance_as_float_exr() -> Result<()> {
    let (width, height) = (240u32, 135u32);
    for_each_backend_on("material-test", |backend, context, scene| {
        let out = temp_path(&format!("material-test-{backend}.exr"));
        let output = Command::new(ubershade_bin()?)
            .args([
                "render",
                "--scene",
                "material-test",
                "--size",
                "240x135",
                "--out",
            ])
            .arg(&out)
            .env("WGPU_BACKEND", backend)
            .stdin(Stdio::null())
            .output()?;
        ensure!(
            output.status.success(),
            "render failed: {}",
            stderr(&output)
        );
        let decoded = image::open(&out).with_context(|| format!("reading {}", out.display()))?;
        let _ = std::fs::remove_file(&out);
        ensure!(
            matches!(decoded, image::DynamicImage::ImageRgba32F(_)),
            "the EXR holds {:?}, not 32-bit float RGBA",
            decoded.color()
        );
        let decoded = decoded.to_rgba32f();
        ensure!(
            decoded.dimensions() == (width, height),
            "size {:?}",
            decoded.dimensions()
        );
        let renderer = render(context, scene, scene.view, width, height)?;
        let expected = renderer.readback().final_radiance()?;
        let (mut worst, mut compared, mut above_one) = (0.0f64, 0usize, 0usize);
        for (got, want) in decoded.as_raw().iter().zip(expected.rgba.iter().flatten()) {
            let (got, want) = (f64::from(*got), f64::from(*want));
            let relative = (got - want).abs() / got.abs().max(want.abs()).max(1e-6);
            worst = worst.max(relative);
            compared += 1;
            above_one += usize::from(want > 1.0);
        }
        eprintln!(
            "{backend}: EXR {width}x{height}: {compared} values vs the final buffer, max relative \
             difference {worst:e}; {above_one} values above 1 (linear HDR, not clamped)"
        );
        ensure!(
            compared == (width * height * 4) as usize,
            "{compared} values compared"
        );
        ensure!(
            worst <= 1e-6,
            "the EXR differs from the final buffer by {worst:e} relative"
        );
        Ok(())
    })
}

/// Both environment paths and the ibl-error view through the real binary:
/// the prefiltered image's mean luminance is the reference's within 10 %
/// (material-test under the sky, lights on); the ibl-error view is black on
/// the Lambertian floor (the irradiance map is accurate there) and red to
/// white where the fast path fails (glossy and anisotropic lobes).
#[test]
fn render_takes_both_environment_paths_and_the_ibl_error_view() -> Result<()> {
    for_each_backend(|backend, _| {
        let render = |extra: &[&str], name: &str| -> Result<PathBuf> {
            let out = temp_path(&format!("{backend}-{name}"));
            let mut args = vec![
                "render",
                "--scene",
                "material-test",
                "--environment",
                "sky",
                "--size",
                "160x90",
            ];
            args.extend_from_slice(extra);
            args.extend_from_slice(&["--out", out.to_str().context("path")?]);
            let output = Command::new(ubershade_bin()?)
                .args(&args)
                .env("WGPU_BACKEND", backend)
                .stdin(Stdio::null())
                .output()?;
            ensure!(output.status.success(), "{args:?}: {}", stderr(&output));
            Ok(out)
        };
        let mean_luminance = |path: &Path| -> Result<f64> {
            let image = image::open(path)?.to_rgba32f();
            let sum: f64 = image
                .pixels()
                .map(|p| {
                    0.2126 * f64::from(p.0[0])
                        + 0.7152 * f64::from(p.0[1])
                        + 0.0722 * f64::from(p.0[2])
                })
                .sum();
            Ok(sum / f64::from(image.width() * image.height()))
        };
        let reference = render(&["--ibl", "reference", "--spp", "256"], "reference.exr")?;
        let prefiltered = render(&["--ibl", "prefiltered"], "prefiltered.exr")?;
        let (want, got) = (mean_luminance(&reference)?, mean_luminance(&prefiltered)?);
        eprintln!("{backend}: mean luminance reference {want:.4}, prefiltered {got:.4}");
        ensure!(
            (got - want).abs() <= 0.1 * want,
            "prefiltered mean luminance {got:.4} vs reference {want:.4}"
        );
        let error = render(&["--view", "ibl-error", "--spp", "64"], "ibl-error.png")?;
        let image = image::open(&error)?.to_rgb8();
        // The floor, bottom centre.
        let floor = image.get_pixel(80, 86).0;
        ensure!(
            floor.iter().all(|c| *c < 40),
            "ibl-error on the Lambertian floor is {floor:?}, not near black"
        );
        // Below the legend (whose ramp is hot by design).
        let hot = image
            .enumerate_pixels()
            .filter(|(_, y, p)| {
                *y >= ubershade_renderer::shaders::VIEW_LEGEND_HEIGHT_PX
                    && p.0[0] > 128
                    && p.0[2] < 100
            })
            .count();
        ensure!(
            hot * 100 >= (160 * 90),
            "ibl-error shows {hot} hot pixels: the glossy errors are missing"
        );
        for path in [reference, prefiltered, error] {
            let _ = std::fs::remove_file(path);
        }
        Ok(())
    })
}
