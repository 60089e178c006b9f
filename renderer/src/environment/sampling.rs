//! Importance sampling of an environment map: each texel is drawn with
//! probability ∝ luminance × solid angle (DESIGN.md §3.8's "luminance ×
//! sin θ", integrated over the texel), then a direction uniform in solid
//! angle inside it. The density is then constant over a texel,
//! pdf(ω) = luminance(texel) / Σ luminance · Ω, which is what
//! [`EnvironmentDistribution::pdf`] returns, exactly.
//!
//! Two tables, as in pbrt's piecewise-constant 2D distribution: the CDF
//! over rows (`height + 1` entries) and, per row, the CDF over its columns
//! (`width + 1` entries each). Both are normalized to end at 1. A random
//! number's position inside the chosen bin is reused for the position
//! inside the texel, so a low-discrepancy sequence stays well spread.

use std::f64::consts::PI;

use super::map::EnvironmentMap;

/// Texels darker than this fraction of the map's mean luminance are drawn
/// as if they had it: every direction keeps a non-zero density (an estimator
/// that samples only the environment stays unbiased), and a black map
/// samples uniformly.
pub const ENVIRONMENT_PDF_FLOOR: f64 = 1.0e-3;

/// Luminance (Rec. 709 weights) of linear RGB.
pub fn luminance(rgb: [f64; 3]) -> f64 {
    0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]
}

/// The sampling tables of one map.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvironmentDistribution {
    pub width: u32,
    pub height: u32,
    /// CDF over rows: `height + 1` entries, 0 first, 1 last.
    pub row_cdf: Vec<f64>,
    /// CDF over columns for each row: `height × (width + 1)` entries.
    pub column_cdf: Vec<f64>,
    /// The luminance below which texels count as [`Self::floor`].
    pub floor: f64,
    /// Σ over texels of max(luminance, floor) × solid angle.
    pub total: f64,
}

/// A drawn direction and its density (per steradian).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvironmentSample {
    pub direction: [f64; 3],
    pub pdf: f64,
}

/// The last index `i` with `cdf[i] <= x` (never the final entry).
pub(super) fn bin<T: PartialOrd>(cdf: &[T], x: T) -> usize {
    let last = cdf.len() - 2;
    cdf.partition_point(|c| *c <= x).saturating_sub(1).min(last)
}

impl EnvironmentDistribution {
    pub fn new(map: &EnvironmentMap) -> Self {
        let (width, height) = (map.width as usize, map.height as usize);
        let mean = map
            .texels
            .iter()
            .map(|t| luminance(t.map(f64::from)))
            .sum::<f64>()
            / map.texels.len() as f64;
        let floor = if mean > 0.0 {
            ENVIRONMENT_PDF_FLOOR * mean
        } else {
            1.0
        };
        let mut row_cdf = Vec::with_capacity(height + 1);
        let mut column_cdf = Vec::with_capacity(height * (width + 1));
        row_cdf.push(0.0);
        let mut total = 0.0;
        for row in 0..map.height {
            let solid_angle = map.texel_solid_angle(row);
            let start = column_cdf.len();
            column_cdf.push(0.0);
            let mut row_sum = 0.0;
            for column in 0..map.width {
                row_sum += luminance(map.texel(column, row)).max(floor) * solid_angle;
                column_cdf.push(row_sum);
            }
            for c in &mut column_cdf[start..] {
                *c /= row_sum;
            }
            total += row_sum;
            row_cdf.push(total);
        }
        for c in &mut row_cdf {
            *c /= total;
        }
        EnvironmentDistribution {
            width: map.width,
            height: map.height,
            row_cdf,
            column_cdf,
            floor,
            total,
        }
    }

    /// The density of direction `w` (source space, unit), per steradian.
    pub fn pdf(&self, map: &EnvironmentMap, w: [f64; 3]) -> f64 {
        let (column, row) = map.texel_of(w);
        luminance(map.texel(column, row)).max(self.floor) / self.total
    }

    /// Draws a direction from two numbers in [0, 1).
    pub fn sample(&self, map: &EnvironmentMap, u1: f64, u2: f64) -> EnvironmentSample {
        let row = bin(&self.row_cdf, u1);
        let fraction = |cdf: &[f64], i: usize, x: f64| {
            let width = cdf[i + 1] - cdf[i];
            if width > 0.0 {
                ((x - cdf[i]) / width).clamp(0.0, 1.0)
            } else {
                0.5
            }
        };
        let t_row = fraction(&self.row_cdf, row, u1);
        let columns =
            &self.column_cdf[row * (self.width as usize + 1)..][..self.width as usize + 1];
        let column = bin(columns, u2);
        let t_column = fraction(columns, column, u2);
        let (top, bottom) = map.row_cosines(row as u32);
        let cos_theta = top + (bottom - top) * t_row;
        let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
        let u = (column as f64 + t_column) / f64::from(self.width);
        let phi = 2.0 * PI * (u - 0.5);
        let direction = [sin_theta * phi.sin(), cos_theta, -sin_theta * phi.cos()];
        EnvironmentSample {
            direction,
            pdf: self.pdf(map, direction),
        }
    }
}
