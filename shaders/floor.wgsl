// import: gbuffer_read, fullscreen
// floor.wgsl — the floor microbenchmark (`ubershade bench --floor`,
// renderer/src/passes/floor.rs): two fullscreen passes over the g-buffer's
// own textures that move its bytes and do nothing else.
//   fs_floor_write writes every slot the geometry pass writes (and the
//     depth buffer) with a value that depends on the pixel;
//   fs_floor_read loads every slot the lighting pass loads (and depth) and
//     writes nothing: it discards unless the texels add up to a value no
//     g-buffer holds, so no load can be optimized away.

// The sum `fs_floor_read` never sees (a pixel that did would be written).
const FLOOR_IMPOSSIBLE_SUM: f32 = -1.0e30;

@fragment
fn fs_floor_write(@builtin(position) position: vec4<f32>) -> GbufferOutput {
    let v = vec4<f32>(position.xy, 0.5, 1.0);
    return GbufferOutput(gbuffer_store(v), gbuffer_store_position(v), gbuffer_store(v), gbuffer_store(v));
}

@fragment
fn fs_floor_read(@builtin(position) position: vec4<f32>) -> @location(0) GbufferTexel {
    let pixel = vec2<i32>(position.xy);
    let sum = gbuffer_fetch(textureLoad(gbuffer_diffuse, pixel, 0))
        + gbuffer_fetch_position(textureLoad(gbuffer_position, pixel, 0))
        + gbuffer_fetch(textureLoad(gbuffer_material1, pixel, 0))
        + gbuffer_load_material2(pixel)
        + vec4<f32>(textureLoad(gbuffer_depth, pixel, 0).r);
    if dot(sum, vec4<f32>(1.0)) != FLOOR_IMPOSSIBLE_SUM {
        discard;
    }
    return gbuffer_store(sum);
}
