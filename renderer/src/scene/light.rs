//! Point lights with finite range (DESIGN.md §3.4), and the seeded random
//! light cloud of the `many-lights` scene.

use crate::random::SplitMix64;
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// A point light: `E = I · c · clamp(1 − (d/r)⁴, 0, 1)² / max(d², 1e-4)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Light {
    /// World-space position.
    pub position: Vec3,
    /// Linear RGB colour c.
    pub color: [f32; 3],
    /// Intensity I.
    pub intensity: f32,
    /// Range r: the light contributes nothing at distance ≥ r.
    pub range: f32,
}

impl Default for Light {
    fn default() -> Self {
        Light {
            position: Vec3::new(3.0, 5.0, 4.0),
            color: [1.0, 1.0, 1.0],
            intensity: 40.0,
            range: 30.0,
        }
    }
}

/// Most lights a scene may hold (explicit plus cloud): 64 Ki lights are 2 MiB
/// of light buffer, far past what the naive loop can shade interactively.
pub const MAX_LIGHTS: u32 = 65_536;

/// Settings of a random light cloud (the `many-lights` scene).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct LightCloud {
    pub count: u32,
    pub seed: u64,
    /// Centre of the cloud, world space.
    pub center: Vec3,
    /// Horizontal radius of the cloud.
    pub radius: f32,
    /// Height span above the centre.
    pub height: f32,
    /// Rotation of the cloud about world +y, radians (right drag spins it).
    pub spin: f32,
    /// Range of each light.
    pub light_range: f32,
    /// Intensity of each light.
    pub light_intensity: f32,
}

impl Default for LightCloud {
    fn default() -> Self {
        LightCloud {
            count: 64,
            seed: 1,
            center: Vec3::new(0.0, 0.2, 0.0),
            radius: 5.0,
            height: 1.5,
            spin: 0.0,
            light_range: 2.5,
            light_intensity: 2.0,
        }
    }
}

impl LightCloud {
    /// Generates the cloud's lights, deterministic in `seed`.
    pub fn lights(&self) -> Vec<Light> {
        let mut rng = SplitMix64(self.seed);
        let (sin_spin, cos_spin) = self.spin.sin_cos();
        (0..self.count)
            .map(|_| {
                // Uniform over the disc, so density does not pile up at the centre.
                let r = self.radius * rng.next_f32().sqrt();
                let phi = std::f32::consts::TAU * rng.next_f32();
                let (x, z) = (r * phi.cos(), r * phi.sin());
                let y = self.height * rng.next_f32();
                let rotated =
                    Vec3::new(cos_spin * x + sin_spin * z, y, -sin_spin * x + cos_spin * z);
                let hue = rng.next_f32();
                Light {
                    position: self.center + rotated,
                    color: hue_to_rgb(hue),
                    intensity: self.light_intensity,
                    range: self.light_range,
                }
            })
            .collect()
    }
}

/// A saturated colour for hue in [0, 1), with a floor so no light is dark.
fn hue_to_rgb(hue: f32) -> [f32; 3] {
    let channel = |offset: f32| {
        let t = (hue + offset).fract() * 6.0;
        let v = (t - 3.0).abs() - 1.0;
        0.25 + 0.75 * v.clamp(0.0, 1.0)
    };
    [channel(0.0), channel(2.0 / 3.0), channel(1.0 / 3.0)]
}
