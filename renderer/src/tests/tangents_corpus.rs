//! The seed's tangents against MikkTSpace on every mesh of the shared corpus
//! (`meshes/tangent-stress` and `meshes/real`, issue 4 item 7), loaded with
//! the real loader ([`crate::loading::load_obj`]): the mean and max angular
//! difference per mesh (the table of `docs/accuracy-tangents.md`), the mean
//! ≤ 1° bound on the meshes with clean UVs, and no NaN anywhere. (The
//! equal-UV triangle, which needs no corpus, is in `tests/tangents.rs`.)
//!
//! The corpus folder is found by [`crate::testdata::corpus_dir_for`]:
//! when the variable is set and a mesh is missing the test fails; without
//! it a missing default folder is a skip with a note (a failure under
//! `UBERSHADE_REQUIRE_CORPUS=1`).

use std::path::{Path, PathBuf};

use glam::{Vec3, Vec4};

use super::{TangentMethod, compute};
use crate::loading::load_obj;
use crate::scene::MeshData;
use crate::testdata::corpus_dir_for;

type TestResult = std::result::Result<(), Box<dyn std::error::Error>>;

/// Angle between two vectors in degrees (atan2: accurate near 0°).
fn angle_deg(a: Vec3, b: Vec3) -> f32 {
    a.cross(b).length().atan2(a.dot(b)).to_degrees()
}

/// Seed vs MikkTSpace on one mesh file.
#[derive(Debug, Default)]
struct Comparison {
    vertices: usize,
    /// Vertices neither method flagged (the ones compared).
    compared: usize,
    seed_flagged: usize,
    mikktspace_flagged: usize,
    /// Sum and max of the angle between the two tangents, degrees.
    sum_deg: f64,
    max_deg: f32,
    /// Compared vertices whose handedness w differs.
    w_differs: usize,
    /// Non-finite tangents, or |w| ≠ 1, of either method.
    bad: usize,
}

impl Comparison {
    fn mean_deg(&self) -> f64 {
        self.sum_deg / self.compared.max(1) as f64
    }

    /// Adds one mesh: both methods on clones of `mesh`.
    fn add(&mut self, mesh: &MeshData) -> TestResult {
        let mut seed = mesh.clone();
        compute(&mut seed, TangentMethod::Seed)?;
        let mut mikk = mesh.clone();
        compute(&mut mikk, TangentMethod::Mikktspace)?;
        let ok = |t: &Vec4| t.is_finite() && t.w.abs() == 1.0;
        self.vertices += mesh.vertex_count();
        self.bad += seed.tangents.iter().filter(|t| !ok(t)).count();
        self.bad += mikk.tangents.iter().filter(|t| !ok(t)).count();
        self.bad += 2 * mesh.vertex_count() - seed.tangents.len() - mikk.tangents.len();
        self.seed_flagged += seed.flagged_tangent_count();
        self.mikktspace_flagged += mikk.flagged_tangent_count();
        for i in 0..mesh.vertex_count() {
            if seed.tangent_flags[i] || mikk.tangent_flags[i] {
                continue;
            }
            let (s, m) = (seed.tangents[i], mikk.tangents[i]);
            let a = angle_deg(s.truncate(), m.truncate());
            self.compared += 1;
            self.sum_deg += f64::from(a);
            self.max_deg = self.max_deg.max(a);
            self.w_differs += usize::from(s.w != m.w);
        }
        Ok(())
    }
}

/// Every mesh file of the two corpus folders, sorted by path.
fn corpus_meshes(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for sub in ["meshes/tangent-stress", "meshes/real"] {
        let Ok(entries) = std::fs::read_dir(dir.join(sub)) else {
            continue;
        };
        out.extend(
            entries
                .flatten()
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("obj"))),
        );
    }
    out.sort();
    out
}

/// Meshes with clean, unmirrored-per-vertex UVs where the two methods must
/// agree to a mean of 1° (issue 4): their only differences are the welding
/// of bit-identical vertices and rounding.
const MEAN_BOUND_MESHES: [&str; 3] = ["cube.obj", "doomcone_smooth.obj", "tangeract.obj"];
/// The bound on the mean difference, degrees.
const MEAN_BOUND_DEG: f64 = 1.0;

#[test]
fn seed_vs_mikktspace_on_the_corpus() -> TestResult {
    let Some(dir) = corpus_dir_for("seed_vs_mikktspace_on_the_corpus")? else {
        return Ok(());
    };
    let files = corpus_meshes(&dir);
    let names: Vec<String> = files
        .iter()
        .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    for want in MEAN_BOUND_MESHES.iter().chain(&["bunny.obj"]) {
        assert!(
            names.iter().any(|n| n == want),
            "{want} missing from {}",
            dir.display()
        );
    }
    println!(
        "| mesh | UVs | vertices | compared | flagged seed / mikktspace | mean ° | max ° | w differs |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---:|");
    for (path, name) in files.iter().zip(&names) {
        let model = load_obj(path)?;
        let mut c = Comparison::default();
        for mesh in &model.meshes {
            c.add(mesh)?;
        }
        let uvs = model.meshes.iter().filter(|m| m.has_uvs).count();
        println!(
            "| {name} | {uvs} of {} meshes | {} | {} | {} / {} | {:.3} | {:.2} | {} |",
            model.meshes.len(),
            c.vertices,
            c.compared,
            c.seed_flagged,
            c.mikktspace_flagged,
            c.mean_deg(),
            c.max_deg,
            c.w_differs
        );
        for w in &model.warnings {
            println!("    {name}: loader warning: {w}");
        }
        assert_eq!(c.bad, 0, "{name}: non-finite tangents or |w| ≠ 1");
        if MEAN_BOUND_MESHES.contains(&name.as_str()) {
            assert!(c.compared > 0, "{name}: no vertex compared");
            assert!(
                c.mean_deg() <= MEAN_BOUND_DEG,
                "{name}: mean difference {:.3}° > {MEAN_BOUND_DEG}°",
                c.mean_deg()
            );
        }
        if name == "bunny.obj" {
            // No UVs: every vertex has no tangent and gets the fallback.
            assert_eq!(c.seed_flagged, c.vertices, "bunny: seed flags every vertex");
        }
    }
    Ok(())
}
