//! `lab`: the laboratory tests of the walls (docs/model.md section 6, "Servo walls", "Stress
//! and strain", "Compression tests").
//!
//! 1. **Lattice** (`lab/lattice.rs`): a bonded simple-cubic lattice between platens: Young's
//!    modulus against `k_n^b/s`, the servo platen against its target, the Love-Weber stress
//!    against the platen's force over its area.
//! 2. **Loading rate** (`lab/rate.rs`): the UCS of `data/scenes/ucs.ron` at four platen speeds.
//! 3. **Triaxial** (`lab/triaxial.rs`): `data/scenes/triaxial.ron` at three confinements: the
//!    side walls' servos against `sigma_3`, and the Mohr-Coulomb friction angle and cohesion.
//!
//! Every run is kept in `target/validate/runs/lab/<label>/` and reused for the same engine state
//! and scene (`lab/runner.rs`); the samples of the rate and triaxial parts are prepared once.

mod lattice;
mod mohr;
mod rate;
mod runner;
mod triaxial;

use super::Context;
use super::result::{Findings, Table, Test};
use crate::Result;
use serde_json::json;

/// What one part of the check found.
struct Part {
    tests: Vec<Test>,
    tables: Vec<Table>,
    summary: String,
    method: String,
    data: serde_json::Value,
}

pub fn run(ctx: &Context) -> Result<Findings> {
    let parts = [("lattice", lattice::run(ctx)?), ("rate", rate::run(ctx)?), ("triaxial", triaxial::run(ctx)?)];
    let mut findings = Findings {
        title: "Laboratory tests: a bonded lattice, UCS against the loading rate, triaxial envelope".into(),
        summary: String::new(),
        method: String::new(),
        tests: Vec::new(),
        tables: Vec::new(),
        figures: Vec::new(),
        notes: Vec::new(),
        data: json!({}),
    };
    let mut summaries = Vec::new();
    let mut methods = Vec::new();
    for (name, part) in parts {
        summaries.push(part.summary);
        methods.push(part.method);
        findings.tests.extend(part.tests);
        findings.tables.extend(part.tables);
        findings.data[name] = part.data;
    }
    findings.summary = summaries.join("; ");
    findings.method = methods.join("\n\n");
    Ok(findings)
}
