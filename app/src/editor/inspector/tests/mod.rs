//! egui_kittest tests that drive the real inspector widgets.

use std::path::PathBuf;

use eframe::egui;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use glam::Vec3;
use ubershade_renderer::brdf_guards::ALPHA_RANGE;
use ubershade_renderer::scene::{
    Light, LightCloud, Material, MaterialModel, OrbitCamera, Param, TextureImage, TextureSource,
    WardVariant,
};

use super::*;
use crate::editor::tests::Clicks as _;

/// What the material harness keeps between frames.
struct MaterialState {
    material: Material,
    textures: Vec<TextureImage>,
    thumbnails: Thumbnails,
    /// Frames that reported `changed`.
    changes: usize,
    loads: Vec<TextureSlotRef>,
}

impl MaterialState {
    fn new(material: Material) -> Self {
        MaterialState {
            material,
            textures: vec![checker()],
            thumbnails: Thumbnails::new(),
            changes: 0,
            loads: Vec::new(),
        }
    }
}

/// A 128×128 checker texture loaded from "checker.png".
fn checker() -> TextureImage {
    let (w, h) = (128u32, 128u32);
    let rgba = (0..w * h)
        .flat_map(|i| {
            let v = if ((i % w) / 16 + (i / w) / 16) % 2 == 0 {
                255
            } else {
                0
            };
            [v, v, v, 255]
        })
        .collect();
    TextureImage {
        source: TextureSource::File(PathBuf::from("/tmp/textures/checker.png")),
        width: w,
        height: h,
        rgba8: rgba,
    }
}

fn material_harness(material: Material) -> Harness<'static, MaterialState> {
    Harness::builder()
        .with_size(egui::vec2(520.0, 900.0))
        .build_ui_state(
            |ui, s: &mut MaterialState| {
                let r = material_inspector(ui, &mut s.material, &s.textures, &mut s.thumbnails);
                s.changes += usize::from(r.changed);
                s.loads.extend(r.load_texture);
            },
            MaterialState::new(material),
        )
}

fn ward_aniso(alpha_x: f32, alpha_y: f32) -> Material {
    anisotropic(MaterialModel::WardAniso, alpha_x, alpha_y)
}

fn anisotropic(model: MaterialModel, alpha_x: f32, alpha_y: f32) -> Material {
    Material {
        alpha_x,
        alpha_y,
        ..Material::new("brushed", model)
    }
}

/// A harness that shows `plot` of a fresh material of `model`, with the
/// plot's default state.
pub(crate) fn plot_harness<S: Default + 'static>(
    model: MaterialModel,
    plot: fn(&mut egui::Ui, &Material, &mut S),
) -> Harness<'static, (Material, S)> {
    Harness::new_ui_state(
        move |ui, (material, state): &mut (Material, S)| plot(ui, material, state),
        (Material::new("m", model), S::default()),
    )
}

#[test]
fn inspector_showing_a_material_changes_nothing() {
    for model in MaterialModel::ALL {
        // An exponent past the §3.4 range (as a file may hold) is left as is.
        // Colours that do not survive egui's RGB → HSV → RGB round trip.
        let material = Material {
            exponent: 2e4,
            color: [0.9, 0.2, 0.3],
            diffuse: [0.1, 0.2, 0.3],
            specular: [0.7, 0.05, 0.02],
            ..Material::new("m", model)
        };
        let mut harness = material_harness(material.clone());
        harness.run();
        assert_eq!(harness.state().material, material, "{model:?}");
        assert_eq!(harness.state().changes, 0, "{model:?}");
    }
}

