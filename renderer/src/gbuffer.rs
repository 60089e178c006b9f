//! The g-buffer layout (DESIGN.md §3.2): which textures exist, their formats,
//! their binding and attachment slots, and the bytes they cost per pixel.
//! The layout is scene-adaptive ("model no more than a scene needs"): it
//! carries the set of material models the scene uses ([`ModelSet`]), and
//! drops the material-2 texture when no model stores material data and the
//! tangent vertex stream when no material is anisotropic Ward; the shaders
//! are specialized to the models present (`MODEL_PRESENT_*` constants).
//!
//! This is the one place the slot layout is written. [`crate::shaders`]
//! injects [`GbufferLayout::wgsl_constants`] into every WGSL program, so a
//! shader never repeats a slot number or a format choice.

use crate::scene::{NormalEncoding, Precision};

mod model_set;
pub use model_set::ModelSet;

/// The six g-buffer textures of the seed, in key order (key k shows slot k).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GbufferSlot {
    /// rgb = diffuse colour after textures; a = encoded normal, component 1.
    Diffuse,
    /// rgb = eye-space position; a = encoded normal, component 2. In the
    /// `compact` layout: the encoded normal as two 16-bit unorms packed in
    /// one u32 (position is rebuilt from depth).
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

/// Depth format of the geometry pass.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Depth is reversed-Z (near = 1, far = 0, see
/// [`crate::scene::OrbitCamera::projection_matrix`]): D32F's float spacing
/// then matches perspective's 1/z, so depth alone rebuilds position to
/// about 1e-7 relative (the `compact` layout relies on it).
pub const DEPTH_CLEAR: f32 = 0.0;

/// The layout-independent constants of the g-buffer and its encodings, as
/// injected into WGSL (`const NAME: f32`).
pub fn wgsl_constants() -> [(&'static str, f64); 3] {
    [
        (
            "OCTAHEDRAL_MIN_L1_NORM",
            crate::reference::encoding::OCTAHEDRAL_MIN_L1_NORM,
        ),
        (
            "SPHEREMAP_MIN_DENOMINATOR",
            crate::reference::encoding::SPHEREMAP_MIN_DENOMINATOR,
        ),
        ("DEPTH_CLEAR", f64::from(DEPTH_CLEAR)),
    ]
}
/// The depth test of every pass that rasterizes meshes (reversed-Z).
pub const DEPTH_COMPARE: wgpu::CompareFunction = wgpu::CompareFunction::Greater;
/// The `compact` layout's normal texture: the encoded normal's two
/// components as 16-bit unorms of (e + 1) / 2, packed by `pack2x16unorm`
/// into one u32 (a 32-bit integer format renders on every backend, where
/// the 16-bit unorm formats need an optional feature).
pub const COMPACT_NORMAL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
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

/// Which environment-light passes a layout builds (DESIGN.md §3.8). A
/// scene without an environment gets [`EnvironmentLighting::None`]: no
/// environment pass is compiled and nothing of it is allocated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum EnvironmentLighting {
    #[default]
    None,
    /// The Monte Carlo reference path (`--ibl reference`).
    Reference,
    /// The split-sum fast path (`--ibl prefiltered`).
    Prefiltered,
    /// Filtered importance sampling with the sun separated (`--ibl
    /// filtered`); it reads the prefiltered path's irradiance map and map
    /// buffers, so it builds the same resources.
    Filtered,
    /// Both, for the `ibl-error` view: the reference accumulates and the
    /// ubershader writes the prefiltered path's difference from it.
    Compare,
}

impl EnvironmentLighting {
    /// Whether the reference path runs.
    pub const fn reference(self) -> bool {
        matches!(
            self,
            EnvironmentLighting::Reference | EnvironmentLighting::Compare
        )
    }

