//! A small deterministic mutator of RON text: a mutant of a base input is fixed by a seed and an
//! index, so that any case of a fuzz run can be made again alone.
//!
//! A mutant carries one to three mutations, each drawn from [`Kind`] (weighted by
//! [`Kind::weight`]): delete or duplicate a field, retype a value, replace a number by an edge
//! value or a random scale of itself, swap two numbers, delete or duplicate an element of a list,
//! tuple, struct or map, truncate the text, insert garbage. The [`tokenize`]r knows just enough
//! RON for this: numbers, identifiers, strings (with escapes, raw and byte strings, chars),
//! brackets, `:`, `,`, comments (line and nested block); anything else is a one-character
//! [`TokenKind::Other`], so every text, garbage included, tokenizes.

use rand::seq::IndexedRandom;
use rand::{Rng, RngCore};
use rand_pcg::Pcg64;
use std::collections::BTreeMap;

/// The kinds of token the mutator tells apart.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TokenKind {
    /// A number literal, its sign included: `-1.5e-3`, `42`, `0x1f`.
    Number,
    /// An identifier or keyword: `Some`, `radius`, `inf`, `NaN`, `true`.
    Ident,
    /// A string or char literal, quotes included.
    Str,
    /// `(`, `[` or `{`.
    Open,
    /// `)`, `]` or `}`.
    Close,
    /// `:`.
    Colon,
    /// `,`.
    Comma,
    /// A line or block comment.
    Comment,
    /// A run of white space.
    Space,
    /// Any other character.
    Other,
}

/// A token: its kind and its byte range in the text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Token {
    /// What it is.
    pub kind: TokenKind,
    /// Its first byte.
    pub start: usize,
    /// One past its last byte.
    pub end: usize,
}

/// Splits RON text into tokens that cover it without gaps.
pub fn tokenize(text: &str) -> Vec<Token> {
    let bytes = text.as_bytes();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let (kind, end) = next_token(text, i);
        tokens.push(Token { kind, start: i, end });
        i = end;
    }
    tokens
}

/// The kind and end of the token starting at byte `i` (a char boundary) of `text`.
fn next_token(text: &str, i: usize) -> (TokenKind, usize) {
    let bytes = text.as_bytes();
    let at = |k: usize| bytes.get(k).copied().unwrap_or(0);
    let c = bytes[i];
    match c {
        b'(' | b'[' | b'{' => (TokenKind::Open, i + 1),
        b')' | b']' | b'}' => (TokenKind::Close, i + 1),
        b':' => (TokenKind::Colon, i + 1),
        b',' => (TokenKind::Comma, i + 1),
        b'"' | b'\'' => (TokenKind::Str, quoted_end(bytes, i + 1, c)),
        b'/' if at(i + 1) == b'/' => (TokenKind::Comment, text[i..].find('\n').map_or(text.len(), |n| i + n)),
        b'/' if at(i + 1) == b'*' => (TokenKind::Comment, block_comment_end(bytes, i + 2)),
        b'b' if at(i + 1) == b'"' => (TokenKind::Str, quoted_end(bytes, i + 2, b'"')),
        b'r' if at(i + 1) == b'"' || (at(i + 1) == b'#' && matches!(at(i + 2), b'"' | b'#')) => {
            (TokenKind::Str, raw_string_end(bytes, i + 1))
        }
        _ if c.is_ascii_whitespace() => (TokenKind::Space, run_end(bytes, i, |b| b.is_ascii_whitespace())),
        _ if starts_number(bytes, i) => (TokenKind::Number, number_end(bytes, i)),
        _ if c.is_ascii_alphabetic() || c == b'_' => {
            (TokenKind::Ident, run_end(bytes, i, |b| b.is_ascii_alphanumeric() || b == b'_'))
        }
        _ => (TokenKind::Other, i + text[i..].chars().next().map_or(1, char::len_utf8)),
    }
}

/// The end of the run of bytes from `i` that satisfy `keep`.
fn run_end(bytes: &[u8], i: usize, keep: impl Fn(u8) -> bool) -> usize {
    bytes[i..].iter().position(|&b| !keep(b)).map_or(bytes.len(), |n| i + n)
}

