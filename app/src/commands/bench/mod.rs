//! `ubershade bench`: the report it writes (`bench.json`, [`record`]) and
//! the charts drawn from it ([`charts`]).

pub mod charts;
pub mod record;
