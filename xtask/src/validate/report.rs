//! `report.md` and `results.json`: the latest result of every check.

use super::CheckName;
use super::result::{CheckResult, Table, Tally, Verdict, experiment_lines};
use crate::Result;
use crate::machine::Machine;
use clap::ValueEnum;
use grainbond_io::write_json;
use serde::{Deserialize, Serialize};
use std::fmt::Write;
use std::path::Path;

/// The invocation that wrote the files last.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct LatestRun {
    date_utc: String,
    commit: String,
    profile: String,
    cpu_model: String,
    nproc: usize,
    load_average: String,
    checks: Vec<String>,
    wall_s: f64,
}

/// What `results.json` holds.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Results {
    latest: LatestRun,
    /// The latest result of every check, in the order they run.
    checks: Vec<CheckResult>,
}

/// Merges `results` into the stored ones and writes `results.json` and `report.md` in `out`.
pub fn write(out: &Path, machine: &Machine, profile: &str, wall_s: f64, results: &[CheckResult]) -> Result<()> {
    let path = out.join("results.json");
    let mut checks: Vec<CheckResult> = std::fs::read_to_string(&path)
        .ok()
        .and_then(|text| serde_json::from_str::<Results>(&text).ok())
        .map(|r| r.checks)
        .unwrap_or_default();
    checks.retain(|c| !results.iter().any(|r| r.name == c.name));
    checks.extend(results.iter().cloned());
    let order = |name: &str| CheckName::value_variants().iter().position(|c| c.name() == name);
    checks.retain(|c| order(&c.name).is_some());
    checks.sort_by_key(|c| order(&c.name));
    let stored = Results {
        latest: LatestRun {
            date_utc: machine.date_utc.clone(),
            commit: machine.commit.clone(),
            profile: profile.to_string(),
            cpu_model: machine.cpu_model.clone(),
            nproc: machine.nproc,
            load_average: machine.load_average.clone(),
            checks: results.iter().map(|r| r.name.clone()).collect(),
            wall_s,
        },
        checks,
    };
    write_json(&path, &stored)?;
    let report = out.join("report.md");
    std::fs::write(&report, markdown(&stored)).map_err(|e| format!("cannot write {}: {e}", report.display()))?;
    Ok(())
}

fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

fn table(s: &mut String, t: &Table) {
    if !t.caption.is_empty() {
        let _ = writeln!(s, "{}\n", t.caption);
    }
    let _ = writeln!(s, "| {} |", t.header.iter().map(|h| cell(h)).collect::<Vec<_>>().join(" | "));
    let _ = writeln!(s, "|{}", " --- |".repeat(t.header.len()));
    for row in &t.rows {
        let _ = writeln!(s, "| {} |", row.iter().map(|c| cell(c)).collect::<Vec<_>>().join(" | "));
    }
    let _ = writeln!(s);
}

fn percent(x: Option<f64>) -> String {
    x.map_or(String::new(), |x| format!("{:+.3} %", 100.0 * x))
}

/// A tolerance in percent with at most three significant digits.
fn tolerance(x: f64) -> String {
    let p = 100.0 * x;
    if p >= 0.01 {
        format!("{} %", format!("{p:.3}").trim_end_matches('0').trim_end_matches('.'))
    } else {
        format!("{p:.0e} %")
    }
}

/// Where the model's gap to the experiment may come from, and the check that measures each.
const GAP_CANDIDATES: [(&str, &str); 4] = [
    ("the grips: the paper's grips stretch the bonds between held and driven beads at the neck", "grips"),
    ("the packing: its solid fraction and coordination against Rumpf's estimate", "rumpf"),
    ("the failure criterion: how the four loads of a bond combine", "criterion"),
    ("the strength scatter: the weakest bonds fail first", "strength-scatter"),
];

