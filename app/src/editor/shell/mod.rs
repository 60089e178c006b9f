//! The editor's shell around its panels: the command table
//! (`commands.rs`), the menu bar (`menus.rs`, the View menu in
//! `view_menu.rs`), the status bar (`status_bar.rs`) and the window test's
//! report of what is shown (`ui_report.rs`).

pub mod commands;
pub mod menus;
pub mod status_bar;
pub mod ui_report;
pub mod view_menu;
