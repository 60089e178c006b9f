//! egui_kittest tests that drive the real editor: its outline, inspector,
//! menus, viewport keys and crash recovery, with a headless renderer
//! (lavapipe or llvmpipe where there is no GPU) behind the viewport.

use std::path::Path;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use crate::bench::record::BenchRecord;
use eframe::egui;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use ubershade_renderer::builtin::builtin_scene;
use ubershade_renderer::gpu::{GpuContext, backends_required, test_contexts};
use ubershade_renderer::scene::{
    Culling, MaterialModel, NormalEncoding, Precision, ToneMap, ViewMode,
};
use ubershade_renderer::{Renderer, RendererOptions};

use crate::editor::EditorApp;
use crate::editor::document::recovery::Recovery;
use crate::editor::document::state::EditorState;

/// A test of the editor on the built-in scene `scene`, on every backend
/// ([`for_each_editor`]), after one first frame:
/// `editor_test!(name, "scene", |harness| { … })`. The body may use `?`.
macro_rules! editor_test {
    ($name:ident, $scene:literal, |$harness:ident| $body:block) => {
        #[test]
        fn $name() -> TestResult {
            for_each_editor($scene, |mut $harness| {
                $harness.run();
                $body
                Ok(())
            })
        }
    };
}

mod adaptive;
mod commands;
mod compare;
mod environment;
mod gpu_faults;
mod history;
mod library;
mod outline;
mod recovery;
mod views;
mod windows;
use crate::editor::viewport::Viewport;

/// The two steps every UI test repeats, as one call each.
pub(crate) trait Clicks {
    /// Clicks the widget labelled `label` and runs the frames it answers in.
    fn click_label(&mut self, label: &str);
    /// Opens `menu` and clicks its `item`.
    fn menu_item(&mut self, menu: &str, item: &str) {
        self.click_label(menu);
        self.click_label(item);
    }
    /// Sets the slider labelled `label` to `value` (through AccessKit).
    fn set_slider(&mut self, label: &str, value: f64);
    /// Sets the widget labelled `label` (a drag value) to `value`.
    fn set_labelled_value(&mut self, label: &str, value: f64);
    /// Focuses the text field labelled `label` and sends it `event`.
    fn send_to_field(&mut self, label: &str, event: egui::Event);
    /// Types `text` into the text field labelled `label`.
    fn type_into(&mut self, label: &str, text: &str) {
        self.send_to_field(label, egui::Event::Text(text.into()));
    }
}

impl<State> Clicks for Harness<'_, State> {
    fn click_label(&mut self, label: &str) {
        self.get_by_label(label).click();
        self.run();
    }

    fn set_slider(&mut self, label: &str, value: f64) {
        self.get_by_role_and_label(Role::Slider, label)
            .set_value_accesskit(value);
        self.run();
    }

    fn set_labelled_value(&mut self, label: &str, value: f64) {
        self.get_by_label(label).set_value_accesskit(value);
        self.run();
    }

    fn send_to_field(&mut self, label: &str, event: egui::Event) {
        self.get_by_role_and_label(Role::TextInput, label).focus();
        self.run();
        self.event(event);
        self.run();
    }
}

/// Clicks the outline row `outline_label` and gives the index of the
/// material that selects (an error when none is selected).
pub(super) fn select_material(
    harness: &mut Harness<'_, EditorApp>,
    outline_label: &str,
) -> Result<usize, String> {
    harness.click_label(outline_label);
    harness
        .state()
        .state
        .selected_material()
        .ok_or_else(|| format!("clicking {outline_label:?} selected no material"))
}

/// The viewport renderer's counters (all 0 while it has none).
pub(super) fn renderer_stats(
    harness: &Harness<'_, EditorApp>,
) -> ubershade_renderer::RendererStats {
    harness
        .state()
        .viewport
        .renderer()
        .map(Renderer::stats)
        .unwrap_or_default()
}

/// How many of the bytes of `a` and `b` differ by more than `tolerance`.
pub(super) fn differing_bytes(a: &[u8], b: &[u8], tolerance: u8) -> usize {
    a.iter()
        .zip(b)
        .filter(|(x, y)| x.abs_diff(**y) > tolerance)
        .count()
}

/// A test's result: `?` works on any error, and a failure names it.
pub(super) type TestResult = Result<(), Box<dyn std::error::Error>>;

/// One GPU editor test at a time: the software rasterizers already use
/// every core, and GL contexts are happier not created concurrently.
static GPU_LOCK: Mutex<()> = Mutex::new(());

