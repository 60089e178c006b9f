//! Tone mapping of the final image, declared once: the operators (their
//! ids and the ACES fit's coefficients go into the WGSL prelude, through
//! [`wgsl_u32_constants`] and [`wgsl_f32_constants`]) and the CPU mirror of
//! `shaders/tonemap.wgsl` ([`ToneMap::apply`]), which the tests compare the
//! GPU against. The view pass applies exposure, then the operator, then the
//! sRGB encode, to the final view only; EXR output and the final-buffer view
//! keep linear radiance.

use serde::{Deserialize, Serialize};

/// How linear radiance (after exposure) becomes a displayable [0, 1] value.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ToneMap {
    /// Each channel clamped to [0, 1]: what the seed showed.
    #[default]
    Clamp,
    /// Reinhard (2002), per channel: x / (1 + x).
    Reinhard,
    /// Narkowicz's 2015 fit of the ACES filmic curve, per channel:
    /// x (a x + b) / (x (c x + d) + e), clamped to [0, 1].
    Aces,
}

/// Coefficients of the ACES fit (Narkowicz 2015, "ACES Filmic Tone Mapping
/// Curve").
pub const ACES_A: f32 = 2.51;
pub const ACES_B: f32 = 0.03;
pub const ACES_C: f32 = 2.43;
pub const ACES_D: f32 = 0.59;
pub const ACES_E: f32 = 0.14;

/// Inputs are capped here before an operator: +∞ (or a huge value) would
/// give ∞/∞ in Reinhard and ACES. Every operator is within 1e-6 of 1 there.
pub const MAX_INPUT: f32 = 1.0e6;

impl ToneMap {
    pub const ALL: [ToneMap; 3] = [ToneMap::Clamp, ToneMap::Reinhard, ToneMap::Aces];

    pub const fn cli_name(self) -> &'static str {
        match self {
            ToneMap::Clamp => "clamp",
            ToneMap::Reinhard => "reinhard",
            ToneMap::Aces => "aces",
        }
    }

    pub const fn display_name(self) -> &'static str {
        match self {
            ToneMap::Clamp => "Clamp",
            ToneMap::Reinhard => "Reinhard",
            ToneMap::Aces => "ACES (Narkowicz fit)",
        }
    }

    /// The operator's number in WGSL (`TONEMAP_<NAME>`).
    pub const fn id(self) -> u32 {
        match self {
            ToneMap::Clamp => 0,
            ToneMap::Reinhard => 1,
            ToneMap::Aces => 2,
        }
    }

    /// The operator on one channel of exposed linear radiance, in f64: the
    /// mirror of `tonemap_channel` in `shaders/tonemap.wgsl`. A negative or
    /// NaN input maps to 0, +∞ to 1.
    pub fn apply(self, x: f64) -> f64 {
        let x = if x.is_nan() {
            0.0
        } else {
            x.clamp(0.0, f64::from(MAX_INPUT))
        };
        let y = match self {
            ToneMap::Clamp => x,
            ToneMap::Reinhard => x / (1.0 + x),
            ToneMap::Aces => {
                let [a, b, c, d, e] = [ACES_A, ACES_B, ACES_C, ACES_D, ACES_E].map(f64::from);
                x * (a * x + b) / (x * (c * x + d) + e)
            }
        };
        y.min(1.0)
    }
}

/// The exposures the command line and the editor offer, in stops: ±20 EV
/// spans a factor of 10¹², past any HDR environment's range.
pub const MAX_EXPOSURE_EV: f32 = 20.0;

/// Linear multiplier of an exposure in stops (EV): 2^ev.
pub fn exposure_scale(ev: f32) -> f32 {
    ev.exp2()
}

/// `(WGSL name, value)` of the operator ids.
pub fn wgsl_u32_constants() -> Vec<(String, u32)> {
    ToneMap::ALL
        .iter()
        .map(|op| {
            let name = op.cli_name().to_uppercase();
            (format!("TONEMAP_{name}"), op.id())
        })
        .collect()
}

/// `(WGSL name, value)` of the input cap and the ACES coefficients.
pub fn wgsl_f32_constants() -> [(&'static str, f32); 6] {
    [
        ("TONEMAP_MAX_INPUT", MAX_INPUT),
        ("TONEMAP_ACES_A", ACES_A),
        ("TONEMAP_ACES_B", ACES_B),
        ("TONEMAP_ACES_C", ACES_C),
        ("TONEMAP_ACES_D", ACES_D),
        ("TONEMAP_ACES_E", ACES_E),
    ]
}

#[cfg(test)]
#[path = "tests/tonemap.rs"]
mod tests;
