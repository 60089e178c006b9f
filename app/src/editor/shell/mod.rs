//! The editor's shell around its panels: the View menu (`view_menu.rs`),
//! the status bar (`status_bar.rs`) and the window test's report of what
//! is shown (`ui_report.rs`).

pub mod status_bar;
pub mod ui_report;
pub mod view_menu;
