//! The checks on an OBJ's text before tobj parses it ([`prescan`]): the
//! OBJ size limits it enforces, counted from the statements, and every
//! face, line and point index, which tobj would otherwise turn into
//! arithmetic that overflows. Part of the rules in the
//! [module docs](super).

use super::progress::{LoadProgress, LoadStage};

/// Most `v` records an OBJ may have; more are refused before parsing.
pub const MAX_OBJ_VERTICES: usize = 4_000_000;
/// Most triangles the faces and lines of an OBJ may make (a face of `k`
/// corners makes `k − 2`); more are refused before parsing.
pub const MAX_OBJ_TRIANGLES: usize = 8_000_000;
/// Most objects and groups (`o` and `g` statements) an OBJ may have; more
/// are refused before parsing. Each becomes an outline row and an object
/// of the scene (drawn in batches, not one by one).
pub const MAX_OBJ_OBJECTS: usize = 1 << 18;

/// The attribute an index of a face corner refers to (`v/vt/vn`).
const CORNER_ATTRIBUTES: [&str; 3] = ["vertex", "texture coordinate", "normal"];

/// Checks the file before tobj parses it: the size limits (vertices and
/// triangles counted from the statements) and every face, line and point
/// index. tobj turns an index outside the attribute arrays into arithmetic
/// that overflows (`f 1/-9/1` with three `vt`), so each index must be `1..=n`
/// (against the file's total `n`) or `-n..=-1` (relative, against the count
/// so far). tobj ignores `vt` and `vn` indices when the file has no `vt` or
/// no `vn` at all, and so does this check. `Err` names the limit or the line.
pub(super) fn prescan(text: &str, progress: &LoadProgress) -> Result<(), String> {
    let mut size = ModelSize::default();
    let mut indices = IndexScan::default();
    let mut scanned = 0u64;
    for (number, line) in text.lines().enumerate() {
        scanned += line.len() as u64 + 1;
        if number % 65_536 == 0 {
            progress.report(LoadStage::SCAN, scanned, text.len() as u64);
            progress.check().map_err(|e| e.to_string())?;
        }
        let mut tokens = line.split_whitespace();
        let keyword = tokens.next();
        match keyword {
            Some("o" | "g") => size.objects += 1,
            Some("v") => {
                size.vertices += 1;
                indices.counts[0] += 1;
            }
            Some("vt") => indices.counts[1] += 1,
            Some("vn") => indices.counts[2] += 1,
            Some("f" | "l" | "p") => {
                let mut corners = 0usize;
                for corner in tokens {
                    corners += 1;
                    indices.corner(number + 1, corner)?;
                }
                if keyword == Some("f") || keyword == Some("l") {
                    size.triangles += corners.saturating_sub(2).max(1);
                }
            }
            _ => continue,
        }
        size.check()?;
    }
    indices.finish()
}

/// What the statements so far make, against the OBJ limits.
#[derive(Default)]
struct ModelSize {
    vertices: usize,
    triangles: usize,
    objects: usize,
}

impl ModelSize {
    fn check(&self) -> Result<(), String> {
        if self.vertices > MAX_OBJ_VERTICES {
            return Err(format!(
                "more than {MAX_OBJ_VERTICES} vertices, the limit for one model"
            ));
        }
        if self.triangles > MAX_OBJ_TRIANGLES {
            return Err(format!(
                "more than {MAX_OBJ_TRIANGLES} triangles, the limit for one model"
            ));
        }
        if self.objects > MAX_OBJ_OBJECTS {
            return Err(format!(
                "more than {MAX_OBJ_OBJECTS} objects and groups (o and g statements), the limit for one model"
            ));
        }
        Ok(())
    }
}

/// Counts of v, vt, vn so far, the largest positive index of each (and its
/// line), and the first bad index of each (reported only if the attribute
/// exists).
#[derive(Default)]
struct IndexScan {
    counts: [usize; 3],
    largest: [(usize, usize); 3],
    first_bad: [Option<String>; 3],
}

impl IndexScan {
    /// One face corner (`v/vt/vn`) of line `line_number`.
    fn corner(&mut self, line_number: usize, corner: &str) -> Result<(), String> {
        for (slot, part) in corner.split('/').take(3).enumerate() {
            let what = CORNER_ATTRIBUTES[slot];
            let Ok(index) = part.parse::<i64>() else {
                let digits = part.strip_prefix('-').unwrap_or(part);
                if !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) {
                    return Err(format!(
                        "line {line_number}: {what} index {part} is too large"
                    ));
                }
                // Not an integer: tobj reports the parse error itself.
                continue;
            };
            if self.first_bad[slot].is_none() {
                if index == 0 {
                    self.first_bad[slot] = Some(format!(
                        "line {line_number}: {what} index 0 (OBJ indices start at 1)"
                    ));
                } else if index < 0 && index.unsigned_abs() > self.counts[slot] as u64 {
                    self.first_bad[slot] = Some(format!(
                        "line {line_number}: relative {what} index {index} is out of range ({} defined so far)",
                        self.counts[slot]
                    ));
                }
            }
            if index > 0 {
                let index = usize::try_from(index).unwrap_or(usize::MAX);
                if index > self.largest[slot].0 {
                    self.largest[slot] = (index, line_number);
                }
            }
        }
        Ok(())
    }

    /// The first bad index of an attribute the file has, or a positive one
    /// past its total.
    fn finish(mut self) -> Result<(), String> {
        for (slot, &(index, line_number)) in self.largest.iter().enumerate() {
            let ignored = slot > 0 && self.counts[slot] == 0;
            if ignored {
                continue;
            }
            if let Some(bad) = self.first_bad[slot].take() {
                return Err(bad);
            }
            if index > self.counts[slot] {
                return Err(format!(
                    "line {line_number}: {} index {index} is out of range ({} in the file)",
                    CORNER_ATTRIBUTES[slot], self.counts[slot]
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
#[path = "tests/prescan.rs"]
mod tests;
