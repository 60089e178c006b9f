//! The `ubershade` application: the command line ([`cli`], [`commands`])
//! and the editor ([`editor`]). A library as well as a binary so the UI
//! tests (egui_kittest) can drive the real editor.
//!
//! The modules depend one way: [`commands`] (which also starts the editor)
//! → [`editor`] → [`bench`] (the measurement both use) and [`scene_paths`].
//! The editor never imports from [`commands`].

pub mod bench;
pub mod cli;
pub mod commands;
pub mod editor;
pub mod scene_paths;
