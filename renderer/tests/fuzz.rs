//! Fuzz targets (issue 6), run by proptest for a time budget:
//! - **OBJ + MTL → Scene**: generated OBJ and MTL text (every statement the
//!   loader knows, with hostile values: NaN, Inf, 1e39, zero / negative /
//!   huge indices, names climbing out of the folder, option flags, BOMs, NUL
//!   and invalid UTF-8 bytes, garbage lines), and byte-level mutations of the
//!   corpus OBJs when `UBERSHADE_CORPUS` is set, through
//!   [`builtin::obj_scene`] (parse, repair, tangents);
//! - **scene files**: the RON of every built-in scene with its numbers
//!   replaced by hostile ones and bytes mutated, through
//!   [`SceneFile::parse`] and [`SceneFile::build`].
//!
//! Each input must load or fail with an error naming the file, never panic;
//! what loads must be well formed (indices in range, finite unit normals,
//! finite UVs and tangents, objects naming existing meshes and materials).
//!
//! `cargo fuzz` needs a nightly toolchain (libFuzzer's sanitizer flags), so
//! these targets use proptest on stable. The budget is
//! `UBERSHADE_FUZZ_SECS` seconds per target (default
//! [`DEFAULT_BUDGET_SECS`]; `.ci/run` uses the default), in rounds of
//! [`CASES_PER_ROUND`] cases with fresh random seeds; the count of cases run is
//! printed. Failures are shrunk and printed by proptest; no regression files
//! are written.

use std::cell::Cell;
use std::panic::AssertUnwindSafe;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use ubershade_renderer::builtin::{self, BUILTIN_SCENES};
use ubershade_renderer::scene::Scene;
use ubershade_renderer::scene_file::SceneFile;

/// Seconds per target when `UBERSHADE_FUZZ_SECS` is not set.
const DEFAULT_BUDGET_SECS: u64 = 40;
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
    println!(
        "fuzz target {name}: {cases} cases in {:.1} s ({} loaded, {} failed cleanly)",
        start.elapsed().as_secs_f64(),
        LOADED.with(Cell::get),
        FAILED.with(Cell::get),
    );
    cases
}

/// A fresh folder under the system temp dir, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new() -> TempDir {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let dir = std::env::temp_dir().join(format!(
            "ubershade-fuzz-{}-{}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::create_dir_all(dir.join("model/tex"));
        TempDir(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (-10.0f32..10.0).prop_map(|v| format!("{v}")),
        1 => Just("nan".to_owned()),
        1 => Just("-inf".to_owned()),
        1 => Just("1e39".to_owned()),
        1 => Just("0".to_owned()),
        1 => Just("-0.0".to_owned()),
        1 => Just("1e-45".to_owned()),
        1 => Just("3.4e38".to_owned()),
        1 => Just("x".to_owned()),
    ]
}

fn index() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => (1i64..12).prop_map(|i| i.to_string()),
        1 => (-12i64..0).prop_map(|i| i.to_string()),
        1 => Just("0".to_owned()),
        1 => Just("99999999999999999999".to_owned()),
        1 => Just("4294967296".to_owned()),
    ]
}

fn corner() -> impl Strategy<Value = String> {
    (
        index(),
        proptest::option::of(index()),
        proptest::option::of(index()),
        0u8..5,
    )
        .prop_map(|(v, t, n, form)| match form {
            0 => v,
            1 => format!("{v}/{}", t.unwrap_or_default()),
            2 => format!("{v}//{}", n.unwrap_or_default()),
            3 => format!("{v}/{}/{}", t.unwrap_or_default(), n.unwrap_or_default()),
            _ => format!("{v}/{}/{}/1", t.unwrap_or_default(), n.unwrap_or_default()),
        })
}

