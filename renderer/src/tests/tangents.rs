//! Tangents against analytic frames, handedness, degenerate input, MikkTSpace
//! on the tangent-stress corpus, and the CSV format.

use glam::{Vec2, Vec3};

use super::*;
use crate::primitives;

type TestResult = std::result::Result<(), Box<dyn std::error::Error>>;

/// Angle between two vectors in degrees; atan2 stays accurate near 0°,
/// where acos of a rounded dot product does not.
fn angle_deg(a: Vec3, b: Vec3) -> f32 {
    a.cross(b).length().atan2(a.dot(b)).to_degrees()
}

/// The largest angle between the mesh's tangents and `analytic(vertex)`
/// over the vertices `analytic` answers for.
fn max_error(mesh: &MeshData, analytic: impl Fn(usize) -> Option<Vec3>) -> (f32, usize) {
    let mut worst = (0.0_f32, 0);
    for i in 0..mesh.vertex_count() {
        if let Some(t) = analytic(i) {
            worst.0 = worst.0.max(angle_deg(mesh.tangents[i].truncate(), t));
            worst.1 += 1;
        }
    }
    worst
}

/// `∂P/∂u` of the primitives' round shapes at `u`: angle `2πu` from `+z` to `+x`.
fn around_y(u: f32) -> Vec3 {
    let (s, c) = (u * std::f32::consts::TAU).sin_cos();
    Vec3::new(c, 0.0, -s)
}

#[test]
fn sphere_tangents_match_analytic() -> TestResult {
    for method in TangentMethod::ALL {
        let mut mesh = primitives::uv_sphere(1.0, 32, 16);
        compute(&mut mesh, method)?;
        let (err, count) = max_error(&mesh, |i| {
            let uv = mesh.uvs[i];
            let away = mesh.normals[i].y.abs() < 0.999 && uv.x > 0.0 && uv.x < 1.0;
            away.then(|| around_y(uv.x))
        });
        println!("sphere, {method}: max error {err:.4}° over {count} vertices");
        assert!(count > 400, "too few vertices tested: {count}");
        assert!(err < 0.5, "{method}: {err}°");
    }
    Ok(())
}

#[test]
fn torus_tangents_match_analytic() -> TestResult {
    for method in TangentMethod::ALL {
        let mut mesh = primitives::torus(1.0, 0.35, 48, 24);
        compute(&mut mesh, method)?;
        let (err, count) = max_error(&mesh, |i| {
            let u = mesh.uvs[i].x;
            (u > 0.0 && u < 1.0).then(|| around_y(u))
        });
        println!("torus, {method}: max error {err:.4}° over {count} vertices");
        assert!(count > 1000, "too few vertices tested: {count}");
        assert!(err < 0.5, "{method}: {err}°");
    }
    Ok(())
}

#[test]
fn mirrored_uvs_flip_handedness() -> TestResult {
    for method in TangentMethod::ALL {
        let mut mesh = primitives::mirrored_uv_quad_pair(1.0);
        compute(&mut mesh, method)?;
        let left: Vec<f32> = (0..4).map(|i| mesh.tangents[i].w).collect();
        let right: Vec<f32> = (4..8).map(|i| mesh.tangents[i].w).collect();
        assert!(left.iter().all(|w| *w == -1.0), "{method}: left {left:?}");
        assert!(right.iter().all(|w| *w == 1.0), "{method}: right {right:?}");
        // Both halves have T along ∓x: the flip is in the sign only.
        assert!(
            mesh.tangents[0].x > 0.999 && mesh.tangents[4].x < -0.999,
            "{method}"
        );
        assert_eq!(mesh.flagged_tangent_count(), 0, "{method}");
    }
    Ok(())
}

