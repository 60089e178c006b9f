//! What the renderer shows and how it stores the g-buffer: the view mode
//! (keys 0–9), wireframe, and the encoding / precision / culling seams.

use crate::tonemap::ToneMap;
use serde::{Deserialize, Serialize};

/// What the view pass writes to the output texture (DESIGN.md §3.6).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ViewMode {
    /// Key 0: the lit image.
    #[default]
    Final,
    /// Key 1: g-buffer texture 1.
    Diffuse,
    /// Key 2: g-buffer texture 2.
    Position,
    /// Key 3: g-buffer texture 3.
    Material1,
    /// Key 4: g-buffer texture 4.
    Material2,
    /// Key 5: g-buffer texture 5 (black in the classic layout).
    Silhouette,
    /// Key 6: g-buffer texture 6, the ubershader's raw linear output.
    FinalBuffer,
    /// Key 7.
    Normals,
    /// Key 8.
    Tangents,
    /// Key 9.
    Bitangents,
    /// Numerical stability view: where the shading's guards engage
    /// (shaders/view.wgsl `VIEW_STABILITY`), with a legend.
    Stability,
    /// Per-pixel angular error of the decoded g-buffer normal against the
    /// forward pass's f32 normal of the same frame (no key).
    QuantizationError,
    /// Where the prefiltered path departs from the reference path: the
    /// luminance of their difference over the reference's, as a heat map
    /// (scenes with an environment; meaningful once the reference has
    /// converged; no key).
    IblError,
}

impl ViewMode {
    pub const ALL: [ViewMode; 13] = [
        ViewMode::Final,
        ViewMode::Diffuse,
        ViewMode::Position,
        ViewMode::Material1,
        ViewMode::Material2,
        ViewMode::Silhouette,
        ViewMode::FinalBuffer,
        ViewMode::Normals,
        ViewMode::Tangents,
        ViewMode::Bitangents,
        ViewMode::Stability,
        ViewMode::QuantizationError,
        ViewMode::IblError,
    ];

    /// Command-line name (`--view`).
    pub const fn cli_name(self) -> &'static str {
        match self {
            ViewMode::Final => "final",
            ViewMode::Diffuse => "diffuse",
            ViewMode::Position => "position",
            ViewMode::Material1 => "material1",
            ViewMode::Material2 => "material2",
            ViewMode::Silhouette => "silhouette",
            ViewMode::FinalBuffer => "final-buffer",
            ViewMode::Normals => "normals",
            ViewMode::Tangents => "tangents",
            ViewMode::Bitangents => "bitangents",
            ViewMode::Stability => "stability",
            ViewMode::QuantizationError => "quantization-error",
            ViewMode::IblError => "ibl-error",
        }
    }

    /// Parses a command-line view name.
    pub fn from_cli_name(name: &str) -> Option<ViewMode> {
        ViewMode::ALL.into_iter().find(|m| m.cli_name() == name)
    }

    /// The seed's key for this mode (`'0'..='9'`), if it has one.
    pub const fn key(self) -> Option<char> {
        match self {
            ViewMode::Final => Some('0'),
            ViewMode::Diffuse => Some('1'),
            ViewMode::Position => Some('2'),
            ViewMode::Material1 => Some('3'),
            ViewMode::Material2 => Some('4'),
            ViewMode::Silhouette => Some('5'),
            ViewMode::FinalBuffer => Some('6'),
            ViewMode::Normals => Some('7'),
            ViewMode::Tangents => Some('8'),
            ViewMode::Bitangents => Some('9'),
            ViewMode::Stability | ViewMode::QuantizationError | ViewMode::IblError => None,
        }
    }

    /// The mode a key selects.
    pub fn from_key(key: char) -> Option<ViewMode> {
        ViewMode::ALL.into_iter().find(|m| m.key() == Some(key))
    }

    /// Name for UI display.
    pub const fn display_name(self) -> &'static str {
        match self {
            ViewMode::Final => "Final image",
            ViewMode::Diffuse => "1 Diffuse",
            ViewMode::Position => "2 Position",
            ViewMode::Material1 => "3 Material 1",
            ViewMode::Material2 => "4 Material 2",
            ViewMode::Silhouette => "5 Silhouette",
            ViewMode::FinalBuffer => "6 Final buffer",
            ViewMode::Normals => "7 Normals",
            ViewMode::Tangents => "8 Tangents",
            ViewMode::Bitangents => "9 Bitangents",
            ViewMode::Stability => "Stability",
            ViewMode::QuantizationError => "Quantization error",
            ViewMode::IblError => "IBL error (prefiltered vs reference)",
        }
    }
}

