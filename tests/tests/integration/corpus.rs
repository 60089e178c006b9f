//! The hostile-file corpus (issue 6): every OBJ under `meshes/` and every
//! image under `images/` (wrapped in an OBJ + MTL that references it) goes
//! through `ubershade render --obj` and through the editor's loader
//! ([`ubershade::editor::files::loading::run_request`]).
//!
//! Each one must either load (exit 0, every warning line naming a file) or
//! fail with exactly one error line naming the file; never a panic, never
//! longer than [`TIME_LIMIT`], and the `render` process's peak resident
//! memory (VmHWM, sampled every [`MEMORY_SAMPLE`]) at most [`MEMORY_LIMIT`].
//!
//! Two hostile scenes are generated beside them at test time (issue 16,
//! [`generated_cases`]): 200,000 one-triangle objects, which must load, and
//! 60,000 instances of a 2-million-triangle sphere, which must be refused
//! with the drawn-triangle budget; both within the same time and memory.
//!
//! The corpus is `$UBERSHADE_CORPUS` (set by `.ci/run`); when it is set and
//! the folder is missing, the test fails; without it and without the
//! default folder it is a skip with a note (a failure under
//! `UBERSHADE_REQUIRE_CORPUS=1`). The outcome table is written to
//! `target/corpus/corpus.md` (docs/reliability-corpus.md is a copy of it).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail, ensure};
use ubershade::editor::files::loading::{LoadOutcome, LoadRequest, run_request};
use ubershade_renderer::loading::TextureLimits;
use ubershade_tests::{corpus_dir_for, project_root, ubershade_bin};

/// Longest a file may take to load or fail, in either path.
const TIME_LIMIT: Duration = Duration::from_secs(10);
/// Largest peak resident memory of one `render` process.
const MEMORY_LIMIT_BYTES: u64 = 2 << 30;
/// How often the child's peak memory is read.
const MEMORY_SAMPLE: Duration = Duration::from_millis(10);
/// The render size: the point is loading, not shading.
const RENDER_SIZE: &str = "64x48";

/// One corpus input: the file of the corpus and the OBJ that is opened.
struct Case {
    /// Path relative to the corpus folder (the table's first column).
    name: String,
    /// The corpus file itself (named in errors).
    file: PathBuf,
    /// The OBJ given to the loaders (the file itself, or a wrapper).
    obj: PathBuf,
    /// Whether the case must load (real and tangent-stress meshes).
    must_load: bool,
    /// The file is a `.ron` scene (`render --scene`, the editor's scene
    /// load), not an OBJ.
    scene_file: bool,
    /// The case must fail, with an error containing this text.
    must_fail_with: Option<String>,
}

/// Objects of the generated CAD-like OBJ (issue 16).
const GENERATED_PARTS: usize = 200_000;
/// Instances of the generated instancing scene (issue 16).
const GENERATED_INSTANCES: usize = 60_000;

/// The hostile scenes of issue 16, generated into `scratch` at test time
/// (never stored): an OBJ of 200,000 one-triangle objects, which must load,
/// and a scene of 60,000 instances of a 2-million-triangle sphere, which
/// must be refused with the drawn-triangle budget.
fn generated_cases(scratch: &Path) -> Result<Vec<Case>> {
    let dir = scratch.join("generated");
    std::fs::create_dir_all(&dir)?;
    let parts = dir.join(format!("parts-{GENERATED_PARTS}.obj"));
    let mut text = String::with_capacity(GENERATED_PARTS * 72);
    for i in 0..GENERATED_PARTS {
        let (x, z) = ((i % 500) as f32 * 0.01, (i / 500) as f32 * 0.01);
        let _ = write!(
            text,
            "o part{i}\nv {x} 0 {z}\nv {} 0 {z}\nv {x} 0.008 {}\nf -3 -2 -1\n",
            x + 0.008,
            z + 0.004
        );
    }
    std::fs::write(&parts, text)?;
    let instances = dir.join(format!("instances-{GENERATED_INSTANCES}.ron"));
    let mut text = String::from(
        "(name: \"instances\", meshes: [Sphere(radius: 0.01, segments: 1024, rings: 1024)], \
         materials: [(name: \"m\", model: Lambertian)], objects: [\n",
    );
    for i in 0..GENERATED_INSTANCES {
        let _ = writeln!(
            text,
            "(name: \"s{i}\", mesh: 0, material: 0, translation: ({}, 0.0, {})),",
            (i % 250) as f32 * 0.03,
            (i / 250) as f32 * 0.03
        );
    }
    text += "], lights: [], camera: (target: (3.7, 0.0, 3.7), distance: 12.0, yaw: 0.0, \
             pitch: 0.6, fov_y_degrees: 40.0, near: 0.1, far: 100.0))\n";
    std::fs::write(&instances, text)?;
    let case = |path: PathBuf, scene_file: bool, must_fail_with: Option<String>| Case {
        name: format!(
            "generated/{}",
            path.file_name().unwrap_or_default().to_string_lossy()
        ),
        obj: path.clone(),
        file: path,
        must_load: must_fail_with.is_none(),
        scene_file,
        must_fail_with,
    };
    Ok(vec![
        case(parts, false, None),
        case(
            instances,
            true,
            Some(ubershade_renderer::scene::MAX_DRAWN_TRIANGLES.to_string()),
        ),
    ])
}

