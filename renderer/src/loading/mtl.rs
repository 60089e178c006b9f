//! MTL → [`Material`] mapping (DESIGN.md §3.3) and texture references.
//!
//! # Model choice, first match wins
//! 1. `aniso` > 0 (PBR extension) → anisotropic Ward.
//! 2. `Pr` present → Cook-Torrance with `m = Pr` clamped into its range.
//! 3. `illum` 0 or 1 → Lambertian; `illum` ≥ 2 → Blinn-Phong (the ray-traced
//!    parts of illum 3–10 are dropped).
//! 4. No `illum`: Blinn-Phong when `Ks` has a component > 0 and `Ns` is given,
//!    otherwise Lambertian.
//!
//! # Values
//! `Kd` → diffuse (and the unshaded colour), `Ks` → specular, as the linear
//! floats written (negative components are clamped to 0, non-finite ones keep
//! the default, both with a warning). `Ns` → exponent, clamped into
//! its range; `Ni` → Cook-Torrance `n`, clamped into its range.
//! Roughness `r` is `Pr`, or, without `Pr`, derived from `Ns` by the Beckmann ↔
//! Phong correspondence `r = sqrt(2 / (Ns + 2))` (Walter et al. 2007). It fills
//! `m` and `alpha` too, so switching the model in the editor keeps the look.
//! Anisotropic Ward uses the aspect mapping of Burley 2012 on `r` itself:
//! `aspect = sqrt(1 − 0.9·aniso)`, `alpha_x = r / aspect`, `alpha_y = r · aspect`,
//! both clamped into their range (ranges: the material-model table). `anisor` (rotation, in turns) can only be
//! honoured in quarter turns, since the tangent comes from the mesh UVs: an odd
//! number of quarter turns swaps `alpha_x` and `alpha_y`; other values are rounded
//! to the nearest quarter turn with a warning.
//!
//! # Textures
//! `map_Kd` → diffuse slot, `map_Ks` → specular slot, `map_Ns` → exponent slot
//! (scale stays 255), `map_Pr` → the `m` slot of a Cook-Torrance material. Bump,
//! normal, ambient and dissolve maps have no slot and are ignored. Texture
//! names lose their option flags ([`texture_file_name`]); see
//! [`TextureCache`] for how they are found.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::scene::{Material, MaterialModel, Param, TextureId, TextureImage};

use super::paths::{Resolved, resolve_inside, texture_candidates};
use super::texture::{TextureLimits, load_texture};

/// Option flags of MTL texture statements and how many arguments each takes
/// (`(min, max)`; numeric arguments beyond `min` are taken while they parse).
fn option_arity(flag: &str) -> Option<(usize, usize)> {
    Some(match flag {
        "-blendu" | "-blendv" | "-bm" | "-boost" | "-cc" | "-clamp" | "-imfchan" | "-texres"
        | "-type" | "-colorspace" => (1, 1),
        "-mm" => (2, 2),
        "-o" | "-s" | "-t" => (1, 3),
        _ => return None,
    })
}

/// Splits off the first whitespace-separated token: `(token, rest)`.
fn next_token(s: &str) -> Option<(&str, &str)> {
    let s = s.trim_start();
    if s.is_empty() {
        return None;
    }
    let end = s.find(char::is_whitespace).unwrap_or(s.len());
    Some((&s[..end], &s[end..]))
}