#[test]
fn equal_uvs_flag_every_vertex_without_nan() -> TestResult {
    for method in TangentMethod::ALL {
        let mut mesh = primitives::uv_sphere(1.0, 12, 6);
        mesh.uvs.iter_mut().for_each(|uv| *uv = Vec2::splat(0.25));
        compute(&mut mesh, method)?;
        for (i, t) in mesh.tangents.iter().enumerate() {
            assert!(t.is_finite(), "{method}: vertex {i}: {t}");
            assert!(
                (t.truncate().length() - 1.0).abs() < 1e-5,
                "{method}: vertex {i}"
            );
            assert!(
                t.truncate().dot(mesh.normals[i]).abs() < 1e-5,
                "{method}: vertex {i}"
            );
        }
        if method == TangentMethod::Seed {
            assert_eq!(mesh.flagged_tangent_count(), mesh.vertex_count());
            assert!(mesh.tangents.iter().all(|t| t.w == 1.0));
        }
    }
    Ok(())
}

/// One good triangle (0, 1, 2) with UVs along x/y, plus one zero-area
/// triangle (0, 3, 4) and one zero-UV-area triangle (0, 5, 6), both with
/// UVs that would pull vertex 0's tangent elsewhere if they counted.
fn mesh_with_degenerate_triangles() -> MeshData {
    let positions = vec![
        Vec3::ZERO,
        Vec3::X,
        Vec3::Y,
        Vec3::new(1.0, 1.0, 0.0), // collinear with 0 and 4
        Vec3::new(2.0, 2.0, 0.0),
        Vec3::new(-1.0, 0.0, 0.0),
        Vec3::new(0.0, -1.0, 0.0),
    ];
    let uvs = vec![
        Vec2::ZERO,
        Vec2::X,
        Vec2::Y,
        Vec2::new(0.0, 1.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(0.5, 0.5), // collinear in UV with 0 and 6
        Vec2::new(1.0, 1.0),
    ];
    MeshData {
        name: "degenerate".into(),
        normals: vec![Vec3::Z; positions.len()],
        positions,
        uvs,
        has_uvs: true,
        indices: vec![0, 1, 2, 0, 3, 4, 0, 5, 6],
        ..MeshData::default()
    }
}

#[test]
fn shared_mirror_seam_vertex_does_not_cancel() -> TestResult {
    // Weld the quad pair's seam: one vertex per seam point, used by both the
    // unmirrored and the mirrored quad. Their tangents (+x and −x) would
    // cancel in a plain sum; the seam takes one side instead.
    let mut mesh = primitives::mirrored_uv_quad_pair(1.0);
    let seam = |i: u32| match i {
        4 => 1, // right quad's top-left is the left quad's top-right
        6 => 3,
        other => other,
    };
    mesh.indices.iter_mut().for_each(|i| *i = seam(*i));
    compute(&mut mesh, TangentMethod::Seed)?;
    for i in [1, 3] {
        let t = mesh.tangents[i];
        assert!(
            !mesh.tangent_flags[i] && t.is_finite(),
            "seam vertex {i}: {t}"
        );
        assert!(
            t.x.abs() > 0.999,
            "seam vertex {i} keeps a side's tangent: {t}"
        );
    }
    Ok(())
}

#[test]
fn degenerate_triangles_are_skipped() -> TestResult {
    let mut mesh = mesh_with_degenerate_triangles();
    compute(&mut mesh, TangentMethod::Seed)?;
    for i in 0..3 {
        assert!(
            angle_deg(mesh.tangents[i].truncate(), Vec3::X) < 1e-4,
            "vertex {i}"
        );
        assert!(!mesh.tangent_flags[i], "vertex {i}");
    }
    assert_eq!(
        mesh.tangent_flags[3..],
        [true; 4],
        "only-degenerate vertices are flagged"
    );
    assert!(mesh.tangents.iter().all(|t| t.is_finite()));
    Ok(())
}

/// Relative error allowed on a corner angle: a few f32 ulp (2⁻²³ ≈ 1.2e-7).
const CORNER_ANGLE_RELATIVE_ERROR: f64 = 4.0 * f32::EPSILON as f64;

#[test]
fn corner_angles_match_f64_atan2_at_every_corner() {
    let triangles = [
        // Right, obtuse (widest corner in each position), near-equilateral, sliver.
        [Vec3::ZERO, Vec3::X, Vec3::Y],
        [
            Vec3::ZERO,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(1.0, 0.1, 0.0),
        ],
        [
            Vec3::new(1.0, 0.1, 0.0),
            Vec3::ZERO,
            Vec3::new(2.0, 0.0, 0.0),
        ],
        [
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(1.0, 0.1, 0.0),
            Vec3::ZERO,
        ],
        [Vec3::ZERO, Vec3::X, Vec3::new(0.5, 0.866, 0.01)],
        [
            Vec3::ZERO,
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1e3, 1e-2, 3.0),
        ],
    ];
    for p in triangles {
        let angles = corner_angles(p);
        for k in 0..3 {
            let e1 = (p[(k + 1) % 3] - p[k]).as_dvec3();
            let e2 = (p[(k + 2) % 3] - p[k]).as_dvec3();
            let exact = e1.cross(e2).length().atan2(e1.dot(e2));
            let error = (f64::from(angles[k]) - exact).abs() / exact;
            assert!(
                error < CORNER_ANGLE_RELATIVE_ERROR,
                "{p:?} corner {k}: {} vs {exact} (relative error {error:e})",
                angles[k]
            );
        }
    }
}

