//! Fuzz targets (issue 6), run by proptest for a time budget:
//! - **OBJ + MTL → Scene**: generated OBJ and MTL text (every statement the
//!   loader knows, with hostile values: NaN, Inf, 1e39, zero / negative /
//!   huge indices, names climbing out of the folder, option flags, BOMs, NUL
//!   and invalid UTF-8 bytes, garbage lines), and byte-level mutations of the
//!   corpus OBJs (`UBERSHADE_CORPUS`, else `../shared/testdata`), through
//!   [`builtin::obj_scene`] (parse, repair, tangents);
//! - **scene files**: the RON of every built-in scene with its numbers
//!   replaced by hostile ones and bytes mutated, through
//!   [`SceneFile::parse`] and [`SceneFile::build`];
//! - **scenes at scale** (issue 16): OBJs of up to 40,000 one-triangle
//!   objects, and scene files of up to 40,000 instances of a sphere of up
//!   to 2 M triangles: each loads within the drawn-triangle budget or fails
//!   naming the file and the budget.
//!
//! Each input must load or fail with an error naming the file, never panic;
//! what loads must be well formed (indices in range, finite unit normals,
//! finite UVs and tangents, objects naming existing meshes and materials).
//!
//! `cargo fuzz` needs a nightly toolchain (libFuzzer's sanitizer flags), so
//! these targets use proptest on stable. The budget is
//! `UBERSHADE_FUZZ_SECS` seconds per target (default
//! [`DEFAULT_BUDGET_SECS`], so a plain `cargo test` stays short; `.ci/run`
//! sets 40), in rounds of [`CASES_PER_ROUND`] cases with fresh random
//! seeds; the count of cases run is printed, and a target that ran no case
//! fails. Failures are shrunk and printed by proptest; no regression files
//! are written.

use std::cell::Cell;
use std::panic::AssertUnwindSafe;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use ubershade_renderer::builtin::{self, BUILTIN_SCENES};
use ubershade_renderer::scene::{Param, Scene};
use ubershade_renderer::scene_file::SceneFile;
use ubershade_renderer::testdata::{corpus_dir_or_skip, files_under};

#[path = "fuzz/generators.rs"]
mod generators;
use generators::{
    hostile_number, instanced_scene, mtl_line, mutate, mutations, obj_file, parts_obj,
    replace_numbers, text_file,
};

/// Seconds per target when `UBERSHADE_FUZZ_SECS` is not set.
const DEFAULT_BUDGET_SECS: u64 = 10;
/// Cases per proptest round; rounds repeat until the budget is spent.
const CASES_PER_ROUND: u32 = 64;

thread_local! {
    /// Cases of this thread's target that loaded and that failed cleanly
    /// (the summary shows that the generators reach both paths).
    static LOADED: Cell<u64> = const { Cell::new(0) };
    static FAILED: Cell<u64> = const { Cell::new(0) };
}

fn count(counter: &'static std::thread::LocalKey<Cell<u64>>) {
    counter.with(|c| c.set(c.get() + 1));
}

