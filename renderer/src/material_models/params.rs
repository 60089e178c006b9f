//! The parameter table: one row per material parameter ([`for_each_param!`]:
//! name, kind, default, clamp range, slider, texture slot, semantics and
//! default scale), the [`Param`] enum it defines, and the macros that give
//! every per-parameter struct (`Material`, `BrdfParams`, `MaterialFile`)
//! one field per row.

use crate::brdf_guards::MAX_REFLECTANCE;

/// The table of parameters, written once. Each row is
/// `{ Variant, field, Kind, ParamSpec }`; `for_each_param!(callback(args))`
/// calls `callback! { [args] rows }`, which is how the structs that hold one
/// value per parameter (`Material`, `BrdfParams`, `MaterialFile`) get their
/// fields. Adding a parameter is adding a row here.
#[macro_export]
macro_rules! for_each_param {
    ($callback:ident $( ( $($args:tt)* ) )?) => {
        $callback! { [ $( $($args)* )? ]
            { Color, color, Colour, $crate::material_models::ParamSpec::colour(
                "color", "color", "unshaded colour (linear RGB); the ubershader emits it as it is",
                [1.0, 1.0, 1.0], $crate::material_models::Param::Diffuse,
            ) },
            { Diffuse, diffuse, Colour, $crate::material_models::ParamSpec::colour(
                "diffuse", "diffuse kd", "diffuse reflectance kd (linear RGB)",
                [0.6, 0.6, 0.6], $crate::material_models::Param::Diffuse,
            ) },
            { Specular, specular, Colour, $crate::material_models::ParamSpec::colour(
                "specular", "specular ks", "specular reflectance ks (linear RGB; F0 for GGX)",
                [0.04, 0.04, 0.04], $crate::material_models::Param::Specular,
            ) },
            { Exponent, exponent, Scalar, $crate::material_models::ParamSpec::scalar(
                "exponent", "exponent e", "Blinn-Phong exponent e",
                64.0, $crate::brdf_guards::EXPONENT_RANGE, $crate::material_models::Param::Exponent, 255.0,
            ).logarithmic(1.0) },
            { M, m, Scalar, $crate::material_models::ParamSpec::scalar(
                "m", "roughness m", "Cook-Torrance Beckmann roughness m",
                0.3, $crate::brdf_guards::M_RANGE, $crate::material_models::Param::M, 1.0,
            ) },
            { N, n, Scalar, $crate::material_models::ParamSpec::scalar(
                "n", "index n", "Cook-Torrance index of refraction n",
                1.5, $crate::brdf_guards::N_RANGE, $crate::material_models::Param::N, 255.0,
            ) },
            { Alpha, alpha, Scalar, $crate::material_models::ParamSpec::scalar(
                "alpha", "alpha", "isotropic Ward roughness α",
                0.2, $crate::brdf_guards::ALPHA_RANGE, $crate::material_models::Param::Alpha, 1.0,
            ) },
            { AlphaX, alpha_x, Scalar, $crate::material_models::ParamSpec::scalar(
                "alpha_x", "alpha_x (t)", "anisotropic roughness αx, along the tangent (anisotropic Ward, GGX)",
                0.1, $crate::brdf_guards::ALPHA_RANGE, $crate::material_models::Param::AlphaX, 1.0,
            ) },
            { AlphaY, alpha_y, Scalar, $crate::material_models::ParamSpec::scalar(
                "alpha_y", "alpha_y (b)", "anisotropic roughness αy, along the bitangent (anisotropic Ward, GGX)",
                0.4, $crate::brdf_guards::ALPHA_RANGE, $crate::material_models::Param::AlphaY, 1.0,
            ) }
        }
    };
}

/// The field type of a parameter of kind `$kind` with scalar type `$t`.
#[macro_export]
macro_rules! param_field_type {
    (Colour, $t:ty) => {
        [$t; 3]
    };
    (Scalar, $t:ty) => {
        $t
    };
}

macro_rules! define_params {
    ([] $( { $variant:ident, $field:ident, $kind:ident, $spec:expr } ),* $(,)?) => {
        /// A material parameter (one row of [`for_each_param!`]).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Param {
            $( $variant, )*
        }

        impl Param {
            /// Every parameter, in table order.
            pub const ALL: [Param; Param::COUNT] = [$( Param::$variant, )*];
        }

        /// Every parameter's declaration, indexed by [`Param::index`].
        pub const PARAMS: [ParamSpec; Param::COUNT] = [$( $spec, )*];
    };
}

macro_rules! count_params {
    ([] $( { $variant:ident, $field:ident, $kind:ident, $spec:expr } ),* $(,)?) => {
        [$( stringify!($variant) ),*].len()
    };
}

impl Param {
    /// How many parameters the table declares.
    pub const COUNT: usize = for_each_param!(count_params);
}

for_each_param!(define_params);

/// Whether a parameter is a colour or a number.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamKind {
    /// Linear RGB, each channel clamped into the range.
    Colour,
    /// One number.
    Scalar,
}

/// How a bound texture combines with the parameter's uniform (DESIGN §3.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TextureSemantics {
    /// The sample (sRGB texture, decoded to linear) multiplies the uniform.
    Multiplies,
    /// The sample's red channel (linear) × the slot's scale replaces it.
    Replaces,
}

/// How the inspector's slider maps the range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SliderScale {
    Linear,
    /// Logarithmic; it still reaches 0 at its left end.
    Logarithmic {
        smallest_positive: f64,
    },
}

