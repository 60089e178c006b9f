//! Sun separation for the filtered path (issue 26): an environment's small
//! bright source (the sky's sun, an HDR file's brightest compact region)
//! taken out of the map as a few point lights ([`SunPoint`]), shaded per
//! model like the point lights, leaving a smooth remainder for the filtered
//! lookup (`shaders/ibl_filtered.wgsl`).
//!
//! The region is the connected set of texels around the brightest one whose
//! luminance is at least [`SUN_THRESHOLD`] of the brightest's. Its texels
//! in the remainder take the mean radiance of the ring of texels around it
//! (never more than their own), and what they held above that becomes the
//! sun's power, so remainder + sun is the map exactly. The power is split
//! over a grid of at most [`SUN_POINTS_PER_SIDE`]² cells of the region, each
//! a point at its power-weighted mean direction, and again over the coarse
//! grid of half as many cells a side ([`SunSeparation::coarse`]), which
//! the filtered path shades first and refines where a lobe varies across
//! it. A region larger than
//! [`SUN_MAX_SOLID_ANGLE`], or one holding less than [`SUN_MIN_POWER_SHARE`]
//! of the map's power, is not a sun: the map stays whole.

use std::collections::VecDeque;

use super::map::{EnvironmentMap, uv_to_direction};
use super::sampling::luminance;

/// A texel belongs to the sun when its luminance is at least this share of
/// the brightest texel's.
pub const SUN_THRESHOLD: f64 = 0.05;
/// Largest solid angle a sun covers (steradians: a disc of about 7°).
pub const SUN_MAX_SOLID_ANGLE: f64 = 0.05;
/// Least share of the map's power a sun holds.
pub const SUN_MIN_POWER_SHARE: f64 = 0.05;
/// Cells a side of the grid the region is split into (one point each).
pub const SUN_POINTS_PER_SIDE: u32 = 4;
/// Most points a sun has.
pub const MAX_SUN_POINTS: usize = (SUN_POINTS_PER_SIDE * SUN_POINTS_PER_SIDE) as usize;
/// Cells a side of the coarse grid (each holds 2 × 2 of the fine cells).
pub const SUN_COARSE_POINTS_PER_SIDE: u32 = SUN_POINTS_PER_SIDE / 2;
/// Most coarse points a sun has.
pub const MAX_SUN_COARSE_POINTS: usize =
    (SUN_COARSE_POINTS_PER_SIDE * SUN_COARSE_POINTS_PER_SIDE) as usize;

/// One point of a separated sun: a unit source-map direction and the power
/// it carries (radiance × solid angle, rgb; before intensity).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SunPoint {
    pub direction: [f64; 3],
    pub power: [f64; 3],
}

/// A map split into its sun and the remainder.
#[derive(Clone, Debug, PartialEq)]
pub struct SunSeparation {
    /// The sun's points (empty: no sun found; the remainder is the map).
    pub points: Vec<SunPoint>,
    /// The same power over the coarse grid ([`SUN_COARSE_POINTS_PER_SIDE`]²
    /// cells, each its fine cells' power at their power-weighted mean
    /// direction; empty without a sun).
    pub coarse: Vec<SunPoint>,
    /// The largest angle (radians) between the sun's power-weighted mean
    /// direction and its region's edge (0 without a sun).
    pub radius: f64,
    pub remainder: EnvironmentMap,
    /// The sun's share of the map's power (luminance), 0 without a sun.
    pub power_share: f64,
}

impl SunSeparation {
    /// Luminance of the sun's whole power (0 without a sun).
    pub fn luminance(&self) -> f64 {
        self.points.iter().map(|p| luminance(p.power)).sum()
    }
}

/// A cell's power (rgb) and the luminance-weighted sum of its texels'
/// directions.
type Cell = ([f64; 3], [f64; 3]);