/// Whether a number starts at `i`: a digit, or a sign or point before one.
fn starts_number(bytes: &[u8], i: usize) -> bool {
    let digit = |k: usize| bytes.get(k).is_some_and(u8::is_ascii_digit);
    match bytes[i] {
        b'0'..=b'9' => true,
        b'.' => digit(i + 1),
        b'-' | b'+' => digit(i + 1) || (bytes.get(i + 1) == Some(&b'.') && digit(i + 2)),
        _ => false,
    }
}

/// The end of the number starting at `i`: digits, letters (exponents, hex digits, suffixes),
/// `_`, `.`, and a sign right after a decimal exponent's `e`.
fn number_end(bytes: &[u8], i: usize) -> usize {
    let hex = bytes[i..].starts_with(b"0x") || bytes[i..].starts_with(b"-0x") || bytes[i..].starts_with(b"+0x");
    let mut k = i + 1;
    while let Some(&b) = bytes.get(k) {
        let exponent_sign = matches!(b, b'+' | b'-') && !hex && matches!(bytes[k - 1], b'e' | b'E');
        if !(b.is_ascii_alphanumeric() || b == b'_' || b == b'.' || exponent_sign) {
            break;
        }
        k += 1;
    }
    k
}

/// The end of a literal opened by `quote` whose body starts at `i`: past the closing quote, or
/// the end of the text if it is never closed; a backslash escapes the next byte.
fn quoted_end(bytes: &[u8], mut i: usize, quote: u8) -> usize {
    while i < bytes.len() {
        match bytes[i] {
            b'\\' => i += 2,
            b if b == quote => return i + 1,
            _ => i += 1,
        }
    }
    bytes.len()
}

/// The end of a raw string `r#"..."#` whose hashes start at `i`.
fn raw_string_end(bytes: &[u8], i: usize) -> usize {
    let hashes = run_end(bytes, i, |b| b == b'#') - i;
    let body = i + hashes + 1;
    let mut closing = vec![b'"'];
    closing.extend(std::iter::repeat_n(b'#', hashes));
    bytes[body.min(bytes.len())..]
        .windows(closing.len())
        .position(|w| w == closing.as_slice())
        .map_or(bytes.len(), |n| body + n + closing.len())
}

/// The end of a block comment (RON's nest) whose body starts at `i`.
fn block_comment_end(bytes: &[u8], mut i: usize) -> usize {
    let mut depth = 1;
    while i < bytes.len() {
        if bytes[i..].starts_with(b"/*") {
            depth += 1;
            i += 2;
        } else if bytes[i..].starts_with(b"*/") {
            depth -= 1;
            i += 2;
            if depth == 0 {
                return i;
            }
        } else {
            i += 1;
        }
    }
    bytes.len()
}

/// The ways a mutant differs from its base.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Delete a field (`name: value`, or a map's `"key": value`) with its value and comma.
    DeleteField,
    /// Write a field a second time.
    DuplicateField,
    /// A number becomes a string, an identifier, a tuple or a list; anything else a number.
    Retype,
    /// A number becomes an edge value ([`EDGE_NUMBERS`]).
    EdgeNumber,
    /// A number is multiplied by a random power of ten between 1e-6 and 1e6.
    ScaleNumber,
    /// Two different numbers trade places.
    SwapNumbers,
    /// Delete an element of a list, tuple, struct or map.
    DeleteElement,
    /// Write an element of a list, tuple, struct or map a second time.
    DuplicateElement,
    /// Cut the text at a random byte.
    Truncate,
    /// Insert a few garbage characters at a random place.
    Garbage,
}

/// The values [`Kind::EdgeNumber`] draws from.
pub const EDGE_NUMBERS: [&str; 14] = [
    "0",
    "-0.0",
    "1e308",
    "-1e308",
    "5e-324",
    "1e-320",
    "NaN",
    "inf",
    "-inf",
    "-1",
    "4294967295",
    "4294967296",
    "18446744073709551615",
    "1e15",
];

/// What [`Kind::Garbage`] inserts: brackets, quotes, separators, control and wide characters.
const GARBAGE: [&str; 16] =
    ["(", ")", "[", "]", "{", "}", "\"", "'", ":", ",", "\\", "/*", "\0", "\u{7f}", "é", "\u{1F600}"];