/// The file name of an MTL texture statement: option flags before it (`-bm 0.5`,
/// `-s 1 1 1`, `-clamp on`, unknown `-flag value`) and known flags after it are
/// removed; inner spaces of the name are kept.
pub fn texture_file_name(raw: &str) -> &str {
    let mut rest = raw.trim();
    while let Some((token, after)) = next_token(rest) {
        let is_flag = token.len() > 1
            && token.starts_with('-')
            && token[1..].starts_with(|c: char| c.is_ascii_alphabetic());
        if !is_flag {
            break;
        }
        let (min, max) = option_arity(token).unwrap_or((0, 1));
        let mut remaining = after;
        for taken in 0..max {
            let Some((arg, next)) = next_token(remaining) else {
                break;
            };
            let numeric = arg.parse::<f32>().is_ok();
            let switch = matches!(arg, "on" | "off");
            // Required arguments are taken as they are; optional ones only when numeric
            // (or on/off for unknown flags), so a name right after a flag is never eaten.
            if taken >= min && !(numeric || (option_arity(token).is_none() && switch)) {
                break;
            }
            remaining = next;
        }
        rest = remaining.trim_start();
    }
    // A known flag after the name (`bump.jpg -bm 1.5`) ends it.
    let mut end = rest.len();
    let mut offset = 0;
    let mut first = true;
    while let Some((token, after)) = next_token(&rest[offset..]) {
        let start = rest.len() - after.len() - token.len();
        if !first && option_arity(token).is_some() {
            end = start;
            break;
        }
        first = false;
        offset = rest.len() - after.len();
    }
    rest[..end].trim()
}

/// How many numbers tobj reads after a colour key (`Kd r g b`).
const COLOUR_COMPONENTS: usize = 3;

/// Drops the MTL statements tobj cannot take: a colour key (`Ka Kd Ks Ke`)
/// without three numbers (tobj 4.0.5 panics on `Kd 1 2`, found by fuzzing),
/// a scalar key (`Ns Ni d`) without a number, a texture key without a name
/// (either would fail the whole library). Returns the text to parse and one
/// repair per dropped line (line number and statement).
pub(super) fn drop_malformed_statements(text: &str) -> (String, Vec<String>) {
    let numbers_at_start = |tokens: &[&str], n: usize| {
        tokens.len() >= n && tokens[..n].iter().all(|t| t.parse::<f32>().is_ok())
    };
    let mut kept = String::with_capacity(text.len());
    let mut repairs = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let tokens: Vec<&str> = line.split_whitespace().collect();
        let malformed = match tokens.first().copied() {
            Some("Ka" | "Kd" | "Ks" | "Ke") => !numbers_at_start(&tokens[1..], COLOUR_COMPONENTS),
            Some("Ns" | "Ni" | "d") => !numbers_at_start(&tokens[1..], 1),
            Some(
                "map_Ka" | "map_Kd" | "map_Ks" | "map_Bump" | "map_bump" | "map_Ns" | "map_ns"
                | "map_NS" | "bump" | "map_d",
            ) => tokens.len() < 2,
            _ => false,
        };
        if malformed {
            let shown: String = line.trim().chars().take(60).collect();
            repairs.push(format!(
                "line {}: malformed statement '{shown}'; ignored",
                number + 1
            ));
        } else {
            kept.push_str(line);
            kept.push('\n');
        }
    }
    (kept, repairs)
}

/// Decoded textures of one model, deduplicated by resolved path.
pub(super) struct TextureCache {
    obj_dir: PathBuf,
    limits: TextureLimits,
    pub(super) textures: Vec<TextureImage>,
    by_path: HashMap<PathBuf, Option<TextureId>>,
    /// Names already reported as not found, so each is warned about once.
    missing: std::collections::HashSet<String>,
}

impl TextureCache {
    pub(super) fn new(obj_dir: &Path, limits: TextureLimits) -> Self {
        TextureCache {
            obj_dir: obj_dir.to_path_buf(),
            limits,
            textures: Vec::new(),
            by_path: HashMap::new(),
            missing: Default::default(),
        }
    }

