//! The HTML file: a template with the CSS, the JavaScript viewer and the replay's JSON
//! inlined, written atomically.
//!
//! The viewer lives in `viewer.html`, `viewer.css` and `viewer.js` beside this file (plain
//! files, so an editor checks them); they are compiled in with `include_str!`.

use super::{Replay, ReplayError};
use std::path::Path;

const TEMPLATE: &str = include_str!("viewer.html");
const CSS: &str = include_str!("viewer.css");
const JS: &str = include_str!("viewer.js");

/// The `id` of the `<script type="application/json">` element that holds the data.
const DATA_ID: &str = "replay-data";

/// The whole HTML page for `replay`, as a string. Fails as [`Replay::validate`] does (an
/// empty replay is [`ReplayError::Empty`]).
pub fn render_html(replay: &Replay) -> Result<String, ReplayError> {
    replay.validate()?;
    let json = serde_json::to_string(replay).map_err(|e| {
        // Only non-string map keys or a failing Serialize impl can get here; neither exists.
        ReplayError::Scene(format!("the replay does not encode as JSON: {e}"))
    })?;
    // In JSON, `<` occurs only inside strings, where `\u003c` means the same: this keeps a
    // title or event text containing `</script>` from closing the data element.
    let json = json.replace('<', "\\u003c");
    let title = escape_html(&replay.title);
    let mut out = String::with_capacity(TEMPLATE.len() + CSS.len() + JS.len() + json.len());
    // Fill the template's markers in order, scanning only the template, so that nothing in
    // the inserted values is ever taken for a marker.
    let mut rest = TEMPLATE;
    for (marker, value) in [
        ("__TITLE__", title.as_str()),
        ("/*__CSS__*/", CSS),
        ("__DATA__", json.as_str()),
        ("/*__JS__*/", JS),
    ] {
        let (before, after) = rest
            .split_once(marker)
            .expect("viewer.html holds each marker once, in this order");
        out.push_str(before);
        out.push_str(value);
        rest = after;
    }
    out.push_str(rest);
    Ok(out)
}

/// Writes `replay` as one self-contained HTML file at `path` (no network access needed to
/// open it): to a temporary file in the same directory, renamed over `path` only when it is
/// complete, so a failure never leaves a partial file. Fails with [`ReplayError::Io`] (the
/// path and the I/O error) or as [`render_html`] does.
pub fn write_html(replay: &Replay, path: &Path) -> Result<(), ReplayError> {
    let html = render_html(replay)?;
    write_atomic(path, html.as_bytes())
}

/// The JSON text embedded in an HTML page written by [`write_html`], or `None` if the page
/// has none. Parse it with `serde_json::from_str::<Replay>`.
pub fn embedded_json(html: &str) -> Option<&str> {
    let open = format!("<script type=\"application/json\" id=\"{DATA_ID}\">");
    let start = html.find(&open)? + open.len();
    let len = html[start..].find("</script>")?;
    Some(&html[start..start + len])
}

/// `s` with the characters that HTML gives a meaning to escaped.
fn escape_html(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// [`crate::atomic::write_atomic`], with this module's error.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ReplayError> {
    crate::atomic::write_atomic(path, bytes).map_err(|e| ReplayError::Io {
        path: e.path,
        source: e.source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_markup() {
        assert_eq!(escape_html("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
    }

    #[test]
    fn template_has_each_marker_once() {
        for m in ["__TITLE__", "/*__CSS__*/", "__DATA__", "/*__JS__*/"] {
            assert_eq!(TEMPLATE.matches(m).count(), 1, "{m}");
            assert!(!CSS.contains(m) && !JS.contains(m), "{m}");
        }
    }
}
