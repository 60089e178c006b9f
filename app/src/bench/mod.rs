//! The measurement behind `ubershade bench` (`commands/bench/`) and the
//! editor's Performance window (`editor/windows/performance.rs`): the measuring
//! loops ([`measure`]: point lights; [`ibl`]: environment light, with the
//! per-model error table of [`ibl_models`]; [`convergence`]: the editor's
//! reference path until it converges; [`floor`]:
//! the g-buffer's physical limit), what they share ([`timing`]: how a
//! frame is timed and the renderer each starts from; [`image_error`]: RMSE
//! and FLIP against a reference) and the report they fill (`bench.json`,
//! [`record`]).
//! Shared by both, so it imports from neither.

pub mod convergence;
pub mod floor;
pub mod ibl;
pub mod ibl_models;
pub mod image_error;
pub mod measure;
pub mod record;
pub mod timing;