#[test]
fn inspector_model_switch_keeps_diffuse() {
    let material = Material {
        diffuse: [0.1, 0.2, 0.3],
        ..Material::new("m", MaterialModel::Lambertian)
    };
    let mut harness = material_harness(material);
    harness.get_by_role(Role::ComboBox).click();
    harness.run();
    harness.click_label("Anisotropic Ward");
    let state = harness.state();
    assert_eq!(state.material.model, MaterialModel::WardAniso);
    assert_eq!(state.material.diffuse, [0.1, 0.2, 0.3]);
    assert_eq!(state.changes, 1);
    // The new model's widgets are shown.
    harness.get_by_role_and_label(Role::Slider, "alpha_x");
    harness.get_by_label("Isotropic lock");
}

#[test]
fn inspector_ward_variant_switch() {
    for model in [MaterialModel::Ward, MaterialModel::WardAniso] {
        let mut harness = material_harness(Material::new("w", model));
        harness
            .get_by_label(WardVariant::Bounded.cli_name())
            .click();
        harness.run();
        assert_eq!(harness.state().material.variant, WardVariant::Bounded);
        assert_eq!(harness.state().changes, 1);
        harness
            .get_by_label(WardVariant::Ward1992.cli_name())
            .click();
        harness.run();
        assert_eq!(harness.state().material.variant, WardVariant::Ward1992);
        assert_eq!(harness.state().changes, 2);
    }
}

/// GGX offers the multiple-scattering compensation and the checkbox turns
/// it on and off (one change each); the other models do not offer it.
#[test]
fn inspector_multiscatter_checkbox_is_ggx_only() {
    let mut harness = material_harness(Material::new("g", MaterialModel::Ggx));
    assert!(!harness.state().material.multiscatter);
    harness.get_by_label(MULTISCATTER_LABEL).click();
    harness.run();
    assert!(
        harness.state().material.multiscatter,
        "the checkbox did not turn it on"
    );
    assert_eq!(harness.state().changes, 1);
    harness.get_by_label(MULTISCATTER_LABEL).click();
    harness.run();
    assert!(!harness.state().material.multiscatter);
    assert_eq!(harness.state().changes, 2);
    for model in MaterialModel::ALL
        .into_iter()
        .filter(|m| !m.spec().multiscatter)
    {
        let harness = material_harness(Material::new("m", model));
        assert!(
            harness.query_by_label(MULTISCATTER_LABEL).is_none(),
            "{model:?} offers the GGX compensation"
        );
    }
}

/// Clicks the `n`th widget labelled `label` (in layout order).
fn click_nth(harness: &Harness<'_, MaterialState>, label: &str, n: usize) {
    match harness.get_all_by_label(label).nth(n) {
        Some(node) => node.click(),
        None => panic!("no widget #{n} labelled {label:?}"),
    }
}

#[test]
fn inspector_clear_and_load_texture_slots() {
    let mut material = ward_aniso(0.1, 0.4);
    material.set_texture(Param::Diffuse, Some(0));
    material.set_texture(Param::AlphaY, Some(0));
    let mut harness = material_harness(material);
    harness.run();
    assert_eq!(harness.get_all_by_label("set: checker.png").count(), 2);
    // Slots in order: diffuse, specular, alpha_x, alpha_y.
    assert_eq!(harness.get_all_by_label("Clear").count(), 4);
    assert_eq!(harness.get_all_by_label("Load…").count(), 4);

    click_nth(&harness, "Clear", 3);
    harness.run();
    assert_eq!(harness.state().material.texture(Param::AlphaY), None);
    assert_eq!(harness.state().material.texture(Param::Diffuse), Some(0));
    assert_eq!(harness.state().changes, 1);

    click_nth(&harness, "Clear", 0);
    harness.run();
    assert_eq!(harness.state().material.texture(Param::Diffuse), None);
    assert_eq!(harness.state().changes, 2);
    assert!(harness.query_by_label("set: checker.png").is_none());

    click_nth(&harness, "Load…", 1);
    harness.run();
    assert_eq!(harness.state().loads, [TextureSlotRef::Specular]);
    assert_eq!(harness.state().changes, 2, "Load… alone changes nothing");
}

