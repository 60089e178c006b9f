//! The tile grid of tiled light culling, declared once: tile size,
//! workgroup side, list capacity, overflow marker, hit-mask size and the
//! position slack. The culling pass ([`crate::passes::light_culling`]), the
//! ubershader's tile lookup and the renderer read them; [`wgsl_constants`]
//! gives them to WGSL (a leaf module: it depends on nothing of the crate).

/// Side of a culling tile in pixels.
pub const TILE_SIZE_PX: u32 = 16;
/// Side of the culling workgroup in invocations (each covers a
/// `TILE_SIZE_PX / CULLING_GROUP_SIDE` square of pixels).
pub const CULLING_GROUP_SIDE: u32 = 8;
const _: () = assert!(TILE_SIZE_PX.is_multiple_of(CULLING_GROUP_SIDE));
/// Most light indices one tile's list holds.
pub const MAX_LIGHTS_PER_TILE: u32 = 1024;
/// A tile's count when its list overflowed: shade with every light.
pub const TILE_LIGHTS_OVERFLOW: u32 = u32::MAX;
/// Words of the culling workgroup's hit mask: one bit per light of a chunk
/// of 2,048 lights (scenes with more are culled chunk by chunk), so a
/// tile's list is written in ascending light index (the naive loop's order:
/// the tiled sums are the same sums, bit for bit). Small on purpose: a mask
/// for all of `MAX_LIGHTS` (8 KiB of workgroup memory) made Mesa 22.3's
/// lavapipe grow by about 18 KB per frame that culled (the soak: 44 MiB
/// over 10,000 frames); 256 bytes does not.
pub const CULLING_HIT_WORDS: u32 = 64;
/// Light spheres are inflated by this × the tile's largest |p| (see
/// light_culling.wgsl): 2× the f16 layout's 2^-10 relative position error.
pub const TILED_CULLING_POSITION_SLACK: f32 = 2e-3;
/// Depth cells of a tile's 2.5D depth mask (`--culling tiled-2.5d`): one
/// bit each of a `u32`.
pub const DEPTH_MASK_CELLS: u32 = 32;
const _: () = assert!(DEPTH_MASK_CELLS <= u32::BITS);
/// The least depth span (eye-space units) the mask's cells divide: a tile
/// whose pixels all lie at one depth puts them all in cell 0.
pub const DEPTH_MASK_MIN_SPAN: f32 = 1e-6;
/// `--culling auto` culls in tiles from this many lights on (measured by
/// `ubershade bench`, see README.md).
pub const AUTO_TILED_MIN_LIGHTS: usize = 16;

/// The tile grid's integer constants, as injected into WGSL (`const NAME: u32`).
pub fn wgsl_u32_constants() -> [(&'static str, u32); 5] {
    [
        ("TILE_SIZE_PX", TILE_SIZE_PX),
        ("DEPTH_MASK_CELLS", DEPTH_MASK_CELLS),
        ("CULLING_GROUP_SIDE", CULLING_GROUP_SIDE),
        ("TILE_LIGHTS_OVERFLOW", TILE_LIGHTS_OVERFLOW),
        ("CULLING_HIT_WORDS", CULLING_HIT_WORDS),
    ]
}

/// The tile grid's float constants, as injected into WGSL (`const NAME: f32`).
pub fn wgsl_f32_constants() -> [(&'static str, f32); 2] {
    [
        ("TILED_CULLING_POSITION_SLACK", TILED_CULLING_POSITION_SLACK),
        ("DEPTH_MASK_MIN_SPAN", DEPTH_MASK_MIN_SPAN),
    ]
}
