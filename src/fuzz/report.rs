//! Tables and lists of fuzz outcomes, in Markdown: outcomes per base and class, and the
//! distinct failures, each with its count and a case that reproduces it.

use super::harness::{Class, Outcome, Record};
use std::collections::BTreeMap;
use std::fmt::Write;

/// A Markdown table: one row per base (in order of first appearance) and a total, one column
/// per class, and the longest time a case that ended took (to judge the bound by).
pub fn outcome_table(records: &[Record]) -> String {
    let mut bases: Vec<&str> = Vec::new();
    let mut counts: BTreeMap<(&str, Class), usize> = BTreeMap::new();
    let mut longest: BTreeMap<&str, u64> = BTreeMap::new();
    for r in records {
        if !bases.contains(&r.id.base.as_str()) {
            bases.push(&r.id.base);
        }
        for base in [r.id.base.as_str(), "total"] {
            *counts.entry((base, r.outcome.class())).or_default() += 1;
            if r.outcome.class() != Class::Hung {
                let ms = longest.entry(base).or_default();
                *ms = (*ms).max(r.millis);
            }
        }
    }
    bases.push("total");
    let mut out = String::from("| base | cases | longest answer (ms) |");
    let mut rule = String::from("| --- | ---: | ---: |");
    for class in Class::ALL {
        let _ = write!(out, " {} |", class.name());
        rule.push_str(" ---: |");
    }
    let _ = writeln!(out, "\n{rule}");
    for base in bases {
        let total: usize = Class::ALL.iter().map(|&c| counts.get(&(base, c)).copied().unwrap_or(0)).sum();
        let _ = write!(out, "| {base} | {total} | {} |", longest.get(base).copied().unwrap_or(0));
        for class in Class::ALL {
            let _ = write!(out, " {} |", counts.get(&(base, class)).copied().unwrap_or(0));
        }
        out.push('\n');
    }
    out
}

/// Failures that look alike, with their count and the first case of them.
pub struct FailureGroup<'a> {
    /// What they share: a panic's location, a hang's base and mutated fields, ...
    pub signature: String,
    /// How many cases.
    pub count: usize,
    /// The first of them, to reproduce.
    pub first: &'a Record,
}

/// The failing cases grouped by signature: panics by location; hangs by base and the fields
/// their mutations touched; NaN outputs by base and the printed line with its numbers masked;
/// aborts by their reason with numbers masked and the place the batch's backtrace names;
/// empty refusals by base. Most frequent first.
pub fn failure_groups(records: &[Record]) -> Vec<FailureGroup<'_>> {
    let mut groups: BTreeMap<String, FailureGroup<'_>> = BTreeMap::new();
    for r in records.iter().filter(|r| r.outcome.class().is_failure()) {
        let signature = signature(r);
        groups.entry(signature.clone()).or_insert(FailureGroup { signature, count: 0, first: r }).count += 1;
    }
    let mut groups: Vec<FailureGroup<'_>> = groups.into_values().collect();
    groups.sort_by(|a, b| b.count.cmp(&a.count).then_with(|| a.signature.cmp(&b.signature)));
    groups
}

/// The signature a failing record is grouped by.
fn signature(r: &Record) -> String {
    let class = r.outcome.class().name();
    match &r.outcome {
        Outcome::Panicked { location, .. } => format!("{class} at {location}"),
        Outcome::Hung(_) => format!("{class}: {} with {}", r.id.base, touched_fields(&r.mutations)),
        Outcome::NonFinite(line) => format!("{class}: {}: {}", r.id.base, mask_numbers(line)),
        Outcome::Aborted(reason) => {
            let (what, place) = reason.split_once(", in ").unwrap_or((reason, "no known place"));
            format!("{class}: {} in {place}", mask_numbers(what))
        }
        _ => format!("{class}: {}", r.id.base),
    }
}

/// The fields a case's mutations name (the `in `path`` of their descriptions), sorted, or
/// "no field" if none does.
fn touched_fields(mutations: &[String]) -> String {
    let mut fields: Vec<&str> = mutations.iter().filter_map(|m| m.split("in `").nth(1)?.split('`').next()).collect();
    fields.sort_unstable();
    fields.dedup();
    if fields.is_empty() { "no field".to_string() } else { fields.join(", ") }
}

/// `line` with every word that holds a digit replaced by `#`.
fn mask_numbers(line: &str) -> String {
    let words = line.split_whitespace().map(|w| if w.chars().any(|c| c.is_ascii_digit()) { "#" } else { w });
    words.collect::<Vec<_>>().join(" ")
}

/// What a failing outcome says, on one line.
pub fn detail(outcome: &Outcome) -> String {
    match outcome {
        Outcome::Panicked { message, location } => {
            format!("panicked at {location}: {}", message.lines().next().unwrap_or_default())
        }
        Outcome::Hung(ms) => format!("still running after {ms} ms"),
        Outcome::NonFinite(line) => format!("printed `{}`", line.trim()),
        Outcome::Aborted(reason) => format!("aborted: {}", reason.lines().next().unwrap_or_default()),
        Outcome::EmptyRefusal => "refused with an empty message".to_string(),
        Outcome::Refused(first) => format!("refused: {first}"),
        Outcome::Accepted => "accepted".to_string(),
    }
}

/// A Markdown list of the failure groups: signature, count, a reproducing case id with what
/// it printed and its mutations.
pub fn failure_list(records: &[Record]) -> String {
    let mut out = String::new();
    for g in failure_groups(records) {
        let _ =
            writeln!(out, "- {} ({} cases), e.g. `{}`: {}", g.signature, g.count, g.first.id, detail(&g.first.outcome));
        for m in &g.first.mutations {
            let _ = writeln!(out, "  - {m}");
        }
    }
    out
}

/// The most frequent refusals, their numbers masked: a Markdown list of at most `limit`, to
/// judge what the mutants reach (a mutator whose mutants all fail to parse tests little).
pub fn frequent_refusals(records: &[Record], limit: usize) -> String {
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for r in records {
        if let Outcome::Refused(first) = &r.outcome {
            *counts.entry(mask_numbers(first)).or_default() += 1;
        }
    }
    let mut sorted: Vec<(String, usize)> = counts.into_iter().collect();
    sorted.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    sorted.iter().take(limit).fold(String::new(), |mut out, (message, count)| {
        let _ = writeln!(out, "- {count} x {message}");
        out
    })
}
