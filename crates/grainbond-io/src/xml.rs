//! The small amount of XML text handling the VTK and SVG writers need.

/// Escapes `text` for use inside a double-quoted XML attribute.
pub(crate) fn escape_attribute(text: &str) -> String {
    let mut escaped = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => escaped.push_str("&amp;"),
            '<' => escaped.push_str("&lt;"),
            '>' => escaped.push_str("&gt;"),
            '"' => escaped.push_str("&quot;"),
            '\'' => escaped.push_str("&apos;"),
            '\t' => escaped.push_str("&#9;"),
            '\n' => escaped.push_str("&#10;"),
            '\r' => escaped.push_str("&#13;"),
            other => escaped.push(other),
        }
    }
    escaped
}

/// The first character of `text` that XML 1.0 cannot carry at all (even escaped), if any.
pub(crate) fn forbidden_char(text: &str) -> Option<char> {
    text.chars().find(|&c| c.is_control() && !matches!(c, '\t' | '\n' | '\r'))
}

#[cfg(test)]
mod tests {
    use super::{escape_attribute, forbidden_char};

    #[test]
    fn escapes_markup_and_quotes() {
        assert_eq!(escape_attribute("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
        assert_eq!(forbidden_char("fine name"), None);
        assert_eq!(forbidden_char("bell\u{7}"), Some('\u{7}'));
    }
}