    /// Resolves and decodes the texture a statement names; a failure is pushed
    /// to `warnings` (naming the MTL file, the material, the statement and the
    /// cause; once per texture) and leaves the slot empty. `material` is the
    /// `"<mtl>: material '<name>'"` label.
    fn get(
        &mut self,
        raw: &str,
        what: &str,
        mtl: &Path,
        material: &str,
        warnings: &mut Vec<String>,
    ) -> Option<TextureId> {
        let name = texture_file_name(raw);
        let label = format!("{material}: {what} '{name}'");
        if name.is_empty() {
            warnings.push(format!("{label}: no file name"));
            return None;
        }
        let mtl_dir = mtl.parent().unwrap_or(Path::new(""));
        let candidates = texture_candidates(name, &self.obj_dir, mtl_dir);
        let path = match resolve_inside(&candidates, &self.obj_dir) {
            Resolved::File(path) => path,
            outcome => {
                if !self.missing.insert(name.to_owned()) {
                    return None;
                }
                let cause = match outcome {
                    Resolved::Refused(reasons) => format!("refused ({})", reasons.join("; ")),
                    _ => {
                        let tried: Vec<String> =
                            candidates.iter().map(|p| p.display().to_string()).collect();
                        format!("texture not found (tried {})", tried.join(", "))
                    }
                };
                warnings.push(format!("{label}: {cause}"));
                return None;
            }
        };
        if let Some(known) = self.by_path.get(&path) {
            return *known;
        }
        let id = match load_texture(&path, &self.limits, warnings) {
            Ok(image) => {
                self.textures.push(image);
                Some(self.textures.len() - 1)
            }
            Err(e) => {
                warnings.push(format!("{label}: cannot load {e}"));
                None
            }
        };
        self.by_path.insert(path, id);
        id
    }
}

/// A finite number from the first token of an `unknown_param` value.
fn param(src: &tobj::Material, key: &str, label: &str, warnings: &mut Vec<String>) -> Option<f32> {
    let raw = src.unknown_param.get(key)?;
    match raw.split_whitespace().next().map(str::parse::<f32>) {
        Some(Ok(v)) if v.is_finite() => Some(v),
        _ => {
            warnings.push(format!(
                "{label}: {key} '{raw}' is not a finite number; ignored"
            ));
            None
        }
    }
}

fn colour(
    value: Option<[f32; 3]>,
    default: [f32; 3],
    key: &str,
    label: &str,
    warnings: &mut Vec<String>,
) -> [f32; 3] {
    let Some(value) = value else {
        return default;
    };
    let mut out = default;
    for (i, (o, v)) in out.iter_mut().zip(value).enumerate() {
        if !v.is_finite() {
            warnings.push(format!("{label}: {key} component {i} is {v}; default kept"));
        } else if v < 0.0 {
            warnings.push(format!("{label}: {key} component {i} is {v}; clamped to 0"));
            *o = 0.0;
        } else {
            *o = v;
        }
    }
    out
}

/// `v` clamped into `param`'s documented range (material-model table).
fn clamped(param: Param, v: f32) -> f32 {
    let (lo, hi) = param.spec().range;
    v.clamp(lo as f32, hi as f32)
}