/// Runs `test` once per backend under test (`UBERSHADE_TEST_BACKENDS`,
/// default `vulkan,gl`), each on a fresh headless device. A backend without
/// an adapter is skipped with a note, or fails the test when
/// `UBERSHADE_REQUIRE_BACKENDS=1`; a failure names the backend.
pub(super) fn for_each_backend(
    what: &str,
    mut test: impl FnMut(&str, &GpuContext) -> TestResult,
) -> TestResult {
    let _guard = GPU_LOCK
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    for (backend, context) in test_contexts(what)? {
        test(&backend, &context)
            .map_err(|e| format!("{what} on {backend} ({}): {e}", context.describe()))?;
    }
    Ok(())
}

/// Runs `test` with an editor on `scene_name` (headless renderer, no
/// autosave) once per backend under test, as [`for_each_backend`].
pub(super) fn for_each_editor(
    scene_name: &str,
    mut test: impl FnMut(Harness<'static, EditorApp>) -> TestResult,
) -> TestResult {
    for_each_backend(
        &format!("the editor on {scene_name}"),
        |_, context| match editor_on(context, scene_name, None)? {
            Some(harness) => test(harness),
            None => Ok(()),
        },
    )
}

/// An editor on `scene_name` with a 320×240 headless renderer on `context`,
/// autosaving to (and recovering from) `recovery_dir` if given. A scene that
/// does not build is an error; a renderer that does not build on this
/// adapter is an error when `UBERSHADE_REQUIRE_BACKENDS=1`, else `None`
/// with a note.
fn editor_on(
    context: &GpuContext,
    scene_name: &str,
    recovery_dir: Option<&Path>,
) -> Result<Option<Harness<'static, EditorApp>>, Box<dyn std::error::Error>> {
    editor_of_size(context, scene_name, recovery_dir, egui::vec2(1100.0, 760.0))
}

/// [`editor_on`] in a window of `size` points (a test that clicks nothing
/// may take a small one: the viewport, rendered every frame, is smaller).
fn editor_of_size(
    context: &GpuContext,
    scene_name: &str,
    recovery_dir: Option<&Path>,
    size: egui::Vec2,
) -> Result<Option<Harness<'static, EditorApp>>, Box<dyn std::error::Error>> {
    let scene =
        builtin_scene(scene_name).map_err(|e| format!("the scene {scene_name} must build: {e}"))?;
    let config = RendererOptions::new(320, 240, scene.view);
    let renderer = match Renderer::new(&context.render_device(), config) {
        Ok(renderer) => renderer,
        Err(e) if backends_required() => {
            return Err(format!("the renderer must build on {}: {e}", context.describe()).into());
        }
        Err(e) => {
            eprintln!(
                "note: editor test skipped, no renderer on {}: {e}",
                context.describe()
            );
            return Ok(None);
        }
    };
    let viewport = Viewport::with_renderer(renderer, context.describe());
    let mut app = EditorApp::with_viewport(EditorState::new(scene), viewport);
    app.files.no_dialogs = true;
    app.files.recovery = recovery_dir.map(Recovery::in_dir);
    Ok(Some(Harness::builder().with_size(size).build_ui_state(
        |ui, app: &mut EditorApp| app.show(ui, None),
        app,
    )))
}

/// Drags the slider labelled `label` from its middle to its right end in
/// four steps, calling `each_step` after each, and releases it.
pub(super) fn drag_slider(
    harness: &mut Harness<'_, EditorApp>,
    label: &str,
    mut each_step: impl FnMut(&Harness<'_, EditorApp>),
) {
    let rect = harness.get_by_role_and_label(Role::Slider, label).rect();
    let (start, end) = (rect.center(), rect.right_center() - egui::vec2(2.0, 0.0));
    harness.drag_at(start);
    harness.step();
    for t in 1..=4 {
        harness.hover_at(start.lerp(end, t as f32 / 4.0));
        harness.step();
        each_step(harness);
    }
    harness.drop_at(end);
    harness.run();
}

pub(super) fn output(harness: &Harness<'_, EditorApp>) -> Vec<u8> {
    harness
        .state()
        .viewport
        .renderer()
        .and_then(|r| r.readback().output().ok())
        .map(|image| image.bytes)
        .unwrap_or_default()
}

/// Steps until `done` holds (loads finish on another thread).
pub(super) fn step_until(
    harness: &mut Harness<'_, EditorApp>,
    what: &str,
    done: impl Fn(&EditorApp) -> bool,
) {
    let start = Instant::now();
    while !done(harness.state()) {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "timed out waiting for {what}"
        );
        harness.step();
        std::thread::sleep(Duration::from_millis(20));
    }
    harness.step();
}

