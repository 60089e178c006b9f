//! Per-vertex tangent frames (DESIGN.md §3.5): the seed's method
//! ([`compute_seed`]), MikkTSpace as the reference ([`compute_mikktspace`],
//! via `bevy_mikktspace`), the stable fallback frame for vertices without a
//! usable tangent, and the CSV dump behind `ubershade tangents`.
//!
//! # Conventions
//! - `T` follows increasing `u`, `B` follows increasing `v` of the mesh's own
//!   texture coordinates, and `w = sign(dot(cross(N, T), B))`, with `w = +1`
//!   when that dot is 0. The renderer rebuilds `B = w · cross(N, T)`.
//! - The project's UVs use the image convention (texture row 0 at `v = 0`, `v`
//!   growing downward, see [`crate::primitives`]). With that convention a
//!   texture that reads the right way round seen from outside gives
//!   `w = −1`; mirrored UV regions give `w = +1`. This is a property of the
//!   formula above, not a bug: the sign only says which way `v` runs.
//! - A vertex is *flagged* ([`MeshData::tangent_flags`]) when it had no usable
//!   tangent: no non-degenerate triangle with a UV gradient touched it, its
//!   accumulated tangent cancelled out or ran parallel to `N`, or its normal is
//!   unusable. It gets [`fallback_tangent`] with `w = +1`.
//!   Nothing here ever writes NaN or Inf.

#[cfg(test)]
#[path = "tests/tangents_corpus.rs"]
mod corpus_compare;
mod mikktspace;
#[cfg(test)]
#[path = "tests/tangents.rs"]
mod tests;

use glam::{Vec2, Vec3, Vec4};

use crate::error::{RendererError, Result};
use crate::scene::MeshData;

pub use mikktspace::compute_mikktspace;

/// Relative threshold below which a triangle counts as having zero area
/// (`|e1 × e2| ≤ ε |e1| |e2|`) or zero UV area (same test on the UV deltas).
/// At `1e-6` the sine of the triangle's sharpest angle is below f32 noise.
const DEGENERATE_SINE: f32 = 1e-6;

/// A vertex whose accumulated tangent keeps less than this fraction of its
/// total weight after Gram-Schmidt counts as "no usable tangent": the
/// contributions cancelled (e.g. UVs folded over) or ran along `N`.
const MIN_TANGENT_COHERENCE: f32 = 1e-3;

/// How per-vertex tangents are computed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum TangentMethod {
    /// The seed's method, [`compute_seed`] (cli name `seed`).
    #[default]
    Seed,
    /// MikkTSpace, [`compute_mikktspace`] (cli name `mikktspace`).
    Mikktspace,
}

impl TangentMethod {
    /// Every method, in cli order.
    pub const ALL: [TangentMethod; 2] = [TangentMethod::Seed, TangentMethod::Mikktspace];

    /// The name the command line uses (`seed`, `mikktspace`).
    pub fn name(self) -> &'static str {
        match self {
            TangentMethod::Seed => "seed",
            TangentMethod::Mikktspace => "mikktspace",
        }
    }
}

impl std::fmt::Display for TangentMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for TangentMethod {
    type Err = RendererError;

    fn from_str(s: &str) -> Result<Self> {
        TangentMethod::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                RendererError::InvalidParameter(format!(
                    "tangent method '{s}' (expected seed or mikktspace)"
                ))
            })
    }
}

/// Computes `mesh.tangents` and `mesh.tangent_flags` with `method`.
///
/// Fails, naming the mesh, when its vertex streams disagree in length or an
/// index is out of range; the mesh is left untouched then.
pub fn compute(mesh: &mut MeshData, method: TangentMethod) -> Result<()> {
    validate(mesh)?;
    match method {
        TangentMethod::Seed => {
            compute_seed(mesh);
            Ok(())
        }
        TangentMethod::Mikktspace => compute_mikktspace(mesh),
    }
}

/// Checks the [`MeshData`] invariants the tangent code relies on.
fn validate(mesh: &MeshData) -> Result<()> {
    let n = mesh.vertex_count();
    let fail =
        |what: String| RendererError::InvalidParameter(format!("mesh '{}': {what}", mesh.name));
    if mesh.normals.len() != n || mesh.uvs.len() != n {
        return Err(fail(format!(
            "{} normals and {} uvs for {n} vertices",
            mesh.normals.len(),
            mesh.uvs.len()
        )));
    }
    if let Some(bad) = mesh.indices.iter().find(|&&i| i as usize >= n) {
        return Err(fail(format!("index {bad} out of range for {n} vertices")));
    }
    Ok(())
}