/// Maps one MTL material (read from file `mtl`) to a [`Material`], loading
/// its textures into `textures`.
pub(super) fn map_material(
    src: &tobj::Material,
    mtl: &Path,
    textures: &mut TextureCache,
    warnings: &mut Vec<String>,
) -> Material {
    let label = format!("{}: material '{}'", mtl.display(), src.name);
    let mut m = Material::new(src.name.clone(), MaterialModel::Lambertian);
    m.diffuse = colour(src.diffuse, m.diffuse, "Kd", &label, warnings);
    m.color = m.diffuse;
    m.specular = colour(src.specular, m.specular, "Ks", &label, warnings);
    let ns = match src.shininess {
        Some(v) if v.is_finite() => Some(v),
        Some(v) => {
            warnings.push(format!("{label}: Ns is {v}; ignored"));
            None
        }
        None => None,
    };
    if let Some(ns) = ns {
        m.exponent = clamped(Param::Exponent, ns);
    }
    match src.optical_density {
        Some(ni) if ni.is_finite() => m.n = clamped(Param::N, ni),
        Some(ni) => warnings.push(format!("{label}: Ni is {ni}; ignored")),
        None => {}
    }
    let pr = param(src, "Pr", &label, warnings);
    let aniso = param(src, "aniso", &label, warnings).filter(|a| *a > 0.0);
    let roughness = pr.or_else(|| ns.map(|ns| (2.0 / (ns.max(0.0) + 2.0)).sqrt()));
    if let Some(r) = roughness {
        m.m = clamped(Param::M, r);
        m.alpha = clamped(Param::Alpha, r);
        m.alpha_x = m.alpha;
        m.alpha_y = m.alpha;
    }
    m.model = if let Some(aniso) = aniso {
        let roughness = roughness.unwrap_or(m.alpha);
        let (ax, ay) = anisotropic_alphas(src, (roughness, aniso), &label, warnings);
        m.alpha_x = clamped(Param::AlphaX, ax);
        m.alpha_y = clamped(Param::AlphaY, ay);
        MaterialModel::WardAniso
    } else if let Some(pr) = pr {
        m.m = clamped(Param::M, pr);
        MaterialModel::CookTorrance
    } else {
        match src.illumination_model {
            Some(0 | 1) => MaterialModel::Lambertian,
            Some(_) => MaterialModel::BlinnPhong,
            None if ns.is_some() && m.specular.iter().any(|c| *c > 0.0) => {
                MaterialModel::BlinnPhong
            }
            None => MaterialModel::Lambertian,
        }
    };
    map_textures(src, &mut m, (mtl, &label), textures, warnings);
    m
}

/// Ward's (αx, αy) from a roughness and the `aniso` strength (αx / αy =
/// 1 / (1 − 0.9 aniso)), swapped by an `anisor` of an odd quarter turn
/// (others are rounded to one, with a warning).
fn anisotropic_alphas(
    src: &tobj::Material,
    (roughness, aniso): (f32, f32),
    label: &str,
    warnings: &mut Vec<String>,
) -> (f32, f32) {
    let aspect = (1.0 - 0.9 * aniso.min(1.0)).sqrt();
    let (mut ax, mut ay) = (roughness / aspect, roughness * aspect);
    if let Some(rot) = param(src, "anisor", label, warnings) {
        let quarters = (rot * 4.0).round();
        if (rot * 4.0 - quarters).abs() > 1e-3 {
            warnings.push(format!(
                "{label}: anisor {rot} is not a multiple of a quarter turn; rounded to {}",
                quarters / 4.0
            ));
        }
        if quarters.rem_euclid(2.0) == 1.0 {
            std::mem::swap(&mut ax, &mut ay);
        }
    }
    (ax, ay)
}

/// `m`'s texture maps from `src` (of file `mtl`, named `label` in
/// warnings): map_Kd, map_Ks, map_Ns, and map_Pr for Cook-Torrance.
fn map_textures(
    src: &tobj::Material,
    m: &mut Material,
    (mtl, label): (&Path, &str),
    textures: &mut TextureCache,
    warnings: &mut Vec<String>,
) {
    if let Some(raw) = &src.diffuse_texture {
        let id = textures.get(raw, "map_Kd", mtl, label, warnings);
        m.set_texture(Param::Diffuse, id);
    }
    if let Some(raw) = &src.specular_texture {
        let id = textures.get(raw, "map_Ks", mtl, label, warnings);
        m.set_texture(Param::Specular, id);
    }
    if let Some(raw) = &src.shininess_texture {
        let id = textures.get(raw, "map_Ns", mtl, label, warnings);
        m.set_texture(Param::Exponent, id);
    }
    if m.model == MaterialModel::CookTorrance
        && let Some(raw) = src.unknown_param.get("map_Pr")
    {
        let id = textures.get(raw, "map_Pr", mtl, label, warnings);
        m.set_texture(Param::M, id);
    }
}

#[cfg(test)]
#[path = "tests/mtl.rs"]
mod tests;
