//! Every primitive: valid indices, unit outward normals, winding that agrees
//! with the normals, usable tangents, and the documented handedness.

use glam::Vec3;

use super::*;

/// A primitive with the centre its normals point away from (`None` where
/// "outward" has no centre, e.g. flat shapes).
struct Case {
    mesh: MeshData,
    centre: Option<fn(Vec3) -> Vec3>,
}

fn cases() -> Vec<Case> {
    let origin: fn(Vec3) -> Vec3 = |_| Vec3::ZERO;
    // The torus's normals point away from the nearest point on its major circle.
    let tube: fn(Vec3) -> Vec3 = |p| Vec3::new(p.x, 0.0, p.z).normalize_or_zero() * 1.0;
    vec![
        Case {
            mesh: uv_sphere(1.5, 32, 16),
            centre: Some(origin),
        },
        Case {
            mesh: uv_sphere(1.0, 3, 2),
            centre: Some(origin),
        },
        Case {
            mesh: torus(1.0, 0.3, 48, 24),
            centre: Some(tube),
        },
        Case {
            mesh: plane(4.0, 2.0, 8),
            centre: None,
        },
        Case {
            mesh: cylinder(0.5, 2.0, 24),
            centre: Some(origin),
        },
        Case {
            mesh: disc(1.0, 48, 6),
            centre: None,
        },
        Case {
            mesh: cube(2.0),
            centre: Some(origin),
        },
        Case {
            mesh: mirrored_uv_quad_pair(1.0),
            centre: None,
        },
    ]
}

#[test]
fn primitives_are_valid_meshes() {
    for case in cases() {
        let m = &case.mesh;
        let name = &m.name;
        let n = m.vertex_count();
        assert!(n > 0 && m.triangle_count() > 0, "{name}: empty");
        assert!(m.has_uvs, "{name}: has_uvs");
        assert_eq!(m.indices.len() % 3, 0, "{name}");
        assert!(
            m.indices.iter().all(|&i| (i as usize) < n),
            "{name}: index range"
        );
        for s in [
            m.normals.len(),
            m.uvs.len(),
            m.tangents.len(),
            m.tangent_flags.len(),
        ] {
            assert_eq!(s, n, "{name}: stream length");
        }
        for (i, normal) in m.normals.iter().enumerate() {
            assert!(
                (normal.length() - 1.0).abs() < 1e-5,
                "{name}: normal {i} not unit"
            );
            let uv = m.uvs[i];
            assert!(
                (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y),
                "{name}: uv {i}"
            );
            if let Some(centre) = case.centre {
                let out = normal.dot(m.positions[i] - centre(m.positions[i]));
                assert!(out > 0.0, "{name}: normal {i} points inward ({out})");
            }
        }
        // Every vertex is used, so every vertex has a real tangent.
        let mut used = vec![false; n];
        m.indices.iter().for_each(|&i| used[i as usize] = true);
        assert!(used.iter().all(|u| *u), "{name}: unreferenced vertex");
        assert_eq!(m.flagged_tangent_count(), 0, "{name}: flagged tangents");
    }
}

#[test]
fn winding_is_ccw_from_outside() {
    for case in cases() {
        let m = &case.mesh;
        for (t, tri) in m.indices.chunks_exact(3).enumerate() {
            let p = [0, 1, 2].map(|k| m.positions[tri[k] as usize]);
            let face = (p[1] - p[0]).cross(p[2] - p[0]);
            assert!(
                face.length() > 0.0,
                "{}: triangle {t} has zero area",
                m.name
            );
            for &i in tri {
                let d = face.normalize().dot(m.normals[i as usize]);
                assert!(
                    d > 0.0,
                    "{}: triangle {t} winds against vertex {i} ({d})",
                    m.name
                );
            }
        }
    }
}