    /// Whether the prefiltered path's resources are needed.
    pub const fn prefiltered(self) -> bool {
        matches!(
            self,
            EnvironmentLighting::Prefiltered
                | EnvironmentLighting::Filtered
                | EnvironmentLighting::Compare
        )
    }

    /// Whether the filtered path shades.
    pub const fn filtered(self) -> bool {
        matches!(self, EnvironmentLighting::Filtered)
    }

    /// Whether the scene has an environment at all.
    pub const fn any(self) -> bool {
        !matches!(self, EnvironmentLighting::None)
    }
}

/// Which textures exist and in which format, for one precision, encoding
/// and set of material models.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GbufferLayout {
    pub precision: Precision,
    pub encoding: NormalEncoding,
    /// The material models the layout (and its shaders) serve.
    pub models: ModelSet,
    /// The environment passes the scene needs (none without an environment).
    pub environment: EnvironmentLighting,
}

impl GbufferLayout {
    pub const fn new(precision: Precision, encoding: NormalEncoding, models: ModelSet) -> Self {
        GbufferLayout {
            precision,
            encoding,
            models,
            environment: EnvironmentLighting::None,
        }
    }

    /// The same layout, serving a scene with `environment` lighting.
    pub const fn with_environment(mut self, environment: EnvironmentLighting) -> Self {
        self.environment = environment;
        self
    }

    /// The seed's six-texture layout with octahedral normals, every model.
    pub const fn classic(precision: Precision) -> Self {
        Self::new(precision, NormalEncoding::Octahedral, ModelSet::ALL)
    }

    /// Whether the layout allocates `slot`'s texture (material 2 only when
    /// a model stores data there; absent slots get a 1×1 placeholder).
    pub const fn allocates(&self, slot: GbufferSlot) -> bool {
        match slot {
            GbufferSlot::Material2 => self.models.needs_material2(),
            _ => true,
        }
    }

    /// Whether meshes carry the tangent vertex stream.
    pub const fn has_tangents(&self) -> bool {
        self.models.needs_tangents()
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

    /// Whether position is rebuilt from depth (and the position slot holds
    /// the packed normal instead): the `compact` precision.
    pub const fn position_from_depth(&self) -> bool {
        matches!(self.precision, Precision::Compact)
    }

    /// How the normal's encoded components are stored.
    pub const fn normal_storage(&self) -> NormalStorage {
        match self.precision {
            Precision::F32 => NormalStorage::F32,
            Precision::F16 => NormalStorage::F16,
            Precision::Compact => NormalStorage::Unorm16,
        }
    }

    /// Format of a slot's texture.
    pub const fn format(&self, slot: GbufferSlot) -> wgpu::TextureFormat {
        match slot {
            GbufferSlot::Silhouette => SILHOUETTE_FORMAT,
            GbufferSlot::Position if self.position_from_depth() => COMPACT_NORMAL_FORMAT,
            _ => self.data_format(),
        }
    }

    /// What a slot holds in this layout, for labels: its name, except the
    /// compact layout's slot 2, which holds the packed normal.
    pub const fn slot_label(&self, slot: GbufferSlot) -> &'static str {
        match slot {
            GbufferSlot::Position if self.position_from_depth() => "normal (2×unorm16)",
            _ => slot.name(),
        }
    }

    /// Whether a slot's texture holds unsigned integers (f32 bits or the
    /// packed compact normal) rather than floats.
    pub const fn slot_is_uint(&self, slot: GbufferSlot) -> bool {
        match slot {
            GbufferSlot::Silhouette => false,
            GbufferSlot::Position if self.position_from_depth() => true,
            _ => self.stores_bits(),
        }
    }

    /// Colour-attachment bytes per sample of the geometry pass (4 MRT).
    pub fn geometry_attachment_bytes_per_sample(&self) -> u32 {
        GbufferSlot::ALL
            .into_iter()
            .filter(|s| s.geometry_location().is_some() && self.allocates(*s))
            .map(|s| texel_bytes(self.format(s)))
            .sum()
    }