/// Every file under `dir`, recursively, sorted.
fn files_under(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).with_context(|| d.display().to_string())? {
            let path = entry?.path();
            if path.is_dir() {
                stack.push(path);
            } else {
                out.push(path);
            }
        }
    }
    out.sort();
    Ok(out)
}

/// A folder for the image wrappers, emptied first.
fn scratch_dir() -> Result<PathBuf> {
    let dir = project_root()
        .join("target/corpus")
        .join(format!("wrappers-{}", std::process::id()));
    if dir.exists() {
        std::fs::remove_dir_all(&dir)?;
    }
    std::fs::create_dir_all(&dir)?;
    Ok(dir)
}

/// An OBJ quad with UVs whose material's diffuse map is a copy of `image`,
/// in its own folder (textures must lie inside the model's folder).
fn wrap_image(image: &Path, scratch: &Path, index: usize) -> Result<PathBuf> {
    let name = image
        .file_name()
        .context("image without a file name")?
        .to_string_lossy()
        .into_owned();
    let dir = scratch.join(format!("image{index}"));
    std::fs::create_dir_all(&dir)?;
    std::fs::copy(image, dir.join(&name))?;
    std::fs::write(
        dir.join("wrap.mtl"),
        format!("newmtl wrapped\nKd 1 1 1\nmap_Kd {name}\n"),
    )?;
    let obj = dir.join(format!("{name}.obj"));
    std::fs::write(
        &obj,
        "mtllib wrap.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n\
         vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl wrapped\nf 1/1 2/2 3/3 4/4\n",
    )?;
    Ok(obj)
}

fn cases(corpus: &Path, scratch: &Path) -> Result<Vec<Case>> {
    let relative = |path: &Path| {
        path.strip_prefix(corpus)
            .unwrap_or(path)
            .to_string_lossy()
            .replace('\\', "/")
    };
    let mut cases = Vec::new();
    for file in files_under(&corpus.join("meshes"))? {
        if !file
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("obj"))
        {
            continue;
        }
        let name = relative(&file);
        let must_load =
            name.starts_with("meshes/real/") || name.starts_with("meshes/tangent-stress/");
        cases.push(Case {
            name,
            obj: file.clone(),
            file,
            must_load,
            scene_file: false,
            must_fail_with: None,
        });
    }
    for (index, file) in files_under(&corpus.join("images"))?.into_iter().enumerate() {
        cases.push(Case {
            name: relative(&file),
            obj: wrap_image(&file, scratch, index)?,
            file,
            must_load: false,
            scene_file: false,
            must_fail_with: None,
        });
    }
    cases.extend(generated_cases(scratch)?);
    Ok(cases)
}

/// What one path made of a case.
struct Outcome {
    /// "loaded", "loaded, N warnings" or the error line.
    summary: String,
    /// The first warning (for the table), if any.
    first_warning: Option<String>,
    loaded: bool,
    elapsed: Duration,
}

/// The names a message about `case` may name as the bad input: for a
/// wrapped image, the image's file name alone (the wrapper OBJ and MTL are
/// ours); for an OBJ, its own file name and the material libraries its
/// `mtllib` lines name (a bad material or texture reference is the MTL's).
fn bad_input_names(case: &Case) -> Vec<String> {
    let file_name = |path: &str| {
        path.replace('\\', "/")
            .rsplit('/')
            .next()
            .filter(|n| !n.is_empty() && *n != "." && *n != "..")
            .map(str::to_owned)
    };
    let mut names: Vec<String> = case
        .file
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .into_iter()
        .collect();
    if case.obj == case.file {
        let text = std::fs::read(&case.file).unwrap_or_default();
        for line in String::from_utf8_lossy(&text).lines() {
            if let Some(rest) = line.trim_start().strip_prefix("mtllib") {
                names.extend(rest.split_whitespace().filter_map(file_name));
            }
        }
    }
    names
}

