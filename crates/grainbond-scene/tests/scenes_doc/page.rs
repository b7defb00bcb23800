//! Reading docs/scenes.md: its sections, the type each names, their RON blocks and the examples
//! of their tables.

/// A section of the page: a heading and the text up to the next heading.
pub struct Section<'a> {
    /// The heading's line, without its `#`s.
    pub heading: &'a str,
    /// The type it documents: the first word in backticks of a level-3 heading.
    pub type_name: Option<&'a str>,
    /// The text under the heading.
    pub text: String,
}

/// The page's sections, in order (the text before the first heading is left out).
pub fn sections(page: &str) -> Vec<Section<'_>> {
    let mut out: Vec<Section> = Vec::new();
    let mut in_code = false;
    for line in page.lines() {
        if line.starts_with("```") {
            in_code = !in_code;
        }
        if !in_code && line.starts_with('#') {
            let heading = line.trim_start_matches('#').trim();
            let type_name = line.starts_with("### ").then(|| first_code(heading)).flatten();
            out.push(Section { heading, type_name, text: String::new() });
        } else if let Some(section) = out.last_mut() {
            section.text.push_str(line);
            section.text.push('\n');
        }
    }
    out
}

/// The first word in backticks of `text`.
fn first_code(text: &str) -> Option<&str> {
    let start = text.find('`')? + 1;
    let end = start + text[start..].find('`')?;
    Some(&text[start..end])
}

/// Whether `text` names `identifier` in backticks.
pub fn names(text: &str, identifier: &str) -> bool {
    text.contains(&format!("`{identifier}`"))
}

/// The ```ron blocks of `text`.
pub fn ron_blocks(text: &str) -> Vec<String> {
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in text.lines() {
        match (&mut current, line.trim_end()) {
            (None, "```ron") => current = Some(String::new()),
            (Some(block), "```") => {
                blocks.push(std::mem::take(block));
                current = None;
            }
            (Some(block), _) => {
                block.push_str(line);
                block.push('\n');
            }
            (None, _) => {}
        }
    }
    blocks
}

/// A row of a reference table: the field or variant it documents and its example.
pub struct Row<'a> {
    /// The first word in backticks of the first cell (`strength` of "`strength` (of `FromStrength`)").
    pub key: &'a str,
    /// The last cell, without its backticks.
    pub example: &'a str,
}

/// The rows of the tables of `text` whose first cell starts with a word in backticks.
pub fn rows(text: &str) -> Vec<Row<'_>> {
    text.lines()
        .filter(|line| line.starts_with("| `"))
        .filter_map(|line| {
            let cells: Vec<&str> = line.trim().trim_matches('|').split('|').map(str::trim).collect();
            let key = first_code(cells.first()?)?;
            let example = cells.last()?.strip_prefix('`')?.strip_suffix('`')?;
            Some(Row { key, example })
        })
        .collect()
}

/// `block`, a struct written in RON (`Name(a: 1, b: 2)` or `(a: 1, b: 2)`), with the field
/// `example` (`b: 3`) in place of its field of that name, or added; `None` where `block` is not
/// a struct in parentheses or `example` not `name: value`.
pub fn with_field(block: &str, example: &str) -> Option<String> {
    let (key, _) = example.split_once(':')?;
    let text = without_comments(block);
    let (open, close) = (text.find('(')?, text.rfind(')')?);
    let head = text[..open].trim();
    let mut fields: Vec<&str> = split_top_level(&text[open + 1..close])
        .into_iter()
        .map(str::trim)
        .filter(|f| !f.is_empty() && f.split(':').next().map(str::trim) != Some(key.trim()))
        .collect();
    fields.push(example);
    Some(format!("{head}({})", fields.join(", ")))
}

/// `text` without its `//` comments (outside texts in quotes).
fn without_comments(text: &str) -> String {
    text.lines()
        .map(|line| {
            let mut quoted = false;
            let mut previous = ' ';
            for (k, c) in line.char_indices() {
                match c {
                    '"' if previous != '\\' => quoted = !quoted,
                    '/' if !quoted && previous == '/' => return &line[..k - 1],
                    _ => {}
                }
                previous = c;
            }
            line
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// `text` cut at its commas outside brackets and quotes.
fn split_top_level(text: &str) -> Vec<&str> {
    let (mut parts, mut depth, mut quoted, mut start, mut previous) = (Vec::new(), 0i32, false, 0, ' ');
    for (k, c) in text.char_indices() {
        match c {
            '"' if previous != '\\' => quoted = !quoted,
            '(' | '[' | '{' if !quoted => depth += 1,
            ')' | ']' | '}' if !quoted => depth -= 1,
            ',' if !quoted && depth == 0 => {
                parts.push(&text[start..k]);
                start = k + 1;
            }
            _ => {}
        }
        previous = c;
    }
    parts.push(&text[start..]);
    parts
}

#[test]
fn a_field_replaces_its_namesake_or_joins_the_struct() {
    let block = "Scene(\n    name: \"a, b\", // a comment\n    stages: [Run((duration: 1.0))],\n)\n";
    assert_eq!(
        with_field(block, "stages: []").as_deref(),
        Some("Scene(name: \"a, b\", stages: [])"),
        "the field of that name is replaced"
    );
    assert_eq!(
        with_field("(a: (1, 2))", "b: Some(3)").as_deref(),
        Some("(a: (1, 2), b: Some(3))"),
        "a new field is added"
    );
    assert_eq!(with_field("(a: 1)", "no colon"), None);
}

#[test]
fn sections_name_their_type_and_rows_their_key() {
    let page = "# Title\n## Part\n### `Thing`: a thing\n| `a` (of `B`) | m | `a: 1` |\n```ron\n(a: 1)\n```\n";
    let sections = sections(page);
    assert_eq!(sections.len(), 3);
    assert_eq!(sections[1].type_name, None, "a level-2 heading documents no type");
    assert_eq!(sections[2].type_name, Some("Thing"));
    let rows = rows(&sections[2].text);
    assert_eq!((rows[0].key, rows[0].example), ("a", "a: 1"));
    assert_eq!(ron_blocks(&sections[2].text), vec!["(a: 1)\n".to_string()]);
}