impl Kind {
    /// Every kind, in declaration order.
    pub const ALL: [Kind; 10] = [
        Kind::DeleteField,
        Kind::DuplicateField,
        Kind::Retype,
        Kind::EdgeNumber,
        Kind::ScaleNumber,
        Kind::SwapNumbers,
        Kind::DeleteElement,
        Kind::DuplicateElement,
        Kind::Truncate,
        Kind::Garbage,
    ];

    /// Its name in case descriptions.
    pub fn name(self) -> &'static str {
        match self {
            Kind::DeleteField => "delete-field",
            Kind::DuplicateField => "duplicate-field",
            Kind::Retype => "retype",
            Kind::EdgeNumber => "edge-number",
            Kind::ScaleNumber => "scale-number",
            Kind::SwapNumbers => "swap-numbers",
            Kind::DeleteElement => "delete-element",
            Kind::DuplicateElement => "duplicate-element",
            Kind::Truncate => "truncate",
            Kind::Garbage => "garbage",
        }
    }

    /// How often it is drawn, relative to the others: the number mutations, which keep the text
    /// parseable and reach the engine, most; truncation and garbage, which mostly test the
    /// parser, least.
    pub fn weight(self) -> u32 {
        match self {
            Kind::EdgeNumber => 4,
            Kind::ScaleNumber => 3,
            Kind::DeleteField | Kind::Retype | Kind::SwapNumbers | Kind::DeleteElement | Kind::DuplicateElement => 2,
            Kind::DuplicateField | Kind::Truncate | Kind::Garbage => 1,
        }
    }

    /// Applies this kind of mutation to `text`; `None` if the text offers no place for it (no
    /// number to swap, no field to delete).
    pub fn apply(self, text: &str, rng: &mut Pcg64) -> Option<Mutation> {
        let tokens = tokenize(text);
        let parsed = Parsed::new(text, &tokens);
        let mutation = match self {
            Kind::DeleteField => parsed.delete_field(rng),
            Kind::DuplicateField => parsed.duplicate_field(rng),
            Kind::Retype => parsed.retype(rng),
            Kind::EdgeNumber => parsed.edge_number(rng),
            Kind::ScaleNumber => parsed.scale_number(rng),
            Kind::SwapNumbers => parsed.swap_numbers(rng),
            Kind::DeleteElement => parsed.delete_element(rng),
            Kind::DuplicateElement => parsed.duplicate_element(rng),
            Kind::Truncate => parsed.truncate(rng),
            Kind::Garbage => Some(parsed.garbage(rng)),
        }?;
        Some(Mutation { description: format!("{} {}", self.name(), mutation.description), ..mutation })
    }

    /// Draws a kind by weight.
    fn draw(rng: &mut Pcg64) -> Kind {
        let total: u32 = Kind::ALL.iter().map(|k| k.weight()).sum();
        let mut pick = rng.random_range(0..total);
        for kind in Kind::ALL {
            if pick < kind.weight() {
                return kind;
            }
            pick -= kind.weight();
        }
        unreachable!("the draw is below the total weight")
    }
}

/// One applied mutation: the text it gave and what it did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mutation {
    /// The mutated text.
    pub text: String,
    /// What was done, e.g. "edge-number 0.002 -> NaN in `particles.radius` at byte 412".
    pub description: String,
}

/// A mutant: its text and the mutations that made it, in order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mutant {
    /// The mutated text.
    pub text: String,
    /// One description per mutation.
    pub mutations: Vec<String>,
}

/// Mutant `index` of `base` under `seed`: one to three mutations, drawn from a generator seeded
/// by `(seed, index)` alone, so that it can be made again without the others.
pub fn mutant(base: &str, seed: u64, index: u64) -> Mutant {
    let mut rng = case_rng(seed, index);
    let count = rng.random_range(1..=3);
    let mut text = base.to_string();
    let mut mutations = Vec::new();
    for _ in 0..count {
        let mutation = loop {
            if let Some(m) = Kind::draw(&mut rng).apply(&text, &mut rng) {
                break m;
            }
        };
        text = mutation.text;
        mutations.push(mutation.description);
    }
    Mutant { text, mutations }
}

