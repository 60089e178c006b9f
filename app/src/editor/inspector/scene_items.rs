//! Inspectors of the non-material selections: a point light, the light
//! cloud and the orbit camera. Each edits its value in place and returns
//! whether it differs from its value at the start of the call.
//!
//! Angles are stored in radians and shown in degrees; a converted value is
//! written back only when its widget changed it, so showing a value never
//! perturbs it by a round trip.

use std::ops::RangeInclusive;

use eframe::egui;
use egui::{DragValue, Slider, SliderClamping};
use glam::Vec3;
use ubershade_renderer::scene::{Light, LightCloud, MAX_LIGHTS, OrbitCamera};

use crate::editor::inspector::{differs, labelled, linear_colour};

/// Intensity range of the light sliders (logarithmic; 0 is allowed).
const INTENSITY_RANGE: RangeInclusive<f32> = 0.0..=1e4;
/// Smallest positive intensity the logarithmic slider lands on.
const INTENSITY_SMALLEST_POSITIVE: f64 = 1e-2;
/// Range of a light's range r (r > 0: the falloff divides by it).
const LIGHT_RANGE_RANGE: RangeInclusive<f32> = 1e-2..=1e4;
/// `OrbitCamera::validate` accepts a vertical field of view in [1°, 179°].
const FOV_RANGE_DEGREES: RangeInclusive<f32> = 1.0..=179.0;
/// Smallest near plane and camera distance the UI accepts.
const MIN_POSITIVE_LENGTH: f32 = 1e-4;
/// Drag speed of positions and lengths, world units per point.
const LENGTH_SPEED: f64 = 0.02;

/// A length ≥ 0 (a value read from a file is shown as it is).
fn non_negative(value: &mut f32) -> DragValue<'_> {
    DragValue::new(value)
        .speed(LENGTH_SPEED)
        .range(0.0..=f32::MAX)
        .clamp_existing_to_range(false)
}

/// A length > 0 (at least [`MIN_POSITIVE_LENGTH`]).
fn positive(value: &mut f32) -> DragValue<'_> {
    DragValue::new(value)
        .speed(LENGTH_SPEED)
        .range(MIN_POSITIVE_LENGTH..=f32::MAX)
        .clamp_existing_to_range(false)
}

/// Three drag values (x, y, z) in one row.
fn vec3_row(ui: &mut egui::Ui, label: &str, v: &mut Vec3) {
    ui.horizontal(|ui| {
        ui.label(label);
        for (axis, value) in [("x", &mut v.x), ("y", &mut v.y), ("z", &mut v.z)] {
            ui.add(
                DragValue::new(value)
                    .speed(LENGTH_SPEED)
                    .prefix(format!("{axis} ")),
            )
            .accessible_name(format!("{label} {axis}"));
        }
    });
}

fn intensity_slider(value: &mut f32) -> Slider<'_> {
    Slider::new(value, INTENSITY_RANGE)
        .text("intensity")
        .logarithmic(true)
        .smallest_positive(INTENSITY_SMALLEST_POSITIVE)
        .clamping(SliderClamping::Edits)
}

fn range_slider<'a>(value: &'a mut f32, label: &str) -> Slider<'a> {
    Slider::new(value, LIGHT_RANGE_RANGE)
        .text(label)
        .logarithmic(true)
        .clamping(SliderClamping::Edits)
}

/// A drag value in degrees over an angle stored in radians.
fn degrees_row(
    ui: &mut egui::Ui,
    label: &str,
    radians: &mut f32,
    range: Option<RangeInclusive<f32>>,
) -> bool {
    let mut degrees = radians.to_degrees();
    let mut drag = DragValue::new(&mut degrees).speed(0.5).suffix("°");
    if let Some(range) = range {
        drag = drag.range(range).clamp_existing_to_range(false);
    }
    let changed = labelled(ui, label, drag).changed();
    if changed {
        *radians = degrees.to_radians();
    }
    changed
}

/// Position, colour (linear), intensity (logarithmic) and range of a light.
pub fn light_inspector(ui: &mut egui::Ui, light: &mut Light) -> bool {
    let before = *light;
    vec3_row(ui, "position", &mut light.position);
    linear_colour(ui, "color", &mut light.color);
    ui.add(intensity_slider(&mut light.intensity));
    ui.add(range_slider(&mut light.range, "range"))
        .on_hover_text("the light contributes nothing at this distance and beyond");
    differs(light, &before)
}

/// Count, seed, centre, radius, height, spin, and the lights' range and
/// intensity of the many-lights cloud.
pub fn light_cloud_inspector(ui: &mut egui::Ui, cloud: &mut LightCloud) -> bool {
    let before = *cloud;
    ui.add(
        Slider::new(&mut cloud.count, 0..=MAX_LIGHTS)
            .text("count")
            .logarithmic(true)
            .clamping(SliderClamping::Edits),
    );
    labelled(ui, "seed", DragValue::new(&mut cloud.seed).speed(1.0));
    vec3_row(ui, "center", &mut cloud.center);
    labelled(ui, "radius", non_negative(&mut cloud.radius));
    labelled(ui, "height", non_negative(&mut cloud.height));
    degrees_row(ui, "spin", &mut cloud.spin, None);
    ui.add(range_slider(&mut cloud.light_range, "light range"));
    ui.add(intensity_slider(&mut cloud.light_intensity).text("light intensity"));
    differs(cloud, &before)
}

/// Target, distance, yaw and pitch (in degrees), field of view and the
/// near/far planes of the orbit camera. Edits that would break
/// `0 < near < far` are refused.
pub fn camera_inspector(ui: &mut egui::Ui, camera: &mut OrbitCamera) -> bool {
    let before = *camera;
    vec3_row(ui, "target", &mut camera.target);
    labelled(ui, "distance", positive(&mut camera.distance));
    degrees_row(ui, "yaw", &mut camera.yaw, None);
    if degrees_row(ui, "pitch", &mut camera.pitch, Some(-90.0..=90.0)) {
        // The camera's own limit (±89°) applies.
        camera.orbit(0.0, 0.0);
    }
    ui.add(
        Slider::new(&mut camera.fov_y_degrees, FOV_RANGE_DEGREES)
            .text("fov y")
            .suffix("°")
            .clamping(SliderClamping::Edits),
    );
    let (mut near, mut far) = (camera.near, camera.far);
    // Drag speed proportional to the value: near spans 1e-4..1, far 1..1e4.
    let near_speed = f64::from(near.abs().max(MIN_POSITIVE_LENGTH)) * 0.05;
    labelled(ui, "near", positive(&mut near).speed(near_speed));
    let far_speed = f64::from(far.abs().max(MIN_POSITIVE_LENGTH)) * 0.01;
    labelled(ui, "far", positive(&mut far).speed(far_speed));
    if near > 0.0 && far > near {
        camera.near = near;
        camera.far = far;
    }
    differs(camera, &before)
}