/// The tests against the experiment, and the candidates for a gap with what their checks found.
fn experiment_section(s: &mut String, checks: &[CheckResult]) {
    let lines = experiment_lines(checks);
    if lines.is_empty() {
        return;
    }
    let failing = checks
        .iter()
        .flat_map(|c| &c.findings.tests)
        .filter(|t| t.basis == super::result::Basis::Experiment && t.verdict == Verdict::Fail)
        .count();
    let _ = writeln!(s, "## The model against the experiment\n");
    let _ = writeln!(s, "{failing} of {} tests against the experiment fail:\n", lines.len());
    for line in &lines {
        let _ = writeln!(s, "- {line}");
    }
    let _ = writeln!(s, "\nCandidates for the gap, each with what its check found:\n");
    for (candidate, check) in GAP_CANDIDATES {
        let found = checks
            .iter()
            .find(|c| c.name == check)
            .map_or("not run".to_string(), |c| format!("{} ({})", c.findings.summary, c.label()));
        let _ = writeln!(s, "- {candidate}: [{check}](#{check}): {found}");
    }
    let _ = writeln!(
        s,
        "- damage: the bonds are brittle (they carry their full load until the criterion is met, then nothing); a \
         progressive damage law is not part of the model yet.\n"
    );
}

fn markdown(r: &Results) -> String {
    let l = &r.latest;
    let mut s = String::new();
    let _ = writeln!(s, "# grainbond validation\n");
    let _ = writeln!(
        s,
        "Written by `cargo xtask validate` (release build). The latest invocation ran {} ({} profile) on commit \
         `{}` at {} (UTC) in {:.0} s, on {} CPU(s) `{}` with load average {} at the start. Every check below \
         names its reference and tolerance; a check from an earlier invocation keeps its own commit and date.\n",
        l.checks.join(", "),
        l.profile,
        l.commit,
        l.date_utc,
        l.wall_s,
        l.nproc,
        l.cpu_model,
        l.load_average
    );
    let mut summary =
        Table::new("## Summary\n", &["check", "verdict", "result", "profile", "commit", "date (UTC)", "wall (s)"]);
    for c in &r.checks {
        summary.row(vec![
            format!("[{}](#{})", c.name, c.name),
            c.label(),
            c.findings.summary.clone(),
            c.profile.clone(),
            format!("`{}`", c.commit),
            c.date_utc.clone(),
            format!("{:.0}", c.wall_s),
        ]);
    }
    table(&mut s, &summary);
    let _ = writeln!(
        s,
        "Tests over every check: {}. PASS and FAIL rest on a reference outside the engine (an analytic solution, a \
         conservation law, a threshold of the model's formulas, another code) or on the experiment; CONSISTENT and \
         INCONSISTENT compare the engine with itself (another path, setting or resolution); MEASURED is a finding \
         with no expectation. `cargo xtask validate` exits non-zero on a FAIL against an independent reference or an \
         INCONSISTENT; a FAIL against the experiment is the model's finding.\n",
        Tally::of(&r.checks).line()
    );
    experiment_section(&mut s, &r.checks);
    for c in &r.checks {
        let _ = writeln!(s, "<a id=\"{}\"></a>\n## {}: {} ({})\n", c.name, c.name, c.findings.title, c.label());
        let _ = writeln!(
            s,
            "*{} profile, commit `{}`, {} (UTC), {:.0} s.* {}\n",
            c.profile, c.commit, c.date_utc, c.wall_s, c.findings.summary
        );
        if !c.findings.method.is_empty() {
            let _ = writeln!(s, "{}\n", c.findings.method);
        }
        let mut tests =
            Table::new("", &["quantity", "reference", "expected", "measured", "error", "tolerance", "verdict"]);
        for t in &c.findings.tests {
            tests.row(vec![
                t.quantity.clone(),
                t.reference.clone(),
                t.expected.clone(),
                t.measured.clone(),
                percent(t.error),
                t.tolerance.map_or(String::new(), tolerance),
                t.label(),
            ]);
        }
        table(&mut s, &tests);
        for t in &c.findings.tables {
            table(&mut s, t);
        }
        for f in &c.findings.figures {
            let _ = writeln!(
                s,
                "![{}](figures/{}.svg)\n\n*{}* ([PNG](figures/{}.png))\n",
                f.caption, f.stem, f.caption, f.stem
            );
        }
        for n in &c.findings.notes {
            let _ = writeln!(s, "- {n}");
        }
        if !c.findings.notes.is_empty() {
            let _ = writeln!(s);
        }
    }
    s
}
