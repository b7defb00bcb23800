//! The built-in laboratory tests as scenes: each a spec with the test's parameters whose
//! `scene()` builds it, its defaults those of its file in `data/scenes/`.

mod chain;
mod ucs;

pub use chain::ChainSpec;
pub use ucs::UcsSpec;
