//! A material: its model, one value per parameter of the material-model
//! table ([`crate::material_models`]) and one texture and scale per slot.
//!
//! The fields of [`Material`] are generated from the table's rows
//! ([`crate::for_each_param!`]); this file declares no parameter itself.

use crate::impl_param_access;
pub use crate::material_models::{BACKGROUND_ID, MaterialModel, Param, WardVariant};

/// Index of a decoded texture in [`crate::scene::Scene::textures`].
pub type TextureId = usize;

macro_rules! define_material {
    ([] $( { $variant:ident, $field:ident, $kind:ident, $spec:expr } ),* $(,)?) => {
        /// A material: its model, every model's uniforms, and every texture
        /// slot.
        ///
        /// All models' values are kept so that switching the model in place
        /// keeps what the user set. Only the values the model uses reach the
        /// GPU.
        #[derive(Clone, Debug, PartialEq)]
        pub struct Material {
            pub name: String,
            pub model: MaterialModel,
            $(
                /// A parameter's uniform (see its [`Param`] row).
                pub $field: $crate::param_field_type!($kind, f32),
            )*
            /// Ward normalization (both Ward models).
            pub variant: WardVariant,
            /// GGX's multiple-scattering compensation
            /// (`brdf_multiscatter.rs`; off by default).
            pub multiscatter: bool,
            /// The texture of each slot, indexed by [`Param::index`] of the
            /// parameter that owns it ([`crate::material_models::ParamSpec::texture`]).
            pub textures: [Option<TextureId>; Param::COUNT],
            /// The scale of each `Replaces` slot, indexed like `textures`.
            pub scales: [f32; Param::COUNT],
        }

        impl Default for Material {
            fn default() -> Self {
                let mut material = Material {
                    name: "material".to_owned(),
                    model: MaterialModel::Lambertian,
                    $( $field: Default::default(), )*
                    variant: WardVariant::Ward1992,
                    multiscatter: false,
                    textures: [None; Param::COUNT],
                    scales: Param::ALL.map(|p| p.spec().default_scale),
                };
                for param in Param::ALL {
                    material.set(param, param.spec().default);
                }
                material
            }
        }
    };
}

crate::for_each_param!(define_material);
crate::for_each_param!(impl_param_access(Material, f32));

impl Material {
    /// Whether it shades with GGX's multiple-scattering compensation (the
    /// flag set on a model that has it).
    pub fn uses_multiscatter(&self) -> bool {
        self.multiscatter && self.model.spec().multiscatter
    }

    /// A material of `model` with default values.
    pub fn new(name: impl Into<String>, model: MaterialModel) -> Self {
        Material {
            name: name.into(),
            model,
            ..Material::default()
        }
    }

    /// The texture `param` reads (its slot's, see
    /// [`crate::material_models::ParamSpec::texture`]).
    pub fn texture(&self, param: Param) -> Option<TextureId> {
        self.textures[param.spec().texture.index()]
    }

    /// Binds (or clears) the texture of `param`'s slot.
    pub fn set_texture(&mut self, param: Param, texture: Option<TextureId>) {
        self.textures[param.spec().texture.index()] = texture;
    }

    /// The scale of `param`'s slot.
    pub fn scale(&self, param: Param) -> f32 {
        self.scales[param.spec().texture.index()]
    }

    /// Sets the scale of `param`'s slot.
    pub fn set_scale(&mut self, param: Param, scale: f32) {
        self.scales[param.spec().texture.index()] = scale;
    }

    /// Whether any slot has a texture.
    pub fn has_textures(&self) -> bool {
        self.textures.iter().any(Option::is_some)
    }
}