#[test]
fn nan_and_missing_data_never_give_nan() {
    let mut mesh = mesh_with_degenerate_triangles();
    mesh.positions[1] = Vec3::NAN;
    mesh.normals[2] = Vec3::ZERO;
    mesh.uvs[5] = Vec2::new(f32::INFINITY, 0.0);
    mesh.uvs.truncate(6);
    mesh.indices.extend([0, 1, 99]);
    compute_seed(&mut mesh);
    assert_eq!(mesh.tangents.len(), 7);
    assert!(mesh.tangents.iter().all(|t| t.is_finite()));
    assert!(
        compute(&mut mesh, TangentMethod::Mikktspace).is_err(),
        "bad streams rejected"
    );
    mesh.uvs.push(Vec2::ZERO);
    mesh.indices.truncate(9);
    assert!(compute(&mut mesh, TangentMethod::Mikktspace).is_ok());
    assert!(mesh.tangents.iter().all(|t| t.is_finite()));
}

#[test]
fn orthonormal_basis_is_right_handed_everywhere() {
    let mut normals = vec![Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
    for i in 0..200 {
        let a = i as f32 * 0.731;
        normals.push(Vec3::new(a.sin(), (a * 1.7).cos(), (a * 0.3).sin() - 0.5).normalize());
    }
    normals.push(Vec3::new(1e-20, 0.0, -1.0).normalize());
    for n in normals {
        let (t, b) = orthonormal_basis(n);
        assert!(
            (t.length() - 1.0).abs() < 1e-5 && (b.length() - 1.0).abs() < 1e-5,
            "{n}"
        );
        assert!(
            t.dot(n).abs() < 1e-5 && b.dot(n).abs() < 1e-5 && t.dot(b).abs() < 1e-5,
            "{n}"
        );
        assert!(t.cross(b).dot(n) > 0.9999, "{n}");
    }
    for bad in [Vec3::ZERO, Vec3::NAN, Vec3::INFINITY] {
        assert_eq!(fallback_tangent(bad), Vec3::X.extend(1.0));
    }
}

/// A mesh from explicit vertices (position, normal, uv) and triangles.
fn mesh_of(name: &str, vertices: &[(Vec3, Vec3, Vec2)], indices: Vec<u32>) -> MeshData {
    MeshData {
        name: name.to_owned(),
        positions: vertices.iter().map(|v| v.0).collect(),
        normals: vertices.iter().map(|v| v.1.normalize_or_zero()).collect(),
        uvs: vertices.iter().map(|v| v.2).collect(),
        has_uvs: true,
        indices,
        ..MeshData::default()
    }
}

/// The tangent-stress cube, generated (the corpus's `cube.obj` in kind):
/// six faces of a unit cube, each a fan of four triangles around its
/// centre, with corner normals smoothed along the diagonals (so the faces
/// meet at UV seams with shared positions and normals). The four side
/// faces are mapped onto the unit square, the +x face mirrored (u runs
/// backwards: opposite handedness); the top and bottom faces have zero UV
/// area (every vertex at one UV), so no tangent can be derived there.
fn seam_cube() -> MeshData {
    let mut vertices = Vec::new();
    let mut indices = Vec::new();
    // (outward normal, the face's up direction, mapped, mirrored)
    let faces = [
        (Vec3::X, Vec3::Y, true, true),
        (-Vec3::X, Vec3::Y, true, false),
        (Vec3::Z, Vec3::Y, true, false),
        (-Vec3::Z, Vec3::Y, true, false),
        (Vec3::Y, -Vec3::Z, false, false),
        (-Vec3::Y, Vec3::Z, false, false),
    ];
    for (normal, up, mapped, mirrored) in faces {
        let right = up.cross(normal);
        let base = vertices.len() as u32;
        for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            let position = (normal + right * a + up * b) * 0.5;
            let u = if mirrored {
                0.5 - 0.5 * a
            } else {
                0.5 + 0.5 * a
            };
            let uv = if mapped {
                Vec2::new(u, 0.5 - 0.5 * b)
            } else {
                Vec2::splat(0.5)
            };
            vertices.push((position, position, uv));
        }
        vertices.push((normal * 0.5, normal, Vec2::splat(0.5)));
        for k in 0..4 {
            indices.extend([base + k, base + (k + 1) % 4, base + 4]);
        }
    }
    mesh_of("seam cube", &vertices, indices)
}