/// The seed's tangents (DESIGN.md §3.5), filling `mesh.tangents` and
/// `mesh.tangent_flags`.
///
/// For each triangle, `T = ∂P/∂u` and `B = ∂P/∂v` follow from its position
/// and UV deltas (Lengyel 2001). Triangles with zero area, zero UV area or
/// non-finite data are skipped, as are triangles with an index out of range.
/// At each corner, the face's T and B are projected onto the vertex's tangent
/// plane, normalized and accumulated weighted by the corner angle (the
/// weighting MikkTSpace uses, so a vertex's result does not depend on how its
/// neighbourhood is tessellated or on UV scale). Per vertex, T is then
/// Gram-Schmidt orthogonalized against N and normalized, and
/// `w = sign(dot(cross(N, T), B))`. Vertices without a usable tangent get
/// [`fallback_tangent`] and a flag.
///
/// One refinement: sums are kept apart by UV orientation (the sign of the
/// UV area), so where mirrored and unmirrored triangles share a vertex (a
/// welded mirror seam) their tangents do not cancel: the vertex takes the
/// orientation with the most corner angle at it. MikkTSpace, which works per
/// corner, keeps both; [`compute_mikktspace`] then keeps its first corner.
///
/// Vertices are not welded: a mesh that repeats bit-identical vertices per
/// face gets per-face tangents at them (MikkTSpace welds such vertices
/// first). An OBJ read with tobj's `single_index` already shares one vertex
/// between faces that use the same position, normal and UV indices.
///
/// Never panics and never writes NaN: missing or non-finite normals or UVs
/// count as unusable data.
pub fn compute_seed(mesh: &mut MeshData) {
    let n = mesh.vertex_count();
    let normals: Vec<Vec3> = (0..n).map(|i| unit_normal(mesh, i)).collect();
    let uvs: Vec<Vec2> = (0..n)
        .map(|i| mesh.uvs.get(i).copied().unwrap_or(Vec2::ZERO))
        .collect();
    // Per vertex and UV orientation (0: positive UV area, 1: negative).
    let mut own = vec![[Sums::default(); 2]; n];

    for tri in mesh.indices.chunks_exact(3) {
        let v = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
        if v.iter().any(|&i| i >= n) {
            continue;
        }
        let p = v.map(|i| mesh.positions[i]);
        let Some((t_face, b_face, mirrored)) = triangle_gradients(p, v.map(|i| uvs[i])) else {
            continue;
        };
        let angles = corner_angles(p);
        for k in 0..3 {
            let i = v[k];
            let angle = angles[k];
            if !(angle.is_finite() && angle > 0.0) {
                continue;
            }
            let nv = normals[i];
            let sums = &mut own[i][usize::from(mirrored)];
            sums.t += (t_face - nv * nv.dot(t_face)).normalize_or_zero() * angle;
            sums.b += (b_face - nv * nv.dot(b_face)).normalize_or_zero() * angle;
            sums.weight += angle;
        }
    }

    mesh.tangents = Vec::with_capacity(n);
    mesh.tangent_flags = Vec::with_capacity(n);
    for (i, sums) in own.iter().enumerate() {
        let side = usize::from(sums[1].weight > sums[0].weight);
        let frame = finish_vertex(normals[i], &sums[side]);
        mesh.tangent_flags.push(frame.is_none());
        mesh.tangents
            .push(frame.unwrap_or_else(|| fallback_tangent(normals[i])));
    }
}

/// Angle-weighted sums of unit tangents and bitangents at one vertex.
#[derive(Clone, Copy, Default)]
struct Sums {
    t: Vec3,
    b: Vec3,
    weight: f32,
}

/// The unit normal of vertex `i`, or zero when it is missing or unusable.
fn unit_normal(mesh: &MeshData, i: usize) -> Vec3 {
    let n = mesh.normals.get(i).copied().unwrap_or(Vec3::ZERO);
    if n.is_finite() {
        n.normalize_or_zero()
    } else {
        Vec3::ZERO
    }
}

/// `(∂P/∂u, ∂P/∂v, mirrored)` of one triangle, where `mirrored` means a
/// negative UV area, or `None` when it has (near) zero area, (near) zero UV
/// area, or non-finite data.
fn triangle_gradients(p: [Vec3; 3], uv: [Vec2; 3]) -> Option<(Vec3, Vec3, bool)> {
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let (d1, d2) = (uv[1] - uv[0], uv[2] - uv[0]);
    let area2 = e1.cross(e2).length();
    let det = d1.perp_dot(d2);
    // Both tests are false for NaN, so non-finite triangles are skipped too.
    let has_area = area2 > DEGENERATE_SINE * e1.length() * e2.length();
    let has_uv_area = det.abs() > DEGENERATE_SINE * d1.length() * d2.length();
    if !(has_area && has_uv_area) {
        return None;
    }
    // e1 = T d1.x + B d1.y and e2 = T d2.x + B d2.y, solved for T and B.
    let r = 1.0 / det;
    let t = (e1 * d2.y - e2 * d1.y) * r;
    let b = (e2 * d1.x - e1 * d2.x) * r;
    (t.is_finite() && b.is_finite()).then_some((t, b, det < 0.0))
}

