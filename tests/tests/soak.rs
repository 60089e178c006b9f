//! Soak (issue 6, item 8): [`frames`] frames (2,000 by default,
//! `UBERSHADE_SOAK_FRAMES`; `.ci/run` sets 10,000) on a small target while a seeded
//! random schedule edits every material model's parameters through the
//! renderer's edit path (Ward's alpha_x / alpha_y included), switches
//! between every view (wireframe on and off) and culling mode, and loads and unloads models:
//! the built-in scenes and an OBJ read from disk (the corpus bunny where
//! `UBERSHADE_CORPUS` has one, else a generated torus written as OBJ).
//!
//! Every [`FRAMES_PER_READBACK`] frames the final image is rendered and
//! read back, and must not be blank (one flat colour).
//!
//! It asserts that no frame, edit or read-back fails, that the device
//! reported no uncaptured (validation) error and was not lost, and that the
//! process's resident memory in use (VmRSS after the allocator's free
//! pages are returned: [`resident_in_use_bytes`]) grows by at most
//! [`RSS_GROWTH_BOUND`] between the warm-up frame and the last one. It prints one summary line
//! per backend; docs/reliability-gpu.md records the figures.
//!
//! A test binary of its own, with this one test: VmRSS is the process's,
//! so a GPU test running beside it in the same process (the integration
//! binary runs its tests on parallel threads) would count as growth. CI
//! once failed that way: 20.6 MiB "grown" while the stability tests ran.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail, ensure};
use ubershade_renderer::builtin::{builtin_scene, obj_scene};
use ubershade_renderer::gpu::GpuContext;
use ubershade_renderer::primitives::torus;
use ubershade_renderer::random::SplitMix64;
use ubershade_renderer::scene::{
    Culling, Material, MaterialModel, Scene, ViewMode, ViewSettings, WardVariant,
};
use ubershade_renderer::testdata::corpus_dir_if_present;
use ubershade_renderer::{Edit, Renderer};
use ubershade_tests::for_each_backend;

/// Frames per backend when `UBERSHADE_SOAK_FRAMES` is not set: a default
/// `cargo test` stays short; `.ci/run` runs the 10,000.
const DEFAULT_FRAMES: u64 = 2_000;

/// Frames per backend: `UBERSHADE_SOAK_FRAMES`, else [`DEFAULT_FRAMES`];
/// never fewer than twice the warm-up, so the growth is measured over as
/// many frames as the warm-up at least.
fn frames() -> u64 {
    std::env::var("UBERSHADE_SOAK_FRAMES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_FRAMES)
        .max(2 * WARM_UP_FRAMES)
}
/// RSS is first sampled after this many frames: the allocator pools and
/// driver caches the schedule reaches exist by then.
const WARM_UP_FRAMES: u64 = 500;
/// Target size: small, so the soak measures leaks and not fill rate.
const WIDTH: u32 = 64;
const HEIGHT: u32 = 48;
/// A new scene is loaded (and the previous one dropped) this often.
const FRAMES_PER_SCENE: u64 = 100;
/// The view mode or wireframe changes this often.
const FRAMES_PER_VIEW: u64 = 7;
/// The final image is read back (and checked not to be blank) this often.
const FRAMES_PER_READBACK: u64 = 250;
/// Seed of the schedule: a failure replays exactly.
const SEED: u64 = 0x5eed_2024_0006;
/// Allowed growth of the memory in use ([`resident_in_use_bytes`]) from
/// the warm-up sample to the last one, in bytes. Both samples are taken in
/// the same state (the first scene just loaded, its default view rendered),
/// so scene sizes do not enter. Every shader variant the schedule can meet
/// is compiled before the first sample ([`warm_up_every_variant`]): their
/// first compilations grew 8.9–12.3 MiB over CI's 10,000 frames when they
/// were met after it. With the warm-up, 10,000 frames grew 5.49 MiB on
/// Vulkan and 1.24 MiB on GL (docs/reliability-gpu.md; what remains grows
/// with pipeline creations, about 0.7 KiB each, and the view and texture-set
/// variants the warm-up does not visit). The bound is the worst measured
/// plus 2.5 MiB (45 %). A leak of 1 KiB a frame adds 9.3 MiB over CI's
/// 9,500 measured frames and fails it on either backend (broken on
/// purpose: docs/reliability-gpu.md); the default 2,000 frames catch
/// 5.5 KiB a frame. Before the storage-buffer fix lavapipe leaked 2–6 MB
/// per frame.
const RSS_GROWTH_BOUND: u64 = 8 << 20;

/// The soak's draws from the shared generator.
trait SoakDraws {
    /// Uniform in [lo, hi).
    fn range(&mut self, lo: f32, hi: f32) -> f32;
    fn colour(&mut self) -> [f32; 3];
}

impl SoakDraws for SplitMix64 {
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next_f32()
    }

    fn colour(&mut self) -> [f32; 3] {
        [self.next_f32(), self.next_f32(), self.next_f32()]
    }
}

