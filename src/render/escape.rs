//! Text inside SVG elements.

/// `s` with `&`, `<` and `>` escaped for SVG text.
pub(crate) fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