/// A cone with a pole (the corpus's `doomcone.obj` in kind): `segments`
/// side triangles meeting at one apex vertex whose UV is the top edge's
/// (every side triangle shares it), a base fan around a centre vertex, and
/// degenerate triangles: one with two equal corners, one with three
/// collinear corners, and one with a zero-length normal.
fn pole_cone(segments: u32) -> MeshData {
    let mut vertices = vec![(Vec3::Y, Vec3::Y, Vec2::new(0.5, 0.0))];
    let mut indices = Vec::new();
    for i in 0..=segments {
        let angle = i as f32 / segments as f32 * std::f32::consts::TAU;
        let (sin, cos) = angle.sin_cos();
        let rim = Vec3::new(sin, -1.0, cos);
        let side_normal = Vec3::new(sin, 0.5, cos);
        vertices.push((rim, side_normal, Vec2::new(i as f32 / segments as f32, 1.0)));
    }
    for i in 0..segments {
        indices.extend([0, 1 + i, 2 + i]);
    }
    let centre = vertices.len() as u32;
    vertices.push((-Vec3::Y, -Vec3::Y, Vec2::splat(0.5)));
    let rim = vertices.len() as u32;
    for i in 0..segments {
        let angle = i as f32 / segments as f32 * std::f32::consts::TAU;
        let (sin, cos) = angle.sin_cos();
        vertices.push((
            Vec3::new(sin, -1.0, cos),
            -Vec3::Y,
            Vec2::new(0.5 + 0.5 * sin, 0.5 + 0.5 * cos),
        ));
    }
    for i in 0..segments {
        indices.extend([centre, rim + (i + 1) % segments, rim + i]);
    }
    // Degenerate triangles.
    let d = vertices.len() as u32;
    vertices.push((Vec3::ZERO, Vec3::X, Vec2::ZERO));
    vertices.push((Vec3::ZERO, Vec3::X, Vec2::X));
    vertices.push((Vec3::X, Vec3::X, Vec2::Y));
    vertices.push((Vec3::splat(2.0), Vec3::ZERO, Vec2::ONE));
    indices.extend([d, d + 1, d + 2]); // two equal positions
    indices.extend([d, d + 2, d + 3]); // collinear, zero normal at one corner
    indices.extend([d + 3, d + 3, d + 3]); // one vertex thrice
    mesh_of("pole cone", &vertices, indices)
}