/// Whether `message` names one of [`bad_input_names`]: the file at fault,
/// not merely some `.obj` or `.mtl`.
fn names_file(message: &str, case: &Case) -> bool {
    bad_input_names(case)
        .iter()
        .any(|name| message.contains(name.as_str()))
}

/// The peak resident memory of process `pid` so far (VmHWM), in bytes.
fn peak_memory(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// `ubershade render --obj` on `case`; returns the outcome and the peak memory.
fn render_cli(case: &Case, out: &Path) -> Result<(Outcome, u64)> {
    let start = Instant::now();
    let mut child = Command::new(ubershade_bin()?)
        .args(["render", if case.scene_file { "--scene" } else { "--obj" }])
        .arg(&case.obj)
        .args(["--size", RENDER_SIZE, "--out"])
        .arg(out)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()?;
    let pid = child.id();
    // stderr is read on a thread so a chatty child never blocks on the pipe.
    let mut pipe = child.stderr.take().context("stderr")?;
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = std::io::Read::read_to_string(&mut pipe, &mut text);
        text
    });
    let mut peak = 0u64;
    let status = loop {
        if let Some(bytes) = peak_memory(pid) {
            peak = peak.max(bytes);
        }
        if let Some(status) = child.try_wait()? {
            break status;
        }
        if start.elapsed() > TIME_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            bail!("{}: render took longer than {TIME_LIMIT:?}", case.name);
        }
        std::thread::sleep(MEMORY_SAMPLE);
    };
    let elapsed = start.elapsed();
    let stderr = reader.join().unwrap_or_default();
    ensure!(
        !stderr.contains("panicked") && !stderr.contains("RUST_BACKTRACE"),
        "{}: render panicked: {stderr}",
        case.name
    );
    ensure!(
        status.code().is_some(),
        "{}: render was killed by a signal ({status}); stderr: {stderr}",
        case.name
    );
    let errors: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("ubershade: error"))
        .collect();
    let warnings: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("ubershade: warning"))
        .collect();
    for warning in &warnings {
        ensure!(
            names_file(warning, case),
            "{}: the warning names none of {:?}: {warning}",
            case.name,
            bad_input_names(case)
        );
    }
    let outcome = if status.success() {
        ensure!(
            errors.is_empty(),
            "{}: exit 0 with errors: {stderr}",
            case.name
        );
        let image = image::open(out).with_context(|| format!("{}: no image written", case.name))?;
        ensure!(image.width() > 0, "{}: empty image", case.name);
        Outcome {
            summary: loaded_summary(warnings.len()),
            first_warning: warnings
                .first()
                .map(|w| w.trim_start_matches("ubershade: warning: ").to_owned()),
            loaded: true,
            elapsed,
        }
    } else {
        ensure!(
            errors.len() == 1,
            "{}: expected one error line, got: {stderr}",
            case.name
        );
        ensure!(
            names_file(errors[0], case),
            "{}: the error names none of {:?}: {}",
            case.name,
            bad_input_names(case),
            errors[0]
        );
        Outcome {
            summary: errors[0]
                .trim_start_matches("ubershade: error: ")
                .to_owned(),
            first_warning: None,
            loaded: false,
            elapsed,
        }
    };
    Ok((outcome, peak))
}

fn loaded_summary(warnings: usize) -> String {
    match warnings {
        0 => "loaded".to_owned(),
        n => format!("loaded, {n} warning(s)"),
    }
}

/// The editor's loader on `case`, on its own thread; a panic or timeout fails.
fn editor_load(case: &Case) -> Result<Outcome> {
    let (sender, receiver) = mpsc::channel();
    let request = if case.scene_file {
        LoadRequest::Scene(case.obj.clone())
    } else {
        LoadRequest::Model(case.obj.clone())
    };
    let start = Instant::now();
    std::thread::spawn(move || {
        let result = std::panic::catch_unwind(|| run_request(request, &TextureLimits::default()));
        let _ = sender.send(result);
    });
    let outcome = match receiver.recv_timeout(TIME_LIMIT) {
        Ok(Ok(outcome)) => outcome,
        Ok(Err(_)) => bail!("{}: the editor's loader panicked", case.name),
        Err(_) => bail!(
            "{}: the editor's loader took longer than {TIME_LIMIT:?}",
            case.name
        ),
    };
    let elapsed = start.elapsed();
    match outcome {
        LoadOutcome::Scene {
            scene, warnings, ..
        } => {
            ensure!(
                !scene.objects.is_empty(),
                "{}: a scene without objects",
                case.name
            );
            for warning in &warnings {
                ensure!(
                    names_file(warning, case),
                    "{}: the editor's warning names none of {:?}: {warning}",
                    case.name,
                    bad_input_names(case)
                );
            }
            Ok(Outcome {
                summary: loaded_summary(warnings.len()),
                first_warning: warnings.first().cloned(),
                loaded: true,
                elapsed,
            })
        }
        LoadOutcome::Failed { error, .. } => {
            ensure!(
                names_file(&error, case) && !error.contains('\n'),
                "{}: the editor's error is not one line naming one of {:?}: {error}",
                case.name,
                bad_input_names(case)
            );
            Ok(Outcome {
                summary: error,
                first_warning: None,
                loaded: false,
                elapsed,
            })
        }
        other => bail!("{}: unexpected editor outcome {other:?}", case.name),
    }
}

