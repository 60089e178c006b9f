//! The g-buffer layout (DESIGN.md §3.2): which textures exist, their formats,
//! their binding and attachment slots, and the bytes they cost per pixel.
//!
//! This is the one place the slot layout is written. [`crate::shaders`]
//! injects [`GbufferLayout::wgsl_constants`] into every WGSL program, so a
//! shader never repeats a slot number or a format choice.

use crate::scene::{NormalEncoding, Precision};

/// The six g-buffer textures of the seed, in key order (key k shows slot k).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GbufferSlot {
    /// rgb = diffuse colour after textures; a = encoded normal, component 1.
    Diffuse,
    /// rgb = eye-space position; a = encoded normal, component 2.
    Position,
    /// r = signed material id; gba = specular colour.
    Material1,
    /// rgba = model-specific material data (see `shaders/gbuffer.wgsl`).
    Material2,
    /// Unused in the classic layout: cleared to black.
    Silhouette,
    /// The ubershader's output: linear radiance.
    Final,
}

impl GbufferSlot {
    /// All slots, in key order.
    pub const ALL: [GbufferSlot; 6] = [
        GbufferSlot::Diffuse,
        GbufferSlot::Position,
        GbufferSlot::Material1,
        GbufferSlot::Material2,
        GbufferSlot::Silhouette,
        GbufferSlot::Final,
    ];

    /// Zero-based index; also the texture's binding in the view pass.
    pub const fn index(self) -> u32 {
        self as u32
    }

    /// The seed's key (1–6).
    pub const fn key(self) -> u32 {
        self as u32 + 1
    }

    /// Name for labels and UI.
    pub const fn name(self) -> &'static str {
        match self {
            GbufferSlot::Diffuse => "diffuse",
            GbufferSlot::Position => "position",
            GbufferSlot::Material1 => "material1",
            GbufferSlot::Material2 => "material2",
            GbufferSlot::Silhouette => "silhouette",
            GbufferSlot::Final => "final",
        }
    }

    /// The geometry pass's colour attachment location, for the slots it writes.
    pub const fn geometry_location(self) -> Option<u32> {
        match self {
            GbufferSlot::Diffuse => Some(0),
            GbufferSlot::Position => Some(1),
            GbufferSlot::Material1 => Some(2),
            GbufferSlot::Material2 => Some(3),
            GbufferSlot::Silhouette | GbufferSlot::Final => None,
        }
    }

    /// WGSL-friendly upper-case name.
    fn wgsl_name(self) -> &'static str {
        match self {
            GbufferSlot::Diffuse => "DIFFUSE",
            GbufferSlot::Position => "POSITION",
            GbufferSlot::Material1 => "MATERIAL1",
            GbufferSlot::Material2 => "MATERIAL2",
            GbufferSlot::Silhouette => "SILHOUETTE",
            GbufferSlot::Final => "FINAL",
        }
    }
}

/// Floor of |x| + |y| + |z| in the octahedral encode (a zero vector).
pub const OCTAHEDRAL_MIN_L1_NORM: f64 = 1e-30;

/// Depth format of the geometry pass.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Format of the view pass's output (what egui shows and PNGs hold). It
/// holds sRGB-encoded values, encoded by `shaders/color.wgsl`: an *Srgb
/// format would need a Unorm view for egui, which GL cannot create.
pub const OUTPUT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Format of the silhouette texture (unused in the classic layout).
pub const SILHOUETTE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Full-precision storage: f32 bits in an integer texture. wgpu 30's GL
/// backend cannot render to Rgba32Float, but renders to Rgba32Uint on every
/// backend (the same trick as Bevy's deferred g-buffer).
pub const F32_STORAGE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;
/// Half-precision storage.
pub const F16_STORAGE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// Which textures exist and in which format, for one precision and encoding.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GbufferLayout {
    pub precision: Precision,
    pub encoding: NormalEncoding,
}

impl GbufferLayout {
    /// The seed's six-texture layout with octahedral normals.
    pub const fn classic(precision: Precision) -> Self {
        GbufferLayout {
            precision,
            encoding: NormalEncoding::Octahedral,
        }
    }

    /// Storage format of the float data slots (1–4 and final).
    pub const fn data_format(&self) -> wgpu::TextureFormat {
        match self.precision {
            Precision::F32 => F32_STORAGE_FORMAT,
            Precision::F16 | Precision::Compact => F16_STORAGE_FORMAT,
        }
    }

    /// Whether data slots hold f32 bits in an unsigned-integer texture.
    pub const fn stores_bits(&self) -> bool {
        matches!(self.precision, Precision::F32)
    }