/// Splits `map` into its sun and the remainder (see the module's docs).
pub fn separate_sun(map: &EnvironmentMap) -> SunSeparation {
    let whole = SunSeparation {
        points: Vec::new(),
        coarse: Vec::new(),
        radius: 0.0,
        remainder: map.clone(),
        power_share: 0.0,
    };
    let Some((brightest, region)) = sun_region(map) else {
        return whole;
    };
    let fill = ring_fill(map, &region);
    let mut remainder = map.clone();
    let cells = fine_cells(map, brightest, &region, fill, &mut remainder);
    let sun_luminance: f64 = cells.iter().map(|(power, _)| luminance(*power)).sum();
    let width = map.width as usize;
    let total: f64 = (0..map.texels.len())
        .map(|i| texel_luminance(map, i) * map.texel_solid_angle((i / width) as u32))
        .sum();
    let power_share = sun_luminance / total;
    if !(power_share >= SUN_MIN_POWER_SHARE) {
        return whole;
    }
    let centre = unit(cells.iter().fold(([0.0; 3], [0.0; 3]), add_cell).1);
    SunSeparation {
        coarse: sun_points(coarse_cells(&cells)),
        points: sun_points(cells),
        radius: angular_radius(map, &region, centre),
        remainder,
        power_share,
    }
}

fn texel_luminance(map: &EnvironmentMap, i: usize) -> f64 {
    luminance(map.texels[i].map(f64::from))
}

/// The 8 neighbours of texel `i` (columns wrap; rows stop at the poles).
fn neighbours(map: &EnvironmentMap, i: usize) -> Vec<usize> {
    let (width, height) = (i64::from(map.width), i64::from(map.height));
    let (x, y) = (i as i64 % width, i as i64 / width);
    let mut out = Vec::with_capacity(8);
    for dy in -1..=1i64 {
        for dx in -1..=1i64 {
            let ny = y + dy;
            if (dx, dy) == (0, 0) || ny < 0 || ny >= height {
                continue;
            }
            out.push((ny * width + (x + dx).rem_euclid(width)) as usize);
        }
    }
    out
}

/// The brightest texel and the connected texels around it at least
/// [`SUN_THRESHOLD`] of its luminance (flood fill over 8-neighbours);
/// `None` for a black map or a region over [`SUN_MAX_SOLID_ANGLE`].
fn sun_region(map: &EnvironmentMap) -> Option<(usize, Vec<usize>)> {
    let lum = |i: usize| texel_luminance(map, i);
    let brightest = (0..map.texels.len()).max_by(|a, b| lum(*a).total_cmp(&lum(*b)))?;
    let threshold = SUN_THRESHOLD * lum(brightest);
    if !(threshold > 0.0) {
        return None;
    }
    let mut inside = vec![false; map.texels.len()];
    let mut region = vec![brightest];
    let mut queue = VecDeque::from([brightest]);
    inside[brightest] = true;
    let mut solid_angle = 0.0;
    while let Some(i) = queue.pop_front() {
        solid_angle += map.texel_solid_angle(i as u32 / map.width);
        if solid_angle > SUN_MAX_SOLID_ANGLE {
            return None;
        }
        for j in neighbours(map, i) {
            if !inside[j] && lum(j) >= threshold {
                inside[j] = true;
                region.push(j);
                queue.push_back(j);
            }
        }
    }
    Some((brightest, region))
}

/// The mean radiance of the ring of texels around `region`: what the
/// remainder keeps inside it.
fn ring_fill(map: &EnvironmentMap, region: &[usize]) -> [f64; 3] {
    let mut inside = vec![false; map.texels.len()];
    region.iter().for_each(|&i| inside[i] = true);
    let mut ring = [0.0f64; 3];
    let mut ring_count = 0usize;
    let mut seen = vec![false; map.texels.len()];
    for &i in region {
        for j in neighbours(map, i) {
            if !inside[j] && !seen[j] {
                seen[j] = true;
                let t = map.texel(j as u32 % map.width, j as u32 / map.width);
                (0..3).for_each(|c| ring[c] += t[c]);
                ring_count += 1;
            }
        }
    }
    ring.map(|c| c / ring_count.max(1) as f64)
}

