//! Tangents against analytic frames, handedness, degenerate input, MikkTSpace
//! on the tangent-stress corpus, and the CSV format.

use std::path::PathBuf;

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

/// The tangent-stress corpus folder (`UBERSHADE_CORPUS` or `../shared/testdata`).
fn stress_dir() -> PathBuf {
    std::env::var_os("UBERSHADE_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/testdata"))
        .join("meshes/tangent-stress")
}

/// Loads an OBJ as one single-index mesh (the loader module is not used here).
fn load_obj(path: &std::path::Path) -> std::result::Result<MeshData, Box<dyn std::error::Error>> {
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let (models, _) = tobj::load_obj(path, &options)?;
    let mut mesh = MeshData {
        name: path.display().to_string(),
        has_uvs: true,
        ..MeshData::default()
    };
    for model in models {
        let m = model.mesh;
        let base = mesh.positions.len() as u32;
        let count = m.positions.len() / 3;
        for i in 0..count {
            let at3 = |v: &[f32]| Vec3::from_slice(v.get(3 * i..3 * i + 3).unwrap_or(&[0.0; 3]));
            mesh.positions.push(at3(&m.positions));
            mesh.normals.push(at3(&m.normals));
            mesh.uvs.push(Vec2::from_slice(
                m.texcoords.get(2 * i..2 * i + 2).unwrap_or(&[0.0; 2]),
            ));
        }
        mesh.indices.extend(m.indices.iter().map(|i| i + base));
    }
    Ok(mesh)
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
fn seed_matches_mikktspace_on_stress_cube() -> TestResult {
    let mut cube = load_obj(&stress_dir().join("cube.obj"))?;
    assert_eq!(cube.triangle_count(), 24);
    let (mean, count) = seed_vs_mikktspace(&mut cube)?;
    println!("cube.obj: seed vs MikkTSpace mean {mean:.5}° over {count} vertices");
    // The top and bottom faces have zero UV area, so their vertices have no
    // tangent of their own. MikkTSpace welds the bottom face's corners to
    // side-face twins with equal position, normal and UV and lends them the
    // twins' tangents; the seed's per-vertex method flags them. So: every
    // vertex MikkTSpace flags is flagged by the seed too, and the 20 side
    // vertices are compared.
    let mikktspace_flags = cube.tangent_flags.clone();
    compute(&mut cube, TangentMethod::Seed)?;
    for (i, flag) in mikktspace_flags.iter().enumerate() {
        assert!(
            !flag || cube.tangent_flags[i],
            "vertex {i}: flagged by MikkTSpace only"
        );
    }
    assert_eq!(count, 20);
    assert!(mean < 1.0, "mean difference {mean}°");
    Ok(())
}

#[test]
fn stress_meshes_never_give_nan() -> TestResult {
    for name in [
        "doomcone.obj",
        "doomcone_smooth.obj",
        "rancid_geometry.obj",
        "obliterated.obj",
    ] {
        let mut mesh = load_obj(&stress_dir().join(name))?;
        let (mean, count) = seed_vs_mikktspace(&mut mesh)?;
        println!(
            "{name}: {} verts, seed vs MikkTSpace mean {mean:.3}° over {count}, {} flagged",
            mesh.vertex_count(),
            mesh.flagged_tangent_count()
        );
        for method in TangentMethod::ALL {
            compute(&mut mesh, method)?;
            assert!(
                mesh.tangents
                    .iter()
                    .all(|t| t.is_finite() && t.w.abs() == 1.0),
                "{name}"
            );
        }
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
