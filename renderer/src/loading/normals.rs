//! Smooth vertex normals for meshes that come without (usable) normals.
//!
//! Each triangle adds its unnormalized face normal `(b − a) × (c − a)` (length =
//! twice its area, so larger triangles weigh more) to its three corners. Corners
//! are accumulated per *position*, not per vertex index, so vertices split only
//! by a UV seam still get one shared, smooth normal. A vertex whose sum is zero or
//! not finite gets [`FALLBACK_NORMAL`]; the result never holds NaN.

use std::collections::HashMap;

use glam::Vec3;

/// Normal given to a vertex with no usable triangle around it.
pub const FALLBACK_NORMAL: Vec3 = Vec3::Y;

/// Bit pattern of a position, with −0.0 folded onto +0.0, used to weld corners.
fn position_key(p: Vec3) -> [u32; 3] {
    // Adding +0.0 turns −0.0 into +0.0 and leaves every other value unchanged.
    [
        (p.x + 0.0).to_bits(),
        (p.y + 0.0).to_bits(),
        (p.z + 0.0).to_bits(),
    ]
}

/// Area-weighted smooth normals, one per entry of `positions`.
///
/// `indices` is a triangle list (a trailing partial triangle is ignored);
/// triangles with an index out of range are skipped, never indexed.
pub fn smooth_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    let mut group_of = Vec::with_capacity(positions.len());
    let mut groups: HashMap<[u32; 3], usize> = HashMap::new();
    for p in positions {
        let next = groups.len();
        group_of.push(*groups.entry(position_key(*p)).or_insert(next));
    }
    let mut sums = vec![Vec3::ZERO; groups.len()];
    for tri in indices.chunks_exact(3) {
        let corners = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
        let (Some(a), Some(b), Some(c)) = (
            positions.get(corners[0]),
            positions.get(corners[1]),
            positions.get(corners[2]),
        ) else {
            continue;
        };
        let face = (*b - *a).cross(*c - *a);
        if !face.is_finite() {
            continue;
        }
        for corner in corners {
            if let Some(sum) = group_of.get(corner).and_then(|&g| sums.get_mut(g)) {
                *sum += face;
            }
        }
    }
    group_of
        .iter()
        .map(|&g| {
            sums.get(g)
                .copied()
                .unwrap_or(Vec3::ZERO)
                .normalize_or(FALLBACK_NORMAL)
        })
        .collect()
}

#[cfg(test)]
#[path = "tests/normals.rs"]
mod tests;
