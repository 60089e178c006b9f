//! The Library window and the material clipboard through the real editor:
//! Apply reaches the document and the renderer with no pipeline, Save
//! selected lists the new entry (and a bad file beside it is one line),
//! previews render and are redrawn when the material changes, Ctrl+C /
//! Ctrl+V (egui's Copy / Paste events) copy a material between objects but
//! not while a text field has the keyboard.

use super::*;
use crate::editor::windows::library::preview::{Preview, Previews};
use crate::editor::windows::library::{Origin, stored_from_scene};

/// Opens View → Library… on the library folder `dir` and steps until
/// every preview is rendered.
fn open_library(harness: &mut Harness<'_, EditorApp>, dir: &Path) {
    harness.state_mut().library.set_dir(Some(dir.to_path_buf()));
    harness.click_label("View");
    harness.get_by_label("Library…").click();
    step_until(harness, "the library previews", |app| {
        app.library.open && app.library.library().is_some() && !app.library.previews_pending()
    });
    harness.run();
}

/// Material `index` in the document and in the renderer.
fn document_and_renderer(
    harness: &Harness<'_, EditorApp>,
    index: usize,
) -> Result<
    (
        ubershade_renderer::scene::Material,
        ubershade_renderer::scene::Material,
    ),
    String,
> {
    let app = harness.state();
    let document = app.state.scene.materials.get(index).cloned();
    let renderer = app
        .viewport
        .renderer()
        .and_then(|r| r.scene()?.material(index))
        .cloned();
    document
        .zip(renderer)
        .ok_or_else(|| format!("no material {index}"))
}

#[test]
fn apply_reaches_the_document_and_renderer_without_pipelines() -> TestResult {
    let dir = tempfile::tempdir()?;
    for_each_editor("default", |mut harness| {
        harness.run();
        let target = select_material(&mut harness, "gold torus · gold")?;
        open_library(&mut harness, dir.path());
        let before = renderer_stats(&harness).pipeline_creations;
        harness.get_by_label("polished copper").scroll_to_me();
        harness.run();
        harness.click_label("polished copper");
        harness.click_label("Apply");
        harness.run();
        let (document, renderer) = document_and_renderer(&harness, target)?;
        assert_eq!(
            document.name, "polished copper",
            "the document holds the preset"
        );
        assert_eq!((document.m, document.n), (0.12, 2.4));
        assert_eq!(
            renderer, document,
            "the renderer holds the applied material"
        );
        assert_eq!(
            renderer_stats(&harness).pipeline_creations,
            before,
            "a same-model apply creates no pipeline"
        );
        assert!(harness.state().state.dirty, "Apply is an unsaved change");
        Ok(())
    })
}

#[test]
fn save_selected_lists_the_entry_and_a_bad_file_is_one_line() -> TestResult {
    let dir = tempfile::tempdir()?;
    let bad = dir.path().join("bad.ron");
    std::fs::write(&bad, "(name: \"bad\", diffuse: oops)")?;
    for_each_editor("default", |mut harness| {
        harness.run();
        harness.click_label("wooden cube · wood");
        open_library(&mut harness, dir.path());
        let shown = bad.display().to_string();
        assert!(
            harness.query_by_label_contains(&shown).is_some(),
            "the window shows an error naming {shown}"
        );
        harness.type_into("Library name", "My Wood");
        harness.get_by_label("Save selected to library").click();
        step_until(&mut harness, "the new entry's preview", |app| {
            !app.library.previews_pending()
        });
        let library = harness
            .state()
            .library
            .library()
            .ok_or("the library is read")?;
        let users: Vec<(&str, &Origin)> = library
            .entries
            .iter()
            .filter(|e| e.origin != Origin::Preset)
            .map(|e| (e.name(), &e.origin))
            .collect();
        let expected = Origin::User(dir.path().join("my-wood.ron"));
        assert_eq!(users, [("My Wood", &expected)], "the saved entry lists");
        assert_eq!(
            library.errors.len(),
            1,
            "the bad file still errs: {:?}",
            library.errors
        );
        let error = &library.errors[0];
        assert!(
            error.starts_with(&shown) && !error.contains('\n'),
            "one line naming the file: {error}"
        );
        let text = std::fs::read_to_string(dir.path().join("my-wood.ron"))?;
        assert!(
            text.contains("builtin:wood"),
            "the procedural texture by name:\n{text}"
        );
        std::fs::remove_file(dir.path().join("my-wood.ron"))?;
        Ok(())
    })
}

