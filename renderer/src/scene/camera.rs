//! The orbit camera: what left-drag orbits and the wheel zooms.

use glam::{Mat4, Vec3};
use serde::{Deserialize, Serialize};

/// A camera orbiting `target` at `distance`, looking at it.
///
/// Eye space is right-handed, the camera looks down −z, y is up.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct OrbitCamera {
    pub target: Vec3,
    pub distance: f32,
    /// Rotation about world +y, radians.
    pub yaw: f32,
    /// Elevation above the xz plane, radians, within ±89°.
    pub pitch: f32,
    /// Vertical field of view, degrees.
    pub fov_y_degrees: f32,
    pub near: f32,
    pub far: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        OrbitCamera {
            target: Vec3::ZERO,
            distance: 6.0,
            yaw: 0.0,
            pitch: 0.35,
            fov_y_degrees: 45.0,
            near: 0.05,
            far: 200.0,
        }
    }
}

/// Largest |pitch|: keeps the view matrix away from the pole.
const MAX_PITCH: f32 = 89.0 * std::f32::consts::PI / 180.0;

impl OrbitCamera {
    /// World-space eye position.
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(sy * cp, sp, cy * cp)
    }

    /// World → eye transform.
    pub fn view_matrix(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye(), self.target, Vec3::Y)
    }

    /// Eye → clip transform, reversed-Z: depth 1 at `near`, 0 at `far`
    /// (see [`crate::gbuffer::DEPTH_COMPARE`]). glam's right-handed
    /// perspective with the planes swapped is exactly that mapping.
    pub fn projection_matrix(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_rh(
            self.fov_y_degrees.to_radians(),
            aspect.max(1e-3),
            self.far,
            self.near,
        )
    }

    /// Why the camera cannot be used, if it cannot.
    pub fn validate(&self) -> Result<(), String> {
        let finite = [
            self.distance,
            self.yaw,
            self.pitch,
            self.fov_y_degrees,
            self.near,
            self.far,
        ]
        .iter()
        .all(|v| v.is_finite())
            && self.target.is_finite();
        if !finite {
            return Err("camera values must be finite".into());
        }
        if !(self.near > 0.0 && self.far > self.near) {
            return Err(format!(
                "camera needs 0 < near < far (near {}, far {})",
                self.near, self.far
            ));
        }
        if !(self.distance > 0.0) {
            return Err(format!(
                "camera distance must be > 0 (got {})",
                self.distance
            ));
        }
        if !(1.0..=179.0).contains(&self.fov_y_degrees) {
            return Err(format!(
                "camera fov_y_degrees must be in [1, 179] (got {})",
                self.fov_y_degrees
            ));
        }
        Ok(())
    }

    /// Orbits by the given angles (radians), clamping the pitch.
    pub fn orbit(&mut self, delta_yaw: f32, delta_pitch: f32) {
        self.yaw += delta_yaw;
        self.pitch = (self.pitch + delta_pitch).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Pans the target in the view plane by a fraction of the distance
    /// (`dx` right, `dy` up, in units of the distance).
    pub fn pan(&mut self, dx: f32, dy: f32) {
        let view = self.view_matrix();
        let right = Vec3::new(view.x_axis.x, view.y_axis.x, view.z_axis.x);
        let up = Vec3::new(view.x_axis.y, view.y_axis.y, view.z_axis.y);
        let offset = (right * dx + up * dy) * self.distance;
        if offset.is_finite() {
            self.target += offset;
        }
    }

    /// Zooms by a factor (> 1 moves away), keeping the distance positive.
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            // max/min rather than clamp: a camera from a file may have
            // near * 2 > far / 2, where clamp would panic.
            self.distance = (self.distance * factor)
                .min(self.far * 0.5)
                .max(self.near * 2.0);
        }
    }

    /// Frames axis-aligned bounds: target at the centre, distance to fit.
    pub fn frame_bounds(&mut self, min: Vec3, max: Vec3) {
        let center = (min + max) * 0.5;
        let radius = ((max - min).length() * 0.5).max(1e-3);
        self.target = center;
        let half_fov = (self.fov_y_degrees.to_radians() * 0.5).max(0.05);
        self.distance = radius / half_fov.sin() * 1.1;
        self.near = (self.distance - radius).max(radius * 0.01).max(1e-3) * 0.5;
        self.far = (self.distance + radius) * 4.0;
    }
}
