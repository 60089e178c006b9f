//! Procedural meshes for the built-in scenes (DESIGN.md §3.7): sphere, torus,
//! plane, cylinder, the "brushed" disc, cube, and a quad pair with mirrored
//! UVs. Each comes back as a [`MeshData`] with unit normals, UVs and tangents
//! ([`crate::tangents::compute_seed`]).
//!
//! # Conventions
//! - Right-handed, `y` up, centred on the origin; front faces are
//!   counter-clockwise seen from outside, and normals point outward.
//! - UVs use the image convention: `v = 0` is texture row 0, the top row, and
//!   `v` grows downward. Every primitive is mapped so that a texture reads the
//!   right way round seen from outside: `u` runs to the viewer's right and `v`
//!   downward (on a horizontal face seen from above, "up" is `−z`; seen from
//!   below it is `+z`). With this convention the handedness
//!   `w = sign(dot(cross(N, T), B))` is `−1` everywhere except on the mirrored
//!   half of [`mirrored_uv_quad_pair`], where it is `+1`.
//! - Round shapes start their angle at `+z` and turn towards `+x`
//!   (`u = angle / 2π`); the seam at `u = 0 / 1` has duplicated vertices.
//! - Sizes that are not finite and positive are replaced by 1; segment counts
//!   are clamped to a sensible range, so no input panics or allocates wildly.

use std::f32::consts::TAU;

use glam::{Vec2, Vec3};

use crate::scene::MeshData;
use crate::tangents;

/// Largest segment / ring / subdivision count a primitive accepts.
const MAX_SEGMENTS: u32 = 1024;

/// A sphere of `radius` with `segments` around `y` (≥ 3) and `rings` from
/// pole to pole (≥ 2). `v` runs from the north pole (0) to the south pole
/// (1); each pole has one vertex per segment, at `u` in the segment's middle.
pub fn uv_sphere(radius: f32, segments: u32, rings: u32) -> MeshData {
    let radius = size_or_one(radius);
    let (segs, rings) = (count(segments, 3), count(rings, 2));
    let mut m = Builder::default();
    let dir = |u: f32, v: f32| {
        let (theta, phi) = (v * std::f32::consts::PI, u * TAU);
        Vec3::new(
            theta.sin() * phi.sin(),
            theta.cos(),
            theta.sin() * phi.cos(),
        )
    };
    let north = m.pole_row(segs, Vec3::Y * radius, Vec3::Y, 0.0);
    let first = m.len();
    for j in 1..rings {
        let v = j as f32 / rings as f32;
        for i in 0..=segs {
            let u = i as f32 / segs as f32;
            m.push(dir(u, v) * radius, dir(u, v), Vec2::new(u, v));
        }
    }
    let south = m.pole_row(segs, -Vec3::Y * radius, -Vec3::Y, 1.0);
    let row = |j: u32| first + (j - 1) * (segs + 1);
    m.fan_down(north, row(1), segs);
    m.grid(first, segs, rings - 2);
    m.fan_up(row(rings - 1), south, segs);
    m.finish("uv_sphere")
}

/// A torus around `y`: the tube of radius `minor` follows a circle of radius
/// `major` in the `xz` plane. `u` runs around `y` (`segments` ≥ 3), `v` around
/// the tube (`sides` ≥ 3), starting at its top and going over the outside.
/// `minor` is clamped below `major`.
pub fn torus(major: f32, minor: f32, segments: u32, sides: u32) -> MeshData {
    let major = size_or_one(major);
    let minor = size_or_one(minor).min(major * 0.99);
    let (segs, sides) = (count(segments, 3), count(sides, 3));
    let mut m = Builder::default();
    for k in 0..=sides {
        let v = k as f32 / sides as f32;
        let (sp, cp) = (v * TAU).sin_cos();
        for i in 0..=segs {
            let u = i as f32 / segs as f32;
            let (st, ct) = (u * TAU).sin_cos();
            let normal = Vec3::new(sp * st, cp, sp * ct);
            let centre = Vec3::new(st, 0.0, ct) * major;
            m.push(centre + normal * minor, normal, Vec2::new(u, v));
        }
    }
    m.grid(0, segs, sides);
    m.finish("torus")
}

