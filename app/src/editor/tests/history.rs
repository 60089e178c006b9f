//! Undo / redo on the real editor (issue 14, part 1): a slider drag is one
//! step that undo and redo restore exactly, in the document and in the
//! renderer, with no pipeline; a long random sequence of edits, undos and
//! redos ends where a replay of the surviving steps does; opening another
//! scene clears the history after the unsaved-changes prompt.

use glam::{Mat4, Vec3};
use ubershade_renderer::scene::{Light, Material, Param};
use ubershade_renderer::tangents::TangentMethod;

use super::*;
use crate::editor::document::history::Document;

fn document(harness: &Harness<'_, EditorApp>) -> Document {
    let state = &harness.state().state;
    Document::of(&state.scene, &state.tangent_methods, None)
}

/// Compares two documents field by field; the error names the first
/// field that differs.
fn same_document(what: &str, got: &Document, want: &Document) -> TestResult {
    for (index, (a, b)) in got.materials.iter().zip(&want.materials).enumerate() {
        if a != b {
            return Err(format!("{what}: material {index} differs:\n{a:?}\nwant\n{b:?}").into());
        }
    }
    let fields: [(&str, bool); 7] = [
        (
            "material count",
            got.materials.len() == want.materials.len(),
        ),
        ("objects", got.objects == want.objects),
        ("lights", got.lights == want.lights),
        ("light cloud", got.light_cloud == want.light_cloud),
        ("ambient", got.ambient == want.ambient),
        ("environment", got.environment == want.environment),
        (
            "tangent methods",
            got.tangent_methods == want.tangent_methods,
        ),
    ];
    match fields.iter().find(|(_, same)| !same) {
        Some((field, _)) => Err(format!("{what}: the documents' {field} differ").into()),
        None => Ok(()),
    }
}

/// The renderer holds the document's materials and lights.
fn renderer_follows(what: &str, harness: &Harness<'_, EditorApp>) -> TestResult {
    let app = harness.state();
    let renderer = app
        .viewport
        .renderer()
        .and_then(|r| r.scene())
        .ok_or("no renderer with a scene")?;
    for (index, material) in app.state.scene.materials.iter().enumerate() {
        if renderer.material(index) != Some(material) {
            return Err(format!(
                "{what}: the renderer's material {index} is {:?}, the document's {material:?}",
                renderer.material(index)
            )
            .into());
        }
    }
    if renderer.all_lights() != app.state.scene.all_lights().as_slice() {
        return Err(format!("{what}: the renderer's lights are not the document's").into());
    }
    Ok(())
}

/// Presses a shortcut; one frame handles it (and renders the result).
fn press(harness: &mut Harness<'_, EditorApp>, modifiers: egui::Modifiers, key: egui::Key) {
    harness.key_press_modifiers(modifiers, key);
    harness.step();
}

fn undo(harness: &mut Harness<'_, EditorApp>) {
    press(harness, egui::Modifiers::COMMAND, egui::Key::Z);
}

