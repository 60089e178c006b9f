//! Tests of `windows/outline.rs`.

use glam::Mat4;

use super::*;

fn objects(names: &[&str]) -> Vec<SceneObject> {
    names
        .iter()
        .map(|name| SceneObject {
            name: (*name).into(),
            mesh: 0,
            material: 0,
            transform: Mat4::IDENTITY,
        })
        .collect()
}

#[test]
fn the_filter_keeps_names_containing_the_text_and_follows_the_scene() {
    let mut filter = ObjectFilter::default();
    let scene = objects(&["Bolt M6", "nut", "bolt M8", "washer"]);
    assert_eq!(filter.matches(&scene), &[0, 1, 2, 3], "empty text: all");
    filter.text = "BOLT".into();
    assert_eq!(filter.matches(&scene), &[0, 2], "case-insensitive contains");
    filter.text = "m8".into();
    assert_eq!(filter.matches(&scene), &[2]);
    // Another scene with the same text: recomputed, not the cached rows.
    let other = objects(&["m8 a", "m8 b", "x"]);
    assert_eq!(
        filter.matches(&other),
        &[0, 1],
        "stale rows of the last scene"
    );
}
