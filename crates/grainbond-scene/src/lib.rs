//! grainbond-scene (under construction).