editor_test!(
    model_switch_and_alpha_drag_reach_the_renderer_without_pipelines,
    "default",
    |harness| {
        let before = output(&harness);
        let pipelines = renderer_stats(&harness).pipeline_creations;

        let material = select_material(&mut harness, "satin sphere · blue satin")?;
        harness.get_by_role(Role::ComboBox).click();
        harness.run();
        harness.click_label("Anisotropic Ward");

        drag_slider(&mut harness, "alpha_x", |harness| {
            let stats = renderer_stats(harness).pipeline_creations;
            assert_eq!(stats, pipelines, "a slider drag must not create pipelines");
        });

        let app = harness.state();
        let in_renderer = app
            .viewport
            .renderer()
            .and_then(|r| r.scene()?.material(material))
            .cloned();
        let Some(in_renderer) = in_renderer else {
            panic!("the renderer has no material {material}");
        };
        assert_eq!(
            in_renderer.model,
            MaterialModel::WardAniso,
            "the model switch reached the renderer"
        );
        assert_eq!(
            in_renderer, app.state.scene.materials[material],
            "the renderer holds the edited material"
        );
        assert!(
            in_renderer.alpha_x > 0.5,
            "alpha_x was dragged up: {}",
            in_renderer.alpha_x
        );
        assert_eq!(
            renderer_stats(&harness).pipeline_creations,
            pipelines,
            "no pipeline was created"
        );
        assert!(app.state.dirty, "the edit marks the scene unsaved");
        assert_ne!(output(&harness), before, "the viewport image changed");
    }
);
/// The text of the editor's first error toast ("" without one).
pub(super) fn first_error_toast(app: &EditorApp) -> String {
    app.state
        .toasts
        .iter()
        .find(|t| t.is_error)
        .map(|t| t.text.clone())
        .unwrap_or_default()
}

/// File → Open model…, typed into the path field (no native dialog here).
fn open_model_by_path(harness: &mut Harness<'_, EditorApp>, path: &str) {
    harness.menu_item("File", "Open model…");
    harness.type_into("Path:", path);
    harness.click_label("Open");
}

#[test]
fn an_obj_opens_by_path() -> TestResult {
    // A model of the test's own (a tetrahedron with UVs and normals).
    let dir = tempfile::tempdir()?;
    let model = dir.path().join("tetra.obj");
    std::fs::write(
        &model,
        "o tetra\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n\
         vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 -1\nvn 0 -1 0\nvn -1 0 0\nvn 0.577 0.577 0.577\n\
         f 1/1/1 3/3/1 2/2/1\nf 1/1/2 2/2/2 4/3/2\nf 1/1/3 4/3/3 3/2/3\nf 2/1/4 3/2/4 4/3/4\n",
    )?;
    for_each_editor("default", |mut harness| {
        harness.run();
        open_model_by_path(&mut harness, &model.to_string_lossy());
        step_until(&mut harness, "the model to load", |app| {
            app.state.scene.name == "tetra.obj"
        });
        let app = harness.state();
        assert_eq!(app.state.scene.meshes.len(), 1);
        assert!(
            !app.state.needs_upload,
            "the loaded scene reached the renderer"
        );
        assert!(app.viewport.error.is_none(), "{:?}", app.viewport.error);
        Ok(())
    })
}

editor_test!(
    a_failed_load_keeps_the_scene_and_names_the_file,
    "default",
    |harness| {
        let objects = harness.state().state.scene.objects.len();
        open_model_by_path(&mut harness, "/nonexistent/missing-model.obj");
        step_until(&mut harness, "the error", |app| {
            app.state.toasts.iter().any(|t| t.is_error)
        });
        let app = harness.state();
        assert_eq!(app.state.scene.name, "default", "the scene is untouched");
        assert_eq!(app.state.scene.objects.len(), objects);
        let error = first_error_toast(app);
        assert!(
            error.contains("missing-model.obj"),
            "the error names the file: {error}"
        );
    }
);

editor_test!(
    the_tangent_method_switches_per_mesh,
    "material-test",
    |harness| {
        harness.click_label("brushed disc · aniso brushed");
        let object = match harness.state().state.selection {
            crate::editor::document::state::Selection::Object(object) => object,
            other => panic!("selection is {other:?}"),
        };
        let mesh = harness.state().state.scene.objects[object].mesh;
        let before = harness.state().state.scene.meshes[mesh].tangents.clone();
        let pipelines = renderer_stats(&harness).pipeline_creations;
        harness.click_label("mikktspace");
        let app = harness.state();
        assert_eq!(
            app.state.tangent_method(mesh),
            ubershade_renderer::tangents::TangentMethod::Mikktspace
        );
        assert_eq!(app.state.scene.meshes[mesh].tangents.len(), before.len());
        assert!(app.viewport.error.is_none(), "{:?}", app.viewport.error);
        assert!(
            app.state.pending_edits.is_empty(),
            "the tangent stream reached the renderer"
        );
        assert_eq!(renderer_stats(&harness).pipeline_creations, pipelines);
    }
);
#[test]
fn the_performance_panel_measures_the_current_scene() -> TestResult {
    for_each_backend("the performance panel", |_, context| {
        match editor_on(context, "many-lights", None)? {
            Some(harness) => performance_panel_measures(harness),
            None => Ok(()),
        }
    })
}