/// VmRSS of this process in bytes (Linux `/proc/self/status`), after
/// handing the C allocator's free pages back to the kernel (glibc's
/// `malloc_trim(0)`): memory in use, not heap that glibc keeps free for
/// later. Untrimmed, the samples measured the allocator's history: at frame
/// 500, 68 MiB of the 212 MiB resident was free heap, and the same binary
/// "grew" 8 MiB in one 10,000-frame run and 36 MiB in another
/// (docs/reliability-gpu.md). A leak is in use, so it still counts.
fn resident_in_use_bytes() -> Result<u64> {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: malloc_trim only returns free pages of glibc's heap to the
    // kernel; it reads no pointer of ours and frees nothing in use.
    unsafe {
        libc::malloc_trim(0);
    }
    status_bytes("VmRSS:")
}

/// A `/proc/self/status` line in bytes (`VmRSS:`, `VmHWM:` are in KiB).
fn status_bytes(key: &str) -> Result<u64> {
    let status = std::fs::read_to_string("/proc/self/status")
        .context("/proc/self/status: cannot read the resident set size")?;
    let line = status
        .lines()
        .find(|l| l.starts_with(key))
        .with_context(|| format!("/proc/self/status has no {key} line"))?;
    let kib: u64 = line
        .split_whitespace()
        .nth(1)
        .and_then(|v| v.parse().ok())
        .with_context(|| format!("/proc/self/status: unreadable {line:?}"))?;
    Ok(kib * 1024)
}

fn mib(bytes: u64) -> f64 {
    bytes as f64 / f64::from(1 << 20)
}

/// The OBJ the soak loads: the corpus bunny (read only, never removed), or
/// a torus generated into the temp folder (`true`: the soak removes it).
fn soak_obj() -> Result<(PathBuf, bool)> {
    if let Some(bunny) = corpus_dir_if_present()
        .map(|dir| dir.join("meshes/real/bunny.obj"))
        .filter(|bunny| bunny.is_file())
    {
        return Ok((bunny, false));
    }
    let path = std::env::temp_dir().join(format!("ubershade-soak-{}.obj", std::process::id()));
    write_obj(&path)?;
    Ok((path, true))
}

/// A torus as OBJ text (positions, UVs, normals, faces), for machines
/// without the corpus.
fn write_obj(path: &Path) -> Result<()> {
    use std::fmt::Write as _;
    let mesh = torus(1.0, 0.35, 48, 24);
    let mut text = String::from("# ubershade soak: a generated torus\n");
    for p in &mesh.positions {
        writeln!(text, "v {} {} {}", p.x, p.y, p.z)?;
    }
    for uv in &mesh.uvs {
        writeln!(text, "vt {} {}", uv.x, uv.y)?;
    }
    for n in &mesh.normals {
        writeln!(text, "vn {} {} {}", n.x, n.y, n.z)?;
    }
    for face in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [face[0] + 1, face[1] + 1, face[2] + 1];
        writeln!(text, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}")?;
    }
    std::fs::write(path, text).with_context(|| format!("{}: cannot write", path.display()))
}

