//! grainbond-integrate (under construction).