    /// Format of a slot's texture.
    pub const fn format(&self, slot: GbufferSlot) -> wgpu::TextureFormat {
        match slot {
            GbufferSlot::Silhouette => SILHOUETTE_FORMAT,
            _ => self.data_format(),
        }
    }

    /// Colour-attachment bytes per sample of the geometry pass (4 MRT).
    pub fn geometry_attachment_bytes_per_sample(&self) -> u32 {
        GbufferSlot::ALL
            .into_iter()
            .filter(|s| s.geometry_location().is_some())
            .map(|s| texel_bytes(self.format(s)))
            .sum()
    }

    /// Bytes per pixel of every texture the layout allocates, depth included.
    pub fn bytes_per_pixel(&self) -> u32 {
        GbufferSlot::ALL
            .into_iter()
            .map(|s| texel_bytes(self.format(s)))
            .sum::<u32>()
            + texel_bytes(DEPTH_FORMAT)
    }

    /// One line for `ubershade info` and the status bar.
    pub fn describe(&self) -> String {
        let slots: Vec<String> = GbufferSlot::ALL
            .into_iter()
            .map(|s| format!("{} {:?}", s.name(), self.format(s)))
            .chain(std::iter::once(format!("depth {DEPTH_FORMAT:?}")))
            .collect();
        format!(
            "classic, {} encoding, {} precision: {} B/pixel [{}]",
            self.encoding.cli_name(),
            self.precision.cli_name(),
            self.bytes_per_pixel(),
            slots.join(", ")
        )
    }

    /// WGSL declarations for this layout: slot locations and bindings,
    /// and the storage type with its pack/unpack functions.
    pub fn wgsl_constants(&self) -> String {
        let mut out = String::new();
        for slot in GbufferSlot::ALL {
            out += &format!(
                "const GBUFFER_BINDING_{}: u32 = {}u;\n",
                slot.wgsl_name(),
                slot.index()
            );
            if let Some(location) = slot.geometry_location() {
                out += &format!(
                    "const GBUFFER_LOCATION_{}: u32 = {location}u;\n",
                    slot.wgsl_name()
                );
            }
        }
        for encoding in NormalEncoding::ALL {
            let name = encoding.cli_name().to_uppercase().replace('-', "_");
            out += &format!(
                "const NORMAL_ENCODING_{name}: u32 = {}u;\n",
                encoding as u32
            );
        }
        out += &format!("const NORMAL_ENCODING: u32 = {}u;\n", self.encoding as u32);
        if self.stores_bits() {
            out += "alias GbufferTexel = vec4<u32>;\n\
                    alias GbufferScalar = u32;\n\
                    fn gbuffer_store(v: vec4<f32>) -> GbufferTexel { return bitcast<vec4<u32>>(v); }\n\
                    fn gbuffer_fetch(v: GbufferTexel) -> vec4<f32> { return bitcast<vec4<f32>>(v); }\n";
        } else {
            out += "alias GbufferTexel = vec4<f32>;\n\
                    alias GbufferScalar = f32;\n\
                    fn gbuffer_store(v: vec4<f32>) -> GbufferTexel { return v; }\n\
                    fn gbuffer_fetch(v: GbufferTexel) -> vec4<f32> { return v; }\n";
        }
        out
    }
}

/// Bytes of one texel of the formats the g-buffer uses.
pub fn texel_bytes(format: wgpu::TextureFormat) -> u32 {
    format.block_copy_size(None).unwrap_or(4)
}

/// Decodes one texel of a read-back data slot into f32s (bits or halves).
pub fn decode_texel(layout: &GbufferLayout, bytes: &[u8]) -> [f32; 4] {
    let mut out = [0.0f32; 4];
    if layout.stores_bits() {
        for (i, chunk) in bytes.chunks_exact(4).take(4).enumerate() {
            out[i] = f32::from_le_bytes([chunk[0], chunk[1], chunk[2], chunk[3]]);
        }
    } else {
        for (i, chunk) in bytes.chunks_exact(2).take(4).enumerate() {
            out[i] = half_to_f32(u16::from_le_bytes([chunk[0], chunk[1]]));
        }
    }
    out
}

/// IEEE 754 binary16 → f32.
fn half_to_f32(h: u16) -> f32 {
    let sign = if h & 0x8000 != 0 { -1.0 } else { 1.0 };
    let exponent = i32::from((h >> 10) & 0x1f);
    let mantissa = f32::from(h & 0x3ff);
    match exponent {
        0 => sign * mantissa * 2f32.powi(-24),
        31 if mantissa == 0.0 => sign * f32::INFINITY,
        31 => f32::NAN,
        e => sign * (1.0 + mantissa / 1024.0) * 2f32.powi(e - 15),
    }
}