/// Mean angle, in degrees, between the seed's and MikkTSpace's tangents of
/// the vertices neither method flagged, and how many such vertices there are.
fn seed_vs_mikktspace(mesh: &mut MeshData) -> std::result::Result<(f32, usize), RendererError> {
    compute(mesh, TangentMethod::Seed)?;
    let (seed, seed_flags) = (mesh.tangents.clone(), mesh.tangent_flags.clone());
    compute(mesh, TangentMethod::Mikktspace)?;
    let both: Vec<usize> = (0..mesh.vertex_count())
        .filter(|&i| !seed_flags[i] && !mesh.tangent_flags[i])
        .collect();
    let sum: f32 = both
        .iter()
        .map(|&i| angle_deg(seed[i].truncate(), mesh.tangents[i].truncate()))
        .sum();
    Ok((sum / both.len().max(1) as f32, both.len()))
}

#[test]
fn seed_matches_mikktspace_on_a_seam_cube() -> TestResult {
    let mut cube = seam_cube();
    assert_eq!(cube.triangle_count(), 24);
    let (mean, count) = seed_vs_mikktspace(&mut cube)?;
    println!("seam cube: seed vs MikkTSpace mean {mean:.5}° over {count} vertices");
    // The top and bottom faces have zero UV area, so their vertices have no
    // tangent of their own: every vertex MikkTSpace flags is flagged by the
    // seed too, and the 20 side vertices are compared.
    let mikktspace = (cube.tangents.clone(), cube.tangent_flags.clone());
    compute(&mut cube, TangentMethod::Seed)?;
    for (i, flag) in mikktspace.1.iter().enumerate() {
        assert!(
            !flag || cube.tangent_flags[i],
            "vertex {i}: flagged by MikkTSpace only"
        );
    }
    assert_eq!(count, 20, "side vertices compared");
    assert!(
        mean < 1.0,
        "mean difference {mean}° between seed and MikkTSpace"
    );
    // The mirrored +x face (vertices 0..5) has the opposite handedness of
    // the others, in both methods.
    for i in 0..20 {
        let want = if i < 5 { 1.0 } else { -1.0 };
        assert_eq!(cube.tangents[i].w, want, "seed handedness of vertex {i}");
        assert_eq!(
            mikktspace.0[i].w, want,
            "MikkTSpace handedness of vertex {i}"
        );
    }
    Ok(())
}

#[test]
fn stress_meshes_never_give_nan() -> TestResult {
    for mut mesh in [seam_cube(), pole_cone(16), pole_cone(3)] {
        let name = mesh.name.clone();
        let (mean, count) = seed_vs_mikktspace(&mut mesh)?;
        println!(
            "{name}: {} verts, seed vs MikkTSpace mean {mean:.3}° over {count}, {} flagged",
            mesh.vertex_count(),
            mesh.flagged_tangent_count()
        );
        for method in TangentMethod::ALL {
            compute(&mut mesh, method)?;
            for (i, t) in mesh.tangents.iter().enumerate() {
                assert!(
                    t.is_finite() && t.w.abs() == 1.0,
                    "{name}, {}: vertex {i} has tangent {t}",
                    method.name()
                );
            }
            assert_eq!(mesh.tangents.len(), mesh.vertex_count(), "{name}");
        }
        assert!(
            mesh.flagged_tangent_count() > 0,
            "{name}: its degenerate vertices were not flagged"
        );
    }
    Ok(())
}