#[test]
fn inspector_scalar_scale_edits() {
    let mut harness = material_harness(Material::new("c", MaterialModel::CookTorrance));
    harness.set_labelled_value("n scale", 100.0);
    assert_eq!(harness.state().material.scale(Param::N), 100.0);
    assert_eq!(harness.state().changes, 1);
}

#[test]
fn inspector_offers_ggx_with_the_anisotropic_sliders() {
    let mut harness = material_harness(Material::new("m", MaterialModel::Lambertian));
    harness.get_by_role(Role::ComboBox).click();
    harness.run();
    harness
        .get_by_label(MaterialModel::Ggx.display_name())
        .click();
    harness.run();
    assert_eq!(harness.state().material.model, MaterialModel::Ggx);
    harness.get_by_role_and_label(Role::Slider, "alpha_x");
    harness.get_by_role_and_label(Role::Slider, "alpha_y");
    harness.get_by_label("Isotropic lock");
    assert!(
        harness
            .query_by_label(WardVariant::Bounded.cli_name())
            .is_none(),
        "GGX has no Ward variant"
    );
}

#[test]
fn inspector_isotropic_lock_moves_alpha_y() {
    let locked_models = MaterialModel::ALL
        .into_iter()
        .filter(|m| m.spec().isotropic_lock.is_some());
    assert_eq!(locked_models.clone().count(), 2, "anisotropic Ward and GGX");
    for model in locked_models {
        isotropic_lock_moves_alpha_y(model);
    }
}

fn isotropic_lock_moves_alpha_y(model: MaterialModel) {
    let mut harness = material_harness(anisotropic(model, 0.1, 0.4));
    // Unlocked: alpha_x moves alone.
    harness.set_slider("alpha_x", 0.2);
    assert_eq!(harness.state().material.alpha_x, 0.2);
    assert_eq!(harness.state().material.alpha_y, 0.4);

    // Locking makes it isotropic, then alpha_y follows alpha_x and back.
    harness.click_label("Isotropic lock");
    assert_eq!(harness.state().material.alpha_y, 0.2);
    harness.set_slider("alpha_x", 0.35);
    assert_eq!(harness.state().material.alpha_x, 0.35);
    assert_eq!(harness.state().material.alpha_y, 0.35);
    harness.set_slider("alpha_y", 0.05);
    assert_eq!(harness.state().material.alpha_x, 0.05);
    assert_eq!(harness.state().material.alpha_y, 0.05);
    assert_eq!(harness.state().changes, 4);
}

#[test]
fn inspector_slider_set_to_same_value_is_no_change() {
    let mut harness = material_harness(ward_aniso(0.25, 0.4));
    harness.set_slider("alpha_x", 0.25);
    assert_eq!(harness.state().changes, 0);
}

#[test]
fn inspector_alpha_slider_drags_within_range() {
    let mut harness = material_harness(ward_aniso(0.5, 0.4));
    let rect = harness
        .get_by_role_and_label(Role::Slider, "alpha_x")
        .rect();
    let (start, end) = (rect.center(), rect.left_center() + egui::vec2(1.0, 0.0));
    harness.drag_at(start);
    harness.step();
    for t in 1..=4 {
        harness.hover_at(start.lerp(end, t as f32 / 4.0));
        harness.step();
        assert!(
            harness.state().changes >= 1,
            "each drag step updates the material"
        );
    }
    harness.drop_at(end);
    harness.run();
    let alpha_x = harness.state().material.alpha_x;
    assert!(alpha_x < 0.1, "dragged to the left end: {alpha_x}");
    assert!(
        alpha_x >= ALPHA_RANGE.0 as f32,
        "clamped into range: {alpha_x}"
    );
    assert_eq!(harness.state().material.alpha_y, 0.4);
}

