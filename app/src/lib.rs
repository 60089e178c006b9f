//! The `ubershade` application: the command line ([`cli`], [`commands`])
//! and the editor ([`editor`]). A library as well as a binary so the UI
//! tests (egui_kittest) can drive the real editor.

pub mod cli;
pub mod commands;
pub mod editor;