fn budget() -> Duration {
    let secs = std::env::var("UBERSHADE_FUZZ_SECS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_BUDGET_SECS);
    Duration::from_secs(secs)
}

/// Runs `test` on values of `strategy` until the budget is spent; returns
/// the number of cases run.
fn fuzz<S: Strategy>(
    name: &str,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) -> u64
where
    S::Value: std::fmt::Debug,
{
    let start = Instant::now();
    let budget = budget();
    // Cases run; once the budget is spent the rest of a round is skipped,
    // so a round of slow cases overshoots by one case at most.
    let cases = Cell::new(0u64);
    let within_budget = |value: S::Value| {
        if start.elapsed() >= budget {
            return Ok(());
        }
        cases.set(cases.get() + 1);
        test(value)
    };
    while start.elapsed() < budget {
        let mut runner = TestRunner::new(Config {
            cases: CASES_PER_ROUND,
            failure_persistence: None,
            ..Config::default()
        });
        if let Err(failure) = runner.run(&strategy, within_budget) {
            panic!(
                "fuzz target {name} failed after {} cases: {failure}",
                cases.get()
            );
        }
    }
    let cases = cases.get();
    assert!(
        cases > 0,
        "fuzz target {name} ran no case in its budget of {} s (UBERSHADE_FUZZ_SECS)",
        budget.as_secs_f64()
    );
    println!(
        "fuzz target {name}: {cases} cases in {:.1} s ({} loaded, {} failed cleanly)",
        start.elapsed().as_secs_f64(),
        LOADED.with(Cell::get),
        FAILED.with(Cell::get),
    );
    cases
}

/// A fresh folder (removed on drop) with an empty `model/tex` inside.
fn model_dir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("no temporary folder: {e}"));
    let _ = std::fs::create_dir_all(dir.path().join("model/tex"));
    dir
}

/// A tiny valid PNG for texture references to find.
fn tiny_png() -> Vec<u8> {
    let mut bytes = Vec::new();
    let image = image::RgbaImage::from_pixel(2, 2, image::Rgba([200, 100, 50, 255]));
    let _ = image.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    );
    bytes
}

/// The checks on a scene that loaded.
fn check_scene(scene: &Scene, what: &str) -> Result<(), TestCaseError> {
    for (i, mesh) in scene.meshes.iter().enumerate() {
        let n = mesh.positions.len();
        prop_assert!(
            mesh.indices.len().is_multiple_of(3),
            "{what}: mesh {i} index count"
        );
        prop_assert!(
            mesh.indices.iter().all(|&k| (k as usize) < n),
            "{what}: mesh {i} index out of range"
        );
        prop_assert_eq!(mesh.normals.len(), n, "{}: mesh {} normals", what, i);
        prop_assert_eq!(mesh.uvs.len(), n, "{}: mesh {} uvs", what, i);
        prop_assert!(
            mesh.positions.iter().all(|p| p.is_finite()),
            "{what}: positions"
        );
        prop_assert!(
            mesh.normals
                .iter()
                .all(|v| v.is_finite() && (v.length() - 1.0).abs() < 1e-3),
            "{what}: mesh {i} normals not unit"
        );
        prop_assert!(mesh.uvs.iter().all(|t| t.is_finite()), "{what}: uvs");
        prop_assert!(
            mesh.tangents.iter().all(|t| t.is_finite()),
            "{what}: mesh {i} tangents not finite"
        );
    }
    for object in &scene.objects {
        prop_assert!(object.mesh < scene.meshes.len(), "{what}: object mesh");
        prop_assert!(
            object.material < scene.materials.len(),
            "{what}: object material"
        );
    }
    for material in &scene.materials {
        for texture in [
            material.texture(Param::Diffuse),
            material.texture(Param::Specular),
        ]
        .into_iter()
        .flatten()
        {
            prop_assert!(texture < scene.textures.len(), "{what}: texture id");
        }
    }
    Ok(())
}

/// Loads `obj` into a studio scene; a panic, an error not naming the file,
/// or a malformed scene fails the case.
fn load_and_check(obj: &Path) -> Result<(), TestCaseError> {
    let name = obj
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let loaded = std::panic::catch_unwind(AssertUnwindSafe(|| builtin::obj_scene(obj)));
    match loaded {
        Err(_) => Err(TestCaseError::fail(format!("{}: panicked", obj.display()))),
        Ok(Err(e)) => {
            count(&FAILED);
            let text = e.to_string();
            prop_assert!(
                text.contains(&name) || text.contains(".mtl"),
                "error names no file: {text}"
            );
            prop_assert!(
                !text.chars().any(char::is_control),
                "error with control characters (one printable line expected): {text:?}"
            );
            Ok(())
        }
        Ok(Ok((scene, warnings))) => {
            count(&LOADED);
            for w in &warnings {
                prop_assert!(
                    w.contains(&name) || w.contains(".mtl") || w.contains(".png"),
                    "warning names no file: {w}"
                );
            }
            check_scene(&scene, &obj.display().to_string())
        }
    }
}

