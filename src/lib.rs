//! Workspace-wide tests and benchmarks of grainbond live in `tests/` and `benches/`; this
//! library holds the cases they share with `cargo xtask validate`.

// A panic is no answer to bad input: errors are returned, and the few invariants left
// carry their reason (`#[expect(clippy::expect_used, reason = ...)]`).
#![deny(clippy::unwrap_used, clippy::expect_used)]

pub mod contact_cases;
pub mod fuzz;
