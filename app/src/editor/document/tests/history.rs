//! The document's tests: the undo history driven through `EditorState`
//! (a step per change, its cost, the saved step).

use crate::editor::document::history::*;
use crate::editor::document::state::EditorState;
use std::sync::Arc;
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::scene::{Light, Material, SceneObject};

type TestResult = Result<(), Box<dyn std::error::Error>>;

/// One slider step shares everything but the edited material, and the
/// measured bytes per step stay small (printed for docs/undo.md).
/// Every field the one list of scene fields says the history undoes
/// (`SCENE_FIELDS`, `Undoable::Yes`), changed on material-test, makes a
/// step; undo puts it back and redo brings the change back. A field the
/// document leaves out fails naming it.
#[test]
fn every_undoable_scene_field_is_undone_and_redone() -> TestResult {
    use ubershade_renderer::scene::{SCENE_FIELDS, Undoable};
    let base = builtin_scene("material-test")?;
    let mut checked = 0;
    for field in SCENE_FIELDS.iter().filter(|f| f.undoable == Undoable::Yes) {
        let mut state = EditorState::new(base.clone());
        (field.change)(&mut state.scene);
        let changed = (field.text)(&state.scene);
        if changed == (field.text)(&base) {
            return Err(format!("changing {} changes nothing in material-test", field.name).into());
        }
        state.record_step(false);
        if state.history.position() != 1 {
            return Err(format!("the history does not see a change of {}", field.name).into());
        }
        state.undo(0.0);
        if (field.text)(&state.scene) != (field.text)(&base) {
            return Err(format!("undo does not put {} back", field.name).into());
        }
        state.redo(0.0);
        if (field.text)(&state.scene) != changed {
            return Err(format!("redo does not bring the change of {} back", field.name).into());
        }
        checked += 1;
    }
    if checked < 6 {
        return Err(format!("only {checked} undoable fields").into());
    }
    Ok(())
}

#[test]
fn a_value_step_costs_one_material_and_the_limit_bounds_the_steps() -> TestResult {
    for name in ["default", "material-test", "many-lights"] {
        let mut scene = builtin_scene(name)?;
        let mut history = History::new(&scene, &[], true);
        if history.record(&scene, &[]).is_some() {
            return Err(format!("{name}: an unchanged document made a step").into());
        }
        let opened = history.memory_bytes();
        scene.materials[0].diffuse[0] *= 0.5;
        history.record(&scene, &[]).ok_or("the edit made no step")?;
        let value_step = history.memory_bytes() - opened;
        let material_bytes = size_of::<Material>() + scene.materials[0].name.capacity();
        let step_overhead = 64 + scene.materials.len() * size_of::<Arc<Material>>() + 64;
        if value_step > material_bytes + step_overhead {
            return Err(format!(
                "{name}: a value step takes {value_step} B, more than one material ({material_bytes} B) and the step's own {step_overhead} B"
            )
            .into());
        }
        scene.lights.push(Light::default());
        history
            .record(&scene, &[])
            .ok_or("the light made no step")?;
        let light_step = history.memory_bytes() - opened - value_step;
        eprintln!(
            "{name}: opened {opened} B, value step {value_step} B, light step {light_step} B ({} materials, {} lights)",
            scene.materials.len(),
            scene.lights.len()
        );
        if !history.at_saved() && history.position() == 0 {
            return Err("position".into());
        }
        for i in 0..HISTORY_LIMIT + 20 {
            scene.materials[0].diffuse[1] = i as f32 / 1000.0;
            history.record(&scene, &[]);
        }
        if history.steps().len() != HISTORY_LIMIT {
            return Err(format!(
                "{name}: {} steps kept, the limit is {HISTORY_LIMIT}",
                history.steps().len()
            )
            .into());
        }
    }
    Ok(())
}

/// At scale (200,000 objects), an object edit stores only what it
/// changed: at most `OBJECT_STEP_BOUND` per step, in the figure the
/// History window shows. Its undo restores the object and queues one
/// transform edit; the step's bytes and the undo's CPU time are printed
/// for docs/undo.md (a figure, never a bound: no speed in a test).
#[test]
fn an_object_step_at_200000_objects_stays_small() -> TestResult {
    const OBJECT_STEP_BOUND: usize = 1 << 20;
    let mut scene = builtin_scene("default")?;
    let template = scene.objects.first().cloned().ok_or("no object")?;
    scene.objects = (0..200_000)
        .map(|i| SceneObject {
            name: format!("part{i}"),
            transform: glam::Mat4::from_translation(glam::Vec3::new(i as f32, 0.0, 0.0)),
            ..template.clone()
        })
        .collect();
    let mut state = EditorState::new(scene);
    let opened = state.history.memory_bytes();
    let moved = 123_457;
    let before = state.scene.objects[moved].transform;
    let after = glam::Mat4::from_translation(glam::Vec3::new(0.0, 5.0, 0.0)) * before;
    state.scene.objects[moved].transform = after;
    state.record_step(false);
    let step = state.history.memory_bytes() - opened;
    state.pending_edits.clear();
    let start = std::time::Instant::now();
    state.undo(0.0);
    let undo_ms = start.elapsed().as_secs_f64() * 1e3;
    if state.scene.objects[moved].transform != before {
        return Err("undo did not put the object back".into());
    }
    let start = std::time::Instant::now();
    state.redo(0.0);
    let redo_ms = start.elapsed().as_secs_f64() * 1e3;
    eprintln!(
        "200000 objects: opened {opened} B, one object step {step} B, undo {undo_ms:.2} ms, redo {redo_ms:.2} ms (CPU)"
    );
    if step > OBJECT_STEP_BOUND {
        return Err(format!(
            "one object step at 200000 objects takes {step} B, more than {OBJECT_STEP_BOUND} B"
        )
        .into());
    }
    if step < size_of::<SceneObject>() {
        return Err(
            format!("the memory figure ({step} B) does not count the step's object").into(),
        );
    }
    if state.scene.objects[moved].transform != after {
        return Err("redo did not bring the move back".into());
    }
    let transforms = state
        .pending_edits
        .iter()
        .filter(|e| matches!(e, ubershade_renderer::Edit::Transform { .. }))
        .count();
    if transforms != 2 {
        return Err(format!("undo + redo queued {transforms} transform edits, not 2").into());
    }
    Ok(())
}

#[test]
fn the_saved_step_is_forgotten_when_its_branch_is_dropped() -> TestResult {
    let mut scene = builtin_scene("default")?;
    let mut history = History::new(&scene, &[], true);
    scene.ambient = [0.5; 3];
    history.record(&scene, &[]);
    history.mark_saved(true);
    history.jump(0).ok_or("no step 0")?;
    if history.at_saved() {
        return Err("step 0 is not the saved step any more".into());
    }
    scene.ambient = [0.25; 3];
    history.record(&scene, &[]);
    // The saved step was undone and replaced: no step is saved now.
    history.jump(0).ok_or("no step 0")?;
    if history.at_saved() || history.jump(1).is_none() || history.at_saved() {
        return Err("a dropped step stayed the saved one".into());
    }
    Ok(())
}