#[test]
fn fuzz_obj_and_mtl_to_scene() {
    let png = tiny_png();
    let strategy = (obj_file(), text_file(mtl_line(), 24), any::<bool>());
    fuzz("obj+mtl", strategy, |(obj, mtl, mtllib_first)| {
        let dir = model_dir();
        let model = dir.path().join("model");
        let _ = std::fs::write(dir.path().join("outside.png"), &png);
        let _ = std::fs::write(model.join("t.png"), &png);
        let _ = std::fs::write(model.join("tex/t.png"), &png);
        let _ = std::fs::write(model.join("m.mtl"), &mtl);
        let mut text = if mtllib_first {
            b"mtllib m.mtl\n".to_vec()
        } else {
            Vec::new()
        };
        text.extend(obj);
        let path = model.join("model.obj");
        let _ = std::fs::write(&path, &text);
        load_and_check(&path)
    });
}

/// The corpus OBJs under 256 KiB (the corpus found by
/// `ubershade_renderer::testdata`).
fn corpus_objs(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    files_under(&dir.join("meshes"), &|path| {
        path.extension().is_some_and(|e| e == "obj")
    })
    .into_iter()
    .filter_map(|path| {
        let bytes = std::fs::read(&path).ok()?;
        (bytes.len() < 256 * 1024).then_some((path, bytes))
    })
    .collect()
}

#[test]
fn fuzz_mutated_corpus_objs() {
    let Some(dir) = corpus_dir_or_skip("fuzz_mutated_corpus_objs") else {
        return;
    };
    let corpus = corpus_objs(&dir);
    assert!(
        !corpus.is_empty(),
        "no corpus OBJ to mutate under {} (set UBERSHADE_CORPUS)",
        dir.display()
    );
    let strategy = (any::<prop::sample::Index>(), mutations());
    fuzz("mutated corpus OBJs", strategy, |(pick, edits)| {
        let (source, bytes) = &corpus[pick.index(corpus.len())];
        let dir = model_dir();
        let model = dir.path().join("model");
        // The MTL files beside the original come along, so mtllib resolves.
        if let Some(parent) = source.parent()
            && let Ok(entries) = std::fs::read_dir(parent)
        {
            for entry in entries.flatten() {
                let p = entry.path();
                if p.extension().is_some_and(|e| e == "mtl")
                    && let Some(name) = p.file_name()
                {
                    let _ = std::fs::copy(&p, model.join(name));
                }
            }
        }
        let path = model.join("mutated.obj");
        let _ = std::fs::write(&path, mutate(bytes, &edits));
        load_and_check(&path)
    });
}

/// The RON of every built-in scene.
fn builtin_scene_texts() -> Vec<String> {
    BUILTIN_SCENES
        .iter()
        .filter_map(|(name, _)| builtin::builtin_scene(name).ok())
        .filter_map(|scene| SceneFile::from_scene(&scene, Path::new(".")).ok())
        .filter_map(|file| ron::ser::to_string_pretty(&file, Default::default()).ok())
        .collect()
}

