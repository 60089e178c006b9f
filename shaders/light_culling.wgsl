// import: lighting, depth
// light_culling.wgsl — exact tiled light culling (compute). One workgroup
// of CULLING_GROUP_SIDE² invocations per TILE_SIZE_PX × TILE_SIZE_PX tile
// of the viewport (each invocation covers a square of pixels: fewer
// invocations per barrier, which software rasterizers pay for):
//   1. every invocation reads its pixels' reversed-Z depth; the tile's
//      depth bounds are the min and max over covered pixels (depth above
//      the clear value), found with workgroup atomics on the depth bits
//      (non-negative floats order like their bits);
//   2. the invocations share the lights and test each light's sphere of
//      influence (range r, inflated by the position slack below) against
//      the tile's frustum: four side planes through the eye and the tile's
//      pixel edges, and the depth bounds;
//   3. in chunks of CULLING_HIT_WORDS × 32 lights: a hit sets the light's
//      bit in the workgroup's hit mask; then one invocation walks the mask,
//      appends the chunk's lights in ascending index order and clears it:
//      the naive loop's order, whatever order the invocations ran in. (Appending with atomicAdd, as a first version did, orders
//      the lights by who got there first; the sums then differ from naive
//      in the last bit. Measured on lavapipe: the ordered list is no
//      slower, the ubershader reads the lights in order.) The list layout
//      in `tile_lights`: [tile count × u32 counts][tile count × capacity
//      indices]; a tile with more hits than capacity stores
//      TILE_LIGHTS_OVERFLOW and the ubershader loops over every light there.
// With CULLING_DEPTH_MASK (`--culling tiled-2.5d`; Harada, Kaku, Kazakov,
// "2.5D Culling for Forward+", SIGGRAPH Asia 2012 Technical Briefs), step 1
// also splits the tile's depth range into DEPTH_MASK_CELLS equal cells and
// sets the bit of every cell a covered pixel lies in; a light must then
// also overlap an occupied cell. A tile that spans a near object and the
// ground behind it no longer lists the lights of the empty space between.
// A light contributes exactly nothing at distance ≥ r (lighting.wgsl), so a
// conservative test and the same order make the tiled image equal the
// naive loop's bit for bit (the cells are conservative too: see
// depth_cell).
//
// Position slack: the ubershader shades the position the g-buffer stores
// (f16 in the f16 layout: < 2^-10 relative per component), while the bounds
// come from depth. Inflating r by TILED_CULLING_POSITION_SLACK × the largest
// |p| in the tile covers that difference with a 2× margin.

@group(CULLING_GROUP) @binding(CULLING_BINDING_DEPTH) var depth_buffer: texture_2d<f32>;
@group(CULLING_GROUP) @binding(CULLING_BINDING_LIGHTS) var<storage, read> lights: array<PointLight>;
// Storage, not uniform: see ubershader.wgsl (the lavapipe leak).
@group(CULLING_GROUP) @binding(CULLING_BINDING_SHADING) var<storage, read> shading: ShadingUniform;
@group(CULLING_GROUP) @binding(CULLING_BINDING_RECONSTRUCT) var<uniform> reconstruct: ReconstructUniform;
@group(CULLING_GROUP) @binding(CULLING_BINDING_TILE_LIGHTS) var<storage, read_write> tile_lights: array<u32>;

// The culling mode, fixed per pipeline (passes/light_culling.rs): the
// bounds alone, or the bounds and the 2.5D depth mask.
override CULLING_DEPTH_MASK: bool;

var<workgroup> depth_min_bits: atomic<u32>;
var<workgroup> depth_max_bits: atomic<u32>;
// Bit k: a covered pixel of the tile lies in depth cell k (CULLING_DEPTH_MASK).
var<workgroup> depth_cells: atomic<u32>;
// Bit i % 32 of word i / 32: light i reaches the tile.
var<workgroup> hit_mask: array<atomic<u32>, CULLING_HIT_WORDS>;