/// A table cell: the corpus and wrapper folders shortened, pipes escaped.
fn cell(text: &str, corpus: &Path, scratch: &Path) -> String {
    let root = corpus.to_string_lossy();
    text.replace(&*scratch.to_string_lossy(), "(wrapper)")
        .replace(&*root, "…")
        .replace('|', "\\|")
        .chars()
        .take(220)
        .collect()
}

#[test]
fn every_corpus_file_loads_or_fails_cleanly() -> Result<()> {
    let Some(corpus) = corpus_dir_for("every_corpus_file_loads_or_fails_cleanly")? else {
        return Ok(());
    };
    let scratch = scratch_dir()?;
    let cases = cases(&corpus, &scratch)?;
    ensure!(
        cases.iter().any(|c| c.name.starts_with("meshes/bad/"))
            && cases.iter().any(|c| c.name.starts_with("images/")),
        "the corpus at {} has no meshes/bad or images",
        corpus.display()
    );

    let mut table = String::from(
        "| file | `render --obj` | editor loader | ms (render / editor) | peak MiB | first warning |\n\
         |---|---|---|---|---|---|\n",
    );
    let mut failures = Vec::new();
    let mut worst_peak = 0u64;
    let mut slowest = Duration::ZERO;
    for (index, case) in cases.iter().enumerate() {
        let out = scratch.join(format!("out{index}.png"));
        let checked = render_cli(case, &out).and_then(|(cli, peak)| {
            let editor = editor_load(case)?;
            ensure!(
                cli.loaded == editor.loaded,
                "{}: the CLI and the editor disagree: {} / {}",
                case.name,
                cli.summary,
                editor.summary
            );
            ensure!(
                !case.must_load || cli.loaded,
                "{} must load: {}",
                case.name,
                cli.summary
            );
            if let Some(needle) = &case.must_fail_with {
                ensure!(
                    !cli.loaded && cli.summary.contains(needle.as_str()),
                    "{} must fail naming {needle}: {}",
                    case.name,
                    cli.summary
                );
            }
            ensure!(
                peak <= MEMORY_LIMIT_BYTES,
                "{}: peak memory {} MiB is over the limit",
                case.name,
                peak >> 20
            );
            Ok((cli, editor, peak))
        });
        match checked {
            Ok((cli, editor, peak)) => {
                worst_peak = worst_peak.max(peak);
                slowest = slowest.max(cli.elapsed).max(editor.elapsed);
                println!(
                    "{:>6.0} ms {:>5} MiB  {}  {}",
                    cli.elapsed.as_secs_f64() * 1e3,
                    peak >> 20,
                    case.name,
                    cli.summary
                );
                let _ = writeln!(
                    table,
                    "| {} | {} | {} | {:.0} / {:.0} | {} | {} |",
                    case.name,
                    cell(&cli.summary, &corpus, &scratch),
                    cell(&editor.summary, &corpus, &scratch),
                    cli.elapsed.as_secs_f64() * 1e3,
                    editor.elapsed.as_secs_f64() * 1e3,
                    peak >> 20,
                    cell(
                        cli.first_warning.as_deref().unwrap_or(""),
                        &corpus,
                        &scratch
                    ),
                );
            }
            Err(e) => failures.push(format!("{e:#}")),
        }
    }
    let _ = writeln!(
        table,
        "\n{} files; slowest {:.0} ms; largest peak resident memory {} MiB.",
        cases.len(),
        slowest.as_secs_f64() * 1e3,
        worst_peak >> 20
    );
    let table_path = project_root().join("target/corpus/corpus.md");
    std::fs::write(&table_path, &table)?;
    println!("table: {}", table_path.display());
    let _ = std::fs::remove_dir_all(&scratch);
    ensure!(
        failures.is_empty(),
        "corpus failures:\n{}",
        failures.join("\n")
    );
    Ok(())
}