#[test]
fn tangents_are_unit_perpendicular_with_documented_handedness() {
    for case in cases() {
        let m = &case.mesh;
        for (i, t) in m.tangents.iter().enumerate() {
            let n = m.normals[i];
            assert!(t.is_finite(), "{}: tangent {i} not finite", m.name);
            assert!(
                (t.truncate().length() - 1.0).abs() < 1e-4,
                "{}: tangent {i}",
                m.name
            );
            assert!(
                t.truncate().dot(n).abs() < 1e-4,
                "{}: tangent {i} not ⊥ N",
                m.name
            );
            // The pair's second quad (vertices 4..8) is the mirrored one.
            let mirrored = m.name == "mirrored_uv_quad_pair" && i >= 4;
            let expected = if mirrored { 1.0 } else { -1.0 };
            assert_eq!(
                t.w, expected,
                "{}: w of vertex {i} at {}",
                m.name, m.positions[i]
            );
        }
    }
}

#[test]
fn shapes_have_their_sizes() {
    let s = uv_sphere(1.5, 16, 8);
    assert!(s.positions.iter().all(|p| (p.length() - 1.5).abs() < 1e-5));
    let c = cube(2.0);
    assert_eq!((c.vertex_count(), c.triangle_count()), (24, 12));
    assert!(
        c.positions
            .iter()
            .all(|p| (p.abs().max_element() - 1.0).abs() < 1e-6)
    );
    let (lo, hi) = plane(4.0, 2.0, 3).bounds().unwrap_or_default();
    assert_eq!(
        (lo, hi),
        (Vec3::new(-2.0, 0.0, -1.0), Vec3::new(2.0, 0.0, 1.0))
    );
    let (lo, hi) = cylinder(0.5, 2.0, 32).bounds().unwrap_or_default();
    assert!((hi.y - 1.0).abs() < 1e-6 && (lo.y + 1.0).abs() < 1e-6 && (hi.x - 0.5).abs() < 1e-6);
    let t = torus(1.0, 0.25, 32, 16);
    assert!(t.positions.iter().all(|p| {
        let ring = Vec3::new(p.x, 0.0, p.z).normalize_or_zero();
        ((*p - ring).length() - 0.25).abs() < 1e-5
    }));
    let d = disc(2.0, 32, 4);
    assert!(
        d.uvs
            .iter()
            .zip(&d.positions)
            .all(|(uv, p)| (uv.y * 2.0 - p.length()).abs() < 1e-5)
    );
}

#[test]
fn disc_tangent_runs_around() {
    let d = disc(1.0, 64, 4);
    // Away from the seam the tangent is exact; at u = 0 / 1 a vertex only sees
    // triangles on one side, so it is off by up to half a segment (2.8°).
    let half_segment = (180.0_f32 / 64.0 + 0.01).to_radians().cos();
    for (i, t) in d.tangents.iter().enumerate() {
        let p = d.positions[i];
        if p.length() > 1e-6 {
            let around = Vec3::Y.cross(p).normalize();
            let seam = d.uvs[i].x == 0.0 || d.uvs[i].x == 1.0;
            let limit = if seam { half_segment } else { 0.999_999 };
            assert!(
                t.truncate().dot(around) > limit,
                "vertex {i}: {t} vs {around}"
            );
        }
    }
}

#[test]
fn bad_sizes_give_valid_meshes() {
    for m in [
        uv_sphere(f32::NAN, 0, 0),
        torus(-1.0, f32::INFINITY, 1, 1),
        plane(0.0, -3.0, 0),
        cylinder(f32::NAN, 0.0, u32::MAX),
        disc(-0.0, 2, 0),
        cube(f32::NEG_INFINITY),
        mirrored_uv_quad_pair(f32::NAN),
    ] {
        assert!(m.triangle_count() > 0, "{}", m.name);
        assert!(m.positions.iter().all(|p| p.is_finite()), "{}", m.name);
        assert_eq!(m.flagged_tangent_count(), 0, "{}", m.name);
    }
}
