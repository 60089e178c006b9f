//! The set of material models a scene uses ([`ModelSet`]): what a layout
//! is specialized to (`MODEL_PRESENT_*`), and which models need g-buffer
//! material 2 or the tangent stream.

use crate::scene::{Material, MaterialModel};

/// A set of material models (the models a scene's materials use): one bit
/// per model id, room for 32 models.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ModelSet(u32);

const _: () = assert!(
    MaterialModel::ALL.len() <= u32::BITS as usize,
    "ModelSet holds one bit per model"
);

impl ModelSet {
    /// Every model: what a renderer without a scene, and the BRDF
    /// evaluator, are built for.
    pub const ALL: ModelSet = ModelSet((1 << MaterialModel::ALL.len()) - 1);
    pub const EMPTY: ModelSet = ModelSet(0);

    const fn bit(model: MaterialModel) -> u32 {
        1 << (model.id() - 1)
    }

    pub fn from_models(models: impl IntoIterator<Item = MaterialModel>) -> Self {
        ModelSet(models.into_iter().fold(0, |bits, m| bits | Self::bit(m)))
    }

    /// The models of `materials`.
    pub fn of_materials<'a>(materials: impl IntoIterator<Item = &'a Material>) -> Self {
        Self::from_models(materials.into_iter().map(|m| m.model))
    }

    /// Every model of either set.
    pub const fn union(self, other: ModelSet) -> ModelSet {
        ModelSet(self.0 | other.0)
    }

    pub const fn contains(self, model: MaterialModel) -> bool {
        self.0 & Self::bit(model) != 0
    }

    /// The models that store data in material 2 (`material2` true) or
    /// need the tangent stream (false), from the material-model table.
    const fn models_needing(material2: bool) -> ModelSet {
        let mut bits = 0;
        let mut i = 0;
        while i < MaterialModel::ALL.len() {
            let model = MaterialModel::ALL[i];
            let needs = if material2 {
                model.needs_material2()
            } else {
                model.needs_tangent()
            };
            if needs {
                bits |= Self::bit(model);
            }
            i += 1;
        }
        ModelSet(bits)
    }

    /// Whether any model stores data in material 2.
    pub const fn needs_material2(self) -> bool {
        self.0 & Self::models_needing(true).0 != 0
    }

    /// Whether any model needs the tangent stream.
    pub const fn needs_tangents(self) -> bool {
        self.0 & Self::models_needing(false).0 != 0
    }

    /// The models, in id order.
    pub fn models(self) -> Vec<MaterialModel> {
        MaterialModel::ALL
            .into_iter()
            .filter(|m| self.contains(*m))
            .collect()
    }

    /// "lambertian, ward-aniso" style.
    pub fn describe(self) -> String {
        let names: Vec<&str> = self.models().iter().map(|m| m.cli_name()).collect();
        if names.is_empty() {
            "no models".into()
        } else {
            names.join(", ")
        }
    }
}
