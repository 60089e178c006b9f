//! Tests of [`super`]: the background loader, path routing and the dialog
//! answer heuristics (the dialogs themselves need a desktop).

use super::*;
use ubershade_renderer::scene::MeshSource;

type TestResult = Result<(), Box<dyn std::error::Error>>;

/// Polls until an outcome arrives (at most 30 s).
fn wait(loader: &mut Loader) -> Result<LoadOutcome, String> {
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(30) {
        if let Some(outcome) = loader.poll() {
            return Ok(outcome);
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    Err("no outcome within 30 s".into())
}

const QUAD: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";

#[test]
fn paths_open_models_and_scenes_by_extension() {
    let model = request_for_path(Path::new("a/b.OBJ"));
    assert_eq!(model, Some(LoadRequest::Model("a/b.OBJ".into())));
    let scene = request_for_path(Path::new("s.ron"));
    assert_eq!(scene, Some(LoadRequest::Scene("s.ron".into())));
    for other in ["t.png", "t.JPEG", "t.hdr", "noext", "x.txt"] {
        assert_eq!(request_for_path(Path::new(other)), None, "{other}");
    }
    assert!(is_image_path(Path::new("t.TGA")));
    assert!(!is_image_path(Path::new("t.obj")));
}

#[test]
fn a_model_loads_off_thread_with_absolute_mesh_paths() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("quad.obj");
    std::fs::write(&path, QUAD)?;
    let mut loader = Loader::new();
    assert!(loader.busy().is_none());
    loader.start(LoadRequest::Model(path.clone()));
    let (label, progress) = loader.busy().ok_or("busy while loading")?;
    assert!(label.contains("quad.obj"), "{label}");
    assert!(
        (0.0..=1.0).contains(&progress),
        "the progress is a fraction: {progress}"
    );
    match wait(&mut loader)? {
        LoadOutcome::Scene { scene, path: p, .. } => {
            assert_eq!(p, path);
            assert_eq!(scene.meshes.len(), 1);
            for source in &scene.mesh_sources {
                let MeshSource::Obj { path, .. } = source else {
                    return Err("an OBJ mesh source".into());
                };
                assert!(Path::new(path).is_absolute(), "{path}");
            }
        }
        other => return Err(format!("expected a scene, got {other:?}").into()),
    }
    assert!(loader.busy().is_none());
    assert!(loader.poll().is_none());
    Ok(())
}

#[test]
fn a_scene_and_a_texture_load() -> TestResult {
    let dir = tempfile::tempdir()?;
    let obj = dir.path().join("quad.obj");
    std::fs::write(&obj, QUAD)?;
    let scene_path = dir.path().join("s.ron");
    std::fs::write(
        &scene_path,
        "(name: \"s\", meshes: [Obj(path: \"quad.obj\", index: 0)], \
         materials: [(name: \"m\")], objects: [(mesh: 0, material: 0)])",
    )?;
    let image_path = dir.path().join("t.png");
    image::RgbaImage::new(3, 2).save(&image_path)?;
    let mut loader = Loader::new();
    loader.start(LoadRequest::Scene(scene_path));
    match wait(&mut loader)? {
        LoadOutcome::Scene { scene, .. } => {
            assert_eq!(scene.objects.len(), 1);
            let Some(MeshSource::Obj { path, .. }) = scene.mesh_sources.first() else {
                return Err("an OBJ mesh source".into());
            };
            assert!(Path::new(path).is_absolute() && path.ends_with("quad.obj"));
        }
        other => return Err(format!("expected a scene, got {other:?}").into()),
    }
    loader.start(LoadRequest::Texture {
        path: image_path,
        material: 2,
        slot: TextureSlotRef::Specular,
    });
    match wait(&mut loader)? {
        LoadOutcome::Texture {
            image,
            material,
            slot,
            ..
        } => {
            assert_eq!((image.width, image.height), (3, 2));
            assert_eq!((material, slot), (2, TextureSlotRef::Specular));
        }
        other => return Err(format!("expected a texture, got {other:?}").into()),
    }
    Ok(())
}

#[test]
fn a_failed_load_names_the_file_and_the_cause() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("missing.obj");
    let mut loader = Loader::new();
    loader.start(LoadRequest::Model(path.clone()));
    match wait(&mut loader)? {
        LoadOutcome::Failed { path: p, error } => {
            assert_eq!(p, path);
            assert!(error.contains("missing.obj"), "{error}");
        }
        other => return Err(format!("expected a failure, got {other:?}").into()),
    }
    let bad = dir.path().join("bad.ron");
    std::fs::write(&bad, "(meshes: [Nonsense])")?;
    loader.start(LoadRequest::Scene(bad));
    match wait(&mut loader)? {
        LoadOutcome::Failed { error, .. } => {
            assert!(
                error.contains("bad.ron") && error.contains("invalid scene file"),
                "{error}"
            )
        }
        other => return Err(format!("expected a failure, got {other:?}").into()),
    }
    Ok(())
}