/// The region's excess over `fill`, taken out of `remainder`, summed over
/// the [`SUN_POINTS_PER_SIDE`]² cells of its bounding box (columns measured
/// from the brightest texel, so a region across u = 0 stays one box).
fn fine_cells(
    map: &EnvironmentMap,
    brightest: usize,
    region: &[usize],
    fill: [f64; 3],
    remainder: &mut EnvironmentMap,
) -> Vec<Cell> {
    let (width, height) = (map.width as usize, map.height as usize);
    let column_of = |i: usize| {
        let dx = (i % width) as i64 - (brightest % width) as i64;
        let half = width as i64 / 2;
        (dx + half).rem_euclid(width as i64) - half
    };
    let (mut min_x, mut max_x, mut min_y, mut max_y) = (i64::MAX, i64::MIN, usize::MAX, 0usize);
    for &i in region {
        min_x = min_x.min(column_of(i));
        max_x = max_x.max(column_of(i));
        min_y = min_y.min(i / width);
        max_y = max_y.max(i / width);
    }
    let side = SUN_POINTS_PER_SIDE as i64;
    let cell = |value: i64, low: i64, high: i64| ((value - low) * side / (high - low + 1)) as usize;
    let mut cells = vec![([0.0f64; 3], [0.0f64; 3]); MAX_SUN_POINTS];
    for &i in region {
        let (column, row) = ((i % width) as u32, (i / width) as u32);
        let omega = map.texel_solid_angle(row);
        let t = map.texel(column, row);
        let kept = [0, 1, 2].map(|c| t[c].min(fill[c]));
        let power = [0, 1, 2].map(|c| (t[c] - kept[c]) * omega);
        remainder.texels[i] = kept.map(|c| c as f32);
        let direction = uv_to_direction(
            (f64::from(column) + 0.5) / width as f64,
            (f64::from(row) + 0.5) / height as f64,
        );
        let k = cell(i64::from(row), min_y as i64, max_y as i64) * SUN_POINTS_PER_SIDE as usize
            + cell(column_of(i), min_x, max_x);
        let weight = luminance(power);
        let (sum_power, sum_direction) = &mut cells[k];
        (0..3).for_each(|c| {
            sum_power[c] += power[c];
            sum_direction[c] += direction[c] * weight;
        });
    }
    cells
}

fn add_cell((p, d): Cell, (cp, cd): &Cell) -> Cell {
    (
        [0, 1, 2].map(|c| p[c] + cp[c]),
        [0, 1, 2].map(|c| d[c] + cd[c]),
    )
}

/// The fine cells merged 2 × 2 into the coarse grid.
fn coarse_cells(cells: &[Cell]) -> Vec<Cell> {
    let side = SUN_POINTS_PER_SIDE as usize;
    let coarse_side = SUN_COARSE_POINTS_PER_SIDE as usize;
    let mut coarse_cells = vec![([0.0f64; 3], [0.0f64; 3]); MAX_SUN_COARSE_POINTS];
    for (k, fine) in cells.iter().enumerate() {
        let (row, column) = (k / side * coarse_side / side, k % side * coarse_side / side);
        let coarse = row * coarse_side + column;
        coarse_cells[coarse] = add_cell(coarse_cells[coarse], fine);
    }
    coarse_cells
}

/// The largest angle between `centre` and a texel of `region`, plus half a
/// texel's height: the region's edge.
fn angular_radius(map: &EnvironmentMap, region: &[usize], centre: [f64; 3]) -> f64 {
    let (width, height) = (f64::from(map.width), f64::from(map.height));
    let half_texel = std::f64::consts::PI / (2.0 * height);
    region
        .iter()
        .map(|&i| {
            let (column, row) = (i as u32 % map.width, i as u32 / map.width);
            let d = uv_to_direction(
                (f64::from(column) + 0.5) / width,
                (f64::from(row) + 0.5) / height,
            );
            let cos: f64 = (0..3).map(|c| d[c] * centre[c]).sum();
            cos.clamp(-1.0, 1.0).acos()
        })
        .fold(0.0, f64::max)
        + half_texel
}

fn unit(d: [f64; 3]) -> [f64; 3] {
    let length = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    d.map(|c| c / length)
}

/// The points of the cells that hold power.
fn sun_points(cells: Vec<Cell>) -> Vec<SunPoint> {
    cells
        .into_iter()
        .filter(|(power, _)| luminance(*power) > 0.0)
        .map(|(power, d)| SunPoint {
            direction: unit(d),
            power,
        })
        .collect()
}

#[cfg(test)]
#[path = "tests/sun.rs"]
mod tests;