    /// Bytes per pixel of every texture the layout allocates, depth included.
    pub fn bytes_per_pixel(&self) -> u32 {
        GbufferSlot::ALL
            .into_iter()
            .filter(|s| self.allocates(*s))
            .map(|s| texel_bytes(self.format(s)))
            .sum::<u32>()
            + texel_bytes(DEPTH_FORMAT)
    }

    /// One line for `ubershade info` and the status bar.
    pub fn describe(&self) -> String {
        let slots: Vec<String> = GbufferSlot::ALL
            .into_iter()
            .map(|s| {
                if self.allocates(s) {
                    format!("{} {:?}", self.slot_label(s), self.format(s))
                } else {
                    format!("{} (not allocated)", self.slot_label(s))
                }
            })
            .chain(std::iter::once(format!("depth {DEPTH_FORMAT:?}")))
            .collect();
        let name = if self.position_from_depth() {
            "compact (slot 2 holds the normal; position from reversed-Z depth)"
        } else {
            "classic"
        };
        format!(
            "{name}, {} encoding, {} precision: {} B/pixel [{}]; models: {}; tangent stream: {}",
            self.encoding.cli_name(),
            self.precision.cli_name(),
            self.bytes_per_pixel(),
            slots.join(", "),
            self.models.describe(),
            if self.has_tangents() { "yes" } else { "no" }
        )
    }

    /// WGSL declarations for this layout: slot locations and bindings,
    /// and the storage type with its pack/unpack functions.
    pub fn wgsl_constants(&self) -> String {
        self.wgsl_slot_constants() + &self.wgsl_vertex_input() + &self.wgsl_texels()
    }

    /// The slots' bindings and locations, the normal encoding and storage,
    /// and which slots the layout allocates.
    fn wgsl_slot_constants(&self) -> String {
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
        for storage in NormalStorage::ALL {
            out += &format!(
                "const NORMAL_STORAGE_{}: u32 = {}u;\n",
                storage.wgsl_name(),
                storage as u32
            );
        }
        out += &format!(
            "const GBUFFER_NORMAL_STORAGE: u32 = {}u;\n",
            self.normal_storage() as u32
        );
        out += &format!(
            "const GBUFFER_POSITION_FROM_DEPTH: bool = {};\n",
            self.position_from_depth()
        );
        out +=
            &format!("const MATERIAL_ID_TANGENT_FLAGGED: i32 = {MATERIAL_ID_TANGENT_FLAGGED};\n");
        out += &format!(
            "const GBUFFER_HAS_MATERIAL2: bool = {};\n",
            self.allocates(GbufferSlot::Material2)
        );
        out
    }

    /// The mesh vertex input: the tangent stream only where a model needs
    /// it (surface.wgsl reads it through `vertex_tangent`).
    fn wgsl_vertex_input(&self) -> String {
        let mut out = String::from(
            "struct VertexInput {\n\
                @location(VERTEX_LOCATION_POSITION) position: vec3<f32>,\n\
                @location(VERTEX_LOCATION_NORMAL) normal: vec3<f32>,\n\
                @location(VERTEX_LOCATION_UV) uv: vec2<f32>,\n\
                @location(VERTEX_LOCATION_OBJECT) object: u32,\n\
                @location(VERTEX_LOCATION_INSTANCE) instance: u32,\n",
        );
        if self.has_tangents() {
            out += "@location(VERTEX_LOCATION_TANGENT) tangent: vec4<f32>,\n\
                    }\n\
                    fn vertex_tangent(in: VertexInput) -> vec4<f32> { return in.tangent; }\n";
        } else {
            out += "}\n\
                    fn vertex_tangent(in: VertexInput) -> vec4<f32> { return vec4<f32>(0.0); }\n";
        }
        out
    }