/// The interior angle at each corner of triangle `p`, in radians.
///
/// The two corners beside the longest edge get `atan2(|e1 × e2|, e1 · e2)`,
/// accurate at any angle. The corner opposite the longest edge has the
/// largest angle (at least 60°) and gets `π` minus the other two: at such an
/// angle the subtraction stays within a few ulp of what `atan2` gives, and it
/// saves a third `atan2`, the costliest step of [`compute_seed`].
fn corner_angles(p: [Vec3; 3]) -> [f32; 3] {
    let opposite = [0, 1, 2].map(|k| (p[(k + 2) % 3] - p[(k + 1) % 3]).length_squared());
    let widest = if opposite[0] >= opposite[1] && opposite[0] >= opposite[2] {
        0
    } else if opposite[1] >= opposite[2] {
        1
    } else {
        2
    };
    let mut angles = [0.0; 3];
    let mut others = 0.0;
    for k in (0..3).filter(|&k| k != widest) {
        let e1 = p[(k + 1) % 3] - p[k];
        let e2 = p[(k + 2) % 3] - p[k];
        angles[k] = e1.cross(e2).length().atan2(e1.dot(e2));
        others += angles[k];
    }
    angles[widest] = std::f32::consts::PI - others;
    angles
}

/// The final tangent of one vertex from its accumulated sums, or `None` when
/// it has no usable tangent.
fn finish_vertex(n: Vec3, sums: &Sums) -> Option<Vec4> {
    let t = sums.t - n * n.dot(sums.t);
    let len = t.length();
    // False for NaN, for a zero weight (nothing accumulated), and for a
    // tangent that cancelled out or ran along N.
    let coherent = sums.weight > 0.0 && len > MIN_TANGENT_COHERENCE * sums.weight;
    if n == Vec3::ZERO || !coherent {
        return None;
    }
    let t = t / len;
    if !t.is_finite() {
        return None;
    }
    let w = if n.cross(t).dot(sums.b) < 0.0 {
        -1.0
    } else {
        1.0
    };
    Some(t.extend(w))
}

/// A unit vector perpendicular to `n`, continuous except across `n.z = 0`'s
/// sign change, with `w = +1`: the frame of a vertex without a usable tangent.
/// A zero or non-finite `n` is treated as `+z`.
pub fn fallback_tangent(n: Vec3) -> Vec4 {
    orthonormal_basis(n).0.extend(1.0)
}

/// Two unit vectors `(t, b)` completing unit `n` to a right-handed
/// orthonormal basis (`cross(t, b) = n`), from Duff et al. 2017, "Building an
/// Orthonormal Basis, Revisited" (JCGT 6(1)): the branchless version with
/// `copysign`, exact for every unit `n` including `n = −z`.
///
/// `n` is normalized first; a zero or non-finite `n` is treated as `+z`.
pub fn orthonormal_basis(n: Vec3) -> (Vec3, Vec3) {
    let n = if n.is_finite() {
        n.try_normalize().unwrap_or(Vec3::Z)
    } else {
        Vec3::Z
    };
    let sign = 1.0_f32.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (
        Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        Vec3::new(b, sign + n.y * n.y * a, -n.y),
    )
}

/// Writes `mesh`'s tangents as CSV: the header `index,tx,ty,tz,w,flag`, then
/// one row per vertex in mesh order (`flag` is 1 for a fallback frame).
/// Floats are written shortest-round-trip, so they parse back to the same f32.
/// A vertex without a stored tangent is written as the fallback, flagged.
pub fn write_csv(mesh: &MeshData, out: &mut impl std::io::Write) -> std::io::Result<()> {
    writeln!(out, "index,tx,ty,tz,w,flag")?;
    for i in 0..mesh.vertex_count() {
        let (t, flag) = match mesh.tangents.get(i) {
            Some(t) => (*t, mesh.tangent_flags.get(i).copied().unwrap_or(false)),
            None => (fallback_tangent(unit_normal(mesh, i)), true),
        };
        writeln!(
            out,
            "{i},{},{},{},{},{}",
            t.x,
            t.y,
            t.z,
            t.w,
            u8::from(flag)
        )?;
    }
    Ok(())
}
