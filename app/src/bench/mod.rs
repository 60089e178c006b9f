//! The measurement behind `ubershade bench` (`commands/bench/`) and the
//! editor's Performance window (`editor/performance.rs`): the measuring
//! loop ([`measure`]) and the report it fills (`bench.json`, [`record`]).
//! Shared by both, so it imports from neither.

pub mod measure;
pub mod record;