/// The generator of case `(seed, index)`: the pair is the PCG state (distinct pairs, distinct
/// states), on the generator's default stream.
pub fn case_rng(seed: u64, index: u64) -> Pcg64 {
    const DEFAULT_STREAM: u128 = 0xa02b_dbf7_bb3c_0a7a_c28f_a16a_64ab_f96f;
    let mut rng = Pcg64::new((u128::from(seed) << 64) | u128::from(index), DEFAULT_STREAM);
    rng.next_u64(); // one step, so that the first output mixes both halves of the state
    rng
}

/// A value or field: its byte range and the index of its first significant token.
#[derive(Clone, Copy, Debug)]
struct Span {
    start: usize,
    end: usize,
    first: usize,
}

/// A text with its significant tokens (no spaces, no comments) and the structure the
/// mutations need: fields, values, sequence elements, numbers.
struct Parsed<'a> {
    text: &'a str,
    tokens: Vec<Token>,
    /// For each opening bracket, the index of the one that closes it, if any.
    partner: Vec<Option<usize>>,
}

impl<'a> Parsed<'a> {
    /// Keeps the significant tokens of `text` and pairs their brackets (any closing bracket
    /// closes the innermost open one; an unmatched closing bracket is left alone).
    fn new(text: &'a str, all: &[Token]) -> Self {
        let tokens: Vec<Token> =
            all.iter().copied().filter(|t| !matches!(t.kind, TokenKind::Space | TokenKind::Comment)).collect();
        let mut partner = vec![None; tokens.len()];
        let mut open = Vec::new();
        for (k, t) in tokens.iter().enumerate() {
            match t.kind {
                TokenKind::Open => open.push(k),
                TokenKind::Close => {
                    if let Some(o) = open.pop() {
                        partner[o] = Some(k);
                    }
                }
                _ => {}
            }
        }
        Self { text, tokens, partner }
    }