/// The scenes the soak switches between.
enum SceneSource {
    Builtin(&'static str),
    Obj(PathBuf),
}

impl SceneSource {
    /// Loads the scene (an OBJ is read and parsed again each time).
    fn load(&self) -> Result<Scene> {
        match self {
            SceneSource::Builtin(name) => Ok(builtin_scene(name)?),
            SceneSource::Obj(path) => Ok(obj_scene(path)?.0),
        }
    }
}

/// A material of model `model` with every parameter of that model drawn
/// at random from its documented range (and a bit beyond, where the
/// renderer's guards clamp).
fn random_material(rng: &mut SplitMix64, base: &Material, model: MaterialModel) -> Material {
    let mut material = base.clone();
    material.model = model;
    material.color = rng.colour();
    material.diffuse = rng.colour();
    material.specular = rng.colour();
    material.exponent = rng.range(0.0, 2000.0);
    material.m = rng.range(0.0, 1.2);
    material.n = rng.range(1.0, 4.0);
    material.alpha = rng.range(0.0, 1.1);
    material.alpha_x = rng.range(0.0, 1.1);
    material.alpha_y = rng.range(0.0, 1.1);
    material.variant = if rng.next_f32() < 0.5 {
        WardVariant::Ward1992
    } else {
        WardVariant::Bounded
    };
    material
}

/// What a soak run did.
#[derive(Default)]
struct Counts {
    loads: u32,
    unloads: u32,
    edits: u32,
    view_changes: u32,
    readbacks: u32,
}

/// Compiles, before the first memory sample, every shader variant the
/// schedule can meet: for every non-empty subset of the material models
/// (127 of seven, unshaded included), `material-test` with exactly those
/// models, uploaded and rendered once with each culling pipeline. The first compilation of a variant
/// keeps memory in the driver and the compilers (docs/reliability-gpu.md:
/// the 63 subsets grew +8.7 MiB in their first round); met after the
/// warm-up, it would count as growth.
fn warm_up_every_variant(renderer: &mut Renderer) -> Result<u32> {
    let base = builtin_scene("material-test")?;
    let mut frames = 0;
    for bits in 1u32..(1 << MaterialModel::ALL.len()) {
        let models: Vec<MaterialModel> = MaterialModel::ALL
            .into_iter()
            .enumerate()
            .filter(|(i, _)| bits & (1 << i) != 0)
            .map(|(_, model)| model)
            .collect();
        let mut scene = base.clone();
        for (i, material) in scene.materials.iter_mut().enumerate() {
            material.model = models[i % models.len()];
        }
        renderer.upload(&scene)?;
        // Auto runs one of the others' pipelines.
        for culling in [Culling::Naive, Culling::Tiled, Culling::Tiled25D] {
            let view = ViewSettings {
                culling,
                mode: ViewMode::ALL[frames as usize % ViewMode::ALL.len()],
                ..scene.view
            };
            renderer
                .render(&scene.camera, &view)
                .with_context(|| format!("warm-up: models {models:?}, culling {culling:?}"))?;
            renderer.gpu().wait_idle()?;
            frames += 1;
        }
    }
    Ok(frames)
}

/// Loads the first scene, renders its default view once and returns the
/// scene and the memory in use then: the same state at both samples.
fn sample_rss(renderer: &mut Renderer, sources: &[SceneSource]) -> Result<(Scene, u64)> {
    let scene = sources[0].load()?;
    renderer.upload(&scene)?;
    renderer.render(&scene.camera, &scene.view)?;
    renderer.gpu().wait_idle()?;
    Ok((scene, resident_in_use_bytes()?))
}

/// Runs the schedule on one device and prints its summary.
fn soak(backend: &str, context: &GpuContext, sources: &[SceneSource]) -> Result<()> {
    let mut rng = SplitMix64(SEED);
    let mut counts = Counts::default();
    let mut scene = sources[0].load()?;
    let mut view = scene.view;
    let mut renderer = context.uploaded_renderer(&scene, view, WIDTH, HEIGHT)?;
    counts.loads += 1;
    let start = Instant::now();
    let warm_up_frames = warm_up_every_variant(&mut renderer)?;
    let warm_up = start.elapsed();
    renderer.upload(&scene)?;
    let start = Instant::now();
    let mut warm_rss = None;
    let frames = frames();
    for frame in 0..frames {
        if frame > 0 && frame % FRAMES_PER_SCENE == 0 {
            scene = sources[rng.index(sources.len())].load()?;
            renderer.upload(&scene)?;
            counts.unloads += 1;
            counts.loads += 1;
        }
        if frame % FRAMES_PER_VIEW == 0 {
            view.mode = ViewMode::ALL[rng.index(ViewMode::ALL.len())];
            view.wireframe = rng.next_f32() < 0.5;
            // Every culling mode, so each one's pipeline (tiled-2.5d's is
            // built on its first frame) is under the memory bound too.
            view.culling = Culling::ALL[rng.index(Culling::ALL.len())];
            counts.view_changes += 1;
        }
        let index = rng.index(scene.materials.len());
        if let Some(current) = scene.materials.get(index) {
            // Mostly parameter edits of the material's model; every tenth
            // edit switches the model too (every model is reached).
            let model = if rng.next_f32() < 0.1 {
                MaterialModel::ALL[rng.index(MaterialModel::ALL.len())]
            } else {
                current.model
            };
            let material = random_material(&mut rng, current, model);
            scene.materials[index] = material.clone();
            renderer.apply(Edit::Material {
                index,
                material: Box::new(material),
            })?;
            counts.edits += 1;
        }

        renderer
            .render(&scene.camera, &view)
            .with_context(|| format!("frame {frame} ({:?})", view.mode))?;
        // A frame loop waits for its frames (eframe through presenting);
        // so does the soak, or submissions would queue without bound.
        renderer.gpu().wait_idle()?;
        if frame % FRAMES_PER_READBACK == 0 {
            // The final image, whatever view the schedule is on: some views
            // are one flat colour by design (the silhouette, material 2 of
            // a scene without material-2 data).
            let final_view = ViewSettings {
                mode: ViewMode::Final,
                wireframe: false,
                ..view
            };
            renderer.render(&scene.camera, &final_view)?;
            let out = renderer.readback().output()?;
            ensure!(
                out.bytes.len() == (WIDTH * HEIGHT * 4) as usize,
                "frame {frame}: read-back of {} bytes",
                out.bytes.len()
            );
            let first = out.bytes.get(..4).unwrap_or_default();
            ensure!(
                out.bytes.chunks_exact(4).any(|pixel| pixel != first),
                "frame {frame} ({}): the final image read back is blank: every pixel is {first:?}",
                scene.name
            );
            counts.readbacks += 1;
        }
        if frame + 1 == WARM_UP_FRAMES {
            let (first, rss) = sample_rss(&mut renderer, sources)?;
            (scene, warm_rss) = (first, Some(rss));
            counts.loads += 1;
            counts.unloads += 1;
        }
    }
    let (_, end_rss) = sample_rss(&mut renderer, sources)?;
    counts.loads += 1;
    counts.unloads += 1;
    let wall = start.elapsed();
    let warm_rss = warm_rss.context("the warm-up frame was never reached")?;
    let growth = end_rss.saturating_sub(warm_rss);
    println!(
        "soak {backend} ({}): {frames} frames at {WIDTH}x{HEIGHT} in {:.1} s ({:.2} ms/frame); \
         in use {:.1} MiB at frame {WARM_UP_FRAMES}, {:.1} MiB at the end, growth {:.2} MiB \
         (bound {:.0} MiB, process peak {:.1} MiB); {} loads, {} unloads, {} material edits, \
         {} view changes, {} read-backs; {} pipelines created; {} uncaptured errors; \
         warm-up of every variant {warm_up_frames} frames in {:.1} s",
        context.describe(),
        wall.as_secs_f64(),
        wall.as_secs_f64() * 1e3 / frames as f64,
        mib(warm_rss),
        mib(end_rss),
        mib(growth),
        mib(RSS_GROWTH_BOUND),
        mib(status_bytes("VmHWM:")?),
        counts.loads,
        counts.unloads,
        counts.edits,
        counts.view_changes,
        counts.readbacks,
        renderer.stats().pipeline_creations,
        renderer.gpu().uncaptured_error_count(),
        warm_up.as_secs_f64(),
    );
    ensure!(
        renderer.gpu().uncaptured_error_count() == 0,
        "{backend}: the device reported {} uncaptured errors",
        renderer.gpu().uncaptured_error_count()
    );
    if let Some(reason) = renderer.gpu().device_lost() {
        bail!("{backend}: the device was lost: {reason}");
    }
    ensure!(
        growth <= RSS_GROWTH_BOUND,
        "{backend}: the memory in use grew by {:.1} MiB over {} frames (bound {:.0} MiB)",
        mib(growth),
        frames - WARM_UP_FRAMES,
        mib(RSS_GROWTH_BOUND)
    );
    Ok(())
}

#[test]
fn thousands_of_frames_of_random_edits_views_and_loads_stay_within_memory() -> Result<()> {
    let (obj, generated) = soak_obj()?;
    let sources = [
        SceneSource::Builtin("default"),
        SceneSource::Builtin("material-test"),
        SceneSource::Builtin("many-lights"),
        SceneSource::Obj(obj.clone()),
    ];
    let result = for_each_backend(|backend, context| soak(backend, context, &sources));
    // Only the generated torus is removed, never a corpus file (the corpus
    // itself may lie under the temp folder, as it does in CI's clone).
    if generated {
        // Best effort: a leftover file in the temp folder harms nothing.
        let _ = std::fs::remove_file(&obj);
    }
    result
}