    /// The storage type of a texel with its store and fetch, the radiance
    /// slot's largest value and the position slot's texel.
    fn wgsl_texels(&self) -> String {
        let mut out = String::new();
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
        // The radiance slot's largest finite value: an environment pass
        // saturates there instead of storing +inf (f16 rounds anything
        // above to infinity).
        let radiance_max = if self.stores_bits() {
            f64::from(f32::MAX)
        } else {
            crate::reference::encoding::F16_MAX
        };
        out += &format!("const GBUFFER_RADIANCE_MAX: f32 = {radiance_max:?};\n");
        // The position slot: the data texel, or the compact packed normal
        // (its .xy is the encoded normal in [-1, 1]).
        if self.position_from_depth() {
            out += "alias GbufferPositionTexel = vec4<u32>;\n\
                    alias GbufferPositionScalar = u32;\n\
                    fn gbuffer_store_position(v: vec4<f32>) -> GbufferPositionTexel { return vec4<u32>(pack2x16unorm(v.xy * 0.5 + 0.5), 0u, 0u, 0u); }\n\
                    fn gbuffer_fetch_position(v: GbufferPositionTexel) -> vec4<f32> { return vec4<f32>(unpack2x16unorm(v.x) * 2.0 - 1.0, 0.0, 0.0); }\n";
        } else {
            out += "alias GbufferPositionTexel = GbufferTexel;\n\
                    alias GbufferPositionScalar = GbufferScalar;\n\
                    fn gbuffer_store_position(v: vec4<f32>) -> GbufferPositionTexel { return gbuffer_store(v); }\n\
                    fn gbuffer_fetch_position(v: GbufferPositionTexel) -> vec4<f32> { return gbuffer_fetch(v); }\n";
        }
        out
    }
}

/// The material-1 id of a tangent-model pixel whose tangent frame is a
/// fallback (a flagged vertex, see [`crate::tangents`]) is stored as
/// s · (id + this), s the bitangent sign: the first value above every model
/// id, so a flagged id never reads as a model. Small integers are exact in f16.
pub const MATERIAL_ID_TANGENT_FLAGGED: i32 = crate::material_models::MODELS.len() as i32 + 1;

/// How the g-buffer stores the two components of an encoded normal.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NormalStorage {
    /// f32 bits.
    F32,
    /// IEEE half floats.
    F16,
    /// 16-bit unorms of (e + 1) / 2 (the `compact` layout).
    Unorm16,
}

impl NormalStorage {
    pub const ALL: [NormalStorage; 3] = [
        NormalStorage::F32,
        NormalStorage::F16,
        NormalStorage::Unorm16,
    ];

    const fn wgsl_name(self) -> &'static str {
        match self {
            NormalStorage::F32 => "F32",
            NormalStorage::F16 => "F16",
            NormalStorage::Unorm16 => "UNORM16",
        }
    }
}

/// Bytes of one texel of the formats the g-buffer uses.
pub fn texel_bytes(format: wgpu::TextureFormat) -> u32 {
    format.block_copy_size(None).unwrap_or(4)
}

/// Decodes one texel of a read-back slot into f32s (bits or halves; for
/// the compact position slot, the encoded normal in .xy, as
/// `gbuffer_fetch_position` reads it).
pub fn decode_texel(layout: &GbufferLayout, slot: GbufferSlot, bytes: &[u8]) -> [f32; 4] {
    let mut out = [0.0f32; 4];
    if slot == GbufferSlot::Position && layout.position_from_depth() {
        for (i, chunk) in bytes.chunks_exact(2).take(2).enumerate() {
            let unorm = f32::from(u16::from_le_bytes([chunk[0], chunk[1]])) / f32::from(u16::MAX);
            out[i] = unorm * 2.0 - 1.0;
        }
    } else if slot == GbufferSlot::Silhouette {
        for (i, byte) in bytes.iter().take(4).enumerate() {
            out[i] = f32::from(*byte) / 255.0;
        }
    } else if layout.stores_bits() {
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
