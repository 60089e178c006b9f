//! The view settings from the keyboard and the View menu: view modes by
//! key and selector, the tone map, and the g-buffer layout.

use super::*;

editor_test!(
    views_switch_by_key_and_by_selector_but_not_while_typing,
    "material-test",
    |harness| {
        harness.event(egui::Event::Text("7".into()));
        harness.run();
        assert_eq!(harness.state().state.scene.view.mode, ViewMode::Normals);
        harness.event(egui::Event::Text("w".into()));
        harness.run();
        assert!(harness.state().state.scene.view.wireframe);

        harness.click_label("View");
        harness
            .get_by_label(ViewMode::Diffuse.display_name())
            .click();
        harness.run();
        assert_eq!(harness.state().state.scene.view.mode, ViewMode::Diffuse);

        // With a text field focused, digits are text, not view keys.
        harness.click_label("lambertian · lambert bricks");
        harness.type_into("Name", "3");
        assert_eq!(
            harness.state().state.scene.view.mode,
            ViewMode::Diffuse,
            "typing did not switch the view"
        );
    }
);

editor_test!(
    the_view_menu_picks_the_tone_map,
    "material-test",
    |harness| {
        let before = harness.state().state.scene.view;
        assert_eq!(before.tonemap, ToneMap::Clamp);
        harness.click_label("View");
        harness
            .get_by_label(ToneMap::Reinhard.display_name())
            .click();
        harness.run();
        let after = harness.state().state.scene.view;
        assert_eq!(
            after.tonemap,
            ToneMap::Reinhard,
            "the View menu's radio button set the operator"
        );
        assert_eq!(
            after.exposure, before.exposure,
            "picking an operator left the exposure alone"
        );
    }
);

editor_test!(
    the_gbuffer_layout_switches_from_the_view_menu,
    "material-test",
    |harness| {
        let before = output(&harness);
        for (label, precision, encoding) in [
            ("compact", Precision::Compact, NormalEncoding::Octahedral),
            ("spheremap", Precision::Compact, NormalEncoding::Spheremap),
            ("f16", Precision::F16, NormalEncoding::Spheremap),
        ] {
            harness.click_label("View");
            harness.get_by_label(label).click();
            harness.run();
            let app = harness.state();
            assert_eq!(
                (
                    app.state.scene.view.precision,
                    app.state.scene.view.encoding
                ),
                (precision, encoding)
            );
            let layout = app.viewport.renderer().map(|r| r.layout());
            assert_eq!(
                layout.map(|l| (l.precision, l.encoding)),
                Some((precision, encoding)),
                "the renderer rebuilt its passes for {label}"
            );
            assert!(
                !output(&harness).is_empty(),
                "{label}: the viewport renders"
            );
        }
        // The lit image is the same scene in every layout: close to the first.
        let after = output(&harness);
        let differing = differing_bytes(&before, &after, 8);
        assert!(
            differing * 100 < before.len(),
            "{differing} of {} bytes differ after the layout switches",
            before.len()
        );
    }
);