#[test]
fn fuzz_scene_files() {
    let texts = builtin_scene_texts();
    assert_eq!(
        texts.len(),
        BUILTIN_SCENES.len(),
        "every built-in scene serializes"
    );
    let strategy = (
        any::<prop::sample::Index>(),
        proptest::collection::vec((any::<prop::sample::Index>(), hostile_number()), 0..8),
        mutations(),
        any::<bool>(),
    );
    fuzz(
        "scene files",
        strategy,
        |(pick, numbers, edits, mutate_bytes)| {
            let text = replace_numbers(&texts[pick.index(texts.len())], &numbers);
            let bytes = if mutate_bytes {
                mutate(text.as_bytes(), &edits)
            } else {
                text.into_bytes()
            };
            let text = String::from_utf8_lossy(&bytes);
            let origin = Path::new("fuzzed.ron");
            let outcome = std::panic::catch_unwind(AssertUnwindSafe(|| {
                SceneFile::parse(&text, origin).and_then(|file| file.build(Path::new("."), origin))
            }));
            match outcome {
                Err(_) => Err(TestCaseError::fail(format!("panicked on:\n{text}"))),
                Ok(Err(e)) => {
                    count(&FAILED);
                    let e = e.to_string();
                    prop_assert!(e.contains("fuzzed.ron"), "error names no file: {e}");
                    prop_assert!(
                        !e.chars().any(char::is_control),
                        "error with control characters (one printable line expected): {e:?}"
                    );
                    Ok(())
                }
                Ok(Ok(scene)) => {
                    count(&LOADED);
                    check_scene(&scene, "fuzzed.ron")
                }
            }
        },
    );
}

/// Scenes at scale (issue 16): OBJs of many one-triangle objects and scene
/// files of many instances of a big mesh. What loads must stay within the
/// drawn-triangle budget and the object limit; what fails must name the
/// file (an instanced scene past the budget, with the count and the limit).
#[test]
fn fuzz_scenes_at_scale() {
    use ubershade_renderer::loading::MAX_OBJ_OBJECTS;
    use ubershade_renderer::scene::MAX_DRAWN_TRIANGLES;
    let strategy = (
        any::<bool>(),
        prop_oneof![1usize..64, 64usize..4096, 4096usize..40_000],
        0usize..4,
        prop_oneof![Just(0usize), 2usize..50],
        (8u32..1100, 8u32..1100),
    );
    fuzz(
        "scenes at scale",
        strategy,
        |(instanced, n, materials, degenerate_every, (segments, rings))| {
            if !instanced {
                let dir = model_dir();
                let path = dir.path().join("model/parts.obj");
                let _ = std::fs::write(&path, parts_obj(n, materials, degenerate_every));
                return load_and_check(&path).and_then(|()| {
                    // What loaded: one object per kept part, within the limits.
                    match builtin::obj_scene(&path) {
                        Ok((scene, _)) => {
                            prop_assert!(scene.objects.len() <= MAX_OBJ_OBJECTS);
                            prop_assert!(scene.drawn_triangles() <= MAX_DRAWN_TRIANGLES);
                            Ok(())
                        }
                        Err(_) => Ok(()),
                    }
                });
            }
            let text = instanced_scene(n, segments, rings);
            let origin = Path::new("instances.ron");
            let outcome = std::panic::catch_unwind(AssertUnwindSafe(|| {
                SceneFile::parse(&text, origin).and_then(|file| file.build(Path::new("."), origin))
            }));
            match outcome {
                Err(_) => Err(TestCaseError::fail(format!(
                    "panicked on {n} instances of a {segments}×{rings} sphere"
                ))),
                Ok(Err(e)) => {
                    count(&FAILED);
                    let e = e.to_string();
                    prop_assert!(e.contains("instances.ron"), "error names no file: {e}");
                    prop_assert!(
                        e.contains(&MAX_DRAWN_TRIANGLES.to_string()),
                        "{n} instances failed without naming the budget: {e}"
                    );
                    Ok(())
                }
                Ok(Ok(scene)) => {
                    count(&LOADED);
                    prop_assert_eq!(scene.objects.len(), n);
                    prop_assert!(
                        scene.drawn_triangles() <= MAX_DRAWN_TRIANGLES,
                        "{} triangles drawn, over the budget, loaded",
                        scene.drawn_triangles()
                    );
                    check_scene(&scene, "instances.ron")
                }
            }
        },
    );
}
