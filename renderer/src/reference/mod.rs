//! The CPU reference of the renderer's shading, in f64: every BRDF
//! ([`brdf`], mirroring `shaders/brdf.wgsl`) and the point-light model
//! ([`lighting`], mirroring `shaders/lighting.wgsl`), the g-buffer's
//! unit-vector encodings and storage quantizers ([`encoding`], mirroring
//! `shaders/gbuffer.wgsl`).
//!
//! Each function has the name, the guards (in the same order) and the clamps
//! of its WGSL twin, so a GPU result can be checked against it number by
//! number. Vectors are [`glam::DVec3`].

pub mod brdf;
pub mod deferred;
pub mod encoding;
pub mod energy;
pub mod environment;
pub mod lighting;

#[cfg(test)]
#[path = "tests/failure_modes.rs"]
mod failure_modes;
#[cfg(test)]
pub(crate) mod test_support;
#[cfg(test)]
mod tests;

pub use brdf::brdf_eval;
pub use lighting::{PointLight, light_contribution, light_irradiance};