fn redo(harness: &mut Harness<'_, EditorApp>) {
    press(
        harness,
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
}

editor_test!(
    an_alpha_x_drag_is_one_step_that_undo_and_redo_restore_exactly,
    "default",
    |harness| {
        let pipelines = renderer_stats(&harness).pipeline_creations;
        harness.click_label("brushed disc · brushed steel");
        let before = document(&harness);
        drag_slider(&mut harness, "alpha_x", |_| {});
        let after = document(&harness);
        let steps = harness.state().state.history.steps().len();
        if steps != 2 || after == before {
            return Err(format!("the drag made {} steps, not 1", steps - 1).into());
        }
        let label = harness.state().state.history.undo_label().unwrap_or("");
        if label != "brushed steel: alpha_x" {
            return Err(format!("the step is labelled {label:?}").into());
        }
        harness.click_label("Edit");
        let _ = harness.get_by_label_contains("Undo brushed steel: alpha_x");
        harness.key_press(egui::Key::Escape);
        harness.run();

        let bytes = renderer_stats(&harness).edit_upload_bytes;
        undo(&mut harness);
        same_document("after undo", &document(&harness), &before)?;
        renderer_follows("after undo", &harness)?;
        let undo_bytes = renderer_stats(&harness).edit_upload_bytes - bytes;
        if harness.state().state.dirty {
            return Err("undoing back to the opened scene leaves it unsaved".into());
        }

        let bytes = renderer_stats(&harness).edit_upload_bytes;
        redo(&mut harness);
        same_document("after redo", &document(&harness), &after)?;
        renderer_follows("after redo", &harness)?;
        let redo_bytes = renderer_stats(&harness).edit_upload_bytes - bytes;
        if !harness.state().state.dirty {
            return Err("redo must mark the scene unsaved again".into());
        }
        // Ctrl+Y redoes too.
        undo(&mut harness);
        press(&mut harness, egui::Modifiers::COMMAND, egui::Key::Y);
        same_document("after Ctrl+Y", &document(&harness), &after)?;

        // One material's table entry, as a plain value edit writes.
        let bytes = renderer_stats(&harness).edit_upload_bytes;
        let index = harness.state().state.selected_material().ok_or("none")?;
        let mut edited = harness.state().state.scene.materials[index].clone();
        edited.alpha_y *= 0.5;
        harness.state_mut().state.set_material(index, edited);
        harness.run();
        let entry_bytes = renderer_stats(&harness).edit_upload_bytes - bytes;
        if undo_bytes != entry_bytes || redo_bytes != entry_bytes {
            return Err(format!(
            "undo wrote {undo_bytes} B and redo {redo_bytes} B: one material entry is {entry_bytes} B"
        )
        .into());
        }
        if renderer_stats(&harness).pipeline_creations != pipelines {
            return Err("undo / redo created a pipeline".into());
        }
    }
);

/// One edit of the random sequence, replayable on another editor.
#[derive(Clone, Debug)]
enum Change {
    Material(usize, Box<Material>),
    Lights(Vec<Light>),
    Tangents(usize, TangentMethod),
    Transform(usize, Mat4),
}

impl Change {
    fn apply(&self, state: &mut EditorState) -> TestResult {
        match self {
            Change::Material(index, material) => state.set_material(*index, (**material).clone()),
            Change::Lights(lights) => {
                state.scene.lights = lights.clone();
                state.lights_changed();
            }
            Change::Tangents(mesh, method) => state.set_tangent_method(*mesh, *method)?,
            Change::Transform(object, transform) => {
                state.scene.objects[*object].transform = *transform;
                state
                    .pending_edits
                    .push(ubershade_renderer::Edit::Transform {
                        object: *object,
                        transform: *transform,
                    });
            }
        }
        Ok(())
    }
}

/// A small deterministic generator (xorshift).
struct Random(u64);

impl Random {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn unit(&mut self) -> f32 {
        (self.next() % 1_000_000) as f32 / 1_000_000.0
    }
}

/// A random change of the document `state` holds (never a no-op).
fn random_change(random: &mut Random, state: &EditorState) -> Change {
    let scene = &state.scene;
    match random.below(4) {
        0 | 1 => {
            let index = random.below(scene.materials.len());
            let mut material = scene.materials[index].clone();
            let param = Param::ALL[random.below(Param::COUNT)];
            let (lo, hi) = param.spec().range;
            let value = lo as f32 + (hi.min(10.0) - lo) as f32 * (0.1 + 0.8 * random.unit());
            let mut current = material.get(param);
            let channel = match param.spec().kind {
                ubershade_renderer::material_models::ParamKind::Colour => random.below(3),
                ubershade_renderer::material_models::ParamKind::Scalar => 0,
            };
            current[channel] = value;
            material.set(param, current);
            Change::Material(index, Box::new(material))
        }
        2 => {
            let mut lights = scene.lights.clone();
            match random.below(3) {
                0 if lights.len() > 1 => {
                    let index = random.below(lights.len());
                    lights.remove(index);
                }
                1 => lights.push(Light {
                    position: Vec3::new(random.unit() * 4.0 - 2.0, 3.0, random.unit()),
                    ..Light::default()
                }),
                _ => {
                    let index = random.below(lights.len().max(1));
                    if let Some(light) = lights.get_mut(index) {
                        light.intensity = 1.0 + 20.0 * random.unit();
                        light.color = [random.unit(), 0.5, 1.0];
                    } else {
                        lights.push(Light::default());
                    }
                }
            }
            Change::Lights(lights)
        }
        _ if random.below(2) == 0 => {
            let mesh = random.below(scene.meshes.len());
            let method = match state.tangent_method(mesh) {
                TangentMethod::Seed => TangentMethod::Mikktspace,
                TangentMethod::Mikktspace => TangentMethod::Seed,
            };
            Change::Tangents(mesh, method)
        }
        _ => {
            let object = random.below(scene.objects.len());
            let offset = Vec3::new(random.unit() - 0.5, 0.0, random.unit() - 0.5);
            Change::Transform(
                object,
                Mat4::from_translation(offset) * scene.objects[object].transform,
            )
        }
    }
}

#[test]
fn random_edits_undos_and_redos_end_equal_to_a_replay_of_the_surviving_steps() -> TestResult {
    for_each_backend("200 random edits, undos and redos", |_, context| {
        // Nothing is clicked: a small window, so a small viewport.
        let size = egui::vec2(760.0, 420.0);
        let (Some(mut harness), Some(mut replay)) = (
            editor_of_size(context, "default", None, size)?,
            editor_of_size(context, "default", None, size)?,
        ) else {
            return Ok(());
        };
        harness.run();
        let pipelines = renderer_stats(&harness).pipeline_creations;
        let mut random = Random(0x9e37_79b9_7f4a_7c15);
        // The steps the sequence made, and how many of them are applied.
        let (mut changes, mut position) = (Vec::<Change>::new(), 0_usize);
        for _ in 0..200 {
            match random.below(4) {
                0 => {
                    undo(&mut harness);
                    position = position.saturating_sub(1);
                }
                1 => {
                    redo(&mut harness);
                    position = (position + 1).min(changes.len());
                }
                _ => {
                    let change = random_change(&mut random, &harness.state().state);
                    change.apply(&mut harness.state_mut().state)?;
                    harness.step();
                    changes.truncate(position);
                    changes.push(change);
                    position += 1;
                }
            }
            let history = &harness.state().state.history;
            if history.position() != position {
                return Err(format!(
                    "the history is at step {} where the sequence is at {position}",
                    history.position()
                )
                .into());
            }
        }
        replay.run();
        for change in &changes[..position] {
            change.apply(&mut replay.state_mut().state)?;
            replay.step();
        }
        harness.run();
        replay.run();
        same_document(
            "the sequence against the replay",
            &document(&harness),
            &document(&replay),
        )?;
        renderer_follows("the sequence", &harness)?;
        renderer_follows("the replay", &replay)?;
        if output(&harness) != output(&replay) {
            return Err("the sequence and the replay render different images".into());
        }
        if renderer_stats(&harness).pipeline_creations != pipelines {
            return Err("the sequence created a pipeline".into());
        }
        Ok(())
    })
}

editor_test!(
    opening_another_scene_asks_then_clears_the_history,
    "default",
    |harness| {
        let mut material = harness.state().state.scene.materials[1].clone();
        material.exponent += 10.0;
        harness.state_mut().state.set_material(1, material);
        harness.run();
        if harness.state().state.history.steps().len() != 2 {
            return Err("the edit made no step".into());
        }
        harness.menu_item("Scene", "material-test");
        // The unsaved-changes prompt comes first; the history is intact.
        if harness.state().state.history.steps().len() != 2 {
            return Err("the history was cleared before the prompt".into());
        }
        harness.click_label("Discard");
        let state = &harness.state().state;
        if state.scene.name != "material-test" || state.history.steps().len() != 1 {
            return Err(format!(
                "after Discard: scene {}, {} steps",
                state.scene.name,
                state.history.steps().len()
            )
            .into());
        }
        if state.history.undo_label().is_some() {
            return Err("an opened scene has nothing to undo".into());
        }
    }
);

#[test]
fn environment_steps_undo_and_redo_through_the_renderer() -> TestResult {
    use ubershade_renderer::environment::Environment;
    for_each_editor("default", |mut harness| {
        harness.run();
        let state = &mut harness.state_mut().state;
        crate::editor::windows::environment::replace_environment(
            state,
            Some(Environment::default()),
            0.0,
        );
        harness.run();
        let sky = harness.state().state.scene.environment.clone();
        let brighter = Environment {
            intensity: 2.5,
            ..sky.clone().ok_or("no sky")?
        };
        let state = &mut harness.state_mut().state;
        state.scene.environment = Some(brighter.clone());
        state
            .pending_edits
            .push(ubershade_renderer::Edit::EnvironmentSettings(Box::new(
                brighter.clone(),
            )));
        harness.run();
        let labels: Vec<&str> = harness
            .state()
            .state
            .history
            .steps()
            .iter()
            .map(|s| s.label.as_str())
            .collect();
        if labels[1..] != ["Add the environment", "Environment settings"] {
            return Err(format!("the environment's steps are {labels:?}").into());
        }
        let in_renderer = |harness: &Harness<'_, EditorApp>| {
            harness
                .state()
                .viewport
                .renderer()
                .and_then(|r| r.environment().settings().cloned())
        };
        undo(&mut harness);
        harness.run();
        if harness.state().state.scene.environment != sky || in_renderer(&harness) != sky {
            return Err(format!(
                "undoing the intensity: document {:?}, renderer {:?}",
                harness.state().state.scene.environment,
                in_renderer(&harness)
            )
            .into());
        }
        undo(&mut harness);
        harness.run();
        if harness.state().state.scene.environment.is_some() || in_renderer(&harness).is_some() {
            return Err("undoing the environment left one".into());
        }
        redo(&mut harness);
        redo(&mut harness);
        harness.run();
        if in_renderer(&harness) != Some(brighter.clone())
            || harness.state().state.scene.environment != Some(brighter)
        {
            return Err(format!("redoing both: renderer {:?}", in_renderer(&harness)).into());
        }
        Ok(())
    })
}