#[test]
fn a_panicking_job_becomes_a_failure() -> TestResult {
    let mut loader = Loader::new();
    loader.start_job("boom".into(), "boom.obj".into(), Default::default(), || {
        panic!("deliberate test panic")
    });
    match wait(&mut loader)? {
        LoadOutcome::Failed { path, error } => {
            assert_eq!(path, PathBuf::from("boom.obj"));
            assert!(error.contains("boom.obj") && error.contains("deliberate test panic"));
        }
        other => return Err(format!("expected a failure, got {other:?}").into()),
    }
    Ok(())
}

/// A loader running a [`held_job`], and the flag that lets it finish.
fn loader_with_a_held_job() -> (Loader, Arc<AtomicBool>) {
    let release = Arc::new(AtomicBool::new(false));
    let mut loader = Loader::new();
    loader.start_job(
        "held".into(),
        "held".into(),
        Default::default(),
        held_job(&release),
    );
    (loader, release)
}

/// A job that waits until `release` is set, then loads nothing.
fn held_job(release: &Arc<AtomicBool>) -> impl FnOnce() -> LoadOutcome + Send + 'static {
    let release = release.clone();
    move || {
        while !release.load(Ordering::Acquire) {
            std::thread::sleep(Duration::from_millis(1));
        }
        LoadOutcome::Failed {
            path: "held".into(),
            error: "the held job's result".into(),
        }
    }
}

#[test]
fn cancel_gives_cancelled_once_and_drops_the_late_result() -> TestResult {
    let (mut loader, release) = loader_with_a_held_job();
    assert!(loader.poll().is_none(), "still running");
    loader.cancel();
    assert!(loader.busy().is_none());
    assert!(matches!(loader.poll(), Some(LoadOutcome::Cancelled)));
    release.store(true, Ordering::Release);
    std::thread::sleep(Duration::from_millis(50));
    assert!(loader.poll().is_none(), "the cancelled result is dropped");
    loader.cancel();
    assert!(loader.poll().is_none(), "cancel when idle does nothing");
    Ok(())
}

#[test]
fn start_replaces_a_running_job() -> TestResult {
    let (mut loader, release) = loader_with_a_held_job();
    loader.start(LoadRequest::Model("/nonexistent/second.obj".into()));
    release.store(true, Ordering::Release);
    match wait(&mut loader)? {
        LoadOutcome::Failed { path, .. } => {
            assert_eq!(path, PathBuf::from("/nonexistent/second.obj"))
        }
        other => return Err(format!("expected the second job, got {other:?}").into()),
    }
    std::thread::sleep(Duration::from_millis(50));
    assert!(loader.poll().is_none(), "the replaced job gives nothing");
    Ok(())
}

#[test]
fn dialog_answers_are_classified_by_speed() {
    let picked = classify(Some("a.obj".into()), Duration::ZERO);
    assert_eq!(picked, DialogResult::Picked("a.obj".into()));
    assert!(matches!(
        classify(None, Duration::from_millis(3)),
        DialogResult::Unavailable(_)
    ));
    assert_eq!(
        classify(None, Duration::from_secs(2)),
        DialogResult::Cancelled
    );
    let saved = with_extension(DialogResult::Picked("shot".into()), "png");
    assert_eq!(saved, DialogResult::Picked("shot.png".into()));
    let kept = with_extension(DialogResult::Picked("s.RON".into()), "ron");
    assert_eq!(kept, DialogResult::Picked("s.RON".into()));
}

#[test]
fn typed_paths_are_trimmed_and_expanded() {
    assert_eq!(parse_path_text("   "), None);
    assert_eq!(
        parse_path_text(" a/b.obj \n"),
        Some(PathBuf::from("a/b.obj"))
    );
    if let Some(home) = std::env::var_os("HOME") {
        assert_eq!(
            parse_path_text("~/m.obj"),
            Some(Path::new(&home).join("m.obj"))
        );
    }
}
