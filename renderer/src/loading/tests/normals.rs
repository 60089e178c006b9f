//! Tests of `loading/normals.rs`.

use super::*;

/// A unit cube centred on the origin, 8 shared corners, CCW outward faces.
fn cube() -> (Vec<Vec3>, Vec<u32>) {
    let positions = (0..8)
        .map(|i| {
            Vec3::new(
                if i & 1 == 0 { -0.5 } else { 0.5 },
                if i & 2 == 0 { -0.5 } else { 0.5 },
                if i & 4 == 0 { -0.5 } else { 0.5 },
            )
        })
        .collect();
    #[rustfmt::skip]
    let indices = vec![
        0, 2, 3, 0, 3, 1, // -z
        4, 5, 7, 4, 7, 6, // +z
        0, 4, 6, 0, 6, 2, // -x
        1, 3, 7, 1, 7, 5, // +x
        0, 1, 5, 0, 5, 4, // -y
        2, 6, 7, 2, 7, 3, // +y
    ];
    (positions, indices)
}

#[test]
fn closed_cube_normals_point_outwards() {
    let (positions, indices) = cube();
    let normals = smooth_normals(&positions, &indices);
    assert_eq!(normals.len(), positions.len());
    for (p, n) in positions.iter().zip(&normals) {
        assert!((n.length() - 1.0).abs() < 1e-5, "{n}");
        // Corner normals of a cube point along the corner's diagonal.
        assert!(n.dot(p.normalize()) > 0.9, "corner {p}: normal {n}");
    }
}

#[test]
fn split_vertices_share_a_smooth_normal() {
    let (mut positions, mut indices) = cube();
    // Duplicate corner 7 (as a UV seam would) and use the copy in the +y faces.
    positions.push(positions[7]);
    for i in indices.iter_mut().skip(30) {
        if *i == 7 {
            *i = 8;
        }
    }
    let normals = smooth_normals(&positions, &indices);
    assert!((normals[7] - normals[8]).length() < 1e-6);
    assert!(normals[8].dot(Vec3::ONE.normalize()) > 0.9);
}

#[test]
fn isolated_and_degenerate_vertices_get_the_fallback() {
    let positions = vec![
        Vec3::ZERO,
        Vec3::X,
        Vec3::X * 2.0,
        Vec3::new(f32::MAX, f32::MAX, 0.0),
        Vec3::Z,
    ];
    let indices = vec![0, 1, 2, 0, 3, 1, 0, 1, 99];
    let normals = smooth_normals(&positions, &indices);
    assert_eq!(normals.len(), 5);
    assert!(normals.iter().all(|n| n.is_finite()));
    assert_eq!(normals[4], FALLBACK_NORMAL);
    assert_eq!(normals[2], FALLBACK_NORMAL);
}
