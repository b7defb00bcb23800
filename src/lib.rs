//! Workspace-wide tests and benchmarks of grainbond live in `tests/` and `benches/`.