// The cell of distance `d` (= −z) among DEPTH_MASK_CELLS equal cells from
// `near` (scale = cells per unit distance), clamped to the first and last.
// Monotonic in d (each step rounds monotonically), so a light's distance
// interval [lo, hi] covers the cells of every distance inside it: the mask
// test is as conservative as the bounds.
fn depth_cell(d: f32, near: f32, scale: f32) -> u32 {
    return u32(clamp((d - near) * scale, 0.0, f32(DEPTH_MASK_CELLS - 1u)));
}

// Cells lo..=hi as bits (lo ≤ hi < 32).
fn depth_cell_span(lo: u32, hi: u32) -> u32 {
    return (0xffffffffu >> (31u - hi)) & (0xffffffffu << lo);
}

// A plane through the eye with inward unit normal `n`.
fn sphere_inside_plane(n: vec3<f32>, centre: vec3<f32>, radius: f32) -> bool {
    return dot(normalize(n), centre) >= -radius;
}

@compute @workgroup_size(CULLING_GROUP_SIDE, CULLING_GROUP_SIDE, 1)
fn cs_main(
    @builtin(workgroup_id) tile: vec3<u32>,
    @builtin(local_invocation_id) local: vec3<u32>,
    @builtin(local_invocation_index) local_index: u32,
) {
    let invocations = CULLING_GROUP_SIDE * CULLING_GROUP_SIDE;
    if local_index == 0u {
        atomicStore(&depth_min_bits, 0xffffffffu);
        atomicStore(&depth_max_bits, 0u);
        atomicStore(&depth_cells, 0u);
    }
    for (var w = local_index; w < CULLING_HIT_WORDS; w += invocations) {
        atomicStore(&hit_mask[w], 0u);
    }
    workgroupBarrier();

    let size = vec2<u32>(reconstruct.viewport.xy);
    let per_side = TILE_SIZE_PX / CULLING_GROUP_SIDE;
    var d_lo = 0xffffffffu;
    var d_hi = 0u;
    for (var dy = 0u; dy < per_side; dy++) {
        for (var dx = 0u; dx < per_side; dx++) {
            let pixel = tile.xy * TILE_SIZE_PX + local.xy * per_side + vec2<u32>(dx, dy);
            if all(pixel < size) {
                let d = textureLoad(depth_buffer, vec2<i32>(pixel), 0).r;
                if d > DEPTH_CLEAR {
                    d_lo = min(d_lo, bitcast<u32>(d));
                    d_hi = max(d_hi, bitcast<u32>(d));
                }
            }
        }
    }
    if d_lo <= d_hi {
        atomicMin(&depth_min_bits, d_lo);
        atomicMax(&depth_max_bits, d_hi);
    }
    workgroupBarrier();

    let d_min_bits = atomicLoad(&depth_min_bits);
    let d_max_bits = atomicLoad(&depth_max_bits);
    let covered = d_min_bits <= d_max_bits;
    // Reversed-Z: the largest depth is the nearest surface.
    let z_near = eye_z_from_depth(reconstruct, bitcast<f32>(d_max_bits));
    let z_far = eye_z_from_depth(reconstruct, bitcast<f32>(d_min_bits));
    // The depth mask over −z in [−z_near, −z_far] (a second look at the
    // tile's pixels, now that the bounds are known).
    let cell_near = -z_near;
    let cell_scale = f32(DEPTH_MASK_CELLS) / max(z_near - z_far, DEPTH_MASK_MIN_SPAN);
    var tile_cells = 0xffffffffu;
    if CULLING_DEPTH_MASK {
        var cells = 0u;
        for (var dy = 0u; covered && dy < per_side; dy++) {
            for (var dx = 0u; dx < per_side; dx++) {
                let pixel = tile.xy * TILE_SIZE_PX + local.xy * per_side + vec2<u32>(dx, dy);
                if all(pixel < size) {
                    let d = textureLoad(depth_buffer, vec2<i32>(pixel), 0).r;
                    if d > DEPTH_CLEAR {
                        let z = eye_z_from_depth(reconstruct, d);
                        cells |= 1u << depth_cell(-z, cell_near, cell_scale);
                    }
                }
            }
        }
        atomicOr(&depth_cells, cells);
        workgroupBarrier();
        tile_cells = atomicLoad(&depth_cells);
    }

    // The tile's pixel edges in NDC, then as eye-space slopes x/−z, y/−z.
    let lo = vec2<f32>(tile.xy * TILE_SIZE_PX);
    let hi = vec2<f32>(min((tile.xy + 1u) * TILE_SIZE_PX, size));
    let ndc_lo = ndc_from_pixel(reconstruct, lo);
    let ndc_hi = ndc_from_pixel(reconstruct, hi);
    let x_left = ndc_lo.x / reconstruct.unproject.x;
    let x_right = ndc_hi.x / reconstruct.unproject.x;
    let y_top = ndc_lo.y / reconstruct.unproject.y;
    let y_bottom = ndc_hi.y / reconstruct.unproject.y;
    let left = vec3<f32>(1.0, 0.0, x_left);
    let right = vec3<f32>(-1.0, 0.0, -x_right);
    let bottom = vec3<f32>(0.0, 1.0, y_bottom);
    let top = vec3<f32>(0.0, -1.0, -y_top);
    let widest = vec3<f32>(max(abs(x_left), abs(x_right)), max(abs(y_top), abs(y_bottom)), 1.0);
    let slack = TILED_CULLING_POSITION_SLACK * abs(z_far) * length(widest);

    let capacity = shading.tile_capacity;
    let tiles_y = (size.y + TILE_SIZE_PX - 1u) / TILE_SIZE_PX;
    let tile_index = tile.y * shading.tiles_x + tile.x;
    let list_base = shading.tiles_x * tiles_y + tile_index * capacity;
    // The lights in chunks of the mask's size: test a chunk (bits set),
    // then one invocation walks its bits in order, appends the lights and
    // clears the words for the next chunk.
    let chunk_lights = CULLING_HIT_WORDS * 32u;
    let chunks = (shading.light_count + chunk_lights - 1u) / chunk_lights;
    var slot = 0u;
    for (var chunk = 0u; chunk < chunks; chunk++) {
        let first = chunk * chunk_lights;
        let count = min(shading.light_count - first, chunk_lights);
        for (var k = local_index; covered && k < count; k += invocations) {
            let light = lights[first + k];
            if !(light.range > 0.0) {
                continue;
            }
            let c = light.position;
            let r = light.range + slack;
            let light_cells = depth_cell_span(
                depth_cell(-(c.z + r), cell_near, cell_scale),
                depth_cell(-(c.z - r), cell_near, cell_scale),
            );
            let hit = c.z - r <= z_near && c.z + r >= z_far
                && (light_cells & tile_cells) != 0u
                && sphere_inside_plane(left, c, r) && sphere_inside_plane(right, c, r)
                && sphere_inside_plane(bottom, c, r) && sphere_inside_plane(top, c, r);
            if hit {
                atomicOr(&hit_mask[k / 32u], 1u << (k % 32u));
            }
        }
        workgroupBarrier();
        if local_index == 0u {
            for (var w = 0u; w < (count + 31u) / 32u; w++) {
                var bits = atomicExchange(&hit_mask[w], 0u);
                while bits != 0u {
                    if slot < capacity {
                        tile_lights[list_base + slot] = first + w * 32u + firstTrailingBit(bits);
                    }
                    slot++;
                    bits &= bits - 1u;
                }
            }
        }
        // The next chunk reuses the (cleared) mask.
        if chunk + 1u < chunks {
            workgroupBarrier();
        }
    }
    if local_index == 0u {
        tile_lights[tile_index] = select(slot, TILE_LIGHTS_OVERFLOW, slot > capacity);
    }
}
