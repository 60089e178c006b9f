//! Tests of [`super`]: the autosave schedule, the recovery file's round
//! trip (built-in and OBJ scenes), which file a session may remove, and the
//! once-only report of a scene that cannot be written. The prompt itself is
//! driven in the editor's UI tests (`tests.rs`).

use super::*;
use ubershade_renderer::builtin::{builtin_scene, obj_scene};
use ubershade_renderer::scene::{MaterialModel, MeshSource};

type TestResult = Result<(), Box<dyn std::error::Error>>;

/// The document of a fresh editor on built-in scene `name`.
fn state_on(name: &str) -> Result<EditorState, Box<dyn std::error::Error>> {
    Ok(EditorState::new(builtin_scene(name)?))
}

/// Edits material 0 the way the inspector does (marks the scene unsaved).
fn edit_material(state: &mut EditorState, exponent: f32) {
    let mut material = state.scene.materials[0].clone();
    material.model = MaterialModel::WardAniso;
    material.exponent = exponent;
    material.alpha_x = 0.31;
    state.set_material(0, material);
}

/// Ticks at `now`, then waits for the write it started (if any).
fn tick_and_wait(recovery: &mut Recovery, state: &mut EditorState, now: f64) {
    recovery.tick(state, now);
    recovery.finish_write(state, now);
}

/// A tick (waited for) at each of `intervals` autosave intervals.
fn tick_intervals(
    recovery: &mut Recovery,
    state: &mut EditorState,
    intervals: std::ops::Range<u32>,
) {
    for t in intervals {
        tick_and_wait(recovery, state, f64::from(t) * AUTOSAVE_INTERVAL_S);
    }
}

/// The first tick (which only schedules) and the one an interval later
/// that writes the recovery file, waited for.
fn autosave(recovery: &mut Recovery, state: &mut EditorState) {
    tick_and_wait(recovery, state, 0.0);
    tick_and_wait(recovery, state, AUTOSAVE_INTERVAL_S);
}

/// [`edit_material`] to `exponent`, then [`autosave`].
fn edit_and_autosave(recovery: &mut Recovery, state: &mut EditorState, exponent: f32) {
    edit_material(state, exponent);
    autosave(recovery, state);
}

/// A session on "default" autosaving into a fresh folder (returned, to
/// keep it alive), after one edit and its autosave.
fn autosaved_session()
-> Result<(tempfile::TempDir, Recovery, EditorState), Box<dyn std::error::Error>> {
    let dir = tempfile::tempdir()?;
    let mut recovery = Recovery::in_dir(dir.path());
    let mut state = state_on("default")?;
    edit_and_autosave(&mut recovery, &mut state, 20.0);
    Ok((dir, recovery, state))
}

fn error_toasts(state: &EditorState) -> Vec<String> {
    state
        .toasts
        .iter()
        .filter(|t| t.is_error)
        .map(|t| t.text.clone())
        .collect()
}

#[test]
fn the_autosave_waits_for_the_interval_and_round_trips_the_scene() -> TestResult {
    let dir = tempfile::tempdir()?;
    let mut recovery = Recovery::in_dir(dir.path());
    assert!(!recovery.is_offering(), "an empty folder offers nothing");
    let mut state = state_on("material-test")?;
    state.scene_path = Some("/projects/look.ron".into());

    tick_and_wait(&mut recovery, &mut state, 0.0);
    edit_material(&mut state, 77.0);
    tick_and_wait(&mut recovery, &mut state, 1.0);
    assert_eq!(
        recovery.due_in(1.0),
        Some(AUTOSAVE_INTERVAL_S),
        "the editor wakes up for the autosave"
    );
    tick_and_wait(&mut recovery, &mut state, 1.0 + AUTOSAVE_INTERVAL_S - 0.1);
    assert!(
        !recovery.file().exists(),
        "no autosave before the interval has passed"
    );
    tick_and_wait(&mut recovery, &mut state, 1.0 + AUTOSAVE_INTERVAL_S);
    assert!(recovery.file().exists(), "the autosave is written");
    assert_eq!(error_toasts(&state), Vec::<String>::new());

    let (scene, scene_path) = load(recovery.file()).map_err(|e| e.to_string())?;
    assert_eq!(scene_path, state.scene_path);
    assert_eq!(scene.name, state.scene.name);
    assert_eq!(scene.materials, state.scene.materials, "every material");
    assert_eq!(scene.materials[0].exponent, 77.0);
    assert_eq!(scene.lights, state.scene.lights);
    assert_eq!(scene.camera, state.scene.camera);
    assert_eq!(scene.objects.len(), state.scene.objects.len());

    // The next session finds it and shows what it holds.
    let next = Recovery::in_dir(dir.path());
    assert!(next.is_offering());
    let found = RecoveryFile::read(next.file()).map_err(|e| e.to_string())?;
    assert_eq!(found.scene.name, "material-test");
    let saved_at = found.saved_at_text(SystemTime::now());
    assert!(saved_at.contains("(just now)"), "{saved_at}");
    Ok(())
}

