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
pub mod cdf_guide;
mod map;
pub mod prefilter;
pub mod reference_constants;
mod sampling;
mod sky;
pub mod sun;
pub mod sun_sampling;
#[cfg(test)]
#[path = "tests/environment.rs"]
mod tests;

use std::path::PathBuf;
use std::sync::Arc;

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
            let values: Vec<Option<f32>> = rgb
                .split(',')
                .map(|v| v.trim().parse::<f32>().ok())
                .collect();
            let [Some(r), Some(g), Some(b)] = values[..] else {
                return Err(invalid(UNIFORM_RADIANCE_EXPECTED.into()));
            };
            check_uniform_radiance([r, g, b]).map_err(invalid)?;
            return Ok(EnvironmentSource::Uniform([r, g, b]));
        }
        if text == "sky" {
            return Ok(EnvironmentSource::Sky);
        }
        let path = PathBuf::from(text);
        if !has_environment_extension(&path) {
            return Err(invalid(
                "expected uniform[:R,G,B], sky, or an equirectangular .hdr or .exr file".into(),
            ));
        }
        Ok(EnvironmentSource::File(path))
    }

    /// Checks a source read from a scene file as [`EnvironmentSource::parse`]
    /// checks the command line's: a uniform radiance of three finite values
    /// ≥ 0, a file ending in `.hdr` or `.exr`. The error names the field.
    pub fn validate(&self) -> std::result::Result<(), String> {
        match self {
            EnvironmentSource::Uniform(rgb) => check_uniform_radiance(*rgb)
                .map_err(|why| format!("environment source Uniform({rgb:?}): {why}")),
            EnvironmentSource::Sky => Ok(()),
            EnvironmentSource::File(path) if has_environment_extension(path) => Ok(()),
            EnvironmentSource::File(path) => Err(format!(
                "environment source File({:?}): expected an equirectangular .hdr or .exr file",
                path.display().to_string()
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

/// What a uniform radiance must be, in every message that refuses one.
const UNIFORM_RADIANCE_EXPECTED: &str = "uniform:R,G,B takes three finite radiances ≥ 0";

/// A uniform radiance is three finite values ≥ 0 (any size up to f32's
/// largest: the passes stay finite, see `EnvironmentMap::radiance_scale`).
fn check_uniform_radiance(rgb: [f32; 3]) -> std::result::Result<(), String> {
    if rgb.iter().all(|c| c.is_finite() && *c >= 0.0) {
        Ok(())
    } else {
        Err(UNIFORM_RADIANCE_EXPECTED.into())
    }
}

/// Whether `path` ends in `.hdr` or `.exr` (any case).
pub fn has_environment_extension(path: &std::path::Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("hdr") || e.eq_ignore_ascii_case("exr"))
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
    /// Irradiance map + filtered importance sampling of each model's
    /// specular lobe over the radiance pyramid, with the sun separated
    /// (`shaders/ibl_filtered.wgsl`, issue 26).
    Filtered,
}

impl IblPath {
    pub const ALL: [IblPath; 3] = [IblPath::Reference, IblPath::Prefiltered, IblPath::Filtered];

    pub const fn cli_name(self) -> &'static str {
        match self {
            IblPath::Reference => "reference",
            IblPath::Prefiltered => "prefiltered",
            IblPath::Filtered => "filtered",
        }
    }

    pub fn from_cli_name(name: &str) -> Option<Self> {
        IblPath::ALL.into_iter().find(|p| p.cli_name() == name)
    }
}

/// Specular samples per pixel of the filtered path by default (`--ibl-samples`).
pub const DEFAULT_FILTERED_SAMPLES: u32 = 32;
/// Most specular samples per pixel the filtered path takes.
pub const MAX_FILTERED_SAMPLES: u32 = 1024;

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
    /// Reference (Monte Carlo), prefiltered (split sum) or filtered.
    pub path: IblPath,
    /// Specular samples per pixel of the filtered path (1 to
    /// [`MAX_FILTERED_SAMPLES`]; a lobe narrow both ways takes half,
    /// `shaders/ibl_filtered.wgsl`).
    pub filtered_samples: u32,
    /// A file source's map as the scene's load decoded it (not saved).
    #[serde(skip)]
    pub decoded: DecodedMap,
}

/// A file source's radiance map, decoded once when the scene loaded, so the
/// renderer's upload reuses it instead of decoding the file again and
/// reporting its warnings a second time. It holds the path it was decoded
/// from: [`DecodedMap::map_for`] gives it only for that same source, so an
/// environment whose source changed never shows a stale map. It is not part
/// of an environment's value: two environments equal in source and
/// settings are equal whatever their `decoded` holds.
#[derive(Clone, Default)]
pub struct DecodedMap(Option<(PathBuf, Arc<EnvironmentMap>)>);

impl DecodedMap {
    pub fn new(path: PathBuf, map: EnvironmentMap) -> Self {
        DecodedMap(Some((path, Arc::new(map))))
    }

    /// The map, if it was decoded from `source`'s file.
    pub fn map_for(&self, source: &EnvironmentSource) -> Option<&EnvironmentMap> {
        match (&self.0, source) {
            (Some((decoded, map)), EnvironmentSource::File(path)) if decoded == path => Some(map),
            _ => None,
        }
    }
}

impl PartialEq for DecodedMap {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl std::fmt::Debug for DecodedMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.0 {
            Some((path, map)) => write!(
                f,
                "DecodedMap({}: {}×{})",
                path.display(),
                map.width,
                map.height
            ),
            None => f.write_str("DecodedMap(None)"),
        }
    }
}

impl Default for Environment {
    fn default() -> Self {
        Environment {
            source: EnvironmentSource::Sky,
            intensity: 1.0,
            rotation_deg: 0.0,
            background: true,
            path: IblPath::Reference,
            filtered_samples: DEFAULT_FILTERED_SAMPLES,
            decoded: DecodedMap::default(),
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

    /// Checks the source and the settings' ranges, naming the one at fault.
    pub fn validate(&self) -> Result<()> {
        self.source
            .validate()
            .map_err(RendererError::InvalidParameter)?;
        if !(0.0..=MAX_ENVIRONMENT_INTENSITY).contains(&self.intensity) {
            return Err(RendererError::InvalidParameter(format!(
                "environment intensity {}: expected 0 to {MAX_ENVIRONMENT_INTENSITY}",
                self.intensity
            )));
        }
        if !(1..=MAX_FILTERED_SAMPLES).contains(&self.filtered_samples) {
            return Err(RendererError::InvalidParameter(format!(
                "environment filtered_samples {}: expected 1 to {MAX_FILTERED_SAMPLES}",
                self.filtered_samples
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