#[test]
fn csv_has_header_and_one_row_per_vertex() -> TestResult {
    let mesh = primitives::mirrored_uv_quad_pair(1.0);
    let mut out = Vec::new();
    write_csv(&mesh, &mut out)?;
    let text = String::from_utf8(out)?;
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.first(), Some(&"index,tx,ty,tz,w,flag"));
    assert_eq!(lines.len(), mesh.vertex_count() + 1);
    for (i, line) in lines[1..].iter().enumerate() {
        let cols: Vec<&str> = line.split(',').collect();
        assert_eq!(cols.len(), 6, "row {i}: {line}");
        assert_eq!(cols[0].parse::<usize>()?, i);
        let t = mesh.tangents[i];
        let parsed: Vec<f32> = cols[1..5]
            .iter()
            .map(|c| c.parse())
            .collect::<Result<_, _>>()?;
        assert_eq!(parsed, t.to_array().to_vec(), "row {i} round-trips");
        assert_eq!(cols[5], if mesh.tangent_flags[i] { "1" } else { "0" });
    }
    Ok(())
}

#[test]
fn method_names_parse() -> TestResult {
    for method in TangentMethod::ALL {
        assert_eq!(method.name().parse::<TangentMethod>()?, method);
    }
    assert!("lengyel".parse::<TangentMethod>().is_err());
    Ok(())
}

/// Triangle 0-1-2 with all three UVs equal (no UV gradient), beside a
/// well-mapped triangle 3-4-5 that shares no vertex with it.
fn equal_uv_mesh(normal: Vec3) -> MeshData {
    let positions = vec![
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(3.0, 0.0, 0.0),
        Vec3::new(2.0, 1.0, 0.0),
    ];
    let uvs = vec![
        Vec2::splat(0.5),
        Vec2::splat(0.5),
        Vec2::splat(0.5),
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(0.0, 1.0),
    ];
    MeshData {
        name: "equal-uv".into(),
        positions,
        normals: vec![normal.normalize(); 6],
        uvs,
        has_uvs: true,
        indices: vec![0, 1, 2, 3, 4, 5],
        ..MeshData::default()
    }
}

#[test]
fn equal_uv_triangle_gets_a_flagged_stable_frame() -> TestResult {
    let n = Vec3::Z;
    for method in TangentMethod::ALL {
        let mut mesh = equal_uv_mesh(n);
        compute(&mut mesh, method)?;
        for (i, t) in mesh.tangents.iter().enumerate() {
            assert!(
                t.is_finite() && t.w.abs() == 1.0,
                "{method}: vertex {i}: {t}"
            );
            assert!(
                (t.truncate().length() - 1.0).abs() < 1e-6,
                "{method}: vertex {i}"
            );
            assert!(t.truncate().dot(n).abs() < 1e-6, "{method}: vertex {i}");
        }
        // The mapped triangle has its tangent +u = +x and is not flagged.
        for i in 3..6 {
            assert!(!mesh.tangent_flags[i], "{method}: vertex {i} flagged");
            assert!(
                angle_deg(mesh.tangents[i].truncate(), Vec3::X) < 1e-3,
                "{method}"
            );
        }
        // The equal-UV triangle: flagged, with the documented fallback frame.
        for i in 0..3 {
            assert!(mesh.tangent_flags[i], "{method}: vertex {i} not flagged");
            assert_eq!(
                mesh.tangents[i],
                fallback_tangent(n),
                "{method}: vertex {i}"
            );
        }
        // Stable: the same input gives bit-identical output, and a normal
        // tilted by 0.01° moves the fallback tangent by no more than about
        // that much (the fallback basis is continuous away from n.z = 0).
        let mut again = equal_uv_mesh(n);
        compute(&mut again, method)?;
        assert_eq!(again.tangents, mesh.tangents, "{method}: not deterministic");
        let tilted = Vec3::new(1.7e-4, 0.0, 1.0);
        let mut moved = equal_uv_mesh(tilted);
        compute(&mut moved, method)?;
        for i in 0..3 {
            let d = angle_deg(moved.tangents[i].truncate(), mesh.tangents[i].truncate());
            assert!(d < 0.05, "{method}: vertex {i} moved {d}° for a 0.01° tilt");
        }
    }
    Ok(())
}
