//! Each model's slices of the split-sum's directional-albedo tables, a row
//! fact of the material-model table ([`super::MaterialModelSpec::albedo_slices`]):
//! how many 2-D tables its specular lobe takes and how the prefiltered path
//! reads them. `environment/albedo_table.rs` lays the slices out in model
//! order and generates the WGSL `ibl_specular_albedo` from this (one case
//! per model, the last also the default); each kind's lookup is one WGSL
//! function of `shaders/ibl_prefiltered.wgsl`, shared by every model of
//! that kind.

use super::MaterialModel;

/// A model's albedo slices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AlbedoSlices {
    /// No specular lobe: its specular albedo is 0.
    None,
    /// One slice, the lobe linear in ks (Blinn-Phong).
    LinearInKs,
    /// One slice per F0 of the dielectric Fresnel (`ALBEDO_TABLE_FRESNEL_F0`),
    /// interpolated linearly in F0 (Cook-Torrance).
    FresnelF0,
    /// One slice per Ward variant, 1992 then bounded, linear in ks.
    WardVariants,
    /// One slice of (scale, bias) for Schlick's Fresnel, ks · scale + bias
    /// (GGX; compensated for multiple scattering where the variant says).
    SchlickSplit,
    /// The slices of another model, read at the RMS width of its two
    /// (anisotropic Ward reads Ward's).
    SameAs(MaterialModel),
}
