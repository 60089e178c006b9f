//! The document's tests across its files.

mod history;