#[test]
fn an_obj_scene_recovers_its_mesh_and_texture_from_another_folder() -> TestResult {
    let models = tempfile::tempdir()?;
    let texture = image::RgbaImage::from_fn(4, 2, |x, y| {
        image::Rgba([x as u8 * 60, y as u8 * 90, 7, 255])
    });
    texture.save(models.path().join("tex.png"))?;
    std::fs::write(
        models.path().join("quad.mtl"),
        "newmtl paint\nKd 1 1 1\nmap_Kd tex.png\n",
    )?;
    std::fs::write(
        models.path().join("quad.obj"),
        "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
         vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl paint\nf 1/1 2/2 3/3 4/4\n",
    )?;
    let (mut scene, _) = obj_scene(&models.path().join("quad.obj"))?;
    absolutize_mesh_sources(&mut scene, Path::new("."));
    let mut state = EditorState::new(scene);
    edit_material(&mut state, 12.0);

    let dir = tempfile::tempdir()?;
    let mut recovery = Recovery::in_dir(dir.path());
    autosave(&mut recovery, &mut state);
    let (recovered, _) = load(recovery.file()).map_err(|e| e.to_string())?;
    assert_eq!(recovered.materials, state.scene.materials);
    assert_eq!(recovered.mesh_sources, state.scene.mesh_sources);
    assert!(
        recovered
            .mesh_sources
            .iter()
            .all(|s| matches!(s, MeshSource::Obj { path, .. } if Path::new(path).is_absolute())),
        "{:?}",
        recovered.mesh_sources
    );
    let counts = |s: &Scene| {
        s.meshes
            .iter()
            .map(|m| m.vertex_count())
            .collect::<Vec<_>>()
    };
    assert_eq!(counts(&recovered), counts(&state.scene));
    let pixels = |s: &Scene| {
        s.textures
            .iter()
            .map(|t| t.rgba8.clone())
            .collect::<Vec<_>>()
    };
    assert!(pixels(&recovered) == pixels(&state.scene), "texture pixels");
    Ok(())
}

#[test]
fn a_clean_scene_removes_only_this_sessions_file() -> TestResult {
    let (dir, mut recovery, mut state) = autosaved_session()?;
    assert!(recovery.file().exists());

    // Saved (or discarded): the file goes.
    state.dirty = false;
    tick_and_wait(&mut recovery, &mut state, AUTOSAVE_INTERVAL_S + 1.0);
    assert!(
        !recovery.file().exists(),
        "a clean scene has nothing to recover"
    );

    // A file left by an earlier session is kept until the user answers,
    // whatever this session does meanwhile.
    let previous = recovery.file().to_path_buf();
    let mut crashed = state_on("default")?;
    edit_material(&mut crashed, 30.0);
    let mut earlier = Recovery::in_dir(dir.path());
    autosave(&mut earlier, &mut crashed);
    let before = std::fs::read(&previous)?;
    let mut third = Recovery::in_dir(dir.path());
    assert!(third.is_offering());
    let mut fresh = state_on("default")?;
    tick_and_wait(&mut third, &mut fresh, 0.0);
    third.remove(&mut fresh, 0.0);
    edit_material(&mut fresh, 40.0);
    tick_intervals(&mut third, &mut fresh, 1..4);
    assert_eq!(
        std::fs::read(&previous)?,
        before,
        "not overwritten, not removed"
    );
    assert_eq!(
        third.due_in(0.0),
        None,
        "no autosave while the prompt is up"
    );
    third.discard_found(&mut fresh, 0.0);
    assert!(!previous.exists(), "Discard removes it");
    Ok(())
}

