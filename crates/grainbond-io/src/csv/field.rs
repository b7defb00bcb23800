//! Writing one CSV field or line, with RFC 4180 quoting where needed.

use std::io::{self, Write};

/// Writes `text` as one field, quoted (with inner quotes doubled) only when necessary.
pub(super) fn write_text_field(w: &mut dyn Write, text: &str) -> io::Result<()> {
    let needs_quotes =
        text.contains([',', '"', '\n', '\r']) || text.starts_with([' ', '\t']) || text.ends_with([' ', '\t']);
    if needs_quotes { write!(w, "\"{}\"", text.replace('"', "\"\"")) } else { w.write_all(text.as_bytes()) }
}

/// Writes a header line from column names.
pub(super) fn write_header<'a>(w: &mut dyn Write, names: impl IntoIterator<Item = &'a str>) -> io::Result<()> {
    for (i, name) in names.into_iter().enumerate() {
        if i > 0 {
            w.write_all(b",")?;
        }
        write_text_field(w, name)?;
    }
    w.write_all(b"\n")
}

#[cfg(test)]
mod tests {
    use super::write_text_field;

    fn field(text: &str) -> String {
        let mut out = Vec::new();
        write_text_field(&mut out, text).unwrap();
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn quotes_only_when_needed() {
        assert_eq!(field("time_s"), "time_s");
        assert_eq!(field("force, N"), "\"force, N\"");
        assert_eq!(field("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(field("two\nlines"), "\"two\nlines\"");
        assert_eq!(field(" padded"), "\" padded\"");
    }
}