/// The declaration of one parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSpec {
    /// Its name on the command line, in scene files (value, texture and
    /// scale keys) and in the inspector.
    pub name: &'static str,
    /// A short label with its symbol, for the pixel probe ("roughness m").
    pub label: &'static str,
    /// One line for `--help` and the docs.
    pub doc: &'static str,
    pub kind: ParamKind,
    /// Default value (a scalar uses element 0).
    pub default: [f32; 3],
    /// Documented clamp range, applied where the BRDF is evaluated (colours:
    /// each channel).
    pub range: (f64, f64),
    pub slider: SliderScale,
    /// The parameter whose texture slot this one reads (the unshaded colour
    /// shares the diffuse slot; every other parameter has its own).
    pub texture: Param,
    pub semantics: TextureSemantics,
    /// Default scale of a `Replaces` slot (DESIGN §3.3: exponent and n × 255).
    pub default_scale: f32,
}

impl ParamSpec {
    /// A colour parameter: clamped into [0, `MAX_REFLECTANCE`] per channel,
    /// its texture (of `texture`'s slot) multiplies it, scale 1.
    pub const fn colour(
        name: &'static str,
        label: &'static str,
        doc: &'static str,
        default: [f32; 3],
        texture: Param,
    ) -> ParamSpec {
        ParamSpec {
            name,
            label,
            doc,
            kind: ParamKind::Colour,
            default,
            range: (0.0, MAX_REFLECTANCE),
            slider: SliderScale::Linear,
            texture,
            semantics: TextureSemantics::Multiplies,
            default_scale: 1.0,
        }
    }

    /// A scalar parameter: clamped into `range`, a linear slider, its
    /// texture (of `texture`'s slot) × `default_scale` replaces it.
    pub const fn scalar(
        name: &'static str,
        label: &'static str,
        doc: &'static str,
        default: f32,
        range: (f64, f64),
        texture: Param,
        default_scale: f32,
    ) -> ParamSpec {
        ParamSpec {
            name,
            label,
            doc,
            kind: ParamKind::Scalar,
            default: [default, 0.0, 0.0],
            range,
            slider: SliderScale::Linear,
            texture,
            semantics: TextureSemantics::Replaces,
            default_scale,
        }
    }

    /// The same with a logarithmic slider.
    pub const fn logarithmic(self, smallest_positive: f64) -> ParamSpec {
        ParamSpec {
            slider: SliderScale::Logarithmic { smallest_positive },
            ..self
        }
    }
}

impl Param {
    /// Position in [`Param::ALL`] and [`PARAMS`].
    pub const fn index(self) -> usize {
        self as usize
    }

    /// This parameter's declaration.
    pub const fn spec(self) -> &'static ParamSpec {
        &PARAMS[self.index()]
    }

    pub const fn name(self) -> &'static str {
        self.spec().name
    }

    /// The parameter of this `name`.
    pub fn from_name(name: &str) -> Option<Param> {
        Param::ALL.into_iter().find(|p| p.name() == name)
    }

    pub const fn is_colour(self) -> bool {
        matches!(self.spec().kind, ParamKind::Colour)
    }

    /// The parameters that own a texture slot (the slot names of scene
    /// files), in table order.
    pub fn texture_slots() -> impl Iterator<Item = Param> {
        Param::ALL.into_iter().filter(|p| p.spec().texture == *p)
    }
}

/// A field type of a per-parameter struct: a colour `[T; 3]` or a scalar `T`,
/// read and written through three channels (a scalar uses element 0).
pub trait ParamField<T: Copy> {
    fn to_channels(&self) -> [T; 3];
    fn set_channels(&mut self, value: [T; 3]);
}

macro_rules! impl_param_field {
    ($t:ty) => {
        impl ParamField<$t> for $t {
            fn to_channels(&self) -> [$t; 3] {
                [*self, 0.0, 0.0]
            }
            fn set_channels(&mut self, value: [$t; 3]) {
                *self = value[0];
            }
        }
        impl ParamField<$t> for [$t; 3] {
            fn to_channels(&self) -> [$t; 3] {
                *self
            }
            fn set_channels(&mut self, value: [$t; 3]) {
                *self = value;
            }
        }
    };
}
impl_param_field!(f32);
impl_param_field!(f64);

/// Implements `get(Param) -> [T; 3]`, `set(Param, [T; 3])` and
/// `scalar(Param) -> T` on a struct with one field per row of
/// [`for_each_param!`]: `for_each_param!(impl_param_access(Struct, T))`.
#[macro_export]
macro_rules! impl_param_access {
    ([$ty:ty, $t:ty] $( { $variant:ident, $field:ident, $kind:ident, $spec:expr } ),* $(,)?) => {
        impl $ty {
            /// The value of `param` (a scalar in element 0).
            pub fn get(&self, param: $crate::material_models::Param) -> [$t; 3] {
                use $crate::material_models::ParamField;
                match param {
                    $( $crate::material_models::Param::$variant => self.$field.to_channels(), )*
                }
            }
            /// Sets `param` (a scalar from element 0).
            pub fn set(&mut self, param: $crate::material_models::Param, value: [$t; 3]) {
                use $crate::material_models::ParamField;
                match param {
                    $( $crate::material_models::Param::$variant => self.$field.set_channels(value), )*
                }
            }
            /// The value of scalar `param` (element 0 of a colour).
            pub fn scalar(&self, param: $crate::material_models::Param) -> $t {
                self.get(param)[0]
            }
        }
    };
}