#[test]
fn inspector_slots_of_each_model() {
    use Param::{Diffuse, Specular};
    assert_eq!(slots_of(MaterialModel::Unshaded), [Diffuse]);
    assert_eq!(slots_of(MaterialModel::Lambertian), [Diffuse]);
    assert_eq!(
        slots_of(MaterialModel::BlinnPhong),
        [Diffuse, Specular, Param::Exponent]
    );
    assert_eq!(
        slots_of(MaterialModel::CookTorrance),
        [Diffuse, Specular, Param::M, Param::N]
    );
    assert_eq!(
        slots_of(MaterialModel::WardAniso),
        [Diffuse, Specular, Param::AlphaX, Param::AlphaY]
    );
    assert_eq!(
        slots_of(MaterialModel::Ggx),
        slots_of(MaterialModel::WardAniso),
        "GGX binds the anisotropic Ward slots"
    );
}

#[test]
fn inspector_differs_treats_nan_as_unchanged() {
    let a = Material {
        alpha: f32::NAN,
        ..Material::default()
    };
    assert!(!differs(&a, &a.clone()));
    assert!(differs(&a, &Material::default()));
}

/// Runs `inspect` on `value` in a harness; returns the harness whose state
/// is `(value, frames that reported a change)`.
fn value_harness<T: 'static>(
    value: T,
    inspect: fn(&mut egui::Ui, &mut T) -> bool,
) -> Harness<'static, (T, usize)> {
    Harness::builder()
        .with_size(egui::vec2(520.0, 600.0))
        .build_ui_state(
            move |ui, s: &mut (T, usize)| {
                s.1 += usize::from(inspect(ui, &mut s.0));
            },
            (value, 0),
        )
}

#[test]
fn inspector_scene_items_shown_unchanged() {
    let camera = OrbitCamera {
        yaw: 0.123_456_7,
        pitch: -0.3,
        ..OrbitCamera::default()
    };
    let mut h = value_harness(camera, camera_inspector);
    h.run();
    assert_eq!(h.state().0, camera);
    assert_eq!(h.state().1, 0);

    let mut h = value_harness(Light::default(), light_inspector);
    h.run();
    assert_eq!(h.state().1, 0);

    let cloud = LightCloud {
        spin: 1.234_567,
        ..LightCloud::default()
    };
    let mut h = value_harness(cloud, light_cloud_inspector);
    h.run();
    assert_eq!(h.state().0, cloud);
    assert_eq!(h.state().1, 0);
}

#[test]
fn inspector_light_edits() {
    let mut h = value_harness(Light::default(), light_inspector);
    h.set_slider("intensity", 12.5);
    assert_eq!(h.state().0.intensity, 12.5);
    h.set_labelled_value("position y", -2.0);
    assert_eq!(h.state().0.position, Vec3::new(3.0, -2.0, 4.0));
    assert_eq!(h.state().1, 2);
}

#[test]
fn inspector_light_cloud_edits() {
    let mut h = value_harness(LightCloud::default(), light_cloud_inspector);
    h.set_slider("count", 1000.0);
    assert_eq!(h.state().0.count, 1000);
    h.set_labelled_value("spin", 90.0);
    assert!((h.state().0.spin - std::f32::consts::FRAC_PI_2).abs() < 1e-6);
    assert_eq!(h.state().1, 2);
}

#[test]
fn inspector_camera_edits() {
    let mut h = value_harness(OrbitCamera::default(), camera_inspector);
    h.set_labelled_value("pitch", 90.0);
    let pitch = h.state().0.pitch.to_degrees();
    assert!(
        (pitch - 89.0).abs() < 1e-3,
        "clamped by the camera: {pitch}"
    );
    // near ≥ far is refused.
    h.set_labelled_value("near", 500.0);
    assert_eq!(h.state().0.near, OrbitCamera::default().near);
    h.set_slider("fov y", 60.0);
    assert_eq!(h.state().0.fov_y_degrees, 60.0);
    assert!(h.state().0.validate().is_ok());
    assert_eq!(h.state().1, 2);
}