/// The body of `the_performance_panel_measures_the_current_scene`.
/// Clicks the Performance window's `button`, sees its job start and waits
/// for it (the panel repaints while the job runs, with a spinner: a step,
/// not a run, sees it running).
fn run_measurement(harness: &mut Harness<'_, EditorApp>, button: &str) {
    harness.get_by_label(button).click();
    harness.step();
    assert!(
        harness.state().performance.running(),
        "{button}: the measurement did not start"
    );
    harness.state_mut().performance.wait();
    harness.run();
}

fn performance_panel_measures(mut harness: Harness<'static, EditorApp>) -> TestResult {
    {
        harness.run();
        harness.menu_item("View", "Performance…");
        assert!(harness.state().performance.open);
        run_measurement(&mut harness, "Measure this scene");
        let records = harness.state().performance.records().to_vec();
        // The forward reference plus every culling × precision.
        assert_eq!(
            records.len(),
            1 + Culling::ALL.len() * Precision::ALL.len(),
            "{records:?}"
        );
        assert!(
            records
                .iter()
                .all(|r| r.ms_median.is_finite() && r.ms_median > 0.0)
        );
        // f32 matches the reference to rounding; f16 positions are the
        // imprecise ones near lights (README, bench), compact in between,
        // on every backend and culling mode (the GL compact-tiled race of
        // docs/reliability-gpu.md is gone since d65f6e4; the repeat test in
        // tests/integration/culling.rs guards it).
        let bound = |r: &BenchRecord| match r.precision.as_str() {
            "f32" => 1e-5,
            "compact" => 1e-2,
            _ => 1.0,
        };
        assert!(
            records
                .iter()
                .all(|r| r.rmse.is_finite() && r.rmse < bound(r)),
            "{records:?}"
        );
        let lights = harness.state().state.scene.all_lights().len() as u32;
        assert!(
            records
                .iter()
                .all(|r| r.lights == lights && r.scene == "many-lights")
        );
        let measured = harness.state().performance.measured().to_string();
        assert!(
            measured.starts_with("many-lights, 64 lights, "),
            "{measured}"
        );
        // The results are on screen (chart and table).
        harness.get_by_label(&format!("Measured on {measured}"));

        // The IBL rows (a 64-spp "converged" reference keeps the test short).
        harness.state_mut().performance.ibl_converged_spp = Some(64);
        run_measurement(&mut harness, "Measure IBL paths");
        let ibl = harness.state().performance.ibl_records().to_vec();
        let lightings: Vec<(&str, Option<u32>)> =
            ibl.iter().map(|r| (r.lighting.as_str(), r.spp)).collect();
        assert_eq!(
            lightings,
            [
                ("point", None),
                ("reference", Some(1)),
                ("reference", Some(4)),
                ("reference", Some(16)),
                ("reference", Some(64)),
                ("reference", Some(256)),
                ("prefiltered", None),
                ("filtered", Some(8)),
                ("filtered", Some(16)),
                ("filtered", Some(32)),
                ("filtered", Some(64)),
            ],
            "the IBL rows"
        );
        assert!(
            ibl.iter()
                .all(|r| r.ms_median.is_finite() && r.ms_median > 0.0)
        );
        // More samples, less error (against a 64-spp reference, 64 spp is that image).
        let rmse = |spp| {
            ibl.iter()
                .find(|r| r.lighting == "reference" && r.spp == Some(spp))
                .map_or(f64::NAN, |r| r.rmse)
        };
        assert!(rmse(1) > rmse(16) && rmse(64) < 1e-6, "{ibl:?}");
        // Every row but the baseline's is divided by the baseline timed beside it.
        assert!(
            ibl.iter()
                .all(|r| (r.lighting == "point") == r.baseline_ms.is_none()),
            "{ibl:?}"
        );
        harness.get_by_label("IBL reference, 16 spp");
        harness.get_by_label("IBL prefiltered");
        harness.get_by_label("IBL filtered, 32 samples");
        // The IBL chart shows the filtered path and its own front (the
        // scene chart above has the other).
        harness.get_by_label("filtered (8–64 samples)");
        let fronts = harness.get_all_by_label("Pareto front").count();
        assert_eq!(fronts, 2, "Pareto fronts on screen");
        Ok(())
    }
}
