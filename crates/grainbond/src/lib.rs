//! grainbond driver (under construction).
