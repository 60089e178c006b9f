//! The one-line text field the editor's forms share: a label, then the
//! field it names (for screen readers, and for `get_by_label` in tests).

use eframe::egui;

/// `label`, then a one-line field editing `text` of `width` points with
/// the greyed `hint` while it is empty; the field's response.
pub fn labelled_text_field(
    ui: &mut egui::Ui,
    label: &str,
    text: &mut String,
    (hint, width): (&str, f32),
) -> egui::Response {
    let label = ui.label(label);
    ui.add(
        egui::TextEdit::singleline(text)
            .hint_text(hint)
            .desired_width(width),
    )
    .labelled_by(label.id)
}