    /// The source of significant token `k`.
    fn source(&self, k: usize) -> &'a str {
        &self.text[self.tokens[k].start..self.tokens[k].end]
    }

    /// The index of the bracket that closes the one at `k`, if any.
    fn matching(&self, k: usize) -> Option<usize> {
        self.partner[k]
    }

    /// The value starting at significant token `k`: a bracketed group, an identifier with its
    /// group (`Some(..)`, `Fixed(..)`), or a single token; `None` where no value can start or
    /// its brackets never close.
    fn value_at(&self, k: usize) -> Option<Span> {
        let token = self.tokens.get(k)?;
        let last = match token.kind {
            TokenKind::Open => self.matching(k)?,
            TokenKind::Ident if self.tokens.get(k + 1).is_some_and(|t| t.kind == TokenKind::Open) => {
                self.matching(k + 1)?
            }
            TokenKind::Number | TokenKind::Ident | TokenKind::Str => k,
            _ => return None,
        };
        Some(Span { start: token.start, end: self.tokens[last].end, first: k })
    }

    /// Every field: a key (identifier or string) then `:` then a value; the span runs from the
    /// key to the end of the value.
    fn fields(&self) -> Vec<Span> {
        (0..self.tokens.len().saturating_sub(2))
            .filter(|&k| matches!(self.tokens[k].kind, TokenKind::Ident | TokenKind::Str))
            .filter(|&k| self.tokens[k + 1].kind == TokenKind::Colon)
            .filter_map(|k| self.value_at(k + 2).map(|v| Span { start: self.tokens[k].start, end: v.end, first: k }))
            .collect()
    }

    /// Every value that follows a `:` or stands alone as a sequence element.
    fn values(&self) -> Vec<Span> {
        let after_colon = (1..self.tokens.len())
            .filter(|&k| self.tokens[k - 1].kind == TokenKind::Colon)
            .filter_map(|k| self.value_at(k));
        let elements = self.elements().into_iter().filter_map(|e| self.value_at(e.first).filter(|v| v.end == e.end));
        after_colon.chain(elements).collect()
    }

    /// Every element of every closed bracket group: the significant tokens between its
    /// top-level commas (empty ones, as after a trailing comma, left out).
    fn elements(&self) -> Vec<Span> {
        let mut elements = Vec::new();
        for open in 0..self.tokens.len() {
            let Some(close) = self.matching(open) else { continue };
            let (mut first, mut k) = (open + 1, open + 1);
            while k <= close {
                let kind = self.tokens[k].kind;
                if k == close || kind == TokenKind::Comma {
                    if first < k {
                        elements.push(Span { start: self.tokens[first].start, end: self.tokens[k - 1].end, first });
                    }
                    first = k + 1;
                    k += 1;
                } else if kind == TokenKind::Open {
                    k = self.matching(k).map_or(close, |m| m + 1);
                } else {
                    k += 1;
                }
            }
        }
        elements
    }

    /// The indices of the number tokens, but `except`, grouped by the path of the fields
    /// around them (`particles.radius`, `runner.rows`): drawing a group first, then a number in
    /// it, reaches every field as often, however many numbers a recorded table holds.
    fn number_groups(&self, except: Option<usize>) -> Vec<Vec<usize>> {
        let fields = self.fields(); // in order of their starts
        let mut groups: BTreeMap<String, Vec<usize>> = BTreeMap::new();
        let (mut around, mut next): (Vec<Span>, usize) = (Vec::new(), 0);
        for (k, token) in self.tokens.iter().enumerate() {
            while around.last().is_some_and(|f| f.end <= token.start) {
                around.pop();
            }
            while next < fields.len() && fields[next].start <= token.start {
                around.push(fields[next]);
                next += 1;
            }
            if token.kind == TokenKind::Number && Some(k) != except {
                let path: Vec<&str> = around.iter().map(|f| self.key(f.first)).collect();
                groups.entry(path.join(".")).or_default().push(k);
            }
        }
        groups.into_values().collect()
    }

    /// A number token, but `except`, drawn group by group ([`Parsed::number_groups`]).
    fn choose_number(&self, rng: &mut Pcg64, except: Option<usize>) -> Option<usize> {
        self.number_groups(except).choose(rng)?.choose(rng).copied()
    }

    /// The text with bytes `start..end` replaced by `with`.
    fn replaced(&self, start: usize, end: usize, with: &str) -> String {
        format!("{}{with}{}", &self.text[..start], &self.text[end..])
    }

    /// The end of `span` with the comma that follows it, if one does.
    fn end_with_comma(&self, span: Span) -> usize {
        let next = self.tokens.iter().find(|t| t.start >= span.end);
        next.filter(|t| t.kind == TokenKind::Comma).map_or(span.end, |t| t.end)
    }

    /// Where byte `at` lies, for a description: "in `a.b` at byte N", the keys of the fields
    /// around it, outermost first.
    fn place(&self, at: usize) -> String {
        let keys: Vec<&str> =
            self.fields().into_iter().filter(|f| f.start <= at && at < f.end).map(|f| self.key(f.first)).collect();
        if keys.is_empty() { format!("at byte {at}") } else { format!("in `{}` at byte {at}", keys.join(".")) }
    }

    /// A field key without its quotes.
    fn key(&self, k: usize) -> &'a str {
        self.source(k).trim_matches('"')
    }

    /// [`Kind::DeleteField`].
    fn delete_field(&self, rng: &mut Pcg64) -> Option<Mutation> {
        let field = *self.fields().choose(rng)?;
        Some(Mutation {
            text: self.replaced(field.start, self.end_with_comma(field), ""),
            description: format!("`{}` {}", self.key(field.first), self.place(field.start)),
        })
    }

    /// [`Kind::DuplicateField`].
    fn duplicate_field(&self, rng: &mut Pcg64) -> Option<Mutation> {
        let field = *self.fields().choose(rng)?;
        let copy = format!("{}, ", &self.text[field.start..field.end]);
        Some(Mutation {
            text: self.replaced(field.start, field.start, &copy),
            description: format!("`{}` {}", self.key(field.first), self.place(field.start)),
        })
    }

    /// [`Kind::Retype`].
    fn retype(&self, rng: &mut Pcg64) -> Option<Mutation> {
        let value = *self.values().choose(rng)?;
        let old = &self.text[value.start..value.end];
        let new = if value.end == self.tokens[value.first].end && self.tokens[value.first].kind == TokenKind::Number {
            match rng.random_range(0..4) {
                0 => format!("\"{old}\""),
                1 => format!("n{}", old.replace(['-', '+', '.'], "_")),
                2 => format!("({old})"),
                _ => format!("[{old}]"),
            }
        } else {
            let inside = |t: &&Token| t.kind == TokenKind::Number && t.start >= value.start && t.end <= value.end;
            let inner = self.tokens.iter().find(inside);
            inner.map_or_else(|| "1".to_string(), |t| self.text[t.start..t.end].to_string())
        };
        Some(Mutation {
            text: self.replaced(value.start, value.end, &new),
            description: format!("{} -> {} {}", abbreviate(old), abbreviate(&new), self.place(value.start)),
        })
    }

    /// [`Kind::EdgeNumber`].
    fn edge_number(&self, rng: &mut Pcg64) -> Option<Mutation> {
        let k = self.choose_number(rng, None)?;
        let new = *EDGE_NUMBERS.choose(rng)?;
        Some(self.number_replaced(k, new))
    }

    /// [`Kind::ScaleNumber`].
    fn scale_number(&self, rng: &mut Pcg64) -> Option<Mutation> {
        let k = self.choose_number(rng, None)?;
        let old: f64 = self.source(k).replace('_', "").parse().unwrap_or(1.0);
        let factor = 10f64.powi(rng.random_range(-6..=6));
        Some(self.number_replaced(k, &format!("{:e}", old * factor)))
    }

    /// Number token `k` replaced by `new`.
    fn number_replaced(&self, k: usize, new: &str) -> Mutation {
        let t = self.tokens[k];
        Mutation {
            text: self.replaced(t.start, t.end, new),
            description: format!("{} -> {new} {}", self.source(k), self.place(t.start)),
        }
    }

    /// [`Kind::SwapNumbers`].
    fn swap_numbers(&self, rng: &mut Pcg64) -> Option<Mutation> {
        let first = self.choose_number(rng, None)?;
        let second = self.choose_number(rng, Some(first))?;
        let (a, b) = (first.min(second), first.max(second));
        if self.source(a) == self.source(b) {
            return None; // swapping equal numbers changes nothing
        }
        let (ta, tb) = (self.tokens[a], self.tokens[b]);
        let text = format!(
            "{}{}{}{}{}",
            &self.text[..ta.start],
            self.source(b),
            &self.text[ta.end..tb.start],
            self.source(a),
            &self.text[tb.end..]
        );
        let description =
            format!("{} {} <-> {} {}", self.source(a), self.place(ta.start), self.source(b), self.place(tb.start));
        Some(Mutation { text, description })
    }

    /// [`Kind::DeleteElement`].
    fn delete_element(&self, rng: &mut Pcg64) -> Option<Mutation> {
        let element = *self.elements().choose(rng)?;
        let old = &self.text[element.start..element.end];
        Some(Mutation {
            text: self.replaced(element.start, self.end_with_comma(element), ""),
            description: format!("{} {}", abbreviate(old), self.place(element.start)),
        })
    }

    /// [`Kind::DuplicateElement`].
    fn duplicate_element(&self, rng: &mut Pcg64) -> Option<Mutation> {
        let element = *self.elements().choose(rng)?;
        let old = &self.text[element.start..element.end];
        Some(Mutation {
            text: self.replaced(element.start, element.start, &format!("{old}, ")),
            description: format!("{} {}", abbreviate(old), self.place(element.start)),
        })
    }

    /// A random char boundary of the text, `end` included or not.
    fn boundary(&self, rng: &mut Pcg64, end: bool) -> usize {
        let mut at = rng.random_range(0..self.text.len() + usize::from(end));
        while !self.text.is_char_boundary(at) {
            at -= 1;
        }
        at
    }

    /// [`Kind::Truncate`]: the text cut at a random char boundary; `None` for an empty text.
    fn truncate(&self, rng: &mut Pcg64) -> Option<Mutation> {
        if self.text.is_empty() {
            return None;
        }
        let at = self.boundary(rng, false);
        Some(Mutation { text: self.text[..at].to_string(), description: self.place(at) })
    }

    /// [`Kind::Garbage`]: one to four pieces of [`GARBAGE`] inserted at a random char boundary.
    fn garbage(&self, rng: &mut Pcg64) -> Mutation {
        let at = self.boundary(rng, true);
        let count = rng.random_range(1..=4);
        let junk: String = (0..count).map(|_| GARBAGE[rng.random_range(0..GARBAGE.len())]).collect();
        Mutation { text: self.replaced(at, at, &junk), description: format!("{junk:?} {}", self.place(at)) }
    }
}

