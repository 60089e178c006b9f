//! Tests of `builtin.rs`.

use glam::{Vec3, Vec4};

use super::*;

/// Ray–triangle hit distance (Möller–Trumbore), or `None`.
fn hit(origin: Vec3, dir: Vec3, [a, b, c]: [Vec3; 3]) -> Option<f32> {
    let (e1, e2) = (b - a, c - a);
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-9 {
        return None;
    }
    let s = origin - a;
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = dir.dot(q) / det;
    let t = e2.dot(q) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0).then_some(t)
}

/// The bench's overdraw scene: a ray through each pixel of a 32 × 18
/// grid of the 16:9 view crosses at least four surfaces (six by
/// design), counted by casting rays against every triangle.
#[test]
fn stacked_panels_has_depth_complexity_of_at_least_four() -> Result<()> {
    let scene = builtin_scene("stacked-panels")?;
    let aspect = 16.0 / 9.0;
    let inverse = (scene.camera.projection_matrix(aspect) * scene.camera.view_matrix()).inverse();
    let eye = scene.camera.eye();
    let triangles: Vec<[Vec3; 3]> = scene
        .objects
        .iter()
        .flat_map(|object| {
            let mesh = &scene.meshes[object.mesh];
            let world = |i: u32| {
                object
                    .transform
                    .transform_point3(mesh.positions[i as usize])
            };
            mesh.indices
                .chunks_exact(3)
                .map(move |t| [world(t[0]), world(t[1]), world(t[2])])
        })
        .collect();
    let (mut total, mut least, mut rays) = (0usize, usize::MAX, 0usize);
    for row in 0..18 {
        for column in 0..32 {
            let ndc_x = (column as f32 + 0.5) / 32.0 * 2.0 - 1.0;
            let ndc_y = 1.0 - (row as f32 + 0.5) / 18.0 * 2.0;
            // Reversed-Z: depth 0 is the far plane.
            let far = inverse * Vec4::new(ndc_x, ndc_y, 0.0, 1.0);
            let dir = (far.truncate() / far.w - eye).normalize();
            let layers = triangles
                .iter()
                .filter(|t| hit(eye, dir, **t).is_some())
                .count();
            total += layers;
            least = least.min(layers);
            rays += 1;
        }
    }
    let mean = total as f64 / rays as f64;
    assert!(
        least >= 4,
        "a pixel sees only {least} surfaces (mean {mean})"
    );
    assert!(mean >= 4.0, "mean depth complexity {mean}");
    Ok(())
}