#[test]
fn an_unchanged_scene_is_not_rewritten() -> TestResult {
    let (_dir, mut recovery, mut state) = autosaved_session()?;
    std::fs::remove_file(recovery.file())?;
    tick_and_wait(&mut recovery, &mut state, 2.0 * AUTOSAVE_INTERVAL_S);
    assert!(
        !recovery.file().exists(),
        "the same scene is not written again"
    );
    edit_material(&mut state, 21.0);
    tick_and_wait(&mut recovery, &mut state, 3.0 * AUTOSAVE_INTERVAL_S);
    assert!(recovery.file().exists(), "a changed scene is");
    Ok(())
}

#[test]
fn a_scene_that_cannot_be_written_is_reported_once() -> TestResult {
    let dir = tempfile::tempdir()?;
    let mut recovery = Recovery::in_dir(dir.path());
    let mut state = state_on("default")?;
    // A mesh without a recorded source (nothing to rebuild it from).
    state.scene.mesh_sources.pop();
    edit_material(&mut state, 20.0);
    tick_intervals(&mut recovery, &mut state, 0..5);
    let errors = error_toasts(&state);
    assert_eq!(errors.len(), 1, "reported once: {errors:?}");
    assert!(errors[0].contains("mesh sources"), "{errors:?}");
    assert!(!recovery.file().exists());
    Ok(())
}

#[test]
fn a_failed_write_is_reported_once_and_retried() -> TestResult {
    let dir = tempfile::tempdir()?;
    // A file where the recovery folder should be: the folder cannot be made.
    let blocked = dir.path().join("blocked");
    std::fs::write(&blocked, "not a folder")?;
    let mut recovery = Recovery::in_dir(&blocked);
    let mut state = state_on("default")?;
    edit_material(&mut state, 20.0);
    tick_intervals(&mut recovery, &mut state, 0..4);
    let errors = error_toasts(&state);
    assert_eq!(errors.len(), 1, "reported once: {errors:?}");
    assert!(
        errors[0].contains("blocked"),
        "names the folder: {errors:?}"
    );
    // Once the folder can be made, the next autosave writes the file.
    std::fs::remove_file(&blocked)?;
    tick_and_wait(&mut recovery, &mut state, 4.0 * AUTOSAVE_INTERVAL_S);
    assert!(recovery.file().exists());
    Ok(())
}

#[test]
fn an_unreadable_recovery_file_is_offered_with_its_reason() -> TestResult {
    let dir = tempfile::tempdir()?;
    let file = dir.path().join(RECOVERY_FILE_NAME);
    std::fs::write(&file, "( this is not a recovery file")?;
    let recovery = Recovery::in_dir(dir.path());
    assert!(recovery.is_offering());
    let error = load(&file).err().unwrap_or_default();
    assert!(
        error.contains(RECOVERY_FILE_NAME) && error.contains("not a recovery file"),
        "{error}"
    );
    Ok(())
}

#[test]
fn durations_read_as_a_person_says_them() {
    let cases = [
        (0, "just now"),
        (42, "42 s ago"),
        (60 * 12 + 5, "12 min ago"),
        (3600 * 3, "3 h ago"),
        (86400 * 2 + 7, "2 days ago"),
    ];
    for (seconds, want) in cases {
        assert_eq!(ago_text(Duration::from_secs(seconds)), want);
    }
}