/// A source excerpt for a description: on one line, at most 40 characters.
fn abbreviate(source: &str) -> String {
    let flat: String = source.split_whitespace().collect::<Vec<_>>().join(" ");
    if flat.chars().count() <= 40 { flat } else { format!("{}...", flat.chars().take(37).collect::<String>()) }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = r#"S(a: 1.5, b: "x\"y", // note
    c: [1, 2, 3], d: Some((-2e-3, 4)), /* block /* nested */ */ e: inf)"#;

    /// The sources of the tokens of `text` of kind `kind`.
    fn sources(text: &str, kind: TokenKind) -> Vec<&str> {
        tokenize(text).into_iter().filter(|t| t.kind == kind).map(|t| &text[t.start..t.end]).collect()
    }

    /// Applies `kind` with generator `seed` until it succeeds (it must, on SMALL).
    fn apply(kind: Kind, seed: u64) -> Mutation {
        kind.apply(SMALL, &mut case_rng(seed, 0)).expect("SMALL offers a place for every kind")
    }

    #[test]
    fn tokens_cover_the_text_and_tell_kinds_apart() {
        let tokens = tokenize(SMALL);
        assert_eq!(tokens.iter().map(|t| &SMALL[t.start..t.end]).collect::<String>(), SMALL);
        assert_eq!(sources(SMALL, TokenKind::Number), ["1.5", "1", "2", "3", "-2e-3", "4"]);
        assert_eq!(sources(SMALL, TokenKind::Str), [r#""x\"y""#]);
        assert_eq!(sources(SMALL, TokenKind::Ident), ["S", "a", "b", "c", "d", "Some", "e", "inf"]);
        assert_eq!(sources(SMALL, TokenKind::Comment), ["// note", "/* block /* nested */ */"]);
    }

    #[test]
    fn raw_strings_and_garbage_tokenize() {
        let text = "r#\"a \"quoted\" b\"# 0x1F é\u{0}";
        assert_eq!(sources(text, TokenKind::Str), ["r#\"a \"quoted\" b\"#"]);
        assert_eq!(sources(text, TokenKind::Number), ["0x1F"]);
        assert_eq!(sources(text, TokenKind::Other), ["é", "\u{0}"]);
        for cut in (0..SMALL.len()).filter(|&k| SMALL.is_char_boundary(k)) {
            let tokens = tokenize(&SMALL[..cut]);
            assert_eq!(tokens.last().map_or(0, |t| t.end), cut);
        }
    }

    #[test]
    fn a_mutant_is_fixed_by_its_seed_and_index() {
        assert_eq!(mutant(SMALL, 7, 3), mutant(SMALL, 7, 3));
        let distinct: std::collections::BTreeSet<String> = (0..50).map(|i| mutant(SMALL, 7, i).text).collect();
        assert!(distinct.len() > 40, "{} distinct mutants of 50", distinct.len());
        assert_ne!(mutant(SMALL, 7, 3), mutant(SMALL, 8, 3));
        assert!((0..50).all(|i| (1..=3).contains(&mutant(SMALL, 1, i).mutations.len())));
    }

    #[test]
    fn delete_field_removes_a_key_its_value_and_comma() {
        let fields = ["a: 1.5,", "b: \"x\\\"y\",", "c: [1, 2, 3],", "d: Some((-2e-3, 4)),", "e: inf"];
        for seed in 0..20 {
            let m = apply(Kind::DeleteField, seed);
            assert!(fields.iter().any(|f| m.text == SMALL.replacen(f, "", 1)), "{m:?}");
        }
    }

    #[test]
    fn duplicate_field_writes_one_twice() {
        for seed in 0..20 {
            let m = apply(Kind::DuplicateField, seed);
            let key = m.description.split('`').nth(1).unwrap();
            assert_eq!(m.text.matches(&format!("{key}: ")).count(), 2, "{m:?}");
        }
    }

    #[test]
    fn retype_turns_numbers_into_other_kinds_and_back() {
        let text = "(a: 2.5, b: Auto(0.1))";
        let outcomes: std::collections::BTreeSet<String> =
            (0..60).filter_map(|s| Kind::Retype.apply(text, &mut case_rng(s, 0))).map(|m| m.text).collect();
        for expected in [
            "(a: \"2.5\", b: Auto(0.1))",
            "(a: n2_5, b: Auto(0.1))",
            "(a: (2.5), b: Auto(0.1))",
            "(a: [2.5], b: Auto(0.1))",
            "(a: 2.5, b: 0.1)",
        ] {
            assert!(outcomes.contains(expected), "{expected} not among {outcomes:?}");
        }
    }

    #[test]
    fn edge_and_scaled_numbers_replace_one_number() {
        for seed in 0..20 {
            let m = apply(Kind::EdgeNumber, seed);
            let new = m.description.split(" -> ").nth(1).unwrap().split(' ').next().unwrap();
            assert!(EDGE_NUMBERS.contains(&new), "{m:?}");
            assert!(m.text.contains(new));
        }
        let scaled = Kind::ScaleNumber.apply("(a: 2.0)", &mut case_rng(1, 0)).unwrap();
        let value: f64 = scaled.text[4..scaled.text.len() - 1].parse().unwrap();
        let exponent = (value / 2.0).log10();
        assert!((exponent - exponent.round()).abs() < 1e-9 && exponent.abs() <= 6.0, "{scaled:?}");
    }

    #[test]
    fn numbers_are_drawn_field_by_field() {
        let table: Vec<String> = (0..100).map(|i| i.to_string()).collect();
        let text = format!("(rows: [{}], dt: 5.5)", table.join(", "));
        let hits = (0..200)
            .filter_map(|s| Kind::EdgeNumber.apply(&text, &mut case_rng(s, 0)))
            .filter(|m| m.description.contains("in `dt`"))
            .count();
        assert!((70..130).contains(&hits), "dt drawn {hits} times of 200");
    }

    #[test]
    fn swap_exchanges_two_numbers() {
        let m = Kind::SwapNumbers.apply("(1, 22)", &mut case_rng(0, 0)).unwrap();
        assert_eq!(m.text, "(22, 1)");
        assert!(Kind::SwapNumbers.apply("(1)", &mut case_rng(0, 0)).is_none());
    }

    #[test]
    fn elements_are_deleted_and_duplicated_whole() {
        let text = "[(1, 2), 3]";
        let deleted: std::collections::BTreeSet<String> =
            (0..40).filter_map(|s| Kind::DeleteElement.apply(text, &mut case_rng(s, 0))).map(|m| m.text).collect();
        let expected = ["[ 3]", "[(1, 2), ]", "[( 2), 3]", "[(1, ), 3]"];
        assert_eq!(deleted, expected.iter().map(|s| s.to_string()).collect());
        let duplicated: std::collections::BTreeSet<String> =
            (0..40).filter_map(|s| Kind::DuplicateElement.apply(text, &mut case_rng(s, 0))).map(|m| m.text).collect();
        let expected = ["[(1, 2), (1, 2), 3]", "[(1, 2), 3, 3]", "[(1, 1, 2), 3]", "[(1, 2, 2), 3]"];
        assert_eq!(duplicated, expected.iter().map(|s| s.to_string()).collect());
    }

    #[test]
    fn truncate_and_garbage_keep_valid_text() {
        let text = "(a: \"é\u{1F600}\")";
        for seed in 0..40 {
            let cut = Kind::Truncate.apply(text, &mut case_rng(seed, 0)).unwrap();
            assert!(text.starts_with(&cut.text) && cut.text.len() < text.len());
            let junk = Kind::Garbage.apply(text, &mut case_rng(seed, 0)).unwrap();
            assert!(junk.text.len() > text.len());
        }
        assert!(Kind::Truncate.apply("", &mut case_rng(0, 0)).is_none());
    }
}