/// File names as OBJ/MTL files write them, hostile ones included.
fn reference() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("m.mtl".to_owned()),
        Just("tex/t.png".to_owned()),
        Just("tex\\t.png".to_owned()),
        Just("t.png".to_owned()),
        Just("../outside.png".to_owned()),
        Just("../../../../etc/passwd".to_owned()),
        Just("/etc/shadow".to_owned()),
        Just("C:\\Windows\\win.ini".to_owned()),
        Just("\\\\server\\share\\x.png".to_owned()),
        Just("file:///etc/passwd".to_owned()),
        Just("/dev/zero".to_owned()),
        Just("model.obj".to_owned()),
        Just("tex".to_owned()),
        Just(".".to_owned()),
        Just("".to_owned()),
        "[a-z ]{0,12}\\.(png|mtl|jpg)",
    ]
}

fn texture_statement() -> impl Strategy<Value = String> {
    (
        prop_oneof![
            Just("map_Kd"),
            Just("map_Ks"),
            Just("map_Ns"),
            Just("map_Pr"),
            Just("map_Bump"),
            Just("bump"),
            Just("norm"),
            Just("map_d"),
        ],
        prop_oneof![
            Just(""),
            Just("-bm 0.5 "),
            Just("-s 1 1 1 "),
            Just("-clamp on "),
            Just("-o 1 "),
            Just("-mm 0 "),
            Just("-texres "),
            Just("-unknown value "),
        ],
        reference(),
    )
        .prop_map(|(key, flags, name)| format!("{key} {flags}{name}"))
}

fn obj_line() -> impl Strategy<Value = String> {
    prop_oneof![
        8 => (number(), number(), number(), proptest::option::of(number()))
            .prop_map(|(x, y, z, w)| format!("v {x} {y} {z} {}", w.unwrap_or_default())),
        3 => (number(), number()).prop_map(|(u, v)| format!("vt {u} {v}")),
        3 => (number(), number(), number()).prop_map(|(x, y, z)| format!("vn {x} {y} {z}")),
        8 => proptest::collection::vec(corner(), 0..7).prop_map(|c| format!("f {}", c.join(" "))),
        1 => proptest::collection::vec(index(), 0..4).prop_map(|c| format!("l {}", c.join(" "))),
        1 => proptest::collection::vec(index(), 0..3).prop_map(|c| format!("p {}", c.join(" "))),
        1 => "[a-zA-Z0-9 é\u{1F600}]{0,10}".prop_map(|n| format!("o {n}")),
        1 => "[a-z]{0,6}".prop_map(|n| format!("g {n}")),
        2 => prop_oneof![Just("a"), Just("b"), Just(""), Just("missing")]
            .prop_map(|n| format!("usemtl {n}")),
        1 => reference().prop_map(|n| format!("mtllib {n}")),
        1 => Just("s off".to_owned()),
        1 => "[ -~]{0,40}",
        1 => proptest::collection::vec(any::<u8>(), 0..16)
            .prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
    ]
}

fn mtl_line() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => prop_oneof![Just("a"), Just("b"), Just(""), Just("a")]
            .prop_map(|n| format!("newmtl {n}")),
        2 => (
            prop_oneof![Just("Kd"), Just("Ks"), Just("Ka")],
            number(),
            number(),
            number()
        )
            .prop_map(|(k, r, g, b)| format!("{k} {r} {g} {b}")),
        3 => (
            prop_oneof![
                Just("Ns"),
                Just("Ni"),
                Just("d"),
                Just("Tr"),
                Just("Pr"),
                Just("aniso"),
                Just("anisor"),
                Just("illum")
            ],
            number()
        )
            .prop_map(|(k, v)| format!("{k} {v}")),
        3 => texture_statement(),
        1 => "[ -~]{0,30}",
    ]
}