/// How unit vectors are stored in two g-buffer channels (DESIGN.md §3.2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum NormalEncoding {
    /// Cigolle et al., JCGT 2014.
    #[default]
    Octahedral,
    /// Lambert azimuthal equal-area.
    Spheremap,
    /// Store x, y; rebuild z ≥ 0 (fails for back-facing eye-space normals).
    ReconstructZ,
}

impl NormalEncoding {
    pub const ALL: [NormalEncoding; 3] = [
        NormalEncoding::Octahedral,
        NormalEncoding::Spheremap,
        NormalEncoding::ReconstructZ,
    ];

    pub const fn cli_name(self) -> &'static str {
        match self {
            NormalEncoding::Octahedral => "octahedral",
            NormalEncoding::Spheremap => "spheremap",
            NormalEncoding::ReconstructZ => "reconstruct-z",
        }
    }
}

/// Storage precision of the g-buffer (DESIGN.md §3.2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Precision {
    /// 32-bit floats, stored as bits in `Rgba32Uint`.
    #[default]
    F32,
    /// `Rgba16Float`.
    F16,
    /// No position texture (rebuilt from reversed-Z depth), 16-bit normals.
    Compact,
}

impl Precision {
    pub const ALL: [Precision; 3] = [Precision::F32, Precision::F16, Precision::Compact];

    pub const fn cli_name(self) -> &'static str {
        match self {
            Precision::F32 => "f32",
            Precision::F16 => "f16",
            Precision::Compact => "compact",
        }
    }
}

/// Light loop strategy.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Culling {
    /// Every pixel loops over every light.
    Naive,
    /// 16×16 tiles with per-tile light lists (each tile's depth bounds).
    Tiled,
    /// Tiled, and each tile's depth range split into cells (2.5D culling,
    /// Harada 2012): a light must reach a cell the tile's pixels occupy.
    #[serde(rename = "Tiled25D")]
    Tiled25D,
    /// Picks one by light count (measured crossovers): the default, in
    /// the editor, `render`, scene files without a culling field and the
    /// library previews.
    #[default]
    Auto,
}

impl Culling {
    pub const ALL: [Culling; 4] = [
        Culling::Naive,
        Culling::Tiled,
        Culling::Tiled25D,
        Culling::Auto,
    ];

    pub const fn cli_name(self) -> &'static str {
        match self {
            Culling::Naive => "naive",
            Culling::Tiled => "tiled",
            Culling::Tiled25D => "tiled-2.5d",
            Culling::Auto => "auto",
        }
    }
}

/// Samples per pixel the reference path accumulates to by default.
pub const DEFAULT_SPP: u32 = 1024;

/// Everything about *how* a frame is shown, separate from the scene content.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ViewSettings {
    pub mode: ViewMode,
    pub wireframe: bool,
    pub encoding: NormalEncoding,
    pub precision: Precision,
    pub culling: Culling,
    /// Linear multiplier applied to radiance before tone mapping and sRGB
    /// output: 2^EV (`--exposure EV`, the editor's EV slider).
    pub exposure: f32,
    /// The final view's tone-mapping operator (after exposure).
    pub tonemap: ToneMap,
    /// Samples per pixel the environment's reference path accumulates to
    /// (`--spp`); it stops adding samples there.
    pub spp: u32,
    /// Shade with the environment alone: no point light and no ambient in
    /// the frame (the document keeps them). With a uniform radiance-1
    /// environment this is the white furnace.
    pub environment_only: bool,
}

impl Default for ViewSettings {
    fn default() -> Self {
        ViewSettings {
            mode: ViewMode::Final,
            wireframe: false,
            encoding: NormalEncoding::Octahedral,
            precision: Precision::F32,
            culling: Culling::default(),
            exposure: 1.0,
            tonemap: ToneMap::Clamp,
            spp: DEFAULT_SPP,
            environment_only: false,
        }
    }
}