/// The cached preview pixels of material `index` of the document.
fn preview_pixels(
    harness: &Harness<'_, EditorApp>,
    index: usize,
) -> Result<Vec<egui::Color32>, String> {
    let app = harness.state();
    let stored = stored_from_scene(&app.state, index).ok_or("no such material")?;
    match app
        .library
        .previews
        .cached(&stored.material, &stored.textures)
    {
        Some(Preview::Ready(_, pixels)) => Ok(pixels.clone()),
        Some(Preview::Failed(reason)) => Err(format!("the preview failed: {reason}")),
        None => Err("no preview rendered".into()),
    }
}

#[test]
fn the_preview_renders_and_is_redrawn_after_the_material_changes() -> TestResult {
    let dir = tempfile::tempdir()?;
    for_each_editor("default", |mut harness| {
        harness.run();
        let index = select_material(&mut harness, "satin sphere · blue satin")?;
        open_library(&mut harness, dir.path());
        let first = preview_pixels(&harness, index)?;
        let distinct: std::collections::HashSet<_> = first.iter().collect();
        assert!(
            distinct.len() > 50,
            "a shaded sphere, not a flat image: {} colours",
            distinct.len()
        );
        let rendered = harness.state().library.previews.rendered;
        let mut material = harness.state().state.scene.materials[index].clone();
        material.diffuse = [0.8, 0.1, 0.05];
        harness.state_mut().state.set_material(index, material);
        step_until(&mut harness, "the new preview", |app| {
            !app.library.previews_pending()
        });
        let second = preview_pixels(&harness, index)?;
        assert_eq!(
            harness.state().library.previews.rendered,
            rendered + 1,
            "one new render"
        );
        assert_ne!(
            first, second,
            "the preview was redrawn for the new material"
        );
        Ok(())
    })
}

editor_test!(
    copy_and_paste_copy_a_material_between_objects,
    "default",
    |harness| {
        let source = select_material(&mut harness, "brushed disc · brushed steel")?;
        harness.event(egui::Event::Copy);
        harness.run();
        let copied = harness
            .output()
            .platform_output
            .commands
            .iter()
            .find_map(|c| match c {
                egui::OutputCommand::CopyText(text) => Some(text.clone()),
                _ => None,
            })
            .or_else(|| {
                harness
                    .state()
                    .library
                    .clipboard
                    .as_ref()
                    .map(|c| c.text.clone())
            })
            .ok_or("Copy put text on the clipboard")?;
        assert!(copied.contains("builtin:brushed"), "{copied}");

        // With a text field focused, Paste is the field's (the name may
        // take the text; the material stays Lambertian).
        let target = select_material(&mut harness, "wooden cube · wood")?;
        harness.send_to_field("Name", egui::Event::Paste(copied.clone()));
        assert_eq!(
            harness.state().state.scene.materials[target].model,
            MaterialModel::Lambertian,
            "no material paste while typing"
        );

        // Clicking the outline takes the keyboard from the field.
        harness.get_by_label_contains("wooden cube ·").click();
        harness.run();
        assert!(!harness.ctx.egui_wants_keyboard_input(), "the field let go");
        let textures = harness.state().state.scene.textures.len();
        let before = renderer_stats(&harness).pipeline_creations;
        harness.event(egui::Event::Paste(copied));
        harness.run();
        harness.run();
        let (document, renderer) = document_and_renderer(&harness, target)?;
        let source_material = harness.state().state.scene.materials[source].clone();
        assert_eq!(document, source_material, "the wood became brushed steel");
        assert_eq!(renderer, document, "and so did the renderer's");
        assert_eq!(
            harness.state().state.scene.textures.len(),
            textures,
            "the equal texture is reused"
        );
        assert_eq!(
            renderer_stats(&harness).pipeline_creations,
            before,
            "a paste creates no pipeline"
        );

        // The paste is one undoable step.
        // (The wood's name took the text pasted into its field above.)
        let label = harness.state().state.history.undo_label().unwrap_or("");
        assert!(
            label.starts_with("Replace wood") && label.ends_with("with brushed steel"),
            "the paste's undo step: {label}"
        );
        harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
        harness.run();
        let (document, renderer) = document_and_renderer(&harness, target)?;
        assert!(
            document.name.starts_with("wood"),
            "undo restores the pasted-over material: {}",
            document.name
        );
        assert_eq!(document.model, MaterialModel::Lambertian);
        assert_eq!(renderer, document, "and so does the renderer");
        assert_eq!(
            renderer_stats(&harness).pipeline_creations,
            before,
            "the undo creates no pipeline"
        );
    }
);

#[test]
fn a_preview_without_a_renderer_is_a_text_placeholder() {
    let mut previews = Previews::default();
    let material = ubershade_renderer::scene::Material::default();
    let mut harness = Harness::new_ui(|ui| {
        previews.begin_frame();
        previews.show(ui, None, &material, &[]);
    });
    harness.run();
    harness.get_by_label_contains("no preview: no GPU renderer");
}
