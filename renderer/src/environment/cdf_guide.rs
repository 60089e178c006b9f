//! Guide tables of the sampling CDFs as the GPU holds them (f32), so that
//! the reference path's inversion (`environment_cdf_bin` in
//! environment.wgsl) needs a step or two instead of a full binary search.
//!
//! A table of `n` entries (0 first, 1 last) has `n − 1` bins; its guide has
//! `n` entries, `guide[j]` = the bin of `j / (n − 1)` (the last `i` with
//! `cdf[i] ≤ x`, never the final entry). A number `x` falls in cell
//! `k = ⌊x (n − 1)⌋`, so its bin lies in `[guide[k − 1], guide[k + 2]]`:
//! one cell of margin on each side, for the rounding of `x (n − 1)` on the
//! GPU. The search inside that range finds the same bin as the search over
//! the whole table, so the images are unchanged; on llvmpipe, where every
//! lane runs every step of the loop and each step is a gather, the full
//! searches over the sky's tables were about a quarter of a sample's cost.
//!
//! The guides follow the tables in the same buffer, in the same layout:
//! the guide of the table at offset `o` is at `o + tables_len`.

/// The last index `i` with `cdf[i] <= x`, never the final entry (the
/// search over the whole table, as environment.wgsl did without a guide).
pub fn full_bin(cdf: &[f32], x: f32) -> usize {
    super::sampling::bin(cdf, x)
}

/// The guide of one table (`cdf.len()` ≥ 2 entries; an empty table has an
/// empty guide). Bins are below 2²⁴ (tables are at most a map's width + 1
/// long), so each is exact as an f32.
pub fn cdf_guide(cdf: &[f32]) -> Vec<f32> {
    if cdf.len() < 2 {
        return Vec::new();
    }
    let cells = (cdf.len() - 1) as f32;
    (0..cdf.len())
        .map(|j| full_bin(cdf, j as f32 / cells) as f32)
        .collect()
}

/// The guides of consecutive tables of the given lengths, in their layout.
pub fn cdf_guides(tables: &[f32], lengths: impl IntoIterator<Item = usize>) -> Vec<f32> {
    let mut guides = Vec::with_capacity(tables.len());
    let mut start = 0;
    for length in lengths {
        guides.extend(cdf_guide(&tables[start..start + length]));
        start += length;
    }
    guides
}

/// The search of environment.wgsl's `environment_cdf_bin`, in f32 as there.
pub fn guided_bin(cdf: &[f32], guide: &[f32], x: f32) -> usize {
    let cells = cdf.len() - 1;
    let cell = ((x.max(0.0) * cells as f32) as usize).min(cells - 1);
    let mut lo = guide[cell.max(1) - 1] as usize;
    let mut hi = (guide[(cell + 2).min(cells)] as usize + 1).min(cells);
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if cdf[mid] <= x {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

#[cfg(test)]
#[path = "tests/cdf_guide.rs"]
pub(crate) mod tests;
