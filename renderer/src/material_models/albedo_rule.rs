//! Each model's known cause of directional albedo above 1 (a row fact of
//! the material-model table, [`super::MaterialModelSpec::albedo_rule`]),
//! with the thresholds the stability view and the albedo plot share.

/// A model's known cause of directional albedo above 1, shared by the
/// stability view (`shaders/view.wgsl`, `ALBEDO_RULE_*`) and the albedo
/// plot's caption. Measured in docs/accuracy-brdf.md.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AlbedoRule {
    /// Not a BRDF (unshaded) or no cause of its own: only kd + ks > 1 can
    /// push it past 1.
    None,
    /// Normalized Blinn-Phong with e > 0, where n·v > `BLINN_PHONG_NORMAL_COSINE`.
    BlinnPhongNearNormal,
    /// Cook-Torrance where `COOK_TORRANCE_ALBEDO_FACTOR` · F(n·v) > 1.
    CookTorranceFresnel,
    /// 1992 Ward (not the bounded variant) where n·v < `WARD_GRAZING_COSINE`.
    Ward1992Grazing,
}

/// Albedo > 1: unbounded 1992 Ward (isotropic and anisotropic) is flagged
/// where n·v < cos 89.9°, where accuracy-brdf.md measures directional albedo
/// 1.48–2.02 (α ≥ 0.5) and above.
pub const WARD_GRAZING_COSINE: f32 = 1.745_328_4e-3;
/// Albedo > 1: normalized Blinn-Phong with exponent e > 0 is flagged where
/// n·v > cos 10°; accuracy-brdf.md measures A(0°) > 1 for every e in
/// (0, 1e4], falling below 1 by θ ≈ 10°–30°.
pub const BLINN_PHONG_NORMAL_COSINE: f32 = 0.984_807_7;
/// Albedo > 1: Cook-Torrance's f is 4× the energy-conserving microfacet
/// form (accuracy-brdf.md), so A(θ) ≈ 4·F(θ); flagged where this factor ×
/// F(n·v) > 1.
pub const COOK_TORRANCE_ALBEDO_FACTOR: f32 = 4.0;

impl AlbedoRule {
    pub const ALL: [AlbedoRule; 4] = [
        AlbedoRule::None,
        AlbedoRule::BlinnPhongNearNormal,
        AlbedoRule::CookTorranceFresnel,
        AlbedoRule::Ward1992Grazing,
    ];

    /// The WGSL constant name (`ALBEDO_RULE_<name>`).
    pub const fn wgsl_name(self) -> &'static str {
        match self {
            AlbedoRule::None => "NONE",
            AlbedoRule::BlinnPhongNearNormal => "BLINN_PHONG_NEAR_NORMAL",
            AlbedoRule::CookTorranceFresnel => "COOK_TORRANCE_FRESNEL",
            AlbedoRule::Ward1992Grazing => "WARD_1992_GRAZING",
        }
    }

    /// The cause, for the albedo plot's caption; `bounded` is the Ward
    /// variant (the 1992 rule does not apply to the bounded one).
    pub const fn explanation(self, bounded: bool) -> Option<&'static str> {
        match self {
            AlbedoRule::None => None,
            AlbedoRule::Ward1992Grazing if bounded => None,
            AlbedoRule::Ward1992Grazing => {
                Some("1992 Ward's 1/√(cos θi cos θo) grows without bound near grazing")
            }
            AlbedoRule::BlinnPhongNearNormal => {
                Some("normalized Blinn-Phong's (e+8)/8π exceeds 1 near normal incidence")
            }
            AlbedoRule::CookTorranceFresnel => Some(
                "Cook-Torrance as written in DESIGN §3.4 (1/π instead of 1/4) is ≈4× the energy-conserving microfacet form",
            ),
        }
    }
}
