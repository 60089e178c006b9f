//! Environment light (DESIGN.md §3.8): where an environment's radiance
//! comes from ([`EnvironmentSource`]: uniform, the procedural sky, an
//! `.hdr` / `.exr` file), how a scene uses it ([`Environment`]: intensity,
//! rotation, background), the equirectangular radiance map every source
//! becomes ([`EnvironmentMap`], `map.rs`), the procedural sky (`sky.rs`) and
//! the importance-sampling distribution over the map's texels
//! ([`EnvironmentDistribution`], `sampling.rs`) that the reference path
//! samples and the CPU estimator (`reference/environment.rs`) mirrors.
//!
//! World directions have +y up. The mapping of DESIGN.md §3.8:
//! u = 0.5 + atan2(ω.x, −ω.z) / 2π, v = acos(ω.y) / π; row 0 is the zenith.

pub mod albedo_table;
mod map;
pub mod prefilter;
mod sampling;
mod sky;
#[cfg(test)]
mod tests;

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::error::{RendererError, Result};

pub use map::{
    EnvironmentMap, MAX_ENVIRONMENT_HEIGHT, MAX_ENVIRONMENT_WIDTH, direction_to_uv, uv_to_direction,
};
pub use sampling::{ENVIRONMENT_PDF_FLOOR, EnvironmentDistribution, EnvironmentSample, luminance};
pub use sky::{SKY_HEIGHT, SKY_SUN_DIRECTION, SKY_WIDTH, sky_radiance};

/// Where the environment's radiance comes from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum EnvironmentSource {
    /// The same radiance from every direction (1, 1, 1: the white furnace).
    Uniform([f32; 3]),
    /// The built-in procedural HDR sky with a sun (`sky.rs`).
    Sky,
    /// An equirectangular `.hdr` (Radiance RGBE) or `.exr` file.
    File(PathBuf),
}

impl EnvironmentSource {
    /// Parses the command line's `--environment` value:
    /// `uniform[:R,G,B]`, `sky`, or a path ending in `.hdr` / `.exr`.
    pub fn parse(text: &str) -> Result<Self> {
        let invalid =
            |why: String| RendererError::InvalidParameter(format!("--environment {text:?}: {why}"));
        if text == "uniform" {
            return Ok(EnvironmentSource::Uniform([1.0; 3]));
        }
        if let Some(rgb) = text.strip_prefix("uniform:") {
            let values: Vec<&str> = rgb.split(',').collect();
            let parsed: Vec<f32> = values
                .iter()
                .filter_map(|v| v.trim().parse::<f32>().ok())
                .filter(|v| v.is_finite() && *v >= 0.0)
                .collect();
            let [r, g, b] = parsed[..] else {
                return Err(invalid(
                    "uniform:R,G,B takes three finite radiances ≥ 0".into(),
                ));
            };
            if values.len() != 3 {
                return Err(invalid(
                    "uniform:R,G,B takes three finite radiances ≥ 0".into(),
                ));
            }
            return Ok(EnvironmentSource::Uniform([r, g, b]));
        }
        if text == "sky" {
            return Ok(EnvironmentSource::Sky);
        }
        let path = PathBuf::from(text);
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match extension.as_deref() {
            Some("hdr" | "exr") => Ok(EnvironmentSource::File(path)),
            _ => Err(invalid(
                "expected uniform[:R,G,B], sky, or an equirectangular .hdr or .exr file".into(),
            )),
        }
    }

    /// A short name for the UI and messages.
    pub fn describe(&self) -> String {
        match self {
            EnvironmentSource::Uniform([r, g, b]) => format!("uniform {r}, {g}, {b}"),
            EnvironmentSource::Sky => "sky".into(),
            EnvironmentSource::File(path) => path.display().to_string(),
        }
    }
}

/// How environment light is computed (DESIGN.md §3.8, `--ibl`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum IblPath {
    /// Progressive Monte Carlo with MIS (`passes/ibl_reference.rs`).
    #[default]
    Reference,
    /// Irradiance map + prefiltered radiance × directional-albedo tables
    /// (`passes/ibl_prefilter.rs`).
    Prefiltered,
}

impl IblPath {
    pub const ALL: [IblPath; 2] = [IblPath::Reference, IblPath::Prefiltered];

    pub const fn cli_name(self) -> &'static str {
        match self {
            IblPath::Reference => "reference",
            IblPath::Prefiltered => "prefiltered",
        }
    }

    pub fn from_cli_name(name: &str) -> Option<Self> {
        IblPath::ALL.into_iter().find(|p| p.cli_name() == name)
    }
}

/// Largest intensity scale accepted (`--env-intensity`, the editor).
pub const MAX_ENVIRONMENT_INTENSITY: f32 = 1.0e4;

/// A scene's environment light: its source and how it is applied.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Environment {
    pub source: EnvironmentSource,
    /// Scale on the source's radiance, in [0, MAX_ENVIRONMENT_INTENSITY].
    pub intensity: f32,
    /// Yaw of the environment about +y, in degrees: a direction ω sees
    /// the source's radiance in direction R_y(−rotation) ω.
    pub rotation_deg: f32,
    /// Whether background pixels show the environment (else the scene's
    /// background colour).
    pub background: bool,
    /// Reference (Monte Carlo) or prefiltered (split sum).
    pub path: IblPath,
}

impl Default for Environment {
    fn default() -> Self {
        Environment {
            source: EnvironmentSource::Sky,
            intensity: 1.0,
            rotation_deg: 0.0,
            background: true,
            path: IblPath::Reference,
        }
    }
}

impl Environment {
    /// The white furnace: uniform radiance 1, no background.
    pub fn white_furnace() -> Self {
        Environment {
            source: EnvironmentSource::Uniform([1.0; 3]),
            background: false,
            ..Environment::default()
        }
    }

    /// Checks the settings' ranges, naming the one at fault.
    pub fn validate(&self) -> Result<()> {
        if !(0.0..=MAX_ENVIRONMENT_INTENSITY).contains(&self.intensity) {
            return Err(RendererError::InvalidParameter(format!(
                "environment intensity {}: expected 0 to {MAX_ENVIRONMENT_INTENSITY}",
                self.intensity
            )));
        }
        if !self.rotation_deg.is_finite() {
            return Err(RendererError::InvalidParameter(format!(
                "environment rotation {}: expected a finite angle in degrees",
                self.rotation_deg
            )));
        }
        Ok(())
    }

    /// The world direction whose source radiance a direction `w` sees.
    pub fn source_direction(&self, w: [f64; 3]) -> [f64; 3] {
        let (s, c) = (-f64::from(self.rotation_deg).to_radians()).sin_cos();
        [c * w[0] + s * w[2], w[1], -s * w[0] + c * w[2]]
    }
}