/// Raw bytes of a generated file: lines, optionally a BOM, NULs and invalid UTF-8.
fn text_file(
    line: impl Strategy<Value = String>,
    max_lines: usize,
) -> impl Strategy<Value = Vec<u8>> {
    (
        proptest::collection::vec(line, 0..max_lines),
        any::<bool>(),
        proptest::collection::vec(
            (
                any::<prop::sample::Index>(),
                prop_oneof![Just(0u8), Just(0xFFu8), Just(0xC3u8)],
            ),
            0..3,
        ),
    )
        .prop_map(|(lines, bom, bad_bytes)| {
            let mut bytes = if bom {
                b"\xEF\xBB\xBF".to_vec()
            } else {
                Vec::new()
            };
            bytes.extend(lines.join("\n").into_bytes());
            for (at, byte) in bad_bytes {
                if !bytes.is_empty() {
                    let i = at.index(bytes.len());
                    bytes.insert(i, byte);
                }
            }
            bytes
        })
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
        for texture in [material.diffuse_texture, material.specular_texture]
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

/// A well-formed OBJ body: `vertices` finite vertices (with UVs and
/// normals), faces of in-range corners in the four index forms, groups and
/// material switches. The hostile lines are added by [`obj_file`].
fn valid_obj_body() -> impl Strategy<Value = Vec<String>> {
    (3usize..12).prop_flat_map(|vertices| {
        let coordinate = -10.0f32..10.0;
        let in_range = 1..=vertices;
        (
            proptest::collection::vec(
                (coordinate.clone(), coordinate.clone(), coordinate),
                vertices,
            ),
            proptest::collection::vec((0.0f32..1.0, 0.0f32..1.0), vertices),
            proptest::collection::vec((-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0), vertices),
            proptest::collection::vec(
                (proptest::collection::vec(in_range, 3..6), 0u8..4, 0u8..6),
                1..10,
            ),
        )
            .prop_map(|(positions, uvs, normals, faces)| {
                let mut lines: Vec<String> = positions
                    .iter()
                    .map(|(x, y, z)| format!("v {x} {y} {z}"))
                    .collect();
                lines.extend(uvs.iter().map(|(u, v)| format!("vt {u} {v}")));
                lines.extend(normals.iter().map(|(x, y, z)| format!("vn {x} {y} {z}")));
                for (corners, form, extra) in faces {
                    match extra {
                        0 => lines.push("usemtl a".to_owned()),
                        1 => lines.push("usemtl b".to_owned()),
                        2 => lines.push("o part".to_owned()),
                        _ => {}
                    }
                    let corners: Vec<String> = corners
                        .iter()
                        .map(|i| match form {
                            0 => format!("{i}"),
                            1 => format!("{i}/{i}"),
                            2 => format!("{i}//{i}"),
                            _ => format!("{i}/{i}/{i}"),
                        })
                        .collect();
                    lines.push(format!("f {}", corners.join(" ")));
                }
                lines
            })
    })
}

/// An OBJ file: a well-formed body with 0–3 hostile lines inserted, and
/// sometimes a BOM, NUL or invalid UTF-8 bytes.
fn obj_file() -> impl Strategy<Value = Vec<u8>> {
    (
        valid_obj_body(),
        proptest::collection::vec((any::<prop::sample::Index>(), obj_line()), 0..4),
        text_file(Just(String::new()), 1),
    )
        .prop_map(|(mut lines, hostile, noise)| {
            for (at, line) in hostile {
                let i = at.index(lines.len() + 1);
                lines.insert(i, line);
            }
            // `noise` is a BOM and/or bad bytes around an empty line.
            let mut bytes = lines.join("\n").into_bytes();
            for (i, byte) in noise.into_iter().enumerate() {
                let at = (i * 7919) % (bytes.len() + 1);
                bytes.insert(at, byte);
            }
            bytes
        })
}

#[test]
fn fuzz_obj_and_mtl_to_scene() {
    let png = tiny_png();
    let strategy = (obj_file(), text_file(mtl_line(), 24), any::<bool>());
    fuzz("obj+mtl", strategy, |(obj, mtl, mtllib_first)| {
        let dir = TempDir::new();
        let model = dir.0.join("model");
        let _ = std::fs::write(dir.0.join("outside.png"), &png);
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

/// The corpus OBJs (empty without a corpus).
fn corpus_objs() -> Vec<(PathBuf, Vec<u8>)> {
    let Some(dir) = std::env::var_os("UBERSHADE_CORPUS").map(PathBuf::from) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let mut stack = vec![dir.join("meshes")];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "obj")
                && let Ok(bytes) = std::fs::read(&path)
                && bytes.len() < 256 * 1024
            {
                out.push((path, bytes));
            }
        }
    }
    out.sort();
    out
}

/// Byte edits: (position, operation, byte).
fn mutations() -> impl Strategy<Value = Vec<(prop::sample::Index, u8, u8)>> {
    proptest::collection::vec((any::<prop::sample::Index>(), 0u8..4, any::<u8>()), 1..4)
}

fn mutate(bytes: &[u8], edits: &[(prop::sample::Index, u8, u8)]) -> Vec<u8> {
    let mut out = bytes.to_vec();
    for (at, op, byte) in edits {
        if out.is_empty() {
            out.push(*byte);
            continue;
        }
        let i = at.index(out.len());
        match op {
            0 => out[i] = *byte,
            1 => out.insert(i, *byte),
            2 => {
                out.remove(i);
            }
            _ => {
                // Duplicate a line-sized chunk: repeated statements.
                let end = (i + 40).min(out.len());
                let chunk = out[i..end].to_vec();
                out.splice(i..i, chunk);
            }
        }
    }
    out
}

#[test]
fn fuzz_mutated_corpus_objs() {
    let corpus = corpus_objs();
    if corpus.is_empty() {
        println!("no UBERSHADE_CORPUS: the mutation target has nothing to mutate; skipped");
        return;
    }
    let strategy = (any::<prop::sample::Index>(), mutations());
    fuzz("mutated corpus OBJs", strategy, |(pick, edits)| {
        let (source, bytes) = &corpus[pick.index(corpus.len())];
        let dir = TempDir::new();
        let model = dir.0.join("model");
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

/// Replaces the `k`-th number of `text` (counting from `start`) by `value`.
fn replace_numbers(text: &str, edits: &[(prop::sample::Index, String)]) -> String {
    let spans: Vec<(usize, usize)> = {
        let bytes = text.as_bytes();
        let mut spans = Vec::new();
        let mut i = 0;
        while i < bytes.len() {
            if bytes[i].is_ascii_digit() {
                let start = i;
                while i < bytes.len()
                    && (bytes[i].is_ascii_digit() || matches!(bytes[i], b'.' | b'e' | b'-'))
                {
                    i += 1;
                }
                spans.push((start, i));
            } else {
                i += 1;
            }
        }
        spans
    };
    if spans.is_empty() {
        return text.to_owned();
    }
    let mut chosen: Vec<(usize, usize, &str)> = edits
        .iter()
        .map(|(at, value)| {
            let (a, b) = spans[at.index(spans.len())];
            (a, b, value.as_str())
        })
        .collect();
    chosen.sort_by_key(|c| std::cmp::Reverse(c.0));
    chosen.dedup_by_key(|c| c.0);
    let mut out = text.to_owned();
    for (a, b, value) in chosen {
        out.replace_range(a..b, value);
    }
    out
}

fn hostile_number() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("NaN".to_owned()),
        Just("inf".to_owned()),
        Just("-inf".to_owned()),
        Just("1e39".to_owned()),
        Just("-1".to_owned()),
        Just("0".to_owned()),
        Just("4294967295".to_owned()),
        Just("99999999999999999999".to_owned()),
        Just("1e-40".to_owned()),
        (0u32..100_000).prop_map(|v| v.to_string()),
        (-1e6f64..1e6).prop_map(|v| format!("{v}")),
    ]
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
