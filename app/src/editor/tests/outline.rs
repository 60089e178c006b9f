//! The outline at scale (issue 16): the object list is filtered through the
//! real panel, and only the rows in view are laid out.

use super::*;

/// A scene of `count` objects named `part N` (the default scene's first
/// mesh and material).
fn parts_scene(count: usize) -> ubershade_renderer::scene::Scene {
    let mut scene = builtin_scene("default").unwrap_or_default();
    let template = scene.objects.first().cloned();
    if let Some(template) = template {
        scene.objects = (0..count)
            .map(|i| ubershade_renderer::scene::SceneObject {
                name: format!("part {i}"),
                ..template.clone()
            })
            .collect();
    }
    scene
}

#[test]
fn the_filter_box_narrows_the_object_list_and_rows_are_virtualized() -> TestResult {
    // No GPU is needed: the viewport shows its error, the outline works.
    let state = EditorState::new(parts_scene(20_000));
    let viewport = Viewport::new(None, &state);
    let app = EditorApp::with_viewport(state, viewport);
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1200.0, 800.0))
        .build_ui_state(|ui, app: &mut EditorApp| app.show(ui, None), app);
    harness.run();
    // Only the rows in view exist: the first part, not the last.
    assert!(
        harness.query_by_label("part 0 · ground").is_some(),
        "the first row is not shown"
    );
    assert!(
        harness.query_by_label("part 19999 · ground").is_none(),
        "a row far out of view was laid out: the list is not virtualized"
    );
    harness.type_into("Filter:", "19999");
    harness.run();
    assert!(
        harness.query_by_label("part 19999 · ground").is_some(),
        "the filtered row is not shown"
    );
    assert!(
        harness.query_by_label("part 0 · ground").is_none(),
        "a row the filter excludes is still shown"
    );
    assert!(harness.query_by_label("1 of 20000 objects").is_some());
    harness.click_label("part 19999 · ground");
    assert_eq!(
        harness.state().state.selection,
        crate::editor::document::state::Selection::Object(19_999),
        "a click on a filtered row selects that object"
    );
    Ok(())
}
