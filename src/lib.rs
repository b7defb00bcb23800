//! Workspace-wide tests and benchmarks of grainbond live in `tests/` and `benches/`; this
//! library holds the cases they share with `cargo xtask validate`.

pub mod contact_cases;
pub mod fuzz;