/// A plane at `y = 0` facing `+y`, `size_x` by `size_z`, split into
/// `subdivisions` (≥ 1) cells per side. UV spans 0..1 once over the plane:
/// `u` along `+x`, `v` along `+z` (so the texture's top row is at `−z`).
pub fn plane(size_x: f32, size_z: f32, subdivisions: u32) -> MeshData {
    let (sx, sz) = (size_or_one(size_x), size_or_one(size_z));
    let cells = count(subdivisions, 1);
    let mut m = Builder::default();
    for k in 0..=cells {
        let v = k as f32 / cells as f32;
        for i in 0..=cells {
            let u = i as f32 / cells as f32;
            let p = Vec3::new((u - 0.5) * sx, 0.0, (v - 0.5) * sz);
            m.push(p, Vec3::Y, Vec2::new(u, v));
        }
    }
    m.grid(0, cells, cells);
    m.finish("plane")
}

/// An open tube of `radius` and `height` around `y` with `segments` (≥ 3),
/// plus a cap at each end. On the wall, `u` runs around and `v` from the top
/// (0) to the bottom (1). The caps are mapped planar onto the 0..1 square
/// over their diameter, upright seen from above (top) and from below
/// (bottom).
pub fn cylinder(radius: f32, height: f32, segments: u32) -> MeshData {
    let (r, half) = (size_or_one(radius), size_or_one(height) * 0.5);
    let segs = count(segments, 3);
    let mut m = Builder::default();
    for (y, v) in [(half, 0.0), (-half, 1.0)] {
        for i in 0..=segs {
            let u = i as f32 / segs as f32;
            let (s, c) = (u * TAU).sin_cos();
            m.push(
                Vec3::new(s * r, y, c * r),
                Vec3::new(s, 0.0, c),
                Vec2::new(u, v),
            );
        }
    }
    m.grid(0, segs, 1);
    // Caps: a centre and a rim; seen from above, increasing angle is CCW.
    for (y, normal, v_sign) in [(half, Vec3::Y, 1.0), (-half, -Vec3::Y, -1.0)] {
        let centre = m.push(Vec3::new(0.0, y, 0.0), normal, Vec2::splat(0.5));
        for i in 0..segs {
            let (s, c) = (i as f32 / segs as f32 * TAU).sin_cos();
            let uv = Vec2::new(0.5 + 0.5 * s, 0.5 + 0.5 * c * v_sign);
            m.push(Vec3::new(s * r, y, c * r), normal, uv);
        }
        for i in 0..segs {
            let (a, b) = (centre + 1 + i, centre + 1 + (i + 1) % segs);
            if normal.y > 0.0 {
                m.tri(centre, a, b);
            } else {
                m.tri(centre, b, a);
            }
        }
    }
    m.finish("cylinder")
}

/// A flat disc of `radius` at `y = 0` facing `+y`, with `segments` (≥ 3)
/// around and `rings` (≥ 1) from the centre out. Its UVs are polar:
/// `u = angle / 2π`, `v = r / radius`, so the tangent runs around the disc
/// (the "brushed disc" whose anisotropic highlight shows the tangent). The
/// centre has one vertex per segment, at `u` in the segment's middle.
pub fn disc(radius: f32, segments: u32, rings: u32) -> MeshData {
    let radius = size_or_one(radius);
    let (segs, rings) = (count(segments, 3), count(rings, 1));
    let mut m = Builder::default();
    let centre = m.pole_row(segs, Vec3::ZERO, Vec3::Y, 0.0);
    let first = m.len();
    for k in 1..=rings {
        let v = k as f32 / rings as f32;
        for i in 0..=segs {
            let u = i as f32 / segs as f32;
            let (s, c) = (u * TAU).sin_cos();
            m.push(
                Vec3::new(s, 0.0, c) * (v * radius),
                Vec3::Y,
                Vec2::new(u, v),
            );
        }
    }
    m.fan_down(centre, first, segs);
    m.grid(first, segs, rings - 1);
    m.finish("disc")
}

/// An axis-aligned cube of edge `size`: 24 vertices, 4 per face, each face
/// mapped onto the full 0..1 square, upright seen from outside (side faces
/// with `+y` up; the top with `−z` up, the bottom with `+z` up).
pub fn cube(size: f32) -> MeshData {
    let h = size_or_one(size) * 0.5;
    let mut m = Builder::default();
    // (outward normal, the face's "up" direction seen from outside)
    let faces = [
        (Vec3::X, Vec3::Y),
        (-Vec3::X, Vec3::Y),
        (Vec3::Z, Vec3::Y),
        (-Vec3::Z, Vec3::Y),
        (Vec3::Y, -Vec3::Z),
        (-Vec3::Y, Vec3::Z),
    ];
    for (normal, up) in faces {
        let right = up.cross(normal);
        let base = m.len();
        for (u, v) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
            let p = (normal + right * (2.0 * u - 1.0) - up * (2.0 * v - 1.0)) * h;
            m.push(p, normal, Vec2::new(u, v));
        }
        m.quad(base, base + 1, base + 2, base + 3);
    }
    m.finish("cube")
}

/// Two quads side by side in the `xy` plane, facing `+z`, each `size` by
/// `size`, together spanning `x ∈ [−size, size]`. The left quad maps `u`
/// 0 → 1 left to right; the right quad is its mirror image, `u` 1 → 0, so its
/// handedness `w` is the opposite (`+1` against `−1`). `v` runs from the top
/// (0) down (1) on both. The seam at `x = 0` has separate vertices per side,
/// as a mirrored asset's would.
pub fn mirrored_uv_quad_pair(size: f32) -> MeshData {
    let s = size_or_one(size);
    let mut m = Builder::default();
    for (x0, mirrored) in [(-s, false), (0.0, true)] {
        let base = m.len();
        for (sx, v) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
            let u = if mirrored { 1.0 - sx } else { sx };
            let p = Vec3::new(x0 + sx * s, (0.5 - v) * s, 0.0);
            m.push(p, Vec3::Z, Vec2::new(u, v));
        }
        m.quad(base, base + 1, base + 2, base + 3);
    }
    m.finish("mirrored_uv_quad_pair")
}

/// `x` when it is finite and positive, otherwise 1.
fn size_or_one(x: f32) -> f32 {
    if x.is_finite() && x > 0.0 { x } else { 1.0 }
}

/// `n` clamped to `min..=MAX_SEGMENTS`.
fn count(n: u32, min: u32) -> u32 {
    n.clamp(min, MAX_SEGMENTS)
}

/// Vertex and index lists under construction.
#[derive(Default)]
struct Builder {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uvs: Vec<Vec2>,
    indices: Vec<u32>,
}

impl Builder {
    fn len(&self) -> u32 {
        self.positions.len() as u32
    }

    /// Adds a vertex and returns its index.
    fn push(&mut self, p: Vec3, n: Vec3, uv: Vec2) -> u32 {
        self.positions.push(p);
        self.normals.push(n.normalize_or(Vec3::Y));
        self.uvs.push(uv);
        self.len() - 1
    }

    fn tri(&mut self, a: u32, b: u32, c: u32) {
        self.indices.extend([a, b, c]);
    }

    /// A quad with corners top-left `a`, top-right `b`, bottom-left `c` and
    /// bottom-right `d` as seen from its front: two CCW triangles.
    fn quad(&mut self, a: u32, b: u32, c: u32, d: u32) {
        self.tri(a, c, d);
        self.tri(a, d, b);
    }

    /// A grid of `cols` × `rows` quads over rows of `cols + 1` vertices
    /// starting at `first`, where `u` (column) runs to the right and `v`
    /// (row) downward seen from the front.
    fn grid(&mut self, first: u32, cols: u32, rows: u32) {
        for j in 0..rows {
            for i in 0..cols {
                let a = first + j * (cols + 1) + i;
                let c = a + cols + 1;
                self.quad(a, a + 1, c, c + 1);
            }
        }
    }

    /// `segs` vertices at one point (a pole or centre), each at `u` in the
    /// middle of its segment; returns the first index.
    fn pole_row(&mut self, segs: u32, p: Vec3, n: Vec3, v: f32) -> u32 {
        let first = self.len();
        for i in 0..segs {
            self.push(p, n, Vec2::new((i as f32 + 0.5) / segs as f32, v));
        }
        first
    }

    /// Triangles from a pole row (above) down to a ring of `segs + 1`.
    fn fan_down(&mut self, pole: u32, ring: u32, segs: u32) {
        for i in 0..segs {
            self.tri(pole + i, ring + i, ring + i + 1);
        }
    }

    /// Triangles from a ring of `segs + 1` down to a pole row (below).
    fn fan_up(&mut self, ring: u32, pole: u32, segs: u32) {
        for i in 0..segs {
            self.tri(ring + i, pole + i, ring + i + 1);
        }
    }

    /// The finished mesh, with tangents.
    fn finish(self, name: &str) -> MeshData {
        let mut mesh = MeshData {
            name: name.to_owned(),
            positions: self.positions,
            normals: self.normals,
            uvs: self.uvs,
            has_uvs: true,
            indices: self.indices,
            ..MeshData::default()
        };
        tangents::compute_seed(&mut mesh);
        mesh
    }
}

#[cfg(test)]
#[path = "tests/primitives.rs"]
mod tests;
